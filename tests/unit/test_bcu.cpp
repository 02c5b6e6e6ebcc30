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
        feed_rdu_frame(0, m);
    }
    // an RDU frame of either bank (B: wheels 2 and 3), with its flags
    uint16_t ctr_rdu_b = 0;
    void feed_rdu_frame(uint16_t bank, const abs_rdu_sensor_t &m) {
        abs_can_frame_t f;
        ASSERT_EQ(abs_encode_rdu_sensor(&m, bank, bank == 0 ? ctr_rdu++ : ctr_rdu_b++, &f), ABS_MSG_OK);
        EXPECT_EQ(abs_bcu_rx_frame(&bcu, &f), ABS_MSG_OK);
    }
    // a parameter set of its own (the defaults of alg, changed by edit)
    template <typename Edit>
    void reinit(abs_algorithm_t alg, Edit edit) {
        abs_bcu_params_t p;
        abs_bcu_default_params(&p, alg);
        edit(p);
        ASSERT_TRUE(abs_bcu_init(&bcu, &p));
    }
    bool fb_saturated = false;  // the EMACs report their motors held short
    void feed_fb(uint16_t i, float p) {
        // the EMAC applied this period's command (it echoes its stamp: the BCU's round trip)
        abs_emac_fb_t m{p, false, fb_saturated, static_cast<uint16_t>(bcu.cnt.periods & 0xFFu)};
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

// An overrun the HAL counted (hal_time_take_overruns) is shown once, in the
// next status frame, by ABS_STATUS_OVERRUN and counted; nothing else changes
// (no fault bit, no caution, the laws as they were).
TEST(BcuTask, AnOverrunIsShownInTheNextStatusFrameOnly) {
    Bench b, ref;
    auto status_of = [](const Bench &x, bool *seen) {
        const abs_can_frame_t *f = x.find(ABS_ID_BCU_STATUS);
        *seen = f != nullptr;
        abs_bcu_status_t st{};
        uint16_t ctr = 0;
        if (f) EXPECT_EQ(abs_decode_bcu_status(f, &st, &ctr), ABS_MSG_OK);
        return st;
    };
    int shown = 0, frames = 0;
    for (int k = 0; k < 60; ++k) {
        for (Bench *x : {&b, &ref}) x->period(50.0f, 0.05f, 0.05f, 2e6f, 2e6f, 3e6f);
        if (k == 5 || k == 31) abs_bcu_report_overruns(&b.bcu, k == 5 ? 2u : 1u);
        if (k == 40) abs_bcu_report_overruns(&b.bcu, 0u);  // nothing to report
        bool seen = false, seen_ref = false;
        const abs_bcu_status_t st = status_of(b, &seen), sr = status_of(ref, &seen_ref);
        ASSERT_EQ(seen, seen_ref) << k;
        if (!seen) continue;
        ++frames;
        const bool over = (st.status_word & ABS_STATUS_OVERRUN) != 0u;
        // reported after period 5 and 31: the frames of periods 10 and 40
        EXPECT_EQ(over, k == 10 || k == 40) << k;
        shown += over ? 1 : 0;
        EXPECT_EQ(st.status_word & ~ABS_STATUS_OVERRUN, sr.status_word) << k;
        EXPECT_EQ(st.fault_word, sr.fault_word) << k;
        EXPECT_EQ(sr.status_word & ABS_STATUS_OVERRUN, 0u) << k;
    }
    EXPECT_EQ(frames, 6);
    EXPECT_EQ(shown, 2);
    EXPECT_EQ(b.bcu.cnt.overruns, 3u);
    EXPECT_EQ(b.bcu.status_word & ABS_STATUS_OVERRUN, 0u);  // the period's own word never has it
    EXPECT_EQ(abs_bcu_fault_output(&b.bcu), abs_bcu_fault_output(&ref.bcu));
    EXPECT_EQ(b.bcu.ch[0].sig.u_sent_radps, ref.bcu.ch[0].sig.u_sent_radps);
    // the count saturates; a restart clears it
    b.bcu.cnt.overruns = 0xFFFFFFF0u;
    abs_bcu_report_overruns(&b.bcu, 0xFFFFu);
    EXPECT_EQ(b.bcu.cnt.overruns, 0xFFFFFFFFu);
    abs_bcu_reset(&b.bcu);
    EXPECT_EQ(b.bcu.cnt.overruns, 0u);
    EXPECT_FALSE(b.bcu.overrun_unsent);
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

// ---------------------------------------------------------------------------
// Frame intake (bcu_rx.c), decision by decision (MC/DC, docs/verification.md)

TEST(Rx, AnRduBankBFrameIsAcceptedByAFourWheelUnit) {
    Bench b;
    b.reinit(ABS_ALG_NSMCR, [](abs_bcu_params_t &p) { p.n_wheels = 4; });
    abs_rdu_sensor_t m{{100.0f, 90.0f}, 50.0f, true};
    b.feed_rdu_frame(1, m);
    EXPECT_FLOAT_EQ(b.bcu.in.wheel_speed_radps[2], 100.0f);
    EXPECT_FLOAT_EQ(b.bcu.in.wheel_speed_radps[3], 90.0f);
    EXPECT_FLOAT_EQ(b.bcu.in.wheel_speed_radps[0], 0.0f);  // bank A's wheels untouched
    EXPECT_TRUE(b.bcu.in.seen_rdu[1]);
    EXPECT_FALSE(b.bcu.in.seen_rdu[0]);
    EXPECT_EQ(b.bcu.cnt.frames_ok, 1u);
}

TEST(Rx, AnIdBelowTheFeedbackRangeIsRejected) {
    Bench b;
    // between the BCU's own command ids and the RDU's, and just below EMAC_FB_0
    for (uint32_t id : {0x000u, ABS_ID_BCU_CMD_A, 0x102u, ABS_ID_EMAC_FB_BASE - 1u}) {
        abs_can_frame_t f{id, 8, {0}};
        EXPECT_EQ(abs_bcu_rx_frame(&b.bcu, &f), ABS_MSG_ERR_ID) << id;
    }
    EXPECT_EQ(b.bcu.cnt.rejected_id, 4u);
    EXPECT_EQ(b.bcu.cnt.frames_ok, 0u);
    EXPECT_FALSE(b.bcu.in.seen_fb[0]);
}

// With a feedback time-out beyond the age's reach (0xFFFF periods), a wheel
// whose EMAC was never heard is neither timed out nor a short gap, and with
// no condition standing the unit, not armed (that EMAC unseen, no braking),
// shows no caution; the same wheel heard once and then silent is a gap.
TEST(Rx, AWheelNeverHeardIsNoGapWhenItsTimeOutIsBeyondReach) {
    Bench b;
    b.reinit(ABS_ALG_NSMCR, [](abs_bcu_params_t &p) { p.fb_timeout_periods = 0xFFFFu; });
    for (int k = 0; k < 30; ++k) {
        b.feed_rdu(60.0f, Bench::wheel(60.0f, 0.0f), Bench::wheel(60.0f, 0.0f));
        b.feed_fb(0, 0.0f);  // EMAC 1 is never heard
        b.feed_demand(0.0f);
        b.step();
        EXPECT_EQ(b.bcu.fault_word & (ABS_FAULT_FB_TIMEOUT | ABS_FAULT_INPUT_GAP), 0u) << k;
    }
    EXPECT_FALSE(b.bcu.in.seen_fb[1]);
    EXPECT_EQ(b.bcu.fault_word & ABS_FAULT_CAUTION_MASK, 0u);
    EXPECT_EQ(b.bcu.status_word & ABS_STATUS_CAUTION, 0u);
    EXPECT_FALSE(abs_bcu_fault_output(&b.bcu));
    // heard once, then silent past gap_hold_periods: a gap
    b.feed_fb(1, 0.0f);
    bool gap = false;
    for (int k = 0; k < 5; ++k) {
        b.feed_rdu(60.0f, Bench::wheel(60.0f, 0.0f), Bench::wheel(60.0f, 0.0f));
        b.feed_fb(0, 0.0f);
        b.feed_demand(0.0f);
        b.step();
        gap = gap || (b.bcu.fault_word & ABS_FAULT_INPUT_GAP) != 0u;
    }
    EXPECT_TRUE(gap);
}

// ---------------------------------------------------------------------------
// The channels (bcu_channel.c)

// Pair control needs a partner: on a one-wheel unit a wheel whose speed is
// lost goes the way to MANUAL (the last pressure held first), where on a
// two-wheel unit with its partner in slip control it brakes DEGRADED as the
// partner does, without the hold.
TEST(Channels, AWheelWithoutAPartnerIsNotPairControlled) {
    for (uint16_t n : {1, 2}) {
        Bench b;
        b.reinit(ABS_ALG_NSMCR, [n](abs_bcu_params_t &p) { p.n_wheels = n; });
        for (int k = 0; k < 100; ++k) b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
        ASSERT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID) << n;
        abs_rdu_sensor_t m{{Bench::wheel(60.0f, 0.1f), Bench::wheel(60.0f, 0.1f)}, 60.0f, true, {true, false}, false};
        for (int k = 0; k < 5; ++k) {
            b.feed_rdu_frame(0, m);  // wheel 0's speed flagged invalid
            b.feed_fb(0, 5e6f);
            b.feed_fb(1, 5e6f);
            b.feed_demand(10e6f);
            b.step();
        }
        EXPECT_TRUE(b.bcu.fault_word & ABS_FAULT_WHEEL_SENSOR) << n;
        EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_DEGRADED) << n;
        EXPECT_EQ(b.bcu.ch[0].holding, n == 1) << n;  // on the way to MANUAL, or pair control
        for (int k = 0; k < 400; ++k) {
            b.feed_rdu_frame(0, m);
            b.feed_fb(0, 5e6f);
            b.feed_fb(1, 5e6f);
            b.feed_demand(10e6f);
            b.step();
        }
        EXPECT_EQ(b.bcu.ch[0].sig.mode, n == 1 ? ABS_WHEEL_MANUAL : ABS_WHEEL_DEGRADED) << n;
        EXPECT_EQ(b.bcu.ch[0].follow_pedal, n == 1) << n;
    }
}

// Without an onset ramp (onset_time_s 0) slip control starts on its
// reference; with one, from the measured slip.
TEST(Channels, WithoutAnOnsetRampTheReferenceStartsAtItsTarget) {
    for (float onset : {0.0f, 0.25f}) {
        Bench b;
        b.reinit(ABS_ALG_NSMCR, [onset](abs_bcu_params_t &p) { p.onset_time_s = onset; });
        b.period(60.0f, 0.02f, 0.02f, 2e6f, 2e6f);
        ASSERT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
        if (onset > 0.0f) {
            EXPECT_NEAR(b.bcu.ch[0].sig.lambda_ref, 0.02f, 1e-4f);
        } else {
            EXPECT_FLOAT_EQ(b.bcu.ch[0].sig.lambda_ref, b.bcu.p.lambda_d);
        }
    }
}

// The QLF slip loop's pedal anti-windup, as the BLF's: while a partial pedal
// (below p_max) clamps x_2d its disturbance estimate stands; at p_max, or
// unclamped, it adapts.
TEST(Channels, TheQlfSlipLoopDoesNotAdaptWhileAPartialPedalClampsIt) {
    for (float demand : {2.0e6f, 10.0e6f}) {
        Bench b(ABS_ALG_QLF);
        ASSERT_FLOAT_EQ(b.bcu.p.p_max_pa, 10.0e6f);
        // a free-rolling wheel: the law asks for more than the pedal gives
        // (x_2d at the pedal from about 200 periods on; d1_hat at its bound after 380 at p_max)
        for (int k = 0; k < 250; ++k) b.period(60.0f, 0.0f, 0.0f, 1e6f, 1e6f, demand);
        const float before = b.bcu.ch[0].qlf.d1_hat;
        ASSERT_GT(before, b.bcu.p.qlf.d1_min);
        for (int k = 0; k < 50; ++k) {
            b.period(60.0f, 0.0f, 0.0f, 1e6f, 1e6f, demand);
            EXPECT_FLOAT_EQ(b.bcu.ch[0].sig.x2d_pa, demand) << demand;
        }
        if (demand < b.bcu.p.p_max_pa) {
            EXPECT_EQ(b.bcu.ch[0].qlf.d1_hat, before);
        } else {
            EXPECT_NE(b.bcu.ch[0].qlf.d1_hat, before);
        }
    }
}

// OFF's release: an EMAC never heard has no pressure the estimate could run
// ahead of (it starts at 0): no full-speed retract; one heard and then lost
// is driven back at full speed.
TEST(Channels, ABrakeNeverHeardIsNotRetractedAtFullSpeed) {
    Bench b;
    for (int k = 0; k < 5; ++k) {
        b.feed_rdu(60.0f, Bench::wheel(60.0f, 0.0f), Bench::wheel(60.0f, 0.0f));
        b.feed_demand(0.0f);
        b.step();
        ASSERT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_OFF);
        EXPECT_EQ(b.bcu.ch[0].sig.u_radps, 0.0f) << k;
    }
    for (int k = 0; k < 10; ++k) b.period(60.0f, 0.0f, 0.0f, 3e6f, 3e6f, 0.0f);
    for (int k = 0; k < 30; ++k) {  // the EMAC falls silent
        b.feed_rdu(60.0f, Bench::wheel(60.0f, 0.0f), Bench::wheel(60.0f, 0.0f));
        b.feed_demand(0.0f);
        b.step();
    }
    ASSERT_TRUE(b.bcu.fault_word & ABS_FAULT_FB_TIMEOUT);
    EXPECT_FLOAT_EQ(b.bcu.ch[0].sig.u_radps, -b.bcu.p.u_max_radps);
}

// Before touchdown (weight off the wheels, not spun up) with the pedal not
// known (no demand frames) a channel is MANUAL but inhibited: not handed to
// the pedal (BCU_STATUS FollowPedal clear), its screw driven back at full
// speed; once the wheels have spun up on the ground the EMACs follow the pedal.
TEST(Channels, AnInhibitedWheelInManualIsRetractedNotHandedToThePedal) {
    Bench b;
    abs_bcu_status_t st{};
    // 30 periods of an RDU frame and both feedbacks, the last status frame decoded into st
    auto periods = [&](const abs_rdu_sensor_t &rdu) {
        for (int k = 0; k < 30; ++k) {
            b.feed_rdu_frame(0, rdu);
            b.feed_fb(0, 0.0f);
            b.feed_fb(1, 0.0f);
            b.step();
            if (const abs_can_frame_t *f = b.find(ABS_ID_BCU_STATUS)) {
                uint16_t c;
                ASSERT_EQ(abs_decode_bcu_status(f, &st, &c), ABS_MSG_OK);
            }
        }
    };
    periods(abs_rdu_sensor_t{{0.0f, 0.0f}, 70.0f, false});
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_MANUAL);
    EXPECT_TRUE(b.bcu.prot_out.inhibit[0]);
    EXPECT_FALSE(b.bcu.ch[0].follow_pedal);
    EXPECT_EQ(st.follow_pedal, 0u);
    EXPECT_FLOAT_EQ(b.bcu.ch[0].sig.u_radps, -b.bcu.p.u_max_radps);
    // touchdown: the wheels spin up
    periods(abs_rdu_sensor_t{{Bench::wheel(70.0f, 0.0f), Bench::wheel(70.0f, 0.0f)}, 70.0f, true});
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_MANUAL);
    EXPECT_FALSE(b.bcu.prot_out.inhibit[0]);
    EXPECT_TRUE(b.bcu.ch[0].follow_pedal);
    EXPECT_EQ(st.follow_pedal, 3u);
    EXPECT_EQ(b.bcu.ch[0].sig.u_radps, 0.0f);  // the EMAC follows the pedal, not u
}

// ---------------------------------------------------------------------------
// The period (bcu.c)

// A period of no, negative or non-finite length runs as 1 ms: every output
// as a twin's stepped with 1 ms.
TEST(Step, APeriodOfNoOrNonFiniteLengthRunsAsOneMillisecond) {
    for (float dt : {0.0f, -1.0e-3f, std::nanf(""), INFINITY}) {
        Bench b, twin;
        for (int k = 0; k < 50; ++k) {
            for (Bench *x : {&b, &twin}) {
                x->feed_rdu(60.0f, Bench::wheel(60.0f, 0.05f), Bench::wheel(60.0f, 0.05f));
                x->feed_fb(0, 2e6f);
                x->feed_fb(1, 2e6f);
                x->feed_demand(10e6f);
            }
            abs_can_frame_t buf[4];
            (void)abs_bcu_step(&b.bcu, dt, buf, 4);
            twin.step();
            ASSERT_EQ(b.bcu.ch[0].sig.u_radps, twin.bcu.ch[0].sig.u_radps) << dt << " " << k;
            ASSERT_EQ(b.bcu.ch[0].sig.x2d_pa, twin.bcu.ch[0].sig.x2d_pa) << dt << " " << k;
            ASSERT_EQ(b.bcu.ch[0].onset_elapsed_s, twin.bcu.ch[0].onset_elapsed_s) << dt << " " << k;
            ASSERT_EQ(b.bcu.status_word, twin.bcu.status_word) << dt << " " << k;
        }
        EXPECT_TRUE(std::isfinite(b.bcu.ch[0].sig.u_radps));
    }
}

// Until every input has been seen once (or the pilot brakes) the caution
// shows its conditions without latching them: a four-wheel unit that has not
// heard its second RDU (bank B) yet is not armed; one that has, and then
// loses it, latches the time-out.
TEST(Caution, AFourWheelUnitIsArmedOnlyOnceBothRdusHaveBeenHeard) {
    for (bool b_first : {false, true}) {
        Bench b;
        b.reinit(ABS_ALG_NSMCR, [](abs_bcu_params_t &p) { p.n_wheels = 4; });
        const abs_rdu_sensor_t m{{Bench::wheel(60.0f, 0.0f), Bench::wheel(60.0f, 0.0f)}, 60.0f, true};
        auto period = [&](bool with_b) {
            b.feed_rdu_frame(0, m);
            if (with_b) b.feed_rdu_frame(1, m);
            for (uint16_t i = 0; i < 4; ++i) b.feed_fb(i, 0.0f);
            b.feed_demand(0.0f);  // not braking
            b.step();
        };
        if (b_first) {
            for (int k = 0; k < 30; ++k) period(true);
            EXPECT_EQ(b.bcu.status_word & ABS_STATUS_CAUTION, 0u);
        }
        for (int k = 0; k < 60; ++k) period(false);  // bank B silent (or never heard)
        EXPECT_TRUE(b.bcu.fault_word & ABS_FAULT_RDU_TIMEOUT) << b_first;
        EXPECT_TRUE(b.bcu.status_word & ABS_STATUS_CAUTION) << b_first;
        EXPECT_EQ(b.bcu.caution, b_first) << b_first;
        for (int k = 0; k < 30; ++k) period(true);  // bank B heard
        EXPECT_EQ(b.bcu.fault_word & ABS_FAULT_RDU_TIMEOUT, 0u) << b_first;
        EXPECT_EQ((b.bcu.status_word & ABS_STATUS_CAUTION) != 0u, b_first) << b_first;
    }
}

// ---------------------------------------------------------------------------
// A new landing: half a second airborne (airborne_rearm_s, weight off the
// wheels and none rolling) on live RDU frames clears the landing's verdicts.

namespace {

// Bench b airborne for n periods: weight off the wheels, which have stopped,
// the brakes released (pedal 0, the EMACs at 0); bank A's frames unless
// only_b, bank B's when n_wheels is 4.
void airborne(Bench &b, int n, bool only_b = false) {
    const abs_rdu_sensor_t air{{0.0f, 0.0f}, 60.0f, false};
    for (int k = 0; k < n; ++k) {
        if (!only_b) b.feed_rdu_frame(0, air);
        if (b.bcu.p.n_wheels > 2u) b.feed_rdu_frame(1, air);
        for (uint16_t i = 0; i < b.bcu.p.n_wheels; ++i) b.feed_fb(i, 0.0f);
        b.feed_demand(0.0f);
        b.step();
    }
}

}  // namespace

TEST(Landing, HalfASecondAirborneClearsTheEscalationTheCautionAndACondemnedReading) {
    Bench b;
    // the lock and the lift-off step the inputs: no rate plausibility here
    b.bcu.p.prot.ground_accel_max_mps2 = 1e9f;
    b.bcu.p.prot.pressure_rate_max_pa_s = 1e12f;
    b.bcu.p.prot.wheel_accel_max_radps2 = 1e9f;
    for (int k = 0; k < 100; ++k) b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    ASSERT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    for (int k = 0; k < 10; ++k) b.period(60.0f, 0.95f, 0.1f, 5e6f, 5e6f);  // wheel 0 locks
    EXPECT_TRUE(b.bcu.ref_escalated);  // P7: the automatic reference for the rest of the landing
    for (int k = 0; k < 60; ++k) {  // the pilot demand lost: the caution, latched
        b.feed_rdu(60.0f, Bench::wheel(60.0f, 0.1f), Bench::wheel(60.0f, 0.1f));
        b.feed_fb(0, 5e6f);
        b.feed_fb(1, 5e6f);
        b.step();
    }
    for (int k = 0; k < 10; ++k) b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    EXPECT_TRUE(b.bcu.status_word & ABS_STATUS_REF_ESCALATED);
    EXPECT_TRUE(b.bcu.caution_word & ABS_FAULT_DEMAND_TIMEOUT);
    EXPECT_TRUE(b.bcu.ch[0].scr_bad);  // the bench's fixed reading does not follow the screw
    airborne(b, 490);  // not yet
    EXPECT_TRUE(b.bcu.status_word & ABS_STATUS_REF_ESCALATED);
    EXPECT_TRUE(b.bcu.status_word & ABS_STATUS_CAUTION);
    EXPECT_TRUE(b.bcu.ch[0].scr_bad);
    airborne(b, 20);
    EXPECT_FALSE(b.bcu.ref_escalated);
    EXPECT_EQ(b.bcu.status_word & (ABS_STATUS_REF_ESCALATED | ABS_STATUS_CAUTION), 0u);
    EXPECT_EQ(b.bcu.caution_word, 0u);
    EXPECT_FALSE(b.bcu.ch[0].scr_bad);
    EXPECT_FALSE(b.bcu.ch[1].scr_bad);
    EXPECT_FALSE(abs_bcu_fault_output(&b.bcu));
}

// Airborne is judged on bank A's live frames only: a four-wheel unit whose
// bank A was never heard, or has fallen silent, keeps its caution however
// long bank B reports the weight off the wheels; with both banks it clears.
TEST(Landing, WithoutBankAsLiveFramesAnAirborneReportKeepsTheCaution) {
    enum { kNeverHeard, kSilent, kLive };
    for (int a : {kNeverHeard, kSilent, kLive}) {
        Bench b;
        b.reinit(ABS_ALG_NSMCR, [](abs_bcu_params_t &p) { p.n_wheels = 4; });
        b.bcu.p.prot.pressure_rate_max_pa_s = 1e12f;
        b.bcu.p.prot.wheel_accel_max_radps2 = 1e9f;
        const abs_rdu_sensor_t roll{{Bench::wheel(60.0f, 0.1f), Bench::wheel(60.0f, 0.1f)}, 60.0f, true};
        for (int k = 0; k < 60; ++k) {  // braking, bank A's RDU heard unless never
            if (a != kNeverHeard) b.feed_rdu_frame(0, roll);
            b.feed_rdu_frame(1, roll);
            for (uint16_t i = 0; i < 4; ++i) b.feed_fb(i, 2e6f);
            b.feed_demand(10e6f);
            b.step();
        }
        for (int k = 0; k < 60; ++k) {  // the pilot demand lost: the caution, latched
            if (a != kNeverHeard) b.feed_rdu_frame(0, roll);
            b.feed_rdu_frame(1, roll);
            for (uint16_t i = 0; i < 4; ++i) b.feed_fb(i, 2e6f);
            b.step();
        }
        ASSERT_TRUE(b.bcu.caution) << a;
        EXPECT_TRUE(b.bcu.caution_word & ABS_FAULT_DEMAND_TIMEOUT) << a;
        airborne(b, 600, a != kLive);
        EXPECT_GE(b.bcu.prot.airborne_time_s, b.bcu.p.prot.airborne_rearm_s) << a;
        EXPECT_EQ(b.bcu.caution, a != kLive) << a;
        EXPECT_EQ((b.bcu.status_word & ABS_STATUS_CAUTION) != 0u, a != kLive) << a;
    }
}

// ---------------------------------------------------------------------------
// The protections as the core applies them (bcu_protect.c)

// Without a ground speed the free wheels re-anchor the speed estimate; a
// brake whose feedback has timed out is not known released, and its wheel is
// not counted free (the count starts again), though its last reading was 0.
TEST(Protect, ABrakeWhoseFeedbackTimedOutIsNotCountedFree) {
    Bench b;
    const abs_rdu_sensor_t m{{Bench::wheel(60.0f, 0.0f), Bench::wheel(60.0f, 0.0f)}, 60.0f, true, {false, false}, true};
    auto period = [&](bool with_fb) {
        b.feed_rdu_frame(0, m);  // the ground speed flagged invalid
        if (with_fb) {
            b.feed_fb(0, 0.0f);
            b.feed_fb(1, 0.0f);
        }
        b.feed_demand(0.0f);  // brakes released
        b.step();
    };
    for (int k = 0; k < 30; ++k) period(true);
    ASSERT_FALSE(b.bcu.prot_out.ground_ok);
    EXPECT_GE(b.bcu.free_count[0], 25u);
    for (int k = 0; k < 30; ++k) period(false);
    ASSERT_TRUE(b.bcu.fault_word & ABS_FAULT_FB_TIMEOUT);
    EXPECT_EQ(b.bcu.free_count[0], 0u);
    EXPECT_EQ(b.bcu.free_count[1], 0u);
    EXPECT_NEAR(b.bcu.v_est_mps, 60.0f, 1e-3f);  // on the wheels still
}

// The actuator check counts an EMAC's report of its motor held short in the
// period its frame comes: a frame missed leaves the flag it carried, which is
// not counted again (the count decays).
TEST(Protect, ASaturatedReportIsCountedOnlyInThePeriodOfItsFrame) {
    Bench b;
    for (int k = 0; k < 20; ++k) b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    b.fb_saturated = true;
    b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    const float counted = b.bcu.prot.limited_s[0];
    EXPECT_GT(counted, 0.0f);
    b.period(60.0f, 0.1f, 0.1f, 5e6f, 5e6f);
    EXPECT_GT(b.bcu.prot.limited_s[0], counted);
    const float fresh = b.bcu.prot.limited_s[0];
    b.feed_rdu(60.0f, Bench::wheel(60.0f, 0.1f), Bench::wheel(60.0f, 0.1f));
    b.feed_demand(10e6f);
    b.step();  // no EMAC frame: the saturated flag is a period old
    EXPECT_TRUE(b.bcu.in.emac_saturated[0]);
    EXPECT_LT(b.bcu.prot.limited_s[0], fresh);
}

// The response check's distrust ends when the reading meets the estimate
// again, from either side: a reading far above the estimate is not believed
// either.
TEST(Protect, AReadingFarAboveTheEstimateStaysDistrusted) {
    Bench b;
    b.bcu.p.prot.pressure_rate_max_pa_s = 1e12f;
    // a free-rolling wheel, the law applies; the reading stands at 1 MPa (with noise)
    int k = 0;
    for (; k < 300 && !b.bcu.ch[0].resp_bad; ++k) {
        const float noisy = 1e6f + float(k % 2) * 1e3f;  // live (not stuck), not rising
        b.period(60.0f, 0.0f, 0.0f, noisy, noisy);
    }
    ASSERT_TRUE(b.bcu.ch[0].resp_bad);
    const float above = b.bcu.ch[0].p_est_pa + 2.0e6f;
    b.period(60.0f, 0.0f, 0.0f, above, above);
    EXPECT_TRUE(b.bcu.ch[0].resp_bad);
    EXPECT_TRUE(b.bcu.fault_word & ABS_FAULT_PRESSURE_SENSOR);
    const float at = b.bcu.ch[0].p_est_pa;
    b.period(60.0f, 0.0f, 0.0f, at, at);
    EXPECT_FALSE(b.bcu.ch[0].resp_bad);
}

// The screw model held at its lower end stop (brakes released) is held on a
// reading at the stop too (within twice the allowance); a reading far above
// it is judged, and condemned, not taken.
TEST(Protect, AReadingFarAboveTheLowerEndStopIsStillJudged) {
    for (float jump : {0.2e6f, 1.0e6f}) {
        Bench b;
        b.bcu.p.prot.pressure_rate_max_pa_s = 1e12f;
        for (int k = 0; k < 50; ++k) b.period(60.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f);  // released, at the stop
        ASSERT_TRUE(b.bcu.ch[0].scr_on);
        ASSERT_FALSE(b.bcu.ch[0].scr_bad);
        for (int k = 0; k < 50; ++k) b.period(60.0f, 0.0f, 0.0f, jump + float(k % 2) * 1e3f, 0.0f, 0.0f);
        EXPECT_EQ(b.bcu.ch[0].scr_bad, jump > 0.3e6f) << jump;
        EXPECT_EQ((b.bcu.fault_word & ABS_FAULT_PRESSURE_SENSOR) != 0u, jump > 0.3e6f) << jump;
        EXPECT_FALSE(b.bcu.ch[1].scr_bad);
    }
}

// The screw model held at its upper end stop (the loop drives the screw up
// to p_max) is held on a reading at the stop too (within twice the
// allowance): a screw that stalls 0.2 MPa short of it settles there. One
// that stalls 0.4 MPa short is judged once the model meets the stop, and
// condemned, not taken.
TEST(Protect, AReadingFarBelowTheUpperEndStopIsStillJudged) {
    for (float gap : {0.2e6f, 0.4e6f}) {
        Bench b;
        b.bcu.p.prot.pressure_rate_max_pa_s = 1e12f;
        const float pm = b.bcu.p.p_max_pa;
        // the brake: its motor follows the command with the EMAC's lag, its
        // screw stalls `gap` below p_max
        float pp = 0.0f, w = 0.0f, cmd = 0.0f;
        const float lag = 1e-3f / b.bcu.p.prot.track_lag_s;
        int stop_at = -1, bad_at = -1;
        uint16_t settle_at_stop = 0u;
        for (int k = 0; k < 200; ++k) {  // the model meets the stop after 0.15 s
            w += (cmd - w) * lag;
            pp = std::min(std::max(pp + b.bcu.g2 * w * 1e-3f, 0.0f), pm - gap);
            if (pp >= pm - gap) w = 0.0f;
            const float r = pp + float(k % 2) * 1e3f;  // live (not stuck)
            b.period(60.0f, 0.0f, 0.0f, r, r, pm);     // a free wheel, the pedal at p_max
            cmd = b.bcu.ch[0].etm.held;
            // the model's motor stopped while commanded up: the model met the stop
            if (stop_at < 0 && k > 20 && b.bcu.ch[0].scr_on && b.bcu.ch[0].scr_w_radps == 0.0f && cmd > 0.0f) {
                stop_at = k;
                settle_at_stop = b.bcu.ch[0].scr_settle;
            }
            if (bad_at < 0 && b.bcu.ch[0].scr_bad) bad_at = k;
        }
        ASSERT_GE(stop_at, 0) << gap;
        if (gap < 0.3e6f) {
            EXPECT_EQ(settle_at_stop, 19u);  // held on the reading again (this period's counted)
            EXPECT_LT(bad_at, 0);
            EXPECT_EQ(b.bcu.fault_word & ABS_FAULT_PRESSURE_SENSOR, 0u);
        } else {
            EXPECT_EQ(settle_at_stop, 0u);  // judged
            EXPECT_GE(bad_at, stop_at);
            EXPECT_LE(bad_at, stop_at + 20);
            EXPECT_TRUE(b.bcu.ch[0].scr_bad);
            EXPECT_NE(b.bcu.fault_word & ABS_FAULT_PRESSURE_SENSOR, 0u);
        }
    }
}
