// abs-sim: the firmware and the plant in one process (SPEC section 5, in-process mode).
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "abs_hil/closed_loop.hpp"

namespace {
int usage() {
  std::fprintf(stderr,
               "usage: abs-sim SCENARIO.toml [--algorithm NAME] [--json FILE] [--trace FILE.csv]\n"
               "               [--trace-every N] [--substeps N] [--quiet]\n"
               "  NAME: pid qlf blf bsmc nsmc nsmcf nsmcr (default: the scenario's)\n");
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  std::string scenario, json, trace;
  abs_hil::RunOptions opt;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "abs-sim: %s needs a value\n", what); std::exit(2); }
      return argv[++i];
    };
    try {
      if (a == "--algorithm") opt.algorithm = value("--algorithm");
      else if (a == "--json") json = value("--json");
      else if (a == "--trace") trace = value("--trace");
      else if (a == "--trace-every") opt.trace_every = std::stoi(value("--trace-every"));
      else if (a == "--substeps") opt.substeps = std::stoi(value("--substeps"));
      else if (a == "--quiet") quiet = true;
      else if (a == "-h" || a == "--help") { usage(); return 0; }
      else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "abs-sim: unknown option %s\n", a.c_str()); return usage(); }
      else if (scenario.empty()) scenario = a;
      else return usage();
    } catch (const std::exception&) {
      std::fprintf(stderr, "abs-sim: %s needs an integer\n", a.c_str());
      return 2;
    }
  }
  if (scenario.empty()) return usage();
  if (opt.trace_every < 1 || opt.substeps < 0) { std::fprintf(stderr, "abs-sim: --trace-every >= 1, --substeps >= 0\n"); return 2; }

  try {
    abs_plant::Scenario sc = abs_plant::load_scenario(scenario);
    std::ofstream tf;
    if (!trace.empty()) {
      tf.open(trace);
      if (!tf) { std::fprintf(stderr, "abs-sim: cannot write %s\n", trace.c_str()); return 2; }
      opt.trace = &tf;
    }
    opt.progress = !quiet;
    abs_hil::RunRecord r = abs_hil::run_in_process(sc, opt);
    if (!quiet) std::fputs(abs_hil::summary(r).c_str(), stdout);
    if (!json.empty()) {
      std::ofstream jf(json);
      if (!jf) { std::fprintf(stderr, "abs-sim: cannot write %s\n", json.c_str()); return 2; }
      jf << abs_hil::to_json(r);
    }
    return r.stopped ? 0 : 1;
  } catch (const abs_plant::ScenarioError& e) {
    std::fprintf(stderr, "abs-sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abs-sim: error: %s\n", e.what());
    return 3;
  }
}
