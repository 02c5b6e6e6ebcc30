// Plant + firmware in one process (abs-sim's loop), physics asserted
// (issue 3 targets; figures in docs/comparison.md).
#include <gtest/gtest.h>
#include <cmath>
#include <map>
#include <string>

#include "abs_hil/closed_loop.hpp"

namespace {

const std::string kDir = ABS_SCENARIO_DIR;

abs_hil::RunRecord run(const std::string& runway, const std::string& alg, int substeps = 0) {
  abs_plant::Scenario sc = abs_plant::load_scenario(kDir + "/" + runway + ".toml");
  abs_hil::RunOptions o;
  o.algorithm = alg;
  o.substeps = substeps;
  return abs_hil::run_in_process(sc, o);
}

// Runs are deterministic; compute each (runway, algorithm) once per test binary.
const abs_hil::RunRecord& cached(const std::string& runway, const std::string& alg) {
  static std::map<std::string, abs_hil::RunRecord> memo;
  auto key = runway + "/" + alg;
  auto it = memo.find(key);
  if (it == memo.end()) it = memo.emplace(key, run(runway, alg)).first;
  return it->second;
}

class Nsmcr : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(Nsmcr, StopsWithoutLockingAboveFiveMetresPerSecond) {
  const auto& r = cached(GetParam(), "nsmcr");
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.locked_wheel_s, 0.0);
  EXPECT_GT(r.distance_m, r.oracle_distance_m);  // nothing beats the oracle
}

TEST_P(Nsmcr, TriggersAtMostAQuarterOfPeriodsForNearlyNsmcDistance) {
  const auto& r = cached(GetParam(), "nsmcr");
  const auto& t = cached(GetParam(), "nsmc");
  EXPECT_LE(r.trigger_ratio, 0.25);
  EXPECT_DOUBLE_EQ(t.trigger_ratio, 1.0);
  EXPECT_LT(std::fabs(r.distance_m - t.distance_m) / t.distance_m, 0.005);
}

INSTANTIATE_TEST_SUITE_P(TableOneRunways, Nsmcr, ::testing::Values("dry", "wet", "icy"));

TEST(NsmcrDryWet, SlipStaysBelowConstraintAfterOnset) {
  for (const char* rw : {"dry", "wet"}) {
    const auto& r = cached(rw, "nsmcr");
    EXPECT_LT(r.max_slip_after_onset, r.lambda_p) << rw;
    EXPECT_GT(r.slip_efficiency, 0.9) << rw;
  }
}

TEST(NsmcrDryWet, WithinThreePercentOfTheOracle) {
  for (const char* rw : {"dry", "wet"}) {
    const auto& r = cached(rw, "nsmcr");
    EXPECT_LE(r.oracle_ratio, 1.03) << rw;
  }
}

TEST(Integration, HalvingThePlantSubStepChangesDistanceByLessThanATenthPercent) {
  for (const char* rw : {"dry", "wet"}) {
    auto a = run(rw, "nsmcr", 4);
    auto b = run(rw, "nsmcr", 8);
    EXPECT_LT(std::fabs(a.distance_m - b.distance_m) / a.distance_m, 1e-3) << rw;
  }
}

TEST(Integration, RunsAreDeterministic) {
  auto a = run("dry", "nsmcr");
  auto b = run("dry", "nsmcr");
  EXPECT_EQ(abs_hil::to_json(a), abs_hil::to_json(b));
}

TEST(Comparison, EveryAlgorithmStopsOnDryAndWet) {
  for (const char* rw : {"dry", "wet"})
    for (const char* alg : {"pid", "qlf", "blf", "bsmc", "nsmc", "nsmcf", "nsmcr"}) {
      const auto& r = cached(rw, alg);
      EXPECT_TRUE(r.stopped) << rw << " " << alg;
      EXPECT_LT(r.oracle_ratio, 1.1) << rw << " " << alg;
      EXPECT_LE(r.bus_load, 0.5) << rw << " " << alg;  // the message set's budget
    }
}

TEST(Record, CarriesEveryFieldOfTheContract) {
  std::string j = abs_hil::to_json(cached("dry", "nsmcr"));
  for (const char* k : {"scenario", "algorithm", "stopped", "distance_m", "stop_time_s", "oracle_distance_m",
                        "max_slip", "slip_rms_error", "slip_efficiency", "trigger_ratio", "chattering",
                        "bus_load", "locked_wheel_s", "transport", "mode"})
    EXPECT_NE(j.find(std::string("\"") + k + "\":"), std::string::npos) << k;
}

TEST(Config, UnknownAlgorithmAndRefusedGainsNameTheKey) {
  abs_plant::Scenario sc = abs_plant::load_scenario(kDir + "/dry.toml");
  try {
    abs_hil::bcu_params_from_scenario(sc, "nsmcx");
    FAIL() << "accepted an unknown algorithm";
  } catch (const abs_plant::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.algorithm"), std::string::npos);
  }
  sc.controller.numbers["c1"] = -1.0;
  try {
    abs_hil::bcu_params_from_scenario(sc, "nsmcr");
    FAIL() << "accepted c1 < 0";
  } catch (const abs_plant::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.c1"), std::string::npos);
  }
}
