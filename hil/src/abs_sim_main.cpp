// abs-sim: the firmware and the plant in one process (SPEC section 5, in-process mode).
#include <cmath>
#include <cstdio>
#include <optional>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "abs_hil/closed_loop.hpp"
#include "abs_hil/judged_run.hpp"
#include "abs_hil/properties.hpp"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: abs-sim SCENARIO.toml [--algorithm NAME] [--json FILE] [--trace FILE.csv]\n"
               "               [--trace-every N] [--substeps N] [--quiet]\n"
               "               [--properties FILE.json [--reference-run | --reference-distance M]]\n"
               "  NAME: pid qlf blf bsmc nsmc nsmcf nsmcr (default: the scenario's)\n"
               "  --properties: judge the run against P1-P10 (docs/scenarios.md), write the verdicts to\n"
               "    FILE.json and add them to the --json record under \"properties\"\n"
               "  --reference-run: run the scenario once more without its faults when P5/P8 need\n"
               "    that distance; --reference-distance M: that distance is M metres\n");
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  std::string scenario, json, trace, props;
  abs_hil::RunOptions opt;
  bool quiet = false, reference_run = false;
  std::optional<double> reference_m;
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
      else if (a == "--properties") props = value("--properties");
      else if (a == "--reference-run") reference_run = true;
      else if (a == "--reference-distance") {
        const std::string v = value("--reference-distance");
        std::size_t used = 0;
        const double m = std::stod(v, &used);
        if (used != v.size() || !(m > 0.0) || !std::isfinite(m)) {
          std::fprintf(stderr, "abs-sim: --reference-distance: %s is not a distance > 0 m\n", v.c_str());
          return 2;
        }
        reference_m = m;
      }
      else if (a == "-h" || a == "--help") { usage(); return 0; }
      else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "abs-sim: unknown option %s\n", a.c_str()); return usage(); }
      else if (scenario.empty()) scenario = a;
      else return usage();
    } catch (const std::exception&) {
      std::fprintf(stderr, "abs-sim: %s needs a number\n", a.c_str());
      return 2;
    }
  }
  if (scenario.empty()) return usage();
  if (opt.trace_every < 1 || opt.substeps < 0) { std::fprintf(stderr, "abs-sim: --trace-every >= 1, --substeps >= 0\n"); return 2; }
  if (props.empty() && (reference_run || reference_m)) {
    std::fprintf(stderr, "abs-sim: --reference-run and --reference-distance need --properties\n");
    return 2;
  }
  if (reference_run && reference_m) {
    std::fprintf(stderr, "abs-sim: --reference-run and --reference-distance exclude each other\n");
    return 2;
  }

  try {
    abs_hil::Scenario sc = abs_hil::load_scenario(scenario);
    std::ofstream tf;
    if (!trace.empty()) {
      tf.open(trace);
      if (!tf) { std::fprintf(stderr, "abs-sim: cannot write %s\n", trace.c_str()); return 2; }
      opt.trace = &tf;
    }
    opt.progress = !quiet;
    abs_hil::RunRecord r;
    std::string record_json;
    if (props.empty()) {
      r = abs_hil::run_in_process(sc, opt);
      record_json = abs_hil::to_json(r);
    } else {
      std::ofstream pf(props);
      if (!pf) { std::fprintf(stderr, "abs-sim: cannot write %s\n", props.c_str()); return 2; }
      const abs_hil::JudgedRun j = abs_hil::run_judged(sc, opt, reference_m, reference_run);
      r = j.record;
      abs_hil::Json violated = abs_hil::Json::array();
      for (const auto& p : j.properties)
        if (p.verdict == abs_hil::Verdict::violated) violated.push_back(p.id);
      const abs_hil::Json ref =
          j.reference_distance_m ? abs_hil::json_number(*j.reference_distance_m) : abs_hil::Json(nullptr);
      const abs_hil::Json body = abs_hil::properties_json(j.properties);
      abs_hil::Json pj;
      pj["scenario"] = r.scenario;
      pj["algorithm"] = r.algorithm;
      pj["reference_distance_m"] = ref;
      pj["reference_run"] = j.reference_was_run;
      pj["violated"] = violated;
      pj["properties"] = body;
      pf << abs_hil::json_text(pj);
      if (!pf) { std::fprintf(stderr, "abs-sim: cannot write %s\n", props.c_str()); return 2; }
      // the record's contract (SPEC section 8) is extended, never changed: two keys at its end
      abs_hil::Json rec = abs_hil::record_json(r);
      rec["reference_distance_m"] = ref;
      rec["properties"] = body;
      record_json = abs_hil::json_text(rec);
      if (!quiet)
        for (const auto& p : j.properties)
          std::printf("  %s %-34s %-10s %s\n", p.id.c_str(), p.name.c_str(), abs_hil::verdict_name(p.verdict),
                      p.reason.c_str());
    }
    if (!quiet) std::fputs(abs_hil::summary(r).c_str(), stdout);
    if (!json.empty()) {
      std::ofstream jf(json);
      if (!jf) { std::fprintf(stderr, "abs-sim: cannot write %s\n", json.c_str()); return 2; }
      jf << record_json;
    }
    return r.stopped ? 0 : 1;
  } catch (const abs_hil::ScenarioError& e) {
    std::fprintf(stderr, "abs-sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abs-sim: error: %s\n", e.what());
    return 3;
  }
}
