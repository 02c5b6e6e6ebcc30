/*
 * Small float helpers shared by the control modules.
 * Everything here is pure: no state, float only, no double promotion.
 */
#ifndef ABS_MATH_H
#define ABS_MATH_H

#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Code placed in RAM on the DSP (C2000 .TI.ramfunc); empty on every other target. */
#if defined(__TMS320C2000__) || defined(__TI_COMPILER_VERSION__)
#define ABS_RAMFUNC __attribute__((ramfunc))
#else
#define ABS_RAMFUNC
#endif

#define ABS_PI_F 3.14159265358979f

/* true when x is neither NaN nor +-Inf (no isfinite() dependency on the target libc). */
bool abs_is_finite(float x);

float abs_clampf(float x, float lo, float hi);
float abs_minf(float a, float b);
float abs_maxf(float a, float b);

/* Boundary-layer saturation of eq. (23): sat(x) = x clipped to [-1, 1]. */
float abs_sat(float x);

/* Sign with sign(0) = 0 (conventional SMC, BSMC). */
float abs_signf(float x);

/*
 * Projection operator of eq. (16) for an adaptive estimate held in [lo, hi]:
 * returns the rate to integrate: 0 when the estimate sits on (or beyond) a bound
 * and the rate would push it further out, x otherwise.
 */
float abs_proj(float estimate, float rate, float lo, float hi);

/*
 * One explicit Euler step of an estimate under the projection, result held
 * inside [lo, hi] (the discrete-time form of eq. 15/21).
 */
float abs_proj_step(float estimate, float rate, float lo, float hi, float dt_s);

/* Smoothstep 3s^2 - 2s^3 on s in [0,1] and its derivative d/ds. */
float abs_smoothstep(float s);
float abs_smoothstep_deriv(float s);

/* First-order low-pass: y += (x - y) * dt / (tau + dt); tau <= 0 returns x. */
float abs_lowpass(float y, float x, float tau_s, float dt_s);

#ifdef __cplusplus
}
#endif

#endif /* ABS_MATH_H */
