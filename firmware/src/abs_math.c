#include "abs/abs_math.h"

bool abs_is_finite(float x)
{
    /* NaN fails every comparison; Inf exceeds FLT_MAX. */
    return (x == x) && (x <= 3.402823466e38f) && (x >= -3.402823466e38f);
}

float abs_clampf(float x, float lo, float hi)
{
    if (!(x >= lo)) { /* also catches NaN: a NaN input returns lo */
        return lo;
    }
    if (x > hi) {
        return hi;
    }
    return x;
}

float abs_minf(float a, float b) { return (a < b) ? a : b; }
float abs_maxf(float a, float b) { return (a > b) ? a : b; }

float abs_sat(float x)
{
    if (x >= 1.0f) {
        return 1.0f;
    }
    if (x <= -1.0f) {
        return -1.0f;
    }
    return (x == x) ? x : 0.0f;
}

float abs_signf(float x)
{
    if (x > 0.0f) {
        return 1.0f;
    }
    if (x < 0.0f) {
        return -1.0f;
    }
    return 0.0f;
}

float abs_proj(float estimate, float rate, float lo, float hi)
{
    if ((estimate >= hi) && (rate > 0.0f)) {
        return 0.0f;
    }
    if ((estimate <= lo) && (rate < 0.0f)) {
        return 0.0f;
    }
    return rate;
}

float abs_proj_step(float estimate, float rate, float lo, float hi, float dt_s)
{
    float r = abs_proj(estimate, rate, lo, hi);
    return abs_clampf(estimate + r * dt_s, lo, hi);
}

float abs_smoothstep(float s)
{
    float c = abs_clampf(s, 0.0f, 1.0f);
    return c * c * (3.0f - 2.0f * c);
}

float abs_smoothstep_deriv(float s)
{
    if ((s <= 0.0f) || (s >= 1.0f)) {
        return 0.0f;
    }
    return 6.0f * s * (1.0f - s);
}

float abs_lowpass(float y, float x, float tau_s, float dt_s)
{
    if (tau_s <= 0.0f) {
        return x;
    }
    return y + (x - y) * (dt_s / (tau_s + dt_s));
}
