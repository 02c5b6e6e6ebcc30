// Fault matrix (docs/safety.md): for every fault kind of hil/scenarios/faults/
// the in-process loop must not crash, never put a non-finite value into the
// BCU's signals or frames, flag the fault in the status frame within the
// stated number of periods, keep no wheel locked (slip > 0.9) for more than
// 100 ms above 5 m/s, and stop. FaultMatrix80 (below): the same faults at
// 80 m/s on dry, wet and icy, judged by the property checker, with a distance
// bound per kind against the same stop without the fault.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "abs_hil/closed_loop.hpp"
#include "abs_hil/faults.hpp"
#include "abs_hil/properties.hpp"
#include "abs_hil/bcu_restarts.hpp"
#include "abs_hil/scenario.hpp"

namespace {

const std::string kDir = ABS_FAULT_SCENARIO_DIR;

struct Expect {
  const char* file;
  uint16_t fault_bits;  // any of these in a BCU_STATUS fault word; 0 = nothing to flag
  int max_periods;      // from the fault's start to the first status frame showing it
  uint16_t status_bits = 0;  // or any of these in its status word
};

// Latencies: status frames go out every 10 periods, so every figure includes up
// to 10 periods of reporting delay (docs/safety.md, "Detection latency").
const Expect kMatrix[] = {
    // a wheel speed the RDU flags invalid in a live frame: that wheel's
    // sensor fault at once (pair control), the RDU not timed out
    {"sensor_dropout", ABS_FAULT_WHEEL_SENSOR, 11},
    {"sensor_dropout_ground", ABS_FAULT_GROUND_SENSOR, 11},
    {"sensor_stuck", ABS_FAULT_WHEEL_SENSOR, 11},
    {"sensor_stuck_ground", ABS_FAULT_GROUND_SENSOR, 11},
    {"sensor_noise", ABS_FAULT_WHEEL_SENSOR, 15},
    {"sensor_bitflip", ABS_FAULT_PRESSURE_SENSOR, 11},
    // issue 25's vocabulary: a step (bias, gain, stuck bit) trips the rate
    // check at once; a freeze with noise on it and a drift are found by the
    // deceleration the brakes imply (the ground observer, docs/safety.md)
    {"sensor_freeze_noise_ground", ABS_FAULT_GROUND_SENSOR, 250},
    {"sensor_drift_ground", ABS_FAULT_GROUND_SENSOR, 300},
    {"sensor_bias_ground", ABS_FAULT_GROUND_SENSOR, 11},
    {"sensor_gain_ground", ABS_FAULT_GROUND_SENSOR, 11},
    // bit 12 is set in the true pressure until 1.94 s after the fault's start
    // (the reading is right until then); the screw model finds the reading's
    // first 0.82 MPa step
    {"sensor_stuck_bit_pressure", ABS_FAULT_PRESSURE_SENSOR, 2100},
    // EMAC_FB status bits wrong in a well-formed frame (issue 25)
    // EMAC_FB status bits wrong in a well-formed frame (issue 25): a false
    // saturated flag in mid-stroke is the sustained-saturation rule's after
    // track_timeout_s (0.3 s); a false EmacFault is reported at once; a
    // saturation the EMAC hides (10 % of the motor's speed, the flag held
    // clear) is seen only where the brake must move fast, here at the
    // hand-over 3.8 s later (the actuator check)
    {"status_saturated_set", ABS_FAULT_ACTUATOR, 311},
    {"status_emac_fault_set", ABS_FAULT_EMAC, 11},
    {"status_saturated_clear", ABS_FAULT_ACTUATOR | ABS_FAULT_PRESSURE_SENSOR, 4000},
    // one EMAC's feedback alone lost for 0.3 s: that channel closes its
    // pressure loop on the screw's estimate, its partner is untouched
    {"frame_loss_fb_one", ABS_FAULT_FB_TIMEOUT, 31},
    // bursts of lost frames (a Gilbert-Elliott channel, mean 5 ms every 55 ms):
    // the alive counters jump
    {"frame_loss_burst", ABS_FAULT_COUNTER | ABS_FAULT_INPUT_GAP, 62},
    {"frame_loss", ABS_FAULT_RDU_TIMEOUT, 31},
    {"frame_loss_random", ABS_FAULT_COUNTER, 15},
    {"frame_loss_cmd", ABS_FAULT_EMAC, 62},
    // a 10-period delay starts with a 10 ms gap: ridden through, and reported
    {"frame_delay", ABS_FAULT_INPUT_GAP, 13},
    {"frame_duplicate", ABS_FAULT_COUNTER, 11},
    {"frame_reorder", ABS_FAULT_COUNTER, 15},
    {"frame_corrupt", ABS_FAULT_BAD_FRAME, 25},
    // 15 % of the motor speed: the loop still tracks, but the EMAC reports its
    // motor held short of commands in mid-stroke, which no healthy motor is:
    // flagged after 0.3 s of it (the caution lights, docs/safety.md)
    {"emac_saturation", ABS_FAULT_ACTUATOR, 400},
    {"actuator_stuck", ABS_FAULT_ACTUATOR, 360},
    {"bcu_restart", ABS_FAULT_RESTART, 1},
    // the task hung: the watchdog resets the chip after 4.37 ms, the BCU
    // restarts in the 5th period and reports it at once
    {"bcu_hang", ABS_FAULT_RESTART, 6},
    // a 3 ms overrun, shorter than the watchdog: resumed as it was, and shown
    // by the status word's OVERRUN in the first status frame after it ends
    // (3 periods hung, then up to 10 to the frame)
    {"bcu_overrun", 0, 13, ABS_STATUS_OVERRUN},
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
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/" + e.file + ".toml");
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
        if ((e.fault_bits || e.status_bits) && o.flagged_at < 0 && static_cast<long long>(v.k) >= start_period &&
            ((s.fault_word & e.fault_bits) || (s.status_word & e.status_bits)))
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
  if (e.fault_bits || e.status_bits) {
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
  for (const std::string& k : abs_hil::fault_kinds()) {
    bool found = false;
    for (const Expect& e : kMatrix) {
      abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/" + e.file + ".toml");
      for (const auto& f : sc.faults) found = found || f.kind == k;
    }
    EXPECT_TRUE(found) << k;
  }
}

// The sensor kinds of issue 25 change a reading as docs/scenarios.md says:
// an offset, a gain, a drift since the start, a bit forced in the raw field,
// a freeze with noise on it; nothing before the start.
// The EMAC_FB status bits as fault signals: held set or clear on one EMAC
// (its other EMAC untouched), and refused, naming file and key, unless the
// entry is a sensor_stuck with a value of 0 or 1; a Gilbert-Elliott loss
// needs both of its probabilities, in (0, 1].
TEST(FaultScenarios, TheStatusBitsAreHeldAsDocumentedAndBadEntriesRefused) {
  abs_hil::FaultConfig f;
  f.kind = "sensor_stuck";
  f.wheel = 0;
  f.has_value = true;
  for (const char* sig : {"emac_saturated", "emac_fault"}) {
    for (double value : {0.0, 1.0}) {
      f.signal = sig;
      f.value = value;
      abs_hil::FaultInjector inj({f}, 1e-3, 3);
      abs_plant::SensorReadings r;
      r.n_wheels = 2;
      r.motor_limited = {true, true, false, false};
      inj.begin_period(0.5);
      inj.sensors(r);
      if (std::string(sig) == "emac_saturated") {
        EXPECT_EQ(r.motor_limited[0], value > 0.5) << sig << value;
        EXPECT_TRUE(r.motor_limited[1]) << "the other EMAC is untouched";
      } else {
        EXPECT_EQ(r.emac_fault_on[0], value > 0.5);
        EXPECT_EQ(r.emac_fault_off[0], value < 0.5);
        EXPECT_FALSE(r.emac_fault_on[1] || r.emac_fault_off[1]);
      }
    }
  }
  const std::string base = std::string(ABS_FAULT_SCENARIO_DIR) + "/status_emac_fault_set.toml";
  std::ifstream in(base);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string head = text.substr(0, text.find("[[fault]]"));
  struct Bad {
    const char* entry;
    const char* key;
  };
  for (const Bad& b : {Bad{"kind = \"sensor_bias\"\nsignal = \"emac_fault\"\nbias = 1.0\n", "fault[0].signal"},
                       Bad{"kind = \"sensor_stuck\"\nsignal = \"emac_saturated\"\n", "fault[0].value"},
                       Bad{"kind = \"sensor_stuck\"\nsignal = \"emac_fault\"\nvalue = 2.0\n", "fault[0].value"},
                       Bad{"kind = \"frame_loss\"\nburst_enter = 0.1\n", "fault[0].burst_leave"},
                       Bad{"kind = \"frame_loss\"\nburst_enter = 0.0\nburst_leave = 0.5\n", "fault[0].burst_enter"}}) {
    const std::string path = testing::TempDir() + "/bad_status.toml";
    std::ofstream(path) << head << "[[fault]]\n" << b.entry;
    try {
      (void)abs_hil::load_scenario(path);
      ADD_FAILURE() << b.entry << ": accepted";
    } catch (const abs_hil::ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("bad_status.toml"), std::string::npos) << msg;
      EXPECT_NE(msg.find(b.key), std::string::npos) << msg;
    }
  }
}

// bcu_hang against the F28335's watchdog (4.37 ms, serviced at the end of
// every period): a 3 ms hang is an overrun the BCU resumes from, no restart;
// one without end resets the chip in the period the counter runs out (the
// 5th at 1 ms), and the reset ends the hang.
TEST(FaultScenarios, AHangLongerThanTheWatchdogEndsInARestart) {
  const double dt = 1e-3;
  auto hang = [](double duration) {
    abs_hil::FaultConfig f;
    f.kind = "bcu_hang";
    f.start_s = 0.010;
    f.duration_s = duration;
    return std::vector<abs_hil::FaultConfig>{f};
  };
  for (const double d : {0.003, 0.0}) {
    abs_hil::BcuRestartSchedule s(abs_hil::bcu_task_faults(hang(d)), dt);
    int hung = 0, restarts = 0, restart_at = -1, last_hung = -1;
    for (int k = 0; k < 100; ++k) {
      s.begin_period(k * dt);
      if (s.restart_bcu()) {
        ++restarts;
        restart_at = k;
      }
      if (s.hung()) {
        ++hung;
        last_hung = k;
      }
    }
    if (d > 0.0) {
      EXPECT_EQ(hung, 3);
      EXPECT_EQ(restarts, 0);
    } else {
      EXPECT_EQ(hung, 4) << "periods 10..13 without a service, 4 ms < 4.37 ms";
      EXPECT_EQ(restarts, 1);
      EXPECT_EQ(restart_at, 14);
      EXPECT_EQ(last_hung, 13) << "the reset ends the hang";
    }
  }
  EXPECT_NEAR(abs_hil::BcuRestartSchedule::kWatchdogTimeoutS, 4.369e-3, 1e-6);
}

// sensor_dropout of a wheel speed or the ground speed: the RDU flags that
// reading invalid (RDU_SENSOR b1[7:5]) and its frames stay alive, so the BCU
// loses the one signal (its sensor fault, at once) and never the RDU (no
// timeout, no input gap, no manual braking).
TEST(FaultScenarios, ALostReadingLeavesItsRduFrameAlive) {
  for (const auto& [file, bit] : {std::pair<const char*, uint16_t>{"sensor_dropout", ABS_FAULT_WHEEL_SENSOR},
                                  {"sensor_dropout_ground", ABS_FAULT_GROUND_SENSOR}}) {
    const abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/" + file + ".toml");
    uint16_t seen = 0;
    bool manual = false;
    abs_hil::RunOptions opt;
    opt.on_period = [&](const abs_hil::PeriodView& v) {
      for (int w = 0; w < sc.aircraft.n_wheels; ++w)
        manual = manual || v.bcu.ch[w].sig.mode == ABS_WHEEL_MANUAL;
      for (uint16_t i = 0; i < v.n_out; ++i) {
        abs_bcu_status_t st;
        uint16_t ctr;
        if (v.bcu_out[i].id == ABS_ID_BCU_STATUS && abs_decode_bcu_status(&v.bcu_out[i], &st, &ctr) == ABS_MSG_OK)
          seen = static_cast<uint16_t>(seen | st.fault_word);
      }
    };
    const abs_hil::RunRecord r = abs_hil::run_in_process(sc, opt);
    EXPECT_TRUE(r.stopped) << file;
    EXPECT_TRUE(seen & bit) << file;
    EXPECT_FALSE(seen & ABS_FAULT_RDU_TIMEOUT) << file;
    EXPECT_FALSE(seen & ABS_FAULT_INPUT_GAP) << file;
    EXPECT_FALSE(manual) << file;
  }
}

// A frame fault with a wheel hits that EMAC's feedback alone, or the frames
// of that wheel's bank; without one, every frame of its kind.
TEST(FaultScenarios, AFrameFaultWithAWheelHitsThatEmacsFeedbackOnly) {
  std::vector<abs_can_frame_t> in;
  for (uint16_t i = 0; i < 2; ++i) {
    abs_emac_fb_t m{1e6f, false, false, 0};
    abs_can_frame_t f;
    ASSERT_EQ(abs_encode_emac_fb(&m, i, 0, &f), ABS_MSG_OK);
    in.push_back(f);
  }
  for (int wheel : {-1, 0, 1}) {
    abs_hil::FaultConfig c;
    c.kind = "frame_loss";
    c.frame = "emac_fb";
    c.wheel = wheel;
    abs_hil::FaultInjector inj({c}, 1e-3, 3);
    inj.begin_period(0.5);
    const std::vector<abs_can_frame_t> out = inj.to_bcu(in);
    if (wheel < 0) {
      EXPECT_TRUE(out.empty());
    } else {
      ASSERT_EQ(out.size(), 1u) << wheel;
      EXPECT_EQ(out[0].id, ABS_ID_EMAC_FB_BASE + static_cast<uint32_t>(1 - wheel)) << "the other EMAC's frame passes";
    }
  }
}

// frame_loss with burst_enter / burst_leave is a Gilbert-Elliott channel:
// over many periods it is bad a fraction enter / (enter + leave) of them, in
// bursts of 1 / leave periods on average, and loses every frame while bad.
TEST(FaultScenarios, ABurstyLossIsAGilbertElliottChannel) {
  abs_hil::FaultConfig c;
  c.kind = "frame_loss";
  c.frame = "emac_fb";
  c.burst_enter = 0.02;
  c.burst_leave = 0.2;
  abs_hil::FaultInjector inj({c}, 1e-3, 5);
  abs_emac_fb_t m{1e6f, false, false, 0};
  abs_can_frame_t f;
  ASSERT_EQ(abs_encode_emac_fb(&m, 0, 0, &f), ABS_MSG_OK);
  const int periods = 200000;
  int lost = 0, bursts = 0;
  bool was_lost = false;
  for (int k = 0; k < periods; ++k) {
    inj.begin_period(1e-3 * k);
    const bool now_lost = inj.to_bcu({f}).empty();
    lost += now_lost ? 1 : 0;
    bursts += (now_lost && !was_lost) ? 1 : 0;
    was_lost = now_lost;
  }
  const double bad = static_cast<double>(lost) / periods;
  EXPECT_NEAR(bad, 0.02 / 0.22, 0.01);
  EXPECT_NEAR(static_cast<double>(lost) / bursts, 1.0 / 0.2, 0.5) << "mean burst length, periods";
}

// frame_delay is a queue: every frame comes out delay_periods late while it
// stands, and at its end the frames still held come out first, in order; a
// later frame of the same ID waits behind them, so no stream is reordered
// (before, the first frames after the delay overtook the held ones, and the
// cockpit took a BCU_STATUS older than one it had: a caution seen going off,
// envelope stop 4692 of seed 7). Other IDs are not held back.
TEST(FaultScenarios, ADelayEndsWithoutReorderingAStream) {
  abs_hil::FaultConfig c;
  c.kind = "frame_delay";
  c.frame = "status";
  c.delay_periods = 5;
  c.start_s = 0.010;
  c.duration_s = 0.004;  // periods 10..13 delayed
  abs_hil::FaultInjector inj({c}, 1e-3, 3);
  std::vector<int> order;  // the alive counters of the status frames, as delivered
  std::vector<int> at;     // and the period each came out in
  int cmd_late = 0;
  for (int k = 0; k < 30; ++k) {
    inj.begin_period(1e-3 * k);
    abs_bcu_status_t st{};
    abs_can_frame_t fs, fc;
    ASSERT_EQ(abs_encode_bcu_status(&st, static_cast<uint16_t>(k & 0xF), &fs), ABS_MSG_OK);
    abs_bcu_cmd_t cmd{};
    ASSERT_EQ(abs_encode_bcu_cmd(&cmd, 0, static_cast<uint16_t>(k & 0xF), &fc), ABS_MSG_OK);
    bool cmd_now = false;
    for (const abs_can_frame_t& f : inj.to_plant({fs, fc})) {
      if (f.id == ABS_ID_BCU_STATUS) {
        order.push_back(f.data[1] & 0xF);
        at.push_back(k);
      } else {
        cmd_now = true;
      }
    }
    cmd_late += cmd_now ? 0 : 1;
  }
  ASSERT_EQ(order.size(), 30u);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], static_cast<int>(i & 0xF)) << i;
  EXPECT_EQ(at[10], 15) << "held for its 5 periods";
  EXPECT_EQ(at[13], 18);
  EXPECT_EQ(at[14], 18) << "the first frame after the delay waits behind the last held one";
  EXPECT_EQ(at[19], 19) << "and then the stream is on time again";
  EXPECT_EQ(cmd_late, 0) << "another ID is not held back";
}

TEST(FaultScenarios, TheNewSensorKindsChangeTheReadingAsDocumented) {
  auto run = [](abs_hil::FaultConfig f, double t, double v) {
    f.start_s = 1.0;
    abs_hil::FaultInjector inj({f}, 1e-3, 3);
    abs_plant::SensorReadings r;
    r.n_wheels = 2;
    if (t > 1.0) {  // the onset period first (a freeze takes its value there)
      inj.begin_period(1.0);
      r.ground_speed_mps = 50.0;
      inj.sensors(r);
    }
    inj.begin_period(t);
    r.ground_speed_mps = v;
    inj.sensors(r);
    return r.ground_speed_mps;
  };
  abs_hil::FaultConfig f;
  f.signal = "ground_speed";
  f.kind = "sensor_bias";
  f.bias = 3.0;
  EXPECT_DOUBLE_EQ(run(f, 0.5, 40.0), 40.0);
  EXPECT_DOUBLE_EQ(run(f, 1.5, 40.0), 43.0);
  f.kind = "sensor_gain";
  f.gain = 1.08;
  EXPECT_DOUBLE_EQ(run(f, 1.5, 40.0), 43.2);
  f.kind = "sensor_drift";
  f.rate = 2.0;
  EXPECT_NEAR(run(f, 1.5, 40.0), 41.0, 1e-9);
  f.kind = "sensor_stuck_bit";  // raw 0.01 m/s: 40 m/s is 4000 = 0b1111 1010 0000
  f.bit = 9;                    // 5.12 m/s, set in 4000
  f.level = 1;
  EXPECT_NEAR(run(f, 1.5, 40.0), 40.0, 1e-9);
  f.level = 0;
  EXPECT_NEAR(run(f, 1.5, 40.0), 40.0 - 5.12, 1e-9);
  f.bit = 4;                    // 0.16 m/s, clear in 4000
  f.level = 1;
  EXPECT_NEAR(run(f, 1.5, 40.0), 40.16, 1e-9);
  f.kind = "sensor_stuck";
  f.noise_std = 0.1;
  f.start_s = 0.0;
  abs_hil::FaultInjector inj({f}, 1e-3, 3);
  double sum = 0.0, sq = 0.0;
  for (int k = 0; k < 400; ++k) {
    abs_plant::SensorReadings r;
    r.n_wheels = 2;
    r.ground_speed_mps = 50.0 - 0.01 * k;  // the aircraft slows, the reading stays at 50
    inj.begin_period(0.001 * k);
    inj.sensors(r);
    sum += r.ground_speed_mps;
    sq += (r.ground_speed_mps - 50.0) * (r.ground_speed_mps - 50.0);
  }
  sum /= 2.0;  // sum / 200 below is the mean of the 400 samples
  EXPECT_NEAR(sum / 200.0, 50.0, 0.03);
  EXPECT_GT(std::sqrt(sq / 400.0), 0.08);
  EXPECT_LT(std::sqrt(sq / 400.0), 0.12);
}

TEST(FaultScenarios, CorruptFramesAreAllRejectedAndCounted) {
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/frame_corrupt.toml");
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
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/bcu_restart.toml");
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

// ---- The matrix at 80 m/s on the Table 1 runways ------------------------------------------
//
// Every fault of hil/scenarios/faults/ (its [[fault]] entries, unchanged) put
// into hil/scenarios/{dry,wet,icy}.toml: the same stop from 80 m/s with and
// without the fault. Judged by the property checker (abs_hil/properties.hpp):
// P1 (no lock) and P4 (stops; within 2.5 x the oracle on dry and wet), P6, P5
// for the ground-speed fault and P8 where it applies, and the distance at most
// a factor of the fault-free run, per kind and runway (kBounds80).

struct Bound80 {
  const char* name;      // test name
  const char* file;      // hil/scenarios/faults/<file>.toml supplies the [[fault]] entries
  double duration_s;     // > 0: every fault's duration replaced by this
  double dry, wet, icy;  // distance / fault-free distance, at most
  // "runway:P" pairs not asserted: the current firmware fails them (the
  // figures measured when they were left out are in the comment of the row)
  const char* left_out;
};

// The bounds. A fault that can take braking away for T s at the speed V it
// starts at (about 73 m/s on dry, 75 wet, 79.5 icy, 1 s into the stop) costs at
// most V T: per second of lost braking, 0.149 of the fault-free distance on dry
// (490.6 m), 0.116 on wet (647.0 m), 0.0156 on ice (5088 m). Each row takes the
// share of the braking the fault can remove and T = its duration plus the
// 0.3 s onset ramp after it, rounded up; measured ratios (dry / wet / icy) in
// the comment. Whole-stop faults are bounded by what they leave.
const Bound80 kBounds80[] = {
    // one of two brakes for 0.2 + 0.3 s; measured 1.0048 / 1.0003 / 1.0000
    // since the RDU flags the lost reading in a live frame (pair control for
    // its wheel); 1.011 / 1.0008 / - when it dropped the whole frame. On ice
    // the release cross-check blames the ground speed (the released wheel
    // spins up slowly on ice), so the rest of the stop runs on the wheels'
    // speed estimate with its re-anchoring releases (one brake of two for
    // 0.1 s every second: 5 % of the braking, docs/safety.md); measured 1.027.
    // icy P1 held since DEGRADED holds the last slip-controlled pressure
    // instead of ramping to 3 MPa (0.176 s above slip 0.9 before; 140.13 s
    // before the firmware learnt to estimate the speed from the wheels)
    {"sensor_dropout", "sensor_dropout", 0, 1.04, 1.03, 1.05, ""},
    // one brake for 0.5 + 0.3 s; measured 1.043 / 1.029 / 1.0008
    {"sensor_stuck", "sensor_stuck", 0, 1.06, 1.05, 1.007, ""},
    // the rest of the stop on the wheels' speed estimate (the ground-speed
    // verdict is latched for the brake application, docs/safety.md): P5's own
    // 15 % on dry and wet; on ice the re-anchoring releases take 5 % of the
    // braking; measured 1.123 / 1.127 / 1.027 (before the estimate: every
    // channel DEGRADED at 3 MPa, 1.624 / 1.265, and a wheel locked 141 s on ice)
    {"sensor_stuck_ground", "sensor_stuck_ground", 0, 1.15, 1.15, 1.05, ""},
    // the ground speed lost (flagged invalid, its frames alive) for 1 s: the
    // wheel-based estimate for the landing (not latched: it comes back, but
    // P5's 15 % bounds it); measured 1.0003 / 1.0002 / 1.0000
    {"sensor_dropout_ground", "sensor_dropout_ground", 0, 1.15, 1.15, 1.05, ""},
    // one brake for 0.1 + 0.3 s; measured 1.0065 / 1.0037 / 1.0000
    {"sensor_noise", "sensor_noise", 0, 1.03, 1.025, 1.004, ""},
    // one pressure loop open (holding) for 0.05 + 0.3 s; measured 1.0022 / 1.0012 / 1.0000
    {"sensor_bitflip", "sensor_bitflip", 0, 1.03, 1.025, 1.003, ""},
    // the ground speed frozen with 0.1 m/s of noise on it, drifting up at
    // 5 m/s^2: the ground observer blames it within 0.13-0.21 s, the rest of
    // the stop runs on the wheels; measured 1.061 / 1.063 / 1.030 and
    // 1.053 / 1.058 / 1.029
    {"sensor_freeze_noise_ground", "sensor_freeze_noise_ground", 0, 1.08, 1.08, 1.04, ""},
    {"sensor_drift_ground", "sensor_drift_ground", 0, 1.08, 1.08, 1.04, ""},
    // 3 m/s high, 8 % high: the step trips the rate check, the ground
    // observer bridges the refused samples on its prediction and blames the
    // value the reading comes back at; the stop runs on the wheels' estimate.
    // Before the bridging the reading was believed again 20 periods later
    // and P5 failed (1.117 / 1.223 / 1.028 and 1.195 / 1.332 / 1.028);
    // measured 1.062 / 1.069 / 1.028 and 1.083 / 1.107 / 1.029
    {"sensor_bias_ground", "sensor_bias_ground", 0, 1.09, 1.10, 1.04, ""},
    {"sensor_gain_ground", "sensor_gain_ground", 0, 1.11, 1.14, 1.04, ""},
    // bit 12 of one pressure reading stuck at 1 (0.82 MPa high): that brake
    // runs 0.82 MPa low; measured 1.0026 / 1.0003 / 1.0000
    {"sensor_stuck_bit_pressure", "sensor_stuck_bit_pressure", 0, 1.01, 1.01, 1.003, ""},
    // the EMAC_FB status bits: nothing the channel does changes with them
    // (the screw model is off while an EMAC reports saturation; the slow
    // EMAC that hides it still follows a slip loop at 80 m/s); measured
    // 1.0000 x 3 for each
    {"status_saturated_set", "status_saturated_set", 0, 1.003, 1.003, 1.003, ""},
    {"status_emac_fault_set", "status_emac_fault_set", 0, 1.003, 1.003, 1.003, ""},
    {"status_saturated_clear", "status_saturated_clear", 0, 1.003, 1.003, 1.003, ""},
    // measured 1.0000 x 3
    {"frame_loss_fb_one", "frame_loss_fb_one", 0, 1.003, 1.003, 1.003, ""},
    // measured 1.0001 / 1.0000 / 1.0000
    {"frame_loss_burst", "frame_loss_burst", 0, 1.003, 1.003, 1.003, ""},
    // every brake for 0.1 + 0.3 s; measured 1.0068 / 1.0003 / 1.0001
    {"frame_loss", "frame_loss", 0, 1.06, 1.05, 1.007, ""},
    // P8: a 10 ms gap of every RDU frame costs at most 0.3 %
    {"frame_loss_10ms", "frame_loss", 0.010, 1.003, 1.003, 1.003, ""},
    // 30 % of the frames for 1 s: at most 0.3 of the braking for 1 + 0.3 s; measured 1.0000 x 3
    {"frame_loss_random", "frame_loss_random", 0, 1.06, 1.05, 1.007, ""},
    // no command for 0.3 s: the EMAC holds, then stops the screw (pressure held):
    // at worst every brake ineffective for 0.3 + 0.3 s; measured 1.0001 / 1.0000 / 1.0000
    {"frame_loss_cmd", "frame_loss_cmd", 0, 1.09, 1.07, 1.01, ""},
    // 0.5 s of late, duplicated, reordered or corrupt frames: at worst every brake
    // for 0.5 + 0.3 s; measured 1.0022 / 1.0002 / 1.0000 (delay), 1.0000 (the others)
    {"frame_delay", "frame_delay", 0, 1.12, 1.10, 1.013, ""},
    {"frame_duplicate", "frame_duplicate", 0, 1.12, 1.10, 1.013, ""},
    {"frame_reorder", "frame_reorder", 0, 1.12, 1.10, 1.013, ""},
    {"frame_corrupt", "frame_corrupt", 0, 1.12, 1.10, 1.013, ""},
    // EMAC 0 at 15 % of its speed for the whole stop: the loop still tracks, its
    // pressure steps are slower, none lost: 2 %; measured 1.006 / 1.0007 / 1.0000
    {"emac_saturation", "emac_saturation", 0, 1.02, 1.02, 1.005, ""},
    // one of two brakes never applies: at most twice the distance (drag and
    // rolling friction only shorten it); measured 1.696 / 1.719 / 1.527
    {"actuator_stuck", "actuator_stuck", 0, 2.0, 2.0, 2.0, ""},
    // the BCU re-initialised at 1 s: brakes released and re-applied through the
    // onset ramp, every brake for at most 0.3 + 0.3 s; measured 1.0029 / 1.0001 / -
    {"bcu_restart", "bcu_restart", 0, 1.09, 1.07, 1.01, ""},
    // the same restart after the watchdog's 4.37 ms without a BCU; measured 1.0034 / 1.0005 / 1.0000
    {"bcu_hang", "bcu_hang", 0, 1.09, 1.07, 1.01, ""},
    // 3 ms without the BCU's periods, resumed: a P8 gap's bound; measured 1.0000 / 1.0000 / 1.0000
    {"bcu_overrun", "bcu_overrun", 0, 1.003, 1.003, 1.003, ""},
    // ice on 60-120 m from 1 s: about 43 m of it left under the aircraft, with
    // braking down to 0.05 / mu_peak, then spin-up and the onset ramp (0.3 s of
    // every brake): 43 m + 22 m; ice on ice changes nothing; measured 1.090 / 1.055 / -
    {"runway_patch", "runway_patch", 0, 1.14, 1.11, 1.005, ""},
};

struct Case80 {
  const char* runway;  // hil/scenarios/<runway>.toml
  Bound80 bound;
  double factor() const {
    const std::string r = runway;
    return r == "dry" ? bound.dry : r == "wet" ? bound.wet : bound.icy;
  }
  bool left_out(const std::string& id) const {
    return (std::string(" ") + bound.left_out + " ").find(" " + std::string(runway) + ":" + id + " ") !=
           std::string::npos;
  }
};

std::vector<Case80> cases80() {
  std::vector<Case80> v;
  for (const char* rw : {"dry", "wet", "icy"})
    for (const Bound80& b : kBounds80) v.push_back(Case80{rw, b});
  return v;
}

abs_hil::Scenario runway_scenario(const char* runway) {
  return abs_hil::load_scenario(kDir + "/../" + runway + ".toml");
}

struct Judged80 {
  abs_hil::RunRecord record;
  std::vector<abs_hil::PropertyResult> results;
};

Judged80 run_judged(const abs_hil::Scenario& sc, std::optional<double> reference_m) {
  abs_hil::RunFacts facts = abs_hil::facts_from_scenario(sc);
  facts.reference_distance_m = reference_m;
  abs_hil::PropertyChecker checker(facts, sc.simulation.bcu_period_s);
  std::vector<double> sig;
  abs_hil::RunOptions opt;
  opt.on_period = [&](const abs_hil::PeriodView& v) {
    sig.clear();
    for (int w = 0; w < sc.aircraft.n_wheels; ++w) {
      const abs_bcu_channel_signals_t& g = v.bcu.ch[w].sig;
      for (float x : {g.lambda, g.lambda_ref, g.x2d_pa, g.u_radps, g.u_sent_radps, g.d1_hat, g.d2_hat, g.e2_pa})
        sig.push_back(static_cast<double>(x));
      sig.push_back(v.nodes.held_command(w));
    }
    checker.sample(v.st, sig.data(), sig.size());
  };
  Judged80 j;
  j.record = abs_hil::run_in_process(sc, opt);
  j.results = checker.finish(j.record);
  return j;
}

class FaultMatrix80 : public ::testing::TestWithParam<Case80> {};

TEST_P(FaultMatrix80, NoLockStopsWithinItsDistanceBound) {
  const Case80& c = GetParam();
  const abs_hil::Scenario clean = runway_scenario(c.runway);
  abs_hil::Scenario sc = clean;
  sc.faults = abs_hil::load_scenario(kDir + "/" + c.bound.file + ".toml").faults;
  if (c.bound.duration_s > 0)
    for (auto& f : sc.faults) f.duration_s = c.bound.duration_s;
  sc.name = clean.name + "+" + c.bound.name;
  ASSERT_FALSE(sc.faults.empty());
  const abs_hil::RunRecord ref = abs_hil::run_in_process(clean, abs_hil::RunOptions{});
  ASSERT_TRUE(ref.stopped);
  const Judged80 j = run_judged(sc, ref.distance_m);
  const double ratio = j.record.distance_m / ref.distance_m;
  std::printf("%-4s %-20s distance %.1f m = %.4f x %.1f m (bound %.3f)\n", c.runway, c.bound.name,
              j.record.distance_m, ratio, ref.distance_m, c.factor());
  for (const auto& p : j.results)
    std::printf("  %s %-10s %s\n", p.id.c_str(), abs_hil::verdict_name(p.verdict), p.reason.c_str());
  for (const char* id : {"P1", "P4", "P5", "P6", "P8"}) {
    const abs_hil::PropertyResult* p = abs_hil::find_property(j.results, id);
    ASSERT_NE(p, nullptr);
    if (c.left_out(id)) continue;
    if (std::string(id) == "P5" || std::string(id) == "P8")  // where they apply, they hold
      EXPECT_NE(p->verdict, abs_hil::Verdict::violated) << id << ": " << p->reason;
    else
      EXPECT_EQ(p->verdict, abs_hil::Verdict::holds) << id << ": " << p->reason;
  }
  if (std::string(c.bound.name) == "frame_loss_10ms") {
    const abs_hil::PropertyResult* p8 = abs_hil::find_property(j.results, "P8");
    EXPECT_EQ(p8->verdict, abs_hil::Verdict::holds) << p8->reason;  // judged, not skipped
  }
  ASSERT_TRUE(j.record.stopped);
  EXPECT_LE(ratio, c.factor()) << j.record.distance_m << " m against " << ref.distance_m << " m without the fault";
  RecordProperty("distance_ratio", std::to_string(ratio));
}

INSTANTIATE_TEST_SUITE_P(Runways, FaultMatrix80, ::testing::ValuesIn(cases80()),
                         [](const ::testing::TestParamInfo<Case80>& i) {
                           return std::string(i.param.runway) + "_" + i.param.bound.name;
                         });

TEST(FaultScenarios, EveryKindHasADistanceBoundAt80) {
  for (const Expect& e : kMatrix) {
    bool found = false;
    for (const Bound80& b : kBounds80) found = found || std::string(b.file) == e.file;
    EXPECT_TRUE(found) << e.file;
  }
}

}  // namespace
