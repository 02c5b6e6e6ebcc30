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
