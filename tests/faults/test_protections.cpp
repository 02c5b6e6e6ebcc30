// Protections (firmware/src/protections.c) and the BCU's rejection of bad
// frames: every frame with a bad CRC, alive counter or DLC is rejected and counted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
extern "C" {
#include "abs/bcu.h"
#include "abs/protections.h"
}

namespace {

struct Prot {
    abs_prot_params_t p{};
    abs_prot_t s{};
    abs_prot_input_t in{};
    Prot() {
        abs_prot_default_params(&p);
        abs_prot_init(&s);
        in.n_wheels = 2;
        in.wheel_radius_m = 0.35f;
        in.dt_s = 1e-3f;
        in.wow = true;
        in.braking = true;
        in.demand_pa = 10e6f;
        for (int k = 0; k < 4; ++k) {
            in.fb_ok[k] = true;
            in.active[k] = true;
            in.pressure_trusted[k] = true;
            in.wheel_valid[k] = true;
        }
        in.ground_valid[0] = in.ground_valid[1] = true;
    }
    // one period with a fresh sample of everything
    abs_prot_output_t step(float v, float w0, float w1, float p0 = 5e6f, float p1 = 5e6f) {
        return step_x(v, w0, w1, p0, p1, p0, p1);
    }
    // ... with the demands apart from the readings
    abs_prot_output_t step_x(float v, float w0, float w1, float p0, float p1, float x0, float x1) {
        in.x2d_prev_pa[0] = x0;
        in.x2d_prev_pa[1] = x1;
        in.rdu_fresh[0] = true;
        in.rdu_ok[0] = true;
        in.ground_speed_mps = v;
        in.wheel_speed_radps[0] = w0;
        in.wheel_speed_radps[1] = w1;
        in.fb_fresh[0] = in.fb_fresh[1] = true;
        in.pressure_pa[0] = p0;
        in.pressure_pa[1] = p1;
        return abs_prot_step(&s, &p, &in);
    }
    static float w(float v, float slip) { return v * (1.0f - slip) / 0.35f; }
};

TEST(Protections, DefaultsAreValidAndBadOnesRefused) {
    abs_prot_params_t p;
    abs_prot_default_params(&p);
    EXPECT_TRUE(abs_prot_params_valid(&p));
    abs_prot_params_t q = p;
    q.lock_release_ratio = q.lock_ratio;
    EXPECT_FALSE(abs_prot_params_valid(&q));
    q = p;
    q.wheel_accel_max_radps2 = 0.0f;
    EXPECT_FALSE(abs_prot_params_valid(&q));
    abs_bcu_params_t bp;
    abs_bcu_default_params(&bp, ABS_ALG_NSMCR);
    bp.prot.release_timeout_s = -1.0f;
    abs_bcu_t b;
    EXPECT_FALSE(abs_bcu_init(&b, &bp));
    // the checks run wherever anti-skid is on: down to the hand-over speed, no band without them
    abs_bcu_default_params(&bp, ABS_ALG_NSMCR);
    EXPECT_LE(bp.prot.lock_min_speed_mps, bp.handover_speed_mps);
    bp.handover_speed_mps = 2.0f;  // a lower hand-over takes the checks' floor down with it
    ASSERT_TRUE(abs_bcu_init(&b, &bp));
    EXPECT_EQ(b.p.prot.lock_min_speed_mps, 2.0f);
    bp.handover_speed_mps = 12.0f;  // a higher one leaves the checks on below it (pressure control there)
    ASSERT_TRUE(abs_bcu_init(&b, &bp));
    EXPECT_EQ(b.p.prot.lock_min_speed_mps, 4.0f);
}

TEST(Protections, TouchdownHoldsUntilSpinUpOrWowDelay) {
    Prot t;
    t.in.wow = false;
    auto o = t.step(70.0f, 0.0f, 0.0f);
    EXPECT_TRUE(o.inhibit[0] && o.inhibit[1]);
    EXPECT_TRUE(o.status & ABS_STATUS_TOUCHDOWN);
    t.in.wow = true;
    // wheel 0 spins up, wheel 1 stays (its sensor reads 0: after 3 s WOW it is allowed)
    float w0 = 0.0f;
    int spun_at = -1, wow_at = -1;
    for (int k = 0; k < 3100; ++k) {
        w0 = std::fmin(w0 + 5.0f, Prot::w(70.0f, 0.0f));
        o = t.step(70.0f, w0, 0.0f);
        if (spun_at < 0 && !o.inhibit[0]) spun_at = k;
        if (wow_at < 0 && !o.inhibit[1]) wow_at = k;
    }
    EXPECT_GT(spun_at, 0);
    EXPECT_LT(spun_at, 20);   // 15 m/s rim speed = 43 rad/s
    EXPECT_NEAR(wow_at, 3000, 2);
    // airborne again for 0.5 s: re-armed
    t.in.wow = false;
    for (int k = 0; k < 600; ++k) o = t.step(70.0f, 0.0f, 0.0f);
    EXPECT_TRUE(o.inhibit[0]);
}

TEST(Protections, LockedWheelIsReleasedUntilItSpinsUp) {
    Prot t;
    for (int k = 0; k < 10; ++k) t.step(50.0f, Prot::w(50.0f, 0.1f), Prot::w(50.0f, 0.1f));
    // wheel 0 decelerates hard toward lock, within the rate limit
    float w0 = Prot::w(50.0f, 0.1f);
    abs_prot_output_t o{};
    int released_at = -1;
    for (int k = 0; k < 30 && released_at < 0; ++k) {
        w0 = std::fmax(0.0f, w0 - 15.0f);
        o = t.step(50.0f, w0, Prot::w(50.0f, 0.1f));
        if (o.release[0]) released_at = k;
    }
    ASSERT_GE(released_at, 0);
    EXPECT_FALSE(o.release[1]);
    EXPECT_TRUE(o.latch & ABS_FAULT_LOCKED_WHEEL);
    EXPECT_TRUE(o.status & ABS_STATUS_LOCK_RELEASE);
    bool rearmed = false;
    for (int k = 0; k < 100 && !rearmed; ++k) {
        w0 = std::fmin(w0 + 10.0f, Prot::w(50.0f, 0.05f));
        o = t.step(50.0f, w0, Prot::w(50.0f, 0.1f));
        rearmed = o.rearm[0];
    }
    EXPECT_TRUE(rearmed);
    EXPECT_FALSE(o.release[0]);
    EXPECT_EQ(t.s.lock_releases, 1u);
}

TEST(Protections, PartnerWheelCriterion) {
    Prot t;
    t.p.lock_ratio = 0.0f;  // only the partner criterion
    for (int k = 0; k < 5; ++k) t.step(50.0f, Prot::w(50.0f, 0.1f), Prot::w(50.0f, 0.1f));
    float w0 = Prot::w(50.0f, 0.1f);
    abs_prot_output_t o{};
    for (int k = 0; k < 20; ++k) {
        w0 = std::fmax(0.0f, w0 - 15.0f);
        o = t.step(50.0f, w0, Prot::w(50.0f, 0.1f));
    }
    EXPECT_TRUE(o.release[0]);
}

TEST(Protections, ReleasedWheelThatNeverSpinsUpMarksItsSensor) {
    Prot t;
    for (int k = 0; k < 5; ++k) t.step(50.0f, Prot::w(50.0f, 0.1f), Prot::w(50.0f, 0.1f));
    float w0 = Prot::w(50.0f, 0.1f);
    abs_prot_output_t o{};
    for (int k = 0; k < 1200; ++k) {
        w0 = std::fmax(0.0f, w0 - 15.0f);
        o = t.step(50.0f, w0, Prot::w(50.0f, 0.1f));
    }
    EXPECT_FALSE(o.wheel_ok[0]);
    EXPECT_TRUE(o.wheel_ok[1]);
    EXPECT_TRUE(o.fault & ABS_FAULT_WHEEL_SENSOR);
    // verdict held through a pedal release (a stuck sensor does not heal
    // when the pilot lifts the pedal: issue 12, release and re-apply with the
    // ground speed stuck went 4.7 km on dry) ...
    t.in.braking = false;
    o = t.step(50.0f, Prot::w(50.0f, 0.0f), Prot::w(50.0f, 0.0f));
    EXPECT_TRUE(t.s.wheel_bad[0]);
    EXPECT_FALSE(o.wheel_ok[0]);
    // ... and cleared for the next landing, once airborne (0.5 s without weight on wheels,
    // the wheels spun down: while one rolls at the aircraft's speed it is a glitch)
    t.in.wow = false;
    for (int k = 0; k < 600; ++k) o = t.step(50.0f, Prot::w(50.0f, 0.0f), Prot::w(50.0f, 0.0f));
    EXPECT_TRUE(t.s.wheel_bad[0]) << "weight off with the wheels rolling: not airborne";
    for (int k = 0; k < 600; ++k) o = t.step(50.0f, 0.0f, 0.0f);
    EXPECT_FALSE(t.s.wheel_bad[0]);
    EXPECT_TRUE(o.wheel_ok[0]);
}

TEST(Protections, EveryWheelReleasedAndNotSpinningUpMarksTheGroundSpeed) {
    Prot t;
    abs_prot_output_t o{};
    for (int k = 0; k < 1200; ++k) o = t.step(50.0f, 10.0f, 10.0f);  // V reads 50, wheels at 3.5 m/s
    EXPECT_FALSE(o.ground_ok);
    EXPECT_TRUE(o.fault & ABS_FAULT_GROUND_SENSOR);
}

TEST(Protections, OverspeedMarksTheWheelOrTheGroundSpeed) {
    Prot one;
    abs_prot_output_t o{};
    for (int k = 0; k < 15; ++k) o = one.step(30.0f, Prot::w(40.0f, 0.0f), Prot::w(30.0f, 0.1f));
    EXPECT_FALSE(o.wheel_ok[0]);
    EXPECT_TRUE(o.wheel_ok[1]);
    EXPECT_TRUE(o.ground_ok);
    // every wheel faster than the aircraft while the wheels follow it (their
    // rims fall as it slows, 8 m/s^2): the ground speed reads low
    Prot all;
    float v = 40.0f;
    // (judged once the rims, smoothed on 50 ms, have moved 0.125 m/s: 46 periods)
    for (int k = 0; k < 100; ++k, v -= 8e-3f) o = all.step(v - 10.0f, Prot::w(v, 0.0f), Prot::w(v, 0.0f));
    EXPECT_FALSE(o.ground_ok);
    EXPECT_TRUE(o.wheel_ok[0] && o.wheel_ok[1]);
}

// Every wheel's reading frozen (the RDU's wheel data, with noise on it) while
// the aircraft slows under the brakes: the wheels read no slip, the slip loop
// applies, the wheels lock and their readings stand. No wheel follows the
// aircraft: every wheel speed is condemned (and each wheel released), the
// ground speed kept. Before, every wheel overspeeding blamed the ground speed
// and the estimate ran on the frozen readings (both wheels locked for the
// stop). Readings that follow the aircraft (rims falling with it), or rise as
// a released wheel spins up, are live: the ground speed is blamed as before.
TEST(Protections, EveryWheelReadingThatStandsWhileTheAircraftSlowsIsCondemned) {
    for (const float decel : {8.0f, 1.0f}) {
        Prot t;
        float v = 60.0f;
        const float frozen = Prot::w(v, 0.0f);
        uint32_t seed = 7u;
        auto noise = [&seed]() {  // +-0.1 rad/s, deterministic
            seed = seed * 1664525u + 1013904223u;
            return (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f) * 0.2f;
        };
        abs_prot_output_t o{};
        int condemned = -1;
        for (int k = 0; k < 3000 && condemned < 0; ++k, v -= decel * 1e-3f) {
            o = t.step(v, frozen + noise(), frozen + noise(), 8e6f, 8e6f);
            if (t.s.wheel_bad[0] && t.s.wheel_bad[1]) condemned = k;
        }
        ASSERT_GE(condemned, 0) << decel;
        // once the ground speed has fallen 0.5 m/s (and the 0.05 s smoothing)
        EXPECT_LE(static_cast<float>(condemned), (0.5f / decel + 0.1f) * 1000.0f) << decel;
        EXPECT_EQ(t.s.ground_bad, 0u) << decel;
        EXPECT_GT(t.s.fault_release[0], 0u) << "each wheel released";
        EXPECT_GT(t.s.fault_release[1], 0u);
    }
    // rims that rise as released wheels spin up are live, whatever the ground speed does
    Prot up;
    float v = 60.0f, rim = 50.0f;
    for (int k = 0; k < 1500; ++k, v -= 6e-3f, rim = std::min(rim + 0.02f, v)) {
        up.step(v, rim / 0.35f, rim / 0.35f, 0.0f, 0.0f);
    }
    EXPECT_FALSE(up.s.wheel_bad[0] || up.s.wheel_bad[1]);
}

// Every wheel's reading frozen with noise (the RDU's wheel data) while the
// slip loops raise every brake: every rim stands within a tenth of the ground
// speed's fall of 0.9 m/s or more. A live rim follows the aircraft, and a
// rising brake drives its slip deeper: every wheel speed is condemned (not
// the ground speed) once the smoothing has settled on the frozen value and
// the ground speed has fallen 0.9 m/s from a snapshot taken since.
// Brakes let go on the way (the automatic reference's search) count once they
// have risen past where they were: a live wheel whose brake is let go spins
// up, its rim rising out of the band. Rims that fall a fifth as fast as the
// aircraft (a slip falling as friction rises with falling speed: fault-free
// envelope stops stood at 0.24-0.25) or frozen rims under brakes that hold
// are no evidence for this rule.
TEST(Protections, EveryWheelReadingFrozenUnderRisingBrakesIsCondemned) {
    enum class Case { frozen, let_go, slow_fall, holding };
    for (const Case c : {Case::frozen, Case::let_go, Case::slow_fall, Case::holding}) {
        Prot t;
        float v = 60.0f;
        const float dv = 8e-3f;  // 8 m/s^2
        uint32_t seed = 3u;
        auto noise = [&seed]() {  // +-0.1 rad/s, deterministic
            seed = seed * 1664525u + 1013904223u;
            return (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f) * 0.2f;
        };
        for (int k = 0; k < 200; ++k, v -= dv) t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
        const float v_freeze = v;
        const float rim0 = v * 0.9f;
        float p = 5e6f;
        int condemned = -1;
        for (int k = 0; k < 400 && condemned < 0; ++k, v -= dv) {  // 3.2 m/s of fall
            if (c == Case::let_go) {
                // the automatic reference's search letting both brakes go from 5 to 3 MPa
                // 0.2 s after the freeze, the slip loops then driving them to 10 MPa at the
                // screw's speed (wet, automatic reference, in fault_sweep.py)
                if (k >= 300) {
                    p = std::min(p + 100e6f * 1e-3f, 10e6f);
                } else if (k >= 200) {
                    p -= 20e6f * 1e-3f;
                }
            } else if (c != Case::holding) {
                p += 10e6f * 1e-3f;  // the slip loops raising both brakes, 10 MPa/s
            }
            const float rim = c == Case::slow_fall ? rim0 - 0.2f * (v_freeze - v) : rim0;
            t.step(v, rim / 0.35f + noise(), rim / 0.35f + noise(), p, p);
            if (t.s.wheel_bad[0] && t.s.wheel_bad[1]) condemned = k;
        }
        if (c == Case::let_go) {
            // judged from the snapshot before the let-go once the brakes are back above
            // it (raw at 5.2 MPa at 322, smoothed 50 ms later), not from one after the
            // bottom (300) and 0.9 m/s of fall: 412 at the earliest
            ASSERT_GE(condemned, 0);
            EXPECT_LE(condemned, 400);
            EXPECT_EQ(t.s.ground_bad, 0u);
        } else if (c == Case::frozen) {
            ASSERT_GE(condemned, 0);
            // the 50 ms smoothing settled on the frozen value (0.15 s), then up to 0.5 m/s
            // to the next snapshot and 0.9 m/s of fall from it
            EXPECT_LE(static_cast<float>(condemned), (0.15f + 1.4f / 8.0f) * 1000.0f);
            EXPECT_EQ(t.s.ground_bad, 0u);
        } else {
            EXPECT_LT(condemned, 0) << static_cast<int>(c);
            EXPECT_FALSE(t.s.wheel_bad[0] || t.s.wheel_bad[1]) << static_cast<int>(c);
        }
    }
}

// One wheel's reading frozen with noise on it (a failed transducer, a stuck
// ADC with dither) while the aircraft slows: the slip loop reads its slip
// falling and raises that brake, and the wheel locks in 0.3-0.5 s on dry. Its
// rim stands while the partner's falls with the aircraft and its brake rose
// by more than the partner's: the reading is condemned (and the wheel
// released) within the 0.5-1.0 m/s of ground-speed fall the snapshots need.
// A rim that stands under a brake that holds (a slip falling as the tyre's
// flat peak allows, a lower slip reference) or beside a partner whose brake
// let go is no evidence: nothing is condemned.
TEST(Protections, OneWheelReadingThatStandsUnderARisingBrakeIsCondemned) {
    enum class Case { rising, holding, partner_let_go };
    for (const float decel : {8.0f, 1.0f}) {
        for (const Case c : {Case::rising, Case::holding, Case::partner_let_go}) {
            Prot t;
            float v = 60.0f;
            uint32_t seed = 11u;
            auto noise = [&seed]() {  // +-0.1 rad/s, deterministic
                seed = seed * 1664525u + 1013904223u;
                return (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f) * 0.2f;
            };
            for (int k = 0; k < 200; ++k, v -= decel * 1e-3f) t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
            const float frozen = Prot::w(v, 0.1f);
            const float limit_s = 1.0f / decel + 0.15f;  // two snapshots and the smoothing
            int condemned = -1;
            float p0 = 5e6f, p1 = 5e6f;
            for (int k = 0; k < static_cast<int>(limit_s * 1000.0f) && condemned < 0; ++k, v -= decel * 1e-3f) {
                if (c == Case::rising) p0 += 3e6f * 1e-3f;  // the slip loop raising the brake, 3 MPa/s
                if (c == Case::partner_let_go) {
                    p0 += 3e6f * 1e-3f;
                    p1 = std::max(0.0f, p1 - 20e6f * 1e-3f);
                }
                // the partner's slip goes with its brake (a brake let go spins its wheel up)
                t.step(v, frozen + noise(), Prot::w(v, 0.1f * p1 / 5e6f), p0, p1);
                if (t.s.wheel_bad[0]) condemned = k;
            }
            if (c == Case::rising) {
                EXPECT_GE(condemned, 0) << decel << " m/s^2: condemned within " << limit_s << " s";
                EXPECT_GT(t.s.fault_release[0], 0u) << "released first";
            } else {
                EXPECT_LT(condemned, 0) << decel << " m/s^2, case " << static_cast<int>(c);
            }
            EXPECT_FALSE(t.s.wheel_bad[1]) << "the live partner is kept";
            EXPECT_EQ(t.s.ground_bad, 0u);
        }
    }
}

TEST(Protections, AStuckWheelReadingIsCondemnedAndThatWheelReleasedFirst) {
    // campaign stop 6244: wheel 1's reading froze at 48.7 rad/s while the
    // aircraft decelerated; the slip loop, seeing its slip fall, applied
    // until the wheel locked, and the overspeed check condemned the sensor
    // only 1.2 s later, when 3 MPa could no longer unlock the wheel.
    // Condemned at the later of 30 repeats and 0.3 m/s of lost speed:
    // 75 periods at 4 m/s^2, 30 at 12 m/s^2.
    for (const auto& c : {std::pair<float, int>{4.0f, 75}, {12.0f, 30}}) {
        const float dv = c.first * 1e-3f;
        Prot t;
        float v = 40.0f;
        abs_prot_output_t o{};
        for (int k = 0; k < 50; ++k, v -= dv) o = t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
        const float stuck = Prot::w(v, 0.1f);
        int condemned = -1;
        for (int k = 0; k < 200 && condemned < 0; ++k, v -= dv) {
            o = t.step(v, Prot::w(v, 0.1f), stuck);
            if (!o.wheel_ok[1]) condemned = k;
        }
        EXPECT_NEAR(condemned, c.second, 1) << c.first << " m/s^2";
        EXPECT_TRUE(o.wheel_ok[0]);
        EXPECT_TRUE(o.fault & ABS_FAULT_WHEEL_SENSOR);
        // released for sensor_release_s (0.3 s), whatever its reading says, then not
        int released = 0;
        for (int k = 0; k < 600; ++k, v = std::fmax(6.0f, v - dv)) {
            if (o.release[1]) ++released;
            EXPECT_FALSE(o.release[0]);
            o = t.step(v, Prot::w(v, 0.1f), k < 300 ? stuck : Prot::w(v, 0.1f));
        }
        EXPECT_NEAR(released, 300, 1);
        EXPECT_FALSE(o.wheel_ok[1]) << "latched for the landing";
    }
}

// One wheel's reading drifting off its wheel while the slip loop holds what it
// reads: the pair reads equal slips and the brakes part, the drifting wheel's
// falling (past the peak its friction falls) while its partner's holds or
// rises. At equal read slips on one runway and one load, brakes a fifth apart
// are frictions a fifth apart: the wheel whose brake fell is condemned once
// its brake has stood below 0.8 of its partner's for 50 periods. Not: brakes
// apart from the start (a gain), a partner's brake rising alone (a frozen
// partner the slip loop raises), a wheel reading a shallower slip with the
// lower brake (the rising side of the curve), one diving deeper (a slicker
// surface under it), or brakes parting by 0.4 within 50 ms (a slip loop's
// transient: a drift parts them at its own pace, 0.1 in 0.14 s or more).
TEST(Protections, APairReadingEqualSlipsWhoseBrakesPartCondemnsTheOneThatFell) {
    enum class Case { drift, gain, partner_rises, shallower, diving, fast };
    for (const Case c : {Case::drift, Case::gain, Case::partner_rises, Case::shallower, Case::diving, Case::fast}) {
        Prot t;
        float v = 60.0f;
        const float dv = 6e-3f;
        const float start0 = c == Case::gain ? 0.75f * 5e6f : 5e6f;
        for (int k = 0; k < 200; ++k, v -= dv) t.step(v, Prot::w(v, 0.12f), Prot::w(v, 0.12f), start0, 5e6f);
        float slip0 = 0.12f;
        if (c == Case::shallower) slip0 = 0.09f;
        if (c == Case::diving) slip0 = 0.20f;
        float p0 = start0;
        float p1 = 5e6f;
        int parted = -1;  // the period p0 / p1 first fell to 0.8
        int condemned = -1;
        for (int k = 0; k < 1500 && condemned < 0; ++k, v -= dv) {
            if (c == Case::partner_rises) {
                p1 += 2e6f * 1e-3f;
            } else if (c == Case::fast) {
                p0 = std::max(3e6f, p0 - 40e6f * 1e-3f);  // a transient: 0.6 of the partner's in 50 ms
            } else {
                p1 += 0.5e6f * 1e-3f;
                p0 = c == Case::gain ? 0.75f * p1 : p0 - 1e6f * 1e-3f;
            }
            if (parted < 0 && p0 <= 0.8f * p1) parted = k;
            t.step(v, Prot::w(v, slip0), Prot::w(v, 0.12f), p0, p1);
            if (t.s.wheel_bad[0]) condemned = k;
        }
        if (c == Case::drift) {
            ASSERT_GE(parted, 0);
            // 50 periods, and the 0.05 s smoothing of both brakes
            EXPECT_GE(condemned, parted + 50);
            EXPECT_LE(condemned, parted + 50 + 60);
            EXPECT_GT(t.s.fault_release[0], 0u) << "released first";
        } else {
            EXPECT_LT(condemned, 0) << static_cast<int>(c);
        }
        EXPECT_FALSE(t.s.wheel_bad[1]) << static_cast<int>(c);
        EXPECT_EQ(t.s.ground_bad, 0u) << static_cast<int>(c);
    }
}

// Too little slip for its brake. A tyre passes no more force than its curve's
// initial slope (31 a unit of slip, Table 1 dry, the steepest of the project)
// times the slip; a brake whose torque would need more, on 1.2 times the
// wheel's share of the weight, plus mu 0.05 for the wheel's own deceleration,
// turns a rolling wheel deeper within milliseconds. The bound on the
// reference aircraft: (0.05 + 31 slip) g 1.2 / 2 / decel_per_pa, 0.49 MPa at
// no slip, 3.6 MPa at 1 %. A reading frozen at brake application (no slip
// under a brake the slip loop raises at the screw's full speed), or one held
// at 1 % under 4.5 MPa, is condemned after 20 periods while the partner,
// braked, reads a slip its brake can hold. Under a brake below the bound, at
// a slip the brake can hold, or with the partner reading too little slip
// for its brake as well, no wheel is; nor under a pressure reading offset
// from power-up: the brake counts from what it read at rest.
TEST(Protections, AWheelReadingTooLittleSlipForItsBrakeIsCondemned) {
    enum class Case { frozen, floor, light, held, partner_too, offset };
    const float decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
    const auto bound_pa = [&](float slip) { return (0.05f + 31.0f * slip) * 9.81f * 1.2f / 2.0f / decel_per_pa; };
    for (const Case c : {Case::frozen, Case::floor, Case::light, Case::held, Case::partner_too, Case::offset}) {
        Prot t;
        t.in.decel_per_pa = decel_per_pa;
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        const float v0 = 80.0f;
        float v = v0;
        float p0 = 0.0f;
        int condemned = -1;
        int over = -1;  // the period the brake first passed the bound
        uint32_t seed = 5u;
        auto noise = [&seed]() {  // +-0.1 rad/s, deterministic: no bit-for-bit repeat
            seed = seed * 1664525u + 1013904223u;
            return (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f) * 0.2f;
        };
        // 150 periods: the aircraft slows by 0.3 m/s, less than wheel_stands needs
        for (int k = 0; k < 150 && condemned < 0; ++k, v -= 2e-3f) {
            float w0 = Prot::w(v0, 0.0f) + noise();  // frozen at no slip
            float slip0 = 0.0f;
            float top = 10.0e6f;
            if (c == Case::light) top = 0.8f * bound_pa(0.0f);
            if (c == Case::floor) { slip0 = 0.01f; top = 4.5e6f; w0 = Prot::w(v, slip0); }
            if (c == Case::held) { slip0 = 0.03f; top = 5.0e6f; w0 = Prot::w(v, slip0); }
            p0 = std::min(p0 + 1e8f * 1e-3f, top);  // the screw at full speed
            if (over < 0 && p0 >= bound_pa(std::max(0.0f, 1.0f - 0.35f * w0 / v))) over = k;
            const float partner = c == Case::partner_too ? Prot::w(v, 0.0f) : Prot::w(v, 0.05f);
            if (c == Case::offset) {
                // the reading 1.6 MPa high from power-up: at rest it reads 1.6 MPa, and the
                // pressure loop closing on it holds the true brake 1.6 MPa below its demand
                // (2 MPa here: 0.4 MPa true, the wheel rolling at 0.1 % of slip)
                const float x0 = k == 0 ? 0.0f : std::min(1e8f * 1e-3f * static_cast<float>(k), 2.0e6f);
                if (over < 0 && x0 >= bound_pa(0.0f)) over = k;
                t.step_x(v, Prot::w(v, 0.001f), partner, std::max(1.6e6f, x0), 3e6f, x0, 3e6f);
            } else {
                t.step(v, w0, partner, p0, c == Case::partner_too ? 5e6f : 3e6f);
            }
            if (t.s.wheel_bad[0]) condemned = k;
        }
        if (c == Case::frozen || c == Case::floor) {
            ASSERT_GE(over, 0);
            EXPECT_NEAR(condemned, over + 20, 2) << static_cast<int>(c);
            EXPECT_GT(t.s.fault_release[0], 0u);
        } else {
            EXPECT_LT(condemned, 0) << static_cast<int>(c);
        }
        EXPECT_FALSE(t.s.wheel_bad[1]);
    }
}

// A brake its tyre cannot be passing (tyre_exceeded): one wheel's reading
// frozen, with or without noise, while its slip loop drives the brake up at
// the screw's full speed. Both tyres passed 4 MPa of brake at slip 0.1 for
// 0.3 s (the pair agreed); no tyre on that runway passes 1.2 times that, and
// a brake above it spins a live wheel down at once. The reading that does
// not lose a tenth of its speed as the excess says it must is condemned,
// within 40 periods of the freeze (the wheel would lock in 25-60 ms). Not
// condemned: a live wheel whose reading dives as its brake passes its tyre;
// both brakes rising together onto a grippier runway, or one leading the
// other there by 30 ms (both wheels by their equation on Table 1's curves:
// the lagging wheel's tyre passes more at once and spins it up, and its most
// is still rising); a partner whose
// tyre never passed this one's (a reading wrong from before the pair agreed);
// a partner held at a shallower slip than this wheel (its tyre on the rising
// part of the curve passes less than the runway holds); a pair held by the
// pedal (it agreed on the pedal, not the runway) parted by a pedal step.
TEST(Protections, AWheelReadingFrozenUnderABrakeItsTyreCannotPassIsCondemned) {
    enum class Case { frozen, frozen_noisy, live, grippier, leading, partner_low, shallower, pedal };
    const float decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
    const float spin_per_radps = 3.0f / (0.35f * 12000.0f);
    const float jk = spin_per_radps / decel_per_pa;  // J / K_b, Pa per rad/s^2
    for (const Case c : {Case::frozen, Case::frozen_noisy, Case::live, Case::grippier, Case::leading,
                         Case::partner_low, Case::shallower, Case::pedal}) {
        Prot t;
        t.in.decel_per_pa = decel_per_pa;
        t.in.spin_per_radps = spin_per_radps;
        float v = 60.0f;
        const float a = 6.0f;  // m/s^2
        uint32_t seed = 11u;
        auto noise = [&seed](float amp) {
            seed = seed * 1664525u + 1013904223u;
            return (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f) * 2.0f * amp;
        };
        const int freeze = 300;
        float w_live = Prot::w(v, 0.1f);  // wheel 0's true speed once its brake passes its tyre
        float frozen_at = 0.0f;
        float wt[2] = {0.0f, 0.0f};  // the wheels' true speeds (grippier, leading)
        int condemned = -1;
        for (int k = 0; k < 800 && condemned < 0; ++k) {
            v -= a * 1e-3f;
            const int after = k - freeze;
            const float rise = after > 0 ? std::min(1e8f * 1e-3f * static_cast<float>(after), 6e6f) : 0.0f;
            float p0 = 4e6f;
            float p1 = c == Case::partner_low ? 2.5e6f : 4e6f;
            float w0 = Prot::w(v, 0.1f) + noise(0.05f);
            float w1 = Prot::w(v, c == Case::partner_low ? 0.02f : 0.1f) + noise(0.05f);
            if (c == Case::frozen || c == Case::frozen_noisy || c == Case::live) {
                p0 += rise;
                if (after == 0) frozen_at = w0;
                if (after >= 0 && c != Case::live) w0 = frozen_at + (c == Case::frozen_noisy ? noise(0.3f) : 0.0f);
                if (after >= 0 && c == Case::live) {
                    w_live -= (p0 - 4e6f) / jk * 1e-3f;  // the excess spins it down
                    w0 = std::max(w_live, 0.0f) + noise(0.05f);
                }
            } else if (c == Case::pedal) {
                // both brakes held by the pedal at 4 MPa, then the pedal steps to 10 MPa:
                // wheel 0's loop takes it to 5.5 MPa (its tyre passes it, a little deeper),
                // wheel 1's holds it where its slip loop already stood
                t.in.demand_pa = after >= 0 ? 10e6f : 4e6f;
                p0 = std::min(4e6f + rise, 5.5e6f);
                w0 = Prot::w(v, 0.1f + 0.02f * std::min(1.0f, rise / 1.5e6f)) + noise(0.05f);
            } else if (c == Case::shallower && after >= 0) {
                // the loops part the pair on the rising part of the curve (two automatic
                // references apart): wheel 1 held at 3 % under 2 MPa, wheel 0 at 15 % under 5.5
                p0 = std::min(4e6f + rise, 5.5e6f);
                p1 = std::max(4e6f - rise, 2e6f);
                w0 = Prot::w(v, 0.1f + 0.05f * std::min(1.0f, static_cast<float>(after) / 20.0f)) + noise(0.05f);
                w1 = Prot::w(v, 0.1f - 0.07f * std::min(1.0f, static_cast<float>(after) / 20.0f)) + noise(0.05f);
            } else if (c == Case::grippier || c == Case::leading) {
                // wet turning dry: both wheels by J dw/dt = R mu(slip) N - K_b P, their
                // brakes from what holds slip 0.1 on wet to what holds it on dry, at the
                // screw's full speed, wheel 1's 30 ms behind wheel 0's (leading)
                const int lag = c == Case::leading ? 30 : 0;
                const float n_load = 12000.0f * 9.81f / 2.0f;
                const auto mu = [after](float slip) {
                    return after >= 0 ? 1.2801f * (1.0f - std::exp(-23.99f * slip)) - 0.52f * slip
                                      : 0.857f * (1.0f - std::exp(-33.822f * slip)) - 0.347f * slip;
                };
                const auto hold_pa = [&](float m) { return 0.35f * m * n_load / 2.5e-3f; };
                const float p_wet = hold_pa(0.857f * (1.0f - std::exp(-3.3822f)) - 0.0347f);
                const float p_dry = hold_pa(1.2801f * (1.0f - std::exp(-2.399f)) - 0.052f);
                const auto ramp = [&](int from) {
                    return from > 0 ? std::min(p_wet + 1e8f * 1e-3f * static_cast<float>(from), p_dry) : p_wet;
                };
                p0 = ramp(after);
                p1 = ramp(after - lag);
                if (k == 0) { wt[0] = wt[1] = Prot::w(v, 0.1f); }
                for (int i = 0; i < 2; ++i) {
                    const float slip = 1.0f - 0.35f * wt[i] / v;
                    wt[i] += (0.35f * mu(slip) * n_load - 2.5e-3f * (i == 0 ? p0 : p1)) / 3.0f * 1e-3f;
                }
                w0 = wt[0] + noise(0.05f);
                w1 = wt[1] + noise(0.05f);
            }
            t.step(v, w0, w1, p0, p1);
            if (t.s.wheel_bad[0]) condemned = after;
            EXPECT_FALSE(t.s.wheel_bad[1]) << static_cast<int>(c) << " at " << k;
        }
        if (c == Case::frozen || c == Case::frozen_noisy) {
            EXPECT_GE(condemned, 0) << static_cast<int>(c);
            EXPECT_LE(condemned, 40) << static_cast<int>(c);
            EXPECT_GT(t.s.fault_release[0], 0u) << "released first: the wheel may be locking";
        } else {
            EXPECT_LT(condemned, 0) << static_cast<int>(c);
        }
    }
}

// Every wheel reading too little slip for its brake, the rims falling with the
// aircraft: the ground speed reads low (a drift down: the automatic
// reference, reading the slip low, walked both references to its floor and
// locked both wheels). The ground speed is blamed, no wheel speed, once the
// read slip has stood under what 5 MPa holds (1.5 %) for 20 periods and the
// ground speed has fallen 1 m/s since, long before the rims read faster than
// the ground speed. With the rims standing
// under a ground speed that falls, every wheel speed is (wheels_follow).
TEST(Protections, EveryWheelReadingTooLittleSlipForItsBrakeBlamesTheGroundSpeed) {
    for (const bool rims_follow : {true, false}) {
        Prot t;
        const float decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
        t.in.decel_per_pa = decel_per_pa;
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        const float holds = (decel_per_pa * 5e6f * 2.0f / (9.81f * 1.2f) - 0.05f) / 31.0f;  // the slip 5 MPa holds
        float v = 60.0f;
        const float dv = 6e-3f;  // 6 m/s^2
        for (int k = 0; k < 100; ++k, v -= dv) t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
        const float w_stand = Prot::w(v, 0.1f);  // frozen where they were
        float drift = 0.0f;
        int thin = -1;  // the period the read slip fell under what the brake holds
        int k = 0;
        for (; k < 4000 && t.s.ground_bad == 0u && !t.s.wheel_bad[0]; ++k, v -= dv) {
            // rims_follow: the wheels at 10 % slip, the ground speed drifting down 1.5 m/s^2
            // (within what the ground observer allows: 20 % of the deceleration and 1 m/s^2)
            if (rims_follow) drift += 1.5e-3f;
            const float w = rims_follow ? Prot::w(v, 0.1f) : w_stand;
            const float g = v - drift;
            if (thin < 0 && 1.0f - 0.35f * w / g < holds) thin = k;
            t.step(g, w, w);
        }
        ASSERT_GE(thin, 0);
        if (rims_follow) {
            EXPECT_NE(t.s.ground_bad & ABS_PROT_GROUND_CROSS, 0u);
            EXPECT_FALSE(t.s.wheel_bad[0] || t.s.wheel_bad[1]);
            // 20 periods, and a fall of the smoothed ground speed by 1 m/s since (the
            // snapshots wheels_follow judges on): 133 periods at 6 + 1.5 m/s^2
            EXPECT_NEAR(k, thin + 133, 5);
        } else {
            EXPECT_EQ(t.s.ground_bad, 0u);
            EXPECT_TRUE(t.s.wheel_bad[0] && t.s.wheel_bad[1]);
        }
    }
}

// A condemned wheel's release lasts as long as a locked wheel takes to spin
// up, J V / (R K_b P_q) with the partner's brake P_q standing for what the
// ground returns, 1.5 times that for a locked tyre's lower friction, between
// sensor_release_s (0.3 s) and 2 s: at 40 m/s under a 0.2 MPa partner (ice)
// 1.03 s, under a 5 MPa one (dry) the 0.3 s floor. Reference aircraft:
// K_b 2.5e-3 N m/Pa, J 3 kg m^2, R 0.35 m, m 12 000 kg.
TEST(Protections, ACondemnedWheelIsReleasedAsLongAsItsSpinUpTakes) {
    for (const auto& c : {std::pair<float, bool>{0.2e6f, true}, {5.0e6f, false}}) {
        Prot t;
        t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        float v = 40.0f;
        const float dv = 4e-3f;  // 4 m/s^2, what the two brakes give on no runway in particular
        for (int k = 0; k < 50; ++k, v -= dv) t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f), c.first, 5e6f);
        const float stuck = Prot::w(v, 0.1f);
        int k = 0;
        for (; k < 300 && !t.s.wheel_bad[1]; ++k, v -= dv) t.step(v, Prot::w(v, 0.1f), stuck, c.first, 5e6f);
        ASSERT_TRUE(t.s.wheel_bad[1]) << c.first;
        EXPECT_FALSE(t.s.wheel_bad[0]);
        const float v_c = t.in.ground_speed_mps;  // the speed it was condemned at
        const float expect_s = c.second ? 1.5f * 3.0f * v_c / (0.35f * 2.5e-3f * c.first) : 0.3f;
        if (c.second) EXPECT_GT(expect_s, 0.9f) << "well above the 0.3 s floor";
        EXPECT_NEAR(static_cast<float>(t.s.fault_release[1]), expect_s * 1000.0f, 2.0f) << c.first << " Pa";
    }
}

// Weight on wheels off for a second while the wheels roll at the aircraft's speed
// is a glitch, not a new landing: a condemned wheel stays condemned, braking or
// not. Off as long with the wheels stopped or spun down (in the air) is a new
// landing, and clears the landing's verdicts.
TEST(Protections, AWeightOnWheelsGlitchWhileTheWheelsRollClearsNothing) {
    for (const bool airborne : {false, true}) {
        for (const bool braking : {true, false}) {
            Prot t;
            float v = 40.0f;
            abs_prot_output_t o{};
            for (int k = 0; k < 50; ++k, v -= 0.012f) o = t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
            const float stuck = Prot::w(v, 0.1f);
            for (int k = 0; k < 200 && o.wheel_ok[1]; ++k, v -= 0.012f) o = t.step(v, Prot::w(v, 0.1f), stuck);
            ASSERT_FALSE(o.wheel_ok[1]);
            t.in.wow = false;  // 1 s, twice the airborne re-arm time
            t.in.braking = braking;
            // on the runway the wheels roll at slip 0.1; in the air they read 0 (stopped by the brake or spun down)
            const float w = airborne ? 0.0f : Prot::w(v, 0.1f);
            for (int k = 0; k < 1000; ++k) o = t.step(v, w, w);
            t.in.wow = true;
            t.in.braking = true;
            o = t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
            if (!airborne) {
                EXPECT_TRUE(t.s.wheel_bad[1]) << "a WOW glitch with the wheels rolling cleared the condemned wheel"
                                              << (braking ? " (braking)" : " (not braking)");
                EXPECT_EQ(t.s.airborne_time_s, 0.0f);
            } else {
                EXPECT_FALSE(t.s.wheel_bad[1]) << "a new landing keeps the last one's verdict"
                                               << (braking ? " (braking)" : " (not braking)");
            }
        }
    }
}

TEST(Protections, EveryReadingStuckAtOnceCondemnsNoWheel) {
    // the RDU's data frozen, not one sensor (campaign laws.toml seed 7: 16
    // stops with every wheel's reading stuck; condemning both wheels for the
    // landing left no partner to follow, and stop 375 went 90 x the oracle)
    Prot t;
    float v = 40.0f;
    abs_prot_output_t o{};
    for (int k = 0; k < 50; ++k, v -= 0.004f) o = t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.12f));
    const float s0 = Prot::w(v, 0.1f), s1 = Prot::w(v, 0.12f);
    for (int k = 0; k < 400; ++k, v -= 0.004f) {
        o = t.step(v, s0, s1);
        ASSERT_TRUE(o.wheel_ok[0] && o.wheel_ok[1]) << k;
        ASSERT_FALSE(o.release[0] || o.release[1]) << k;
    }
    // one comes alive again: the other, still stuck, is condemned now, and
    // released first, since its partner can be followed
    int condemned = -1;
    for (int k = 0; k < 10 && condemned < 0; ++k, v -= 0.004f) {
        o = t.step(v, Prot::w(v, 0.1f), s1);
        if (!o.wheel_ok[1]) condemned = k;
    }
    EXPECT_GE(condemned, 0);
    EXPECT_TRUE(o.wheel_ok[0]);
    EXPECT_TRUE(o.release[1]);
}

TEST(Protections, ACondemnedWheelWithoutAPartnerToFollowIsNotReleased) {
    // the partner's sensor already condemned: a release would leave the
    // channel's DEGRADED braking at 0 (it holds its last slip-controlled
    // pressure), so the second wheel is condemned without one
    Prot t;
    t.s.wheel_bad[0] = true;
    float v = 40.0f;
    abs_prot_output_t o{};
    for (int k = 0; k < 50; ++k, v -= 0.004f) o = t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
    const float stuck = Prot::w(v, 0.1f);
    bool released = false;
    for (int k = 0; k < 200; ++k, v -= 0.004f) {
        o = t.step(v, Prot::w(v, 0.1f), stuck);
        released = released || o.release[1];
    }
    EXPECT_FALSE(o.wheel_ok[1]);
    EXPECT_FALSE(released);
}

TEST(Protections, ReadingsThatRepeatLegitimatelyAreNotStuck) {
    // braked wheels decelerating at 0.5 and 3 m/s^2 behind a 0.05 rad/s
    // quantiser, a wheel at constant speed (a rig's constant V), a locked
    // wheel reading 0 (the locked-wheel check owns it), a coasting wheel
    // without brake demand and a wheel below lock_min_speed
    for (float decel : {0.5f, 3.0f}) {
        Prot t;
        abs_prot_output_t o{};
        float v = 30.0f;
        for (int k = 0; k < 3000; ++k, v -= decel * 1e-3f) {
            const float q = 0.05f * std::round(Prot::w(v, 0.05f) / 0.05f);
            o = t.step(v, q, q);
            ASSERT_TRUE(o.wheel_ok[0] && o.wheel_ok[1]) << decel << " m/s^2, period " << k;
        }
    }
    Prot t;
    abs_prot_output_t o{};
    for (int k = 0; k < 1000; ++k) o = t.step(30.0f, Prot::w(30.0f, 0.1f), Prot::w(30.0f, 0.1f));
    EXPECT_TRUE(o.wheel_ok[0] && o.wheel_ok[1]);
    EXPECT_GE(t.s.frozen_count[0], 999u) << "counted, but the aircraft did not slow";
    Prot coast;
    coast.in.braking = false;
    for (int k = 0; k < 500; ++k) o = coast.step(30.0f, Prot::w(30.0f, 0.0f), Prot::w(30.0f, 0.0f));
    EXPECT_TRUE(o.wheel_ok[0] && o.wheel_ok[1]);
    Prot slow;
    for (int k = 0; k < 500; ++k) o = slow.step(4.0f, Prot::w(4.0f, 0.1f), Prot::w(4.0f, 0.1f));
    EXPECT_TRUE(o.wheel_ok[0] && o.wheel_ok[1]);
    EXPECT_EQ(slow.s.frozen_count[0], 0u);
    Prot locked;
    for (int k = 0; k < 500; ++k) o = locked.step(30.0f, 0.0f, Prot::w(30.0f, 0.1f));
    EXPECT_EQ(locked.s.frozen_count[0], 0u) << "a lock is the locked-wheel check's";
}

TEST(Protections, AGroundSpeedStuckAboveTheAircraftIsCondemnedOnceTheFreeWheelsReadItsSlip) {
    // campaign stop 5375: the reading froze 0.5 m/s above the aircraft, the
    // slip loop saw 2.8 % of slip and released both brakes, and the free
    // wheels went on reading that slip. Condemned at the 30th repeat.
    Prot t;
    abs_prot_output_t o{};
    float v = 18.0f;
    // the brakes already released (a step of 3.4 MPa in one sample would fail the rate check)
    for (int k = 0; k < 50; ++k, v -= 0.004f) o = t.step(v, Prot::w(v, 0.001f), Prot::w(v, 0.0015f), 0.0f, 0.0f);
    ASSERT_TRUE(o.ground_ok);
    const float frozen = v + 0.5f;
    int condemned = -1;
    for (int k = 0; k < 200 && condemned < 0; ++k) {
        o = t.step(frozen, Prot::w(v, 0.001f), Prot::w(v, 0.0015f), 0.0f, 0.0f);
        if (!o.ground_ok) condemned = k;
    }
    EXPECT_NEAR(condemned, 30, 1);
    EXPECT_TRUE(o.fault & ABS_FAULT_GROUND_SENSOR);
    EXPECT_TRUE(o.wheel_ok[0] && o.wheel_ok[1]) << "the wheels agree with each other: it is the ground speed";
    // not believed while it stays frozen, whatever the brakes do now
    for (int k = 0; k < 100; ++k, v -= 0.004f) {
        o = t.step(frozen, Prot::w(v, 0.02f), Prot::w(v, 0.02f), 3.4e6f, 3.4e6f);
        ASSERT_FALSE(o.ground_ok) << k;
    }
    // believed again once it changes (not latched: campaign stop 8164 went 1.6 x the stop
    // without the fault on the wheel-based estimate for the rest of the landing)
    o = t.step(v, Prot::w(v, 0.02f), Prot::w(v, 0.02f), 3.4e6f, 3.4e6f);
    EXPECT_TRUE(o.ground_ok);
    EXPECT_FALSE(o.fault & ABS_FAULT_GROUND_SENSOR);
}

TEST(Protections, AGroundReadingThatRepeatsWithABrakeOnOrWheelsWithoutSlipIsNotStuck) {
    // a noiseless, quantised reading while the aircraft coasts on free wheels;
    // a rig's constant V with both brakes on; one wheel free and slipping
    // while the other brakes; no brake demand
    struct Case {
        const char* what;
        float slip0, slip1, p0, p1;
        bool braking;
    };
    for (const Case& c : {Case{"coasting, free wheels", 0.002f, 0.002f, 0.0f, 0.0f, true},
                          Case{"constant V, brakes on", 0.03f, 0.03f, 3e6f, 3e6f, true},
                          Case{"one wheel free and slipping", 0.03f, 0.03f, 0.0f, 3e6f, true},
                          Case{"no demand", 0.03f, 0.03f, 0.0f, 0.0f, false}}) {
        Prot t;
        t.in.braking = c.braking;
        abs_prot_output_t o{};
        for (int k = 0; k < 2000; ++k) {
            const float v = 0.01f * std::round((30.0f - 1e-4f * static_cast<float>(k)) / 0.01f);
            o = t.step(v, Prot::w(v, c.slip0), Prot::w(v, c.slip1), c.p0, c.p1);
            ASSERT_TRUE(o.ground_ok) << c.what << ", period " << k;
        }
        EXPECT_TRUE(t.s.ground_same) << c.what << ": the reading did repeat";
    }
}

TEST(Protections, RangeAndRateViolationsInvalidateForRecoverPeriods) {
    Prot t;
    abs_prot_output_t o = t.step(50.0f, Prot::w(50.0f, 0.1f), Prot::w(50.0f, 0.1f));
    EXPECT_TRUE(o.wheel_ok[0] && o.ground_ok && o.pressure_ok[0]);
    o = t.step(50.0f, 500.0f, Prot::w(50.0f, 0.1f), 11.5e6f);  // wheel and pressure out of range
    EXPECT_FALSE(o.wheel_ok[0]);
    EXPECT_FALSE(o.pressure_ok[0]);
    EXPECT_TRUE(o.fault & ABS_FAULT_PRESSURE_SENSOR);
    o = t.step(51.2f, Prot::w(50.0f, 0.1f), Prot::w(50.0f, 0.1f));  // ground +1.2 m/s in 1 ms: 30 m/s^2 + 1 m/s of noise exceeded
    EXPECT_FALSE(o.ground_ok);
    int back = -1;
    for (int k = 0; k < 40 && back < 0; ++k) {
        o = t.step(50.0f, Prot::w(50.0f, 0.1f), Prot::w(50.0f, 0.1f));
        if (o.wheel_ok[0] && o.ground_ok && o.pressure_ok[0]) back = k;
    }
    EXPECT_NEAR(back, 19, 2);
    EXPECT_EQ(t.s.implausible_samples, 3u);
    // a long gap restarts the rate check instead of comparing with an old sample
    t.in.rdu_fresh[0] = false;
    t.in.fb_fresh[0] = t.in.fb_fresh[1] = false;
    for (int k = 0; k < 150; ++k) abs_prot_step(&t.s, &t.p, &t.in);
    o = t.step(20.0f, Prot::w(20.0f, 0.1f), Prot::w(20.0f, 0.1f), 1e6f, 1e6f);
    EXPECT_TRUE(o.wheel_ok[0] && o.ground_ok && o.pressure_ok[0]);
}

// A reading the RDU flags invalid (RDU_SENSOR b1[7:5]) in a frame that stays
// alive: that signal is not plausible while the flag stands, at once and
// without latching, and the others of the frame go on being used; its value
// (sent as 0) never reaches the rate check, so the reading is believed again
// from its first valid sample.
TEST(Protections, ASignalTheRduFlagsInvalidIsNotUsedWhileTheFlagStands) {
    Prot t;
    const float v = 50.0f, w = Prot::w(50.0f, 0.1f);
    abs_prot_output_t o = t.step(v, w, w);
    ASSERT_TRUE(o.wheel_ok[0] && o.wheel_ok[1] && o.ground_ok);
    t.in.wheel_valid[0] = false;
    o = t.step(v, 0.0f, w);
    EXPECT_FALSE(o.wheel_ok[0]);
    EXPECT_TRUE(o.wheel_ok[1] && o.ground_ok);
    EXPECT_TRUE(o.fault & ABS_FAULT_WHEEL_SENSOR);
    for (int k = 0; k < 100; ++k) o = t.step(v, 0.0f, w);
    EXPECT_FALSE(o.wheel_ok[0]);
    t.in.wheel_valid[0] = true;
    o = t.step(v, w, w);
    EXPECT_TRUE(o.wheel_ok[0]) << "not latched, and the 0 sent meanwhile is not a rate violation";
    EXPECT_FALSE(o.fault & ABS_FAULT_WHEEL_SENSOR);
    // the ground speed: lost while every bank that carries it flags it
    t.in.ground_valid[0] = false;
    o = t.step(0.0f, w, w);
    EXPECT_FALSE(o.ground_ok);
    EXPECT_TRUE(o.fault & ABS_FAULT_GROUND_SENSOR);
    EXPECT_TRUE(o.wheel_ok[0] && o.wheel_ok[1]);
    t.in.ground_valid[0] = true;
    o = t.step(v, w, w);
    EXPECT_TRUE(o.ground_ok);
    EXPECT_EQ(t.s.implausible_samples, 0u);
    // a bank that carries it valid keeps it: bank B's frames alive, its flag clear
    t.in.rdu_ok[1] = true;
    t.in.ground_valid[0] = false;
    o = t.step(v, w, w);
    EXPECT_TRUE(o.ground_ok);
}

TEST(Protections, ActuatorThatDoesNotFollowIsFlagged) {
    Prot t;
    abs_prot_output_t o{};
    int flagged = -1;
    for (int k = 0; k < 400 && flagged < 0; ++k) {
        t.in.rdu_fresh[0] = true;
        t.in.rdu_ok[0] = true;
        t.in.ground_speed_mps = 50.0f;
        t.in.wheel_speed_radps[0] = t.in.wheel_speed_radps[1] = Prot::w(50.0f, 0.1f);
        t.in.fb_fresh[0] = t.in.fb_fresh[1] = true;
        t.in.pressure_pa[0] = 0.0f;        // stuck open
        t.in.x2d_prev_pa[0] = 6e6f;
        t.in.pressure_pa[1] = t.in.x2d_prev_pa[1] = 6e6f;
        o = abs_prot_step(&t.s, &t.p, &t.in);
        if (o.fault & ABS_FAULT_ACTUATOR) flagged = k;
    }
    EXPECT_NEAR(flagged, 299, 2);
}

namespace {
// Wheel 0 behind x_2d = 5 MPa for 100 periods and then a square wave (10 / 0
// MPa, 20 periods each: a slip loop's limit cycle on ice, faster than any screw
// follows) with its pressure moving toward it at `rate` Pa/s three periods
// late; the period the actuator check first flags, or -1.
int first_actuator_flag(float slew_pa_s, float rate_pa_s, int periods) {
    Prot t;
    t.in.slew_pa_s = slew_pa_s;
    float p = 0.0f;
    float hist[3] = {0.0f, 0.0f, 0.0f};
    for (int k = 0; k < periods; ++k) {
        const float x2d = (k < 100) ? 5e6f : ((((k - 100) / 20) % 2 == 0) ? 10e6f : 0.0f);
        const float target = hist[k % 3];  // x_2d three periods ago
        hist[k % 3] = x2d;
        const float step = rate_pa_s * 1e-3f;
        p += std::fmax(-step, std::fmin(step, target - p));
        t.in.rdu_fresh[0] = true;
        t.in.rdu_ok[0] = true;
        t.in.ground_speed_mps = 50.0f;
        t.in.wheel_speed_radps[0] = t.in.wheel_speed_radps[1] = Prot::w(50.0f, 0.1f);
        t.in.fb_fresh[0] = t.in.fb_fresh[1] = true;
        t.in.pressure_pa[0] = p;
        t.in.x2d_prev_pa[0] = x2d;
        t.in.pressure_pa[1] = t.in.x2d_prev_pa[1] = 5e6f;
        if (abs_prot_step(&t.s, &t.p, &t.in).fault & ABS_FAULT_ACTUATOR) return k;
    }
    return -1;
}
}  // namespace

TEST(Protections, ADemandSwungFasterThanAnyScrewIsNoActuatorFault) {
    constexpr float kSlew = 1.59e8f;  // g_2 u_max of the reference aircraft
    // a healthy screw at its full speed, three periods late (within the
    // allowance of 1 MPa and the motor's 5 ms at full speed): never flagged ...
    EXPECT_EQ(first_actuator_flag(kSlew, kSlew, 3000), -1);
    // ... where |x_2d - P| alone (no slew known) flags it (campaign stop 234 of seed 7)
    EXPECT_GE(first_actuator_flag(0.0f, kSlew, 3000), 0);
    // a screw that does not move is flagged after the time-out (a slow one is
    // the saturation rule's: AMotorHeldShortOfItsCommandIsFlaggedWhenSustained)
    // (the reference passes the 1.8 MPa allowance 12 periods in)
    EXPECT_NEAR(first_actuator_flag(kSlew, 0.0f, 3000), 311, 2);
}

TEST(Protections, AMotorHeldShortOfItsCommandIsFlaggedWhenSustained) {
    for (int duty : {10, 1}) {  // limited in every period, in one of ten
        Prot t;
        int flagged = -1;
        for (int k = 0; k < 5000 && flagged < 0; ++k) {
            t.in.limited[0] = (k % duty) == 0;
            if (t.step(50.0f, Prot::w(50.0f, 0.1f), Prot::w(50.0f, 0.1f)).fault & ABS_FAULT_ACTUATOR) flagged = k;
        }
        if (duty == 1) {
            EXPECT_NEAR(flagged, 299, 2);  // track_timeout_s of net limited time
        } else {
            EXPECT_EQ(flagged, -1);  // 0.1 s in 1 s limited, the leaky sum falls faster than it rises
        }
    }
}

TEST(Protections, SingleWheelAircraft) {
    Prot t;
    t.in.n_wheels = 1;
    abs_prot_output_t o{};
    for (int k = 0; k < 15; ++k) o = t.step(30.0f, Prot::w(40.0f, 0.0f), 0.0f);
    EXPECT_FALSE(o.wheel_ok[0]);  // one wheel: the wheel is blamed, not the ground speed
    EXPECT_TRUE(o.ground_ok);
}

// ---- the BCU with protections in the loop

struct Bcu {
    abs_bcu_t b{};
    uint16_t ctr = 0, cfb[2] = {0, 0}, cdem = 0;
    // The EMACs echo the stamp of the command sent this many periods ago (the
    // BCU's round trip); stuck_stamp >= 0 echoes that stamp for ever instead.
    uint16_t echo_lag = 0;
    int stuck_stamp = -1;
    uint32_t cmd_frames = 0;
    uint32_t fb_drop_every = 0;  // > 0: the EMACs' frames of every such period are lost
    Bcu() {
        abs_bcu_params_t p;
        abs_bcu_default_params(&p, ABS_ALG_NSMCR);
        EXPECT_TRUE(abs_bcu_init(&b, &p));
    }
    abs_can_frame_t rdu(float v, float w0, float w1, bool wow = true) {
        abs_rdu_sensor_t m{{w0, w1}, v, wow};
        abs_can_frame_t f;
        EXPECT_EQ(abs_encode_rdu_sensor(&m, 0, ctr++, &f), ABS_MSG_OK);
        return f;
    }
    // rdu_on false: this period's RDU frame is lost (a gap in the wheel-speed data)
    void period(float v, float slip0, float slip1, float p0, bool wow = true, bool rdu_on = true) {
        abs_can_frame_t f = rdu(v, Prot::w(v, slip0), Prot::w(v, slip1), wow);
        if (rdu_on) abs_bcu_rx_frame(&b, &f);
        const bool fb_lost = fb_drop_every > 0u && (b.cnt.periods % fb_drop_every) == 0u;
        for (uint16_t i = 0; i < 2 && !fb_lost; ++i) {
            const uint16_t stamp = stuck_stamp >= 0 ? static_cast<uint16_t>(stuck_stamp)
                                                    : static_cast<uint16_t>((b.cnt.periods - echo_lag) & 0xFFu);
            // an EMAC reports its motor held at a stroke limit (EmacSaturated)
            const float held = b.ch[i].etm.held;
            const bool at_stop = (p0 >= b.p.p_max_pa && held > 0.0f) || (p0 <= 0.0f && held < 0.0f);
            abs_emac_fb_t m{p0, false, at_stop, stamp};
            abs_encode_emac_fb(&m, i, cfb[i]++, &f);
            abs_bcu_rx_frame(&b, &f);
        }
        abs_pilot_demand_t d{10e6f, false};
        abs_encode_pilot_demand(&d, cdem++, &f);
        abs_bcu_rx_frame(&b, &f);
        abs_can_frame_t out[4];
        const uint16_t n = abs_bcu_step(&b, 1e-3f, out, 4);
        for (uint16_t k = 0; k < n; ++k) cmd_frames += out[k].id == ABS_ID_BCU_CMD_A ? 1u : 0u;
    }
    // 100 periods braking at slip 0.1 on both wheels at 50 m/s, then wheel 0's slip rising
    // by 0.05 a period to 0.95 (a lock); returns wheel 0's last slip
    float lock_wheel0() {
        for (int k = 0; k < 100; ++k) period(50.0f, 0.1f, 0.1f, 5e6f);
        float s = 0.1f;
        for (int k = 0; k < 15; ++k) {
            s = std::fmin(0.95f, s + 0.05f);
            period(50.0f, s, 0.1f, 5e6f);
        }
        return s;
    }
    // A pressure reading that follows the screw: P += g2 * w_m * dt, the
    // motor following the held command with the 5 ms lag the BCU's
    // parameters declare (track_lag_s). Held at the screw's end stops, 0 and
    // p_max, which stop the motor too.
    float wm[2] = {0.0f, 0.0f};
    float follow(float p, uint16_t w = 0) {
        wm[w] += (b.ch[w].etm.held - wm[w]) * (1e-3f / b.p.prot.track_lag_s);
        const float q = p + b.g2 * wm[w] * 1e-3f;
        if (q <= 0.0f || q >= b.p.p_max_pa) wm[w] = 0.0f;
        return std::fmin(std::fmax(q, 0.0f), b.p.p_max_pa);
    }
    // n periods at slip s with that reading from p; returns the last reading.
    float periods_following(int n, float s, float p) {
        for (int k = 0; k < n; ++k) {
            period(50.0f, s, s, p);
            p = follow(p);
            EXPECT_FALSE(b.ch[0].resp_bad) << k;
        }
        return p;
    }
};

TEST(BcuProtections, NoPressureBeforeTouchdownSpinUp) {
    Bcu u;
    for (int k = 0; k < 50; ++k) u.period(70.0f, 1.0f, 1.0f, 0.0f, false);  // airborne, wheels still
    EXPECT_EQ(u.b.ch[0].sig.x2d_pa, 0.0f);
    EXPECT_TRUE(u.b.status_word & ABS_STATUS_TOUCHDOWN);
}

TEST(BcuProtections, LockedWheelGetsZeroDesiredPressureAndOnsetAgain) {
    Bcu u;
    float s = u.lock_wheel0();
    EXPECT_EQ(u.b.ch[0].sig.x2d_pa, 0.0f);
    EXPECT_TRUE(u.b.status_word & ABS_STATUS_LOCK_RELEASE);
    for (int k = 0; k < 30; ++k) {
        s = std::fmax(0.05f, s - 0.05f);
        u.period(50.0f, s, 0.1f, 1e6f);
    }
    EXPECT_FALSE(u.b.status_word & ABS_STATUS_LOCK_RELEASE);
    EXPECT_EQ(u.b.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
}

// Between the hand-over speed and the old 5 m/s floor the channel is in anti-skid:
// a wheel locking there (4.5 m/s) is released.
TEST(BcuProtections, AWheelLockingJustAboveTheHandOverIsReleased) {
    Bcu u;
    ASSERT_LT(u.b.p.handover_speed_mps, 4.5f);  // braking from above: anti-skid down to the hand-over
    for (int k = 0; k < 100; ++k) u.period(4.5f, 0.1f, 0.1f, 3e6f);
    ASSERT_EQ(u.b.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    bool released = false;
    float s = 0.1f;
    for (int k = 0; k < 30 && !released; ++k) {
        s = std::fmin(0.99f, s + 0.1f);
        u.period(4.5f, s, 0.1f, 3e6f);
        released = (u.b.status_word & ABS_STATUS_LOCK_RELEASE) != 0;
    }
    EXPECT_TRUE(released);
}

// A short gap in the wheel-speed frames (ridden through, P8) during a locked-wheel
// release: the release goes on retracting at full speed; the gap's hold (laws
// frozen, pressure held) would keep the locked wheel's pressure for up to the
// 20-period time-out.
TEST(BcuProtections, ALockedWheelReleaseWinsOverTheGapHold) {
    Bcu u;
    float s = u.lock_wheel0();
    ASSERT_TRUE(u.b.status_word & ABS_STATUS_LOCK_RELEASE);
    const float umax = u.b.p.u_max_radps;
    ASSERT_EQ(u.b.ch[0].sig.u_radps, -umax);
    const uint16_t gap = static_cast<uint16_t>(u.b.p.gap_hold_periods + 4u);
    ASSERT_LT(gap, u.b.p.sensor_timeout_periods);
    for (uint16_t k = 0; k < gap; ++k) {
        u.period(50.0f, s, 0.1f, 4e6f, true, false);  // the RDU frame lost: a gap, not a time-out
        EXPECT_NE(u.b.ch[0].sig.mode, ABS_WHEEL_DEGRADED) << k;
        EXPECT_EQ(u.b.ch[0].sig.u_radps, -umax) << "gap period " << k;
    }
}

TEST(BcuProtections, ImplausibleWheelSpeedDegradesThatChannelOnly) {
    Bcu u;
    for (int k = 0; k < 20; ++k) u.period(50.0f, 0.1f, 0.1f, 3e6f);
    u.period(50.0f, -1.0f, 0.1f, 3e6f);  // wheel 0 at twice the rim speed in one period
    EXPECT_EQ(u.b.ch[0].sig.mode, ABS_WHEEL_DEGRADED);
    EXPECT_EQ(u.b.ch[1].sig.mode, ABS_WHEEL_ANTISKID);
    EXPECT_TRUE(u.b.fault_word & ABS_FAULT_WHEEL_SENSOR);
}

TEST(BcuProtections, ImplausiblePressureClosesTheLoopOnTheEstimate) {
    Bcu u;
    u.periods_following(20, 0.1f, 3e6f);
    const float before = u.b.ch[0].p_est_pa;
    EXPECT_FLOAT_EQ(before, u.b.in.pressure_pa[0]);  // plausible feedback: the estimate is the measurement
    EXPECT_FALSE(u.b.fault_word & ABS_FAULT_PRESSURE_SENSOR);
    u.period(50.0f, 0.1f, 0.1f, before + 6e6f);  // +6 MPa in 1 ms
    EXPECT_TRUE(u.b.fault_word & ABS_FAULT_PRESSURE_SENSOR);
    // the implausible 9 MPa is not used: the estimate moved by the held command only
    const float moved = u.b.g2 * u.b.ch[0].etm.held * 1e-3f;
    EXPECT_LT(std::fabs(u.b.ch[0].p_est_pa - before), std::fabs(moved) + 0.05e6f);
    EXPECT_LT(u.b.ch[0].p_est_pa, before + 1e6f);
}

// Pressure response (docs/safety.md): a reading that stays put while the EMAC
// drives the screw in is not trusted; the loop closes on the estimate, which
// carries the rise the screw drove, until the reading meets it again.
TEST(BcuProtections, PressureThatDoesNotFollowTheScrewIsNotTrusted) {
    // a reading stuck low but alive (it moves by a bit or two: the stuck rule
    // below does not see it): the response check after 2 MPa of driven rise
    auto alive = [](int k) { return 1e6f + ((k % 2) ? 400.0f : 0.0f); };
    Bcu u;
    bool tripped = false;
    int t = 0;
    for (; t < 200 && !tripped; ++t) {
        u.period(50.0f, 0.05f, 0.05f, alive(t));  // slip below the reference: the BCU applies
        tripped = u.b.ch[0].resp_bad;
    }
    ASSERT_TRUE(tripped);
    EXPECT_FALSE(u.b.ch[0].frz_stuck);
    EXPECT_TRUE(u.b.fault_word & ABS_FAULT_PRESSURE_SENSOR);
    EXPECT_GT(u.b.ch[0].p_est_pa, 1e6f + 1.5e6f);  // the screw's 2 MPa of rise, not the stuck 1 MPa
    // while the reading stays low it is not trusted again
    for (int k = 0; k < 50; ++k, ++t) u.period(50.0f, 0.05f, 0.05f, alive(t));
    EXPECT_TRUE(u.b.ch[0].resp_bad);
    // a reading that stays put while the BCU holds the screw driven is not
    // believed again while it does (the screw model, issue 25). Before, the
    // open-loop estimate was drawn to it and the automatic reference, to
    // which the stuck slip escalated, measured the friction from the stuck
    // reading: it was believed again within 3 s.
    {
        Bcu v;
        for (int j = 0; j < 3000; ++j) v.period(50.0f, 0.05f, 0.05f, alive(j));
        EXPECT_TRUE(v.b.ch[0].resp_bad || v.b.ch[0].scr_bad);
        EXPECT_TRUE(v.b.fault_word & ABS_FAULT_PRESSURE_SENSOR);
        EXPECT_GT(v.b.ch[0].p_est_pa, 5e6f) << "the screw's estimate, not the stuck reading";
    }
    // a reading that meets the estimate and follows the screw is trusted again
    // (once the rate check, which saw it jump from the stuck value, lets it
    // through, and it has followed the screw model's estimate for 0.5 s)
    float p = u.b.ch[0].p_est_pa;
    for (int k = 0; k < 700; ++k) {
        u.period(50.0f, 0.05f, 0.05f, p);
        p = u.follow(p);
    }
    EXPECT_FALSE(u.b.ch[0].resp_bad);
    EXPECT_FALSE(u.b.fault_word & ABS_FAULT_PRESSURE_SENSOR);
}

TEST(BcuProtections, AStuckPressureReadingIsNotTrustedUntilItChanges) {
    // campaign stops 4454 and 9947: a reading frozen bit for bit. Before, the
    // response check distrusted it after 2 MPa of rise, drew the estimate to
    // it on a 1 s time constant and then trusted it again, and the pressure
    // stood up to 2.2 MPa above a partial pedal for 0.94 s (P3)
    Bcu u;
    int k = 0;
    for (; k < 200 && !u.b.ch[0].frz_stuck; ++k) u.period(50.0f, 0.05f, 0.05f, 1e6f);
    ASSERT_TRUE(u.b.ch[0].frz_stuck);
    EXPECT_FALSE(u.b.ch[0].resp_bad) << "found before the 2 MPa of the response check";
    EXPECT_TRUE(u.b.fault_word & ABS_FAULT_PRESSURE_SENSOR);
    // the reading when it froze plus what the screw drove since: the screw
    // model's motor, lagging the full-speed command from rest (5 ms), for
    // four periods of its present speed, the most a healthy reading may lag;
    // at most four periods at full speed (0.16 MPa each)
    EXPECT_GT(u.b.ch[0].p_est_pa, 1e6f + 0.3e6f) << "after " << k << " periods";
    EXPECT_LT(u.b.ch[0].p_est_pa, 1e6f + 4.0f * 0.16e6f + 0.05e6f) << "after " << k << " periods";
    // never drawn to the stuck reading, never trusted while it repeats
    for (int j = 0; j < 3000; ++j) {
        u.period(50.0f, 0.05f, 0.05f, 1e6f);
        ASSERT_TRUE(u.b.ch[0].frz_stuck) << j;
        ASSERT_GT(u.b.ch[0].p_est_pa, 1.2e6f) << j;
    }
    // a reading that changes and meets the estimate while the screw stands
    // (the brake at the pilot's demand) shows nothing: a reading frozen at
    // the pressure the loop holds would do as much, so it is not believed
    // again (sensor campaign stop 6101)
    float p = u.b.ch[0].p_est_pa;
    EXPECT_GT(p, 9.5e6f) << "the brake at the pilot's 10 MPa";
    for (int j = 0; j < 700; ++j) {
        u.period(50.0f, 0.05f, 0.05f, p);
        p = u.follow(p);
    }
    EXPECT_TRUE(u.b.fault_word & ABS_FAULT_PRESSURE_SENSOR) << "believed with the screw standing";
    // one that follows the screw through a release and a re-apply (more
    // than ABS_SCREW_READMIT_TRAVEL_PA) for 0.5 s is trusted again
    float lo = p;
    for (int j = 0; j < 700; ++j) {
        u.period(50.0f, (j < 150) ? 0.3f : 0.05f, (j < 150) ? 0.3f : 0.05f, p);  // slip past the reference: release
        p = u.follow(p);
        lo = std::fmin(lo, p);
    }
    EXPECT_LT(lo, 10e6f - 1e6f) << "the release moved the screw";
    EXPECT_FALSE(u.b.ch[0].frz_stuck);
    EXPECT_FALSE(u.b.ch[0].resp_bad);
    EXPECT_FALSE(u.b.fault_word & ABS_FAULT_PRESSURE_SENSOR);
}

TEST(BcuProtections, AHealthyReadingAtRestOrLaggingOnePeriodIsNotStuck) {
    // a noise-free reading behind a coarse 10 kPa quantiser repeats while the
    // screw creeps, and a full-speed apply reaches the reading one period
    // after the command
    Bcu u;
    float q = 3e6f;
    for (int k = 0; k < 1000; ++k) {
        u.period(50.0f, 0.12f, 0.12f, 1e4f * std::round(q / 1e4f));  // near the reference
        q = u.follow(q);
        ASSERT_FALSE(u.b.ch[0].frz_stuck) << k;
    }
    Bcu v;
    float p = 1e6f;
    for (int k = 0; k < 300 && p < 9e6f; ++k) {
        v.period(50.0f, 0.05f, 0.05f, p);
        p = v.follow(p);  // the screw, one period behind
        ASSERT_FALSE(v.b.ch[0].frz_stuck) << k;
        ASSERT_FALSE(v.b.ch[0].resp_bad) << k;
    }
}

TEST(BcuProtections, PressureThatFollowsTheScrewStaysTrusted) {
    Bcu u;
    const float p = u.periods_following(300, 0.05f, 1e6f);  // never distrusted
    EXPECT_GT(p, 2e6f);  // the screw did drive more than one check window
}

// An EMAC as the HIL rig has it: the command the BCU sends in one period
// reaches the EMAC in the next, whose motor follows it with a 5 ms lag; the
// screw drives P = c_b x, held at 0 and p_max; the pressure at the end of
// that period is read by the BCU in the one after. Its reading, with a fault
// added, is what the BCU is sent.
struct LaggedScrew {
    float w = 0.0f, p, cmd = 0.0f;
    explicit LaggedScrew(float p0) : p(p0) {}
    void step(const Bcu& u, uint16_t k = 0) {
        w += (cmd - w) * (1e-3f / 5e-3f);
        cmd = u.b.ch[k].etm.held;
        p = std::fmin(std::fmax(p + u.b.g2 * w * 1e-3f, 0.0f), u.b.p.p_max_pa);
        if (p <= 0.0f || p >= u.b.p.p_max_pa) w = 0.0f;
    }
};

// The screw model (issue 25): a reading that follows a lagged screw through
// applies and releases stays trusted; one that drifts away from it (1 MPa/s
// either way), is offset by a step (1.5 MPa) or stands while the screw moves
// is condemned within 0.3 s (a drift of 1 MPa/s in 0.25 s, the others in
// 25 ms), and the channel closes on the screw's estimate.
TEST(BcuProtections, AReadingThatLeavesTheScrewModelIsNotTrusted) {
    for (int fault = 0; fault < 5; ++fault) {  // none, drift up, drift down, offset, frozen with noise
        Bcu u;
        LaggedScrew e(3e6f);
        int condemned_at = -1;
        uint32_t x = 11u;
        for (int k = 0; k < 2000 && condemned_at < 0; ++k) {
            // a wheel whose slip answers the true pressure (the reference at
            // 5 MPa, 0.02 per MPa) and a disturbance: applies and releases
            const float slip = 0.12f + (e.p - 5e6f) * 2e-8f + 0.02f * std::sin(static_cast<float>(k) * 0.02f);
            const float since = k >= 500 ? static_cast<float>(k - 500) * 1e-3f : -1.0f;
            x = x * 1103515245u + 12345u;
            const float noise = 10e3f * (static_cast<float>((x >> 16) % 1000u) / 500.0f - 1.0f);
            float read = e.p;
            if (since >= 0.0f) {
                if (fault == 1) read += 1e6f * since;
                if (fault == 2) read = std::fmax(read - 1e6f * since, 0.0f);
                if (fault == 3) read += 1.5e6f;
                if (fault == 4) read = 4e6f + noise;
            }
            u.period(50.0f, slip, slip, read);
            e.step(u);
            if (u.b.ch[0].scr_bad) condemned_at = k;
        }
        if (fault == 0) {
            EXPECT_EQ(condemned_at, -1) << "a reading that follows the screw is believed";
        } else {
            EXPECT_GE(condemned_at, 500) << fault;
            EXPECT_LE(condemned_at, 800) << fault;
            EXPECT_TRUE(u.b.fault_word & ABS_FAULT_PRESSURE_SENSOR) << fault;
            EXPECT_TRUE(u.b.ch[0].scr_bad) << fault;
        }
    }
}

// Round trip (docs/safety.md): EMAC_FB echoes the stamp of the BCU_CMD its
// EMAC applied. A late echo degrades the bank; a prompt one restores it.
TEST(BcuProtections, LateEchoDegradesTheBankAndAPromptOneRestoresIt) {
    Bcu u;
    for (int k = 0; k < 50; ++k) u.period(50.0f, 0.1f, 0.1f, 3e6f);
    EXPECT_FALSE(u.b.fault_word & ABS_FAULT_LATENCY);
    EXPECT_EQ(u.b.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    u.echo_lag = 12;  // every frame 6 periods late each way
    for (int k = 0; k < 40; ++k) u.period(50.0f, 0.1f, 0.1f, 3e6f);
    EXPECT_TRUE(u.b.fault_word & ABS_FAULT_LATENCY);
    EXPECT_EQ(u.b.ch[0].sig.mode, ABS_WHEEL_DEGRADED);
    EXPECT_EQ(u.b.ch[1].sig.mode, ABS_WHEEL_DEGRADED);
    EXPECT_TRUE(abs_bcu_fault_output(&u.b));
    u.echo_lag = 8;  // at the limit: still within it
    for (int k = 0; k < 40; ++k) u.period(50.0f, 0.1f, 0.1f, 3e6f);
    EXPECT_FALSE(u.b.fault_word & ABS_FAULT_LATENCY);
    EXPECT_EQ(u.b.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
}

// A lost feedback frame now and then is no gap (gap_hold_periods): a late
// round trip is still judged through it, and a prompt one is still prompt.
TEST(BcuProtections, ALateEchoIsSeenThroughALostFrameOrTwo) {
    for (const uint32_t every : {2u, 3u}) {
        Bcu u;
        u.fb_drop_every = every;
        for (int k = 0; k < 50; ++k) u.period(50.0f, 0.1f, 0.1f, 3e6f);
        EXPECT_FALSE(u.b.fault_word & ABS_FAULT_LATENCY) << every;
        u.echo_lag = 12;
        bool late = false;
        for (int k = 0; k < 60; ++k) {
            u.period(50.0f, 0.1f, 0.1f, 3e6f);
            late = late || (u.b.fault_word & ABS_FAULT_LATENCY) != 0u;
        }
        EXPECT_TRUE(late) << every;
        EXPECT_FALSE(u.b.fault_word & ABS_FAULT_INPUT_GAP) << every;
    }
}

TEST(BcuProtections, EchoThatNeverAnswersIsLateAndTheCommandIsResent) {
    Bcu u;
    for (int k = 0; k < 50; ++k) u.period(50.0f, 0.1f, 0.1f, 3e6f);
    u.stuck_stamp = static_cast<int>((u.b.cnt.periods - 1u) & 0xFFu);  // the EMAC hears no more commands
    // the next command the event trigger sends waits for an answer that never comes
    int first = -1;
    for (int k = 0; k < 200 && first < 0; ++k) {
        u.period(50.0f, 0.1f, 0.1f, 3e6f);
        if (u.b.rtt[0].waiting) first = k;
    }
    ASSERT_GE(first, 0);
    EXPECT_FALSE(u.b.fault_word & ABS_FAULT_LATENCY);
    // from 3 periods without an answer the command goes out every period ...
    u.period(50.0f, 0.1f, 0.1f, 3e6f);
    u.period(50.0f, 0.1f, 0.1f, 3e6f);
    for (int k = 0; k < 20; ++k) {
        const uint32_t before = u.cmd_frames;
        u.period(50.0f, 0.1f, 0.1f, 3e6f);
        EXPECT_EQ(u.cmd_frames - before, 1u) << k;
    }
    // ... and beyond 8 periods it is late: the bank holds its pressure
    EXPECT_TRUE(u.b.fault_word & ABS_FAULT_LATENCY);
    EXPECT_EQ(u.b.ch[0].sig.mode, ABS_WHEEL_DEGRADED);
}

// A gap of every frame (10 periods both ways, the P8 gap) just after a
// command went out: the EMACs' frames come back echoing that command, 11
// periods on. That round trip waited out the gap, which INPUT_GAP reports: it
// is not judged late, and the command re-sent after the gap answers in time.
// An EMAC that answers nothing after the gap is late once its frames have
// come for longer than the bound (8 periods).
TEST(BcuProtections, AnEchoThatWaitedOutAGapIsNotLate) {
    for (const bool answers : {true, false}) {
        Bcu u;
        for (int k = 0; k < 50; ++k) u.period(50.0f, 0.1f, 0.1f, 3e6f);
        int sent = -1;
        for (int k = 0; k < 200 && sent < 0; ++k) {
            u.period(50.0f, 0.1f, 0.1f, 3e6f);
            if (u.b.rtt[0].waiting) sent = static_cast<int>((u.b.cnt.periods - 1u) & 0xFFu);
        }
        ASSERT_GE(sent, 0);
        bool gap_seen = false;
        for (int k = 0; k < 10; ++k) {  // nothing comes in, what goes out is lost
            abs_can_frame_t out[4];
            (void)abs_bcu_step(&u.b, 1e-3f, out, 4);
            gap_seen = gap_seen || (u.b.fault_word & ABS_FAULT_INPUT_GAP) != 0u;
            EXPECT_FALSE(u.b.fault_word & ABS_FAULT_LATENCY) << k;
        }
        EXPECT_TRUE(gap_seen);
        u.stuck_stamp = sent;  // the EMACs applied nothing of the gap
        int late_at = -1;
        for (int k = 0; k < 30; ++k) {
            if (answers && k == 2) u.stuck_stamp = -1;  // the re-sent command heard
            u.period(50.0f, 0.1f, 0.1f, 3e6f);
            if (late_at < 0 && (u.b.fault_word & ABS_FAULT_LATENCY)) late_at = k;
        }
        if (answers) {
            EXPECT_EQ(late_at, -1) << "a gap's round trip judged late";
            EXPECT_EQ(u.b.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
        } else {
            EXPECT_GE(late_at, 8);
            EXPECT_LE(late_at, 10);
        }
    }
}

TEST(BcuProtections, RestartIsReportedOnceInTheFirstStatusFrame) {
    Bcu u;
    abs_can_frame_t out[4];
    uint16_t n = abs_bcu_step(&u.b, 1e-3f, out, 4);
    ASSERT_GE(n, 1u);
    abs_bcu_status_t s;
    uint16_t c;
    ASSERT_EQ(abs_decode_bcu_status(&out[n - 1], &s, &c), ABS_MSG_OK);
    EXPECT_TRUE(s.fault_word & ABS_FAULT_RESTART);
    for (int k = 0; k < 10; ++k) n = abs_bcu_step(&u.b, 1e-3f, out, 4);
    ASSERT_EQ(abs_decode_bcu_status(&out[n - 1], &s, &c), ABS_MSG_OK);
    EXPECT_FALSE(s.fault_word & ABS_FAULT_RESTART);
}

TEST(BcuRejects, EveryBadCrcCounterOrDlcFrameIsRejectedAndCounted) {
    Bcu u;
    u.period(50.0f, 0.1f, 0.1f, 3e6f);
    const abs_bcu_counters_t c0 = u.b.cnt;
    float expect_w = u.b.in.wheel_speed_radps[0];  // what a rejected frame must leave alone
    ASSERT_NE(expect_w, 10.0f);
    int crc = 0, dlc = 0, rep = 0;
    for (int k = 0; k < 64; ++k) {
        abs_can_frame_t f = u.rdu(50.0f, 10.0f, 10.0f);
        if (k % 3 == 1) f.data[3] = static_cast<uint_least8_t>(f.data[3] ^ 0x40u);  // a different speed, if used
        switch (k % 3) {
        case 0:  // one bit anywhere after the CRC byte
            f.data[1 + (k % 7)] = static_cast<uint_least8_t>((f.data[1 + (k % 7)] ^ (1u << (k % 8))) & 0xFFu);
            EXPECT_EQ(abs_bcu_rx_frame(&u.b, &f), ABS_MSG_ERR_CRC);
            ++crc;
            break;
        case 1:
            f.dlc = static_cast<uint16_t>(k % 8);  // 0..7, never the right 8
            EXPECT_EQ(abs_bcu_rx_frame(&u.b, &f), ABS_MSG_ERR_DLC);
            ++dlc;
            break;
        default: {  // a valid frame, then the same again: the repeat is stale
            EXPECT_EQ(abs_bcu_rx_frame(&u.b, &f), ABS_MSG_OK);
            expect_w = u.b.in.wheel_speed_radps[0];
            EXPECT_NEAR(expect_w, 10.0f, 0.01f);
            EXPECT_EQ(abs_bcu_rx_frame(&u.b, &f), ABS_MSG_ERR_REPEAT);
            ++rep;
            break;
        }
        }
        EXPECT_FLOAT_EQ(u.b.in.wheel_speed_radps[0], expect_w) << k;  // rejected frames change nothing
    }
    EXPECT_EQ(u.b.cnt.rejected_crc - c0.rejected_crc, static_cast<uint32_t>(crc));
    EXPECT_EQ(u.b.cnt.rejected_dlc - c0.rejected_dlc, static_cast<uint32_t>(dlc));
    EXPECT_EQ(u.b.cnt.counter_repeat - c0.counter_repeat, static_cast<uint32_t>(rep));
    abs_can_frame_t out[4];
    uint16_t n = 0;
    for (int k = 0; k < 10; ++k) n = abs_bcu_step(&u.b, 1e-3f, out, 4);
    abs_bcu_status_t s;
    uint16_t c;
    ASSERT_EQ(abs_decode_bcu_status(&out[n - 1], &s, &c), ABS_MSG_OK);
    EXPECT_TRUE(s.fault_word & ABS_FAULT_BAD_FRAME);
    EXPECT_TRUE(s.fault_word & ABS_FAULT_COUNTER);
    EXPECT_GE(s.bus_errors, 64u);  // every rejection counted (saturates at 255)
}

}  // namespace

// The ground observer (issue 25): a ground speed that slows as the brakes
// imply is believed; one that stands still under the same brakes (frozen,
// with noise on it) is blamed within a few tenths of a second, for the
// landing. The decel per Pa is the reference aircraft's K_b / (R_g m).
TEST(Protections, AGroundSpeedThatDoesNotSlowAsTheBrakesImplyIsBlamed) {
    for (int frozen = 0; frozen < 2; ++frozen) {
        Prot t;
        t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        const float a = t.in.decel_per_pa * 10e6f;  // 5 MPa on each of two brakes: 5.95 m/s^2
        float v = 60.0f;
        uint32_t x = 7u;
        int blamed_at = -1;
        for (int k = 0; k < 1000 && blamed_at < 0; ++k) {
            v -= a * 1e-3f;
            x = x * 1103515245u + 12345u;
            const float noise = 0.1f * (static_cast<float>((x >> 16) % 1000u) / 500.0f - 1.0f);
            const float read = (frozen && k >= 200) ? 58.8f + noise : v + noise;
            abs_prot_output_t o = t.step(read, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
            if (!o.ground_ok) blamed_at = k;
        }
        if (frozen) {
            EXPECT_GE(blamed_at, 200);
            EXPECT_LE(blamed_at, 200 + 300) << "a frozen reading is blamed within 0.3 s";
            EXPECT_TRUE(t.s.ground_bad & ABS_PROT_GROUND_CROSS);
        } else {
            EXPECT_EQ(blamed_at, -1) << "a reading that slows with the brakes is believed";
        }
    }
}

// The observer's other side: a ground speed that falls faster than the
// brakes and the aerodynamic drag can slow the aircraft (a drift down, an
// offset low) is blamed too. Drag is in the model (the reference aircraft's
// rho C_x S_x / (2 m)): a reading that slows with brakes and drag is
// believed. An offset's onset is a step the rate check refuses for tens of
// periods; the observer bridges them on its prediction, and the reading it
// comes back at, 3 m/s below, is blamed.
TEST(Protections, AGroundSpeedThatSlowsFasterThanBrakesAndDragAllowIsBlamed) {
    for (int fault = 0; fault < 3; ++fault) {  // none, drift down, offset down
        Prot t;
        t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        t.in.drag_per_v2 = 0.5f * 1.225f * 0.05f * 50.0f / 12000.0f;
        const float a = t.in.decel_per_pa * 10e6f;  // 5 MPa on each of two brakes
        float v = 60.0f;
        int blamed_at = -1;
        for (int k = 0; k < 1500 && blamed_at < 0; ++k) {
            v -= (a + t.in.drag_per_v2 * v * v) * 1e-3f;
            const float since = k >= 200 ? static_cast<float>(k - 200) * 1e-3f : -1.0f;
            float read = v;
            if (fault == 1 && since >= 0.0f) read -= 3.0f * since;  // 3 m/s^2 faster
            if (fault == 2 && since >= 0.0f) read -= 3.0f;
            abs_prot_output_t o = t.step(read, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
            if (t.s.ground_bad) blamed_at = k;
            (void)o;
        }
        if (fault == 0) {
            EXPECT_EQ(blamed_at, -1) << "a reading that slows with brakes and drag is believed";
        } else {
            EXPECT_GE(blamed_at, 200) << fault;
            EXPECT_LE(blamed_at, 200 + 600) << fault;
            // the drift by the observer's innovation; the offset's step by
            // the value it comes back at after the bridge
            EXPECT_TRUE(t.s.ground_bad & (fault == 1 ? ABS_PROT_GROUND_CROSS : ABS_PROT_GROUND_STEP)) << fault;
        }
    }
}

// A reading that steps (a bit stuck or flipped: 81.92 m/s more for bit 13)
// is refused by the rate check for reseed_periods and then taken; the value
// it comes back at is judged against the observer's bridge, and the reading
// is blamed before the BCU believes it (sensor-fault stop 4184 of seed 7: the
// BCU believed 116 m/s for 1 s and released every brake). A spike of one
// sample, or a step that ends within the refusal, comes back where the
// aircraft is and is no fault; a reading stuck at 0 is judged as a step too
// (sensor-fault stop 7897 of seed 7: believed for one period, it took the
// BCU's estimate down to the braked wheels).
TEST(Protections, AGroundSpeedThatStepsIsBlamedBeforeItIsBelieved) {
    // noise-free and with 0.1 m/s on the ground speed and 0.2 rad/s on the
    // wheels, the step early or late in the window
    for (int variant = 0; variant < 4; ++variant) {
        const bool noisy = (variant & 1) != 0;
        const int at = (variant & 2) ? 700 : 300;
        for (int fault = 0; fault < 5; ++fault) {  // a step up, a step down, a spike, a step that ends, stuck at 0
            Prot t;
            t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
            t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
            t.in.drag_per_v2 = 0.5f * 1.225f * 0.05f * 50.0f / 12000.0f;
            const float a = t.in.decel_per_pa * 10e6f;
            float v = 40.0f;
            uint32_t x = 11u;
            bool believed_wrong = false;
            for (int k = 0; k < at + 1200; ++k) {
                v -= (a + t.in.drag_per_v2 * v * v) * 1e-3f;
                x = x * 1103515245u + 12345u;
                const float u = static_cast<float>((x >> 16) % 1000u) / 500.0f - 1.0f;  // -1 .. 1
                float read = v + (noisy ? 0.1f * u : 0.0f);
                if (k >= at && ((fault == 0) || (fault == 1 && k < at + 1100) || (fault == 2 && k == at) ||
                                (fault == 3 && k < at + 50))) {
                    read += (fault == 1) ? -20.48f : 81.92f;
                }
                if (fault == 4 && k >= at) read = 0.0f;  // below the observer's speeds, blamed all the same
                const float wn = noisy ? 0.2f * u : 0.0f;
                abs_prot_output_t o = t.step(read, Prot::w(v, 0.1f) + wn, Prot::w(v, 0.1f) - wn);
                believed_wrong = believed_wrong || (o.ground_ok && std::fabs(read - v) > 1.0f);
            }
            EXPECT_FALSE(believed_wrong) << fault << " variant " << variant;
            if (fault < 2 || fault == 4) {
                EXPECT_TRUE(t.s.ground_bad & ABS_PROT_GROUND_STEP) << fault << " variant " << variant;
            } else {
                EXPECT_EQ(t.s.ground_bad, 0u) << fault << " variant " << variant;
            }
        }
    }
}

// Every wheel faster than the aircraft blames the ground speed, unless every
// wheel's reading stepped there together (refused by the rate check, then
// taken far from where it was): that is the RDU's wheel data, a bit flipped on
// every wheel (sensor-fault stop 5441 of seed 7: the ground speed was blamed
// and the slip loops braked on readings 54 m/s above wheels locked on ice).
// A ground speed that reads low from the start, with no step, is still the
// ground speed's.
TEST(Protections, EveryWheelSteppingAboveTheAircraftIsTheWheelData) {
    // steps of 154 rad/s (what stop 5441 read) and 40.96 rad/s (bit 12, just
    // past one period's rate allowance), noise-free and with 0.2 rad/s of
    // noise, early or late in the window
    for (int variant = 0; variant < 8; ++variant) {
        const float jump = (variant & 1) ? 40.96f : 154.0f;
        const bool noisy = (variant & 2) != 0;
        const int at = (variant & 4) ? 900 : 500;
        for (int stepped = 0; stepped < 2; ++stepped) {
            Prot t;
            float v = 60.0f;
            uint32_t x = 5u;
            for (int k = 0; k < at + 1000; ++k) {
                v -= 2e-3f;
                x = x * 1103515245u + 12345u;
                const float u = static_cast<float>((x >> 16) % 1000u) / 500.0f - 1.0f;  // -1 .. 1
                const float wn = noisy ? 0.2f * u : 0.0f;
                float w0 = Prot::w(v, 0.05f) + wn;
                float w1 = Prot::w(v, 0.05f) - wn;
                float read = v;
                if (stepped && k >= at) {
                    w0 += jump;  // every wheel's reading at once
                    w1 += jump;
                }
                if (!stepped) read = v - 8.0f;  // the ground speed low all along
                t.step(read, w0, w1, 1e6f, 1e6f);
            }
            if (stepped) {
                EXPECT_TRUE(t.s.wheel_bad[0] && t.s.wheel_bad[1]) << variant;
                EXPECT_EQ(t.s.ground_bad, 0u) << variant;
            } else {
                EXPECT_FALSE(t.s.wheel_bad[0] || t.s.wheel_bad[1]) << variant;
                EXPECT_NE(t.s.ground_bad, 0u) << variant;
            }
        }
    }
}

// Without a ground speed the locked-wheel check runs on its own wheel-based
// estimate, which falls at ref_decel_mps2 from the fastest plausible wheel: no
// higher than the task's estimate of the period before (in.v_est_mps), which
// the task's free wheels bring down. An estimate left high by readings that
// were wrong (sensor-fault stop 1823 of seed 7, every wheel flipped high, the
// ground speed blamed for it) otherwise reads wheels rolling free at the
// aircraft's speed as locked, and releases them.
TEST(Protections, TheLockCheckWithoutAGroundSpeedIsNoHigherThanTheTasksEstimate) {
    for (int bounded = 0; bounded < 2; ++bounded) {
        Prot t;
        t.s.ground_bad = ABS_PROT_GROUND_CROSS;  // blamed before
        t.s.v_wheels_mps = 160.0f;              // left high by wrong readings (bit 15)
        t.in.v_est_mps = bounded ? 40.0f : 0.0f;  // 0: no estimate given
        bool released = false;
        for (int k = 0; k < 50; ++k) {
            abs_prot_output_t o = t.step(40.0f, Prot::w(40.0f, 0.0f), Prot::w(40.0f, 0.0f), 1e6f, 1e6f);
            released = released || o.release[0] || o.release[1];
        }
        EXPECT_EQ(released, bounded == 0) << bounded;
    }
}

// The aircraft does not speed up under its brakes: with the pedal pressed, a
// ground speed that rises 1 m/s above its lowest while no rim rises with it
// is the reading's (a drift up: sensor-fault stop 1390 of seed 7, after the
// observer had switched off). An aircraft that does speed up takes its
// rolling wheels with it, and one that slows is no fault either. The observer
// is off here (no brake model), so this check alone judges.
TEST(Protections, AGroundSpeedThatRisesUnderTheBrakesAloneIsBlamed) {
    // 1.5 and 0.8 m/s^2, noise-free and with 0.1 m/s on the ground speed and
    // 0.2 rad/s on the wheels
    for (int variant = 0; variant < 4; ++variant) {
        const float rate = (variant & 1) ? 0.8e-3f : 1.5e-3f;  // m/s a period
        const bool noisy = (variant & 2) != 0;
        for (int c = 0; c < 3; ++c) {  // the reading rises alone, with the rims, falls with them
            Prot t;
            float v = 30.0f;
            float drift = 0.0f;
            uint32_t x = 3u;
            for (int k = 0; k < 3000; ++k) {
                if (k >= 500) {
                    if (c == 0) drift += rate;  // the reading up, the aircraft not
                    if (c == 1) v += rate;      // the aircraft speeds up
                    if (c == 2) v -= rate;
                }
                x = x * 1103515245u + 12345u;
                const float u = static_cast<float>((x >> 16) % 1000u) / 500.0f - 1.0f;  // -1 .. 1
                const float gn = noisy ? 0.1f * u : 0.0f;
                const float wn = noisy ? 0.2f * u : 0.0f;
                t.step(v + drift + gn, Prot::w(v, 0.02f) + wn, Prot::w(v, 0.02f) - wn, 1e6f, 1e6f);
            }
            if (c == 0) {
                EXPECT_TRUE(t.s.ground_bad & ABS_PROT_GROUND_RISE) << variant;
            } else {
                EXPECT_EQ(t.s.ground_bad & ABS_PROT_GROUND_RISE, 0u) << c << " variant " << variant;
            }
        }
    }
    // not while the pedal is released: idle thrust may speed the aircraft up
    Prot t;
    t.in.braking = false;
    float read = 30.0f;
    for (int k = 0; k < 3000; ++k) {
        if (k >= 500) read += 1.5e-3f;
        t.step(read, Prot::w(30.0f, 0.02f), Prot::w(30.0f, 0.02f), 0.0f, 0.0f);
    }
    EXPECT_EQ(t.s.ground_bad & ABS_PROT_GROUND_RISE, 0u);
}

// The observer starts on one sample of the reading; it settles on 20 ms for
// 50 periods before judging, so a first sample 4 sigma off (0.35 m/s of
// 0.1 m/s noise) is no alarm at a light deceleration (envelope stop 1745 of
// seed 7 lit the caution at 0.06 s). A reading off by 3 m/s after the
// settling still is.
TEST(Protections, TheObserverSettlesOnItsFirstSamplesBeforeJudging) {
    for (int late = 0; late < 2; ++late) {
        Prot t;
        t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        t.in.drag_per_v2 = 0.5f * 1.225f * 0.05f * 50.0f / 12000.0f;
        float v = 37.0f;
        bool blamed = false;
        for (int k = 0; k < 600; ++k) {
            v -= t.in.drag_per_v2 * v * v * 1e-3f;
            float read = v;
            if (k == 0) read += 0.35f;                   // the first sample, 4 sigma off
            if (late && k >= 300) read -= 3.0f;          // a step after the settling
            t.step(read, Prot::w(v, 0.0f), Prot::w(v, 0.0f), 0.0f, 0.0f);
            blamed = blamed || t.s.ground_bad != 0u;
        }
        EXPECT_EQ(blamed, late == 1) << (late ? "a 3 m/s step is blamed" : "a noisy first sample is not");
    }
}

// The free-wheel check: every brake released and every wheel still reading a
// slip the ground speed gives it, not spinning up: the ground speed reads high
// (3 m/s here, no freeze): blamed for the landing. Wheels that spin up after
// a release (their slip falling) are not.
TEST(Protections, FreeWheelsThatReadASteadySlipBlameTheGroundSpeed) {
    // free wheels slowing with the aircraft at 1 m/s^2 under a reading 3 m/s
    // high: blamed once the 30 repeats are in and the free wheels' readings
    // have moved (0.125 m/s, smoothed on 50 ms: wheels_follow tells them from
    // readings that stand, every wheel's frozen)
    Prot t;
    int blamed_at = -1;
    for (int k = 0; k < 400 && blamed_at < 0; ++k) {
        const float v = 40.0f - 0.001f * static_cast<float>(k);
        abs_prot_output_t o = t.step(v + 3.0f, Prot::w(v, 0.0f), Prot::w(v, 0.0f), 0.0f, 0.0f);
        if (!o.ground_ok) blamed_at = k;
    }
    EXPECT_GE(blamed_at, 29);
    EXPECT_LE(blamed_at, 200);
    EXPECT_TRUE(t.s.ground_bad & ABS_PROT_GROUND_CROSS);
    Prot u;
    for (int k = 0; k < 100; ++k) {
        const float slip = 0.3f * std::exp(-static_cast<float>(k) / 20.0f);  // spinning up
        abs_prot_output_t o = u.step(40.0f, Prot::w(40.0f, slip), Prot::w(40.0f, slip), 0.0f, 0.0f);
        EXPECT_TRUE(o.ground_ok) << k;
    }
}

// The observer's isolation: the brakes imply more deceleration than the
// ground speed shows, and one brake is far above the other (the slip loop
// drives it up over a reading that stands while its wheel locks, and that
// brake's torque no longer reaches the ground): that wheel's sensor is
// condemned and the ground speed kept. With the brakes alike the ground
// speed is blamed (the test above).
TEST(Protections, AnObserverAlarmWithOneBrakeFarAboveTheOtherCondemnsThatWheel) {
    Prot t;
    t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
    t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
    float v = 60.0f;
    int alarm_at = -1;
    for (int k = 0; k < 1000 && alarm_at < 0; ++k) {
        v -= 3.0f * 1e-3f;  // the aircraft slows at 3 m/s^2; 8 + 4 MPa imply 7.1
        abs_prot_output_t o = t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f), 8e6f, 4e6f);
        if (t.s.wheel_bad[0] || !o.ground_ok) alarm_at = k;
    }
    ASSERT_GE(alarm_at, 0) << "the observer never alarmed";
    EXPECT_LE(alarm_at, 300);
    EXPECT_TRUE(t.s.wheel_bad[0]);
    EXPECT_FALSE(t.s.wheel_bad[1]);
    EXPECT_EQ(t.s.ground_bad, 0u);
}

// A ground speed reading low (a bit flipped, 2.5 m/s): the wheel braked least
// overspeeds first, and its partner, braked, reads no slip at all. That is the
// ground speed, not the first wheel's sensor (campaign stop 7180 of seed 7
// condemned the wheel while the tighter overspeed bound was new).
TEST(Protections, OneWheelOverspeedingWhileItsPartnerReadsNoSlipBlamesTheGroundSpeed) {
    Prot t;
    float v = 40.0f;  // slowing at 8 m/s^2, both wheels' rims following it
    for (int k = 0; k < 100; ++k, v -= 8e-3f) t.step(v - 2.5f, Prot::w(v, 0.0f), Prot::w(v, 0.05f));
    EXPECT_FALSE(t.s.wheel_bad[0]);
    EXPECT_FALSE(t.s.wheel_bad[1]);
    EXPECT_TRUE(t.s.ground_bad & ABS_PROT_GROUND_CROSS);
    // the same overspeed with the partner reading a slip: that wheel's sensor
    Prot u;
    v = 40.0f;
    for (int k = 0; k < 20; ++k) u.step(v, Prot::w(v + 3.0f, 0.0f), Prot::w(v, 0.1f));
    EXPECT_TRUE(u.s.wheel_bad[0]);
    EXPECT_EQ(u.s.ground_bad, 0u);
}

// A pressure reading that stands at 0 is no released brake (the BCU does not
// trust it: bcu_protect.c's stuck-pressure rule): free wheels need trusted
// pressures (campaign stop 4876 of seed 7, every pressure stuck at 0 for
// 0.4 s on wet, blamed the ground speed and locked a wheel).
TEST(Protections, WheelsWithAnUntrustedZeroPressureAreNoFreeWheels) {
    Prot t;
    for (int k = 0; k < 2; ++k) t.in.pressure_trusted[k] = false;
    for (int k = 0; k < 100; ++k) t.step(40.0f, Prot::w(40.0f, 0.1f), Prot::w(40.0f, 0.1f), 0.0f, 0.0f);
    EXPECT_EQ(t.s.ground_bad, 0u);
}

// Readings that all stand far below the ground speed with the brakes off
// (every wheel stuck at 0: the RDU's data) are no free wheels: the free-wheel
// check leaves the ground speed alone (campaign stop 8318 of seed 7).
TEST(Protections, DeadReadingsAreNoFreeWheels) {
    Prot t;
    for (int k = 0; k < 200; ++k) t.step(40.0f - 0.001f * static_cast<float>(k), 0.0f, 0.0f, 0.0f, 0.0f);
    EXPECT_EQ(t.s.ground_bad, 0u);
}

// ---- MC/DC of protections.c: the decisions' conditions one at a time

// The ground speed from bank B alone (bank A's frame flags it invalid): used
// while B's frame carries it valid, and each of B's fresh samples is range
// checked; B's frame flagging it invalid too leaves no ground speed.
TEST(Protections, TheGroundSpeedOfBankBAloneIsUsedAndCheckedWhileItsFrameCarriesIt) {
    Prot t;
    const float w = Prot::w(50.0f, 0.1f);
    t.in.rdu_ok[1] = true;
    t.in.rdu_fresh[1] = true;
    t.in.ground_valid[0] = false;
    t.in.ground_valid[1] = true;
    abs_prot_output_t o = t.step(50.0f, w, w);
    EXPECT_TRUE(o.ground_ok) << "bank B carries it";
    o = t.step(150.0f, w, w);  // above ground_speed_max_mps: B's fresh sample is checked
    EXPECT_FALSE(o.ground_ok);
    EXPECT_EQ(t.s.implausible_samples, 1u);
    for (int k = 0; k < 25; ++k) o = t.step(50.0f, w, w);
    EXPECT_TRUE(o.ground_ok);
    t.in.ground_valid[1] = false;  // B's frame flags it too
    o = t.step(50.0f, w, w);
    EXPECT_FALSE(o.ground_ok);
    EXPECT_TRUE(o.fault & ABS_FAULT_GROUND_SENSOR);
    EXPECT_TRUE(o.wheel_ok[0] && o.wheel_ok[1]);
}

// A ground speed frozen above the aircraft a second time in a landing is no
// freeze but an offset: blamed for the landing (CROSS), not only until the
// reading changes (FROZEN, the first time).
TEST(Protections, AGroundSpeedFrozenAboveTheAircraftASecondTimeIsBlamedForTheLanding) {
    Prot t;
    abs_prot_output_t o{};
    float v = 18.0f;
    for (int k = 0; k < 50; ++k, v -= 0.004f) o = t.step(v, Prot::w(v, 0.001f), Prot::w(v, 0.0015f), 0.0f, 0.0f);
    ASSERT_TRUE(o.ground_ok);
    for (int round = 0; round < 2; ++round) {
        const float frozen = v + 0.5f;
        int condemned = -1;
        for (int k = 0; k < 200 && condemned < 0; ++k) {
            o = t.step(frozen, Prot::w(v, 0.001f), Prot::w(v, 0.0015f), 0.0f, 0.0f);
            if (!o.ground_ok) condemned = k;
        }
        EXPECT_NEAR(condemned, 30, 1) << round;
        // the reading changes again, the wheels slowing with the aircraft
        for (int k = 0; k < 100; ++k, v -= 0.004f) {
            o = t.step(v, Prot::w(v, 0.001f), Prot::w(v, 0.0015f), 0.0f, 0.0f);
        }
        if (round == 0) {
            EXPECT_TRUE(o.ground_ok) << "the first freeze: believed again once it changes";
            EXPECT_EQ(t.s.ground_bad, 0u);
        } else {
            EXPECT_FALSE(o.ground_ok) << "the second: an offset, for the landing";
            EXPECT_TRUE(t.s.ground_bad & ABS_PROT_GROUND_CROSS);
        }
    }
}

// Every wheel faster than a ground speed that does not fall, the rims
// standing too: the wheels neither stand while the aircraft slows nor move
// with it, and the check waits; after ABS_FOLLOW_WAIT_PERIODS (500) it
// blames the ground speed as the other checks do, not before.
TEST(Protections, ACheckThatCannotTellWaitsHalfASecondThenBlamesTheGroundSpeed) {
    Prot t;
    abs_prot_output_t o{};
    int blamed = -1;
    for (int k = 0; k < 1000 && blamed < 0; ++k) {
        o = t.step(30.0f, Prot::w(40.0f, 0.0f), Prot::w(40.0f, 0.0f));
        if (!o.ground_ok) blamed = k;
    }
    // overspeed_confirm_periods (10), then the 500 periods' wait
    EXPECT_NEAR(blamed, 10 + 500, 3);
    EXPECT_TRUE(t.s.ground_bad & ABS_PROT_GROUND_CROSS);
    EXPECT_TRUE(o.wheel_ok[0] && o.wheel_ok[1]);
}

// Every wheel released and none spinning up for release_timeout_s while the
// ground speed falls (8 m/s^2) and the readings stand: no wheel follows the
// aircraft, so every wheel speed is condemned (each released for
// sensor_release_s) and the ground speed kept. Under a ground speed that does
// not fall the ground speed is blamed (EveryWheelReleasedAndNotSpinningUp...).
TEST(Protections, EveryWheelReleasedWhoseReadingStandsWhileTheAircraftSlowsIsCondemned) {
    Prot t;
    abs_prot_output_t o{};
    float v = 50.0f;
    int condemned = -1;
    for (int k = 0; k < 1200 && condemned < 0; ++k, v -= 8e-3f) {
        o = t.step(v, 10.0f, 10.0f);  // rims at 3.5 m/s: locked, both released at once
        if (t.s.wheel_bad[0] && t.s.wheel_bad[1]) condemned = k;
    }
    EXPECT_NEAR(condemned, 1000 + 3, 3) << "at release_timeout_s";
    EXPECT_TRUE(o.ground_ok);
    EXPECT_EQ(t.s.ground_bad, 0u);
    EXPECT_TRUE(o.release[0] && o.release[1]) << "each released for sensor_release_s";
    EXPECT_FALSE(o.wheel_ok[0] || o.wheel_ok[1]);
}

// firm_no_slip needs a partner to compare with: a wheel reading no slip
// under a brake that rises to 10 MPa (the frozen case of
// AWheelReadingTooLittleSlipForItsBrakeIsCondemned) is condemned after 20
// periods beside a braked partner that reads a slip; not on a single-wheel
// aircraft (thin_every's, once the aircraft has slowed 1 m/s), nor beside a
// partner whose reading the RDU flags invalid, nor beside one whose brake is
// released (its slip is no measure of what a brake holds).
TEST(Protections, AWheelReadingTooLittleSlipIsJudgedOnlyAgainstAPlausibleBrakedPartner) {
    enum class Case { partnered, single, partner_invalid, partner_released };
    for (const Case c : {Case::partnered, Case::single, Case::partner_invalid, Case::partner_released}) {
        Prot t;
        t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        if (c == Case::single) t.in.n_wheels = 1;
        if (c == Case::partner_invalid) t.in.wheel_valid[1] = false;
        const float p1 = c == Case::partner_released ? 0.0f : 3e6f;
        const float v0 = 80.0f;
        float v = v0;
        float p0 = 0.0f;
        int condemned = -1;
        uint32_t seed = 5u;
        auto noise = [&seed]() {
            seed = seed * 1664525u + 1013904223u;
            return (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f) * 0.2f;
        };
        for (int k = 0; k < 150 && condemned < 0; ++k, v -= 2e-3f) {
            p0 = std::min(p0 + 1e8f * 1e-3f, 10e6f);
            t.step(v, Prot::w(v0, 0.0f) + noise(), Prot::w(v, 0.05f), p0, p1);
            if (t.s.wheel_bad[0]) condemned = k;
        }
        if (c == Case::partnered) {
            EXPECT_GE(condemned, 20);
            EXPECT_LE(condemned, 30);
        } else {
            EXPECT_LT(condemned, 0) << static_cast<int>(c);
        }
        EXPECT_FALSE(t.s.wheel_bad[1]) << static_cast<int>(c);
    }
}

// A pressure reading that is no number while its brake is at rest is no
// rest: the rest starts again on the next reading (a reading offset 1.6 MPa
// from power-up, as in the offset case of
// AWheelReadingTooLittleSlipForItsBrakeIsCondemned, keeps its 1.6 MPa rest,
// and its wheel, at 0.1 % of slip under 0.4 MPa of true brake, is not
// condemned). Taken as a rest of 0, the brake would count from 0: 2 MPa at
// 0.1 % of slip, condemned. The tyre's filters skip that sample too.
TEST(Protections, APressureReadingThatIsNoNumberAtRestStartsTheRestAgain) {
    for (const bool nan_at_rest : {false, true}) {
        Prot t;
        t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        float v = 80.0f;
        int condemned = -1;
        for (int k = 0; k < 160 && condemned < 0; ++k, v -= 2e-3f) {
            const int applied = k - 10;  // 10 periods at rest first
            const float x0 = applied <= 0 ? 0.0f : std::min(1e8f * 1e-3f * static_cast<float>(applied), 2.0e6f);
            const float p0 = (nan_at_rest && k == 3) ? std::nanf("") : std::max(1.6e6f, x0);
            t.step_x(v, Prot::w(v, 0.001f), Prot::w(v, 0.05f), p0, 3e6f, x0, 3e6f);
            if (k == 3) {
                EXPECT_EQ(t.s.rest_on[0], !nan_at_rest);
                EXPECT_TRUE(std::isfinite(t.s.ty_pf[0])) << "the tyre's filters skip it";
            }
            if (t.s.wheel_bad[0]) condemned = k;
        }
        EXPECT_EQ(t.s.rest_pa[0], 1.6e6f) << nan_at_rest;
        EXPECT_LT(condemned, 0) << nan_at_rest;
    }
}

// The observer's alarm on a single-wheel aircraft: a ground speed that runs
// ahead of what the one brake implies (frozen) has no second brake to put the
// alarm on, and its live wheel follows the aircraft: the ground speed is
// blamed, the wheel kept.
TEST(Protections, AnObserverAlarmOnASingleWheelAircraftBlamesTheGroundSpeed) {
    Prot t;
    t.in.n_wheels = 1;
    t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
    t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
    const float a = t.in.decel_per_pa * 5e6f;
    float v = 60.0f;
    int blamed_at = -1;
    abs_prot_output_t o{};
    for (int k = 0; k < 1000 && blamed_at < 0; ++k) {
        v -= a * 1e-3f;
        o = t.step(k >= 200 ? 59.4f : v, Prot::w(v, 0.1f), 0.0f);
        if (!o.ground_ok) blamed_at = k;
    }
    EXPECT_GE(blamed_at, 200);
    EXPECT_LE(blamed_at, 200 + 400);
    EXPECT_TRUE(t.s.ground_bad & ABS_PROT_GROUND_CROSS);
    EXPECT_TRUE(o.wheel_ok[0]);
    EXPECT_FALSE(t.s.wheel_bad[0]);
}

// An aircraft without wheels (n_wheels 0): no brake model and no free wheel,
// so neither the observer nor the free-wheel check judges the ground speed: a
// reading that falls faster than anything would brake it and then repeats bit
// for bit is kept (with a wheel, the observer blames the fall:
// AGroundSpeedThatSlowsFasterThanBrakesAndDragAllowIsBlamed).
TEST(Protections, WithoutWheelsNoCheckJudgesTheGroundSpeed) {
    Prot t;
    t.in.n_wheels = 0;
    t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
    t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
    float v = 60.0f;
    for (int k = 0; k < 2000; ++k) {
        if (k < 1000) v -= 5e-3f;  // 5 m/s^2, then frozen
        const abs_prot_output_t o = t.step(v, 0.0f, 0.0f);
        ASSERT_TRUE(o.ground_ok) << k;
        ASSERT_EQ(o.fault, 0u) << k;
    }
    EXPECT_FALSE(t.s.obs_on);
    EXPECT_EQ(t.s.ground_repeat, 0u);
    EXPECT_EQ(t.s.bg_cusum_mps, 0.0f);
}

// The free-wheel check reads the wheels only from a bank whose frames come:
// with bank A (the wheels') timed out and the ground speed on bank B, a
// ground speed stuck above the aircraft is not blamed by readings that are
// no longer new (with bank A: 30 repeats,
// AGroundSpeedStuckAboveTheAircraftIsCondemnedOnceTheFreeWheelsReadItsSlip).
TEST(Protections, TheFreeWheelCheckDoesNotReadWheelsWhoseBankIsLost) {
    for (const bool bank_a : {true, false}) {
        Prot t;
        t.in.rdu_ok[1] = true;
        t.in.rdu_fresh[1] = true;
        abs_prot_output_t o{};
        float v = 18.0f;
        for (int k = 0; k < 50; ++k, v -= 0.004f) o = t.step(v, Prot::w(v, 0.001f), Prot::w(v, 0.0015f), 0.0f, 0.0f);
        ASSERT_TRUE(o.ground_ok);
        const float frozen = v + 0.5f;
        int blamed = -1;
        for (int k = 0; k < 200 && blamed < 0; ++k) {
            t.in.rdu_ok[0] = bank_a;
            t.in.rdu_fresh[0] = bank_a;
            t.in.ground_speed_mps = frozen;
            t.in.wheel_speed_radps[0] = Prot::w(v, 0.001f);
            t.in.wheel_speed_radps[1] = Prot::w(v, 0.0015f);
            o = abs_prot_step(&t.s, &t.p, &t.in);
            if (!o.ground_ok) blamed = k;
        }
        if (bank_a) {
            EXPECT_NEAR(blamed, 30, 1);
        } else {
            EXPECT_LT(blamed, 0);
        }
    }
}

// A condemned wheel speed is believed again once it reads like a live wheel
// (readmit_wheel): moved 1 m/s from where it stood, then for 500 fresh,
// plausible periods, as long as the ground speed takes to fall 0.3 m/s, it
// followed the aircraft (moved a quarter of that fall) or read a lock. A
// reading that stepped to a new value and stands there is no live one. The
// 500 periods restart when the reading is flagged invalid, or a period
// brings no fresh ground speed (and the snapshots restart after it).
TEST(Protections, ACondemnedWheelSpeedIsReadmittedOnlyOnceItReadsLikeALiveWheel) {
    enum class Case { follows, follows_flagged, follows_gap, stepped_and_stands, locked };
    int follows_at = -1;
    for (const Case c : {Case::follows, Case::follows_flagged, Case::follows_gap, Case::stepped_and_stands,
                         Case::locked}) {
        Prot t;
        const float dv = 4e-3f;
        float v = 40.0f;
        for (int k = 0; k < 50; ++k, v -= dv) t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
        const float stuck = Prot::w(v, 0.1f);
        for (int k = 0; k < 200 && !t.s.wheel_bad[1]; ++k, v -= dv) t.step(v, Prot::w(v, 0.1f), stuck);
        ASSERT_TRUE(t.s.wheel_bad[1]);
        int readmitted = -1;
        float w1 = stuck;
        for (int k = 0; k < 2500 && readmitted < 0; ++k, v -= dv) {
            if (c == Case::stepped_and_stands) {
                w1 = stuck - 3.5f;  // 1.2 m/s down in one sample, then it stands
            } else if (c == Case::locked) {
                w1 = std::max(2.0f, w1 - 25.0f);  // down to a lock within the rate check
            } else {
                w1 = Prot::w(v, 0.1f);
            }
            t.in.wheel_valid[1] = !(c == Case::follows_flagged && k >= 600 && k < 700);
            if (c == Case::follows_gap && k == 600) {
                t.in.rdu_fresh[0] = false;  // a frame lost: no fresh wheel or ground speed
                t.in.ground_speed_mps = v;
                abs_prot_step(&t.s, &t.p, &t.in);
            } else {
                t.step(v, Prot::w(v, 0.1f), w1);
            }
            if (!t.s.wheel_bad[1]) readmitted = k;
        }
        switch (c) {
            case Case::follows:
                follows_at = readmitted;
                EXPECT_GE(readmitted, 500);
                EXPECT_LE(readmitted, 900);
                break;
            case Case::follows_flagged:
                EXPECT_NEAR(readmitted, 700 + 500, 5) << "500 periods again after the flag";
                break;
            case Case::follows_gap:
                EXPECT_NEAR(readmitted, 600 + 500, 5) << "500 periods again after the gap";
                break;
            case Case::stepped_and_stands:
                EXPECT_LT(readmitted, 0);
                EXPECT_TRUE(t.s.ra_moved[1]) << "it did move 1 m/s";
                break;
            case Case::locked:
                EXPECT_GE(readmitted, 500);
                EXPECT_LE(readmitted, 600);
                break;
        }
    }
    // the flag and the gap came within the follower's 500 periods
    EXPECT_GT(follows_at, 700);
    EXPECT_LT(follows_at - 500, 600);
}

// A ground-speed reading refused by the rate check near the end of the stop
// is bridged by the observer; coming back below the observer's speeds
// (lock_min_speed_mps) where the bridge is, it ends the bridge: the reading
// is not judged against a prediction that runs on under the brakes (which
// would part from a reading at rest and blame it as a step).
TEST(Protections, AReadingBackFromARefusalBelowTheObserversSpeedsEndsTheBridge) {
    Prot t;
    t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
    t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
    const float a = t.in.decel_per_pa * 10e6f;  // 5.95 m/s^2
    float v = 10.0f;
    bool spiked = false;
    bool ended = false;
    for (int k = 0; k < 2000; ++k) {
        v = std::max(3.9f, v - a * 1e-3f);  // then at rest at 3.9 m/s, the brakes held
        float read = v;
        if (!spiked && v < 4.08f) {
            read += 20.0f;  // one sample refused: bridged for recover_periods
            spiked = true;
        }
        const abs_prot_output_t o = t.step(read, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
        if (spiked && o.ground_ok && !ended) {
            ended = true;
            EXPECT_LE(v, t.p.lock_min_speed_mps) << "back below the observer's speeds";
            EXPECT_FALSE(t.s.obs_on) << "the bridge ended";
        }
    }
    EXPECT_TRUE(ended);
    EXPECT_EQ(t.s.ground_bad, 0u);
}

// The observer's bridge over a refused ground speed runs on the brakes' model,
// which needs the wheel data of at least one bank: with bank B's frames
// still coming (bank A, the wheels', lost meanwhile), the reading that comes
// back 20 m/s below the bridge is blamed as a step; with every bank lost, the
// bridge ends and nothing judges the reading it comes back at against it.
TEST(Protections, TheObserversBridgeNeedsTheFramesOfOneBank) {
    for (const bool bank_b : {true, false}) {
        Prot t;
        t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        t.in.rdu_ok[1] = bank_b;
        t.in.rdu_fresh[1] = bank_b;
        const float a = t.in.decel_per_pa * 10e6f;
        float v = 40.0f;
        bool off_in_loss = false;
        for (int k = 0; k < 700; ++k) {
            v -= a * 1e-3f;
            const float read = k >= 300 ? v - 20.48f : v;
            if (k >= 320 && k < 330) {
                t.in.rdu_ok[0] = t.in.rdu_fresh[0] = false;  // bank A's frames lost
                t.in.ground_speed_mps = read;
                abs_prot_step(&t.s, &t.p, &t.in);
                off_in_loss = off_in_loss || !t.s.obs_on;
            } else {
                t.step(read, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
            }
        }
        if (bank_b) {
            EXPECT_FALSE(off_in_loss) << "bridged on";
            EXPECT_TRUE(t.s.ground_bad & ABS_PROT_GROUND_STEP);
        } else {
            EXPECT_TRUE(off_in_loss) << "no bank: the bridge ends";
            EXPECT_EQ(t.s.ground_bad & ABS_PROT_GROUND_STEP, 0u);
        }
    }
}

// A condemned wheel's release without a known spin-up time: with
// J / (R_g m) (spin_per_radps) no number, the release is sensor_release_s
// (0.3 s), not the 2 s cap the spin-up time's bound would give; known, under
// a 0.2 MPa partner it is the 1.03 s of
// ACondemnedWheelIsReleasedAsLongAsItsSpinUpTakes. (The BCU passes
// J / (R_g m) > 0 always: bcu_params.c requires wheel_inertia > 0.)
TEST(Protections, ACondemnedWheelsReleaseWithoutAKnownSpinUpTimeIsSensorReleaseS) {
    for (const float spin : {3.0f / (0.35f * 12000.0f), std::nanf("")}) {
        Prot t;
        t.in.decel_per_pa = 2.5e-3f / (0.35f * 12000.0f);
        t.in.spin_per_radps = spin;
        float v = 40.0f;
        const float dv = 4e-3f;
        for (int k = 0; k < 50; ++k, v -= dv) t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f), 0.2e6f, 5e6f);
        const float stuck = Prot::w(v, 0.1f);
        for (int k = 0; k < 300 && !t.s.wheel_bad[1]; ++k, v -= dv) t.step(v, Prot::w(v, 0.1f), stuck, 0.2e6f, 5e6f);
        ASSERT_TRUE(t.s.wheel_bad[1]) << spin;
        const float expect_s =
            spin > 0.0f ? 1.5f * 3.0f * t.in.ground_speed_mps / (0.35f * 2.5e-3f * 0.2e6f) : 0.3f;
        EXPECT_NEAR(static_cast<float>(t.s.fault_release[1]), expect_s * 1000.0f, 2.0f) << spin;
    }
}

// Free wheels (every brake released) whose readings stand at a slip while
// the ground speed falls 0.5 m/s and more: no wheel follows the aircraft, and
// a free wheel's brake cannot let go further, so every wheel speed is
// condemned (not the ground speed), though the brakes were released when the
// snapshots were taken.
TEST(Protections, FreeWheelsWhoseReadingsStandWhileTheGroundSpeedFallsAreCondemned) {
    Prot t;
    float v = 40.0f;
    uint32_t seed = 9u;
    auto noise = [&seed]() {
        seed = seed * 1664525u + 1013904223u;
        return (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f) * 0.1f;
    };
    const float w = Prot::w(40.0f, 0.05f);
    abs_prot_output_t o{};
    int condemned = -1;
    for (int k = 0; k < 300 && condemned < 0; ++k, v -= 4e-3f) {
        o = t.step(v, w + noise(), w + noise(), 0.0f, 0.0f);
        if (t.s.wheel_bad[0] && t.s.wheel_bad[1]) condemned = k;
    }
    EXPECT_GE(condemned, 100);  // a fall of 0.5 m/s from a snapshot, and the smoothing
    EXPECT_LE(condemned, 250);
    EXPECT_EQ(t.s.ground_bad, 0u);
    EXPECT_TRUE(o.ground_ok);
}

// A brake let go since a snapshot: a rim that stood since is no evidence of a
// dead reading (a live wheel whose brake lets go spins up) until the
// snapshots have passed the let-go. Every wheel's reading frozen at no slip
// (the case of EveryWheelReadingThatStandsWhileTheAircraftSlowsIsCondemned at
// 8 m/s^2), one brake let go by 2 MPa and back on the way: condemned later.
// One wheel's reading standing under its rising brake (the case of
// OneWheelReadingThatStandsUnderARisingBrakeIsCondemned): likewise.
TEST(Protections, AStandingReadingUnderABrakeThatLetGoIsJudgedOnlyFromASnapshotAfter) {
    int at[2][2] = {{-1, -1}, {-1, -1}};  // [every wheel / one wheel][let go]
    for (const bool let_go : {false, true}) {
        {
            Prot t;
            float v = 60.0f;
            const float frozen = Prot::w(v, 0.0f);
            uint32_t seed = 7u;
            auto noise = [&seed]() {
                seed = seed * 1664525u + 1013904223u;
                return (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f) * 0.2f;
            };
            for (int k = 0; k < 1000 && at[0][let_go] < 0; ++k, v -= 8e-3f) {
                const int d = k - 80;  // 0.4 MPa a period down to 6 MPa, and back
                const float p0 = let_go && d >= 0 && d < 10 ? 8e6f - 0.4e6f * static_cast<float>(std::min(d, 10 - d)) : 8e6f;
                t.step(v, frozen + noise(), frozen + noise(), p0, 8e6f);
                if (t.s.wheel_bad[0] && t.s.wheel_bad[1]) at[0][let_go] = k;
            }
        }
        {
            Prot t;
            float v = 60.0f;
            uint32_t seed = 11u;
            auto noise = [&seed]() {
                seed = seed * 1664525u + 1013904223u;
                return (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f) * 0.2f;
            };
            for (int k = 0; k < 200; ++k, v -= 8e-3f) t.step(v, Prot::w(v, 0.1f), Prot::w(v, 0.1f));
            const float frozen = Prot::w(v, 0.1f);
            float p0 = 5e6f;
            for (int k = 0; k < 1000 && at[1][let_go] < 0; ++k, v -= 8e-3f) {
                p0 += 3e6f * 1e-3f;
                const int d = k - 60;
                const float dip = let_go && d >= 0 && d < 10 ? 0.4e6f * static_cast<float>(std::min(d, 10 - d)) : 0.0f;
                t.step(v, frozen + noise(), Prot::w(v, 0.1f), p0 - dip, 5e6f);
                if (t.s.wheel_bad[0]) at[1][let_go] = k;
                EXPECT_FALSE(t.s.wheel_bad[1]);
            }
        }
    }
    for (int c = 0; c < 2; ++c) {
        EXPECT_GE(at[c][0], 0) << c;
        EXPECT_GT(at[c][1], at[c][0]) << c << ": judged from a snapshot after the let-go";
    }
}

// A wheel condemned (here: reading too little slip for its brake, against a
// braked partner) while the ground speed held through a gap (not fresh, so
// not range-checked) is +inf: the spin-up time V J / (R K_b P_q) is no number,
// and the release is sensor_release_s (0.3 s). A held reading that is huge
// but finite gives the 2 s cap of the spin-up time on the same inputs. (With
// V = +inf every wheel reads a slip of 1, so the brake that reads too little
// slip for itself needs a deceleration per Pa well above the aircraft's.)
TEST(Protections, ACondemnedWheelsReleaseUnderAnInfiniteHeldGroundSpeedIsSensorReleaseS) {
    for (const float v : {std::numeric_limits<float>::infinity(), 1e30f}) {
        Prot t;
        t.in.decel_per_pa = 1e-4f;  // 5 MPa: 500 m/s^2, past the 183 m/s^2 a slip of 1 holds
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        t.in.ground_valid[0] = false;  // the ground speed on bank B, whose frames are late
        t.in.ground_valid[1] = true;
        t.in.rdu_ok[1] = true;
        t.in.rdu_fresh[1] = false;
        abs_prot_output_t o{};
        for (int k = 0; k < 100 && !t.s.wheel_bad[0]; ++k) o = t.step(v, 100.0f, 100.0f, 5e6f, 0.2e6f);
        ASSERT_TRUE(o.ground_ok) << v;
        ASSERT_TRUE(t.s.wheel_bad[0]) << v;
        EXPECT_FALSE(t.s.wheel_bad[1]) << v;
        EXPECT_TRUE(o.release[0]) << v;
        // condemned this period, and one period of its release already counted
        const float expect_s = std::isinf(v) ? 0.3f : 2.0f;
        EXPECT_NEAR(static_cast<float>(t.s.fault_release[0]), expect_s * 1000.0f - 1.0f, 0.5f) << v;
    }
}

namespace {

// The brakes' balance (brakes_reach_ground) on two braked wheels from 40 m/s:
// the ground speed (on bank B) falls at 1 m/s^2 while the brakes imply more;
// wheel 1 reads a live wheel at 10 % slip, wheel 0's reading stands at 36 m/s
// (frozen over a wheel that locks), with `swing` m/s of alternating noise on
// it. The observer's allowance is widened so that the balance alone judges.
struct Balance {
    Prot t;
    float v = 40.0f;
    int k = 0;
    bool bank_a = true;  // bank A (the wheels) reporting
    float swing = 0.02f;
    Balance() {
        t.p.obs_decel_abs_mps2 = 100.0f;
        t.in.decel_per_pa = 1e-6f;
        t.in.spin_per_radps = 3.0f / (0.35f * 12000.0f);
        t.in.ground_valid[0] = false;
        t.in.ground_valid[1] = true;
    }
    abs_prot_output_t period(float p0, float p1) {
        abs_prot_input_t &in = t.in;
        in.rdu_ok[0] = in.rdu_fresh[0] = bank_a;
        in.rdu_ok[1] = in.rdu_fresh[1] = true;
        in.ground_speed_mps = v;
        in.wheel_speed_radps[0] = (36.0f + ((k % 2 == 0) ? 0.5f : -0.5f) * swing) / 0.35f;
        in.wheel_speed_radps[1] = Prot::w(v, 0.1f);
        in.fb_fresh[0] = in.fb_fresh[1] = true;
        in.pressure_pa[0] = in.x2d_prev_pa[0] = p0;
        in.pressure_pa[1] = in.x2d_prev_pa[1] = p1;
        ++k;
        v -= 1e-3f;
        return abs_prot_step(&t.s, &t.p, &in);
    }
    float fall() const { return t.s.bg_v0_mps - t.s.sn_vf_mps; }
};

}  // namespace

// The balance reads only the wheels whose bank reports: with bank A timed
// out (its frames lost) while the ground speed still comes fresh on bank B,
// the balance runs but counts neither wheel of bank A, and the frozen
// reading it condemns with bank A reporting is not condemned.
TEST(Protections, TheBrakesBalanceCountsNoWheelWhoseBankTimedOut) {
    for (const bool bank_a : {true, false}) {
        Balance b;
        b.bank_a = bank_a;
        float cusum = 0.0f;
        float fall_at = -1.0f;
        for (int k = 0; k < 800; ++k) {
            b.period(2e6f, 2e6f);
            cusum = std::max(cusum, b.t.s.bg_cusum_mps);
            if (b.t.s.wheel_bad[0] && fall_at < 0.0f) {
                fall_at = b.fall();
                EXPECT_EQ(b.t.s.bg_cusum_mps, 0.0f);  // the balance's verdict condemned it
            }
        }
        EXPECT_EQ(b.t.s.wheel_bad[0], bank_a) << bank_a;
        if (bank_a) EXPECT_GE(fall_at, 0.2f);
        EXPECT_FALSE(b.t.s.wheel_bad[1]) << bank_a;
        // it ran, on a fresh ground speed: with bank A its sum reached the threshold
        EXPECT_EQ(b.t.s.bg_settle, 0u) << bank_a;
        EXPECT_TRUE(b.t.s.bg_on) << bank_a;
        EXPECT_EQ(cusum >= 0.05f, bank_a) << bank_a;
    }
}

// A rim whose smoothed value stood while its raw reading swung by more than
// 1.2 m/s (a wheel in a slip loop's limit cycle, which the smoothing hides)
// is not condemned by the balance's verdict; the same rim swinging 1.0 m/s
// is.
TEST(Protections, TheBrakesBalanceDoesNotCondemnARimWhoseRawReadingSwung) {
    for (const float swing : {1.0f, 1.4f}) {
        Balance b;
        b.swing = swing;
        bool judged = false;  // the verdict reached: the sum at its threshold, the fall past 0.2 m/s
        for (int k = 0; k < 800; ++k) {
            const bool was_bad = b.t.s.wheel_bad[0];
            b.period(2e6f, 2e6f);
            judged = judged || ((b.t.s.bg_cusum_mps >= 0.05f) && (b.fall() >= 0.2f));
            if (b.t.s.wheel_bad[0] && !was_bad) {
                judged = true;
                EXPECT_EQ(b.t.s.bg_cusum_mps, 0.0f);  // by the balance's verdict
                EXPECT_GE(b.fall(), 0.2f);
            }
        }
        EXPECT_TRUE(judged) << swing;
        EXPECT_EQ(b.t.s.wheel_bad[0], swing < 1.2f) << swing;
        EXPECT_FALSE(b.t.s.wheel_bad[1]) << swing;
    }
}

// The balance's fast verdict (its sum at three times the threshold, every
// brake driven up, the ground speed fallen 0.05 m/s but not yet 0.2) needs
// every wheel in the sum: with both wheels rolling under trusted brakes it
// condemns both readings before the fall reaches 0.2 m/s; with wheel 1's
// pressure not trusted (out of the sum) the condemnation of wheel 0 waits for
// the 0.2 m/s fall, though the sum reached three times the threshold within
// the fast verdict's band of fall.
TEST(Protections, TheBrakesBalancesFastVerdictNeedsEveryWheelInTheSum) {
    for (const bool trusted : {true, false}) {
        Balance b;
        b.t.in.pressure_trusted[1] = trusted;
        float fall_at = -1.0f;
        bool fast_band = false;  // the sum at 3 x the threshold, the fall within 0.05-0.2 m/s, nothing condemned
        for (int k = 0; k < 800 && fall_at < 0.0f; ++k) {
            const float p = 4e6f + 10e6f * 1e-3f * static_cast<float>(k);  // the slip loops drive both up
            b.period(p, p);
            if (b.t.s.wheel_bad[0]) {
                fall_at = b.fall();
                EXPECT_EQ(b.t.s.bg_cusum_mps, 0.0f);  // by the balance's verdict
            } else if (b.t.s.bg_cusum_mps >= 0.15f && b.fall() >= 0.05f && b.fall() < 0.2f) {
                fast_band = true;
            }
        }
        ASSERT_GE(fall_at, 0.0f) << trusted;
        EXPECT_NE(fast_band, trusted) << trusted;
        if (trusted) {
            EXPECT_LT(fall_at, 0.2f);
            EXPECT_TRUE(b.t.s.wheel_bad[1]);
        } else {
            EXPECT_GE(fall_at, 0.2f);
            EXPECT_FALSE(b.t.s.wheel_bad[1]);
        }
    }
}
