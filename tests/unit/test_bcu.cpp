// The BCU core: frames in, frames out, modes, supervision and guards.
#include <gtest/gtest.h>
#include <cmath>
#include <vector>
extern "C" {
#include "abs/bcu.h"
#include "abs/messages.h"
}

namespace {

struct Bench {
    abs_bcu_t bcu{};
    uint16_t ctr_rdu = 0, ctr_fb[4] = {0, 0, 0, 0}, ctr_dem = 0;
    std::vector<abs_can_frame_t> out;

    explicit Bench(abs_algorithm_t alg = ABS_ALG_NSMCR) {
        abs_bcu_params_t p;
        abs_bcu_default_params(&p, alg);
        EXPECT_TRUE(abs_bcu_init(&bcu, &p));
    }
    void feed_rdu(float v, float w0, float w1) {
        abs_rdu_sensor_t m{{w0, w1}, v, true};
        abs_can_frame_t f;
        ASSERT_EQ(abs_encode_rdu_sensor(&m, 0, ctr_rdu++, &f), ABS_MSG_OK);
        EXPECT_EQ(abs_bcu_rx_frame(&bcu, &f), ABS_MSG_OK);
    }
    void feed_fb(uint16_t i, float p) {
        // the EMAC applied this period's command (it echoes its stamp: the BCU's round trip)
        abs_emac_fb_t m{p, false, false, static_cast<uint16_t>(bcu.cnt.periods & 0xFFu)};
        abs_can_frame_t f;
        ASSERT_EQ(abs_encode_emac_fb(&m, i, ctr_fb[i]++, &f), ABS_MSG_OK);
        EXPECT_EQ(abs_bcu_rx_frame(&bcu, &f), ABS_MSG_OK);
    }
    // the demand echoes the stamp of the BCU_CMD `late` periods before the last
    // step (-1: the cockpit has heard none)
    void feed_demand(float d, int late = -1) {
        const bool valid = late >= 0;
        abs_pilot_demand_t m{d, false, valid,
                             valid ? static_cast<uint16_t>((bcu.cnt.periods + 256u - static_cast<uint32_t>(late)) & 0xFFu)
                                   : static_cast<uint16_t>(0u)};
        abs_can_frame_t f;
        ASSERT_EQ(abs_encode_pilot_demand(&m, ctr_dem++, &f), ABS_MSG_OK);
        EXPECT_EQ(abs_bcu_rx_frame(&bcu, &f), ABS_MSG_OK);
    }
    // Slip -> wheel speed at ground speed v.
    static float wheel(float v, float slip) { return v * (1.0f - slip) / 0.35f; }
    void period(float v, float slip0, float slip1, float p0, float p1, float demand = 10e6f) {
        feed_rdu(v, wheel(v, slip0), wheel(v, slip1));
        feed_fb(0, p0);
        feed_fb(1, p1);
        feed_demand(demand);
        step();
    }
    void step() {
        abs_can_frame_t buf[4];
        uint16_t n = abs_bcu_step(&bcu, 1e-3f, buf, 4);
        out.assign(buf, buf + n);
    }
    const abs_can_frame_t *find(uint32_t id) const {
        for (auto &f : out) if (f.id == id) return &f;
        return nullptr;
    }
};

}  // namespace

TEST(BcuTask, EveryAlgorithmInitialisesWithDefaults) {
    for (int a = 0; a < ABS_ALG_COUNT; ++a) {
        abs_bcu_params_t p;
        abs_bcu_default_params(&p, (abs_algorithm_t)a);
        abs_bcu_t b;
        EXPECT_TRUE(abs_bcu_init(&b, &p)) << abs_algorithm_name((abs_algorithm_t)a);
        abs_algorithm_t back;
        ASSERT_TRUE(abs_algorithm_from_name(abs_algorithm_name((abs_algorithm_t)a), &back));
        EXPECT_EQ(back, a);
    }
    abs_algorithm_t x;
    EXPECT_FALSE(abs_algorithm_from_name("nsmcx", &x));
    EXPECT_FALSE(abs_algorithm_from_name(nullptr, &x));
}

// The law table (firmware/src/bcu_law.c) is the one place an algorithm is
// decided: its name, the slip and pressure laws that run, the ETM mode and the
// default of escalate_reference. Each algorithm in slip control must move the
// state of its own laws only and report their estimates.
TEST(BcuTask, EachAlgorithmRunsTheLawsOfItsRow) {
    const char *names[ABS_ALG_COUNT] = {"pid", "qlf", "blf", "bsmc", "nsmc", "nsmcf", "nsmcr"};
    for (int a = 0; a < ABS_ALG_COUNT; ++a) {
        const abs_algorithm_t alg = (abs_algorithm_t)a;
        EXPECT_STREQ(abs_algorithm_name(alg), names[a]);
        abs_bcu_params_t p;
        abs_bcu_default_params(&p, alg);
        const bool paper = (alg == ABS_ALG_NSMC) || (alg == ABS_ALG_NSMCF) || (alg == ABS_ALG_NSMCR);
        EXPECT_EQ(p.escalate_reference, paper) << names[a];
        Bench b(alg);
        const abs_etm_mode_t etm = (alg == ABS_ALG_NSMCF) ? ABS_ETM_FIXED
                                   : (alg == ABS_ALG_NSMCR) ? ABS_ETM_RELATIVE : ABS_ETM_NONE;
        EXPECT_EQ(b.bcu.p.etm.mode, etm) << names[a];
        // past the onset ramp (0.25 s), slip above the reference on wheel 0
        for (int k = 0; k < 400; ++k) b.period(60.0f, 0.16f, 0.10f, 2.0e6f, 2.0e6f);
        const abs_bcu_channel_t &c = b.bcu.ch[0];
        ASSERT_EQ(c.sig.mode, ABS_WHEEL_ANTISKID) << names[a];
        EXPECT_EQ(c.pid.primed, alg == ABS_ALG_PID) << names[a];
        EXPECT_EQ(c.qlf.d1_hat != 0.0f, alg == ABS_ALG_QLF) << names[a];
        EXPECT_EQ(c.blf.d1_hat != 0.0f, alg != ABS_ALG_PID && alg != ABS_ALG_QLF) << names[a];
        EXPECT_EQ(c.bs.primed, alg == ABS_ALG_QLF) << names[a];
        EXPECT_EQ(c.smc.primed, alg == ABS_ALG_BSMC) << names[a];
        EXPECT_EQ(c.csmc.primed, paper) << names[a];
        EXPECT_EQ(c.sig.d1_hat, alg == ABS_ALG_QLF ? c.qlf.d1_hat : c.blf.d1_hat) << names[a];
        EXPECT_EQ(c.sig.d2_hat, alg == ABS_ALG_QLF ? c.bs.d2_hat : paper ? c.csmc.d2_hat : 0.0f) << names[a];
    }
    EXPECT_STREQ(abs_algorithm_name(ABS_ALG_COUNT), "unknown");
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_COUNT);
    EXPECT_FALSE(p.escalate_reference);
}

TEST(BcuTask, FirstPeriodSendsCommandAndStatusWithEcho) {
    Bench b;
    b.period(60.0f, 0.02f, 0.02f, 0.0f, 0.0f);
    const abs_can_frame_t *cmd = b.find(ABS_ID_BCU_CMD_A);
    ASSERT_NE(cmd, nullptr);
    abs_bcu_cmd_t c;
    uint16_t ctr;
    ASSERT_EQ(abs_decode_bcu_cmd(cmd, 0, &c, &ctr), ABS_MSG_OK);
    EXPECT_EQ(c.echo, 0u);  // answers the RDU frame with counter 0
    EXPECT_GT(c.motor_speed_radps[0], 0.0f);  // brakes being applied
    const abs_can_frame_t *st = b.find(ABS_ID_BCU_STATUS);
    ASSERT_NE(st, nullptr);
    abs_bcu_status_t s;
    ASSERT_EQ(abs_decode_bcu_status(st, &s, &ctr), ABS_MSG_OK);
    EXPECT_TRUE(s.status_word & ABS_STATUS_CONFIG_OK);
    EXPECT_TRUE(s.status_word & ABS_STATUS_ANTISKID);
    EXPECT_EQ(s.wheel_modes & 3u, (uint16_t)ABS_WHEEL_ANTISKID);
}

TEST(BcuTask, RefusedConfigurationBrakesOnTheBuiltInSet) {
    // A refused set (issue 12, finding 7): the built-in set (NSMCR, declared
    // dry, the F28335 image's default) takes over, so the pilot still brakes
    // with anti-skid; CONFIG stands and CONFIG_OK is clear.
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_PID);
    p.lambda_p = p.lambda_d;  // no barrier
    p.lambda_d = 0.2f;
    p.n_wheels = 2;
    Bench b;
    EXPECT_FALSE(abs_bcu_init(&b.bcu, &p));
    EXPECT_EQ(b.bcu.p.algorithm, ABS_ALG_NSMCR);
    EXPECT_FLOAT_EQ(b.bcu.p.lambda_d, 0.12f);
    for (int k = 0; k < 20; ++k) b.period(60.0f, 0.02f, 0.02f, 2e6f, 2e6f);
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    EXPECT_GT(b.bcu.ch[0].sig.u_radps, 0.0f);  // slip below the reference: more pressure
    EXPECT_GT(b.bcu.ch[0].sig.x2d_pa, 2e6f);
    EXPECT_TRUE(b.bcu.fault_word & ABS_FAULT_CONFIG);
    EXPECT_FALSE(b.bcu.status_word & ABS_STATUS_CONFIG_OK);
    // the pedal still rules: released, the screw is driven back
    for (int k = 0; k < 5; ++k) b.period(60.0f, 0.02f, 0.02f, 2e6f, 2e6f, 0.0f);
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_OFF);
    EXPECT_LT(b.bcu.ch[0].sig.u_radps, 0.0f);
}

TEST(BcuTask, RefusedConfigurationKeepsAValidWheelCount) {
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_NSMCR);
    p.lambda_p = p.lambda_d;
    p.n_wheels = 4;
    abs_bcu_t b;
    EXPECT_FALSE(abs_bcu_init(&b, &p));
    EXPECT_EQ(b.p.n_wheels, 4u);
    p.n_wheels = 7;  // out of range: the built-in two
    EXPECT_FALSE(abs_bcu_init(&b, &p));
    EXPECT_EQ(b.p.n_wheels, 2u);
}

TEST(BcuTask, NoDemandMeansOffAndRelease) {
    Bench b;
    for (int k = 0; k < 5; ++k) b.period(60.0f, 0.0f, 0.0f, 3e6f, 3e6f, 0.0f);
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_OFF);
    EXPECT_LT(b.bcu.ch[0].sig.u_radps, 0.0f);  // screw driven back
    EXPECT_FLOAT_EQ(b.bcu.ch[0].sig.x2d_pa, 0.0f);
}

TEST(BcuTask, DesiredPressureNeverExceedsDemand) {
    Bench b;
    for (int k = 0; k < 400; ++k) {
        b.period(60.0f, 0.0f, 0.0f, 1e6f, 1e6f, 2.0e6f);  // wheel free rolling: the law asks for more
        EXPECT_LE(b.bcu.ch[0].sig.x2d_pa, 2.0e6f);
    }
    EXPECT_FLOAT_EQ(b.bcu.ch[0].sig.x2d_pa, 2.0e6f);
}

TEST(BcuTask, LowSpeedHandsOverToPressureControl) {
    Bench b;
    // this test jumps V and P in one period: no rate plausibility here
    b.bcu.p.prot.ground_accel_max_mps2 = 1e9f;
    b.bcu.p.prot.pressure_rate_max_pa_s = 1e12f;
    b.bcu.p.prot.wheel_accel_max_radps2 = 1e9f;
    b.period(40.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    float x2d = b.bcu.ch[0].sig.x2d_pa;
    b.period(3.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_LOWSPEED);
    // moves toward the demand at the hand-over rate, not in one jump
    EXPECT_LE(std::fabs(b.bcu.ch[0].sig.x2d_pa - x2d), 2.0e7f * 1e-3f + 1.0f);
    for (int k = 0; k < 1000; ++k) b.period(3.0f, 0.1f, 0.1f, 9e6f, 9e6f);
    EXPECT_FLOAT_EQ(b.bcu.ch[0].sig.x2d_pa, 10e6f);
    // hysteresis: back to anti-skid only above handover + hysteresis
    b.period(4.5f, 0.1f, 0.1f, 9e6f, 9e6f);
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_LOWSPEED);
    b.period(5.5f, 0.1f, 0.1f, 9e6f, 9e6f);
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
}

TEST(BcuTask, StaleWheelSpeedsDegradeAndFlag) {
    Bench b;
    for (int k = 0; k < 10; ++k) b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    EXPECT_FALSE(b.bcu.fault_word & ABS_FAULT_RDU_TIMEOUT);
    int flagged_at = -1;
    for (int k = 0; k < 20; ++k) {
        b.feed_fb(0, 5e6f);
        b.feed_fb(1, 5e6f);
        b.feed_demand(10e6f);
        b.step();
        if (flagged_at < 0 && (b.bcu.fault_word & ABS_FAULT_RDU_TIMEOUT)) flagged_at = k;
    }
    ASSERT_GE(flagged_at, 0);
    EXPECT_LE(flagged_at, (int)b.bcu.p.sensor_timeout_periods);
    // the last slip-controlled pressure held on the way to MANUAL, a lower
    // pedal followed at once
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_DEGRADED);
    EXPECT_TRUE(b.bcu.ch[0].holding);
    const float held = b.bcu.ch[0].sig.x2d_pa;
    b.feed_fb(0, 5e6f);
    b.feed_fb(1, 5e6f);
    b.feed_demand(10e6f);
    b.step();
    EXPECT_FLOAT_EQ(b.bcu.ch[0].sig.x2d_pa, held);
    b.feed_fb(0, 5e6f);
    b.feed_fb(1, 5e6f);
    b.feed_demand(0.5f * held);
    b.step();
    EXPECT_NEAR(b.bcu.ch[0].sig.x2d_pa, 0.5f * held, 200.0f);  // the demand frame's 200 Pa step
    // then MANUAL: the EMACs follow the pedal (BCU_STATUS follow_pedal)
    for (int k = 0; k < 300; ++k) {
        b.feed_fb(0, 5e6f);
        b.feed_fb(1, 5e6f);
        b.feed_demand(8e6f);
        b.step();
    }
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_MANUAL);
    EXPECT_TRUE(b.bcu.ch[0].follow_pedal);
    EXPECT_TRUE(b.bcu.status_word & ABS_STATUS_MANUAL);
    EXPECT_TRUE(b.bcu.status_word & ABS_STATUS_CAUTION);
    EXPECT_FLOAT_EQ(b.bcu.ch[0].sig.x2d_pa, 8e6f);
}

TEST(BcuTask, LostPressureFeedbackKeepsReleaseAuthority) {
    // feedback lost while braking, then the pedal released (issue 12, finding 1):
    // the screw must be driven back on the pressure estimate, not held
    Bench b;
    for (int k = 0; k < 50; ++k) b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    for (int k = 0; k < 30; ++k) {  // no EMAC_FB frames from here on
        b.feed_rdu(60.0f, Bench::wheel(60.0f, 0.1f), Bench::wheel(60.0f, 0.1f));
        b.feed_demand(10e6f);
        b.step();
    }
    EXPECT_TRUE(b.bcu.fault_word & ABS_FAULT_FB_TIMEOUT);
    float est_braking = b.bcu.ch[0].p_est_pa;
    EXPECT_GT(est_braking, 1e6f);  // still braking on the estimate
    int releasing = 0;
    float est = est_braking;
    for (int k = 0; k < 2000 && est > 0.1e6f; ++k) {
        b.feed_rdu(60.0f, Bench::wheel(60.0f, 0.0f), Bench::wheel(60.0f, 0.0f));
        b.feed_demand(0.0f);  // pedal released
        b.step();
        if (k == 0) est_braking = b.bcu.ch[0].p_est_pa;  // where the release starts from
        if (b.bcu.ch[0].sig.u_sent_radps < 0.0f) ++releasing;
        // the estimate only falls once the EMAC holds the release command
        // (the period of the release still integrates the apply command)
        if (k >= 1) EXPECT_LE(b.bcu.ch[0].p_est_pa, est + 1.0f) << k;
        est = b.bcu.ch[0].p_est_pa;
    }
    EXPECT_GT(releasing, 0);
    EXPECT_LT(est, 0.5e6f);  // released on the estimate: below 0.5 MPa
    // the release falls on a 10 ms time constant: below 0.1 MPa after about
    // 10 ms * ln(P0 / 0.1 MPa) (plus the periods at full speed and of ETM lag)
    EXPECT_LE(releasing * 1e-3f, 0.010f * std::log(est_braking / 0.1e6f) + 0.02f) << releasing;
    EXPECT_LT(releasing * 1e-3f, 0.25f);  // P2's bound
}

// The demand's age by the BCU_CMD stamp it echoes: a heartbeat and a period
// old is healthy; a stream of frames that all carry an older stamp is late:
// flagged (DEMAND_LATE, DEMAND_TIMEOUT in the fault word, the caution after
// its 10 periods), and still used; anti-skid goes on.
TEST(BcuTask, ADemandLateByItsEchoedStampIsFlaggedAndStillUsed) {
    for (int late : {-1, 0, 21, 40, 41, 90}) {
        Bench b;
        uint16_t status = 0, fault = 0;
        for (int k = 0; k < 300; ++k) {
            b.feed_rdu(50.0f, Bench::wheel(50.0f, 0.05f), Bench::wheel(50.0f, 0.05f));
            b.feed_fb(0, 2e6f);
            b.feed_fb(1, 2e6f);
            if (k % 10 == 0) b.feed_demand(k < 100 ? 3e6f : 6e6f, late);
            b.step();
            status = b.bcu.status_word;
            fault = b.bcu.fault_word;
        }
        const bool expect_late = late > 40;
        EXPECT_EQ((status & ABS_STATUS_DEMAND_LATE) != 0u, expect_late) << late;
        EXPECT_EQ((fault & ABS_FAULT_DEMAND_TIMEOUT) != 0u, expect_late) << late;
        // among the caution's conditions (the bench's fixed pressures light it for the actuator too)
        EXPECT_EQ((b.bcu.caution_word & ABS_FAULT_DEMAND_TIMEOUT) != 0u, expect_late) << late;
        if (expect_late) EXPECT_TRUE(abs_bcu_fault_output(&b.bcu)) << late;
        EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID) << late;  // anti-skid goes on
        EXPECT_FLOAT_EQ(b.bcu.in.demand_pa, 6e6f) << late;           // with the demand as it came
    }
    // a heartbeat the 8-bit stamp cannot judge (80 periods and the margin
    // reach past its span): the check is off, never a false late
    Bench slow;
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_NSMCR);
    p.etm.heartbeat_periods = 80u;
    ASSERT_TRUE(abs_bcu_init(&slow.bcu, &p));
    for (int k = 0; k < 200; ++k) {
        slow.feed_rdu(50.0f, Bench::wheel(50.0f, 0.05f), Bench::wheel(50.0f, 0.05f));
        if (k % 10 == 0) slow.feed_demand(3e6f, 120);  // past 80 + 20: late, were the check on
        slow.step();
        EXPECT_EQ(slow.bcu.status_word & ABS_STATUS_DEMAND_LATE, 0u) << k;
    }
}

TEST(BcuTask, OldFrameBeyondTheCounterWindowIsRejected) {
    Bench b;
    b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    abs_rdu_sensor_t m{{100.0f, 100.0f}, 20.0f, true};
    abs_can_frame_t f;
    // an advance of 8: not "frames lost" but an old or foreign frame
    ASSERT_EQ(abs_encode_rdu_sensor(&m, 0, (uint16_t)(b.ctr_rdu + 7u), &f), ABS_MSG_OK);
    EXPECT_EQ(abs_bcu_rx_frame(&b.bcu, &f), ABS_MSG_ERR_COUNTER);
    EXPECT_FLOAT_EQ(b.bcu.in.ground_speed_mps, 60.0f);  // not used
    // re-synchronised on it: the next frame in sequence is accepted
    m.ground_speed_mps = 59.0f;
    ASSERT_EQ(abs_encode_rdu_sensor(&m, 0, (uint16_t)(b.ctr_rdu + 8u), &f), ABS_MSG_OK);
    EXPECT_EQ(abs_bcu_rx_frame(&b.bcu, &f), ABS_MSG_OK);
    EXPECT_FLOAT_EQ(b.bcu.in.ground_speed_mps, 59.0f);
}

TEST(BcuTask, ShortGapHoldsThePressureWithoutDegrading) {
    // P8: RDU frames missing for 10 periods: no DEGRADED, no release, the
    // pressure held (u = 0), the gap reported; 25 periods: timed out, DEGRADED
    Bench b;
    for (int k = 0; k < 100; ++k) b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    ASSERT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    bool gap_seen = false;
    for (int k = 0; k < 10; ++k) {
        b.feed_fb(0, 5e6f);
        b.feed_fb(1, 5e6f);
        b.feed_demand(10e6f);
        b.step();
        EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID) << k;
        EXPECT_FALSE(b.bcu.fault_word & ABS_FAULT_RDU_TIMEOUT) << k;
        if (k >= 2) EXPECT_EQ(b.bcu.ch[0].sig.u_radps, 0.0f) << k;
        gap_seen = gap_seen || (b.bcu.fault_word & ABS_FAULT_INPUT_GAP);
    }
    EXPECT_TRUE(gap_seen);
    for (int k = 0; k < 15; ++k) {
        b.feed_fb(0, 5e6f);
        b.feed_fb(1, 5e6f);
        b.feed_demand(10e6f);
        b.step();
    }
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_DEGRADED);
    EXPECT_TRUE(b.bcu.fault_word & ABS_FAULT_RDU_TIMEOUT);
}

TEST(BcuTask, CorruptAndStaleFramesAreRejectedAndCounted) {
    Bench b;
    b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    abs_rdu_sensor_t m{{100.0f, 100.0f}, 60.0f, true};
    abs_can_frame_t f;
    ASSERT_EQ(abs_encode_rdu_sensor(&m, 0, b.ctr_rdu++, &f), ABS_MSG_OK);
    abs_can_frame_t bad = f;
    bad.data[3] ^= 0x10u;
    EXPECT_EQ(abs_bcu_rx_frame(&b.bcu, &bad), ABS_MSG_ERR_CRC);
    bad = f;
    bad.dlc = 7;
    EXPECT_EQ(abs_bcu_rx_frame(&b.bcu, &bad), ABS_MSG_ERR_DLC);
    EXPECT_EQ(abs_bcu_rx_frame(&b.bcu, &f), ABS_MSG_OK);
    EXPECT_EQ(abs_bcu_rx_frame(&b.bcu, &f), ABS_MSG_ERR_REPEAT);  // same counter again: stale
    EXPECT_EQ(b.bcu.cnt.rejected_crc, 1u);
    EXPECT_EQ(b.bcu.cnt.rejected_dlc, 1u);
    EXPECT_EQ(b.bcu.cnt.counter_repeat, 1u);
    abs_can_frame_t other{0x7FF, 8, {0}};
    EXPECT_EQ(abs_bcu_rx_frame(&b.bcu, &other), ABS_MSG_ERR_ID);
    // the next status frame reports the latched faults and the error count
    abs_bcu_status_t s{};
    for (int k = 0; k < 10; ++k) {
        b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
        if (const abs_can_frame_t *st = b.find(ABS_ID_BCU_STATUS)) {
            uint16_t c;
            ASSERT_EQ(abs_decode_bcu_status(st, &s, &c), ABS_MSG_OK);
            break;
        }
    }
    EXPECT_TRUE(s.fault_word & ABS_FAULT_BAD_FRAME);
    EXPECT_TRUE(s.fault_word & ABS_FAULT_COUNTER);
    EXPECT_GE(s.bus_errors, 3u);
}

TEST(BcuTask, CounterJumpKeepsFreshDataButLatchesFault) {
    Bench b;
    b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    b.ctr_rdu += 3;  // three frames lost
    b.period(50.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    EXPECT_FLOAT_EQ(b.bcu.in.ground_speed_mps, 50.0f);
    EXPECT_EQ(b.bcu.cnt.counter_jump, 1u);
}

TEST(BcuTask, NoNanOrInfAtTheGuards) {
    // standstill, near-zero speed, reversed wheels, slip far beyond the barrier
    for (int a = 0; a < ABS_ALG_COUNT; ++a) {
        Bench b((abs_algorithm_t)a);
        const float speeds[] = {0.0f, 0.01f, 0.5f, 1.0f, 5.9f, 30.0f, 80.0f};
        const float slips[] = {-1.0f, 0.0f, 0.069f, 0.07f, 0.17f, 0.5f, 1.0f};
        for (float v : speeds)
            for (float s : slips) {
                b.feed_rdu(v, std::fmax(0.0f, Bench::wheel(v, s)), 0.0f);
                b.feed_fb(0, 12.0e6f);
                b.feed_fb(1, 0.0f);
                b.feed_demand(10e6f);
                b.step();
                for (int w = 0; w < 2; ++w) {
                    const abs_bcu_channel_signals_t &g = b.bcu.ch[w].sig;
                    ASSERT_TRUE(std::isfinite(g.u_radps) && std::isfinite(g.x2d_pa) &&
                                std::isfinite(g.d1_hat) && std::isfinite(g.d2_hat) && std::isfinite(g.z))
                        << abs_algorithm_name((abs_algorithm_t)a) << " v=" << v << " slip=" << s;
                    ASSERT_LE(std::fabs(g.u_radps), 1000.0f);
                }
                // the latch is cleared by every status frame: read both
                EXPECT_FALSE(b.bcu.fault_latched & ABS_FAULT_NONFINITE);
                for (auto &f : b.out) {
                    uint16_t ctr;
                    if (f.id == ABS_ID_BCU_STATUS) {
                        abs_bcu_status_t st;
                        ASSERT_EQ(abs_decode_bcu_status(&f, &st, &ctr), ABS_MSG_OK);
                        EXPECT_FALSE(st.fault_word & ABS_FAULT_NONFINITE)
                            << abs_algorithm_name((abs_algorithm_t)a) << " v=" << v << " slip=" << s;
                        continue;
                    }
                    if (f.id != ABS_ID_BCU_CMD_A) continue;
                    abs_bcu_cmd_t c;
                    ASSERT_EQ(abs_decode_bcu_cmd(&f, 0, &c, &ctr), ABS_MSG_OK);
                }
            }
    }
}

TEST(BcuTask, RelativeEtmSendsLessThanEveryPeriodAndHonoursHeartbeat) {
    Bench r(ABS_ALG_NSMCR), t(ABS_ALG_NSMC);
    int sent_r = 0, sent_t = 0, gap = 0, worst_gap = 0;
    for (int k = 0; k < 2000; ++k) {
        r.period(60.0f, 0.12f, 0.12f, 6e6f, 6e6f);
        t.period(60.0f, 0.12f, 0.12f, 6e6f, 6e6f);
        bool sr = r.find(ABS_ID_BCU_CMD_A) != nullptr;
        sent_r += sr;
        sent_t += t.find(ABS_ID_BCU_CMD_A) != nullptr;
        gap = sr ? 0 : gap + 1;
        worst_gap = std::max(worst_gap, gap);
    }
    EXPECT_EQ(sent_t, 2000);
    // at a steady operating point the relative ETM sends little more than its
    // heartbeat (one frame every heartbeat_periods)
    EXPECT_LE(sent_r, 2 * 2000 / (int)r.bcu.p.etm.heartbeat_periods + 10) << sent_r;
    EXPECT_GE(sent_r, 2000 / (int)r.bcu.p.etm.heartbeat_periods) << sent_r;
    EXPECT_LT(worst_gap, (int)r.bcu.p.etm.heartbeat_periods);
    EXPECT_EQ(r.bcu.cnt.cmd_frames_sent, (uint32_t)sent_r);
}

TEST(BcuTask, FourWheelsUseBothCommandBanks) {
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_NSMC);
    p.n_wheels = 4;
    abs_bcu_t b;
    ASSERT_TRUE(abs_bcu_init(&b, &p));
    abs_can_frame_t buf[4];
    uint16_t n = abs_bcu_step(&b, 1e-3f, buf, 4);
    bool a = false, bb = false;
    for (uint16_t k = 0; k < n; ++k) { a |= buf[k].id == ABS_ID_BCU_CMD_A; bb |= buf[k].id == ABS_ID_BCU_CMD_B; }
    EXPECT_TRUE(a && bb);
    // a too-small output buffer never overflows
    EXPECT_LE(abs_bcu_step(&b, 1e-3f, buf, 1), 1u);
}
