// Off-nominal hazards of docs/safety.md (issue 12), each a scenario file of
// hil/scenarios/hazards/ run in the in-process loop against the same scenario
// without its fault. What each asserts is the property it is named after.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "abs/bcu.h"
#include "abs/messages.h"
#include "abs_hil/closed_loop.hpp"
#include "abs_hil/judged_run.hpp"
#include "abs_hil/properties.hpp"
#include "abs_hil/scenario.hpp"

namespace {

const std::string kDir = ABS_HAZARD_SCENARIO_DIR;

struct Seen {
  double over_demand_s = 0.0;  // P3 as the property checker judges it: the worst stretch above the
                               // pedal + 0.3 MPa beyond what the screw needs at full speed
  double lock_s = 0.0;       // P1 as the property checker judges it: time any wheel had slip > 0.9 above
                             // 5 m/s, in manual only once the reacting pilot could have acted
  uint16_t faults = 0;       // OR of every fault word the BCU reported
  bool degraded = false;     // any channel DEGRADED or MANUAL
  bool manual = false;       // any channel MANUAL
  bool released = false;     // a locked-wheel release
  bool finite = true;
};

// A sensor fault of `kind` on `signal` (wheel -1: every wheel) from start_s;
// the kind's own key (rate, bias, noise_std) is set by the caller.
abs_hil::FaultConfig sensor_fault(const char* kind, const char* signal, int wheel, double start_s) {
  abs_hil::FaultConfig f;
  f.kind = kind;
  f.signal = signal;
  f.wheel = wheel;
  f.start_s = start_s;
  return f;
}

abs_hil::RunRecord run(const abs_hil::Scenario& sc, Seen* seen) {
  abs_hil::RunOptions opt;
  const double dt = sc.simulation.bcu_period_s;
  opt.on_period = [&](const abs_hil::PeriodView& v) {
    if (!seen) return;
    for (int w = 0; w < sc.aircraft.n_wheels; ++w) {
      if (v.bcu.ch[w].sig.mode == ABS_WHEEL_DEGRADED || v.bcu.ch[w].sig.mode == ABS_WHEEL_MANUAL)
        seen->degraded = true;
      if (v.bcu.ch[w].sig.mode == ABS_WHEEL_MANUAL) seen->manual = true;
      if (!std::isfinite(v.bcu.ch[w].sig.u_radps) || !std::isfinite(v.nodes.held_command(w))) seen->finite = false;
    }
    for (uint16_t i = 0; i < v.n_out; ++i) {
      if (v.bcu_out[i].id != ABS_ID_BCU_STATUS) continue;
      abs_bcu_status_t s;
      uint16_t ctr;
      if (abs_decode_bcu_status(&v.bcu_out[i], &s, &ctr) == ABS_MSG_OK) {
        seen->faults |= s.fault_word;
        if (s.status_word & ABS_STATUS_LOCK_RELEASE) seen->released = true;
      }
    }
  };
  abs_hil::JudgedRun j = abs_hil::run_judged(sc, opt, std::nullopt, false);
  if (seen) {
    seen->lock_s = abs_hil::find_property(j.properties, "P1")->measured;
    seen->over_demand_s = abs_hil::find_property(j.properties, "P3")->measured;
  }
  (void)dt;
  return j.record;
}

struct Pair {
  abs_hil::RunRecord with, without;
  Seen seen;
};

// A hazard file of kDir run with its faults, what the BCU showed in seen.
abs_hil::RunRecord run_file(const std::string& file, Seen* seen) {
  const abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/" + file);
  EXPECT_FALSE(sc.faults.empty()) << file;
  return run(sc, seen);
}

Pair both(const std::string& file) {
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/" + file);
  EXPECT_FALSE(sc.faults.empty()) << file;
  Pair p;
  p.with = run(sc, &p.seen);
  sc.faults.clear();
  p.without = run(sc, nullptr);
  std::printf("%-22s distance %.1f m, without the fault %.1f m (x %.4f), oracle x %.3f, lock %.3f s, faults 0x%04x\n",
              file.c_str(), p.with.distance_m, p.without.distance_m, p.with.distance_m / p.without.distance_m,
              p.with.oracle_ratio, p.seen.lock_s, p.seen.faults);
  return p;
}

// P5 on a hazard whose ground speed is blamed: the fault seen, the stop at
// most 15 % longer than without the fault, no wheel locked.
Pair expect_ground_blamed_within_15_percent(const std::string& file) {
  Pair p = both(file);
  EXPECT_TRUE(p.with.stopped) << file;
  EXPECT_TRUE(p.seen.faults & ABS_FAULT_GROUND_SENSOR) << file;
  EXPECT_LE(p.with.distance_m, 1.15 * p.without.distance_m) << file;
  EXPECT_LE(p.seen.lock_s, 0.1) << file;
  return p;
}

}  // namespace

// P5: a stuck ground speed costs at most 15 % distance on dry and wet, and the
// wheels never lock (locked-wheel protection and slip control stay active).
TEST(Hazards, GroundSpeedLostCostsAtMostFifteenPercent) {
  for (const char* r : {"dry", "wet"}) {
    Pair p = expect_ground_blamed_within_15_percent(std::string("ground_lost_") + r + ".toml");
    EXPECT_TRUE(p.seen.finite) << r;
  }
}

// P5 when the ground speed fails before the brakes' deceleration is known
// (envelope stop 7180 of seed 7: 2.56 m/s low for 1 s from 1 s after brake
// application, a bit flipped). The observer blames it at its onset, and the
// wheels' estimate comes down to a released wheel that has spun up: 1.10 x
// the fault-free stop, 1.25 x before (the estimate fell too slowly and held
// one brake released for 2 s).
TEST(Hazards, GroundSpeedLostEarlyCostsAtMostFifteenPercent) {
  expect_ground_blamed_within_15_percent("ground_glitch_early_dry.toml");
}

// The ground speed's bit 13 stuck high for 1.5 s, 81.92 m/s more (sensor-fault
// stop 4184 of seed 7). The rate check refuses the step for 0.1 s and then
// takes the new value; the observer judges the value it comes back at against
// its bridge and blames the reading before the BCU uses it. Before, the BCU
// believed 116 m/s for 1 s and its wheel-based estimate started there: 19 s of
// brakes released under a 5 MPa pedal, 8.5 x the oracle.
TEST(Hazards, AGroundSpeedThatStepsHighIsBlamedBeforeItReleasesTheBrakes) {
  expect_ground_blamed_within_15_percent("ground_bit_stuck_high_dry.toml");
}

// The same kind of step at 5 m/s (bit 12 flipped, sensor-fault stop 7496 of
// seed 7), where the observer is off and the stepped value is taken and
// blamed only later: the wheel-based estimate starts at 45 m/s over wheels at
// 3.7 m/s. Every brake released and every wheel spun up, no brake holds a
// wheel back: the estimate is the fastest wheel, however far below it. Before,
// the estimate fell at its 0.5 m/s^2 floor and the brakes stayed released
// (1.56 x the fault-free stop, P5).
TEST(Hazards, SpunUpFreeWheelsCorrectAnEstimateThatStartedHigh) {
  expect_ground_blamed_within_15_percent("ground_bit_flip_slow_dry.toml");
}

// Every wheel's reading with bit 13 flipped for 0.28 s (the RDU's wheel data,
// sensor-fault stop 6237 of seed 7): every reading steps 82 rad/s above the
// aircraft at once, so the wheel data is condemned, not the ground speed
// (anti-skid inoperative, the caution), and the readings are believed again
// once the flip ends and they follow the aircraft. Before, the ground speed
// was blamed and the wheel-based estimates started far above the aircraft:
// the locked-wheel check read the free wheels as locked and held the brakes
// released under a 10 MPa pedal to 7.4 s (3.1 x the oracle, P4).
TEST(Hazards, WheelReadingsFlippedHighBrieflyLeaveTheBrakesWorking) {
  Pair p = both("wheels_bitflip_brief_dry.toml");
  ASSERT_TRUE(p.with.stopped);
  EXPECT_TRUE(p.seen.faults & ABS_FAULT_WHEEL_SENSOR);
  EXPECT_FALSE(p.seen.faults & ABS_FAULT_GROUND_SENSOR);
  EXPECT_LE(p.with.distance_m, 1.15 * p.without.distance_m);
  EXPECT_LE(p.seen.lock_s, 0.1);
}

// The same on ice, where the speed estimate must not drift below the aircraft:
// without the re-anchoring releases the wheels locked for 70 s (P1).
TEST(Hazards, GroundSpeedLostOnIceDoesNotLock) {
  Pair p = both("ground_lost_icy.toml");
  ASSERT_TRUE(p.with.stopped);
  EXPECT_LE(p.seen.lock_s, 0.1);
  EXPECT_LE(p.with.distance_m, 1.15 * p.without.distance_m);
}

// P4: without any wheel-speed frame the BCU still brakes: anti-skid
// inoperative (MANUAL), the EMACs follow the pedal, the caution lights and the
// reacting pilot eases the pedal to the technique's limit ([pilot]
// caution_response); the stop is within 2.5 x the oracle and no wheel stays
// locked once the pilot could act (P1 in manual). Before manual reversion the
// BCU braked at 3 MPa whatever the pedal; before that, touchdown protection
// held the brakes off for the whole roll.
TEST(Hazards, NoWheelSpeedFramesStillBrakes) {
  for (const char* r : {"dry", "wet"}) {
    Pair p = both(std::string("no_rdu_") + r + ".toml");
    ASSERT_TRUE(p.with.stopped) << r;
    EXPECT_TRUE(p.seen.faults & ABS_FAULT_RDU_TIMEOUT) << r;
    EXPECT_TRUE(p.seen.manual) << r;
    EXPECT_TRUE(std::isfinite(p.with.pilot_reacted_s)) << r;
    EXPECT_LE(p.with.caution_first_s, 0.1) << r;
    EXPECT_LE(p.with.distance_m, 2.5 * p.with.oracle_distance_m) << r;
    EXPECT_LE(p.seen.lock_s, 0.1) << r;
  }
}

// P1 with a wheel's speed reading stuck at a plausible value (campaign
// stops 6244 on wet and 9647 on dry, seed 7 of laws.toml): the stuck check
// condemns the sensor within 30-80 ms and releases that wheel for 0.3 s
// before pair control. Before, the slip loop applied on the frozen reading
// until the wheel locked, the overspeed check condemned it 1.2 s later, and
// 3 MPa held it locked: 2.86 s above slip 0.9 on wet, 0.26 s on dry.
// Every wheel's reading frozen, with noise on it (the RDU's wheel data; a
// common-mode fault), at brake application or 2 s into the stop, fixed
// reference and the automatic one on dry: no wheel follows the aircraft, so every wheel speed is condemned
// and the channels go MANUAL (the caution lit), rather than the ground speed
// being blamed and the estimate running on the frozen readings, which locked
// both wheels for the stop (11.8 s dry, 17.5 s wet, 139-142 s on ice).
// Measured: MANUAL after 0.15-0.55 s (at application) and 0.6-1.3 s (2 s in),
// wheels locked 0.8-1.5 s in all; at application on dry and wet no lock
// counts for P1 (the manual reversion comes before the pilot could act).
TEST(Hazards, EveryWheelReadingFrozenGoesManualInsteadOfLockingForTheStop) {
  for (const char* runway : {"dry", "wet", "icy", "auto/dry"}) {
    for (const double start : {0.0, 2.0}) {
      abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/../" + runway + ".toml");
      abs_hil::FaultConfig f;
      f.kind = "sensor_stuck";
      f.signal = "wheel_speed";
      f.wheel = -1;
      f.noise_std = 0.2;
      f.start_s = start;
      sc.faults.push_back(f);
      Seen seen;
      const abs_hil::RunRecord r = run(sc, &seen);
      const std::string what = std::string(runway) + " from " + std::to_string(start) + " s";
      EXPECT_TRUE(seen.manual) << what;
      EXPECT_TRUE(r.stopped) << what;
      EXPECT_LE(r.locked_wheel_s, 1.6) << what;
      if (start == 0.0 && std::string(runway) != "icy") EXPECT_LE(seen.lock_s, 0.1) << what;
      // the reference's search let the brakes go, the free wheels' readings judged: 0.9 s locked
      if (start == 2.0 && std::string(runway) == "auto/dry") EXPECT_LE(r.locked_wheel_s, 1.0) << what;
    }
  }
}

// One wheel's reading frozen with noise on it (0.2 rad/s rms), 2 s into the
// stop, on dry, wet and ice with the fixed reference and on dry and wet with
// the automatic one: the reading stands while the partner's rim falls with
// the aircraft and the slip loop raises that brake, and the sensor is
// condemned before the wheel locks (0.15-0.56 s after the freeze, no lock).
// Frozen at brake application on dry and wet: it reads no slip under a brake
// no tyre without slip could hold, condemned at 0.13-0.14 s (at most 0.026 s
// above slip 0.9). Before, only a reading repeated bit for bit was stuck: the
// wheel locked for 0.2-1.0 s (P1) until the overspeed check caught the
// reading above the aircraft. With the automatic reference on ice (its
// search had just let the brake go, so the brake's rise was not the
// partner's) the loop drove the brake past what the partner's tyre passes:
// found by the wheel's own equation (tyre_exceeded), no lock. Ice at brake
// application is still open (docs/safety.md).
TEST(Hazards, OneWheelReadingFrozenWithNoiseLocksNoWheel) {
  struct Case {
    const char* runway;
    double start;
  };
  for (const Case c : {Case{"dry", 2.0}, {"wet", 2.0}, {"icy", 2.0}, {"auto/dry", 2.0}, {"auto/wet", 2.0},
                       {"auto/icy", 2.0},
                       {"dry", 0.0}, {"wet", 0.0}, {"auto/dry", 0.0}, {"auto/wet", 0.0}}) {
    const char* runway = c.runway;
    abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/../" + runway + ".toml");
    abs_hil::FaultConfig f = sensor_fault("sensor_stuck", "wheel_speed", 0, c.start);
    f.noise_std = 0.2;
    sc.faults.push_back(f);
    Seen seen;
    const abs_hil::RunRecord r = run(sc, &seen);
    const std::string what = std::string(runway) + " from " + std::to_string(c.start) + " s";
    EXPECT_TRUE(r.stopped) << what;
    EXPECT_TRUE(seen.faults & ABS_FAULT_WHEEL_SENSOR) << what;
    EXPECT_TRUE(seen.degraded) << what;
    EXPECT_LE(seen.lock_s, 0.1) << what;
    EXPECT_TRUE(seen.finite) << what;
  }
}

// Healthy wheel readings onto a grippier runway under a ground speed with 1
// m/s of noise (sensor-fault stop 789 of seed 7, ice then wet, the fixed
// reference told icy): on the change one tyre passed 3.5 times its partner's
// within 40 ms. The first version of the rule on a brake its tyre cannot be
// passing, bounded by the partner alone, condemned the leading wheel and it
// locked; the wheel's own most (free until the pair agrees) is its bound now.
TEST(Hazards, AGrippierRunwayUnderANoisyGroundSpeedCondemnsNoWheel) {
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/ground_noise_onto_wet.toml");
  ASSERT_FALSE(sc.faults.empty());
  Seen seen;
  const abs_hil::RunRecord r = run(sc, &seen);
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(seen.faults & ABS_FAULT_WHEEL_SENSOR);
  EXPECT_LE(seen.lock_s, 0.1);
  EXPECT_TRUE(seen.finite);
}

// One wheel's reading drifting 10 rad/s a second off its wheel from 2 s in,
// up or down, on dry and wet with the fixed and the automatic reference. Up:
// the slip loop holds the read slip while the wheel goes past the peak to a
// lock in 6 s; the pair reads equal slips and the brakes part, the drifting
// wheel's falling (pair_parts), or, with the automatic reference walked to
// its floor, it reads too little slip for its brake (thin_slip). Before, the
// overspeed check found it 0.5-0.9 s after the lock (P1). Down: the brakes
// part the same way, found 3.4-3.8 s in (10 s before on dry). Ice is open:
// its brakes are too light and its curve too flat to part (docs/safety.md).
TEST(Hazards, OneWheelReadingDriftingLocksNoWheel) {
  for (const char* runway : {"dry", "wet", "auto/dry", "auto/wet"}) {
    for (const double rate : {10.0, -10.0}) {
      abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/../" + runway + ".toml");
      abs_hil::FaultConfig f = sensor_fault("sensor_drift", "wheel_speed", 0, 2.0);
      f.rate = rate;
      sc.faults.push_back(f);
      Seen seen;
      const abs_hil::RunRecord r = run(sc, &seen);
      const std::string what = std::string(runway) + " at " + std::to_string(rate) + " rad/s^2";
      EXPECT_TRUE(r.stopped) << what;
      EXPECT_TRUE(seen.faults & ABS_FAULT_WHEEL_SENSOR) << what;
      EXPECT_LE(seen.lock_s, 0.1) << what;
      EXPECT_TRUE(seen.finite) << what;
    }
  }
}

// The ground speed drifting down 2 m/s^2 from 2 s in, within what the ground
// observer allows on dry (20 % of the deceleration and 1 m/s^2): the wheels
// read less slip than they have. With the automatic reference both references
// walked to the search's floor under firm brakes and both wheels locked for
// 2.4 s with the caution off. Every wheel now reads too little slip for its
// brake while the rims fall with the aircraft: the ground speed is blamed
// (thin_every), and the wheel-based estimate stops the aircraft within P5's
// 15 % of the stop without the fault.
TEST(Hazards, AGroundSpeedDriftingDownLocksNoWheel) {
  for (const char* runway : {"dry", "wet", "auto/dry", "auto/wet"}) {
    abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/../" + runway + ".toml");
    const abs_hil::RunRecord clean = run(sc, nullptr);
    abs_hil::FaultConfig f = sensor_fault("sensor_drift", "ground_speed", -1, 2.0);
    f.rate = -2.0;
    sc.faults.push_back(f);
    Seen seen;
    const abs_hil::RunRecord r = run(sc, &seen);
    EXPECT_TRUE(r.stopped) << runway;
    EXPECT_TRUE(seen.faults & ABS_FAULT_GROUND_SENSOR) << runway;
    EXPECT_LE(seen.lock_s, 0.1) << runway;
    EXPECT_LE(r.distance_m, 1.15 * clean.distance_m) << runway;
    EXPECT_TRUE(seen.finite) << runway;
  }
}

// A pressure reading 1.6 MPa high from power-up, before the screw model
// starts (the screw check cannot see it): the pressure loop closing on it
// holds the true brake 1.6 MPa below its demand, and the slip loop raises the
// demand until the wheel slips. Counted from 0, that reading is a brake on a
// wheel rolling at no slip, and the first version of thin_slip condemned the
// healthy wheel speed at brake application (P10 on dry and wet, P4 and P10 on
// ice). Counted from what it read at rest, it is not: no wheel speed is
// condemned, and the stop is within 1 % of the one without the fault.
TEST(Hazards, APressureReadingOffsetFromPowerUpCondemnsNoWheelSpeed) {
  for (const char* runway : {"dry", "wet", "icy", "auto/dry"}) {
    abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/../" + runway + ".toml");
    const abs_hil::RunRecord clean = run(sc, nullptr);
    abs_hil::FaultConfig f = sensor_fault("sensor_bias", "pressure", 1, 0.0);
    f.bias = 1.64e6;
    sc.faults.push_back(f);
    Seen seen;
    const abs_hil::RunRecord r = run(sc, &seen);
    EXPECT_TRUE(r.stopped) << runway;
    EXPECT_FALSE(seen.faults & ABS_FAULT_WHEEL_SENSOR) << runway;
    EXPECT_FALSE(seen.degraded) << runway;
    EXPECT_LE(seen.lock_s, 0.1) << runway;
    EXPECT_LE(r.distance_m, 1.01 * clean.distance_m) << runway;
  }
}

// Every wheel's reading frozen with noise on it (0.2 rad/s rms) 2 s into the
// stop: the slip loops read their slips falling and raise every brake, and
// every rim stands within a tenth of the ground speed's fall (rims_frozen).
// Every wheel speed is condemned 0.21-0.28 s after the freeze (0.64 s on wet
// with the automatic reference, whose search lets the brakes go first) and
// the channels go MANUAL; before, only once the readings stood above the
// aircraft (0.6-0.75 s), the wheels locked 0.9-1.0 s past what the reacting
// pilot could have caught (P1). Ice is open (docs/safety.md).
TEST(Hazards, EveryWheelReadingFrozenWithNoiseLocksNoWheel) {
  for (const char* runway : {"dry", "wet", "auto/dry", "auto/wet"}) {
    abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/../" + runway + ".toml");
    abs_hil::FaultConfig f = sensor_fault("sensor_stuck", "wheel_speed", -1, 2.0);
    f.noise_std = 0.2;
    sc.faults.push_back(f);
    Seen seen;
    const abs_hil::RunRecord r = run(sc, &seen);
    EXPECT_TRUE(r.stopped) << runway;
    EXPECT_TRUE(seen.faults & ABS_FAULT_WHEEL_SENSOR) << runway;
    EXPECT_TRUE(seen.manual) << runway;
    EXPECT_LE(seen.lock_s, 0.1) << runway;
    EXPECT_TRUE(seen.finite) << runway;
  }
}

TEST(Hazards, AStuckWheelReadingLocksNoWheel) {
  for (const char* r : {"wet", "dry"}) {
    Pair p = both(std::string("wheel_stuck_") + r + ".toml");
    ASSERT_TRUE(p.with.stopped) << r;
    EXPECT_TRUE(p.seen.faults & ABS_FAULT_WHEEL_SENSOR) << r;
    EXPECT_TRUE(p.seen.degraded) << r;
    EXPECT_LE(p.seen.lock_s, 0.1) << r;
    EXPECT_LE(p.with.distance_m, 1.05 * p.without.distance_m) << r;
    EXPECT_TRUE(p.seen.finite) << r;
  }
}

// P4 and P5 with the ground speed stuck above the aircraft (campaign stop
// 5375, partial pedal on dry; and wet at full pedal from 60 m/s): the slip
// loop released both brakes on the slip the frozen reading gave the wheels,
// and the free wheels kept reading it for the whole fault (dry: 1.39 x the
// stop without the fault, 2.81 x the oracle). The free-slip check condemns
// the ground speed, and the wheel-based estimate falls at the deceleration
// measured before the reading froze (measured on readings that change).
TEST(Hazards, AGroundSpeedStuckAboveTheAircraftIsCondemned) {
  for (const char* r : {"dry", "wet"}) {
    Pair p = both(std::string("ground_stuck_") + r + ".toml");
    ASSERT_TRUE(p.with.stopped) << r;
    EXPECT_TRUE(p.seen.faults & ABS_FAULT_GROUND_SENSOR) << r;
    EXPECT_LE(p.with.distance_m, 1.15 * p.without.distance_m) << r;
    EXPECT_LE(p.with.distance_m, 2.5 * p.with.oracle_distance_m) << r;
    EXPECT_LE(p.seen.lock_s, 0.1) << r;
    EXPECT_TRUE(p.seen.finite) << r;
  }
}

// P8: a 10 ms gap in every input stream is ridden through: reported, no
// DEGRADED, no release, at most 0.3 % distance.
TEST(Hazards, TenMillisecondGapIsRiddenThrough) {
  for (const char* r : {"dry", "wet"}) {
    Pair p = both(std::string("gap_10ms_") + r + ".toml");
    ASSERT_TRUE(p.with.stopped) << r;
    EXPECT_TRUE(p.seen.faults & ABS_FAULT_INPUT_GAP) << r;
    EXPECT_FALSE(p.seen.faults & (ABS_FAULT_RDU_TIMEOUT | ABS_FAULT_FB_TIMEOUT)) << r;
    EXPECT_FALSE(p.seen.degraded) << r;
    EXPECT_FALSE(p.seen.released) << r;
    EXPECT_LE(p.with.distance_m, 1.003 * p.without.distance_m) << r;
  }
}

// Finding 3: a pedal step from 3 to 10 MPa at 2 s. While the pedal limits the
// brake, the slip law must not wind up (d1_hat frozen while the pedal clamps
// x_2d); before, the slip reached 1.0 on dry and 0.52 on wet. The step to full
// pedal still overshoots the slip constraint a little (0.179 against 0.17 on
// dry, 0.132 against 0.13 on wet, measured 2026-12-14): d1_hat adapts again
// once x_2d is clamped by p_max, which the automatic reference needs on a
// runway change. Bound: lambda_p + 0.02, and no lock, no release.
TEST(Hazards, PedalStepDoesNotWindUpTheSlipLoop) {
  for (const char* r : {"dry", "wet"}) {
    abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/../pilot/step_" + r + ".toml");
    Seen seen;
    const abs_hil::RunRecord rec = run(sc, &seen);
    std::printf("step_%s: max slip %.4f (lambda_p %.3f), lock %.3f s, distance %.1f m\n", r, rec.max_slip,
                rec.lambda_p, seen.lock_s, rec.distance_m);
    ASSERT_TRUE(rec.stopped) << r;
    EXPECT_LE(rec.max_slip, rec.lambda_p + 0.02) << r;
    EXPECT_EQ(seen.lock_s, 0.0) << r;
    EXPECT_FALSE(seen.released) << r;  // no locked-wheel release was needed
  }
}

// Frames late (docs/safety.md section 3, round trip): campaign stop 170 on ice
// with the delay swept. A delay of the loop through the EMACs is seen from the
// command stamp their pressure frames echo: beyond 8 periods of round trip the
// bank holds its pressure (ABS_FAULT_LATENCY) and no wheel locks. Before the
// check, every frame 8 periods late or more each way locked the wheels for
// 0.13-0.33 s. A delay of the RDU's frames alone cannot be seen (no stamp in
// RDU_SENSOR); the design bound is 16 periods, ridden through.
TEST(Hazards, LateFramesAreSeenAndLockNoWheel) {
  const abs_hil::Scenario base = abs_hil::load_scenario(kDir + "/delay_all_icy.toml");
  ASSERT_EQ(base.faults.size(), 1u);
  abs_hil::Scenario clean = base;
  clean.faults.clear();
  const abs_hil::RunRecord without = run(clean, nullptr);
  struct Case { const char* frame; int delay; int round_trip; };
  // round trip as the BCU counts it: the delay on each way it passes (the
  // frames of one period are answered within that period)
  const Case cases[] = {{"all", 4, 8},       {"all", 8, 16},      {"all", 11, 22},  {"all", 20, 40},
                        {"emac_fb", 12, 12}, {"emac_fb", 20, 20}, {"cmd", 12, 12},  {"cmd", 20, 20},
                        {"rdu", 8, 0},       {"rdu", 16, 0}};
  for (const Case& c : cases) {
    abs_hil::Scenario sc = base;
    sc.faults[0].frame = c.frame;
    sc.faults[0].delay_periods = c.delay;
    Seen seen;
    const abs_hil::RunRecord r = run(sc, &seen);
    const std::string what = std::string(c.frame) + " late by " + std::to_string(c.delay);
    std::printf("%-18s lock %.3f s, distance x %.3f, faults 0x%04x\n", what.c_str(), seen.lock_s,
                r.distance_m / without.distance_m, seen.faults);
    ASSERT_TRUE(r.stopped) << what;
    EXPECT_LE(seen.lock_s, 0.1) << what;
    EXPECT_LE(r.distance_m, 1.15 * without.distance_m) << what;
    // a round trip beyond 8 periods is reported; one the EMACs answer at once is not
    EXPECT_EQ((seen.faults & ABS_FAULT_LATENCY) != 0u, c.round_trip > 8) << what;
  }
}


// Weight on wheels is an input with its own plausibility (docs/safety.md
// section 1): the switch reading open for 1 s while the wheels roll at the
// aircraft's speed reaches the BCU and clears nothing: the stop is the
// fault-free one to the millimetre, no caution.
TEST(Hazards, AWeightOnWheelsGlitchClearsNothing) {
  abs_hil::Scenario sc = abs_hil::load_scenario(std::string(ABS_HAZARD_SCENARIO_DIR) + "/../degraded/wow_glitch_dry.toml");
  ASSERT_EQ(sc.faults.size(), 1u);
  abs_hil::RunOptions opt;
  int open_periods = 0;
  opt.on_period = [&](const abs_hil::PeriodView& v) { open_periods += v.bcu.in.weight_on_wheels ? 0 : 1; };
  const abs_hil::RunRecord with = abs_hil::run_in_process(sc, opt);
  sc.faults.clear();
  const abs_hil::RunRecord without = abs_hil::run_in_process(sc, abs_hil::RunOptions{});
  EXPECT_GE(open_periods, 990);  // the glitch reached the BCU
  EXPECT_LE(open_periods, 1010);
  EXPECT_DOUBLE_EQ(with.distance_m, without.distance_m);
  EXPECT_TRUE(std::isnan(with.caution_first_s));
}

// One brake's pressure reading frozen with noise on it (37 kPa, a stuck
// transducer with dither) for 2 s under a partial pedal, on dry and wet, with
// the fixed and the automatic reference: the slip loop chases the noise and
// the screw wanders while the reading stands. Sensor campaign stops 7981 and
// 6101: the screw model, drawn after the reading on 0.25 s, condemned it
// 1.4 s late and its open-loop estimate started 0.3 MPa below the brake; and
// a reading frozen at the pressure the loop held met that estimate, was
// believed again every 0.5 s and condemned again as the loop chased its
// noise. The brake stood 0.3-0.5 MPa above the pedal for 7-13 s (P3). The
// estimate now starts from the model as it was when the reading last agreed
// with it within a quarter of the allowance, and a reading is believed again
// only once it has followed the screw through a travel of three allowances.
TEST(Hazards, APressureReadingFrozenWithNoiseKeepsTheBrakeUnderThePedal) {
  for (const char* file : {"pressure_frozen_noisy_dry.toml", "pressure_frozen_at_pedal_dry.toml"}) {
    Seen seen;
    const abs_hil::RunRecord r = run_file(file, &seen);
    EXPECT_TRUE(r.stopped) << file;
    EXPECT_TRUE(seen.faults & ABS_FAULT_PRESSURE_SENSOR) << file;
    EXPECT_LE(seen.over_demand_s, 0.05) << file;
  }
  for (const char* runway : {"dry", "wet", "auto/dry", "auto/wet"}) {
    abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/../" + runway + ".toml");
    sc.pilot.demand_pa = 3.6e6;
    abs_hil::FaultConfig f = sensor_fault("sensor_stuck", "pressure", 1, 2.0);
    f.duration_s = 2.0;
    f.noise_std = 37e3;
    sc.faults.push_back(f);
    Seen seen;
    const abs_hil::RunRecord r = run(sc, &seen);
    EXPECT_TRUE(r.stopped) << runway;
    EXPECT_TRUE(seen.faults & ABS_FAULT_PRESSURE_SENSOR) << runway;
    EXPECT_LE(seen.over_demand_s, 0.05) << runway;
    EXPECT_LE(seen.lock_s, 0.1) << runway;
  }
}

// Every wheel's reading frozen, with noise on it, while the slip loops brake
// (docs/safety.md section 2, "The brakes' torque against the aircraft's
// deceleration"): the wheels' brakes no longer reach the ground, the readings
// stand, and both are condemned before a lock costs P1.
TEST(Hazards, EveryWheelFrozenWithNoiseIsFoundBeforeALockCounts) {
  for (const char* file : {"wheels_frozen_noisy_wet.toml", "wheels_frozen_noisy_onto_ice.toml"}) {
    Seen seen;
    const abs_hil::RunRecord r = run_file(file, &seen);
    EXPECT_TRUE(r.stopped) << file;
    EXPECT_TRUE(seen.faults & ABS_FAULT_WHEEL_SENSOR) << file;
    EXPECT_TRUE(seen.manual) << file;
    EXPECT_LE(seen.lock_s, 0.1) << file;
  }
}

// A freeze of every wheel's reading that ends: the condemned readings are
// believed again once they read like live wheels, and anti-skid comes back
// (docs/safety.md section 2, "A condemned wheel speed believed again").
TEST(Hazards, WheelReadingsThatComeBackBringAntiSkidBack) {
  abs_hil::Scenario sc = abs_hil::load_scenario(kDir + "/wheels_frozen_briefly_wet.toml");
  ASSERT_FALSE(sc.faults.empty());
  Seen seen;
  bool antiskid_after = false;
  const double end_s = sc.faults[0].start_s + sc.faults[0].duration_s;
  const double dt = sc.simulation.bcu_period_s;
  abs_hil::RunOptions opt;
  opt.on_period = [&](const abs_hil::PeriodView& v) {
    if (double(v.k) * dt > end_s + 1.0 && v.bcu.ch[0].sig.mode == ABS_WHEEL_ANTISKID &&
        v.bcu.ch[1].sig.mode == ABS_WHEEL_ANTISKID)
      antiskid_after = true;
  };
  (void)abs_hil::run_in_process(sc, opt);
  const abs_hil::RunRecord r = run(sc, &seen);
  abs_hil::Scenario clean = sc;
  clean.faults.clear();
  const abs_hil::RunRecord r0 = run(clean, nullptr);
  EXPECT_TRUE(r.stopped);
  EXPECT_TRUE(seen.faults & ABS_FAULT_WHEEL_SENSOR);  // found, and the caution lit
  EXPECT_TRUE(antiskid_after);
  EXPECT_LE(r.distance_m, 1.15 * r0.distance_m);
  EXPECT_LE(seen.lock_s, 0.1);
}
