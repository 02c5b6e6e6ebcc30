// Runway-agnostic slip reference: the search finds the slip where the relative
// slope of the friction curve equals s_target, on any curve, and moves when the
// curve changes; its output stays smooth.
#include <gtest/gtest.h>
#include <cmath>
#include <functional>
extern "C" {
#include "abs/bcu.h"
#include "abs/slip_reference.h"
#include "abs/tyre_nominal.h"
}

namespace {

struct Rig {
    abs_bcu_params_t bp{};
    abs_slipref_t s{};
    const float n = 25000.0f, w = 150.0f;
    Rig() {
        abs_bcu_default_params(&bp, ABS_ALG_NSMCR);
        bp.slipref.wheel_inertia = bp.model.wheel_inertia;
        bp.slipref.wheel_damping = bp.model.wheel_damping;
        bp.slipref.wheel_radius_m = bp.model.wheel_radius_m;
        bp.slipref.kb = bp.model.kb;
        EXPECT_TRUE(abs_slipref_init(&s, &bp.slipref));
    }
    // Perfect slip tracking on a static curve: the measured slip is the reference,
    // the pressure the one that balances the wheel at that slip.
    void run(const std::function<float(float)>& mu, float seconds, float lag_slip = 0.0f) {
        float lam = s.lambda_d;
        for (int k = 0; k < int(seconds * 1000.0f); ++k) {
            float p = (mu(lam) * bp.model.wheel_radius_m * n - bp.model.wheel_damping * w) / bp.model.kb;
            abs_slipref_output_t o = abs_slipref_step(&s, lam + lag_slip, w, p, n, 1e-3f);
            prev_d = last_d;
            last_d = o.dlambda_ref;
            max_jump = std::max(max_jump, std::fabs(s.dlambda_d - prev_dd));
            prev_dd = s.dlambda_d;
            lam = o.lambda_ref;
        }
    }
    float prev_d = 0, last_d = 0, prev_dd = 0, max_jump = 0;
};

float burckhardt(const abs_tyre_params_t& p, float l) {
    abs_tyre_t t;
    abs_tyre_init(&t, &p);
    return abs_tyre_mu(&t, l);
}

// slip where (dmu/dlambda)/mu = target, by bisection on the given curve
float where_relative_slope(const std::function<float(float)>& mu, float target) {
    float lo = 0.005f, hi = 0.4f;
    for (int i = 0; i < 60; ++i) {
        float m = 0.5f * (lo + hi), h = 1e-4f;
        float rel = (mu(m + h) - mu(m - h)) / (2 * h) / mu(m);
        (rel > target ? lo : hi) = m;
    }
    return 0.5f * (lo + hi);
}

}  // namespace

TEST(SlipReference, FindsTheSlopeMarginOnDryAndWet) {
    for (auto tp : {abs_tyre_dry_asphalt(), abs_tyre_wet_asphalt()}) {
        Rig r;
        auto mu = [&](float l) { return burckhardt(tp, l); };
        r.run(mu, 10.0f);
        float expect = where_relative_slope(mu, r.bp.slipref.s_target);
        EXPECT_NEAR(r.s.lambda_d, expect, 0.01f);
        abs_tyre_t t;
        abs_tyre_init(&t, &tp);
        EXPECT_LT(r.s.lambda_d, t.lambda_peak);  // below the peak: the stable side
        EXPECT_GT(r.s.lambda_d, t.lambda_peak - 0.05f);
    }
}

TEST(SlipReference, GoesLowOnIceWhereFrictionSaturatesEarly) {
    // Ice's curve saturates by lambda ~ 0.015 and its relative slope falls from
    // 300 to 0 within a few hundredths of slip: the search cycles there
    // (docs/control-law.md, section 11). What matters is that it stays low,
    // below lambda_p of the paper's ice setting, and keeps the friction near its maximum.
    Rig r;
    abs_tyre_params_t ice = abs_tyre_ice();
    auto mu = [&](float l) { return burckhardt(ice, l); };
    r.run(mu, 5.0f);
    float worst = 1.0f, highest = 0.0f;
    for (int k = 0; k < 50; ++k) {
        r.run(mu, 0.1f);
        worst = std::min(worst, mu(r.s.lambda_d));
        highest = std::max(highest, r.s.lambda_d);
    }
    EXPECT_LT(highest, 0.08f);
    EXPECT_GE(r.s.lambda_d, r.bp.slipref.lambda_min);
    EXPECT_GT(worst, 0.97f * 0.05f);
}

TEST(SlipReference, WorksOnAPacejkaCurveItWasNeverTunedFor) {
    abs_tyre_params_t p{};
    p.kind = ABS_TYRE_PACEJKA;
    p.B = 12.0f; p.C = 1.65f; p.D = 0.9f; p.E = 0.3f;
    Rig r;
    auto mu = [&](float l) { return burckhardt(p, l); };
    r.run(mu, 10.0f);
    EXPECT_NEAR(r.s.lambda_d, where_relative_slope(mu, r.bp.slipref.s_target), 0.015f);
}

TEST(SlipReference, FollowsASurfaceChange) {
    Rig r;
    abs_tyre_params_t dry = abs_tyre_dry_asphalt(), wet = abs_tyre_wet_asphalt();
    r.run([&](float l) { return burckhardt(dry, l); }, 5.0f);
    float on_dry = r.s.lambda_d;
    r.run([&](float l) { return burckhardt(wet, l); }, 3.0f);
    auto mu_wet = [&](float l) { return burckhardt(wet, l); };
    EXPECT_LT(r.s.lambda_d, on_dry);
    EXPECT_NEAR(r.s.lambda_d, where_relative_slope(mu_wet, r.bp.slipref.s_target), 0.012f);
}

TEST(SlipReference, SkidBeyondTheBarrierDrivesTheSearchDown) {
    Rig r;
    abs_tyre_params_t dry = abs_tyre_dry_asphalt();
    r.run([&](float l) { return burckhardt(dry, l); }, 2.0f);
    float before = r.s.lambda_star;
    // the wheel runs 0.05 above the reference (k_b = 0.03): a skid
    r.run([&](float l) { return burckhardt(dry, l); }, 0.2f, 0.05f);
    EXPECT_NEAR(r.s.lambda_star, std::max(r.bp.slipref.lambda_min, before - 0.2f * r.bp.slipref.search_rate_max), 0.005f);
}

TEST(SlipReference, OutputIsSmoothAndBounded) {
    Rig r;
    abs_tyre_params_t dry = abs_tyre_dry_asphalt();
    r.run([&](float l) { return burckhardt(dry, l); }, 5.0f);
    // first derivative bounded by the search rate (plus filter overshoot);
    // second derivative bounded: no step in dlambda_d between two periods
    EXPECT_LE(std::fabs(r.s.dlambda_d), r.bp.slipref.search_rate_max * 1.2f);
    const float wn = r.bp.slipref.filter_wn;
    EXPECT_LE(r.max_jump, (wn * wn * (r.bp.slipref.lambda_max - r.bp.slipref.lambda_min) + 2 * wn * 0.3f) * 1e-3f);
    EXPECT_GE(r.s.lambda_d, r.bp.slipref.lambda_min - 1e-3f);
    EXPECT_LE(r.s.lambda_d, r.bp.slipref.lambda_max + 1e-3f);
}

TEST(SlipReference, RefusesBadParametersAndSurvivesGarbage) {
    Rig r;
    abs_slipref_params_t bad = r.bp.slipref;
    bad.dither_amp = bad.k_b;  // dither must stay well inside the barrier
    abs_slipref_t s;
    EXPECT_FALSE(abs_slipref_init(&s, &bad));
    ASSERT_TRUE(abs_slipref_init(&s, &r.bp.slipref));
    for (float v : {0.0f, -5.0f, 1e9f}) {
        abs_slipref_output_t o = abs_slipref_step(&s, v, v, v, v, 1e-3f);
        EXPECT_TRUE(std::isfinite(o.lambda_ref) && std::isfinite(o.dlambda_ref) && std::isfinite(o.mu_hat));
    }
}

// Each bound of the parameter check refuses on its own (MC/DC of
// abs_slipref_init's decision, docs/verification.md): from the valid defaults,
// one field at a time is taken just past the one bound it breaks first.
TEST(SlipReference, EveryParameterBoundRefusesOnItsOwn) {
    Rig r;
    const abs_slipref_params_t ok = r.bp.slipref;
    abs_slipref_t s;
    ASSERT_TRUE(abs_slipref_init(&s, &ok));
    struct Case {
        const char* what;
        std::function<void(abs_slipref_params_t&)> breaks;
    };
    const Case cases[] = {
        {"lambda_min > 0", [](abs_slipref_params_t& p) { p.lambda_min = 0.0f; }},
        {"lambda_max > lambda_min", [](abs_slipref_params_t& p) { p.lambda_max = p.lambda_min; }},
        {"lambda_max < 0.5", [](abs_slipref_params_t& p) { p.lambda_max = 0.5f; }},
        {"lambda_init >= lambda_min", [](abs_slipref_params_t& p) { p.lambda_init = 0.5f * p.lambda_min; }},
        {"lambda_init <= lambda_max", [](abs_slipref_params_t& p) { p.lambda_init = p.lambda_max + 0.001f; }},
        {"k_b > 0", [](abs_slipref_params_t& p) { p.k_b = 0.0f; }},
        {"k_b < 0.2", [](abs_slipref_params_t& p) { p.k_b = 0.2f; }},
        {"search_gain >= 0", [](abs_slipref_params_t& p) { p.search_gain = -1.0f; }},
        {"search_rate_max > 0", [](abs_slipref_params_t& p) { p.search_rate_max = 0.0f; }},
        {"filter_wn > 0", [](abs_slipref_params_t& p) { p.filter_wn = 0.0f; }},
        {"dither_amp >= 0", [](abs_slipref_params_t& p) { p.dither_amp = -0.001f; }},
        {"dither_amp < k_b / 2", [](abs_slipref_params_t& p) { p.dither_amp = 0.5f * p.k_b; }},
        {"dither_hz >= 0", [](abs_slipref_params_t& p) { p.dither_hz = -1.0f; }},
        {"meas_tau_s >= 0", [](abs_slipref_params_t& p) { p.meas_tau_s = -1.0f; }},
        {"highpass_tau_s > 0", [](abs_slipref_params_t& p) { p.highpass_tau_s = 0.0f; }},
        {"demod_tau_s > 0", [](abs_slipref_params_t& p) { p.demod_tau_s = 0.0f; }},
        {"min_excitation > 0", [](abs_slipref_params_t& p) { p.min_excitation = 0.0f; }},
        {"mu_tau_s >= 0", [](abs_slipref_params_t& p) { p.mu_tau_s = -1.0f; }},
        {"settle_s >= 0", [](abs_slipref_params_t& p) { p.settle_s = -1.0f; }},
        {"wheel_inertia > 0", [](abs_slipref_params_t& p) { p.wheel_inertia = 0.0f; }},
        {"wheel_radius_m > 0", [](abs_slipref_params_t& p) { p.wheel_radius_m = 0.0f; }},
        {"kb > 0", [](abs_slipref_params_t& p) { p.kb = 0.0f; }},
    };
    for (const Case& c : cases) {
        abs_slipref_params_t bad = ok;
        c.breaks(bad);
        EXPECT_FALSE(abs_slipref_init(&s, &bad)) << c.what;
    }
    EXPECT_TRUE(abs_slipref_init(&s, &ok));
}
