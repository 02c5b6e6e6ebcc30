/*
 * The nominal tyre curve's initialisation (its peak, found once) and the
 * built-in runways of Table 1 (tyre_nominal.h). Boot-time code, apart from
 * tyre_nominal.c: the C28x build keeps it in flash with the other
 * initialisation (bcu_params.c), out of the RAM the period runs from
 * (docs/dsp.md, "Code and data size").
 */
#include "abs/tyre_nominal.h"
#include "abs/abs_math.h"

bool abs_tyre_init(abs_tyre_t *t, const abs_tyre_params_t *p)
{
    uint16_t k;
    float best_l = 0.0f;
    float best_mu = 0.0f;
    float lo;
    float hi;
    const float gr = 0.618034f;

    t->p = *p;
    t->lambda_peak = 0.0f;
    t->mu_peak = 0.0f;
    if (!abs_is_finite(p->c1) || !abs_is_finite(p->c2) || !abs_is_finite(p->c3) ||
        !abs_is_finite(p->B) || !abs_is_finite(p->C) || !abs_is_finite(p->D) || !abs_is_finite(p->E)) {
        t->p.kind = ABS_TYRE_BURCKHARDT;
        t->p.c1 = 0.0f; t->p.c2 = 0.0f; t->p.c3 = 0.0f;
        return false;
    }
    /* Coarse grid on [0, 1], then golden-section refinement around the best cell. */
    for (k = 0u; k <= 200u; ++k) {
        float l = (float)k * 0.005f;
        float m = abs_tyre_mu_positive(p, l);
        if (m > best_mu) {
            best_mu = m;
            best_l = l;
        }
    }
    if (!(best_mu > 0.0f)) {
        return false;
    }
    lo = abs_maxf(best_l - 0.005f, 0.0f);
    hi = abs_minf(best_l + 0.005f, 1.0f);
    for (k = 0u; k < 40u; ++k) {
        float x1 = hi - (gr * (hi - lo));
        float x2 = lo + (gr * (hi - lo));
        if (abs_tyre_mu_positive(p, x1) < abs_tyre_mu_positive(p, x2)) {
            lo = x1;
        } else {
            hi = x2;
        }
    }
    t->lambda_peak = 0.5f * (lo + hi);
    t->mu_peak = abs_tyre_mu_positive(p, t->lambda_peak);
    if (best_mu > t->mu_peak) { /* peak on the boundary (e.g. ice at lambda = 1) */
        t->lambda_peak = best_l;
        t->mu_peak = best_mu;
    }
    return true;
}

static abs_tyre_params_t burckhardt(float c1, float c2, float c3)
{
    abs_tyre_params_t p;
    p.kind = ABS_TYRE_BURCKHARDT;
    p.c1 = c1; p.c2 = c2; p.c3 = c3;
    p.B = 0.0f; p.C = 0.0f; p.D = 0.0f; p.E = 0.0f;
    return p;
}

abs_tyre_params_t abs_tyre_dry_asphalt(void) { return burckhardt(1.2801f, 23.99f, 0.52f); }
abs_tyre_params_t abs_tyre_wet_asphalt(void) { return burckhardt(0.857f, 33.822f, 0.347f); }
abs_tyre_params_t abs_tyre_ice(void)         { return burckhardt(0.05f, 306.39f, 0.0f); }
