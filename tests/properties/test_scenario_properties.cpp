// Every scenario of hil/scenarios/pilot/ (pedal profiles) and of
// hil/scenarios/surprise/ (runways slicker than declared, fixed reference) in
// the in-process loop, judged by the property checker
// (hil/include/abs_hil/properties.hpp): P1, P3 and P6 hold everywhere, P4 where the pedal still brakes at the end, P2
// where the pedal is released, P7 on every surprise, with NSMC, NSMCF and
// NSMCR (kCases lists what is left out, with the figure, if anything).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "abs_hil/closed_loop.hpp"
#include "abs_hil/judged_run.hpp"
#include "abs_hil/properties.hpp"

namespace {

const std::string kDir = ABS_SCENARIO_DIR;

struct Case {
  const char* dir;        // hil/scenarios/<dir>/
  const char* file;       // without .toml
  const char* algorithm;  // "" = the scenario's (nsmcr)
  const char* left_out;   // properties not asserted (space-separated ids), see below
};

// Every scenario of the directories (EveryFileIsACase). A property that fails
// on the current firmware, or that the physics of a fault forbids (an actuator
// too slow to release), is left out of the assertions for that scenario, with
// the figure measured when it was left out and the reason, instead of being
// weakened; the scenario's other properties are still asserted.
const Case kCases[] = {
    {"pilot", "step_dry", "", ""},
    {"pilot", "step_wet", "", ""},
    {"pilot", "partial_dry", "", ""},
    // P3 with no fault (campaign stop 7393): the pressure 0.72 MPa above a
    // partial pedal for 0.107 s, before the BCU stopped applying above it
    {"pilot", "partial_noisy_wet", "", ""},
    // P3 with every pressure reading frozen (campaign stop 4454): 2.2 MPa above
    // the pedal for 0.94 s, before a reading that repeats bit for bit while the
    // screw moves was distrusted until it changes
    {"pilot", "partial_pressure_stuck_wet", "", ""},
    // P2 and P3 held once the release got its 10 ms time constant (a tenth of
    // full speed before: P3 0.194 s above the pedal on pumping_wet, P2 0.286 s
    // and P3 0.309 s on release_reapply_dry)
    {"pilot", "pumping_wet", "", ""},
    {"pilot", "release_reapply_dry", "", ""},
    // P2 with a signal lost at the release (issue 12): the brakes fall on the
    // BCU's pressure estimate without feedback, on a frozen (plausible)
    // pressure reading, in DEGRADED without wheel speeds, and with the
    // ground speed stuck. The last one went 4.7 km on dry (9.8 x the oracle,
    // P4) while the pedal release cleared the ground-speed verdict: the
    // re-applied brakes took the stuck 0 m/s as the aircraft's speed long
    // enough to corrupt the wheels' speed estimate.
    {"pilot", "release_fb_lost_dry", "", ""},
    {"pilot", "release_pressure_stuck_wet", "", ""},
    {"pilot", "release_rdu_lost_wet", "", ""},
    {"pilot", "release_ground_stuck_dry", "", ""},
    // P7: before the escalation to the automatic reference, told dry on ice
    // locked 15.7 s (352 releases), dry to ice 15.7 s, wet to ice 8.7 s, told
    // wet on ice 8.7 s, told dry on wet 0.26 s. The declared-dry cases are the
    // F28335 image's default configuration (DefaultConfigurationIsTheF28335Image).
    {"surprise", "dry_told_icy", "nsmcr", ""},
    {"surprise", "dry_told_icy", "nsmc", ""},
    {"surprise", "dry_told_icy", "nsmcf", ""},
    {"surprise", "dry_told_wet", "nsmcr", ""},
    {"surprise", "dry_told_wet", "nsmc", ""},
    {"surprise", "dry_told_wet", "nsmcf", ""},
    {"surprise", "wet_told_icy", "nsmcr", ""},
    {"surprise", "dry_to_ice", "nsmcr", ""},
    {"surprise", "dry_to_ice", "nsmcf", ""},
    {"surprise", "wet_to_ice", "nsmcr", ""},
    // Degraded modes (issue 24): the wheel speeds lost at brake onset and
    // after a pedal dip, the command link lost and the demand lost to the BCU
    // at a release, a late demand, 70 % of the wheel-speed frames lost. Before
    // manual reversion the BCU braked at min(3 MPa, the last slip-controlled
    // pressure): after the dip the brakes stayed at 2 MPa; with the commands
    // lost the release was lost; with the demand lost the last demand was held
    // against the released pedal; the 70 % loss never lit the caution.
    {"degraded", "rdu_lost_at_onset_wet", "", ""},
    {"degraded", "rdu_lost_after_dip_dry", "", ""},
    {"degraded", "cmd_lost_at_release_dry", "", ""},
    {"degraded", "demand_lost_at_release_wet", "", ""},
    {"degraded", "demand_delayed_dry", "", ""},
    {"degraded", "demand_late_wet", "", ""},
    {"degraded", "rdu_intermittent_wet", "", ""},
    // EMAC 0 at 5 % of its motor speed from the pilot's release: its brake
    // sheds 5 MPa in 0.38 s (P2 0.381 s, P3 0.393 s late, 2026-12-23) though
    // the BCU retracts at full command at once; the actuator's physics, not a
    // decision of the BCU. What is asserted: the caution (P9, lit 0.31 s
    // after the release by the actuator check in OFF) and every other property.
    {"degraded", "slow_release_wet", "", "P2 P3"},
    {"degraded", "wow_glitch_dry", "", ""},
};

std::string case_name(const Case& c) {
  return std::string(c.dir) + "_" + c.file + (c.algorithm[0] ? std::string("_") + c.algorithm : std::string());
}

bool left_out(const Case& c, const std::string& id) {
  const std::string list = std::string(" ") + c.left_out + " ";
  return list.find(" " + id + " ") != std::string::npos;
}

// The pedal is released in the scenario: the demand reaches zero after it was above the minimum demand.
bool releases_pedal(const abs_hil::Scenario& sc) {
  bool armed = false;
  for (const auto& p : sc.pilot.profile) {
    if (p.demand_pa > abs_hil::ReleaseTracker::kMinDemandPa) armed = true;
    else if (p.demand_pa <= 0.0 && armed) return true;
  }
  return false;
}

// One run judged by the property checker (abs_hil::run_judged, as abs-sim
// --properties and the campaign do).
struct Judged {
  abs_hil::RunRecord record;
  std::vector<abs_hil::PropertyResult> results;
};

Judged judge(const abs_hil::Scenario& sc, const std::string& algorithm) {
  abs_hil::RunOptions opt;
  opt.algorithm = algorithm;
  abs_hil::JudgedRun r = abs_hil::run_judged(sc, opt);
  return Judged{r.record, r.properties};
}

class ScenarioProperties : public ::testing::TestWithParam<Case> {};

TEST_P(ScenarioProperties, HoldOnTheScenario) {
  const Case& c = GetParam();
  const std::string path = kDir + "/" + c.dir + "/" + c.file + ".toml";
  const abs_hil::Scenario sc = abs_hil::load_scenario(path);
  const bool surprise = std::string(c.dir) == "surprise";
  if (surprise) {
    ASSERT_FALSE(sc.controller.lambda_auto) << path << ": a surprise needs a fixed reference";
    ASSERT_TRUE(abs_hil::facts_from_scenario(sc).runway_surprise) << path;
  } else if (std::string(c.dir) == "pilot") {
    ASSERT_FALSE(sc.pilot.profile.empty()) << path << ": a pilot scenario without a profile";
  }
  const Judged j = judge(sc, c.algorithm);
  std::printf("%s\n%s\n", case_name(c).c_str(), abs_hil::json_text(abs_hil::properties_json(j.results)).c_str());
  // the pedal released by the profile, or by the reacting pilot's drill
  // (release_s before the technique's pedal)
  const bool released =
      releases_pedal(sc) || (std::isfinite(j.record.pilot_reacted_s) && sc.pilot.caution_release_s > 0.0);
  std::vector<std::string> asserted = {"P1", "P3", "P6", "P9"};
  if (std::string(c.dir) == "degraded") {
    // every degraded scenario lights the caution but the late demand (a
    // slower pedal) and the weight-on-wheels glitch (nothing degrades); P10
    // is judged and holds in every one whose loss puts an EMAC on the pedal
    // (the wheel speeds, the command link or the demand lost), and is never
    // violated in the others
    const abs_hil::PropertyResult* p10 = abs_hil::find_property(j.results, "P10");
    ASSERT_NE(p10, nullptr);
    const std::string file = c.file;
    const bool pedal_path = file.rfind("rdu_lost", 0) == 0 || file.rfind("cmd_lost", 0) == 0 ||
                            file.rfind("demand_lost", 0) == 0;
    if (pedal_path) EXPECT_EQ(p10->verdict, abs_hil::Verdict::holds) << c.file << " P10: " << p10->reason;
    else EXPECT_NE(p10->verdict, abs_hil::Verdict::violated) << c.file << " P10: " << p10->reason;
    const bool dark = std::string(c.file) == "demand_delayed_dry" || std::string(c.file) == "wow_glitch_dry";
    EXPECT_EQ(std::isfinite(j.record.caution_first_s), !dark) << c.file;
    EXPECT_LE(j.record.caution_rises, 1u) << c.file;
  }
  if (released) asserted.emplace_back("P2");
  // P4 where the pedal still demands braking at the end; a run that ends
  // with the pedal released is not judged on it
  const bool ends_braking = sc.pilot.profile.empty() || sc.pilot.profile.back().demand_pa > 0.0;
  const abs_hil::PropertyResult* p4 = abs_hil::find_property(j.results, "P4");
  ASSERT_NE(p4, nullptr);
  if (ends_braking) asserted.emplace_back("P4");
  else EXPECT_EQ(p4->verdict, abs_hil::Verdict::not_judged) << c.file << " P4: " << p4->reason;
  if (surprise) {
    asserted.emplace_back("P7");
    // the escalation is what keeps P1 (without it: the figures of kCases)
    EXPECT_TRUE(std::isfinite(j.record.reference_escalated_s)) << c.file << ": the reference never escalated";
  }
  for (const std::string& id : asserted) {
    const abs_hil::PropertyResult* p = abs_hil::find_property(j.results, id);
    ASSERT_NE(p, nullptr) << id;
    if (left_out(c, id)) {
      std::printf("%s %s left out (kCases says why): %s %s\n", c.file, id.c_str(), abs_hil::verdict_name(p->verdict),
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

INSTANTIATE_TEST_SUITE_P(Scenarios, ScenarioProperties, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) { return case_name(i.param); });

TEST(ScenarioProperties, EveryFileIsACase) {
  for (const char* dir : {"pilot", "surprise", "degraded"}) {
    std::vector<std::string> listed;
    for (const Case& c : kCases)
      if (std::string(c.dir) == dir && std::find(listed.begin(), listed.end(), c.file) == listed.end())
        listed.emplace_back(c.file);
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(kDir + "/" + dir))
      if (e.path().extension() == ".toml") files.push_back(e.path().stem().string());
    EXPECT_GE(files.size(), 5u) << dir;
    for (const std::string& f : files)
      EXPECT_NE(std::find(listed.begin(), listed.end(), f), listed.end()) << dir << "/" << f << ".toml: not in kCases";
    for (const std::string& f : listed)
      EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << dir << "/" << f << ".toml is listed but missing";
  }
}

// The F28335 image runs abs_bcu_default_params(NSMCR) (hal/c28x/c28x_main.c):
// the declared-dry surprise scenarios configure exactly that, so their cases
// above are the image's default configuration on wet and icy runways, and
// hil/scenarios/dry.toml is it on the dry one.
TEST(ScenarioProperties, DefaultConfigurationIsTheF28335Image) {
  abs_bcu_params_t d;
  abs_bcu_default_params(&d, ABS_ALG_NSMCR);
  for (const char* f : {"surprise/dry_told_icy", "surprise/dry_told_wet", "dry"}) {
    const abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/" + f + ".toml");
    const abs_bcu_params_t p = abs_hil::bcu_params_from_scenario(sc, sc.controller.algorithm);
    EXPECT_EQ(p.algorithm, d.algorithm) << f;
    EXPECT_EQ(p.n_wheels, d.n_wheels) << f;
    EXPECT_EQ(p.lambda_auto, d.lambda_auto) << f;
    EXPECT_EQ(p.escalate_reference, d.escalate_reference) << f;
    EXPECT_FLOAT_EQ(p.escalate_d1_s, d.escalate_d1_s) << f;
    EXPECT_FLOAT_EQ(p.lambda_d, d.lambda_d) << f;
    EXPECT_FLOAT_EQ(p.lambda_p, d.lambda_p) << f;
    EXPECT_EQ(p.model.tyre.kind, d.model.tyre.kind) << f;
    EXPECT_FLOAT_EQ(p.model.tyre.c1, d.model.tyre.c1) << f;
    EXPECT_FLOAT_EQ(p.model.tyre.c2, d.model.tyre.c2) << f;
    EXPECT_FLOAT_EQ(p.model.tyre.c3, d.model.tyre.c3) << f;
    EXPECT_FLOAT_EQ(p.model.mass_kg, d.model.mass_kg) << f;
    EXPECT_FLOAT_EQ(p.blf.d1_max, d.blf.d1_max) << f;
    EXPECT_FLOAT_EQ(p.p_max_pa, d.p_max_pa) << f;
  }
}

}  // namespace

namespace {

// The escalation is what keeps P1: the same surprise with `escalate = 0` (the
// paper's fixed reference throughout) locks the wheels and never reports it.
TEST(ScenarioProperties, WithoutTheEscalationTheSurpriseLocks) {
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/surprise/dry_told_wet.toml");
  sc.controller.numbers["escalate"] = 0.0;
  const Judged off = judge(sc, "");
  const abs_hil::PropertyResult* p7 = abs_hil::find_property(off.results, "P7");
  ASSERT_NE(p7, nullptr);
  EXPECT_EQ(p7->verdict, abs_hil::Verdict::violated) << p7->reason;
  EXPECT_GT(off.record.locked_wheel_s, 0.2);  // 0.259 s when measured
  EXPECT_TRUE(std::isnan(off.record.reference_escalated_s));
  sc.controller.numbers.erase("escalate");
  const Judged on = judge(sc, "");
  EXPECT_LE(on.record.locked_wheel_s, 0.1);
  EXPECT_TRUE(std::isfinite(on.record.reference_escalated_s));
}

}  // namespace
