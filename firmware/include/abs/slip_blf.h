/*
 * Slip loop: barrier-Lyapunov (BLF) backstepping, eq. (13)-(16), with the
 * corrections of SPEC section 3:
 *   k_b = lambda_p - lambda_d is a constant (the printed k_b = x_1p - x_1 is a typo);
 *   e_1 = lambda_ref - lambda, where lambda_ref starts at the measured slip and
 *   is brought to lambda_d smoothly by the BCU core (brake onset), so that
 *   |e_1(0)| < k_b holds at brake application.
 *
 *   z    = e_1 / (k_b^2 - e_1^2)                                    (barrier gradient)
 *   x_2d = ( -f_1 + dlambda_ref/dt - d1_hat + c_1 z ) / g_1         eq. (14)
 *   d(d1_hat)/dt = Proj( -r_1 z ) on [d1_min, d1_max]               eq. (15)-(16)
 *
 * Guard: z is evaluated with e_1 clipped to +-(1 - barrier_guard) k_b, so that a
 * slip outside the barrier (possible with real disturbances) keeps the correct
 * sign and a finite, very large release demand instead of a sign flip or Inf.
 */
#ifndef ABS_SLIP_BLF_H
#define ABS_SLIP_BLF_H

#include <stdbool.h>
#include "abs/slip_law.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float c1;            /* barrier gain (1/s, in units of z) */
    float r1;            /* adaptation gain of d1_hat */
    float d1_min;        /* projection bounds of d1_hat (1/s) */
    float d1_max;
    float barrier_guard; /* fraction of k_b kept as margin in z, e.g. 0.02 */
} abs_slip_blf_params_t;

typedef struct {
    abs_slip_blf_params_t p;
    float d1_hat;
} abs_slip_blf_t;

bool abs_slip_blf_init(abs_slip_blf_t *s, const abs_slip_blf_params_t *p);
void abs_slip_blf_reset(abs_slip_blf_t *s);
/* A barrier narrower than this (slip) is none: kb * kb would underflow and
 * the gradient overflow; both functions give 0 for it, as for kb <= 0. The
 * barriers the BCU uses are 0.03-0.05 (Frama-C Eva, docs/verification.md). */
#define ABS_BLF_KB_MIN 1.0e-6f
/* The smallest barrier_guard abs_slip_blf_init accepts: with it the
 * gradient's denominator floor k_b^2 guard (abs_blf_gradient) is a normal
 * float for every barrier above ABS_BLF_KB_MIN. The BCU's is 0.02. */
#define ABS_BLF_GUARD_MIN 1.0e-4f
/* z of the BLF for error e1 and barrier kb, guarded (see above). */
float abs_blf_gradient(float e1, float kb, float guard);
/* The Lyapunov function V_BLF of eq. (13) (guarded likewise). */
float abs_blf_value(float e1, float kb, float guard);
abs_slip_output_t abs_slip_blf_step(abs_slip_blf_t *s, const abs_slip_input_t *in, float dt_s);

#ifdef __cplusplus
}
#endif

#endif /* ABS_SLIP_BLF_H */
