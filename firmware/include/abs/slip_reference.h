/*
 * Runway-agnostic slip reference (lambda_d = "auto"): finds where the current
 * tyre-runway friction peaks from what the BCU measures and places lambda_d
 * just below it (docs/control-law.md, section 11).
 *
 * Per wheel, every anti-skid period:
 *   friction   mu_m = (J_w dw/dt + B_w w + K_b P) / (R_g N_m)      wheel equation (3)-(4),
 *              every term through the same low-pass so their phases match
 *   slope      b = d mu / d lambda at the dither frequency: the reference carries a
 *              small sinusoidal dither; lambda and mu_m are high-passed and
 *              demodulated with the dither's sine and cosine (I/Q), and
 *              b = Re(A_mu / A_lambda), the in-phase ratio of their complex
 *              amplitudes, which is blind to the slow trends and the transients
 *              that an ordinary regression would mistake for slope
 *   skid       a slip beyond the barrier (lambda > lambda_ref + k_b) means the
 *              reference sits past the peak: the search moves down at full rate
 *   search     d lambda_star / dt = k (b / mu - s_target), rate limited: lambda* climbs
 *              while the curve is still steep and falls once it flattens or
 *              turns down (extremum seeking with a slope margin)
 *   reference  lambda_d = lambda_star through a critically damped second-order
 *              filter, so lambda_d, its first and second derivative are
 *              continuous and bounded (Assumption 1); the dither is added on top
 * The BLF barrier k_b is a constant of this module: lambda_p = lambda_d + k_b.
 */
#ifndef ABS_SLIP_REFERENCE_H
#define ABS_SLIP_REFERENCE_H

#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float lambda_init;      /* search start (a slip every runway tolerates) */
    float lambda_min;       /* search interval */
    float lambda_max;
    float k_b;              /* constant BLF barrier width around the reference */
    float s_target;         /* relative slope (1/mu) d mu/d lambda held at lambda_d */
    float search_gain;      /* k of the search law (1/s per unit relative slope) */
    float search_rate_max;  /* limit of the search rate (1/s) */
    float filter_wn;        /* natural frequency of the output filter (rad/s) */
    float dither_amp;       /* dither amplitude (slip) */
    float dither_hz;        /* dither frequency (Hz) */
    float meas_tau_s;       /* low-pass of the friction measurement terms */
    float highpass_tau_s;   /* high-pass time constant of the regression */
    float demod_tau_s;      /* low-pass of the I/Q demodulation */
    float min_excitation;   /* |A_lambda| below which the slope is not trusted (slip) */
    float mu_tau_s;         /* low-pass of mu_m for the nominal model */
    float settle_s;         /* no search before this time after reset (brake onset transient) */
    float wheel_inertia;    /* wheel and brake (copied by the BCU) */
    float wheel_damping;
    float wheel_radius_m;
    float kb;
} abs_slipref_params_t;

typedef struct {
    abs_slipref_params_t p;
    bool  primed;
    float w_prev;
    float wdot_f;            /* filtered wheel acceleration, speed, pressure */
    float w_f;
    float p_f;
    float lambda_f;          /* filtered slip (same filter) */
    float lambda_lp;         /* slow means removed by the high-pass */
    float mu_lp;
    float il;                /* I/Q amplitudes of lambda and mu at the dither frequency */
    float ql;
    float im;
    float qm;
    float slope;             /* d mu / d lambda estimate */
    float mu_hat;            /* filtered measured friction */
    float lambda_star;       /* search state */
    float lambda_d;          /* filtered reference and its derivative (no dither) */
    float dlambda_d;
    float phase;             /* dither phase (rad) */
    float elapsed_s;         /* since reset */
} abs_slipref_t;

typedef struct {
    float lambda_ref;        /* reference with dither */
    float dlambda_ref;       /* its derivative */
    float k_b;
    float mu_hat;            /* measured friction, for the nominal model */
} abs_slipref_output_t;

bool abs_slipref_init(abs_slipref_t *s, const abs_slipref_params_t *p);
void abs_slipref_reset(abs_slipref_t *s);

/* One period. lambda: measured slip; wheel_radps, pressure_pa: measured;
 * load_n: the BCU's nominal wheel load. */
abs_slipref_output_t abs_slipref_step(abs_slipref_t *s, float lambda, float wheel_radps,
                                      float pressure_pa, float load_n, float dt_s);

#ifdef __cplusplus
}
#endif

#endif /* ABS_SLIP_REFERENCE_H */
