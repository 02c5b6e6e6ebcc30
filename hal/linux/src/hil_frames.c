/* Harness-only frames HIL_TICK / HIL_ACK (hal_linux/hil_frames.h). */
#include "hal_linux/hil_frames.h"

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

static void hil_begin(abs_can_frame_t *f, uint32_t id, uint16_t dlc)
{
    uint16_t k;
    f->id = id;
    f->dlc = dlc;
    for (k = 0u; k < 8u; ++k) {
        f->data[k] = 0u;
    }
}

static void put_u16(abs_can_frame_t *f, uint16_t k, uint16_t v)
{
    f->data[k] = (uint_least8_t)(v & 0xFFu);
    f->data[k + 1u] = (uint_least8_t)((v >> 8) & 0xFFu);
}

static uint16_t get_u16(const abs_can_frame_t *f, uint16_t k)
{
    return (uint16_t)((f->data[k] & 0xFFu) | ((f->data[k + 1u] & 0xFFu) << 8));
}

static abs_msg_status_t hil_check(const abs_can_frame_t *f, uint32_t id, uint16_t dlc)
{
    if (f->id != id) {
        return ABS_MSG_ERR_ID;
    }
    if (f->dlc != dlc) {
        return ABS_MSG_ERR_DLC;
    }
    if ((f->data[0] & 0xFFu) != abs_frame_crc(f)) {
        return ABS_MSG_ERR_CRC;
    }
    return ABS_MSG_OK;
}

void abs_encode_hil_tick(const abs_hil_tick_t *m, uint16_t counter, abs_can_frame_t *f)
{
    hil_begin(f, ABS_ID_HIL_TICK, ABS_DLC_HIL_TICK);
    f->data[1] = (uint_least8_t)(counter & 0xFu);
    put_u16(f, 2u, m->seq);
    f->data[0] = (uint_least8_t)abs_frame_crc(f);
}

void abs_encode_hil_ack(const abs_hil_ack_t *m, uint16_t counter, abs_can_frame_t *f)
{
    hil_begin(f, ABS_ID_HIL_ACK, ABS_DLC_HIL_ACK);
    f->data[1] = (uint_least8_t)((counter & 0xFu) | ((m->flags & 0x3u) << 4));
    put_u16(f, 2u, m->seq);
    f->data[4] = (uint_least8_t)((m->frames > 255u ? 255u : m->frames) & 0xFFu);
    put_u16(f, 6u, m->deadline_misses);
    f->data[0] = (uint_least8_t)abs_frame_crc(f);
}

abs_msg_status_t abs_decode_hil_tick(const abs_can_frame_t *f, abs_hil_tick_t *m, uint16_t *counter)
{
    abs_msg_status_t st = hil_check(f, ABS_ID_HIL_TICK, ABS_DLC_HIL_TICK);
    if (st != ABS_MSG_OK) {
        return st;
    }
    if ((f->data[1] & 0xF0u) != 0u) {
        return ABS_MSG_ERR_RANGE;
    }
    m->seq = get_u16(f, 2u);
    *counter = (uint16_t)(f->data[1] & 0xFu);
    return ABS_MSG_OK;
}

abs_msg_status_t abs_decode_hil_ack(const abs_can_frame_t *f, abs_hil_ack_t *m, uint16_t *counter)
{
    abs_msg_status_t st = hil_check(f, ABS_ID_HIL_ACK, ABS_DLC_HIL_ACK);
    if (st != ABS_MSG_OK) {
        return st;
    }
    if (((f->data[1] & 0xC0u) != 0u) || ((f->data[5] & 0xFFu) != 0u)) {
        return ABS_MSG_ERR_RANGE;
    }
    m->seq = get_u16(f, 2u);
    m->flags = (uint16_t)((f->data[1] >> 4) & 0x3u);
    m->frames = (uint16_t)(f->data[4] & 0xFFu);
    m->deadline_misses = get_u16(f, 6u);
    *counter = (uint16_t)(f->data[1] & 0xFu);
    return ABS_MSG_OK;
}
