/* Harness-only frames HIL_TICK / HIL_ACK (hal_linux/hil_frames.h). */
#include "hal_linux/hil_frames.h"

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
