/*
 * Nominal tyre-runway friction model used inside the BCU (SPEC section 2, eq. 6-7).
 * The BCU does not know the true runway; this curve feeds f_1 of eq. (12) and
 * whatever it gets wrong lands in the lumped disturbance d_1.
 *   Burckhardt: mu = c1 (1 - exp(-c2 lambda)) - c3 lambda
 *   Pacejka:    mu = D sin(C atan(B lambda - E (B lambda - atan(B lambda))))
 * Both are extended as odd functions for lambda < 0 and clamp lambda to [-1, 1].
 */
#ifndef ABS_TYRE_NOMINAL_H
#define ABS_TYRE_NOMINAL_H

#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    ABS_TYRE_BURCKHARDT = 0,
    ABS_TYRE_PACEJKA = 1
} abs_tyre_kind_t;

typedef struct {
    abs_tyre_kind_t kind;
    float c1;                /* Burckhardt */
    float c2;
    float c3;
    float B;                 /* Pacejka */
    float C;
    float D;
    float E;
} abs_tyre_params_t;

typedef struct {
    abs_tyre_params_t p;
    float lambda_peak;       /* slip of the largest mu on [0, 1] (derived in init) */
    float mu_peak;
} abs_tyre_t;

/* Derives the peak. Returns false (and leaves a zero-friction model) if the
 * coefficients are not finite or give no positive friction. */
bool abs_tyre_init(abs_tyre_t *t, const abs_tyre_params_t *p);
float abs_tyre_mu(const abs_tyre_t *t, float lambda);
float abs_tyre_mu_positive(const abs_tyre_params_t *p, float lambda); /* lambda in [0, 1] */

/* Table 1 of the paper read as Burckhardt coefficients (SPEC section 2). */
abs_tyre_params_t abs_tyre_dry_asphalt(void);
abs_tyre_params_t abs_tyre_wet_asphalt(void);
abs_tyre_params_t abs_tyre_ice(void);

#ifdef __cplusplus
}
#endif

#endif /* ABS_TYRE_NOMINAL_H */
