#include "abs/pressure_csmc.h"
#include "abs/abs_math.h"

void abs_csmc_reset(abs_csmc_t *s)
{
    s->integral = 0.0f;
    s->d2_hat = 0.0f;
    s->x2d_prev = 0.0f;
    s->dx2d = 0.0f;
    s->primed = false;
}

float abs_dx2d_update(float *x2d_prev, float *dx2d, bool *primed, float x2d, float tau_s, float dt_s)
{
    if (*primed && (dt_s > 0.0f)) {
        *dx2d = abs_lowpass(*dx2d, (x2d - *x2d_prev) / dt_s, tau_s, dt_s);
    } else {
        *dx2d = 0.0f;
        *primed = true;
    }
    *x2d_prev = x2d;
    return *dx2d;
}

float abs_antiwindup_increment(float e, float u_unclipped, float u_max, float dt_s)
{
    if ((u_unclipped >= u_max) && (e > 0.0f)) {
        return 0.0f;
    }
    if ((u_unclipped <= -u_max) && (e < 0.0f)) {
        return 0.0f;
    }
    return e * dt_s;
}

abs_pressure_output_t abs_csmc_step(abs_csmc_t *s, const abs_pressure_input_t *in, float dt_s)
{
    abs_pressure_output_t out;
    const abs_csmc_params_t *p = &s->p;
    float v;
    float rate;

    out.e2 = in->x2d - in->pressure;
    out.dx2d = abs_dx2d_update(&s->x2d_prev, &s->dx2d, &s->primed, in->x2d, p->dx2d_tau, dt_s);
    /* corrected eq. (20) + (22): every term a pressure rate (Pa/s) */
    v = out.dx2d - s->d2_hat + (p->c * p->c * s->integral) + (0.5f * in->g1 * in->z) +
        (p->eps1 * out.e2) + (p->eps2 * abs_sat(out.e2 / p->phi));
    v = v / p->g2;
    out.u = abs_is_nan(v) ? v : abs_clampf(v, -p->u_max, p->u_max); /* a NaN reaches the guard */
    out.saturated = (out.u != v);

    s->integral += abs_antiwindup_increment(out.e2, v, p->u_max, dt_s);
    /* eq. (21): d2_hat enters u with a minus sign, so its windup direction is -e2 */
    rate = -2.0f * p->r2 * out.e2;
    if (out.saturated && (((v > 0.0f) && (rate < 0.0f)) || ((v < 0.0f) && (rate > 0.0f)))) {
        rate = 0.0f;
    }
    s->d2_hat = abs_proj_step(s->d2_hat, rate, p->d2_min, p->d2_max, dt_s);
    return out;
}
