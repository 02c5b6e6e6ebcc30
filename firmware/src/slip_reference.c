/*
 * The automatic slip reference's period step and reset (slip_reference.h);
 * its initialisation, which checks the parameters, is in
 * slip_reference_params.c.
 */
#include "abs/slip_reference.h"
#include "abs/abs_math.h"
#include <math.h>

void abs_slipref_reset(abs_slipref_t *s)
{
    s->primed = false;
    s->w_prev = 0.0f;
    s->wdot_f = 0.0f;
    s->w_f = 0.0f;
    s->p_f = 0.0f;
    s->lambda_f = 0.0f;
    s->lambda_lp = 0.0f;
    s->mu_lp = 0.0f;
    s->il = 0.0f;
    s->ql = 0.0f;
    s->im = 0.0f;
    s->qm = 0.0f;
    s->slope = 0.0f;
    s->mu_hat = 0.0f;
    s->lambda_star = s->p.lambda_init;
    s->lambda_d = s->p.lambda_init;
    s->dlambda_d = 0.0f;
    s->phase = 0.0f;
    s->elapsed_s = 0.0f;
}

/* The friction measured from the wheel equation (its filters primed on the
 * first period): returns mu_m, and s->mu_hat smooths it. */
static float measured_friction(abs_slipref_t *s, float lambda, float wheel_radps, float pressure_pa, float n,
                               float dt_s)
{
    const abs_slipref_params_t *p = &s->p;
    float wdot;
    float mu_m;

    /* friction from the wheel equation, all terms through one low-pass */
    wdot = s->primed ? ((wheel_radps - s->w_prev) / dt_s) : 0.0f;
    if (!s->primed) {
        s->w_f = wheel_radps;
        s->p_f = pressure_pa;
        s->lambda_f = lambda;
        s->lambda_lp = lambda;
    }
    s->w_prev = wheel_radps;
    s->wdot_f = abs_lowpass(s->wdot_f, wdot, p->meas_tau_s, dt_s);
    s->w_f = abs_lowpass(s->w_f, wheel_radps, p->meas_tau_s, dt_s);
    s->p_f = abs_lowpass(s->p_f, pressure_pa, p->meas_tau_s, dt_s);
    s->lambda_f = abs_lowpass(s->lambda_f, lambda, p->meas_tau_s, dt_s);
    mu_m = ((p->wheel_inertia * s->wdot_f) + (p->wheel_damping * s->w_f) + (p->kb * s->p_f)) /
           (p->wheel_radius_m * n);
    if (!s->primed) {
        s->mu_lp = mu_m;
        s->mu_hat = mu_m;
        s->primed = true;
    }
    s->mu_hat = abs_lowpass(s->mu_hat, mu_m, p->mu_tau_s, dt_s);
    return mu_m;
}

/* The I/Q demodulation at the dither frequency of the high-passed slip and
 * friction mu_m. Returns the slip's squared amplitude a2. */
static float demodulate(abs_slipref_t *s, float mu_m, float dt_s)
{
    const abs_slipref_params_t *p = &s->p;
    float x;
    float y;
    float sn;
    float cs;

    s->lambda_lp = abs_lowpass(s->lambda_lp, s->lambda_f, p->highpass_tau_s, dt_s);
    s->mu_lp = abs_lowpass(s->mu_lp, mu_m, p->highpass_tau_s, dt_s);
    x = s->lambda_f - s->lambda_lp;
    y = mu_m - s->mu_lp;
    sn = sinf(s->phase);
    cs = cosf(s->phase);
    s->il = abs_lowpass(s->il, x * sn, p->demod_tau_s, dt_s);
    s->ql = abs_lowpass(s->ql, x * cs, p->demod_tau_s, dt_s);
    s->im = abs_lowpass(s->im, y * sn, p->demod_tau_s, dt_s);
    s->qm = abs_lowpass(s->qm, y * cs, p->demod_tau_s, dt_s);
    return (s->il * s->il) + (s->ql * s->ql);
}

/* The search's rate of lambda_star at the slip lambda: none while settling or
 * without excitation, down in a skid, else toward the target slope (s->slope
 * from the demodulated signals of amplitude a2). */
static float search_rate(abs_slipref_t *s, float lambda, float a2, float dt_s)
{
    const abs_slipref_params_t *p = &s->p;
    float rate;

    s->elapsed_s = abs_minf(s->elapsed_s + dt_s, 1.0e6f);
    if (s->elapsed_s < p->settle_s) {
        rate = 0.0f;
    } else if (lambda > (s->lambda_d + p->k_b)) {
        /* skid: the reference is past the peak */
        rate = -p->search_rate_max;
    } else if (a2 > (p->min_excitation * p->min_excitation)) {
        s->slope = ((s->im * s->il) + (s->qm * s->ql)) / a2;
        /* search: climb while the curve is still steep, fall where it flattens */
        rate = p->search_gain * (s->slope / abs_maxf(s->mu_hat, 0.01f) - p->s_target);
    } else {
        rate = 0.0f;
    }
    return abs_clampf(rate, -p->search_rate_max, p->search_rate_max);
}

/* lambda_star through the critically damped second-order filter into
 * lambda_d and dlambda_d, then the dither on top: the reference output. */
static abs_slipref_output_t filtered_reference(abs_slipref_t *s, float two_pi_f, float dt_s)
{
    const abs_slipref_params_t *p = &s->p;
    abs_slipref_output_t out;
    float acc;
    float sn;
    float cs;

    /* critically damped second-order filter: continuous lambda_d, dlambda_d, d2lambda_d */
    acc = (p->filter_wn * p->filter_wn * (s->lambda_star - s->lambda_d)) - (2.0f * p->filter_wn * s->dlambda_d);
    s->dlambda_d += acc * dt_s;
    s->lambda_d += s->dlambda_d * dt_s;

    s->phase += two_pi_f * dt_s;
    if (s->phase > (2.0f * ABS_PI_F)) {
        s->phase -= 2.0f * ABS_PI_F;
    }
    sn = sinf(s->phase);
    cs = cosf(s->phase);
    out.lambda_ref = s->lambda_d + (p->dither_amp * sn);
    out.dlambda_ref = s->dlambda_d + (p->dither_amp * two_pi_f * cs);
    out.k_b = p->k_b;
    out.mu_hat = s->mu_hat;
    return out;
}

abs_slipref_output_t abs_slipref_step(abs_slipref_t *s, float lambda, float wheel_radps,
                                      float pressure_pa, float load_n, float dt_s)
{
    const abs_slipref_params_t *p = &s->p;
    float n = abs_maxf(load_n, 100.0f);
    float mu_m;
    float a2;
    float rate;
    float two_pi_f = 2.0f * ABS_PI_F * p->dither_hz;

    mu_m = measured_friction(s, lambda, wheel_radps, pressure_pa, n, dt_s);

    /* slope at the dither frequency: I/Q demodulation of the high-passed signals */
    a2 = demodulate(s, mu_m, dt_s);
    rate = search_rate(s, lambda, a2, dt_s);
    s->lambda_star = abs_clampf(s->lambda_star + (rate * dt_s), p->lambda_min, p->lambda_max);

    return filtered_reference(s, two_pi_f, dt_s);
}
