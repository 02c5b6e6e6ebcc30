/*
 * The protections' parameters: their defaults and their validation
 * (protections.h). Boot-time code, apart from protections.c: the C28x build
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
