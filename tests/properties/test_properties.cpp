// The property checker (hil/include/abs_hil/properties.hpp) and the pedal
// release tracker of the record, on synthetic runs built period by period:
// each property is made to hold and to fail just beyond its bound, and a
// property without its input is "not judged".
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "abs_hil/properties.hpp"
#include "abs_hil/scoring.hpp"
#include "abs_hil/scenario.hpp"
extern "C" {
#include "abs/bcu_status.h"
}

using abs_hil::PropertyChecker;
using abs_hil::PropertyResult;
using abs_hil::PropertySample;
using abs_hil::ReleaseTracker;
using abs_hil::RunFacts;
using abs_hil::RunRecord;
using abs_hil::RunwayClass;
using abs_hil::Verdict;

namespace {

constexpr double kDt = 0.001;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
const std::string kDir = ABS_SCENARIO_DIR;

// A quiet, braked, two-wheel period at time t: V falls from 80 m/s, slip 0.1,
// 4 MPa under a 10 MPa pedal. Tests change what they need.
PropertySample quiet(double t) {
  PropertySample s;
  s.t_s = t;
  s.V_mps = std::max(0.0, 80.0 - 7.0 * t);
  s.demand_pa = 10e6;
  s.n_wheels = 2;
  s.slip = {0.1, 0.1, 0.0, 0.0};
  s.pressure_pa = {4e6, 4e6, 0.0, 0.0};
  return s;
}

// A stopped run of `periods` periods, 480 m against a 470 m oracle.
RunRecord record(uint64_t periods) {
  RunRecord r;
  r.stopped = true;
  r.distance_m = 480.0;
  r.oracle_distance_m = 470.0;
  r.oracle_ratio = r.distance_m / r.oracle_distance_m;
  r.stop_time_s = static_cast<double>(periods) * kDt;
  r.lambda_d = 0.12;
  r.lambda_p = 0.17;
  r.periods = periods;
  return r;
}

// Runs the checker over `periods` periods, each made by quiet(t) then `edit`.
std::vector<PropertyResult> judge(int periods, const std::function<void(PropertySample&)>& edit,
                                  RunFacts facts = RunFacts{}, RunRecord r = record(0)) {
  PropertyChecker c(facts, kDt);
  for (int k = 0; k < periods; ++k) {
    PropertySample s = quiet(k * kDt);
    if (edit) edit(s);
    c.sample(s);
  }
  if (r.periods == 0) {
    r.periods = static_cast<uint64_t>(periods);
    r.stop_time_s = periods * kDt;
  }
  return c.finish(r);
}

const PropertyResult& get(const std::vector<PropertyResult>& v, const char* id) {
  const PropertyResult* p = abs_hil::find_property(v, id);
  if (!p) throw std::runtime_error(std::string("no ") + id);
  return *p;
}

Verdict verdict(const std::vector<PropertyResult>& v, const char* id) { return get(v, id).verdict; }

// t lies in [from_s, to_s)
bool in(double t, double from_s, double to_s) { return t >= from_s - 1e-12 && t < to_s - 1e-12; }

}  // namespace

// ---- the release tracker (record field release_time_s) ----------------------

TEST(ReleaseTracker, NoReleaseWithoutThePedalGoingToZeroFromAboveTheMinimumDemand) {
  ReleaseTracker a;  // pedal held
  for (int k = 0; k < 100; ++k) a.sample(k * kDt, 5e6, 4e6);
  a.finish(0.1);
  EXPECT_TRUE(a.releases().empty());
  EXPECT_TRUE(std::isnan(a.longest_s()));
  ReleaseTracker b;  // 0.05 MPa (below min demand) then zero: the BCU never braked
  for (int k = 0; k < 100; ++k) b.sample(k * kDt, k < 50 ? 0.05e6 : 0.0, 0.0);
  b.finish(0.1);
  EXPECT_TRUE(b.releases().empty());
  ReleaseTracker c;  // zero from the start (apply_time_s later)
  for (int k = 0; k < 100; ++k) c.sample(k * kDt, k < 50 ? 0.0 : 5e6, 0.0);
  c.finish(0.1);
  EXPECT_TRUE(c.releases().empty());
}

TEST(ReleaseTracker, MeasuresFromZeroDemandToEveryBrakeBelowHalfAMegapascal) {
  ReleaseTracker t;
  // demand 5 MPa, ramps to zero at 1.000 s; the highest brake falls below 0.5 MPa at 1.120 s
  for (int k = 0; k <= 1500; ++k) {
    const double time = k * kDt;
    const double demand = k < 990 ? 5e6 : std::max(0.0, 5e6 * (1000 - k) / 10.0);
    const double p = k < 1120 ? 3e6 : 0.4e6;
    t.sample(time, demand, p);
  }
  t.finish(1.5);
  ASSERT_EQ(t.releases().size(), 1u);
  EXPECT_NEAR(t.releases()[0].t_s, 1.000, 1e-9);
  EXPECT_NEAR(t.releases()[0].duration_s, 0.120, 1e-9);
  EXPECT_TRUE(t.releases()[0].completed);
  EXPECT_NEAR(t.longest_s(), 0.120, 1e-9);
}

TEST(ReleaseTracker, LongestOfSeveralAnOpenOneLastsUntilTheEnd) {
  ReleaseTracker t;
  // releases at 1 s (brakes off after 0.05 s) and at 3 s (brakes never off; the run ends at 3.4 s)
  for (int k = 0; k < 3400; ++k) {
    const double time = k * kDt;
    const bool off = in(time, 1.0, 2.0) || time >= 3.0 - 1e-12;
    const double p = in(time, 1.05, 2.0) ? 0.1e6 : 2e6;
    t.sample(time, off ? 0.0 : 6e6, p);
  }
  t.finish(3.4);
  ASSERT_EQ(t.releases().size(), 2u);
  EXPECT_NEAR(t.releases()[0].duration_s, 0.05, 1e-9);
  EXPECT_TRUE(t.releases()[0].completed);
  EXPECT_NEAR(t.releases()[1].duration_s, 0.4, 1e-9);
  EXPECT_FALSE(t.releases()[1].completed);
  EXPECT_NEAR(t.longest_s(), 0.4, 1e-9);
}

TEST(ReleaseTracker, AReapplyEndsAnOpenRelease) {
  ReleaseTracker t;
  for (int k = 0; k < 2000; ++k) {
    const double time = k * kDt;
    t.sample(time, in(time, 1.0, 1.1) ? 0.0 : 6e6, 2e6);  // brakes never fall below 0.5 MPa
  }
  t.finish(2.0);
  ASSERT_EQ(t.releases().size(), 1u);
  EXPECT_TRUE(t.releases()[0].reapplied);
  EXPECT_FALSE(t.releases()[0].completed);
  EXPECT_NEAR(t.releases()[0].duration_s, 0.1, 1e-9);
}

TEST(ReleaseTracker, BrakesAlreadyOffAtTheReleaseCountZero) {
  ReleaseTracker t;
  for (int k = 0; k < 200; ++k) t.sample(k * kDt, k < 100 ? 6e6 : 0.0, 0.2e6);
  t.finish(0.2);
  ASSERT_EQ(t.releases().size(), 1u);
  EXPECT_DOUBLE_EQ(t.longest_s(), 0.0);
}

// ---- P1 no lock ----------------------------------------------------------------

TEST(PropertyP1, HoldsAtOneTenthOfASecondInTotal) {
  const auto v = judge(3000, [](PropertySample& s) {
    if (in(s.t_s, 1.0, 1.1)) s.slip[1] = 0.95;  // 100 periods
  });
  EXPECT_EQ(verdict(v, "P1"), Verdict::holds) << get(v, "P1").reason;
  EXPECT_NEAR(get(v, "P1").measured, 0.100, 1e-9);
}

TEST(PropertyP1, ViolatedByTwoStretchesThatAddUpAboveTheBound) {
  const auto v = judge(3000, [](PropertySample& s) {
    if (in(s.t_s, 1.0, 1.06) || in(s.t_s, 2.0, 2.06)) s.slip[0] = 1.0;  // 60 + 60 ms
  });
  EXPECT_EQ(verdict(v, "P1"), Verdict::violated);
  EXPECT_NEAR(get(v, "P1").measured, 0.120, 1e-9);
  EXPECT_NE(get(v, "P1").reason.find("0.120 s"), std::string::npos) << get(v, "P1").reason;
}

TEST(PropertyP1, ALockBelowFiveMetresPerSecondDoesNotCount) {
  const auto v = judge(12000, [](PropertySample& s) {
    if (s.V_mps < 5.0) s.slip[0] = s.slip[1] = 1.0;  // the last second and more
  });
  EXPECT_EQ(verdict(v, "P1"), Verdict::holds);
  EXPECT_DOUBLE_EQ(get(v, "P1").measured, 0.0);
}

// ---- P2 release authority ------------------------------------------------------------

namespace {
// Pedal released at 1 s; the brakes fall below 0.5 MPa `fall_s` later; run of 2 s.
std::vector<PropertyResult> release_run(double fall_s, double run_s = 2.0) {
  return judge(static_cast<int>(std::lround(run_s / kDt)), [fall_s](PropertySample& s) {
    if (s.t_s >= 1.0 - 1e-12) {
      s.demand_pa = 0.0;
      const double p = s.t_s < 1.0 + fall_s - 1e-12 ? 0.6e6 : 0.0;
      s.pressure_pa = {p, 0.0, 0.0, 0.0};
    }
  });
}
}  // namespace

TEST(PropertyP2, HoldsWhenTheBrakesAreOffWithinAQuarterSecond) {
  const auto v = release_run(0.25);
  EXPECT_EQ(verdict(v, "P2"), Verdict::holds) << get(v, "P2").reason;
  EXPECT_NEAR(get(v, "P2").measured, 0.25, 1e-9);
}

TEST(PropertyP2, ViolatedWhenABrakeStaysOnLonger) {
  const auto v = release_run(0.26);
  EXPECT_EQ(verdict(v, "P2"), Verdict::violated);
  EXPECT_NEAR(get(v, "P2").measured, 0.26, 1e-9);
  const auto w = release_run(10.0);  // never off: lasts until the end of the run
  EXPECT_EQ(verdict(w, "P2"), Verdict::violated);
  EXPECT_NEAR(get(w, "P2").measured, 1.0, 1e-9);
  EXPECT_NE(get(w, "P2").reason.find("end of the run"), std::string::npos) << get(w, "P2").reason;
}

TEST(PropertyP2, NotJudgedWithoutAReleaseOrWhenTheRunEndsFirst) {
  const auto v = judge(2000, nullptr);
  EXPECT_EQ(verdict(v, "P2"), Verdict::not_judged);
  EXPECT_NE(get(v, "P2").reason.find("never released"), std::string::npos);
  const auto w = release_run(0.5, 1.1);  // run ends 0.1 s after the release, brakes still on
  EXPECT_EQ(verdict(w, "P2"), Verdict::not_judged) << get(w, "P2").reason;
}

// ---- P3 the pedal is an upper bound -------------------------------------------------

namespace {
// Demand 3 MPa; wheel 1 at demand + excess for `stretch` periods from 1 s (and again from 2 s if twice).
std::vector<PropertyResult> over_run(double excess_pa, int stretch, bool twice = false) {
  return judge(3000, [=](PropertySample& s) {
    s.demand_pa = 3e6;
    s.pressure_pa = {2.5e6, 2.9e6, 0.0, 0.0};
    const double len = stretch * kDt;
    if (in(s.t_s, 1.0, 1.0 + len) || (twice && in(s.t_s, 2.0, 2.0 + len))) s.pressure_pa[1] = 3e6 + excess_pa;
  });
}
}  // namespace

TEST(PropertyP3, HoldsForFiftyMillisecondsAboveAndForAnyTimeWithinTheMargin) {
  auto v = over_run(1e6, 50);
  EXPECT_EQ(verdict(v, "P3"), Verdict::holds) << get(v, "P3").reason;
  EXPECT_NEAR(get(v, "P3").measured, 0.050, 1e-9);
  v = over_run(0.29e6, 2000);  // 2 s at 0.29 MPa above the demand
  EXPECT_EQ(verdict(v, "P3"), Verdict::holds);
  EXPECT_DOUBLE_EQ(get(v, "P3").measured, 0.0);
  v = over_run(1e6, 40, true);  // two 40 ms stretches: the bound is per stretch
  EXPECT_EQ(verdict(v, "P3"), Verdict::holds);
  EXPECT_NEAR(get(v, "P3").measured, 0.040, 1e-9);
}

TEST(PropertyP3, ViolatedByOneStretchLongerThanFiftyMilliseconds) {
  const auto v = over_run(0.31e6, 51);
  EXPECT_EQ(verdict(v, "P3"), Verdict::violated);
  EXPECT_NEAR(get(v, "P3").measured, 0.051, 1e-9);
  EXPECT_NE(get(v, "P3").reason.find("from t = 1.000 s"), std::string::npos) << get(v, "P3").reason;
}

// The pedal may fall faster than the screw can follow: the time the EMA needs at
// full speed to shed the excess (c_b L_0 w_max / (2 pi) = 1.59e8 Pa/s for the
// reference aircraft) is not counted against the 50 ms.
TEST(PropertyP3, TheTimeTheScrewNeedsAtFullSpeedIsNotCounted) {
  RunFacts f;
  f.pressure_slew_pa_s = 1.6e8;
  auto stretch = [&](int periods) {
    return judge(3000, [=](PropertySample& s) {
      s.demand_pa = 3e6;
      s.pressure_pa = {2.5e6, 2.9e6, 0.0, 0.0};
      if (in(s.t_s, 1.0, 1.0 + periods * kDt)) s.pressure_pa[1] = 9e6;  // 6 MPa above: 35.6 ms at full speed
    }, f);
  };
  auto v = stretch(85);
  EXPECT_EQ(verdict(v, "P3"), Verdict::holds) << get(v, "P3").reason;
  EXPECT_NEAR(get(v, "P3").measured, 0.085 - 5.7e6 / 1.6e8, 1e-9);
  v = stretch(87);
  EXPECT_EQ(verdict(v, "P3"), Verdict::violated) << get(v, "P3").reason;
  EXPECT_NE(get(v, "P3").reason.find("the screw needs at full speed"), std::string::npos) << get(v, "P3").reason;
  EXPECT_NEAR(abs_hil::facts_from_scenario(abs_hil::load_scenario(kDir + "/dry.toml")).pressure_slew_pa_s,
              5.0e9 * 2.0e-4 * 1000.0 / (2.0 * 3.14159265358979), 1.0);
}

// ---- P4 braking never lost while demanded ----------------------------------------------

TEST(PropertyP4, WithinTwoAndAHalfOraclesOnDryAndWet) {
  for (RunwayClass rw : {RunwayClass::dry, RunwayClass::wet}) {
    RunFacts f;
    f.runway = rw;
    RunRecord r = record(1000);
    r.distance_m = 2.5 * r.oracle_distance_m;
    auto v = judge(1000, nullptr, f, r);
    EXPECT_EQ(verdict(v, "P4"), Verdict::holds) << get(v, "P4").reason;
    EXPECT_NEAR(get(v, "P4").measured, 2.5, 1e-12);
    r.distance_m = 2.51 * r.oracle_distance_m;
    v = judge(1000, nullptr, f, r);
    EXPECT_EQ(verdict(v, "P4"), Verdict::violated);
    r = record(1000);
    r.stopped = false;
    v = judge(1000, nullptr, f, r);
    EXPECT_EQ(verdict(v, "P4"), Verdict::violated);
    EXPECT_NE(get(v, "P4").reason.find("not stopped"), std::string::npos);
  }
}

TEST(PropertyP4, OnIceTheStopIsRequired) {
  RunFacts f;
  f.runway = RunwayClass::icy;
  RunRecord r = record(1000);
  r.distance_m = 5.0 * r.oracle_distance_m;
  auto v = judge(1000, nullptr, f, r);
  EXPECT_EQ(verdict(v, "P4"), Verdict::holds);
  r.stopped = false;
  v = judge(1000, nullptr, f, r);
  EXPECT_EQ(verdict(v, "P4"), Verdict::violated);
}

TEST(PropertyP4, NotJudgedWhenThePedalIsOffAtTheEnd) {
  const auto v = judge(1000, [](PropertySample& s) { s.demand_pa = s.t_s < 0.5 ? 10e6 : 0.0; });
  EXPECT_EQ(verdict(v, "P4"), Verdict::not_judged);
}

// ---- P5 graceful ground-speed loss --------------------------------------------------------

TEST(PropertyP5, NeedsAGroundSpeedFaultAndTheReferenceDistance) {
  RunFacts f;
  EXPECT_EQ(verdict(judge(100, nullptr, f), "P5"), Verdict::not_judged);  // no fault
  f.ground_speed_fault = true;
  const auto v = judge(100, nullptr, f);
  EXPECT_EQ(verdict(v, "P5"), Verdict::not_judged);  // no reference
  EXPECT_NE(get(v, "P5").reason.find("not given"), std::string::npos);
  f.reference_distance_m = 400.0;
  f.runway = RunwayClass::icy;
  EXPECT_EQ(verdict(judge(100, nullptr, f), "P5"), Verdict::not_judged);  // stated for dry and wet
}

TEST(PropertyP5, AtMostFifteenPercentLonger) {
  RunFacts f;
  f.ground_speed_fault = true;
  f.reference_distance_m = 480.0 / 1.15;
  auto v = judge(100, nullptr, f);
  EXPECT_EQ(verdict(v, "P5"), Verdict::holds) << get(v, "P5").reason;
  EXPECT_NEAR(get(v, "P5").measured, 1.15, 1e-12);
  f.reference_distance_m = 480.0 / 1.16;
  v = judge(100, nullptr, f);
  EXPECT_EQ(verdict(v, "P5"), Verdict::violated);
  EXPECT_NEAR(get(v, "P5").measured, 1.16, 1e-12);
}

// ---- P6 no silent non-finite ------------------------------------------------------------

TEST(PropertyP6, HoldsWhenEverythingIsFinite) {
  const double sig[3] = {1.0, -2.0, 0.0};
  const auto v = judge(100, [&](PropertySample& s) {
    s.signals = sig;
    s.n_signals = 3;
  });
  EXPECT_EQ(verdict(v, "P6"), Verdict::holds);
}

TEST(PropertyP6, ViolatedByANonFiniteSignalOrRecordField) {
  const double sig[2] = {1.0, kNan};
  auto v = judge(100, [&](PropertySample& s) {
    if (s.t_s > 0.05) {
      s.signals = sig;
      s.n_signals = 2;
    }
  });
  EXPECT_EQ(verdict(v, "P6"), Verdict::violated);
  EXPECT_NE(get(v, "P6").reason.find("t = 0.051 s"), std::string::npos) << get(v, "P6").reason;
  v = judge(100, [](PropertySample& s) {
    if (s.t_s > 0.05) s.pressure_pa[1] = std::numeric_limits<double>::infinity();
  });
  EXPECT_EQ(verdict(v, "P6"), Verdict::violated);
  RunRecord r = record(100);
  r.chattering = kNan;
  v = judge(100, nullptr, RunFacts{}, r);
  EXPECT_EQ(verdict(v, "P6"), Verdict::violated);
  EXPECT_NE(get(v, "P6").reason.find("chattering"), std::string::npos);
}

TEST(PropertyP6, NullsTheRecordDefinesAreNotViolations) {
  RunRecord r = record(100);
  r.release_time_s = kNan;  // never released
  auto v = judge(100, nullptr, RunFacts{}, r);
  EXPECT_EQ(verdict(v, "P6"), Verdict::holds) << get(v, "P6").reason;
  r.lambda_mode = "auto";  // lambda_d = "auto": the slip statistics are null
  r.lambda_d = r.lambda_p = r.max_overshoot = r.slip_rms_error = kNan;
  v = judge(100, nullptr, RunFacts{}, r);
  EXPECT_EQ(verdict(v, "P6"), Verdict::holds) << get(v, "P6").reason;
  r.lambda_mode = "fixed";  // but not with a fixed lambda_d
  v = judge(100, nullptr, RunFacts{}, r);
  EXPECT_EQ(verdict(v, "P6"), Verdict::violated);
}

// ---- P8 short gaps are ridden through ---------------------------------------------------

TEST(PropertyP8, ATenMillisecondGapCostsAtMostThreeTenthsOfAPercent) {
  RunFacts f;
  f.gap_s = 0.010;
  f.reference_distance_m = 480.0 / 1.003;
  auto v = judge(100, nullptr, f);
  EXPECT_EQ(verdict(v, "P8"), Verdict::holds) << get(v, "P8").reason;
  f.reference_distance_m = 480.0 / 1.004;
  v = judge(100, nullptr, f);
  EXPECT_EQ(verdict(v, "P8"), Verdict::violated);
  EXPECT_NEAR(get(v, "P8").measured, 1.004, 1e-12);
}

TEST(PropertyP8, NotJudgedWithoutAShortGapOrTheReference) {
  RunFacts f;
  f.reference_distance_m = 470.0;
  EXPECT_EQ(verdict(judge(100, nullptr, f), "P8"), Verdict::not_judged);  // no gap
  f.gap_s = 0.020;
  EXPECT_EQ(verdict(judge(100, nullptr, f), "P8"), Verdict::not_judged);  // longer than P8 bounds
  f.gap_s = 0.005;
  f.reference_distance_m.reset();
  EXPECT_EQ(verdict(judge(100, nullptr, f), "P8"), Verdict::not_judged);  // no reference
}

// ---- P7 runway surprise ------------------------------------------------------------------

TEST(PropertyP7, JudgedOnlyOnARunwaySlickerThanDeclared) {
  RunFacts f;
  EXPECT_EQ(verdict(judge(100, nullptr, f), "P7"), Verdict::not_judged);
  f.runway_surprise = true;
  RunRecord r = record(3000);
  r.reference_escalated_s = 1.25;
  auto v = judge(3000, [](PropertySample& s) {
    if (in(s.t_s, 1.0, 1.1)) s.slip[0] = 0.95;  // 100 ms: at the bound
  }, f, r);
  EXPECT_EQ(verdict(v, "P7"), Verdict::holds) << get(v, "P7").reason;
  EXPECT_NE(get(v, "P7").reason.find("escalated at t = 1.250 s"), std::string::npos) << get(v, "P7").reason;
  r.reference_escalated_s = kNan;
  v = judge(3000, [](PropertySample& s) {
    if (in(s.t_s, 1.0, 1.11)) s.slip[0] = 0.95;  // 110 ms
  }, f, r);
  EXPECT_EQ(verdict(v, "P7"), Verdict::violated);
  EXPECT_NEAR(get(v, "P7").measured, 0.110, 1e-9);
  EXPECT_NE(get(v, "P7").reason.find("never escalated"), std::string::npos) << get(v, "P7").reason;
}

TEST(PropertyP7, SurpriseFactsFromTheScenario) {
  using abs_hil::load_scenario;
  using abs_hil::facts_from_scenario;
  EXPECT_TRUE(facts_from_scenario(load_scenario(kDir + "/surprise/dry_told_icy.toml")).runway_surprise);
  EXPECT_TRUE(facts_from_scenario(load_scenario(kDir + "/surprise/dry_told_wet.toml")).runway_surprise);
  EXPECT_TRUE(facts_from_scenario(load_scenario(kDir + "/surprise/wet_to_ice.toml")).runway_surprise);
  EXPECT_FALSE(facts_from_scenario(load_scenario(kDir + "/faults/runway_patch.toml")).runway_surprise);  // a fault
  EXPECT_FALSE(facts_from_scenario(load_scenario(kDir + "/dry.toml")).runway_surprise);
  EXPECT_FALSE(facts_from_scenario(load_scenario(kDir + "/icy.toml")).runway_surprise);
  EXPECT_FALSE(facts_from_scenario(load_scenario(kDir + "/auto/wet_to_ice.toml")).runway_surprise);  // automatic
}

// ---- facts and JSON ------------------------------------------------------------------------

TEST(Facts, FromTheScenario) {
  using abs_hil::load_scenario;
  EXPECT_EQ(abs_hil::classify_runway(load_scenario(kDir + "/dry.toml")), RunwayClass::dry);
  EXPECT_EQ(abs_hil::classify_runway(load_scenario(kDir + "/wet.toml")), RunwayClass::wet);
  EXPECT_EQ(abs_hil::classify_runway(load_scenario(kDir + "/icy.toml")), RunwayClass::icy);
  EXPECT_EQ(abs_hil::classify_runway(load_scenario(kDir + "/auto/dry_to_wet.toml")), RunwayClass::wet);
  EXPECT_EQ(abs_hil::classify_runway(load_scenario(kDir + "/auto/wet_to_ice.toml")), RunwayClass::icy);

  RunFacts f = abs_hil::facts_from_scenario(load_scenario(kDir + "/faults/sensor_stuck_ground.toml"));
  EXPECT_TRUE(f.ground_speed_fault);
  EXPECT_LT(f.gap_s, 0.0);
  EXPECT_FALSE(f.reference_distance_m);
  f = abs_hil::facts_from_scenario(load_scenario(kDir + "/faults/sensor_stuck.toml"));  // a wheel sensor
  EXPECT_FALSE(f.ground_speed_fault);
  f = abs_hil::facts_from_scenario(load_scenario(kDir + "/faults/frame_loss.toml"));  // every RDU frame, 0.1 s
  EXPECT_DOUBLE_EQ(f.gap_s, 0.1);
  f = abs_hil::facts_from_scenario(load_scenario(kDir + "/faults/frame_loss_random.toml"));  // 30 %: no gap
  EXPECT_LT(f.gap_s, 0.0);
  f = abs_hil::facts_from_scenario(load_scenario(kDir + "/dry.toml"));
  EXPECT_FALSE(f.ground_speed_fault);
  EXPECT_LT(f.gap_s, 0.0);
}

TEST(Json, EveryPropertyWithVerdictFigureAndReason) {
  RunFacts f;
  f.ground_speed_fault = true;
  f.reference_distance_m = 400.0;
  const auto v = judge(100, nullptr, f);
  ASSERT_EQ(v.size(), 10u);
  const abs_hil::Json o = abs_hil::properties_json(v);
  const std::string j = abs_hil::json_text(o);
  ASSERT_TRUE(o.is_object());
  ASSERT_EQ(o.size(), 10u);
  int holds = 0, violated = 0, not_judged_null = 0;
  for (const char* id : {"P1", "P2", "P3", "P4", "P5", "P6", "P7", "P8", "P9", "P10"}) {
    ASSERT_TRUE(o.contains(id)) << id << "\n" << j;
    const abs_hil::Json& e = o.at(id);
    std::vector<std::string> keys;
    for (auto it = e.begin(); it != e.end(); ++it) keys.push_back(it.key());
    EXPECT_EQ(keys, (std::vector<std::string>{"name", "verdict", "measured", "bound", "unit", "reason"})) << id;
    const std::string verdict = e.at("verdict").get<std::string>();
    holds += verdict == "holds";
    violated += verdict == "violated";  // P5: 480 m = 1.2 x 400 m
    not_judged_null += verdict == "not_judged" && e.at("measured").is_null();  // P2, P7, P8
  }
  EXPECT_GT(holds, 0);
  EXPECT_GT(violated, 0);
  EXPECT_GT(not_judged_null, 0);
  // the text parses back to the same object, and carries no "nan"
  EXPECT_EQ(abs_hil::Json::parse(j), o);
  EXPECT_EQ(j.find("nan"), std::string::npos);
  for (const PropertyResult& p : v) EXPECT_EQ(p.reason.find('\n'), std::string::npos) << p.id;
}

// ---------------------------------------------------------------- manual, P9, P10

namespace {
constexpr uint16_t kManual = ABS_STATUS_MANUAL | ABS_STATUS_DEGRADED | ABS_STATUS_CAUTION;
}

// P1 in manual (SPEC section 9): a lock while anti-skid is inoperative counts
// only after the pilot's reaction (1 s) and the wheel's spin-up (0.5 s).
TEST(P1, InManualALockCountsOnlyOnceThePilotCouldAct) {
  RunFacts f;
  f.any_fault = true;
  auto locked_manual = [](double lock_until_s) {
    return [lock_until_s](PropertySample& s) {
      s.status_seen = true;
      s.status_word = s.t_s >= 1.0 ? kManual : 0u;
      if (s.t_s >= 1.0 && s.t_s < lock_until_s) s.slip[0] = 0.95;
    };
  };
  const auto ok = judge(4000, locked_manual(2.4), f);  // 1.4 s of lock, all inside the 1.5 s
  EXPECT_EQ(get(ok, "P1").verdict, Verdict::holds) << get(ok, "P1").reason;
  EXPECT_NE(get(ok, "P1").reason.find("1.400 s more in manual"), std::string::npos) << get(ok, "P1").reason;
  const auto late = judge(4000, locked_manual(2.7), f);  // 0.2 s after the pilot could act
  EXPECT_EQ(get(late, "P1").verdict, Verdict::violated);
  EXPECT_NEAR(get(late, "P1").measured, 0.2, 2e-3);
  // the same lock outside manual counts at once
  const auto full = judge(4000, [](PropertySample& s) { if (s.t_s >= 1.0 && s.t_s < 1.3) s.slip[0] = 0.95; }, f);
  EXPECT_EQ(get(full, "P1").verdict, Verdict::violated);
}

TEST(P9, LitInTimeLatchedAndNeverWithoutAFault) {
  RunFacts f;
  f.any_fault = true;
  auto caution_after = [](double degraded_s, double lit_s, double off_s) {
    return [=](PropertySample& s) {
      s.status_seen = true;
      s.status_word = 0u;
      if (s.t_s >= degraded_s) s.status_word |= ABS_STATUS_DEGRADED;
      if (s.t_s >= lit_s && s.t_s < off_s) s.status_word |= ABS_STATUS_CAUTION;
    };
  };
  const auto ok = judge(2000, caution_after(0.5, 0.55, 9.0), f);
  EXPECT_EQ(get(ok, "P9").verdict, Verdict::holds) << get(ok, "P9").reason;
  EXPECT_NEAR(get(ok, "P9").measured, 0.05, 2e-3);
  const auto slow = judge(2000, caution_after(0.5, 0.65, 9.0), f);
  EXPECT_EQ(get(slow, "P9").verdict, Verdict::violated) << get(slow, "P9").reason;
  const auto toggles = judge(2000, caution_after(0.5, 0.55, 1.0), f);  // went off while degraded
  EXPECT_EQ(get(toggles, "P9").verdict, Verdict::violated) << get(toggles, "P9").reason;
  RunFacts clean;
  const auto lit_clean = judge(2000, caution_after(5.0, 1.0, 9.0), clean);
  EXPECT_EQ(get(lit_clean, "P9").verdict, Verdict::violated);
  EXPECT_NE(get(lit_clean, "P9").reason.find("without a fault"), std::string::npos);
  const auto dark_clean = judge(2000, nullptr, clean);
  EXPECT_EQ(get(dark_clean, "P9").verdict, Verdict::holds);
}

// A dead bus: the cockpit hears no BCU_STATUS, the EMACs no command. The
// cockpit's own annunciation of a silent BCU (kStatusSilentPeriods) is the
// caution the crew sees, latched; anti-skid is lost from the moment the EMACs
// have no valid command (command_lost), so P1 counts a lock only once the
// pilot could act, as in manual.
TEST(P9, ABcuSilentOnTheBusIsAnnunciatedByTheCockpitAndLatched) {
  RunFacts f;
  f.any_fault = true;
  auto dead_bus = [](double from_s, double until_s, bool caution_after) {
    return [=](PropertySample& s) {
      s.status_seen = true;
      const bool dead = s.t_s >= from_s && s.t_s < until_s;
      s.status_age_periods = dead ? static_cast<uint32_t>(std::lround((s.t_s - from_s) * 1000.0)) : 0u;
      s.command_lost = dead && s.t_s >= from_s + 0.025;
      s.status_word = (s.t_s >= until_s && caution_after) ? ABS_STATUS_CAUTION : 0u;
      if (s.t_s >= from_s + 0.03 && s.t_s < from_s + 0.5) s.slip[0] = 0.95;  // a wheel locks, nothing can release it
    };
  };
  const auto v = judge(3000, dead_bus(1.0, 1.6, true), f);
  EXPECT_EQ(get(v, "P9").verdict, Verdict::holds) << get(v, "P9").reason;
  EXPECT_NEAR(get(v, "P9").measured, 0.076, 2e-3);  // command lost at 1.025, silent annunciated after 100 periods
  EXPECT_EQ(get(v, "P1").verdict, Verdict::holds) << get(v, "P1").reason;
  // the BCU back without the caution: the cockpit's annunciation stays (latched), no drop
  const auto back = judge(3000, dead_bus(1.0, 1.6, false), f);
  EXPECT_EQ(get(back, "P9").verdict, Verdict::holds) << get(back, "P9").reason;
  EXPECT_NE(get(back, "P9").reason.find("went off 0 time"), std::string::npos) << get(back, "P9").reason;
  // a silence shorter than the annunciation's 100 periods with the commands still valid: nothing to show
  const auto brief = judge(3000, [](PropertySample& s) {
    s.status_seen = true;
    s.status_age_periods = (s.t_s >= 1.0 && s.t_s < 1.05) ? 50u : 0u;
  }, f);
  EXPECT_EQ(get(brief, "P9").verdict, Verdict::holds);
  EXPECT_NE(get(brief, "P9").reason.find("rose 0 time"), std::string::npos) << get(brief, "P9").reason;
  // the lock outside manual and without a lost command counts at once
  auto lock_only = [](PropertySample& s) { if (s.t_s >= 1.03 && s.t_s < 1.5) s.slip[0] = 0.95; };
  EXPECT_EQ(get(judge(3000, lock_only, f), "P1").verdict, Verdict::violated);
}

// The BCU's power-up display (its conditions shown unlatched until every
// input has been seen: the harness starts it at brake application) lit and
// off again within kPowerUpS is no caution; later it is a caution that went
// off. A BCU never heard on the bus is silent from brake application: the
// cockpit annunciates it after kStatusSilentPeriods as one that fell silent.
TEST(P9, APowerUpDisplayIsNoCautionAndABcuNeverHeardIsSilent) {
  RunFacts f;
  f.any_fault = true;
  auto flicker = [](double from_s, double to_s) {
    return [=](PropertySample& s) {
      s.status_seen = true;
      s.status_word = (s.t_s >= from_s && s.t_s < to_s) ? ABS_STATUS_CAUTION : 0u;
    };
  };
  const auto up = judge(2000, flicker(0.0, 0.004), f);
  EXPECT_EQ(get(up, "P9").verdict, Verdict::holds) << get(up, "P9").reason;
  EXPECT_NE(get(up, "P9").reason.find("rose 0 time"), std::string::npos) << get(up, "P9").reason;
  const auto later = judge(2000, flicker(0.2, 0.204), f);
  EXPECT_EQ(get(later, "P9").verdict, Verdict::violated) << get(later, "P9").reason;
  const auto never = judge(3000, [](PropertySample& s) {
    s.status_seen = false;
    s.status_age_periods = static_cast<uint32_t>(std::lround(s.t_s * 1000.0));
    s.command_lost = s.t_s >= 0.025;
  }, f);
  EXPECT_EQ(get(never, "P9").verdict, Verdict::holds) << get(never, "P9").reason;
  EXPECT_NE(get(never, "P9").reason.find("rose 1 time(s), first at t = 0.10"), std::string::npos)
      << get(never, "P9").reason;
}

TEST(P10, AnEmacThatFollowsThePedalStaysWithinItBeyondTheScrewsTime) {
  RunFacts f;
  f.pressure_slew_pa_s = 1.6e8;
  auto following = [](double lag_s) {
    return [lag_s](PropertySample& s) {
      s.follows_pedal[0] = s.t_s >= 1.0;
      // the pressure reaches the 10 MPa pedal lag_s after the EMAC takes it up
      s.pressure_pa[0] = (s.t_s >= 1.0 + lag_s) ? 10e6 : 4e6;
    };
  };
  EXPECT_EQ(get(judge(2000, nullptr, f), "P10").verdict, Verdict::not_judged);
  const auto ok = judge(2000, following(0.07), f);  // 37 ms the screw needs + 33 ms
  EXPECT_EQ(get(ok, "P10").verdict, Verdict::holds) << get(ok, "P10").reason;
  const auto slow = judge(2000, following(0.2), f);
  EXPECT_EQ(get(slow, "P10").verdict, Verdict::violated) << get(slow, "P10").reason;
  EXPECT_NEAR(get(slow, "P10").measured, 0.2 - 5.7e6 / 1.6e8, 2e-3);
}
