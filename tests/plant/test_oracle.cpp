// Oracle (every main wheel at the runway's peak friction): distances against a
// closed-form hand estimate and the SPEC's desired-slip figures.
#include <gtest/gtest.h>

#include <cmath>

#include "abs_plant/oracle.hpp"
#include "abs_plant/plant.hpp"
#include "abs_hil/scenario.hpp"

using namespace abs_plant;
using namespace abs_hil;  // the scenario loader (hil/include/abs_hil/scenario.hpp)

namespace {

Scenario shipped(const char* name) { return load_scenario(std::string(ABS_SCENARIO_DIR) + "/" + name + ".toml"); }

// Hand estimate. With every wheel at friction mu the main-wheel load is a fixed
// share k of the weight left after lift, N_m = k W' (thrust moment aside), so the
// retarding force is A + B V^2 with
//   e = n mu k + mu_r (1 - n k),  A = e m g - T,  B = 0.5 rho (Cx Sx - e Cy Sy)
// and V dV/ds = -(A + B V^2) / m integrates to s = m / (2B) ln((A + B V0^2) / (A + B Vs^2)).
// Thrust is taken constant at its value near 50 m/s.
double hand_distance(const AircraftParams& p, double mu, double v0) {
  const double n = p.n_wheels;
  const double den = n * (p.a + p.b - p.mu_r * p.hc) + p.hc * n * mu;
  const double k = (p.b - p.mu_r * p.hc) / den;
  const double e = n * mu * k + p.mu_r * (1 - n * k);
  const double T = p.ti + p.kt * 0.6 * v0;
  const double A = e * p.mass * p.g - T - n * (mu - p.mu_r) * T * p.ht / den;
  const double B = 0.5 * p.rho * (p.cx * p.sx - e * p.cy * p.sy);
  const double vs = p.stop_speed;
  return p.mass / (2 * B) * std::log((A + B * v0 * v0) / (A + B * vs * vs));
}

}  // namespace

TEST(plant_oracle, DryShorterThanDesiredSlipFigureAndPlausible) {
  const Scenario sc = shipped("dry");
  const OracleResult r = oracle_run(sc);
  ASSERT_TRUE(r.stopped);
  const double hand = hand_distance(sc.aircraft, 1.170, sc.v0);  // about 480 m
  EXPECT_NEAR(r.distance_m / hand, 1.0, 0.02) << r.distance_m << " vs " << hand;
  EXPECT_LT(r.distance_m, 485.0);  // SPEC: ~485 m at the desired slip 0.12
  EXPECT_GT(r.distance_m, 440.0);
  EXPECT_GT(r.time_s, 10.0);
  EXPECT_LT(r.time_s, 12.0);
  EXPECT_DOUBLE_EQ(oracle_distance(sc), r.distance_m);
}

TEST(plant_oracle, WetShorterThanDesiredSlipFigureAndPlausible) {
  const Scenario sc = shipped("wet");
  const OracleResult r = oracle_run(sc);
  ASSERT_TRUE(r.stopped);
  const double hand = hand_distance(sc.aircraft, 0.8013, sc.v0);  // about 641 m
  EXPECT_NEAR(r.distance_m / hand, 1.0, 0.02) << r.distance_m << " vs " << hand;
  EXPECT_LT(r.distance_m, 640.0);  // SPEC: ~640 m at the desired slip 0.10
  EXPECT_GT(r.distance_m, 590.0);
  EXPECT_GT(r.time_s, 14.0);
  EXPECT_LT(r.time_s, 16.0);
}

TEST(plant_oracle, IcyAboutFiveKilometres) {
  const Scenario sc = shipped("icy");
  const OracleResult r = oracle_run(sc);
  ASSERT_TRUE(r.stopped);
  // The constant-thrust estimate is cruder over a 150 s run.
  EXPECT_NEAR(r.distance_m / hand_distance(sc.aircraft, 0.05, sc.v0), 1.0, 0.05);
  EXPECT_GT(r.distance_m, 4500.0);  // SPEC: ~5 km, ~150 s
  EXPECT_LT(r.distance_m, 5500.0);
  EXPECT_GT(r.time_s, 140.0);
  EXPECT_LT(r.time_s, 170.0);
}

TEST(plant_oracle, BeatsAnyFixedSlip) {
  // Holding any fixed slip cannot beat holding the peak.
  Scenario sc = shipped("dry");
  const double peak = oracle_distance(sc);
  for (double mu_fixed : {sc.runway[0].tyre.mu(0.12), sc.runway[0].tyre.mu(0.30)}) {
    Scenario flat = sc;
    flat.runway[0].tyre = TyreModel::make_burckhardt(mu_fixed, 1e6, 0.0);  // mu = mu_fixed for any slip
    EXPECT_GT(oracle_distance(flat), peak);
  }
}

TEST(plant_oracle, FollowsRunwaySegments) {
  Scenario sc = shipped("dry");
  const double dry = oracle_distance(sc);
  RunwaySegment wet;
  wet.from_m = 200.0;
  wet.tyre = TyreModel::make_burckhardt(0.857, 33.822, 0.347);
  sc.runway.push_back(wet);
  const double mixed = oracle_distance(sc);
  EXPECT_GT(mixed, dry);
  EXPECT_LT(mixed, oracle_distance(shipped("wet")));
}

TEST(plant_oracle, StepSizeIndependent) {
  Scenario sc = shipped("dry");
  const double d4 = oracle_distance(sc);
  sc.simulation.substeps = 1;
  sc.simulation.bcu_period_s = 0.01;
  EXPECT_NEAR(oracle_distance(sc) / d4, 1.0, 1e-4);
}

TEST(plant_oracle, UnstoppedWithinTmax) {
  Scenario sc = shipped("icy");
  sc.t_max = 20.0;
  const OracleResult r = oracle_run(sc);
  EXPECT_FALSE(r.stopped);
  EXPECT_NEAR(r.time_s, 20.0, 0.002);
}

// The actuator bound (docs/performance.md "The actuator bound").

TEST(plant_actuator_bound, ReachablePressureIsTheMotorsRampCappedByThePedalAndPMax) {
  const AircraftParams p;  // the reference aircraft: 1.59e8 Pa/s at w_max, tau_m 5 ms
  const double k = p.cb * p.l0 / (2.0 * M_PI) * p.w_max;
  EXPECT_DOUBLE_EQ(reachable_pressure(p, 0.01, -1.0, 0.0), 0.0);   // pedal not pressed
  EXPECT_DOUBLE_EQ(reachable_pressure(p, 0.01, 0.02, 10e6), 0.0);  // before it was
  const double u = 0.03;
  EXPECT_NEAR(reachable_pressure(p, 0.01 + u, 0.01, 10e6), k * (u - p.tau_m * (1.0 - std::exp(-u / p.tau_m))), 1e-3);
  EXPECT_NEAR(reachable_pressure(p, 0.01 + u, 0.01, 10e6), 4.0e6, 0.1e6);  // about 25 ms to 4 MPa after the lag
  EXPECT_DOUBLE_EQ(reachable_pressure(p, 0.5, 0.0, 20e6), p.p_max);
  EXPECT_DOUBLE_EQ(reachable_pressure(p, 0.5, 0.0, 3e6), 3e6);
}

// A case solved by hand: no lift, drag, thrust, rolling friction, load transfer
// or wheel damping, a motor without lag, a light wheel and a slow screw. The
// brake force rises as n K_b k t / R (k = c_b L_0 w_max / 2 pi) until it meets
// the peak n mu_pk N_m at t1 and stays there; before t1 the deceleration is
// linear in t, after it constant.
TEST(plant_actuator_bound, MatchesTheHandSolutionOfALinearRamp) {
  PlantConfig sc = reference_plant_config();
  AircraftParams& p = sc.aircraft;
  p.cy = p.cx = p.ti = p.kt = p.mu_r = p.hc = p.wheel_damping = 0.0;
  p.tau_m = 1e-6;
  p.wheel_inertia = 0.01;
  p.w_max = 100.0;
  const double k = p.cb * p.l0 / (2.0 * M_PI) * p.w_max;
  const double n = p.n_wheels, Nm = p.mass * p.g * p.b / (n * (p.a + p.b));
  const double Fpk = n * sc.runway[0].tyre.peak().mu_peak * Nm;
  ASSERT_LT(Fpk / n * p.wheel_radius / p.kb, p.p_max);  // the peak is within the brake's reach
  const double t1 = Fpk * p.wheel_radius / (n * p.kb * k);  // about 0.55 s
  const double a = Fpk / p.mass;
  const double v1 = sc.v0 - 0.5 * a * t1, s1 = sc.v0 * t1 - a * t1 * t1 / 6.0;
  const double hand = s1 + (v1 * v1 - p.stop_speed * p.stop_speed) / (2.0 * a);
  const OracleResult b = actuator_bound_run(sc);
  ASSERT_TRUE(b.stopped);
  EXPECT_NEAR(b.distance_m / hand, 1.0, 2e-4) << b.distance_m << " vs " << hand;
  // the oracle, at the peak from t = 0, is shorter by v0 t1 / 2 - a t1^2 / 24
  EXPECT_NEAR(hand - oracle_distance(sc), 0.5 * sc.v0 * t1 - a * t1 * t1 / 24.0, 0.05);
}

TEST(plant_actuator_bound, NeverShorterThanTheOracleAndTheOracleForAFastActuator) {
  for (const char* name : {"dry", "wet", "icy", "auto/ice_to_dry", "surprise/dry_to_ice", "pacejka"}) {
    Scenario sc = shipped(std::string(name) == "pacejka" ? "dry" : name);
    if (std::string(name) == "pacejka") sc.runway[0].tyre = TyreModel::make_pacejka(10.0, 1.9, 1.0, 0.97);
    const double oracle = oracle_distance(sc), bound = actuator_bound_distance(sc);
    EXPECT_GE(bound, oracle) << name;
    EXPECT_LT(bound / oracle, 1.01) << name;
    Scenario fast = sc;
    fast.aircraft.w_max *= 1000.0;
    fast.aircraft.tau_m = 1e-5;
    const double fast_bound = actuator_bound_distance(fast);
    EXPECT_GE(fast_bound, oracle_distance(fast)) << name;
    EXPECT_LE(fast_bound, bound) << name;
    EXPECT_LT(fast_bound / oracle_distance(fast) - 1.0, 5e-4) << name;  // what is left: the wheel's spin-down
  }
}

// The ramp starts with the pedal, not at brake application: with the pedal
// pressed 1 s late, the bound is the unbraked roll of that second plus the
// bound of a stop begun at the speed it ends at; the oracle ignores the pedal.
TEST(plant_actuator_bound, APedalPressedLateStartsTheRampThen) {
  Scenario sc = shipped("dry");
  sc.pilot.apply_time_s = 1.0;
  const OracleResult late = actuator_bound_run(sc);
  ASSERT_TRUE(late.stopped);
  Scenario roll = sc;
  roll.t_max = 1.0;
  const OracleResult first = actuator_bound_run(roll);  // unstopped at t_max: its distance and mean deceleration
  ASSERT_FALSE(first.stopped);
  EXPECT_LT(first.mean_decel_mps2, 1.5);  // drag and rolling friction only, no brake before the pedal
  Scenario after = shipped("dry");
  after.v0 = sc.v0 - first.mean_decel_mps2 * first.time_s;
  EXPECT_NEAR(late.distance_m, first.distance_m + actuator_bound_distance(after), 0.01);  // 1.5 mm measured
  EXPECT_DOUBLE_EQ(oracle_distance(sc), oracle_distance(shipped("dry")));
}

TEST(plant_actuator_bound, ALightPedalBoundsThePressure) {
  Scenario sc = shipped("dry");
  const double full = actuator_bound_distance(sc);
  sc.pilot.demand_pa = 2.0e6;  // under the 4 MPa the dry peak needs
  const OracleResult light = actuator_bound_run(sc);
  ASSERT_TRUE(light.stopped);
  EXPECT_GT(light.distance_m, 1.5 * full);
}
