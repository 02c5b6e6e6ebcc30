/*
 * Pressure loop: complementary sliding-mode control (CSMC), eq. (17)-(23), with
 * the signs fixed by the Lyapunov derivation (34) as SPEC section 3 gives them:
 *
 *   e_2 = x_2d - P,  I = integral e_2,  S_g = e_2 + c I,  S_c = e_2 - c I   eq. (17)
 *   u   = ( dx_2d/dt - d2_hat + c^2 I + 0.5 g_1 z + eps_1 e_2
 *           + eps_2 sat(e_2 / phi) ) / g_2                                 eq. (19)-(23) corrected
 *   d(d2_hat)/dt = Proj( -2 r_2 e_2 ) on [d2_min, d2_max]                  eq. (21)
 *
 * z is the slip loop's coupling term (the BLF gradient e_1/(k_b^2 - e_1^2)).
 * dx_2d/dt comes from a filtered difference of the (clamped) x_2d.
 * Anti-windup: while u is clipped to +-u_max, I and d2_hat stop integrating in
 * the direction that would push u further into the limit.
 */
#ifndef ABS_PRESSURE_CSMC_H
#define ABS_PRESSURE_CSMC_H

#include <stdbool.h>
#include "abs/pressure_law.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float c;              /* sliding-surface parameter (1/s) */
    float eps1;           /* proportional reaching gain (1/s) */
    float eps2;           /* switching gain (Pa/s) */
    float phi;            /* boundary-layer thickness (Pa) */
    float r2;             /* adaptation gain of d2_hat */
    float d2_min;         /* projection bounds of d2_hat (Pa/s) */
    float d2_max;
    float g2;             /* c_b L_0 / (2 pi) (Pa per rad) */
    float u_max;          /* motor-speed command limit (rad/s) */
    float dx2d_tau;       /* time constant of the dx_2d/dt filter (s) */
} abs_csmc_params_t;

typedef struct {
    abs_csmc_params_t p;
    float integral;       /* I (Pa s) */
    float d2_hat;         /* (Pa/s) */
    float x2d_prev;       /* previous x_2d (Pa) */
    float dx2d;           /* filtered dx_2d/dt (Pa/s) */
    bool  primed;         /* x2d_prev holds a sample */
} abs_csmc_t;

bool abs_csmc_init(abs_csmc_t *s, const abs_csmc_params_t *p);
void abs_csmc_reset(abs_csmc_t *s);
abs_pressure_output_t abs_csmc_step(abs_csmc_t *s, const abs_pressure_input_t *in, float dt_s);

#ifdef __cplusplus
}
#endif

#endif /* ABS_PRESSURE_CSMC_H */
