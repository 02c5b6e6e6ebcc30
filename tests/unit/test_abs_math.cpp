// sat, projection and the small helpers every law relies on.
#include <gtest/gtest.h>
#include <cmath>
#include <limits>
extern "C" {
#include "abs/abs_math.h"
}

TEST(Sat, InsideBoundaryLayerIsLinear) {
    EXPECT_FLOAT_EQ(abs_sat(0.25f), 0.25f);
    EXPECT_FLOAT_EQ(abs_sat(-0.75f), -0.75f);
    EXPECT_FLOAT_EQ(abs_sat(0.0f), 0.0f);
}

TEST(Sat, ClipsAtAndBeyondBothEdges) {
    EXPECT_FLOAT_EQ(abs_sat(1.0f), 1.0f);
    EXPECT_FLOAT_EQ(abs_sat(-1.0f), -1.0f);
    EXPECT_FLOAT_EQ(abs_sat(7.0f), 1.0f);
    EXPECT_FLOAT_EQ(abs_sat(-1e30f), -1.0f);
    EXPECT_FLOAT_EQ(abs_sat(std::numeric_limits<float>::infinity()), 1.0f);
}

TEST(Sat, NanGivesZeroNotNan) {
    EXPECT_FLOAT_EQ(abs_sat(std::numeric_limits<float>::quiet_NaN()), 0.0f);
}

TEST(Projection, PassesRateInside) {
    EXPECT_FLOAT_EQ(abs_proj(0.0f, 3.0f, -1.0f, 1.0f), 3.0f);
    EXPECT_FLOAT_EQ(abs_proj(0.0f, -3.0f, -1.0f, 1.0f), -3.0f);
}

TEST(Projection, StopsOutwardRateAtUpperBound) {
    EXPECT_FLOAT_EQ(abs_proj(1.0f, 2.0f, -1.0f, 1.0f), 0.0f);
    EXPECT_FLOAT_EQ(abs_proj(1.0f, -2.0f, -1.0f, 1.0f), -2.0f);  // inward allowed
}

TEST(Projection, StopsOutwardRateAtLowerBound) {
    EXPECT_FLOAT_EQ(abs_proj(-1.0f, -2.0f, -1.0f, 1.0f), 0.0f);
    EXPECT_FLOAT_EQ(abs_proj(-1.0f, 2.0f, -1.0f, 1.0f), 2.0f);
}

TEST(Projection, BeyondBoundsStillOnlyInward) {
    EXPECT_FLOAT_EQ(abs_proj(5.0f, 1.0f, -1.0f, 1.0f), 0.0f);
    EXPECT_FLOAT_EQ(abs_proj(-5.0f, -1.0f, -1.0f, 1.0f), 0.0f);
    EXPECT_FLOAT_EQ(abs_proj(5.0f, -1.0f, -1.0f, 1.0f), -1.0f);
}

TEST(Projection, StepNeverLeavesTheInterval) {
    float x = 0.9f;
    for (int i = 0; i < 100; ++i) x = abs_proj_step(x, 50.0f, -1.0f, 1.0f, 0.01f);
    EXPECT_FLOAT_EQ(x, 1.0f);
    for (int i = 0; i < 1000; ++i) x = abs_proj_step(x, -50.0f, -1.0f, 1.0f, 0.01f);
    EXPECT_FLOAT_EQ(x, -1.0f);
}

TEST(Finite, DetectsNanAndInf) {
    EXPECT_TRUE(abs_is_finite(1.0f));
    EXPECT_TRUE(abs_is_finite(-3.4e38f));
    EXPECT_FALSE(abs_is_finite(std::numeric_limits<float>::quiet_NaN()));
    EXPECT_FALSE(abs_is_finite(std::numeric_limits<float>::infinity()));
    EXPECT_FALSE(abs_is_finite(-std::numeric_limits<float>::infinity()));
}

TEST(Clamp, NanMapsToLowerBound) {
    EXPECT_FLOAT_EQ(abs_clampf(std::numeric_limits<float>::quiet_NaN(), -2.0f, 3.0f), -2.0f);
    EXPECT_FLOAT_EQ(abs_clampf(4.0f, -2.0f, 3.0f), 3.0f);
}

TEST(Smoothstep, EndpointsAndDerivative) {
    EXPECT_FLOAT_EQ(abs_smoothstep(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(abs_smoothstep(1.0f), 1.0f);
    EXPECT_FLOAT_EQ(abs_smoothstep(0.5f), 0.5f);
    EXPECT_FLOAT_EQ(abs_smoothstep_deriv(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(abs_smoothstep_deriv(1.0f), 0.0f);
    // derivative matches a central difference
    float h = 1e-3f, s = 0.3f;
    EXPECT_NEAR(abs_smoothstep_deriv(s), (abs_smoothstep(s + h) - abs_smoothstep(s - h)) / (2 * h), 1e-3);
}
