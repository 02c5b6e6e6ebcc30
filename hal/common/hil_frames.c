/* Harness-only frames HIL_TICK / HIL_ACK (hal_common/hil_frames.h), packed,
 * sealed and checked with the firmware's helpers (abs/can_frame.h, abs/e2e.h). */
#include "hal_common/hil_frames.h"

#include <stddef.h>
#include "abs/bcu.h"

static uint32_t fnv(uint32_t h, uint32_t v)
{
    uint16_t k;
    for (k = 0u; k < 4u; ++k) {
        h ^= (v >> (8u * k)) & 0xFFu;
        h *= 16777619UL;
    }
    return h;
}

#define PIL_MEMBER(h, m) fnv(fnv((h), (uint32_t)offsetof(abs_bcu_params_t, m)), \
                             (uint32_t)sizeof(((abs_bcu_params_t *)0)->m))

uint32_t abs_pil_params_layout(void)
{
    uint32_t h = fnv(2166136261UL, (uint32_t)sizeof(abs_bcu_params_t));
    h = PIL_MEMBER(h, algorithm);
    h = PIL_MEMBER(h, n_wheels);
    h = PIL_MEMBER(h, model);
    h = PIL_MEMBER(h, lambda_d);
    h = PIL_MEMBER(h, lambda_p);
    h = PIL_MEMBER(h, onset_time_s);
    h = PIL_MEMBER(h, v_min_mps);
    h = PIL_MEMBER(h, handover_speed_mps);
    h = PIL_MEMBER(h, handover_hyst_mps);
    h = PIL_MEMBER(h, handover_rate_pa_s);
    h = PIL_MEMBER(h, min_demand_pa);
    h = PIL_MEMBER(h, p_max_pa);
    h = PIL_MEMBER(h, u_max_radps);
    h = PIL_MEMBER(h, degraded_pressure_pa);
    h = PIL_MEMBER(h, ax_tau_s);
    h = PIL_MEMBER(h, lambda_auto);
    h = PIL_MEMBER(h, slipref);
    h = PIL_MEMBER(h, f1_at_reference);
    h = PIL_MEMBER(h, blf);
    h = PIL_MEMBER(h, qlf);
    h = PIL_MEMBER(h, csmc);
    h = PIL_MEMBER(h, bs);
    h = PIL_MEMBER(h, pi);
    h = PIL_MEMBER(h, pid_servo);
    h = PIL_MEMBER(h, smc);
    h = PIL_MEMBER(h, pid);
    h = PIL_MEMBER(h, etm);
    h = PIL_MEMBER(h, sensor_timeout_periods);
    h = PIL_MEMBER(h, fb_timeout_periods);
    h = PIL_MEMBER(h, demand_timeout_periods);
    h = PIL_MEMBER(h, status_every_periods);
    h = PIL_MEMBER(h, counter_max_delta);
    h = PIL_MEMBER(h, counter_max_jump);
    h = PIL_MEMBER(h, gap_hold_periods);
    h = PIL_MEMBER(h, prot);
    return h;
}

uint16_t abs_pil_fletcher16(const uint_least8_t *b, uint16_t n)
{
    uint16_t s1 = 0u;
    uint16_t s2 = 0u;
    uint16_t k;
    for (k = 0u; k < n; ++k) {
        s1 = (uint16_t)((s1 + ((uint16_t)b[k] & 0xFFu)) % 255u);
        s2 = (uint16_t)((s2 + s1) % 255u);
    }
    return (uint16_t)((uint16_t)(s2 << 8) | s1);
}

void abs_encode_hil_tick(const abs_hil_tick_t *m, uint16_t counter, abs_can_frame_t *f)
{
    abs_frame_begin(f, ABS_ID_HIL_TICK, ABS_DLC_HIL_TICK);
    abs_frame_put_octet(f, 1u, (uint32_t)counter & 0xFu);
    abs_frame_put_u16le(f, 2u, m->seq);
    abs_frame_seal(f);
}

void abs_encode_hil_ack(const abs_hil_ack_t *m, uint16_t counter, abs_can_frame_t *f)
{
    abs_frame_begin(f, ABS_ID_HIL_ACK, ABS_DLC_HIL_ACK);
    abs_frame_put_octet(f, 1u, ((uint32_t)counter & 0xFu) | (((uint32_t)m->flags & 0x3u) << 4));
    abs_frame_put_u16le(f, 2u, m->seq);
    abs_frame_put_octet(f, 4u, (m->frames > 255u) ? 255u : (uint32_t)m->frames);
    abs_frame_put_u16le(f, 6u, m->deadline_misses);
    abs_frame_seal(f);
}

abs_msg_status_t abs_decode_hil_tick(const abs_can_frame_t *f, abs_hil_tick_t *m, uint16_t *counter)
{
    abs_msg_status_t st = abs_frame_check(f, ABS_ID_HIL_TICK, ABS_DLC_HIL_TICK);
    if (st != ABS_MSG_OK) {
        return st;
    }
    if ((abs_frame_octet(f, 1u) & 0xF0u) != 0u) {
        return ABS_MSG_ERR_RANGE;
    }
    m->seq = abs_frame_get_u16le(f, 2u);
    *counter = (uint16_t)(abs_frame_octet(f, 1u) & 0xFu);
    return ABS_MSG_OK;
}

abs_msg_status_t abs_decode_hil_ack(const abs_can_frame_t *f, abs_hil_ack_t *m, uint16_t *counter)
{
    abs_msg_status_t st = abs_frame_check(f, ABS_ID_HIL_ACK, ABS_DLC_HIL_ACK);
    if (st != ABS_MSG_OK) {
        return st;
    }
    if (((abs_frame_octet(f, 1u) & 0xC0u) != 0u) || (abs_frame_octet(f, 5u) != 0u)) {
        return ABS_MSG_ERR_RANGE;
    }
    m->seq = abs_frame_get_u16le(f, 2u);
    m->flags = (uint16_t)((abs_frame_octet(f, 1u) >> 4) & 0x3u);
    m->frames = abs_frame_octet(f, 4u);
    m->deadline_misses = abs_frame_get_u16le(f, 6u);
    *counter = (uint16_t)(abs_frame_octet(f, 1u) & 0xFu);
    return ABS_MSG_OK;
}
