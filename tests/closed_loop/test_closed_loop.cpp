// Plant + firmware in one process (abs-sim's loop), physics asserted
// (issue 3 targets; figures in docs/comparison.md).
#include <gtest/gtest.h>

#include <fstream>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>

#include "abs_hil/closed_loop.hpp"

namespace {

const std::string kDir = ABS_SCENARIO_DIR;

abs_hil::RunRecord run(const std::string& runway, const std::string& alg, int substeps = 0) {
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/" + runway + ".toml");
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

// The actuator bound is a lower bound: no algorithm stops shorter, on any
// Table 1 runway, and the bound is never shorter than the oracle
// (docs/performance.md "The actuator bound").
TEST(Comparison, NoAlgorithmStopsShorterThanTheActuatorBound) {
  for (const char* rw : {"dry", "wet", "icy"})
    for (const char* alg : {"pid", "qlf", "blf", "bsmc", "nsmc", "nsmcf", "nsmcr"}) {
      const auto& r = cached(rw, alg);
      EXPECT_GE(r.actuator_bound_distance_m, r.oracle_distance_m) << rw << " " << alg;
      EXPECT_GE(r.actuator_bound_ratio, 1.0) << rw << " " << alg;
      EXPECT_NEAR(r.actuator_bound_ratio * r.actuator_bound_distance_m, r.distance_m, 1e-9) << rw << " " << alg;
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
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/dry.toml");
  try {
    abs_hil::bcu_params_from_scenario(sc, "nsmcx");
    FAIL() << "accepted an unknown algorithm";
  } catch (const abs_hil::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.algorithm"), std::string::npos);
  }
  sc.controller.numbers["c1"] = -1.0;
  try {
    abs_hil::bcu_params_from_scenario(sc, "nsmcr");
    FAIL() << "accepted c1 < 0";
  } catch (const abs_hil::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.c1"), std::string::npos);
  }
}

// A parameter mismatch (issue 25): the BCU is told the plant's mass, brake
// gain and wheel radius times (1 + error); out of range is refused naming the key.
TEST(Config, AParameterMismatchIsWhatTheBcuIsTold) {
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/dry.toml");
  sc.controller.mass_error = 0.2;
  sc.controller.brake_gain_error = -0.2;
  sc.controller.wheel_radius_error = 0.05;
  const abs_bcu_params_t p = abs_hil::bcu_params_from_scenario(sc, "nsmcr");
  EXPECT_FLOAT_EQ(p.model.mass_kg, float(sc.aircraft.mass * 1.2));
  EXPECT_FLOAT_EQ(p.model.kb, float(sc.aircraft.kb * 0.8));
  EXPECT_FLOAT_EQ(p.model.wheel_radius_m, float(sc.aircraft.wheel_radius * 1.05));
  const std::string path = testing::TempDir() + "/mismatch.toml";
  for (const char* bad : {"mass_error = 0.3\n", "wheel_radius_error = -0.06\n"}) {
    std::ofstream(path) << "[controller]\n" << bad;
    try {
      (void)abs_hil::load_scenario(path);
      ADD_FAILURE() << bad << " accepted";
    } catch (const abs_hil::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("controller.") + std::string(bad).substr(0, std::string(bad).find(' '))),
                std::string::npos) << e.what();
    }
  }
}

namespace {
// Dry stop from 40 m/s: 10 MPa, released at 2 s (20 ms ramp), re-applied at 3 s.
abs_hil::Scenario released_at_two() {
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/dry.toml");
  sc.v0 = 40.0;
  sc.pilot.profile = {{0.0, 10e6}, {2.0, 10e6}, {2.02, 0.0}, {3.0, 0.0}, {3.02, 10e6}};
  return sc;
}
}  // namespace

TEST(Record, ReleaseTimeIsNullWhenThePedalIsNeverReleased) {
  const abs_hil::RunRecord& r = cached("dry", "nsmcr");
  EXPECT_TRUE(std::isnan(r.release_time_s));
  EXPECT_NE(abs_hil::to_json(r).find("\"release_time_s\": null,"), std::string::npos);
}

TEST(Record, ReleaseTimeFromZeroDemandToEveryBrakeBelowHalfAMegapascal) {
  const abs_hil::Scenario sc = released_at_two();
  // what the plant does, seen period by period, independently of the scorer
  double t_zero = -1.0, t_off = -1.0, p_at_zero = 0.0;
  abs_hil::RunOptions opt;
  opt.on_period = [&](const abs_hil::PeriodView& v) {
    double p = 0.0;
    for (int w = 0; w < sc.aircraft.n_wheels; ++w) p = std::max(p, v.st.wheel[w].P);
    if (t_zero < 0 && v.st.demand_pa <= 0.0) {
      t_zero = v.st.t;
      p_at_zero = p;
    }
    if (t_zero >= 0 && t_off < 0 && p < 0.5e6) t_off = v.st.t;
  };
  const abs_hil::RunRecord r = abs_hil::run_in_process(sc, opt);
  ASSERT_TRUE(r.stopped);
  EXPECT_NEAR(t_zero, 2.02, 1.001e-3);  // the first period at or after 2.02 s (t sums periods)
  EXPECT_GT(p_at_zero, 0.5e6);  // the brakes were on when the pedal reached zero
  ASSERT_GT(t_off, t_zero);
  EXPECT_NEAR(r.release_time_s, t_off - t_zero, 1e-9);
  EXPECT_LT(r.release_time_s, 0.98);  // before the re-apply
  char want[64];
  std::snprintf(want, sizeof want, "\"release_time_s\": %.10g,", r.release_time_s);
  EXPECT_NE(abs_hil::to_json(r).find(want), std::string::npos) << abs_hil::to_json(r);
}

TEST(Trace, CarriesThePedalDemandAfterTheAircraftColumns) {
  const abs_hil::Scenario sc = released_at_two();
  std::ostringstream trace;
  abs_hil::RunOptions opt;
  opt.trace = &trace;
  abs_hil::run_in_process(sc, opt);
  std::istringstream in(trace.str());
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line.rfind("t,V,s,ax,demand,caution,w0,", 0), 0u) << line.substr(0, 40);
  int rows = 0, zero_rows = 0;
  while (std::getline(in, line)) {
    double t = 0, V = 0, s = 0, ax = 0, demand = -1;
    int caution = -1;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%d,", &t, &V, &s, &ax, &demand, &caution), 6) << line;
    EXPECT_EQ(caution, 0) << "t = " << t << ": the caution in a stop without a fault";
    // t is printed to 0.1 ms, the demand ramps at most 5e8 Pa/s: 3e4 Pa of rounding
    EXPECT_NEAR(demand, abs_plant::pilot_demand(sc.pilot, t), 3e4) << "t = " << t;
    zero_rows += demand == 0.0;
    ++rows;
  }
  EXPECT_GT(rows, 3000);
  EXPECT_GE(zero_rows, 975);  // 2.02 s to 3.0 s released
}
