// BLF slip loop + CSMC pressure loop against a small nominal single-wheel model
// written here (system (12) with f_1 from the nominal physics at a frozen speed).
#include <gtest/gtest.h>
#include <cmath>
#include <limits>
extern "C" {
#include "abs/bcu.h"
#include "abs/abs_math.h"
#include "abs/slip_blf.h"
#include "abs/pressure_csmc.h"
#include "abs/tyre_nominal.h"
}

namespace {

// Nominal single-wheel model in the coordinates of eq. (12).
struct NominalWheel {
    float v = 60.0f;          // m/s, frozen
    float ax = -7.0f;         // m/s^2
    float r = 0.35f, j = 3.0f, bw = 0.5f, kb = 2.5e-3f, n = 45000.0f;
    abs_tyre_t tyre{};
    NominalWheel() { abs_tyre_params_t p = abs_tyre_dry_asphalt(); abs_tyre_init(&tyre, &p); }
    float g1() const { return kb * r / (j * v); }
    float f1(float lambda) const {
        float w = v * (1.0f - lambda) / r;
        return ((1.0f - lambda) * ax - (r / j) * (r * abs_tyre_mu(&tyre, lambda) * n - bw * w)) / v;
    }
};

struct Loop {
    NominalWheel m;
    abs_bcu_params_t bp{};
    abs_slip_blf_t blf{};
    abs_csmc_t csmc{};
    float g2 = 0.0f;
    float lambda = 0.0f, p = 0.0f;
    float d1 = 0.0f, d2 = 0.0f;  // injected lumped disturbances
    float lambda_d = 0.12f, kb = 0.05f;
    // last step's signals
    abs_slip_output_t so{};
    abs_pressure_output_t po{};

    // exact_derivative: dx_2d/dt by a plain difference, as the proof of eq. (34)
    // assumes; the firmware default filters it (docs/control-law.md).
    explicit Loop(bool exact_derivative = false) {
        abs_bcu_default_params(&bp, ABS_ALG_NSMC);
        if (exact_derivative) bp.csmc.dx2d_tau = 0.0f;
        g2 = bp.model.cb * bp.model.l0 / (2.0f * ABS_PI_F);
        bp.csmc.g2 = g2;
        bp.csmc.u_max = 1.0e9f;  // the nominal system has no actuator limit
        EXPECT_TRUE(abs_slip_blf_init(&blf, &bp.blf));
        EXPECT_TRUE(abs_csmc_init(&csmc, &bp.csmc));
    }
    // One step of dt: controller then exact-model Euler integration.
    void step(float dt) {
        abs_slip_input_t si{};
        si.lambda = lambda;
        si.lambda_ref = lambda_d;
        si.dlambda_ref = 0.0f;
        si.k_b = kb;
        si.f1 = m.f1(lambda);
        si.g1 = m.g1();
        so = abs_slip_blf_step(&blf, &si, dt);
        abs_pressure_input_t pi{};
        pi.x2d = so.x2d;  // unclamped: the nominal system has no pressure limit
        pi.pressure = p;
        pi.g1 = si.g1;
        pi.z = so.z;
        po = abs_csmc_step(&csmc, &pi, dt);
        float dl = m.f1(lambda) + m.g1() * p + d1;
        float dp = g2 * po.u + d2;
        lambda += dl * dt;
        p += dp * dt;
    }
    // V_2 of eq. (33) with the true (constant) disturbances.
    // V_2 of (33), every term with its own weight and unit, as the proof has it:
    // 0.5 (S_g^2 + S_c^2) + d2~^2 / (2 r_2) + V_1, V_1 = BLF(e_1) + d1~^2 / (2 r_1).
    // In double: the pressure part (Pa^2) is some 1e12 times the slip part.
    double lyapunov_v2() const {
        const double e1 = double(lambda_d) - double(lambda);
        const double e2 = double(so.x2d) - double(p);
        const double c = bp.csmc.c, I = csmc.integral;
        const double sg = e2 + c * I, sc = e2 - c * I;
        const double d1t = double(d1) - double(blf.d1_hat), d2t = double(d2) - double(csmc.d2_hat);
        const double v1 = double(abs_blf_value(float(e1), kb, bp.blf.barrier_guard)) + 0.5 * d1t * d1t / bp.blf.r1;
        return 0.5 * (sg * sg + sc * sc) + 0.5 * d2t * d2t / bp.csmc.r2 + v1;
    }
    double lyapunov_v1() const {
        const double d1t = double(d1) - double(blf.d1_hat);
        return double(abs_blf_value(lambda_d - lambda, kb, bp.blf.barrier_guard)) + 0.5 * d1t * d1t / bp.blf.r1;
    }
};

}  // namespace

TEST(BlfSlipLoop, KeepsErrorInsideBarrierFromAdmissibleStarts) {
    for (float e0 : {-0.045f, -0.02f, 0.0f, 0.02f, 0.045f}) {
        Loop L;
        L.lambda = L.lambda_d - e0;
        // start the pressure at the value that balances the nominal slip dynamics
        L.p = -L.m.f1(L.lambda) / L.m.g1();
        float worst = 0.0f;
        for (int k = 0; k < 20000; ++k) {  // 2 s at 0.1 ms
            L.step(1e-4f);
            worst = std::max(worst, std::fabs(L.lambda_d - L.lambda));
            ASSERT_TRUE(std::isfinite(L.lambda) && std::isfinite(L.p));
        }
        EXPECT_LT(worst, L.kb) << "e0=" << e0;
        EXPECT_LT(std::fabs(L.lambda_d - L.lambda), 1e-3f) << "e0=" << e0;
    }
}

TEST(Guards, PressureLawsPassANanOnToTheirGuard) {
    // a NaN must not be saturated into a silent full release (issue 12, finding 6)
    abs_bcu_params_t bp;
    abs_bcu_default_params(&bp, ABS_ALG_NSMCR);
    abs_bcu_t b;
    ASSERT_TRUE(abs_bcu_init(&b, &bp));
    abs_pressure_input_t in{};
    in.x2d = 5e6f;
    in.pressure = std::nanf("");
    abs_pressure_output_t o = abs_csmc_step(&b.ch[0].csmc, &in, 1e-3f);
    EXPECT_TRUE(std::isnan(o.u));
    in.pressure = 1e30f;  // finite but huge: saturates, its direction is known
    abs_csmc_reset(&b.ch[0].csmc);
    o = abs_csmc_step(&b.ch[0].csmc, &in, 1e-3f);
    EXPECT_TRUE(std::isfinite(o.u));
}

TEST(BlfSlipLoop, LyapunovV2DoesNotIncreaseWithoutDisturbance) {
    Loop L(true);
    L.lambda = 0.10f;
    L.p = -L.m.f1(L.lambda) / L.m.g1();
    L.step(1e-5f);  // prime the dx2d difference
    L.step(1e-5f);
    L.d2 = 0.0f;
    L.csmc.d2_hat = 2.0e6f;  // an estimate away from the (zero) disturbance: its term is in V_2
    double v_prev = L.lyapunov_v2();
    const double v_start = v_prev;
    const double v1_start = L.lyapunov_v1();
    int increases = 0;
    for (int k = 0; k < 100000; ++k) {  // 1 s at 10 us
        L.step(1e-5f);
        const double v = L.lyapunov_v2();
        if (v > v_prev * (1.0 + 1e-9) + 1e-12) ++increases;
        v_prev = v;
    }
    EXPECT_EQ(increases, 0);
    EXPECT_LT(v_prev, v_start);
    EXPECT_LT(L.lyapunov_v1(), 0.01 * v1_start);  // the slip part converges too
}

TEST(Adaptation, EstimatesConvergeToConstantDisturbances) {
    Loop L;
    L.d1 = 3.0f;       // 1/s on the slip rate
    L.d2 = -4.0e6f;    // Pa/s on the pressure rate (e.g. a leak / motor-speed offset)
    L.lambda = 0.11f;
    L.p = -L.m.f1(L.lambda) / L.m.g1();
    for (int k = 0; k < 200000; ++k) L.step(1e-4f);  // 20 s
    EXPECT_NEAR(L.blf.d1_hat, L.d1, 0.05f * std::fabs(L.d1));
    // CSMC's c^2 I and d2_hat both integrate e_2; the split at rest is
    // 2 r2 / (2 r2 + c^2) (docs/control-law.md), 96 % with the default gains.
    float share = 2.0f * L.bp.csmc.r2 / (2.0f * L.bp.csmc.r2 + L.bp.csmc.c * L.bp.csmc.c);
    EXPECT_GT(share, 0.9f);
    EXPECT_NEAR(L.csmc.d2_hat, share * L.d2, 0.02f * std::fabs(L.d2));
    EXPECT_NEAR(L.lambda, L.lambda_d, 1e-3f);
}

TEST(Adaptation, ProjectionHoldsEstimatesInsideBounds) {
    Loop L;
    L.d1 = 500.0f;      // far beyond d1_max
    L.d2 = 5.0e8f;      // far beyond d2_max
    L.lambda = 0.11f;
    for (int k = 0; k < 20000; ++k) L.step(1e-4f);
    EXPECT_LE(L.blf.d1_hat, L.bp.blf.d1_max);
    EXPECT_GE(L.blf.d1_hat, L.bp.blf.d1_min);
    EXPECT_LE(L.csmc.d2_hat, L.bp.csmc.d2_max);
    EXPECT_GE(L.csmc.d2_hat, L.bp.csmc.d2_min);
}

TEST(Guards, BarrierGradientFiniteAtAndBeyondTheBarrier) {
    const float kb = 0.05f, guard = 0.02f;
    for (float e : {0.05f, -0.05f, 0.0499999f, 0.2f, -0.9f, 1e30f, -1e30f}) {
        float z = abs_blf_gradient(e, kb, guard);
        EXPECT_TRUE(std::isfinite(z)) << e;
        EXPECT_EQ(std::signbit(z), std::signbit(e)) << "sign must not flip outside the barrier, e=" << e;
        EXPECT_TRUE(std::isfinite(abs_blf_value(e, kb, guard)));
    }
    EXPECT_FLOAT_EQ(abs_blf_gradient(0.01f, 0.0f, guard), 0.0f);  // degenerate barrier
    // a barrier so narrow that kb * kb underflows to 0: no barrier, not inf or NaN
    EXPECT_FLOAT_EQ(abs_blf_gradient(1.0e-30f, 1.0e-30f, guard), 0.0f);
    EXPECT_FLOAT_EQ(abs_blf_value(1.0e-30f, 1.0e-30f, guard), 0.0f);
    EXPECT_TRUE(std::isfinite(abs_blf_gradient(1.0e-6f, ABS_BLF_KB_MIN, guard)));
    EXPECT_TRUE(std::isfinite(abs_blf_value(1.0e-6f, ABS_BLF_KB_MIN, guard)));
}

// The gradient's denominator floor k_b^2 guard (what Frama-C Eva needs to see
// it finite) never acts on a guard abs_slip_blf_init accepts: at the clamp and
// inside it the gradient is the plain e / (k_b^2 - e^2), bit for bit, and it
// is finite at the smallest barrier with the smallest guard.
TEST(Guards, BarrierGradientFloorNeverActsOnAnAcceptedGuard) {
    for (float guard : {ABS_BLF_GUARD_MIN, 0.001f, 0.02f, 0.5f, 0.999f}) {
        for (float kb : {ABS_BLF_KB_MIN, 1.0e-3f, 0.03f, 0.05f, 0.19f}) {
            const float lim = (1.0f - guard) * kb;
            for (float e : {lim, -lim, 0.5f * lim, 1.0e-3f * kb, 0.0f, 2.0f * kb}) {
                const float ec = std::fmin(std::fmax(e, -lim), lim);
                const float plain = ec / ((kb * kb) - (ec * ec));
                const float z = abs_blf_gradient(e, kb, guard);
                EXPECT_TRUE(std::isfinite(z)) << "guard " << guard << " kb " << kb << " e " << e;
                EXPECT_EQ(z, plain) << "guard " << guard << " kb " << kb << " e " << e;
            }
        }
    }
}

TEST(Guards, SlipLawFiniteWithZeroInputGain) {
    abs_bcu_params_t bp;
    abs_bcu_default_params(&bp, ABS_ALG_NSMCR);
    abs_slip_blf_t blf;
    ASSERT_TRUE(abs_slip_blf_init(&blf, &bp.blf));
    abs_slip_input_t si{0.2f, 0.12f, 0.0f, 0.05f, -30.0f, 0.0f};
    abs_slip_output_t so = abs_slip_blf_step(&blf, &si, 1e-3f);
    EXPECT_TRUE(std::isfinite(so.x2d));
    EXPECT_TRUE(std::isfinite(blf.d1_hat));
}

TEST(Guards, CsmcOutputClampedAndFiniteForHugeErrors) {
    abs_bcu_params_t bp;
    abs_bcu_default_params(&bp, ABS_ALG_NSMCR);
    bp.csmc.g2 = 159154.9f;
    bp.csmc.u_max = 1000.0f;
    abs_csmc_t c;
    ASSERT_TRUE(abs_csmc_init(&c, &bp.csmc));
    for (float x2d : {1e12f, -1e12f, 0.0f, 3.0e38f}) {
        abs_pressure_input_t pi{x2d, 5e6f, 1e-6f, 1e4f};
        abs_pressure_output_t po = abs_csmc_step(&c, &pi, 1e-3f);
        EXPECT_TRUE(std::isfinite(po.u));
        EXPECT_LE(std::fabs(po.u), 1000.0f);
    }
}

TEST(Csmc, AntiWindupFreezesIntegralWhileSaturated) {
    abs_bcu_params_t bp;
    abs_bcu_default_params(&bp, ABS_ALG_NSMC);
    bp.csmc.g2 = 159154.9f;
    bp.csmc.u_max = 1000.0f;
    abs_csmc_t c;
    ASSERT_TRUE(abs_csmc_init(&c, &bp.csmc));
    abs_pressure_input_t pi{9e6f, 0.0f, 0.0f, 0.0f};  // large positive error: u saturates high
    for (int k = 0; k < 1000; ++k) {
        abs_pressure_output_t po = abs_csmc_step(&c, &pi, 1e-3f);
        EXPECT_TRUE(po.saturated);
    }
    EXPECT_FLOAT_EQ(c.integral, 0.0f);
    EXPECT_FLOAT_EQ(c.d2_hat, 0.0f);
}

TEST(TyreNominal, BurckhardtPeaksMatchSpec) {
    abs_tyre_t t;
    abs_tyre_params_t dry = abs_tyre_dry_asphalt(), wet = abs_tyre_wet_asphalt(), ice = abs_tyre_ice();
    ASSERT_TRUE(abs_tyre_init(&t, &dry));
    EXPECT_NEAR(t.mu_peak, 1.170f, 0.002f);
    EXPECT_NEAR(t.lambda_peak, 0.170f, 0.002f);
    ASSERT_TRUE(abs_tyre_init(&t, &wet));
    EXPECT_NEAR(t.mu_peak, 0.801f, 0.002f);
    EXPECT_NEAR(t.lambda_peak, 0.131f, 0.002f);
    ASSERT_TRUE(abs_tyre_init(&t, &ice));
    EXPECT_NEAR(t.mu_peak, 0.05f, 1e-4f);
    EXPECT_NEAR(abs_tyre_mu(&t, -0.1f), -abs_tyre_mu(&t, 0.1f), 1e-7f);  // odd extension
}

TEST(TyreNominal, PacejkaAndNonFiniteCoefficients) {
    abs_tyre_params_t p{};
    p.kind = ABS_TYRE_PACEJKA;
    p.B = 10.0f; p.C = 1.9f; p.D = 1.0f; p.E = 0.97f;
    abs_tyre_t t;
    ASSERT_TRUE(abs_tyre_init(&t, &p));
    EXPECT_NEAR(t.mu_peak, 1.0f, 0.01f);
    EXPECT_GT(t.lambda_peak, 0.05f);
    EXPECT_LT(t.lambda_peak, 0.5f);
    p.D = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(abs_tyre_init(&t, &p));
    EXPECT_FLOAT_EQ(abs_tyre_mu(&t, 0.1f), 0.0f);
}

// The comparison laws' anti-windup, decision by decision (MC/DC,
// docs/verification.md): the PID's integral stops only while the output
// is clamped at an end and the increment would push it further, and the QLF
// pressure loop's adaptation stops only while the command is clamped and the
// rate would wind it further; every other combination integrates.
TEST(AntiWindup, PidIntegratesUnlessClampedAndPushingFurther) {
    abs_pid_params_t pp{};
    pp.kp = 1.0e6f;
    pp.ki = 1.0e6f;
    pp.kd = 0.0f;
    pp.d_tau = 0.0f;
    pp.out_min = 0.0f;
    pp.out_max = 1.0e7f;
    struct Case {
        const char* what;
        float integral, e, out_max;
        bool integrates;
    };
    const Case cases[] = {
        {"clamped high, pushing up", 0.0f, 20.0f, 1.0e7f, false},
        {"clamped high, coming down", 1.0e7f, -0.001f, 5.0e6f, true},
        {"in range, pushing up", 0.0f, 1.0f, 1.0e7f, true},
        {"clamped low, pushing down", 0.0f, -1.0f, 1.0e7f, false},
        {"clamped low, coming up", -1.0e7f, 0.001f, 1.0e7f, true},
        {"in range, coming down", 5.0e6f, -0.001f, 1.0e7f, true},
    };
    for (const Case& c : cases) {
        abs_pid_t s;
        ASSERT_TRUE(abs_pid_init(&s, &pp));
        s.integral = c.integral;
        (void)abs_pid_step(&s, c.e, c.out_max, 0.001f);
        EXPECT_EQ(s.integral != c.integral, c.integrates) << c.what << ": integral " << s.integral;
    }
    // the derivative: from the second step on, and not over a period of 0
    abs_pid_t s;
    pp.kd = 1.0e3f;
    ASSERT_TRUE(abs_pid_init(&s, &pp));
    (void)abs_pid_step(&s, 0.0f, 1.0e7f, 0.001f);
    (void)abs_pid_step(&s, 0.1f, 1.0e7f, 0.001f);
    EXPECT_GT(s.d_filt, 0.0f);
    (void)abs_pid_step(&s, 0.2f, 1.0e7f, 0.0f);
    EXPECT_EQ(s.d_filt, 0.0f);
}

TEST(AntiWindup, QlfPressureAdaptsUnlessClampedAndWindingFurther) {
    abs_bcu_params_t d;
    abs_bcu_default_params(&d, ABS_ALG_QLF);
    abs_pressure_bs_params_t bp = d.bs;
    bp.g2 = 159.15f;
    bp.u_max = 10.0f;  // a small limit: every case below but the last is clamped
    bp.d2_min = -1.0e9f;
    bp.d2_max = 1.0e9f;
    struct Case {
        const char* what;
        float e2, g1z;
        bool adapts;
    };
    const Case cases[] = {
        {"clamped up, winding up", 1.0e6f, 0.0f, false},
        {"clamped up, unwinding", -1.0f, 1.0e9f, true},
        {"clamped down, winding down", -1.0e6f, 0.0f, false},
        {"clamped down, unwinding", 1.0f, -1.0e9f, true},
        {"not clamped", 1.0f, 0.0f, true},
    };
    for (const Case& c : cases) {
        abs_pressure_bs_t s;
        ASSERT_TRUE(abs_pressure_bs_init(&s, &bp));
        abs_pressure_input_t in{};
        in.x2d = 5.0e6f + c.e2;
        in.pressure = 5.0e6f;
        in.g1 = 1.0f;
        in.z = c.g1z;
        s.x2d_prev = in.x2d;  // no derivative of x_2d in the first step
        s.primed = true;
        const abs_pressure_output_t out = abs_pressure_bs_step(&s, &in, 0.001f);
        EXPECT_EQ(s.d2_hat != 0.0f, c.adapts) << c.what << ": d2_hat " << s.d2_hat << ", u " << out.u;
    }
}

TEST(Guards, TyreInitRefusesEachNonFiniteCoefficientOnItsOwn) {
    const abs_tyre_params_t dry = abs_tyre_dry_asphalt();
    abs_tyre_t t;
    ASSERT_TRUE(abs_tyre_init(&t, &dry));
    float abs_tyre_params_t::*fields[] = {&abs_tyre_params_t::c1, &abs_tyre_params_t::c2, &abs_tyre_params_t::c3,
                                          &abs_tyre_params_t::B,  &abs_tyre_params_t::C,  &abs_tyre_params_t::D,
                                          &abs_tyre_params_t::E};
    for (auto f : fields) {
        abs_tyre_params_t p = dry;
        p.*f = std::numeric_limits<float>::quiet_NaN();
        EXPECT_FALSE(abs_tyre_init(&t, &p));
        p.*f = std::numeric_limits<float>::infinity();
        EXPECT_FALSE(abs_tyre_init(&t, &p));
    }
}

// The derivative of x_2d the pressure laws feed forward (abs_dx2d_update):
// a plain difference with tau 0 from the second sample on, and none over a
// period of 0 (it would divide by it): 0, the sample kept for the next one.
TEST(PressureLaw, TheDerivativeOfTheDesiredPressureNeedsAPeriodLongerThanZero) {
    float prev = 0.0f, dx = 0.0f;
    bool primed = false;
    EXPECT_EQ(abs_dx2d_update(&prev, &dx, &primed, 1.0e6f, 0.0f, 1e-3f), 0.0f);  // the first sample
    EXPECT_TRUE(primed);
    EXPECT_FLOAT_EQ(abs_dx2d_update(&prev, &dx, &primed, 2.0e6f, 0.0f, 1e-3f), 1.0e9f);
    EXPECT_EQ(abs_dx2d_update(&prev, &dx, &primed, 3.0e6f, 0.0f, 0.0f), 0.0f);  // no period: no derivative
    EXPECT_EQ(prev, 3.0e6f);
    EXPECT_FLOAT_EQ(abs_dx2d_update(&prev, &dx, &primed, 3.5e6f, 0.0f, 1e-3f), 0.5e9f);
}

// The QLF pressure loop (abs_pressure_bs_step) as the CSMC above: a NaN is not
// saturated into a full-speed command of either sign, it reaches the BCU's
// guard (which resets the laws); a NaN command winds neither way, so the
// adaptation's stop for a clamp does not apply to it.
TEST(Guards, QlfPressureLawPassesANanOnToItsGuard) {
    abs_bcu_params_t bp;
    abs_bcu_default_params(&bp, ABS_ALG_QLF);
    abs_bcu_t b;
    ASSERT_TRUE(abs_bcu_init(&b, &bp));
    abs_pressure_input_t in{};
    in.x2d = 5e6f;
    in.pressure = std::nanf("");
    abs_pressure_output_t o = abs_pressure_bs_step(&b.ch[0].bs, &in, 1e-3f);
    EXPECT_TRUE(std::isnan(o.u));
    EXPECT_TRUE(o.saturated);  // u is not a clamp of v: the guard's, not the limit's
    in.pressure = 1e30f;  // finite but huge: saturates down, its direction is known
    abs_pressure_bs_reset(&b.ch[0].bs);
    o = abs_pressure_bs_step(&b.ch[0].bs, &in, 1e-3f);
    EXPECT_FLOAT_EQ(o.u, -b.p.bs.u_max);
}
