// Event-triggered mechanism, eq. (24)-(26), plus heartbeat and minimum interval.
// Verifies: ETM-1, ETM-2, ETM-3 (docs/requirements.md)
#include <gtest/gtest.h>
extern "C" {
#include "abs/etm.h"
}

static abs_etm_t make(abs_etm_mode_t mode, float zeta, float theta, float gamma, uint16_t hb, uint16_t mi) {
    abs_etm_params_t p{mode, zeta, theta, gamma, hb, mi};
    abs_etm_t e;
    EXPECT_TRUE(abs_etm_init(&e, &p));
    return e;
}

TEST(Etm, FirstSampleIsAlwaysSent) {
    for (auto mode : {ABS_ETM_NONE, ABS_ETM_FIXED, ABS_ETM_RELATIVE}) {
        abs_etm_t e = make(mode, 1e9f, 10.0f, 1e9f, 1000, 1);
        EXPECT_EQ(abs_etm_step(&e, 5.0f), ABS_ETM_SEND_FIRST);
        EXPECT_FLOAT_EQ(e.held, 5.0f);
        EXPECT_EQ(abs_etm_step(&e, 6.0f), mode == ABS_ETM_NONE ? ABS_ETM_SEND_ALWAYS : ABS_ETM_HOLD);
    }
}

TEST(Etm, FixedThresholdFiresAtZeta) {
    abs_etm_t e = make(ABS_ETM_FIXED, 10.0f, 0.0f, 0.0f, 1000, 1);
    abs_etm_step(&e, 100.0f);
    EXPECT_EQ(abs_etm_step(&e, 109.9f), ABS_ETM_HOLD);
    EXPECT_FLOAT_EQ(e.held, 100.0f);  // the EMAC keeps u(t_j)
    EXPECT_EQ(abs_etm_step(&e, 90.5f), ABS_ETM_HOLD);
    EXPECT_EQ(abs_etm_step(&e, 110.0f), ABS_ETM_SEND_EVENT);  // |delta| >= C
    EXPECT_FLOAT_EQ(e.held, 110.0f);
    EXPECT_EQ(abs_etm_step(&e, 100.0f), ABS_ETM_SEND_EVENT);  // downward too
}

TEST(Etm, RelativeThresholdScalesWithCommand) {
    abs_etm_t e = make(ABS_ETM_RELATIVE, 0.0f, 0.1f, 2.0f, 1000, 1);
    abs_etm_step(&e, 500.0f);
    // zeta = 0.1*|u| + 2: at u = 550 it is 57 > 50, no event
    EXPECT_EQ(abs_etm_step(&e, 550.0f), ABS_ETM_HOLD);
    // at u = 560: zeta = 58, delta = 60 -> event
    EXPECT_EQ(abs_etm_step(&e, 560.0f), ABS_ETM_SEND_EVENT);
    // near zero the absolute part gamma rules
    abs_etm_t z = make(ABS_ETM_RELATIVE, 0.0f, 0.1f, 2.0f, 1000, 1);
    abs_etm_step(&z, 0.0f);
    EXPECT_EQ(abs_etm_step(&z, 1.5f), ABS_ETM_HOLD);
    EXPECT_EQ(abs_etm_step(&z, 2.3f), ABS_ETM_SEND_EVENT);
}

TEST(Etm, HeartbeatBoundsSilence) {
    abs_etm_t e = make(ABS_ETM_FIXED, 1e9f, 0.0f, 0.0f, 5, 1);
    abs_etm_step(&e, 1.0f);
    for (int k = 1; k < 5; ++k) EXPECT_EQ(abs_etm_step(&e, 1.0f), ABS_ETM_HOLD) << k;
    EXPECT_EQ(abs_etm_step(&e, 1.0f), ABS_ETM_SEND_HEARTBEAT);
    EXPECT_EQ(e.sent, 2u);      // heartbeats count as transmissions
    EXPECT_EQ(e.periods, 6u);
}

TEST(Etm, MinimumIntervalSuppressesBursts) {
    abs_etm_t e = make(ABS_ETM_FIXED, 1.0f, 0.0f, 0.0f, 1000, 3);
    abs_etm_step(&e, 0.0f);
    EXPECT_EQ(abs_etm_step(&e, 50.0f), ABS_ETM_HOLD);   // 1 period after: too early
    EXPECT_EQ(abs_etm_step(&e, 80.0f), ABS_ETM_HOLD);   // 2 periods
    EXPECT_EQ(abs_etm_step(&e, 90.0f), ABS_ETM_SEND_EVENT);  // 3 periods
    EXPECT_FLOAT_EQ(e.held, 90.0f);
}

TEST(Etm, HeartbeatWinsOverMinimumInterval) {
    abs_etm_t e = make(ABS_ETM_FIXED, 1e9f, 0.0f, 0.0f, 2, 5);
    abs_etm_step(&e, 0.0f);
    EXPECT_EQ(abs_etm_step(&e, 0.0f), ABS_ETM_HOLD);
    EXPECT_EQ(abs_etm_step(&e, 0.0f), ABS_ETM_SEND_HEARTBEAT);
}

TEST(Etm, TimeTriggeredSendsEveryPeriod) {
    abs_etm_t e = make(ABS_ETM_NONE, 0.0f, 0.0f, 0.0f, 1, 1);
    for (int k = 0; k < 10; ++k) EXPECT_NE(abs_etm_step(&e, float(k)), ABS_ETM_HOLD);
    EXPECT_EQ(e.sent, 10u);
}

TEST(Etm, ForceAndResetAndBadParams) {
    abs_etm_t e = make(ABS_ETM_FIXED, 1e9f, 0.0f, 0.0f, 1000, 1);
    abs_etm_step(&e, 1.0f);
    abs_etm_force(&e);
    EXPECT_EQ(abs_etm_step(&e, 1.0f), ABS_ETM_SEND_FIRST);
    abs_etm_reset(&e);
    EXPECT_EQ(e.sent, 0u);
    abs_etm_params_t bad{ABS_ETM_FIXED, 1.0f, 0.0f, 0.0f, 0, 1};
    EXPECT_FALSE(abs_etm_init(&e, &bad));
}
