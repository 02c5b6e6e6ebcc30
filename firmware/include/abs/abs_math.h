/*
 * Small float helpers shared by the control modules.
 * Everything here is pure: no state, float only, no double promotion.
 * "abs_" is the project's prefix (anti-skid braking system), not "absolute":
 * abs_maxf is the larger of two floats, abs_signf a sign; the absolute value
 * is C's fabsf.
 */
#ifndef ABS_MATH_H
#define ABS_MATH_H

#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ABS_PI_F 3.14159265358979f

/*
 * All helpers are static inline: they sit on the BCU period's hot path, and the
 * call overhead of a separate translation unit was a large share of it.
 *   abs_is_finite    true when x is neither NaN nor +-Inf (no isfinite() dependency)
 *   abs_is_nan       true when x is NaN (a saturating law passes a NaN on to the guard
 *                    after it, where an Inf saturates: its direction is known)
 *   abs_clampf       x clipped to [lo, hi]; NaN gives lo
 *   abs_sat          boundary-layer saturation of eq. (23): x clipped to [-1, 1], NaN gives 0
 *   abs_minf, abs_maxf  the smaller, the larger of a and b (b when either is NaN)
 *   abs_signf        sign with sign(0) = 0 (conventional SMC, BSMC)
 *   abs_proj         projection of eq. (16): the rate to integrate for an estimate held
 *                    in [lo, hi] (0 when on or beyond a bound and pushing outward)
 *   abs_proj_step    one Euler step of an estimate under the projection, kept inside [lo, hi]
 *                    (the discrete form of eq. 15/21)
 *   abs_smoothstep   3s^2 - 2s^3 on s in [0, 1]; abs_smoothstep_deriv its derivative d/ds
 *   abs_lowpass      first-order low-pass y += (x - y) dt / (tau + dt); tau <= 0 returns x
 */
static inline bool abs_is_nan(float x)
{
    return x != x; /* NOLINT: the NaN test without <math.h> */
}

static inline bool abs_is_finite(float x)
{
    /* NaN fails every comparison; Inf exceeds FLT_MAX. */
    return (x == x) && (x <= 3.402823466e38f) && (x >= -3.402823466e38f);
}

static inline float abs_clampf(float x, float lo, float hi)
{
    if (!(x >= lo)) { /* also catches NaN: a NaN input returns lo */
        return lo;
    }
    if (x > hi) {
        return hi;
    }
    return x;
}

static inline float abs_minf(float a, float b) { return (a < b) ? a : b; }
static inline float abs_maxf(float a, float b) { return (a > b) ? a : b; }

static inline float abs_sat(float x)
{
    if (x >= 1.0f) {
        return 1.0f;
    }
    if (x <= -1.0f) {
        return -1.0f;
    }
    return (x == x) ? x : 0.0f;
}

static inline float abs_signf(float x)
{
    if (x > 0.0f) {
        return 1.0f;
    }
    if (x < 0.0f) {
        return -1.0f;
    }
    return 0.0f;
}

static inline float abs_proj(float estimate, float rate, float lo, float hi)
{
    if ((estimate >= hi) && (rate > 0.0f)) {
        return 0.0f;
    }
    if ((estimate <= lo) && (rate < 0.0f)) {
        return 0.0f;
    }
    return rate;
}

static inline float abs_proj_step(float estimate, float rate, float lo, float hi, float dt_s)
{
    float r = abs_proj(estimate, rate, lo, hi);
    return abs_clampf(estimate + (r * dt_s), lo, hi);
}

static inline float abs_smoothstep(float s)
{
    float c = abs_clampf(s, 0.0f, 1.0f);
    return c * c * (3.0f - (2.0f * c));
}

static inline float abs_smoothstep_deriv(float s)
{
    if ((s <= 0.0f) || (s >= 1.0f)) {
        return 0.0f;
    }
    return 6.0f * s * (1.0f - s);
}

static inline float abs_lowpass(float y, float x, float tau_s, float dt_s)
{
    if (tau_s <= 0.0f) {
        return x;
    }
    return y + (x - y) * (dt_s / (tau_s + dt_s));
}

#ifdef __cplusplus
}
#endif

#endif /* ABS_MATH_H */
