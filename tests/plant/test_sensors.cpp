// Sensor models: quantisation, delay in BCU periods, noise statistics and
// determinism, dropout, pilot demand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "abs_plant/plant.hpp"
#include "abs_hil/scenario.hpp"

using namespace abs_plant;
using namespace abs_hil;  // the scenario loader (hil/include/abs_hil/scenario.hpp)

namespace {
Scenario dry() { return load_scenario(std::string(ABS_SCENARIO_DIR) + "/dry.toml"); }
void brake(Plant& p, double cmd) {
  for (int i = 0; i < p.state().n_wheels; ++i) p.set_motor_command(i, cmd);
}
}  // namespace

TEST(plant_sensors, IdealByDefault) {
  Plant plant(dry());
  brake(plant, 300.0);
  for (int k = 0; k < 100; ++k) plant.step(0.001);
  const SensorReadings r = plant.measure();
  const PlantState& s = plant.state();
  EXPECT_DOUBLE_EQ(r.ground_speed_mps, s.V);
  EXPECT_DOUBLE_EQ(r.wheel_speed_radps[0], s.wheel[0].w);
  EXPECT_DOUBLE_EQ(r.pressure_pa[1], s.wheel[1].P);
  EXPECT_DOUBLE_EQ(r.accel_mps2, s.ax);
  EXPECT_TRUE(r.wheel_speed_valid[0] && r.ground_speed_valid && r.pressure_valid[0] && r.accel_valid);
  EXPECT_DOUBLE_EQ(r.t, s.t);
}

TEST(plant_sensors, Quantisation) {
  Scenario sc = dry();
  sc.sensors.wheel_speed.quant_step = 0.5;
  sc.sensors.pressure.quant_step = 1.0e4;
  sc.sensors.ground_speed.quant_step = 0.1;
  Plant plant(sc);
  brake(plant, 300.0);
  for (int k = 0; k < 200; ++k) {
    plant.step(0.001);
    const SensorReadings r = plant.measure();
    const PlantState& s = plant.state();
    EXPECT_DOUBLE_EQ(r.wheel_speed_radps[0], 0.5 * std::round(s.wheel[0].w / 0.5));
    EXPECT_LE(std::fabs(r.wheel_speed_radps[0] - s.wheel[0].w), 0.25 + 1e-12);
    EXPECT_DOUBLE_EQ(r.pressure_pa[0], 1.0e4 * std::round(s.wheel[0].P / 1.0e4));
    EXPECT_NEAR(std::fmod(r.ground_speed_mps + 1e-9, 0.1), 0.0, 1e-6);
  }
}

TEST(plant_sensors, DelayInPeriods) {
  Scenario sc = dry();
  sc.sensors.pressure.delay_periods = 3;
  sc.sensors.ground_speed.delay_periods = 1;
  Plant plant(sc);
  brake(plant, 300.0);
  std::vector<double> P{plant.state().wheel[0].P}, V{plant.state().V};
  for (int k = 0; k < 20; ++k) {
    plant.step(0.001);
    P.push_back(plant.state().wheel[0].P);
    V.push_back(plant.state().V);
    const SensorReadings r = plant.measure();
    const std::size_t n = P.size() - 1;  // index of the newest sample
    EXPECT_DOUBLE_EQ(r.pressure_pa[0], P[n >= 3 ? n - 3 : 0]) << k;
    EXPECT_DOUBLE_EQ(r.ground_speed_mps, V[n - 1]) << k;
    EXPECT_DOUBLE_EQ(r.wheel_speed_radps[0], plant.state().wheel[0].w);  // undelayed
  }
}

TEST(plant_sensors, DelayDoesNotDependOnHowOftenMeasureIsCalled) {
  Scenario sc = dry();
  sc.sensors.pressure.delay_periods = 2;
  Plant plant(sc);
  brake(plant, 300.0);
  std::vector<double> P{plant.state().wheel[0].P};
  for (int k = 0; k < 10; ++k) {
    plant.step(0.001);
    P.push_back(plant.state().wheel[0].P);
  }
  EXPECT_DOUBLE_EQ(plant.measure().pressure_pa[0], P[P.size() - 3]);
}

TEST(plant_sensors, NoiseStatisticsAndDeterminism) {
  Scenario sc = dry();
  sc.sensors.ground_speed.noise_std = 0.2;
  sc.sensors.seed = 7;
  Plant a(sc), b(sc);
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    a.step(0.001);
    b.step(0.001);
    const double ea = a.measure().ground_speed_mps - a.state().V;
    const double eb = b.measure().ground_speed_mps - b.state().V;
    ASSERT_DOUBLE_EQ(ea, eb);  // same seed, same stream
    sum += ea;
    sum2 += ea * ea;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sd, 0.2, 0.006);
  // A different seed gives a different stream; reset replays the first one.
  sc.sensors.seed = 8;
  Plant c(sc);
  c.step(0.001);
  a.reset();
  a.step(0.001);
  Plant d(a.config());
  d.step(0.001);
  const double first_a = a.measure().ground_speed_mps;
  EXPECT_DOUBLE_EQ(first_a, d.measure().ground_speed_mps);
  EXPECT_NE(c.measure().ground_speed_mps, first_a);
}

TEST(plant_sensors, DropoutHoldsLastValueAndFlagsIt) {
  Scenario sc = dry();
  sc.sensors.wheel_speed.dropout = 0.3;
  Plant plant(sc);
  brake(plant, 300.0);
  int invalid = 0;
  double last = plant.measure().wheel_speed_radps[0];
  const int n = 5000;
  for (int k = 0; k < n; ++k) {
    plant.step(0.001);
    const SensorReadings r = plant.measure();
    if (!r.wheel_speed_valid[0]) {
      ++invalid;
      EXPECT_DOUBLE_EQ(r.wheel_speed_radps[0], last);
    } else {
      EXPECT_DOUBLE_EQ(r.wheel_speed_radps[0], plant.state().wheel[0].w);
    }
    last = r.wheel_speed_radps[0];
  }
  EXPECT_NEAR(static_cast<double>(invalid) / n, 0.3, 0.03);
}

TEST(plant_sensors, PilotDemand) {
  Scenario sc = dry();
  sc.pilot.demand_pa = 6.0e6;
  sc.pilot.apply_time_s = 0.01;
  Plant plant(sc);
  EXPECT_DOUBLE_EQ(plant.measure().brake_demand_pa, 0.0);
  for (int k = 0; k < 10; ++k) plant.step(0.001);
  EXPECT_DOUBLE_EQ(plant.measure().brake_demand_pa, 6.0e6);
}

TEST(plant_sensors, PilotDemandFollowsTheProfile) {
  Scenario sc = dry();
  sc.pilot.profile = {{0.0, 3.0e6}, {0.010, 3.0e6}, {0.020, 8.0e6}, {0.030, 0.0}};
  Plant plant(sc);
  // one reading per 1 ms period, from brake application: the plant reports the
  // profile, linear between its points, held after the last
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.001 * k;
    const SensorReadings r = plant.measure();
    double want = 3.0e6;
    if (k > 10 && k <= 20) want = 3.0e6 + 5.0e6 * (t - 0.010) / 0.010;
    else if (k > 20 && k <= 30) want = 8.0e6 * (0.030 - t) / 0.010;
    else if (k > 30) want = 0.0;
    EXPECT_NEAR(r.brake_demand_pa, want, 1e-3) << "t = " << t;
    EXPECT_DOUBLE_EQ(plant.state().demand_pa, r.brake_demand_pa);
    plant.step(0.001);
  }
}
