/*
 * The nominal tyre curve the laws read in the period (tyre_nominal.h); its
 * initialisation and the built-in runways are in tyre_nominal_params.c.
 */
#include "abs/tyre_nominal.h"
#include "abs/abs_math.h"
#include <math.h>

/* mu at a slip in [0, 1] (abs_tyre_init's search runs on it too) */
float abs_tyre_mu_positive(const abs_tyre_params_t *p, float lambda)
{
    if (p->kind == ABS_TYRE_PACEJKA) {
        float bl = p->B * lambda;
        return p->D * sinf(p->C * atanf(bl - (p->E * (bl - atanf(bl)))));
    }
    return (p->c1 * (1.0f - expf(-p->c2 * lambda))) - (p->c3 * lambda);
}

float abs_tyre_mu(const abs_tyre_t *t, float lambda)
{
    float l = abs_clampf(lambda, -1.0f, 1.0f);
    if (l < 0.0f) {
        return -abs_tyre_mu_positive(&t->p, -l);
    }
    return abs_tyre_mu_positive(&t->p, l);
}
