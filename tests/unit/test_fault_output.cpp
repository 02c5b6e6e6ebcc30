// The BCU fault output (cockpit caution), decided once by the period step and
// read by abs_bcu_fault_output for every target (docs/safety.md "The caution").
// The expected table below is written independently of ABS_FAULT_CAUTION_MASK:
// a bit moved in or out of the mask without this table (and the docs)
// following fails the test.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <vector>
extern "C" {
#include "abs/bcu.h"
#include "abs/messages.h"
}

namespace {

struct Rule {
    uint16_t bit;
    bool caution;
    const char *name;
};

// Every fault word bit and whether it alone lights the caution.
const Rule kRules[] = {
    {ABS_FAULT_RDU_TIMEOUT, true, "RDU_TIMEOUT"},
    {ABS_FAULT_FB_TIMEOUT, true, "FB_TIMEOUT"},
    {ABS_FAULT_DEMAND_TIMEOUT, true, "DEMAND_TIMEOUT"},
    {ABS_FAULT_BAD_FRAME, false, "BAD_FRAME"},
    {ABS_FAULT_COUNTER, false, "COUNTER"},
    {ABS_FAULT_NONFINITE, true, "NONFINITE"},
    {ABS_FAULT_CONFIG, true, "CONFIG"},
    {ABS_FAULT_EMAC, true, "EMAC"},
    {ABS_FAULT_WHEEL_SENSOR, true, "WHEEL_SENSOR"},
    {ABS_FAULT_GROUND_SENSOR, true, "GROUND_SENSOR"},
    {ABS_FAULT_PRESSURE_SENSOR, true, "PRESSURE_SENSOR"},
    {ABS_FAULT_LOCKED_WHEEL, false, "LOCKED_WHEEL"},
    {ABS_FAULT_ACTUATOR, true, "ACTUATOR"},
    {ABS_FAULT_RESTART, false, "RESTART"},
    {ABS_FAULT_INPUT_GAP, false, "INPUT_GAP"},
    {ABS_FAULT_LATENCY, true, "LATENCY"},
};

abs_bcu_t healthy_bcu()
{
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_NSMCR);
    abs_bcu_t b;
    EXPECT_TRUE(abs_bcu_init(&b, &p));
    b.fault_word = 0u;
    b.status_word = ABS_STATUS_CONFIG_OK;
    return b;
}

// The closed loop of test_bcu.cpp's bench, reduced: frames through the real
// encoders into abs_bcu_rx_frame, then a step.
struct Bench {
    abs_bcu_t bcu{};
    uint16_t ctr_rdu = 0, ctr_fb[2] = {0, 0}, ctr_dem = 0;
    explicit Bench(const abs_bcu_params_t *p = nullptr) {
        abs_bcu_params_t d;
        abs_bcu_default_params(&d, ABS_ALG_NSMCR);
        ok = abs_bcu_init(&bcu, p ? p : &d);
    }
    bool ok = false;
    void rdu(float v, float slip) {
        const float w = v * (1.0f - slip) / 0.35f;
        abs_rdu_sensor_t m{{w, w}, v, true};
        abs_can_frame_t f;
        ASSERT_EQ(abs_encode_rdu_sensor(&m, 0, ctr_rdu++, &f), ABS_MSG_OK);
        ASSERT_EQ(abs_bcu_rx_frame(&bcu, &f), ABS_MSG_OK);
    }
    // The EMACs: the pressure follows the screw (P += g2 w_m dt, from 5 MPa),
    // the motor the held command with the 5 ms lag the BCU's parameters
    // declare, and each echoes the stamp of this period's command.
    float p_pa[2] = {5e6f, 5e6f};
    float wm_radps[2] = {0.0f, 0.0f};
    void fb() {
        for (uint16_t i = 0; i < 2; ++i) {
            wm_radps[i] += (bcu.ch[i].etm.held - wm_radps[i]) * (1e-3f / 0.005f);
            p_pa[i] = std::min(12e6f, std::max(0.0f, p_pa[i] + bcu.g2 * wm_radps[i] * 1e-3f));
            abs_emac_fb_t m{p_pa[i], false, false, static_cast<uint16_t>(bcu.cnt.periods & 0xFFu)};
            abs_can_frame_t f;
            ASSERT_EQ(abs_encode_emac_fb(&m, i, ctr_fb[i]++, &f), ABS_MSG_OK);
            ASSERT_EQ(abs_bcu_rx_frame(&bcu, &f), ABS_MSG_OK);
        }
    }
    void demand(float d) {
        abs_pilot_demand_t m{d, false};
        abs_can_frame_t f;
        ASSERT_EQ(abs_encode_pilot_demand(&m, ctr_dem++, &f), ABS_MSG_OK);
        ASSERT_EQ(abs_bcu_rx_frame(&bcu, &f), ABS_MSG_OK);
    }
    void step() {
        abs_can_frame_t out[4];
        (void)abs_bcu_step(&bcu, 1e-3f, out, 4);
    }
    // The aircraft slows at the deceleration its brakes give (the BCU's ground
    // observer flags a ground speed that does not, protections.h).
    float v_mps = 60.0f;
    void period(bool with_rdu = true, bool with_fb = true) {
        const abs_bcu_model_t& m = bcu.p.model;
        v_mps -= m.kb * (p_pa[0] + p_pa[1]) / (m.wheel_radius_m * m.mass_kg) * 1e-3f;
        if (with_rdu) rdu(v_mps, 0.1f);
        if (with_fb) fb();
        demand(10e6f);
        step();
    }
};

}  // namespace

TEST(FaultOutput, HealthyBcuIsNotAsserted)
{
    abs_bcu_t b = healthy_bcu();
    EXPECT_FALSE(abs_bcu_fault_output(&b));
}

TEST(FaultOutput, NoBcuIsAsserted)
{
    EXPECT_TRUE(abs_bcu_fault_output(nullptr));
}

TEST(FaultOutput, EachFaultBitAloneFollowsTheTable)
{
    uint16_t covered = 0u;
    for (const Rule &r : kRules) {
        EXPECT_EQ((ABS_FAULT_CAUTION_MASK & r.bit) != 0u, r.caution) << r.name;
        covered = static_cast<uint16_t>(covered | r.bit);
    }
    // every bit the mask names is in the table (a new caution bit needs a row)
    EXPECT_EQ(static_cast<uint16_t>(ABS_FAULT_CAUTION_MASK & ~covered), 0u);
}

TEST(FaultOutput, TheOutputIsTheStatusWordsCautionBit)
{
    abs_bcu_t b = healthy_bcu();
    b.fault_word = ABS_FAULT_CAUTION_MASK;  // the step decides, not this period's word
    b.status_word = static_cast<uint16_t>(ABS_STATUS_CONFIG_OK | ABS_STATUS_BRAKING | ABS_STATUS_ANTISKID |
                                          ABS_STATUS_LOWSPEED | ABS_STATUS_TOUCHDOWN | ABS_STATUS_LOCK_RELEASE |
                                          ABS_STATUS_REF_ESCALATED | ABS_STATUS_DEGRADED | ABS_STATUS_MANUAL);
    EXPECT_FALSE(abs_bcu_fault_output(&b));
    b.status_word = static_cast<uint16_t>(b.status_word | ABS_STATUS_CAUTION);
    EXPECT_TRUE(abs_bcu_fault_output(&b));
}

TEST(FaultOutput, RefusedConfigurationIsAssertedEvenWithoutTheBit)
{
    abs_bcu_t b = healthy_bcu();
    b.config_ok = false;
    EXPECT_TRUE(abs_bcu_fault_output(&b));
}

// Through the firmware: the conditions as abs_bcu_step sets them.
TEST(FaultOutput, FollowsTheFirmwareThroughALanding)
{
    Bench b;
    ASSERT_TRUE(b.ok);
    // before any input: every time-out stands, the caution shows it (power-up),
    // unlatched: the inputs' first frames put it out
    for (int k = 0; k < 60; ++k) b.step();
    EXPECT_TRUE(abs_bcu_fault_output(&b.bcu));
    // full anti-skid braking: off
    for (int k = 0; k < 100; ++k) b.period();
    ASSERT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    EXPECT_EQ(b.bcu.fault_word & ABS_FAULT_CAUTION_MASK, 0u);
    EXPECT_FALSE(abs_bcu_fault_output(&b.bcu));
    // a 10-period gap in the wheel speeds is ridden through: still off
    bool gap_seen = false;
    for (int k = 0; k < 10; ++k) {
        b.period(false);
        gap_seen = gap_seen || (b.bcu.fault_word & ABS_FAULT_INPUT_GAP) != 0u;
        EXPECT_FALSE(abs_bcu_fault_output(&b.bcu)) << k;
    }
    EXPECT_TRUE(gap_seen);
    // the gap becomes a time-out (at 21 periods): the last slip-controlled
    // pressure held (DEGRADED), and after 10 periods of RDU_TIMEOUT the caution
    int lit_at = -1;
    for (int k = 0; k < 30; ++k) {
        b.period(false);
        if (lit_at < 0 && abs_bcu_fault_output(&b.bcu)) lit_at = k;
    }
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_DEGRADED);
    EXPECT_TRUE(b.bcu.ch[0].holding);
    EXPECT_GE(lit_at, 10 + 10 - 3);  // time-out after 21 periods without a frame, 10 to confirm
    EXPECT_LE(lit_at, 10 + 10 + 1);
    EXPECT_TRUE(b.bcu.status_word & ABS_STATUS_CAUTION);
    // wheel speeds back: anti-skid again, the caution latched for the landing
    // with its condition kept for the status frame
    for (int k = 0; k < 200; ++k) {
        b.period();
        EXPECT_TRUE(abs_bcu_fault_output(&b.bcu)) << k;
    }
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    EXPECT_EQ(b.bcu.fault_word & ABS_FAULT_RDU_TIMEOUT, 0u);
    EXPECT_TRUE(b.bcu.caution_word & ABS_FAULT_RDU_TIMEOUT);
}

// One period of a caution condition (a law's NaN, reset at once) does not
// light it; a law that keeps producing NaN does, after 10 periods, and the
// caution stays for the landing once the law is finite again.
TEST(FaultOutput, LawThatKeepsProducingNanLightsTheCautionOnce)
{
    Bench b;
    ASSERT_TRUE(b.ok);
    for (int k = 0; k < 100; ++k) b.period();
    ASSERT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    ASSERT_FALSE(abs_bcu_fault_output(&b.bcu));
    b.bcu.ch[0].blf.d1_hat = std::nanf("");
    b.period();
    EXPECT_TRUE(b.bcu.fault_word & ABS_FAULT_NONFINITE);
    for (int k = 0; k < 20; ++k) {
        b.period();
        EXPECT_FALSE(abs_bcu_fault_output(&b.bcu)) << k;
    }
    for (int k = 0; k < 30; ++k) {
        b.bcu.ch[0].blf.d1_hat = std::nanf("");  // the slip law's state corrupted every period
        b.period();
        EXPECT_TRUE(b.bcu.fault_word & ABS_FAULT_NONFINITE) << k;
        EXPECT_EQ(abs_bcu_fault_output(&b.bcu), k >= 9) << k;
        EXPECT_TRUE(std::isfinite(b.bcu.ch[0].sig.u_radps)) << k;
    }
    b.period();
    EXPECT_FALSE(b.bcu.fault_word & ABS_FAULT_NONFINITE);
    EXPECT_TRUE(std::isfinite(b.bcu.ch[0].blf.d1_hat));
    EXPECT_TRUE(abs_bcu_fault_output(&b.bcu));
    EXPECT_TRUE(b.bcu.caution_word & ABS_FAULT_NONFINITE);
}

// Frames that pause in more periods than a healthy stream (70 % of the RDU
// frames lost at random) light the caution as intermittent inputs, though no
// single gap times out; a 20 ms gap alone does not.
TEST(FaultOutput, IntermittentFramesLightItAShortGapDoesNot)
{
    Bench b;
    ASSERT_TRUE(b.ok);
    for (int k = 0; k < 100; ++k) b.period();
    for (int k = 0; k < 19; ++k) b.period(false);
    for (int k = 0; k < 300; ++k) {
        b.period();
        EXPECT_FALSE(abs_bcu_fault_output(&b.bcu)) << k;
    }
    uint32_t x = 12345u;
    int lit_at = -1;
    for (int k = 0; k < 400 && lit_at < 0; ++k) {
        x = x * 1103515245u + 12345u;
        const bool arrives = ((x >> 16) % 100u) < 30u;
        b.period(arrives);
        if (abs_bcu_fault_output(&b.bcu)) lit_at = k;
    }
    EXPECT_GE(lit_at, 0);
    EXPECT_LE(lit_at, 200);
    EXPECT_TRUE(b.bcu.caution_word & ABS_FAULT_INPUT_GAP);
}

TEST(FaultOutput, RefusedParameterSetStaysAssertedWhileBraking)
{
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_NSMCR);
    p.lambda_p = p.lambda_d;  // no barrier: refused
    Bench b(&p);
    ASSERT_FALSE(b.ok);
    for (int k = 0; k < 100; ++k) b.period();
    EXPECT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);  // the built-in set brakes
    EXPECT_TRUE(abs_bcu_fault_output(&b.bcu));
}

// The automatic reference measures the friction from the brake's pressure:
// the reading while it is trusted, the screw's estimate once the feedback
// has timed out (FB_TIMEOUT, a caution condition): the last reading stands
// still, the brake the EMAC drives does not.
TEST(LostFeedback, TheAutomaticReferenceMeasuresOnThePressureEstimate)
{
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_NSMCR);
    p.lambda_auto = true;
    Bench b(&p);
    ASSERT_TRUE(b.ok);
    for (int k = 0; k < 300; ++k) b.period();
    ASSERT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    EXPECT_EQ(b.bcu.fault_word & ABS_FAULT_CAUTION_MASK, 0u);  // the reading trusted
    for (int k = 0; k < 100; ++k) b.period(true, false);
    ASSERT_TRUE(b.bcu.fault_word & ABS_FAULT_FB_TIMEOUT);
    ASSERT_EQ(b.bcu.ch[0].sig.mode, ABS_WHEEL_ANTISKID);
    const float stale = b.bcu.in.pressure_pa[0];
    EXPECT_GT(stale - b.bcu.ch[0].p_est_pa, 20e3f);  // the estimate has moved on
    // the reference's filtered pressure followed the estimate, not the stale reading
    EXPECT_LT(b.bcu.ch[0].slipref.p_f, stale - 10e3f);
    EXPECT_LT(std::fabs(b.bcu.ch[0].slipref.p_f - b.bcu.ch[0].p_est_pa), 15e3f);
}
