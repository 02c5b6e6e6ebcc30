// Every firmware parameter is validated: one invalid field at a time (NaN for
// numbers, an out-of-range value for counts) makes abs_bcu_init refuse the set.
#include <gtest/gtest.h>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>
extern "C" {
#include "abs/bcu.h"
}

namespace {

using Mut = std::function<void(abs_bcu_params_t&)>;
struct Case {
    std::string name;
    Mut m;
};

#define NANF(field) Case{#field, [](abs_bcu_params_t& p) { p.field = NAN; }}
#define SET(field, v) Case{#field "=" #v, [](abs_bcu_params_t& p) { p.field = v; }}

std::vector<Case> cases() {
    return {
        SET(algorithm, ABS_ALG_COUNT), SET(n_wheels, 0), SET(n_wheels, 5),
        NANF(model.mass_kg), NANF(model.g_mps2), NANF(model.rho), NANF(model.a_m), NANF(model.b_m),
        NANF(model.hc_m), NANF(model.wheel_radius_m), NANF(model.wheel_inertia), NANF(model.wheel_damping),
        NANF(model.kb), NANF(model.cb), NANF(model.l0), NANF(model.tyre.c1),
        NANF(lambda_d), NANF(lambda_p), SET(lambda_p, 1.0f), NANF(onset_time_s), NANF(v_min_mps),
        NANF(escalate_d1_s), SET(escalate_d1_s, 0.0f),
        NANF(handover_speed_mps), NANF(handover_hyst_mps), NANF(handover_rate_pa_s), NANF(min_demand_pa),
        NANF(p_max_pa), NANF(u_max_radps), NANF(degraded_pressure_pa), NANF(ax_tau_s),
        NANF(blf.c1), NANF(blf.r1), NANF(blf.d1_min), NANF(blf.d1_max),
        NANF(qlf.c1), NANF(qlf.r1), NANF(qlf.d1_min), NANF(qlf.d1_max),
        NANF(csmc.c), NANF(csmc.eps1), NANF(csmc.eps2), NANF(csmc.phi), NANF(csmc.r2), NANF(csmc.d2_min),
        NANF(csmc.d2_max), NANF(csmc.dx2d_tau),
        NANF(bs.c2), NANF(bs.r2), NANF(bs.d2_min), NANF(bs.d2_max), NANF(bs.dx2d_tau),
        NANF(pi.kp), NANF(pi.ki), NANF(pid_servo.kp), NANF(pid_servo.ki),
        NANF(smc.c), NANF(smc.k), NANF(smc.dx2d_tau),
        NANF(pid.kp), NANF(pid.ki), NANF(pid.kd), NANF(pid.d_tau), NANF(pid.out_min),
        NANF(etm.zeta), NANF(etm.theta), NANF(etm.gamma), SET(etm.heartbeat_periods, 0),
        SET(etm.min_interval_periods, 0),
        SET(sensor_timeout_periods, 0), SET(fb_timeout_periods, 0), SET(demand_timeout_periods, 0),
        SET(status_every_periods, 0), SET(counter_max_delta, 0), SET(counter_max_delta, 15),
        NANF(prot.spinup_speed_mps), NANF(prot.spinup_ratio), SET(prot.spinup_ratio, 1.5f),
        NANF(prot.wow_delay_s), NANF(prot.airborne_rearm_s), NANF(prot.lock_min_speed_mps),
        NANF(prot.lock_ratio), NANF(prot.lock_release_ratio), SET(prot.lock_release_ratio, 1.5f),
        NANF(prot.lock_partner_ratio), SET(prot.lock_partner_ratio, 1.0f), SET(prot.lock_confirm_periods, 0),
        NANF(prot.wheel_speed_max_radps), NANF(prot.wheel_accel_max_radps2), NANF(prot.ground_speed_max_mps),
        NANF(prot.ground_accel_max_mps2), NANF(prot.ground_noise_mps), SET(prot.ground_noise_mps, -1.0f), NANF(prot.pressure_max_pa), NANF(prot.pressure_rate_max_pa_s),
        SET(prot.reseed_periods, 0), NANF(prot.overspeed_ratio), NANF(prot.overspeed_margin_mps),
        SET(prot.overspeed_confirm_periods, 0), NANF(prot.release_timeout_s), NANF(prot.track_error_pa),
        NANF(prot.track_timeout_s), NANF(prot.track_lag_s), SET(prot.track_lag_s, -1.0f), SET(prot.frozen_confirm_periods, 0), NANF(prot.sensor_release_s), NANF(prot.frozen_dv_mps),
        SET(prot.sensor_release_s, -0.1f), SET(prot.sensor_release_s, 2.5f),
        NANF(model.cx), NANF(model.sx_m2), SET(counter_max_jump, 0), SET(counter_max_jump, 15),
        SET(gap_hold_periods, 0), SET(sensor_timeout_periods, 1), SET(fb_timeout_periods, 1),
        NANF(prot.ref_decel_mps2), SET(prot.obs_tau_s, 0.01f), SET(prot.obs_tau_s, 6.0f),
        SET(prot.obs_decel_rel, -0.1f), SET(prot.obs_decel_rel, 1.5f), SET(prot.obs_decel_abs_mps2, -1.0f),
        SET(prot.track_lag_s, 0.2f),
        // the automatic reference's own bounds (abs_slipref_init, checked in configure)
        NANF(slipref.k_b), SET(slipref.lambda_max, 0.6f),
    };
}

TEST(ParamChecks, EveryInvalidFieldIsRefused) {
    for (int a = 0; a < ABS_ALG_COUNT; a += 3) {
        for (const Case& c : cases()) {
            abs_bcu_params_t p;
            abs_bcu_default_params(&p, (abs_algorithm_t)a);
            c.m(p);
            abs_bcu_t b;
            EXPECT_FALSE(abs_bcu_init(&b, &p)) << c.name;
            // a refused BCU reports it and runs the built-in set
            abs_can_frame_t out[4];
            (void)abs_bcu_step(&b, 1e-3f, out, 4);
            EXPECT_TRUE(b.fault_word & ABS_FAULT_CONFIG) << c.name;
        }
    }
}

// The automatic reference does not use the fixed one: lambda_d and lambda_p
// are not checked with it (and are with the fixed reference).
TEST(ParamChecks, TheFixedReferenceIsCheckedOnlyWhenItIsUsed) {
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_NSMCR);
    p.lambda_d = NAN;
    abs_bcu_t b;
    EXPECT_FALSE(abs_bcu_init(&b, &p));
    p.lambda_auto = true;
    EXPECT_TRUE(abs_bcu_init(&b, &p));
}

TEST(ParamChecks, DefaultsOfEveryAlgorithmAndWheelCountAreAccepted) {
    for (int a = 0; a < ABS_ALG_COUNT; ++a) {
        for (uint16_t n = 1; n <= 4; ++n) {
            abs_bcu_params_t p;
            abs_bcu_default_params(&p, (abs_algorithm_t)a);
            p.n_wheels = n;
            abs_bcu_t b;
            EXPECT_TRUE(abs_bcu_init(&b, &p));
        }
    }
}

// The screw's gain g2 = c_b L_0 / (2 pi) of two accepted factors can still
// overflow to infinity, which every law's init takes (g2 > 0): the BCU
// refuses it, and runs the built-in set on a finite gain.
TEST(ParamChecks, AScrewGainThatOverflowsIsRefused) {
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_NSMCR);
    p.model.cb = 1.0e30f;
    p.model.l0 = 1.0e30f;
    abs_bcu_t b;
    EXPECT_FALSE(abs_bcu_init(&b, &p));
    EXPECT_TRUE(std::isfinite(b.g2));
    EXPECT_GT(b.g2, 0.0f);
}

}  // namespace

// Each law's own check (firmware/src/laws_params.c), field by field: a valid
// set is taken, and each bound broken alone is refused. The fields the BCU
// copies in from its model (g2, u_max) and the ETM's mode cannot be broken
// through abs_bcu_params_t, so the laws' inits are called directly (MC/DC:
// every condition's own effect, docs/verification.md).
namespace laws {

template <typename P, typename S, typename Init>
void each_alone_refused(const char* law, const P& valid, Init init,
                        const std::vector<std::pair<std::string, std::function<void(P&)>>>& breaks) {
    S s;
    P p = valid;
    ASSERT_TRUE(init(&s, &p)) << law << ": the valid set";
    for (const auto& [name, brk] : breaks) {
        p = valid;
        brk(p);
        EXPECT_FALSE(init(&s, &p)) << law << ": " << name << " alone";
    }
}

#define BREAK(P, field, v) std::pair<std::string, std::function<void(P&)>>{#field "=" #v, [](P& q) { q.field = v; }}

TEST(ParamChecks, EveryLawRefusesEachBoundOnItsOwn) {
    abs_bcu_params_t d;
    abs_bcu_default_params(&d, ABS_ALG_NSMCR);
    const float g2 = 159.15f, u_max = 1000.0f;

    abs_pid_params_t pid = d.pid;
    pid.out_min = 0.0f;
    pid.out_max = 10.0e6f;
    each_alone_refused<abs_pid_params_t, abs_pid_t>("pid", pid, abs_pid_init,
        {BREAK(abs_pid_params_t, kp, -1.0f), BREAK(abs_pid_params_t, ki, -1.0f), BREAK(abs_pid_params_t, kd, -1.0f),
         BREAK(abs_pid_params_t, d_tau, -1.0f), BREAK(abs_pid_params_t, out_max, 0.0f)});
    each_alone_refused<abs_slip_qlf_params_t, abs_slip_qlf_t>("qlf", d.qlf, abs_slip_qlf_init,
        {BREAK(abs_slip_qlf_params_t, c1, 0.0f), BREAK(abs_slip_qlf_params_t, r1, -1.0f),
         BREAK(abs_slip_qlf_params_t, d1_min, 1.0f), BREAK(abs_slip_qlf_params_t, d1_max, -1.0f)});
    abs_pressure_bs_params_t bs = d.bs;
    bs.g2 = g2;
    bs.u_max = u_max;
    each_alone_refused<abs_pressure_bs_params_t, abs_pressure_bs_t>("bs", bs, abs_pressure_bs_init,
        {BREAK(abs_pressure_bs_params_t, c2, 0.0f), BREAK(abs_pressure_bs_params_t, r2, -1.0f),
         BREAK(abs_pressure_bs_params_t, d2_min, 1.0f), BREAK(abs_pressure_bs_params_t, d2_max, -1.0f),
         BREAK(abs_pressure_bs_params_t, g2, 0.0f), BREAK(abs_pressure_bs_params_t, u_max, 0.0f),
         BREAK(abs_pressure_bs_params_t, dx2d_tau, -1.0f)});
    abs_pressure_pi_params_t pi = d.pi;
    pi.g2 = g2;
    pi.u_max = u_max;
    each_alone_refused<abs_pressure_pi_params_t, abs_pressure_pi_t>("pi", pi, abs_pressure_pi_init,
        {BREAK(abs_pressure_pi_params_t, kp, 0.0f), BREAK(abs_pressure_pi_params_t, ki, -1.0f),
         BREAK(abs_pressure_pi_params_t, g2, 0.0f), BREAK(abs_pressure_pi_params_t, u_max, 0.0f)});
    abs_pressure_smc_params_t smc = d.smc;
    smc.g2 = g2;
    smc.u_max = u_max;
    each_alone_refused<abs_pressure_smc_params_t, abs_pressure_smc_t>("smc", smc, abs_pressure_smc_init,
        {BREAK(abs_pressure_smc_params_t, c, 0.0f), BREAK(abs_pressure_smc_params_t, k, -1.0f),
         BREAK(abs_pressure_smc_params_t, g2, 0.0f), BREAK(abs_pressure_smc_params_t, u_max, 0.0f),
         BREAK(abs_pressure_smc_params_t, dx2d_tau, -1.0f)});
    abs_csmc_params_t csmc = d.csmc;
    csmc.g2 = g2;
    csmc.u_max = u_max;
    each_alone_refused<abs_csmc_params_t, abs_csmc_t>("csmc", csmc, abs_csmc_init,
        {BREAK(abs_csmc_params_t, c, -1.0f), BREAK(abs_csmc_params_t, eps1, 0.0f),
         BREAK(abs_csmc_params_t, eps2, -1.0f), BREAK(abs_csmc_params_t, phi, 0.0f),
         BREAK(abs_csmc_params_t, r2, -1.0f), BREAK(abs_csmc_params_t, d2_min, 1.0f),
         BREAK(abs_csmc_params_t, d2_max, -1.0f), BREAK(abs_csmc_params_t, g2, 0.0f),
         BREAK(abs_csmc_params_t, u_max, 0.0f), BREAK(abs_csmc_params_t, dx2d_tau, -1.0f)});
    each_alone_refused<abs_slip_blf_params_t, abs_slip_blf_t>("blf", d.blf, abs_slip_blf_init,
        {BREAK(abs_slip_blf_params_t, c1, 0.0f), BREAK(abs_slip_blf_params_t, r1, -1.0f),
         BREAK(abs_slip_blf_params_t, d1_min, 1.0f), BREAK(abs_slip_blf_params_t, d1_max, -1.0f),
         BREAK(abs_slip_blf_params_t, barrier_guard, 0.0f),
         BREAK(abs_slip_blf_params_t, barrier_guard, 0.5f * ABS_BLF_GUARD_MIN),
         BREAK(abs_slip_blf_params_t, barrier_guard, 1.0f)});
    // the ETM: every mode it has is accepted, any other refused, each bound alone
    for (abs_etm_mode_t m : {ABS_ETM_NONE, ABS_ETM_FIXED, ABS_ETM_RELATIVE}) {
        abs_etm_params_t e = d.etm;
        e.mode = m;
        abs_etm_t s;
        EXPECT_TRUE(abs_etm_init(&s, &e)) << "etm mode " << int(m);
    }
    each_alone_refused<abs_etm_params_t, abs_etm_t>("etm", d.etm, abs_etm_init,
        {BREAK(abs_etm_params_t, heartbeat_periods, 0u), BREAK(abs_etm_params_t, min_interval_periods, 0u),
         BREAK(abs_etm_params_t, zeta, -1.0f), BREAK(abs_etm_params_t, theta, -1.0f),
         BREAK(abs_etm_params_t, gamma, -1.0f), BREAK(abs_etm_params_t, mode, (abs_etm_mode_t)7)});
}

#undef BREAK

}  // namespace laws
