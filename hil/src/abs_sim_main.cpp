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
#include "abs_hil/scenario.hpp"
#include "abs_plant/tyre.hpp"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: abs-sim SCENARIO.toml [--algorithm NAME] [--json FILE] [--trace FILE.csv]\n"
               "               [--trace-every N] [--substeps N] [--quiet]\n"
               "               [--properties FILE.json [--reference-run | --reference-distance M]]\n"
               "       abs-sim --describe\n"
               "  NAME: pid qlf blf bsmc nsmc nsmcf nsmcr (default: the scenario's)\n"
               "  --properties: judge the run against P1-P10 (docs/scenarios.md), write the verdicts to\n"
               "    FILE.json and add them to the --json record under \"properties\"\n"
               "  --reference-run: run the scenario once more without its faults when P5/P8 need\n"
               "    that distance; --reference-distance M: that distance is M metres\n"
               "  --describe: the algorithms and Table 1 (the runway classes' Burckhardt c1, c2, c3)\n"
               "    as JSON on stdout, for the tools\n");
  return 2;
}
// --describe: what the tools would otherwise copy, as JSON on stdout: the
// algorithms the firmware offers and Table 1 of the paper (the runway classes'
// Burckhardt coefficients, abs_plant::kTable1).
int describe() {
  abs_hil::Json j;
  j["algorithms"] = abs_hil::controller_algorithms();
  abs_hil::Json t = abs_hil::Json::object();
  for (const auto& row : abs_plant::kTable1)
    t[row.key] = abs_hil::Json{{"name", row.name}, {"c1", row.c1}, {"c2", row.c2}, {"c3", row.c3}};
  j["table1"] = t;
  std::fputs(j.dump(2).c_str(), stdout);
  std::fputs("\n", stdout);
  return 0;
}

// The command line. parse_args returns -1 when the run may go on, else the exit status.
struct Args {
  std::string scenario, json, trace, props;
  abs_hil::RunOptions opt;
  bool quiet = false, reference_run = false;
  std::optional<double> reference_m;
};

int parse_args(int argc, char** argv, Args& g) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "abs-sim: %s needs a value\n", what); std::exit(2); }
      return argv[++i];
    };
    try {
      if (a == "--algorithm") g.opt.algorithm = value("--algorithm");
      else if (a == "--json") g.json = value("--json");
      else if (a == "--trace") g.trace = value("--trace");
      else if (a == "--trace-every") g.opt.trace_every = std::stoi(value("--trace-every"));
      else if (a == "--substeps") g.opt.substeps = std::stoi(value("--substeps"));
      else if (a == "--quiet") g.quiet = true;
      else if (a == "--properties") g.props = value("--properties");
      else if (a == "--reference-run") g.reference_run = true;
      else if (a == "--reference-distance") {
        const std::string v = value("--reference-distance");
        std::size_t used = 0;
        const double m = std::stod(v, &used);
        if (used != v.size() || !(m > 0.0) || !std::isfinite(m)) {
          std::fprintf(stderr, "abs-sim: --reference-distance: %s is not a distance > 0 m\n", v.c_str());
          return 2;
        }
        g.reference_m = m;
      }
      else if (a == "-h" || a == "--help") { usage(); return 0; }
      else if (a == "--describe") return describe();
      else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "abs-sim: unknown option %s\n", a.c_str()); return usage(); }
      else if (g.scenario.empty()) g.scenario = a;
      else return usage();
    } catch (const std::exception&) {
      std::fprintf(stderr, "abs-sim: %s needs a number\n", a.c_str());
      return 2;
    }
  }
  if (g.scenario.empty()) return usage();
  if (g.opt.trace_every < 1 || g.opt.substeps < 0) { std::fprintf(stderr, "abs-sim: --trace-every >= 1, --substeps >= 0\n"); return 2; }
  if (g.props.empty() && (g.reference_run || g.reference_m)) {
    std::fprintf(stderr, "abs-sim: --reference-run and --reference-distance need --properties\n");
    return 2;
  }
  if (g.reference_run && g.reference_m) {
    std::fprintf(stderr, "abs-sim: --reference-run and --reference-distance exclude each other\n");
    return 2;
  }
  return -1;
}

// The judged run: its verdicts to g.props, its record (with them) to record_json.
// Returns false when the verdicts cannot be written.
bool run_and_judge(const abs_hil::Scenario& sc, const Args& g, abs_hil::RunRecord& r, std::string& record_json) {
  std::ofstream pf(g.props);
  if (!pf) { std::fprintf(stderr, "abs-sim: cannot write %s\n", g.props.c_str()); return false; }
  const abs_hil::JudgedRun j = abs_hil::run_judged(sc, g.opt, g.reference_m, g.reference_run);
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
  if (!pf) { std::fprintf(stderr, "abs-sim: cannot write %s\n", g.props.c_str()); return false; }
  // the record's contract (SPEC section 8) is extended, never changed: two keys at its end
  abs_hil::Json rec = abs_hil::record_json(r);
  rec["reference_distance_m"] = ref;
  rec["properties"] = body;
  record_json = abs_hil::json_text(rec);
  if (!g.quiet)
    for (const auto& p : j.properties)
      std::printf("  %s %-34s %-10s %s\n", p.id.c_str(), p.name.c_str(), abs_hil::verdict_name(p.verdict),
                  p.reason.c_str());
  return true;
}

// The run (judged with --properties), its summary and its record; the exit status.
int run(Args& g) {
  abs_hil::Scenario sc = abs_hil::load_scenario(g.scenario);
  std::ofstream tf;
  if (!g.trace.empty()) {
    tf.open(g.trace);
    if (!tf) { std::fprintf(stderr, "abs-sim: cannot write %s\n", g.trace.c_str()); return 2; }
    g.opt.trace = &tf;
  }
  g.opt.progress = !g.quiet;
  abs_hil::RunRecord r;
  std::string record_json;
  if (g.props.empty()) {
    r = abs_hil::run_in_process(sc, g.opt);
    record_json = abs_hil::to_json(r);
  } else if (!run_and_judge(sc, g, r, record_json)) {
    return 2;
  }
  if (!g.quiet) std::fputs(abs_hil::summary(r).c_str(), stdout);
  if (!g.json.empty()) {
    std::ofstream jf(g.json);
    if (!jf) { std::fprintf(stderr, "abs-sim: cannot write %s\n", g.json.c_str()); return 2; }
    jf << record_json;
  }
  return r.stopped ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv) {
  Args g;
  const int parsed = parse_args(argc, argv, g);
  if (parsed >= 0) return parsed;
  try {
    return run(g);
  } catch (const abs_hil::ScenarioError& e) {
    std::fprintf(stderr, "abs-sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abs-sim: error: %s\n", e.what());
    return 3;
  }
}
