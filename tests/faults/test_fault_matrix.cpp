// Fault matrix (docs/safety.md): for every fault kind of hil/scenarios/faults/
// the in-process loop must not crash, never put a non-finite value into the
// BCU's signals or frames, flag the fault in the status frame within the
// stated number of periods, keep no wheel locked (slip > 0.9) for more than
// 100 ms above 5 m/s, and stop.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "abs_hil/closed_loop.hpp"
#include "abs_plant/scenario.hpp"

namespace {

const std::string kDir = ABS_FAULT_SCENARIO_DIR;

struct Expect {
  const char* file;
  uint16_t fault_bits;  // any of these in a BCU_STATUS fault word; 0 = nothing to flag
  int max_periods;      // from the fault's start to the first status frame showing it
};

// Latencies: status frames go out every 10 periods, so every figure includes up
// to 10 periods of reporting delay (docs/safety.md, "Detection latency").
const Expect kMatrix[] = {
    // gaps: ridden through (pressure held, ABS_FAULT_INPUT_GAP) after 2 periods,
    // timed out (RDU_TIMEOUT, DEGRADED) after 20 (P8, docs/safety.md)
    {"sensor_dropout", ABS_FAULT_RDU_TIMEOUT, 31},
    {"sensor_stuck", ABS_FAULT_WHEEL_SENSOR, 11},
    {"sensor_stuck_ground", ABS_FAULT_GROUND_SENSOR, 11},
    {"sensor_noise", ABS_FAULT_WHEEL_SENSOR, 15},
    {"sensor_bitflip", ABS_FAULT_PRESSURE_SENSOR, 11},
    {"frame_loss", ABS_FAULT_RDU_TIMEOUT, 31},
    {"frame_loss_random", ABS_FAULT_COUNTER, 15},
    {"frame_loss_cmd", ABS_FAULT_EMAC, 62},
    // a 10-period delay starts with a 10 ms gap: ridden through, and reported
    {"frame_delay", ABS_FAULT_INPUT_GAP, 13},
    {"frame_duplicate", ABS_FAULT_COUNTER, 11},
    {"frame_reorder", ABS_FAULT_COUNTER, 15},
    {"frame_corrupt", ABS_FAULT_BAD_FRAME, 25},
    // 15 % of the motor speed: the loop still tracks (|x_2d - P| < 1 MPa), so
    // nothing is flagged; 10-12 % is flagged after 350-360 periods but locks a
    // wheel for 0.19-0.25 s, which the BCU cannot prevent (docs/safety.md).
    {"emac_saturation", 0, 0},
    {"actuator_stuck", ABS_FAULT_ACTUATOR, 360},
    {"bcu_restart", ABS_FAULT_RESTART, 1},
    {"runway_patch", 0, 0},
};

struct Observed {
  long long flagged_at = -1;       // first period a matching status frame left the BCU
  double max_lock_s = 0.0;         // longest continuous slip > 0.9 above 5 m/s, any wheel
  bool finite = true;
  bool frames_ok = true;
  std::vector<double> lock_run;
  std::string first_problem;
};

class FaultMatrix : public ::testing::TestWithParam<Expect> {};

TEST_P(FaultMatrix, FlaggedNoNanNoLockStops) {
  const Expect e = GetParam();
  abs_plant::Scenario sc = abs_plant::load_scenario(kDir + "/" + e.file + ".toml");
  ASSERT_FALSE(sc.faults.empty());
  const double dt = sc.simulation.bcu_period_s;
  const auto start_period = static_cast<long long>(std::llround(sc.faults.front().start_s / dt));
  Observed o;
  o.lock_run.assign(4, 0.0);
  abs_hil::RunOptions opt;
  opt.on_period = [&](const abs_hil::PeriodView& v) {
    for (int w = 0; w < sc.aircraft.n_wheels; ++w) {
      const abs_bcu_channel_signals_t& s = v.bcu.ch[w].sig;
      for (float x : {s.lambda, s.lambda_ref, s.x2d_pa, s.u_radps, s.u_sent_radps, s.d1_hat, s.d2_hat, s.e2_pa}) {
        if (!std::isfinite(x)) o.finite = false;
      }
      if (!std::isfinite(v.nodes.held_command(w))) o.finite = false;
      const auto& ws = v.st.wheel[w];
      o.lock_run[w] = (ws.slip > 0.9 && v.st.V > 5.0) ? o.lock_run[w] + dt : 0.0;
      o.max_lock_s = std::max(o.max_lock_s, o.lock_run[w]);
    }
    for (uint16_t i = 0; i < v.n_out; ++i) {
      const abs_can_frame_t& f = v.bcu_out[i];
      uint16_t ctr;
      if (f.id == ABS_ID_BCU_STATUS) {
        abs_bcu_status_t s;
        if (abs_decode_bcu_status(&f, &s, &ctr) != ABS_MSG_OK) o.frames_ok = false;
        if (e.fault_bits && o.flagged_at < 0 && static_cast<long long>(v.k) >= start_period &&
            (s.fault_word & e.fault_bits))
          o.flagged_at = static_cast<long long>(v.k) - start_period;
      } else {
        abs_bcu_cmd_t c;
        const uint16_t bank = f.id == ABS_ID_BCU_CMD_B ? 1u : 0u;
        if (abs_decode_bcu_cmd(&f, bank, &c, &ctr) != ABS_MSG_OK || !std::isfinite(c.motor_speed_radps[0]) ||
            !std::isfinite(c.motor_speed_radps[1]))
          o.frames_ok = false;
      }
    }
  };
  abs_hil::RunRecord r = abs_hil::run_in_process(sc, opt);
  EXPECT_TRUE(o.finite) << e.file;
  EXPECT_TRUE(o.frames_ok) << e.file;
  EXPECT_TRUE(r.stopped) << e.file;
  EXPECT_TRUE(std::isfinite(r.distance_m)) << e.file;
  EXPECT_LE(o.max_lock_s, 0.100 + 1e-9) << e.file;
  if (e.fault_bits) {
    EXPECT_GE(o.flagged_at, 0) << e.file << ": never flagged";
    EXPECT_LE(o.flagged_at, e.max_periods) << e.file;
  }
  RecordProperty("flag_latency_periods", static_cast<int>(o.flagged_at));
  std::printf("%-20s flagged after %lld periods, longest lock %.3f s, distance %.1f m, stopped %d\n", e.file,
              o.flagged_at, o.max_lock_s, r.distance_m, r.stopped ? 1 : 0);
}

INSTANTIATE_TEST_SUITE_P(EveryKind, FaultMatrix, ::testing::ValuesIn(kMatrix),
                         [](const ::testing::TestParamInfo<Expect>& i) { return std::string(i.param.file); });

TEST(FaultScenarios, EveryKindHasAScenario) {
  for (const std::string& k : abs_plant::fault_kinds()) {
    bool found = false;
    for (const Expect& e : kMatrix) {
      abs_plant::Scenario sc = abs_plant::load_scenario(kDir + "/" + e.file + ".toml");
      for (const auto& f : sc.faults) found = found || f.kind == k;
    }
    EXPECT_TRUE(found) << k;
  }
}

TEST(FaultScenarios, CorruptFramesAreAllRejectedAndCounted) {
  abs_plant::Scenario sc = abs_plant::load_scenario(kDir + "/frame_corrupt.toml");
  sc.faults.front().frame = "rdu";  // only frames towards the BCU
  uint32_t crc = 0;
  uint64_t corrupted = 0;
  abs_hil::RunOptions opt;
  opt.on_period = [&](const abs_hil::PeriodView& v) {
    crc = v.bcu.cnt.rejected_crc;
    corrupted = v.faults.counts().frames_corrupted;
  };
  abs_hil::run_in_process(sc, opt);
  EXPECT_GT(corrupted, 50u);
  EXPECT_EQ(crc, corrupted);  // CRC-8 catches every single-bit error
}

TEST(FaultScenarios, NoFaultMeansNoFlagAfterStart) {
  abs_plant::Scenario sc = abs_plant::load_scenario(kDir + "/bcu_restart.toml");
  sc.faults.clear();
  uint16_t seen = 0;
  abs_hil::RunOptions opt;
  opt.on_period = [&](const abs_hil::PeriodView& v) {
    for (uint16_t i = 0; i < v.n_out; ++i) {
      abs_bcu_status_t s;
      uint16_t ctr;
      if (v.k > 0 && abs_decode_bcu_status(&v.bcu_out[i], &s, &ctr) == ABS_MSG_OK)
        seen |= s.fault_word;
    }
  };
  abs_hil::RunRecord r = abs_hil::run_in_process(sc, opt);
  EXPECT_TRUE(r.stopped);
  // only the demand frame comes every 10 periods: no fault in a clean stop
  EXPECT_EQ(seen, 0u) << std::hex << seen;
}

}  // namespace
