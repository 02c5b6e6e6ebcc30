/*
 * What every slip-loop law takes and gives (the BLF of slip_blf.h, the QLF of
 * comparison_laws.h; the PID composition fills the output from its own error):
 * the measured slip and its reference, the nominal model's drift and gain, and
 * the desired pressure x_2d with the coupling term the pressure loop needs.
 */
#ifndef ABS_SLIP_LAW_H
#define ABS_SLIP_LAW_H

#ifdef __cplusplus
extern "C" {
#endif

/* Inputs common to the slip-loop laws. */
typedef struct {
    float lambda;        /* measured slip */
    float lambda_ref;    /* reference (ramped to lambda_d at onset) */
    float dlambda_ref;   /* its time derivative, fed forward (1/s) */
    float k_b;           /* constant barrier lambda_p - lambda_d (> 0) */
    float f1;            /* nominal drift of eq. (12) (1/s) */
    float g1;            /* nominal input gain of eq. (12) (1/(Pa s), > 0) */
} abs_slip_input_t;

typedef struct {
    float x2d;           /* desired pressure before clamping (Pa) */
    float e1;            /* slip error lambda_ref - lambda */
    float z;             /* barrier gradient (BLF) or e_1 (QLF): the coupling term for the pressure loop */
} abs_slip_output_t;

#ifdef __cplusplus
}
#endif

#endif /* ABS_SLIP_LAW_H */
