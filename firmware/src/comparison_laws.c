#include "abs/comparison_laws.h"
#include "abs/abs_math.h"

/* ---- PID ------------------------------------------------------------------ */
void abs_pid_reset(abs_pid_t *s)
{
    s->integral = 0.0f;
    s->e_prev = 0.0f;
    s->d_filt = 0.0f;
    s->primed = false;
}

float abs_pid_step(abs_pid_t *s, float e, float out_max, float dt_s)
{
    const abs_pid_params_t *p = &s->p;
    float hi = abs_minf(out_max, p->out_max);
    float raw;
    float out;
    float di;

    if (s->primed && (dt_s > 0.0f)) {
        s->d_filt = abs_lowpass(s->d_filt, (e - s->e_prev) / dt_s, p->d_tau, dt_s);
    } else {
        s->d_filt = 0.0f;
        s->primed = true;
    }
    s->e_prev = e;
    raw = (p->kp * e) + s->integral + (p->kd * s->d_filt);
    out = abs_is_nan(raw) ? raw : abs_clampf(raw, p->out_min, hi); /* a NaN reaches the guard */
    di = p->ki * e * dt_s;
    if (!(((raw >= hi) && (di > 0.0f)) || ((raw <= p->out_min) && (di < 0.0f)))) {
        s->integral += di;
    }
    /* keep the integral itself inside the output range */
    s->integral = abs_clampf(s->integral, p->out_min - p->out_max, p->out_max - p->out_min);
    return out;
}

/* ---- QLF slip loop -------------------------------------------------------- */
void abs_slip_qlf_reset(abs_slip_qlf_t *s) { s->d1_hat = 0.0f; }

abs_slip_output_t abs_slip_qlf_step(abs_slip_qlf_t *s, const abs_slip_input_t *in, float dt_s)
{
    abs_slip_output_t out;
    out.e1 = in->lambda_ref - in->lambda;
    out.z = out.e1;
    if (in->g1 > 0.0f) {
        out.x2d = (-in->f1 + in->dlambda_ref - s->d1_hat + (s->p.c1 * out.e1)) / in->g1;
    } else {
        out.x2d = 0.0f;
    }
    s->d1_hat = abs_proj_step(s->d1_hat, -s->p.r1 * out.e1, s->p.d1_min, s->p.d1_max, dt_s);
    return out;
}

/* ---- QLF pressure loop ---------------------------------------------------- */
void abs_pressure_bs_reset(abs_pressure_bs_t *s)
{
    s->d2_hat = 0.0f;
    s->x2d_prev = 0.0f;
    s->dx2d = 0.0f;
    s->primed = false;
}

abs_pressure_output_t abs_pressure_bs_step(abs_pressure_bs_t *s, const abs_pressure_input_t *in, float dt_s)
{
    abs_pressure_output_t out;
    const abs_pressure_bs_params_t *p = &s->p;
    float v;
    float rate;

    out.e2 = in->x2d - in->pressure;
    out.dx2d = abs_dx2d_update(&s->x2d_prev, &s->dx2d, &s->primed, in->x2d, p->dx2d_tau, dt_s);
    v = (out.dx2d - s->d2_hat + (in->g1 * in->z) + (p->c2 * out.e2)) / p->g2;
    out.u = abs_is_nan(v) ? v : abs_clampf(v, -p->u_max, p->u_max); /* a NaN reaches the guard */
    out.saturated = (out.u != v);
    rate = -p->r2 * out.e2;
    if (out.saturated && (((v > 0.0f) && (rate < 0.0f)) || ((v < 0.0f) && (rate > 0.0f)))) {
        rate = 0.0f;
    }
    s->d2_hat = abs_proj_step(s->d2_hat, rate, p->d2_min, p->d2_max, dt_s);
    return out;
}

/* ---- PI pressure loop ----------------------------------------------------- */
void abs_pressure_pi_reset(abs_pressure_pi_t *s) { s->integral = 0.0f; }

abs_pressure_output_t abs_pressure_pi_step(abs_pressure_pi_t *s, const abs_pressure_input_t *in, float dt_s)
{
    abs_pressure_output_t out;
    const abs_pressure_pi_params_t *p = &s->p;
    float v;

    out.e2 = in->x2d - in->pressure;
    out.dx2d = 0.0f;
    v = ((p->kp * out.e2) + (p->ki * s->integral)) / p->g2;
    out.u = abs_is_nan(v) ? v : abs_clampf(v, -p->u_max, p->u_max); /* a NaN reaches the guard */
    out.saturated = (out.u != v);
    s->integral += abs_antiwindup_increment(out.e2, v, p->u_max, dt_s);
    return out;
}

/* ---- Conventional SMC pressure loop --------------------------------------- */
void abs_pressure_smc_reset(abs_pressure_smc_t *s)
{
    s->integral = 0.0f;
    s->x2d_prev = 0.0f;
    s->dx2d = 0.0f;
    s->primed = false;
}

abs_pressure_output_t abs_pressure_smc_step(abs_pressure_smc_t *s, const abs_pressure_input_t *in, float dt_s)
{
    abs_pressure_output_t out;
    const abs_pressure_smc_params_t *p = &s->p;
    float surface;
    float v;

    out.e2 = in->x2d - in->pressure;
    out.dx2d = abs_dx2d_update(&s->x2d_prev, &s->dx2d, &s->primed, in->x2d, p->dx2d_tau, dt_s);
    surface = out.e2 + (p->c * s->integral);
    v = (out.dx2d + (p->c * out.e2) + (in->g1 * in->z) + (p->k * abs_signf(surface))) / p->g2;
    out.u = abs_is_nan(v) ? v : abs_clampf(v, -p->u_max, p->u_max); /* a NaN reaches the guard */
    out.saturated = (out.u != v);
    s->integral += abs_antiwindup_increment(out.e2, v, p->u_max, dt_s);
    return out;
}
