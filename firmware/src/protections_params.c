/*
 * The protections' parameters, their defaults and their validation, and the
 * protections' initialisation (protections.h). Boot-time code (and a BCU
 * restart's), apart from protections.c: the C28x build
 * keeps it in flash with the other initialisation (bcu_params.c), out of the
 * RAM the period runs from (docs/dsp.md, "Code and data size").
 */
#include "abs/protections.h"

void abs_prot_default_params(abs_prot_params_t *p)
{
    p->spinup_speed_mps = 15.0f;
    p->spinup_ratio = 0.7f;
    p->wow_delay_s = 3.0f;
    p->airborne_rearm_s = 0.5f;

    p->lock_min_speed_mps = 4.0f; /* the BCU's hand-over speed (abs_bcu_init lowers it to a lower one) */
    p->lock_ratio = 0.3f;
    p->lock_partner_ratio = 0.3f;
    p->lock_release_ratio = 0.8f;
    p->lock_confirm_periods = 3u;

    /* rim speed 140 m/s at R_g = 0.35 m; braking decelerates a wheel by at most
     * about (K_b P_max + mu R N) / J = 16 000 rad/s^2, spin-up is slower */
    p->wheel_speed_max_radps = 400.0f;
    p->wheel_accel_max_radps2 = 30000.0f;
    p->ref_decel_mps2 = 12.0f; /* above any braked deceleration of the aircraft (mu <= 1.2) */
    p->ground_speed_max_mps = 120.0f;
    p->ground_accel_max_mps2 = 30.0f;
    p->ground_noise_mps = 1.0f; /* 7 sigma of the difference of two readings with 0.1 m/s rms noise */
    /* the EMA moves at most c_b L_0 w_max / (2 pi) = 1.6e8 Pa/s */
    p->pressure_max_pa = 11.0e6f;
    p->pressure_rate_max_pa_s = 4.0e8f;
    p->reseed_periods = 100u;
    p->recover_periods = 20u;
    /* a wheel is never faster than the aircraft: 2 % of the speed (a tyre's
     * rolling radius) and 1 m/s (10 sigma of the ground speed's noise) over
     * it for 10 periods is a reading high, or the ground speed low */
    p->overspeed_ratio = 1.02f;
    p->overspeed_margin_mps = 1.0f;
    p->overspeed_confirm_periods = 10u;
    p->release_timeout_s = 1.0f;
    /* a rolling wheel's speed follows the aircraft's: while the aircraft
     * slows by 0.3 m/s it changes by about 0.3 (1 - slip) / R = 0.77 rad/s,
     * 15 steps of a coarse 0.05 rad/s quantiser (the frame's is 0.01), at any
     * deceleration. A reading that repeats bit for bit meanwhile, for at
     * least 30 periods (so that the ground speed's 0.1 m/s rms noise in one
     * reading cannot fake the 0.3 m/s, and more than the 20 periods a held
     * value lasts before its bank times out), is stuck */
    p->frozen_confirm_periods = 30u;
    p->frozen_dv_mps = 0.3f;
    /* a locked wheel spins up within about 0.1 s on dry, 0.2 s on ice */
    p->sensor_release_s = 0.3f;

    /* the reading, corrected on 0.25 s, may fall 20 % and 1 m/s^2 slower than
     * the brakes imply (the BCU's mass and brake gain, the drag and thrust it
     * does not model): a reading frozen under braking is 0.2 s from it */
    p->obs_tau_s = 0.25f;
    p->obs_decel_rel = 0.2f;
    p->obs_decel_abs_mps2 = 1.0f;

    p->track_error_pa = 1.0e6f;
    p->track_timeout_s = 0.3f;
    /* the EMAC's motor: its speed follows a command on 5 ms (SPEC section 2, tau_m) */
    p->track_lag_s = 0.005f;
}

bool abs_prot_params_valid(const abs_prot_params_t *p)
{
    return (p->spinup_speed_mps >= 0.0f) && (p->spinup_ratio >= 0.0f) && (p->spinup_ratio <= 1.0f) &&
           (p->wow_delay_s >= 0.0f) && (p->airborne_rearm_s >= 0.0f) &&
           (p->lock_min_speed_mps >= 0.0f) && (p->lock_ratio >= 0.0f) &&
           (p->lock_release_ratio > p->lock_ratio) && (p->lock_release_ratio <= 1.0f) &&
           (p->lock_partner_ratio >= 0.0f) && (p->lock_partner_ratio < 1.0f) &&
           (p->lock_confirm_periods >= 1u) &&
           (p->wheel_speed_max_radps > 0.0f) && (p->wheel_accel_max_radps2 > 0.0f) &&
           (p->ground_speed_max_mps > 0.0f) && (p->ground_accel_max_mps2 > 0.0f) &&
           (p->ground_noise_mps >= 0.0f) &&
           (p->ref_decel_mps2 > 0.0f) &&
           (p->pressure_max_pa > 0.0f) && (p->pressure_rate_max_pa_s > 0.0f) &&
           (p->reseed_periods >= 1u) && (p->overspeed_ratio >= 1.0f) &&
           (p->obs_tau_s >= 0.05f) && (p->obs_tau_s <= 5.0f) && (p->obs_decel_rel >= 0.0f) &&
           (p->obs_decel_rel <= 1.0f) && (p->obs_decel_abs_mps2 >= 0.0f) &&
           (p->overspeed_margin_mps >= 0.0f) && (p->overspeed_confirm_periods >= 1u) &&
           (p->release_timeout_s > 0.0f) && (p->frozen_confirm_periods >= 1u) &&
           (p->frozen_dv_mps >= 0.0f) &&
           (p->sensor_release_s >= 0.0f) && (p->sensor_release_s <= 2.0f) &&
           (p->track_error_pa > 0.0f) && (p->track_timeout_s > 0.0f) &&
           (p->track_lag_s >= 0.0f) && (p->track_lag_s <= 0.1f);
}

static void signal_reset(abs_prot_signal_t *g)
{
    g->last_good = 0.0f;
    g->age = 0u;
    g->have = false;
    g->bad_countdown = 0u;
}

/* A wheel's signal checks, lock and spin-up state, the pair of brakes it
 * belongs to and its brake at rest. */
static void wheel_checks_reset(abs_prot_t *s, uint16_t k)
{
    signal_reset(&s->wheel[k]);
    signal_reset(&s->pressure[k]);
    s->spun[k] = false;
    s->lock_count[k] = 0u;
    s->released[k] = false;
    s->release_time_s[k] = 0.0f;
    s->over_count[k] = 0u;
    s->noslip_count[k] = 0u;
    s->pair_since[k] = ABS_PROT_PAIR_UNSEEN;
    s->pair_hi_pa[k] = 0.0f;
    s->pair_count[k] = 0u;
    s->rest_pa[k] = 0.0f;
    s->rest_on[k] = false;
}

/* A wheel's tyre force tracking (tyre_track, tyre_exceeded). */
static void tyre_reset(abs_prot_t *s, uint16_t k)
{
    s->ty_wf[k] = 0.0f;
    s->ty_pf[k] = 0.0f;
    s->ty_pa[k] = 0.0f;
    s->ty_hold_pa[k] = 0.0f;
    s->ty_own_pa[k] = 0.0f;
    s->ty_mark_pa[k] = 0.0f;
    s->ty_risen[k] = 0u;
    s->ty_stood_pa[k] = 0.0f;
    s->ty_jumped[k] = 0u;
    s->ty_spun[k] = 0u;
    s->ty_agree[k] = 0u;
    s->ty_n[k] = 0u;
    s->ty_age[k] = 0u;
    s->ty_seen[k] = 0u;
    s->ty_cusum[k] = 0.0f;
}

/* A wheel's condemned speed reading and its readmission watch, its frozen
 * reading check, its fault release and its actuator check. */
static void wheel_faults_reset(abs_prot_t *s, uint16_t k)
{
    s->wheel_bad[k] = false;
    s->wheel_stepped[k] = 0u;
    s->ra_armed[k] = false;
    s->ra_moved[k] = false;
    s->ra_r0_mps[k] = 0.0f;
    s->ra_vw_mps[k] = 0.0f;
    s->ra_rw_mps[k] = 0.0f;
    s->ra_count[k] = 0u;
    s->ra_left[k] = ABS_PROT_READMITS;
    s->frozen_last[k] = -1.0f;
    s->frozen_v[k] = 0.0f;
    s->frozen_count[k] = 0u;
    s->fault_release[k] = 0u;
    s->track_time_s[k] = 0.0f;
    s->track_ref_pa[k] = 0.0f;
    s->limited_s[k] = 0.0f;
}

/* The wheel-based speed, the ground speed's observer and the brakes' balance
 * against the aircraft's deceleration (brakes_reach_ground): their scalars. */
static void observer_balance_reset(abs_prot_t *s)
{
    s->v_wheels_mps = 0.0f;
    s->v_obs_mps = 0.0f;
    s->obs_on = false;
    s->obs_e_mps = 0.0f;
    s->obs_coast = 0u;
    s->obs_settle = 0u;
    s->bg_on = false;
    s->bg_settle = 0u;
    s->bg_vf_mps = 0.0f;
    s->bg_net_mps2 = 0.0f;
    s->bg_pred_mps2 = 0.0f;
    s->bg_learnt = 0u;
    s->bg_cusum_mps = 0.0f;
    s->bg_set = 0u;
    s->bg_v0_mps = 0.0f;
}

/* A wheel's part of the observer and of the brakes' balance, and its
 * snapshots (wheels_follow, wheel_stands). */
static void wheel_snapshots_reset(abs_prot_t *s, uint16_t k)
{
    uint16_t j;
    s->obs_w_prev[k] = 0.0f;
    s->bg_rf_mps[k] = 0.0f;
    s->bg_r0_mps[k] = 0.0f;
    s->bg_p0_pa[k] = 0.0f;
    s->bg_rmin_mps[k] = 0.0f;
    s->bg_rmax_mps[k] = 0.0f;
    for (j = 0u; j < 2u; ++j) {
        s->sn_rim_mps[j][k] = 0.0f;
        s->sn_rmin_mps[j][k] = 0.0f;
        s->sn_rmax_mps[j][k] = 0.0f;
        s->sn_p_pa[j][k] = 0.0f;
        s->sn_pmin_pa[j][k] = 0.0f;
        s->sn_xs_pa[j][k] = 0.0f;
        s->sn_ps_pa[j][k] = 0.0f;
    }
    s->sn_xf_pa[k] = 0.0f;
    s->sn_pf_pa[k] = 0.0f;
    s->sn_rf_mps[k] = 0.0f;
}

/* The snapshots' ground speed and count, and the wait on wheels_follow. */
static void snapshots_reset(abs_prot_t *s)
{
    s->sn_have = 0u;
    s->sn_vf_mps = 0.0f;
    s->fw_deferred = false;
    s->fw_wait = 0u;
    s->sn_v_mps[0] = 0.0f;
    s->sn_v_mps[1] = 0.0f;
}

/* The ground speed's checks, the weight on wheels and the airborne time,
 * and the thin-slip count. */
static void ground_reset(abs_prot_t *s)
{
    signal_reset(&s->ground);
    s->wow_time_s = 0.0f;
    s->airborne_time_s = 0.0f;
    s->rolling = false;
    s->ground_bad = 0u;
    s->ground_last = -1.0f;
    s->ground_same = false;
    s->ground_frozen_once = false;
    s->ground_slip0 = 0.0f;
    s->ground_repeat = 0u;
    s->thin_count = 0u;
    s->thin_v_mps = 0.0f;
}

void abs_prot_reset(abs_prot_t *s)
{
    uint16_t k;
    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        wheel_checks_reset(s, k);
        tyre_reset(s, k);
        wheel_faults_reset(s, k);
    }
    observer_balance_reset(s);
    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        wheel_snapshots_reset(s, k);
    }
    snapshots_reset(s);
    ground_reset(s);
}

void abs_prot_init(abs_prot_t *s)
{
    abs_prot_reset(s);
    s->implausible_samples = 0u;
    s->lock_releases = 0u;
}
