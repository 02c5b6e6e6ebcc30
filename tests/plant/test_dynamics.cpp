// Plant physics: load transfer, energy bookkeeping, wheel clamp, EMA limits,
// sub-step convergence.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "abs_plant/plant.hpp"
#include "abs_hil/scenario.hpp"

using namespace abs_plant;
using namespace abs_hil;  // the scenario loader (hil/include/abs_hil/scenario.hpp)

namespace {

Scenario dry() { return load_scenario(std::string(ABS_SCENARIO_DIR) + "/dry.toml"); }

struct RunResult {
  double distance_m = 0.0;
  double time_s = 0.0;
  bool stopped = false;
  double min_w = 1e300;
  double max_P = 0.0;
};

// Open loop: the same command on every wheel, given as a function of time.
RunResult run_open_loop(Plant& plant, const std::function<double(double)>& command, double t_end,
                        const std::function<void(const PlantState&)>& each = nullptr) {
  RunResult r;
  const PlantConfig& sc = plant.config();
  const double dt = sc.simulation.bcu_period_s;
  while (plant.state().t < t_end) {
    const double V0 = plant.state().V, s0 = plant.state().s, t0 = plant.state().t;
    for (int i = 0; i < sc.aircraft.n_wheels; ++i) plant.set_motor_command(i, command(t0));
    plant.step(dt);
    const PlantState& st = plant.state();
    for (int i = 0; i < st.n_wheels; ++i) {
      r.min_w = std::min(r.min_w, st.wheel[i].w);
      r.max_P = std::max(r.max_P, st.wheel[i].P);
    }
    if (each) each(st);
    if (st.V <= sc.aircraft.stop_speed) {
      const double f = (V0 - sc.aircraft.stop_speed) / (V0 - st.V);
      r.distance_m = s0 + f * (st.s - s0);
      r.time_s = t0 + f * dt;
      r.stopped = true;
      return r;
    }
  }
  r.distance_m = plant.state().s;
  r.time_s = plant.state().t;
  return r;
}

// About 2.6 MPa after the 60 ms pulse: a steady brake well inside the stable slip region.
double moderate_profile(double t) { return t < 0.06 ? 300.0 : 0.0; }

}  // namespace

TEST(plant_loads, StaticHandCalculation) {
  AircraftParams p;
  p.ti = 0.0;
  p.kt = 0.0;
  p.mu_r = 0.0;
  const LoadSolution L = solve_loads(p, 0.0, 0.0);
  // W = 117720 N; mains carry b / (a + b) = 0.9 of it, shared by two wheels.
  EXPECT_NEAR(L.N_m, 52974.0, 1e-6);
  EXPECT_NEAR(L.N_n, 11772.0, 1e-6);
  EXPECT_DOUBLE_EQ(L.lift, 0.0);
}

TEST(plant_loads, BrakingHandCalculation) {
  const AircraftParams p;  // reference aircraft
  // V = 40 m/s, friction coefficient 1.0 on both main wheels:
  //   lift = 0.5 * 0.25 * 1.225 * 50 * 1600 = 12250 N, drag = 2450 N, T_0 = 1500 - 400 = 1100 N
  //   W' = 117720 - 12250 = 105470 N
  //   N_m = (W' (b - mu_r hc) - T_0 ht) / (n (a + b - mu_r hc) + hc * 2)
  //       = (105470 * 5.372 - 1320) / 14.744 = 38338.64 N
  //   N_n = W' - 2 N_m = 28792.73 N   (static share would be 10 %, now 27 %)
  const LoadSolution L = solve_loads(p, 40.0, 2.0);
  EXPECT_NEAR(L.lift, 12250.0, 1e-6);
  EXPECT_NEAR(L.drag, 2450.0, 1e-6);
  EXPECT_NEAR(L.thrust, 1100.0, 1e-9);
  EXPECT_NEAR(L.N_m, 38338.64, 0.01);
  EXPECT_NEAR(L.N_n, 28792.73, 0.01);
  // Both balances of eq. (1) hold.
  const double F_f = 1.0 * L.N_m;
  EXPECT_NEAR(2 * L.N_m + L.N_n + L.lift - p.mass * p.g, 0.0, 1e-6);
  EXPECT_NEAR(2 * L.N_m * p.a + L.thrust * p.ht + 2 * F_f * p.hc + p.mu_r * L.N_n * p.hc - L.N_n * p.b, 0.0, 1e-6);
}

TEST(plant_loads, ClampedAtZero) {
  AircraftParams p;
  p.hc = 10.0;  // absurdly high CG: the nose would have to pull down
  p.mu_r = 0.0;
  LoadSolution L = solve_loads(p, 0.0, -4.0);  // wheels driving hard (negative friction)
  EXPECT_GE(L.N_m, 0.0);
  EXPECT_GE(L.N_n, 0.0);
  L = solve_loads(p, 200.0, 2.0);  // lift above weight
  EXPECT_DOUBLE_EQ(L.N_m, 0.0);
  EXPECT_DOUBLE_EQ(L.N_n, 0.0);
}

TEST(plant_dynamics, InitialStateFreeRolling) {
  Plant plant(dry());
  const PlantState& s = plant.state();
  EXPECT_DOUBLE_EQ(s.V, 80.0);
  EXPECT_EQ(s.n_wheels, 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(s.wheel[i].w, 80.0 / 0.35, 1e-12);
    EXPECT_NEAR(s.wheel[i].slip, 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(s.wheel[i].P, 0.0);
  }
  EXPECT_NEAR(s.kinetic_energy, 0.5 * 12000 * 6400, 1e-6);
}

TEST(plant_dynamics, EnergyBookkeepingCloses) {
  Scenario sc = dry();
  Plant plant(sc);
  // Pulse up, hold, release a little, hold: a fixed command profile.
  auto profile = [](double t) {
    if (t < 0.06) return 300.0;
    if (t > 5.0 && t < 5.02) return -200.0;
    return 0.0;
  };
  const RunResult r = run_open_loop(plant, profile, 200.0);
  ASSERT_TRUE(r.stopped);
  const PlantState& s = plant.state();
  const double lost = 0.5 * sc.aircraft.mass * sc.v0 * sc.v0 - s.kinetic_energy;
  const double work = s.work_friction + s.work_drag + s.work_rolling - s.work_thrust;
  EXPECT_NEAR(work / lost, 1.0, 0.005);
  EXPECT_GT(s.work_friction, 0.8 * lost);  // the brakes did most of it
  EXPECT_GT(s.work_drag, 0.0);
  EXPECT_GT(s.work_rolling, 0.0);
  EXPECT_GT(s.work_thrust, 0.0);
}

TEST(plant_dynamics, WheelNeverNegativeAndLocksUnderFullPressure) {
  Scenario sc = dry();
  Plant plant(sc);
  bool locked_seen = false;
  const RunResult r = run_open_loop(plant, [](double) { return 1000.0; }, 60.0, [&](const PlantState& s) {
    for (int i = 0; i < s.n_wheels; ++i) {
      ASSERT_GE(s.wheel[i].w, 0.0);
      ASSERT_LE(s.wheel[i].x, 2.0e-3);  // stroke limit x_max = P_max / c_b
      ASSERT_GE(s.wheel[i].x, 0.0);
      if (s.wheel[i].w == 0.0 && s.V > 5.0) {
        locked_seen = true;
        EXPECT_NEAR(s.wheel[i].slip, 1.0, 1e-12);
        // Skidding: mu(1) = 1.2801 (1 - e^-23.99) - 0.52 = 0.7601.
        EXPECT_NEAR(s.wheel[i].mu, 0.7601, 1e-4);
      }
    }
  });
  EXPECT_TRUE(r.stopped);
  EXPECT_TRUE(locked_seen);
  EXPECT_GE(r.min_w, 0.0);
  EXPECT_NEAR(r.max_P, 10.0e6, 1.0);  // stroke limit = P_max
}

TEST(plant_dynamics, BrakeReleasedAfterLockSpinsTheWheelUp) {
  Plant plant(dry());
  run_open_loop(plant, [](double t) { return t < 0.5 ? 1000.0 : -1000.0; }, 1.5);
  const PlantState& s = plant.state();
  EXPECT_DOUBLE_EQ(s.wheel[0].P, 0.0);  // retracted to the stop, not below
  EXPECT_NEAR(s.wheel[0].slip, 0.0, 0.01);
}

TEST(plant_dynamics, EmaFollowsCommandWithLagAndLimits) {
  Plant plant(dry());
  plant.set_motor_command(0, 5000.0);  // above w_max: saturated at 1000 rad/s
  plant.set_motor_command(1, 100.0);
  for (int k = 0; k < 5; ++k) plant.step(0.001);  // one time constant
  const PlantState& s = plant.state();
  EXPECT_NEAR(s.wheel[0].w_act, 1000.0 * (1 - std::exp(-1.0)), 1.0);
  EXPECT_NEAR(s.wheel[1].w_act, 100.0 * (1 - std::exp(-1.0)), 0.1);
  EXPECT_NEAR(s.wheel[1].P_dot, 5.0e9 * 2.0e-4 * s.wheel[1].w_act / (2 * M_PI), 1.0);
  // Zero-order hold: the command stays until replaced.
  for (int k = 0; k < 50; ++k) plant.step(0.001);
  EXPECT_NEAR(plant.state().wheel[1].w_act, 100.0, 100.0 * std::exp(-11.0) + 1e-6);  // 55 ms = 11 tau
  EXPECT_DOUBLE_EQ(plant.state().wheel[1].w_cmd, 100.0);
  // Non-finite commands are dropped, the last one held.
  plant.set_motor_command(1, std::nan(""));
  EXPECT_EQ(plant.rejected_commands(), 1);
  plant.step(0.001);
  EXPECT_DOUBLE_EQ(plant.state().wheel[1].w_cmd, 100.0);
  EXPECT_THROW(plant.set_motor_command(2, 0.0), std::out_of_range);
}

TEST(plant_dynamics, HalvingTheSubStepChangesStoppingDistanceLessThanPointOnePercent) {
  double distance[3];
  const int substeps[3] = {2, 4, 8};
  for (int k = 0; k < 3; ++k) {
    Scenario sc = dry();
    sc.simulation.substeps = substeps[k];
    Plant plant(sc);
    const RunResult r = run_open_loop(plant, moderate_profile, 300.0);
    ASSERT_TRUE(r.stopped);
    distance[k] = r.distance_m;
  }
  EXPECT_LT(std::fabs(distance[1] / distance[0] - 1.0), 1e-3);
  EXPECT_LT(std::fabs(distance[2] / distance[1] - 1.0), 1e-3);
  EXPECT_GT(distance[1], 600.0);  // a light brake: roughly constant 2.6 MPa, ~ 3.7 m/s^2
  EXPECT_LT(distance[1], 1100.0);
}

TEST(plant_dynamics, SubStepRuleGrowsAsSpeedFalls) {
  Scenario sc = dry();
  Plant fast(sc);
  EXPECT_EQ(fast.substeps_for(0.001), 4);  // V = 80 m/s: about 1.6 sub-steps needed
  sc.v0 = 1.0;
  Plant slow(sc);
  // R^2 N_m mu'_max / (J V) = 0.1225 * ~5.3e4 * 30.19 / 3 = ~65000 1/s  ->  ceil(33) sub-steps
  EXPECT_GE(slow.substeps_for(0.001), 30);
  EXPECT_LE(slow.substeps_for(0.001), 40);
  EXPECT_LE(slow.substeps_for(1.0), kMaxSubsteps);
  EXPECT_EQ(slow.substeps_for(1.0), kMaxSubsteps);
}

TEST(plant_dynamics, LowSpeedStopWithoutOscillation) {
  // A brake held through standstill: slip stays bounded, nothing goes NaN.
  Plant plant(dry());
  run_open_loop(plant, moderate_profile, 400.0, [](const PlantState& s) {
    ASSERT_TRUE(std::isfinite(s.V));
    for (int i = 0; i < s.n_wheels; ++i) {
      ASSERT_TRUE(std::isfinite(s.wheel[i].slip));
      ASSERT_LE(s.wheel[i].slip, 1.0 + 1e-9);
    }
  });
}

TEST(plant_dynamics, RunwaySegmentsSwitchWithPosition) {
  Scenario sc = dry();
  RunwaySegment ice;
  ice.from_m = 100.0;
  ice.tyre = TyreModel::make_burckhardt(0.05, 306.39, 0.0);
  sc.runway.push_back(ice);
  Plant plant(sc);
  int seg_at_50 = -1, seg_at_150 = -1;
  run_open_loop(plant, moderate_profile, 10.0, [&](const PlantState& s) {
    if (s.s < 50.0) seg_at_50 = s.segment;
    if (s.s > 150.0 && seg_at_150 < 0) seg_at_150 = s.segment;
  });
  EXPECT_EQ(seg_at_50, 0);
  EXPECT_EQ(seg_at_150, 1);
}

TEST(plant_dynamics, ResetRestoresTheStart) {
  Plant plant(dry());
  run_open_loop(plant, moderate_profile, 2.0);
  plant.reset();
  EXPECT_DOUBLE_EQ(plant.state().t, 0.0);
  EXPECT_DOUBLE_EQ(plant.state().V, 80.0);
  EXPECT_DOUBLE_EQ(plant.state().work_friction, 0.0);
  EXPECT_DOUBLE_EQ(plant.state().wheel[0].w_cmd, 0.0);
}

