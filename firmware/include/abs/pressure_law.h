/*
 * What every pressure-loop law takes and gives (the CSMC of pressure_csmc.h;
 * the backstepping, PI and SMC loops of comparison_laws.h): the desired and
 * the measured pressure with the slip loop's coupling term in, the motor-speed
 * command out; and the two helpers they share (src/pressure_csmc.c).
 */
#ifndef ABS_PRESSURE_LAW_H
#define ABS_PRESSURE_LAW_H

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The input and output of every pressure law. */
typedef struct {
    float x2d;            /* desired pressure, already clamped (Pa) */
    float pressure;       /* measured pressure (Pa) */
    float g1;             /* slip-loop input gain (for the coupling term) */
    float z;              /* slip-loop coupling term (0 when slip control is off) */
} abs_pressure_input_t;

typedef struct {
    float u;              /* motor-speed command, clipped to +-u_max (rad/s) */
    float e2;             /* x_2d - P (Pa) */
    float dx2d;           /* the derivative estimate used (Pa/s) */
    bool  saturated;      /* u was clipped */
} abs_pressure_output_t;

/* Filtered difference of x_2d shared by the pressure laws; updates prev/dx2d. */
float abs_dx2d_update(float *x2d_prev, float *dx2d, bool *primed, float x2d, float tau_s, float dt_s);

/* Conditional integration for anti-windup: returns the increment to apply to an
 * integral whose effect on u has the sign of +e when the output is saturated. */
float abs_antiwindup_increment(float e, float u_unclipped, float u_max, float dt_s);

#ifdef __cplusplus
}
#endif

#endif /* ABS_PRESSURE_LAW_H */
