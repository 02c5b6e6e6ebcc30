// The EMAC's own pedal path (docs/safety.md section 4, abs_hil::PlantNodes):
// the BCU's FollowPedal bit, the fallback on a lost command link with its
// delay, never above the pedal, and the locked-wheel release on the RDU frames
// the EMAC hears; and the reacting pilot of [pilot.caution_response].
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "abs_hil/bus_nodes.hpp"
#include "abs_hil/closed_loop.hpp"
#include "abs_hil/scenario.hpp"

extern "C" {
#include "abs/bcu_status.h"
#include "abs/messages.h"
}

namespace {

constexpr double kG2 = 1.6e5;  // Pa per rad of motor travel (about the reference aircraft's)
constexpr double kWmax = 1000.0;

abs_hil::PlantNodes nodes_with_model() {
  abs_hil::PlantNodes n(2);
  abs_hil::EmacFallback f;
  f.g2_pa_per_rad = kG2;
  f.w_max_radps = kWmax;
  f.wheel_radius_m = 0.35;
  n.set_fallback(f);
  return n;
}

abs_plant::SensorReadings readings(double demand_pa, double p0, double p1, double v = 60.0, double slip = 0.1) {
  abs_plant::SensorReadings r{};
  r.ground_speed_mps = v;
  r.ground_speed_valid = true;
  for (int w = 0; w < 2; ++w) {
    r.wheel_speed_radps[w] = v * (1.0 - slip) / 0.35;
    r.wheel_speed_valid[w] = true;
    r.pressure_valid[w] = true;
  }
  r.pressure_pa[0] = p0;
  r.pressure_pa[1] = p1;
  r.brake_demand_pa = demand_pa;
  return r;
}

abs_can_frame_t cmd(double w0, double w1, uint16_t ctr) {
  abs_bcu_cmd_t c{{static_cast<float>(w0), static_cast<float>(w1)}, 0u, 0u};
  abs_can_frame_t f;
  EXPECT_EQ(abs_encode_bcu_cmd(&c, 0u, ctr, &f), ABS_MSG_OK);
  return f;
}

abs_can_frame_t status(uint16_t follow, uint16_t word, uint16_t ctr) {
  abs_bcu_status_t s{word, 0u, 0u, 0u, follow};
  abs_can_frame_t f;
  EXPECT_EQ(abs_encode_bcu_status(&s, ctr, &f), ABS_MSG_OK);
  return f;
}

}  // namespace

TEST(EmacPedalPath, FollowsTheBcuCommandUntilTheBcuDeclaresManual) {
  abs_hil::PlantNodes n = nodes_with_model();
  n.sensor_frames(readings(8e6, 4e6, 4e6), true);
  ASSERT_EQ(n.receive(cmd(123.0, -45.0, 0)), ABS_MSG_OK);
  EXPECT_NEAR(n.held_command(0), 123.0, 0.05);
  EXPECT_FALSE(n.follows_pedal(0));
  // FollowPedal for wheel 0 only: toward the pedal (8 MPa) from 4 MPa, at full speed
  ASSERT_EQ(n.receive(status(1u, ABS_STATUS_MANUAL, 0)), ABS_MSG_OK);
  EXPECT_TRUE(n.follows_pedal(0));
  EXPECT_FALSE(n.follows_pedal(1));
  EXPECT_DOUBLE_EQ(n.held_command(0), kWmax);
  EXPECT_NEAR(n.held_command(1), -45.0, 0.05);
  // close to the pedal: the 10 ms time constant; above it: retract
  n.sensor_frames(readings(8e6, 7.9e6, 4e6), true);
  EXPECT_NEAR(n.held_command(0), 0.1e6 / (kG2 * 0.010), 1e-9);
  // a lower pedal is heard with the next PILOT_DEMAND (every 10 periods)
  for (int k = 0; k < 10; ++k) n.sensor_frames(readings(5e6, 7.9e6, 4e6), true);
  EXPECT_LT(n.held_command(0), 0.0);
  // the bit cleared (a locked-wheel release in MANUAL): the BCU's command again
  ASSERT_EQ(n.receive(status(0u, ABS_STATUS_MANUAL, 1)), ABS_MSG_OK);
  EXPECT_NEAR(n.held_command(0), 123.0, 0.05);
}

TEST(EmacPedalPath, ALostCommandLinkFollowsALowerPedalAtOnceAndTheFullPedalAfterItsDelay) {
  abs_hil::PlantNodes n = nodes_with_model();
  n.sensor_frames(readings(10e6, 5e6, 5e6), true);
  ASSERT_EQ(n.receive(cmd(0.0, 0.0, 0)), ABS_MSG_OK);
  const int hold = n.fallback().hold_periods, delay = n.fallback().pedal_delay_periods;
  for (int k = 0; k < hold; ++k) {
    n.sensor_frames(readings(10e6, 5e6, 5e6), true);
    EXPECT_FALSE(n.in_fallback()) << k;
    EXPECT_DOUBLE_EQ(n.held_command(0), 0.0) << k;  // the last command held, then the screw stopped
  }
  n.sensor_frames(readings(10e6, 5e6, 5e6), true);
  ASSERT_TRUE(n.in_fallback());
  EXPECT_FALSE(n.follows_pedal(0));
  EXPECT_NEAR(n.held_command(0), 0.0, 1e-9);  // toward min(pedal, 5 MPa): held
  for (int k = 0; k < 10; ++k) n.sensor_frames(readings(2e6, 5e6, 5e6), true);  // the next PILOT_DEMAND
  EXPECT_DOUBLE_EQ(n.held_command(0), -kWmax);  // a release followed at once
  ASSERT_FALSE(n.follows_pedal(0));
  for (int k = 0; k < delay - 10; ++k) n.sensor_frames(readings(10e6, 5e6, 5e6), true);
  EXPECT_TRUE(n.follows_pedal(0));
  EXPECT_DOUBLE_EQ(n.held_command(0), kWmax);  // then the full pedal
  // a command again: the BCU's
  ASSERT_EQ(n.receive(cmd(7.0, 7.0, 1)), ABS_MSG_OK);
  EXPECT_FALSE(n.in_fallback());
  EXPECT_NEAR(n.held_command(0), 7.0, 0.05);
}

TEST(EmacPedalPath, AHeldCommandOlderThanTheHeartbeatStopsTheScrew) {
  // a motor speed is applied until the ETM's heartbeat (and a margin) has
  // passed without a valid BCU_CMD; after that the screw holds the pressure
  // rather than drive on blind, until the fallback takes the pedal path
  abs_hil::PlantNodes n = nodes_with_model();
  n.sensor_frames(readings(10e6, 5e6, 5e6), true);
  ASSERT_EQ(n.receive(cmd(300.0, -200.0, 0)), ABS_MSG_OK);
  const int valid = n.fallback().cmd_valid_periods, hold = n.fallback().hold_periods;
  ASSERT_LT(valid, hold);
  for (int k = 0; k < valid; ++k) {
    n.sensor_frames(readings(10e6, 5e6, 5e6), true);
    EXPECT_FALSE(n.command_expired()) << k;
    EXPECT_NEAR(n.held_command(0), 300.0, 0.05) << k;
    EXPECT_NEAR(n.held_command(1), -200.0, 0.05) << k;
  }
  for (int k = valid; k < hold; ++k) {
    n.sensor_frames(readings(10e6, 5e6, 5e6), true);
    EXPECT_TRUE(n.command_expired()) << k;
    EXPECT_FALSE(n.in_fallback()) << k;
    EXPECT_DOUBLE_EQ(n.held_command(0), 0.0) << k;
    EXPECT_DOUBLE_EQ(n.held_command(1), 0.0) << k;
  }
  // a command again within the hold: applied at once
  ASSERT_EQ(n.receive(cmd(50.0, 50.0, 1)), ABS_MSG_OK);
  EXPECT_FALSE(n.command_expired());
  EXPECT_NEAR(n.held_command(0), 50.0, 0.05);
}

TEST(EmacPedalPath, ReleasesAWheelTheRduShowsLockedAndNotWithoutRduFrames) {
  abs_hil::PlantNodes n = nodes_with_model();
  ASSERT_EQ(n.receive(status(3u, ABS_STATUS_MANUAL, 0)), ABS_MSG_OK);
  ASSERT_EQ(n.receive(cmd(0.0, 0.0, 0)), ABS_MSG_OK);
  auto period = [&](double slip, bool rdu_heard) {
    const std::vector<abs_can_frame_t> frames = n.sensor_frames(readings(10e6, 5e6, 5e6, 60.0, slip), true);
    n.hear(rdu_heard ? frames : std::vector<abs_can_frame_t>{});
  };
  period(0.1, true);
  EXPECT_TRUE(n.follows_pedal(0));
  EXPECT_GT(n.held_command(0), 0.0);
  period(0.95, true);  // R w = 0.05 V: locked
  EXPECT_FALSE(n.follows_pedal(0));
  EXPECT_DOUBLE_EQ(n.held_command(0), -kWmax);
  period(0.5, true);  // spinning up, not yet at 0.8 V
  EXPECT_DOUBLE_EQ(n.held_command(0), -kWmax);
  period(0.1, true);  // back
  EXPECT_TRUE(n.follows_pedal(0));
  EXPECT_GT(n.held_command(0), 0.0);
  // without RDU frames for 20 periods the EMAC cannot tell: the pedal decides
  period(0.95, true);
  for (int k = 0; k < 21; ++k) period(0.95, false);
  EXPECT_TRUE(n.follows_pedal(0));
  EXPECT_GT(n.held_command(0), 0.0);
}

TEST(ReactingPilot, TakesUpTheTechniqueAfterItsReactionAndLeavesItWhenAntiskidIsBack) {
  abs_hil::Scenario sc = abs_hil::load_scenario(ABS_SCENARIO_DIR "/wet.toml");
  EXPECT_DOUBLE_EQ(abs_hil::technique_demand_pa(sc), 2.0e6);
  sc.controller.declared_runway = "icy";
  EXPECT_DOUBLE_EQ(abs_hil::technique_demand_pa(sc), 0.2e6);
  sc.pilot.caution_max_demand_pa = 1.5e6;
  EXPECT_DOUBLE_EQ(abs_hil::technique_demand_pa(sc), 1.5e6);
  abs_plant::Plant plant(sc);
  abs_hil::ReactingPilot pilot(1.0, 1.5e6);
  const uint16_t inop = ABS_STATUS_MANUAL | ABS_STATUS_CAUTION;
  pilot.see(0.0, true, inop, 0u, plant);
  pilot.see(0.5, true, ABS_STATUS_CAUTION, 0u, plant);  // gone before the pilot acted
  pilot.see(1.2, true, inop, 0u, plant);
  EXPECT_TRUE(std::isnan(pilot.reacted_s()));
  EXPECT_DOUBLE_EQ(plant.state().demand_pa, sc.pilot.demand_pa);
  pilot.see(2.2, true, inop, 0u, plant);
  EXPECT_DOUBLE_EQ(pilot.reacted_s(), 2.2);
  EXPECT_DOUBLE_EQ(plant.state().demand_pa, 1.5e6);
  pilot.see(3.0, true, ABS_STATUS_CAUTION, 0u, plant);  // anti-skid back: a reaction later, the profile
  EXPECT_DOUBLE_EQ(plant.state().demand_pa, 1.5e6);
  pilot.see(4.0, true, ABS_STATUS_CAUTION, 0u, plant);
  EXPECT_DOUBLE_EQ(plant.state().demand_pa, sc.pilot.demand_pa);
  // the BCU silent for 100 ms reads as anti-skid inoperative
  pilot.see(5.0, true, 0u, 101u, plant);
  pilot.see(6.0, true, 0u, 1101u, plant);
  EXPECT_DOUBLE_EQ(plant.state().demand_pa, 1.5e6);
}

TEST(ReactingPilot, FliesTheDrillReleaseFirstThenTheTechniqueOfTheSlickestSegment) {
  // without a declared condition the crew plans on the slickest segment's
  abs_hil::Scenario mixed = abs_hil::load_scenario(ABS_SCENARIO_DIR "/auto/wet_to_ice.toml");
  ASSERT_GE(mixed.runway.size(), 2u);
  EXPECT_DOUBLE_EQ(abs_hil::technique_demand_pa(mixed), 0.2e6);
  abs_hil::Scenario sc = abs_hil::load_scenario(ABS_SCENARIO_DIR "/wet.toml");
  EXPECT_DOUBLE_EQ(sc.pilot.caution_release_s, 0.5);  // the default
  abs_plant::Plant plant(sc);
  abs_hil::ReactingPilot pilot(1.0, 1.5e6, 0.5);
  const uint16_t inop = ABS_STATUS_MANUAL | ABS_STATUS_CAUTION;
  pilot.see(1.0, true, inop, 0u, plant);
  pilot.see(2.0, true, inop, 0u, plant);
  EXPECT_DOUBLE_EQ(pilot.reacted_s(), 2.0);
  EXPECT_DOUBLE_EQ(plant.state().demand_pa, 0.0);  // brake pedals: release
  pilot.see(2.4, true, inop, 0u, plant);
  EXPECT_DOUBLE_EQ(plant.state().demand_pa, 0.0);
  pilot.see(2.5, true, inop, 0u, plant);
  EXPECT_DOUBLE_EQ(plant.state().demand_pa, 1.5e6);  // then press, to the technique's limit
  pilot.see(3.0, true, ABS_STATUS_CAUTION, 0u, plant);
  pilot.see(4.0, true, ABS_STATUS_CAUTION, 0u, plant);
  EXPECT_DOUBLE_EQ(plant.state().demand_pa, sc.pilot.demand_pa);  // anti-skid back
}

// The in-process run steps the one BCU task on the loop HAL (hal/loop): the
// fault output the task drives is the caution of the status word in every
// period, and it is lit from the wheel speeds' loss to the end of the stop.
TEST(InProcessLink, StepsTheBcuTaskWhoseFaultOutputIsTheCaution) {
  const abs_hil::Scenario sc = abs_hil::load_scenario(ABS_SCENARIO_DIR "/degraded/rdu_lost_after_dip_dry.toml");
  abs_hil::RunOptions opt;
  abs_hil::InProcessLink* link_ptr = nullptr;
  int periods = 0, lit = 0, mismatches = 0;
  opt.on_period = [&](const abs_hil::PeriodView& v) {
    const bool caution = (v.bcu.status_word & ABS_STATUS_CAUTION) != 0u;
    mismatches += link_ptr->fault_output() != caution ? 1 : 0;
    lit += caution ? 1 : 0;
    ++periods;
  };
  abs_hil::InProcessLink link(sc, abs_hil::bcu_params_from_scenario(sc, "nsmcr"), opt);
  link_ptr = &link;
  const abs_hil::LoopResult r = abs_hil::run_closed_loop(sc, "nsmcr", link, false);
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(lit, 0);
  EXPECT_LT(lit, periods);
  EXPECT_TRUE(link.fault_output());  // latched to the end
  EXPECT_NEAR(r.record.caution_first_s, 2.33, 0.02);
}
