/*
 * The comparison laws of the paper's Section 4, each a pure module:
 *   PID   slip error -> desired pressure, then a proportional pressure servo
 *   QLF   backstepping with quadratic Lyapunov functions in both loops
 *   PI    pressure loop of the "BLF" composition (BLF slip loop + PI)
 *   SMC   conventional sliding mode with sign switching (the "BSMC" composition)
 * They share the slip and pressure input/output types of slip_law.h and
 * pressure_law.h with the BLF and the CSMC, so the BCU core picks them from
 * one table (firmware/src/bcu_law.c).
 */
#ifndef ABS_COMPARISON_LAWS_H
#define ABS_COMPARISON_LAWS_H

#include <stdbool.h>
#include "abs/slip_law.h"
#include "abs/pressure_law.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- PID on the slip error, output a desired pressure ---------------------- */
typedef struct {
    float kp;          /* Pa per unit slip */
    float ki;          /* Pa per (unit slip * s) */
    float kd;          /* Pa s per unit slip */
    float d_tau;       /* derivative filter time constant (s) */
    float out_min;          /* output clamp (Pa); the BCU narrows out_max to the demand */
    float out_max;
} abs_pid_params_t;

typedef struct {
    abs_pid_params_t p;
    float integral;    /* integral term, already multiplied by ki (Pa) */
    float e_prev;
    float d_filt;
    bool  primed;
} abs_pid_t;

bool abs_pid_init(abs_pid_t *s, const abs_pid_params_t *p);
void abs_pid_reset(abs_pid_t *s);
/* Returns the clamped output; integrates only while the output is not pushed
 * further into a clamp (conditional-integration anti-windup). */
float abs_pid_step(abs_pid_t *s, float e, float out_max, float dt_s);

/* ---- QLF backstepping slip loop ------------------------------------------- */
/* x_2d = (-f_1 + dlambda_ref - d1_hat + c_1 e_1)/g_1,  d(d1_hat)/dt = Proj(-r_1 e_1) */
typedef struct {
    float c1;          /* 1/s */
    float r1;
    float d1_min;
    float d1_max;
} abs_slip_qlf_params_t;

typedef struct {
    abs_slip_qlf_params_t p;
    float d1_hat;
} abs_slip_qlf_t;

bool abs_slip_qlf_init(abs_slip_qlf_t *s, const abs_slip_qlf_params_t *p);
void abs_slip_qlf_reset(abs_slip_qlf_t *s);
abs_slip_output_t abs_slip_qlf_step(abs_slip_qlf_t *s, const abs_slip_input_t *in, float dt_s);

/* ---- QLF backstepping pressure loop --------------------------------------- */
/* u = (dx_2d - d2_hat + g_1 e_1 + c_2 e_2)/g_2,  d(d2_hat)/dt = Proj(-r_2 e_2) */
typedef struct {
    float c2;          /* 1/s */
    float r2;
    float d2_min;
    float d2_max;
    float g2;
    float u_max;
    float dx2d_tau;
} abs_pressure_bs_params_t;

typedef struct {
    abs_pressure_bs_params_t p;
    float d2_hat;
    float x2d_prev;
    float dx2d;
    bool  primed;
} abs_pressure_bs_t;

bool abs_pressure_bs_init(abs_pressure_bs_t *s, const abs_pressure_bs_params_t *p);
void abs_pressure_bs_reset(abs_pressure_bs_t *s);
abs_pressure_output_t abs_pressure_bs_step(abs_pressure_bs_t *s, const abs_pressure_input_t *in, float dt_s);

/* ---- PI pressure loop ------------------------------------------------------ */
/* u = (kp e_2 + ki I)/g_2 with conditional-integration anti-windup */
typedef struct {
    float kp;          /* 1/s   (pressure-rate per Pa of error) */
    float ki;          /* 1/s^2 */
    float g2;
    float u_max;
} abs_pressure_pi_params_t;

typedef struct {
    abs_pressure_pi_params_t p;
    float integral;    /* Pa s */
} abs_pressure_pi_t;

bool abs_pressure_pi_init(abs_pressure_pi_t *s, const abs_pressure_pi_params_t *p);
void abs_pressure_pi_reset(abs_pressure_pi_t *s);
abs_pressure_output_t abs_pressure_pi_step(abs_pressure_pi_t *s, const abs_pressure_input_t *in, float dt_s);

/* ---- Conventional SMC pressure loop (BSMC) -------------------------------- */
/* s = e_2 + c I,  u = (dx_2d + c e_2 + g_1 z + k sign(s))/g_2 */
typedef struct {
    float c;           /* 1/s */
    float k;           /* switching gain (Pa/s) */
    float g2;
    float u_max;
    float dx2d_tau;
} abs_pressure_smc_params_t;

typedef struct {
    abs_pressure_smc_params_t p;
    float integral;
    float x2d_prev;
    float dx2d;
    bool  primed;
} abs_pressure_smc_t;

bool abs_pressure_smc_init(abs_pressure_smc_t *s, const abs_pressure_smc_params_t *p);
void abs_pressure_smc_reset(abs_pressure_smc_t *s);
abs_pressure_output_t abs_pressure_smc_step(abs_pressure_smc_t *s, const abs_pressure_input_t *in, float dt_s);

#ifdef __cplusplus
}
#endif

#endif /* ABS_COMPARISON_LAWS_H */
