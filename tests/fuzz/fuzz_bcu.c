/* libFuzzer target: the BCU core fed arbitrary frame sequences.
 * Input: byte 0 selects the algorithm and the wheel count, then records of
 * 11 bytes: op, ID selector, DLC, 8 data bytes. op bit 0: run abs_bcu_step
 * after this frame; bit 1: seal the frame with a correct CRC (to reach the
 * range, counter and control logic); bits 2-3: dt variant. Every frame the BCU
 * emits must decode, and no signal may be NaN/Inf. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include "abs/bcu.h"

static const uint32_t kIds[8] = {ABS_ID_RDU_SENSOR_A, ABS_ID_RDU_SENSOR_B, ABS_ID_EMAC_FB_BASE,
                                 ABS_ID_EMAC_FB_BASE + 1u, ABS_ID_EMAC_FB_BASE + 2u, ABS_ID_PILOT_DEMAND,
                                 ABS_ID_BCU_CMD_A, 0x7FFu};

static void check(int ok)
{
    if (!ok) {
        __builtin_trap();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n);
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)
{
    abs_bcu_t b;
    abs_bcu_params_t p;
    size_t i;
    uint16_t k;
    static const float kDt[4] = {1.0e-3f, 5.0e-4f, 2.0e-3f, 0.0f};
    if (n < 1u) {
        return 0;
    }
    abs_bcu_default_params(&p, (abs_algorithm_t)(d[0] % (uint8_t)ABS_ALG_COUNT));
    p.n_wheels = (uint16_t)(1u + ((d[0] >> 4) & 3u));
    (void)abs_bcu_init(&b, &p);
    for (i = 1u; i + 11u <= n; i += 11u) {
        const uint8_t *r = &d[i];
        abs_can_frame_t f;
        f.id = kIds[r[1] & 7u];
        f.dlc = (uint16_t)(r[2] & 0x0Fu);
        for (k = 0u; k < 8u; ++k) {
            f.data[k] = r[3u + k];
        }
        if (r[0] & 2u) {
            abs_frame_seal(&f);
        }
        (void)abs_bcu_rx_frame(&b, &f);
        if (r[0] & 1u) {
            abs_can_frame_t out[4];
            uint16_t m = abs_bcu_step(&b, kDt[(r[0] >> 2) & 3u], out, 4u);
            check(m <= 4u);
            for (k = 0u; k < m; ++k) {
                uint16_t ctr;
                if (out[k].id == ABS_ID_BCU_STATUS) {
                    abs_bcu_status_t s;
                    check(abs_decode_bcu_status(&out[k], &s, &ctr) == ABS_MSG_OK);
                } else {
                    abs_bcu_cmd_t c;
                    check(abs_decode_bcu_cmd(&out[k], (out[k].id == ABS_ID_BCU_CMD_B) ? 1u : 0u, &c, &ctr) ==
                          ABS_MSG_OK);
                }
            }
            for (k = 0u; k < p.n_wheels; ++k) {
                const abs_bcu_channel_signals_t *s = &b.ch[k].sig;
                check(isfinite(s->u_radps) && isfinite(s->u_sent_radps) && isfinite(s->x2d_pa) &&
                      isfinite(s->lambda));
                check(fabsf(s->u_radps) <= p.u_max_radps && s->x2d_pa >= 0.0f && s->x2d_pa <= p.p_max_pa);
            }
        }
    }
    return 0;
}
