/*
 * Frama-C Eva driver of ctest frama_eva_detects (tests/frama/check_eva.py
 * --driver): the BLF slip law on inputs outside the contract the BCU gives it,
 * an input gain g1 that is positive but may be as small as 1e-36. Eq. (14)
 * divides by g1, so Eva must report a non-finite float in abs_slip_blf_step,
 * and the check, given an empty list of known alarms, must fail on it. Not
 * compiled into any build.
 */
#include "__fc_builtin.h"
#include "abs/bcu.h"
#include "abs/slip_blf.h"

int main(void)
{
    abs_bcu_params_t p;
    abs_slip_blf_t s;
    abs_slip_input_t in;

    abs_bcu_default_params(&p, ABS_ALG_NSMCR);
    if (!abs_slip_blf_init(&s, &p.blf)) {
        return 1;
    }
    in.lambda = Frama_C_float_interval(-1.0f, 1.0f);
    in.lambda_ref = 0.12f;
    in.dlambda_ref = 0.0f;
    in.k_b = 0.03f;
    in.f1 = Frama_C_float_interval(-1.0e4f, 1.0e4f);
    in.g1 = Frama_C_float_interval(1.0e-36f, 1.0f);
    (void)abs_slip_blf_step(&s, &in, 0.001f);
    return 0;
}
