/*
 * Frama-C Eva driver (tests/frama/check_eva.py, docs/verification.md): the
 * BCU step as every target runs it. The reference parameter set of any of the
 * seven algorithms, with the fixed or the automatic slip reference, which
 * abs_bcu_init accepts; then, for EVA_FRAMES frames, abs_bcu_rx_frame on an
 * arbitrary frame (any 11-bit identifier, any DLC 0..8, any data bytes); then
 * the period step. With EVA_EVERY_PERIOD (check_eva.py --every-period) the
 * frames and the step repeat for any number of periods: every state the BCU
 * reaches from its init under arbitrary traffic, not gated (docs/verification.md).
 * Not compiled into any build: Eva reads it with the firmware.
 */
#include "__fc_builtin.h"
#include "abs/bcu.h"

#ifndef EVA_FRAMES
#define EVA_FRAMES 3
#endif

static abs_bcu_t eva_bcu;

static void arbitrary_frame(abs_can_frame_t *f)
{
    uint16_t k;
    f->id = Frama_C_unsigned_int_interval(0u, 0x7FFu);
    f->dlc = (uint16_t)Frama_C_unsigned_int_interval(0u, 8u);
    for (k = 0u; k < 8u; k++) {
        f->data[k] = (uint_least8_t)Frama_C_unsigned_int_interval(0u, 255u);
    }
}

static void one_period(abs_can_frame_t *out)
{
    uint16_t k;
    for (k = 0u; k < EVA_FRAMES; k++) {
        abs_can_frame_t f;
        arbitrary_frame(&f);
        (void)abs_bcu_rx_frame(&eva_bcu, &f);
    }
    (void)abs_bcu_step(&eva_bcu, 0.001f, out, 8u);
}

int main(void)
{
    abs_bcu_params_t p;
    abs_can_frame_t out[8];

    abs_bcu_default_params(&p, (abs_algorithm_t)Frama_C_unsigned_int_interval(0u, (unsigned)ABS_ALG_COUNT - 1u));
    p.lambda_auto = Frama_C_unsigned_int_interval(0u, 1u) != 0u;
    if (!abs_bcu_init(&eva_bcu, &p)) {
        return 1;
    }
    one_period(out);
#ifdef EVA_EVERY_PERIOD
    while (Frama_C_nondet(0, 1) != 0) {
        one_period(out);
    }
#endif
    return 0;
}
