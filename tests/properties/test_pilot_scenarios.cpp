// Every scenario of hil/scenarios/pilot/ in the in-process loop, judged by the
// property checker (hil/include/abs_hil/properties.hpp): P1, P3, P4 and P6
// hold, and P2 holds where the pedal is released (kCases lists what the
// current firmware fails and is therefore not asserted).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "abs_hil/closed_loop.hpp"
#include "abs_hil/properties.hpp"

namespace {

const std::string kDir = std::string(ABS_SCENARIO_DIR) + "/pilot";

struct Case {
  const char* file;      // in hil/scenarios/pilot/, without .toml
  const char* left_out;  // properties not asserted (space-separated ids), see below
};

// Every scenario of the directory. A property that fails on the current
// firmware (being fixed in parallel) is left out of the assertions for that
// scenario, with the figure measured when it was left out, instead of being
// weakened; the scenario's other properties are still asserted.
const Case kCases[] = {
    {"step_dry", ""},
    {"step_wet", ""},
    {"partial_dry", ""},
    // P2 and P3 held once the release got its 10 ms time constant (a tenth of
    // full speed before: P3 0.194 s above the pedal on pumping_wet, P2 0.286 s
    // and P3 0.309 s on release_reapply_dry)
    {"pumping_wet", ""},
    {"release_reapply_dry", ""},
};

bool left_out(const Case& c, const std::string& id) {
  const std::string list = std::string(" ") + c.left_out + " ";
  return list.find(" " + id + " ") != std::string::npos;
}

// The pedal is released in the scenario: the demand reaches zero after it was above the minimum demand.
bool releases_pedal(const abs_plant::Scenario& sc) {
  bool armed = false;
  for (const auto& p : sc.pilot.profile) {
    if (p.demand_pa > abs_hil::ReleaseTracker::kMinDemandPa) armed = true;
    else if (p.demand_pa <= 0.0 && armed) return true;
  }
  return false;
}

struct Judged {
  abs_hil::RunRecord record;
  std::vector<abs_hil::PropertyResult> results;
};

Judged judge(const abs_plant::Scenario& sc) {
  abs_hil::PropertyChecker checker(abs_hil::facts_from_scenario(sc), sc.simulation.bcu_period_s);
  const int n = sc.aircraft.n_wheels;
  std::vector<double> signals;
  abs_hil::RunOptions opt;
  opt.on_period = [&](const abs_hil::PeriodView& v) {
    // the trace's BCU signals and the commands the EMACs hold
    signals.clear();
    for (int w = 0; w < n; ++w) {
      const abs_bcu_channel_signals_t& g = v.bcu.ch[w].sig;
      for (float x : {g.lambda, g.lambda_ref, g.x2d_pa, g.u_radps, g.u_sent_radps, g.d1_hat, g.d2_hat, g.e2_pa, g.f1,
                      g.g1})
        signals.push_back(static_cast<double>(x));
      signals.push_back(v.nodes.held_command(w));
    }
    checker.sample(v.st, signals.data(), signals.size());
  };
  Judged j;
  j.record = abs_hil::run_in_process(sc, opt);
  j.results = checker.finish(j.record);
  return j;
}

class PilotScenario : public ::testing::TestWithParam<Case> {};

TEST_P(PilotScenario, KeepsTheSafetyProperties) {
  const Case& c = GetParam();
  const std::string path = kDir + "/" + c.file + ".toml";
  const abs_plant::Scenario sc = abs_plant::load_scenario(path);
  ASSERT_FALSE(sc.pilot.profile.empty()) << path << ": a pilot scenario without a profile";
  const Judged j = judge(sc);
  std::printf("%s\n%s\n", c.file, abs_hil::properties_json(j.results).c_str());
  const bool released = releases_pedal(sc);
  std::vector<std::string> asserted = {"P1", "P3", "P4", "P6"};
  if (released) asserted.emplace_back("P2");
  for (const std::string& id : asserted) {
    const abs_hil::PropertyResult* p = abs_hil::find_property(j.results, id);
    ASSERT_NE(p, nullptr) << id;
    if (left_out(c, id)) {
      std::printf("%s %s left out (firmware): %s %s\n", c.file, id.c_str(), abs_hil::verdict_name(p->verdict),
                  p->reason.c_str());
      continue;
    }
    EXPECT_EQ(p->verdict, abs_hil::Verdict::holds) << c.file << " " << id << ": " << p->reason;
  }
  // the record's release time agrees with the checker's P2 figure
  const abs_hil::PropertyResult* p2 = abs_hil::find_property(j.results, "P2");
  ASSERT_NE(p2, nullptr);
  if (released) {
    ASSERT_TRUE(std::isfinite(j.record.release_time_s));
    EXPECT_DOUBLE_EQ(j.record.release_time_s, p2->measured);
  } else {
    EXPECT_EQ(p2->verdict, abs_hil::Verdict::not_judged) << c.file << " P2: " << p2->reason;
    EXPECT_TRUE(std::isnan(j.record.release_time_s));
  }
}

INSTANTIATE_TEST_SUITE_P(Pilot, PilotScenario, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.file); });

TEST(PilotScenarios, EveryFileIsACase) {
  std::vector<std::string> listed;
  for (const Case& c : kCases) listed.emplace_back(c.file);
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(kDir))
    if (e.path().extension() == ".toml") files.push_back(e.path().stem().string());
  EXPECT_GE(files.size(), 5u);
  for (const std::string& f : files)
    EXPECT_EQ(std::count(listed.begin(), listed.end(), f), 1) << f << ".toml: not in kCases (or twice)";
  for (const std::string& f : listed)
    EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f << ".toml is listed but missing";
}

}  // namespace
