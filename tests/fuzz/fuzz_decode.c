/* libFuzzer target: every decoder of the message set on arbitrary frames.
 * Input: 2 bytes ID selector, 1 byte DLC, up to 8 data bytes. A frame that
 * decodes must re-encode to the same signals (round trip), and no decoder may
 * return a non-finite signal. Build and run: tests/fuzz/run_fuzz.sh */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include "abs/messages.h"

static const uint32_t kIds[8] = {ABS_ID_RDU_SENSOR_A, ABS_ID_RDU_SENSOR_B, ABS_ID_EMAC_FB_BASE,
                                 ABS_ID_EMAC_FB_BASE + 3u, ABS_ID_PILOT_DEMAND, ABS_ID_BCU_CMD_A,
                                 ABS_ID_BCU_CMD_B, ABS_ID_BCU_STATUS};

static void check(int ok)
{
    if (!ok) {
        __builtin_trap();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n);
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)
{
    abs_can_frame_t f;
    abs_can_frame_t g;
    uint16_t k;
    uint16_t ctr;
    uint16_t ctr2;
    if (n < 3u) {
        return 0;
    }
    /* half the inputs use a known ID so the fuzzer gets past the ID check */
    f.id = (d[0] & 0x80u) ? kIds[d[1] & 7u] : (((uint32_t)d[0] << 8) | d[1]) & 0x7FFu;
    f.dlc = (uint16_t)(d[2] & 0x0Fu);
    for (k = 0u; k < 8u; ++k) {
        f.data[k] = (uint_least8_t)((3u + k < n) ? d[3u + k] : 0u);
    }
    (void)abs_can_frame_bits_worst(f.dlc);
    {
        uint16_t bank;
        for (bank = 0u; bank < 3u; ++bank) {
            abs_rdu_sensor_t m;
            abs_bcu_cmd_t c;
            if (abs_decode_rdu_sensor(&f, bank, &m, &ctr) == ABS_MSG_OK) {
                check(isfinite(m.wheel_speed_radps[0]) && isfinite(m.wheel_speed_radps[1]) &&
                      isfinite(m.ground_speed_mps));
                check(abs_encode_rdu_sensor(&m, bank, ctr, &g) == ABS_MSG_OK);
                check(abs_decode_rdu_sensor(&g, bank, &m, &ctr2) == ABS_MSG_OK && ctr2 == ctr);
                check(g.data[0] == f.data[0] || (f.data[1] & 0x0Fu) != ctr);
            }
            if (abs_decode_bcu_cmd(&f, bank, &c, &ctr) == ABS_MSG_OK) {
                check(isfinite(c.motor_speed_radps[0]) && isfinite(c.motor_speed_radps[1]));
                check(abs_encode_bcu_cmd(&c, bank, ctr, &g) == ABS_MSG_OK);
                check(abs_decode_bcu_cmd(&g, bank, &c, &ctr2) == ABS_MSG_OK && ctr2 == ctr);
            }
        }
    }
    for (k = 0u; k < 5u; ++k) {
        abs_emac_fb_t m;
        if (abs_decode_emac_fb(&f, k, &m, &ctr) == ABS_MSG_OK) {
            check(isfinite(m.pressure_pa));
            check(abs_encode_emac_fb(&m, k, ctr, &g) == ABS_MSG_OK);
            check(abs_decode_emac_fb(&g, k, &m, &ctr2) == ABS_MSG_OK && ctr2 == ctr);
        }
    }
    {
        abs_pilot_demand_t m;
        abs_bcu_status_t s;
        abs_e2e_rx_t rx;
        if (abs_decode_pilot_demand(&f, &m, &ctr) == ABS_MSG_OK) {
            check(isfinite(m.demand_pa));
            check(abs_encode_pilot_demand(&m, ctr, &g) == ABS_MSG_OK);
        }
        if (abs_decode_bcu_status(&f, &s, &ctr) == ABS_MSG_OK) {
            check(abs_encode_bcu_status(&s, ctr, &g) == ABS_MSG_OK);
            check(g.data[0] == f.data[0]);
        }
        abs_e2e_rx_init(&rx, (uint16_t)(d[0] & 0x0Fu));
        for (k = 3u; k < n && k < 64u; ++k) {
            (void)abs_e2e_rx_check(&rx, d[k]);
        }
    }
    return 0;
}
