#include "abs/slip_blf.h"
#include "abs/abs_math.h"
#include <math.h>

void abs_slip_blf_reset(abs_slip_blf_t *s)
{
    s->d1_hat = 0.0f;
}

static float guarded_error(float e1, float kb, float guard)
{
    float lim = (1.0f - guard) * kb;
    return abs_clampf(e1, -lim, lim);
}

float abs_blf_gradient(float e1, float kb, float guard)
{
    float e;
    float den;
    if (!(kb >= ABS_BLF_KB_MIN)) {
        return 0.0f;
    }
    e = guarded_error(e1, kb, guard);
    /* With |e| <= (1 - guard) k_b the denominator is at least
     * k_b^2 guard (2 - guard), above k_b^2 guard by k_b^2 guard (1 - guard):
     * the floor never acts on a valid guard, and states the bound the
     * clamp gives (docs/verification.md, "Run-time errors"). */
    den = abs_maxf((kb * kb) - (e * e), (kb * kb) * guard);
    return e / den;
}

float abs_blf_value(float e1, float kb, float guard)
{
    float e;
    if (!(kb >= ABS_BLF_KB_MIN)) {
        return 0.0f;
    }
    e = guarded_error(e1, kb, guard);
    return 0.5f * logf((kb * kb) / ((kb * kb) - (e * e)));
}

abs_slip_output_t abs_slip_blf_step(abs_slip_blf_t *s, const abs_slip_input_t *in, float dt_s)
{
    abs_slip_output_t out;
    out.e1 = in->lambda_ref - in->lambda;
    out.z = abs_blf_gradient(out.e1, in->k_b, s->p.barrier_guard);
    /* eq. (14) */
    if (in->g1 > 0.0f) {
        out.x2d = (-in->f1 + in->dlambda_ref - s->d1_hat + (s->p.c1 * out.z)) / in->g1;
    } else {
        out.x2d = 0.0f; /* no authority: ask for no pressure */
    }
    /* eq. (15)-(16), integrated after use so that x2d depends on the past only */
    s->d1_hat = abs_proj_step(s->d1_hat, -s->p.r1 * out.z, s->p.d1_min, s->p.d1_max, dt_s);
    return out;
}
