/*
 * Codec of the BCU message set; the schema is docs/abs.dbc, the layout table
 * docs/messages.md. Packing is done by the helpers of can_frame.h (shifts and
 * masks on octets held in uint_least8_t, 16 bits wide on the C28x), sealing
 * and checking by those of e2e.h.
 *
 * Encoders validate every signal before writing anything, so a refused
 * message leaves *f untouched. Decoders work on locals and fill *m and
 * *counter only on ABS_MSG_OK.
 */
#include "abs/messages.h"

/* raw = round(physical * scale); physical = raw * factor (docs/abs.dbc). */
#define WHEEL_SPEED_SCALE    100.0f   /* 0.01 rad/s per bit */
#define WHEEL_SPEED_FACTOR   0.01f
#define WHEEL_SPEED_MAX      600.0f
#define WHEEL_SPEED_RAW_MAX  60000u

#define GROUND_SPEED_SCALE   100.0f   /* 0.01 m/s per bit */
#define GROUND_SPEED_FACTOR  0.01f
#define GROUND_SPEED_MAX     150.0f
#define GROUND_SPEED_RAW_MAX 15000u

#define PRESSURE_SCALE       0.005f   /* 200 Pa per bit */
#define PRESSURE_FACTOR      200.0f
#define PRESSURE_MAX         12.0e6f
#define PRESSURE_RAW_MAX     60000u

#define MOTOR_SPEED_SCALE    20.0f    /* 0.05 rad/s per bit, two's complement */
#define MOTOR_SPEED_FACTOR   0.05f
#define MOTOR_SPEED_MAX      1500.0f
#define MOTOR_SPEED_RAW_MAX  30000

#define COUNTER_MASK         0x0Fu

/* --------------------------------------------------------------- scaling */

/* Round half away from zero without going through double. |v| < 2^24. */
static int32_t round_to_i32(float v)
{
    if (v >= 0.0f) {
        return (int32_t)(v + 0.5f);
    }
    return -(int32_t)(0.5f - v);
}

/* false for NaN, +-Inf and anything outside [0, max]; the comparisons are
 * written so that NaN fails them. */
static bool scale_unsigned(float x, float max, float scale, uint16_t *raw)
{
    if (!(x >= 0.0f) || !(x <= max)) {
        return false;
    }
    *raw = (uint16_t)round_to_i32(x * scale);
    return true;
}

static bool scale_signed(float x, float max, float scale, uint16_t *raw)
{
    int32_t r;
    if (!(x >= -max) || !(x <= max)) {
        return false;
    }
    r = round_to_i32(x * scale);
    /* Two's complement by arithmetic on non-negative values only. */
    if (r < 0) {
        *raw = (uint16_t)(uint32_t)(int32_t)(65536 + r);
    } else {
        *raw = (uint16_t)(uint32_t)r;
    }
    return true;
}

static int32_t int16_from_raw(uint16_t raw)
{
    if (raw >= 0x8000u) {
        return (int32_t)raw - 65536;
    }
    return (int32_t)raw;
}

/* ------------------------------------------------------------ RDU_SENSOR */

static uint32_t rdu_sensor_id(uint16_t bank)
{
    return (bank == 0u) ? ABS_ID_RDU_SENSOR_A : ABS_ID_RDU_SENSOR_B;
}

/* b1[5], b1[6], b1[7]: wheel 0, wheel 1 and the ground speed flagged invalid */
#define RDU_W0_INVALID 0x20u
#define RDU_W1_INVALID 0x40u
#define RDU_VG_INVALID 0x80u

abs_msg_status_t abs_encode_rdu_sensor(const abs_rdu_sensor_t *m, uint16_t bank, uint16_t counter, abs_can_frame_t *f)
{
    abs_msg_status_t st = ABS_MSG_OK;
    uint16_t w0 = 0u;
    uint16_t w1 = 0u;
    uint16_t vg = 0u;

    if (bank > 1u) {
        st = ABS_MSG_ERR_ID;
    } else if ((!m->wheel_invalid[0] &&
                !scale_unsigned(m->wheel_speed_radps[0], WHEEL_SPEED_MAX, WHEEL_SPEED_SCALE, &w0)) ||
               (!m->wheel_invalid[1] &&
                !scale_unsigned(m->wheel_speed_radps[1], WHEEL_SPEED_MAX, WHEEL_SPEED_SCALE, &w1)) ||
               (!m->ground_invalid &&
                !scale_unsigned(m->ground_speed_mps, GROUND_SPEED_MAX, GROUND_SPEED_SCALE, &vg))) {
        st = ABS_MSG_ERR_RANGE;
    } else {
        /* an invalid signal is sent as 0 */
        uint32_t b1 = ((uint32_t)counter & COUNTER_MASK) | (m->weight_on_wheels ? 0x10u : 0u) |
                      (m->wheel_invalid[0] ? RDU_W0_INVALID : 0u) | (m->wheel_invalid[1] ? RDU_W1_INVALID : 0u) |
                      (m->ground_invalid ? RDU_VG_INVALID : 0u);
        abs_frame_begin(f, rdu_sensor_id(bank), ABS_DLC_RDU_SENSOR);
        abs_frame_put_octet(f, 1u, b1);
        abs_frame_put_u16le(f, 2u, w0);
        abs_frame_put_u16le(f, 4u, w1);
        abs_frame_put_u16le(f, 6u, vg);
        abs_frame_seal(f);
    }
    return st;
}

abs_msg_status_t abs_decode_rdu_sensor(const abs_can_frame_t *f, uint16_t bank, abs_rdu_sensor_t *m, uint16_t *counter)
{
    abs_msg_status_t st;
    uint16_t b1;
    uint16_t w0;
    uint16_t w1;
    uint16_t vg;

    if (bank > 1u) {
        return ABS_MSG_ERR_ID;
    }
    st = abs_frame_check(f, rdu_sensor_id(bank), ABS_DLC_RDU_SENSOR);
    if (st != ABS_MSG_OK) {
        return st;
    }
    b1 = abs_frame_octet(f, 1u);
    w0 = abs_frame_get_u16le(f, 2u);
    w1 = abs_frame_get_u16le(f, 4u);
    vg = abs_frame_get_u16le(f, 6u);
    /* an invalid signal must be sent as 0: anything else is a corrupt frame */
    if ((w0 > (((b1 & RDU_W0_INVALID) != 0u) ? 0u : WHEEL_SPEED_RAW_MAX)) ||
        (w1 > (((b1 & RDU_W1_INVALID) != 0u) ? 0u : WHEEL_SPEED_RAW_MAX)) ||
        (vg > (((b1 & RDU_VG_INVALID) != 0u) ? 0u : GROUND_SPEED_RAW_MAX))) {
        return ABS_MSG_ERR_RANGE;
    }

    m->wheel_speed_radps[0] = (float)w0 * WHEEL_SPEED_FACTOR;
    m->wheel_speed_radps[1] = (float)w1 * WHEEL_SPEED_FACTOR;
    m->ground_speed_mps = (float)vg * GROUND_SPEED_FACTOR;
    m->weight_on_wheels = (b1 & 0x10u) != 0u;
    m->wheel_invalid[0] = (b1 & RDU_W0_INVALID) != 0u;
    m->wheel_invalid[1] = (b1 & RDU_W1_INVALID) != 0u;
    m->ground_invalid = (b1 & RDU_VG_INVALID) != 0u;
    *counter = (uint16_t)(b1 & COUNTER_MASK);
    return ABS_MSG_OK;
}

/* --------------------------------------------------------------- EMAC_FB */

abs_msg_status_t abs_encode_emac_fb(const abs_emac_fb_t *m, uint16_t index, uint16_t counter, abs_can_frame_t *f)
{
    uint16_t p;

    if (index >= ABS_MAX_WHEELS) {
        return ABS_MSG_ERR_ID;
    }
    if (!scale_unsigned(m->pressure_pa, PRESSURE_MAX, PRESSURE_SCALE, &p)) {
        return ABS_MSG_ERR_RANGE;
    }

    abs_frame_begin(f, ABS_ID_EMAC_FB_BASE + (uint32_t)index, ABS_DLC_EMAC_FB);
    abs_frame_put_octet(f, 1u, ((uint32_t)counter & COUNTER_MASK) | (m->emac_fault ? 0x10u : 0u) |
                         (m->emac_saturated ? 0x20u : 0u));
    abs_frame_put_u16le(f, 2u, p);
    abs_frame_put_octet(f, 4u, (uint32_t)(m->cmd_stamp & 0xFFu));
    abs_frame_seal(f);
    return ABS_MSG_OK;
}

abs_msg_status_t abs_decode_emac_fb(const abs_can_frame_t *f, uint16_t index, abs_emac_fb_t *m, uint16_t *counter)
{
    abs_msg_status_t st;
    uint16_t b1;
    uint16_t b4;
    uint16_t p;

    if (index >= ABS_MAX_WHEELS) {
        return ABS_MSG_ERR_ID;
    }
    st = abs_frame_check(f, ABS_ID_EMAC_FB_BASE + (uint32_t)index, ABS_DLC_EMAC_FB);
    if (st != ABS_MSG_OK) {
        return st;
    }
    b1 = abs_frame_octet(f, 1u);
    p = abs_frame_get_u16le(f, 2u);
    b4 = abs_frame_octet(f, 4u);
    if (((b1 & 0xC0u) != 0u) || (p > PRESSURE_RAW_MAX)) {
        return ABS_MSG_ERR_RANGE;
    }

    m->pressure_pa = (float)p * PRESSURE_FACTOR;
    m->emac_fault = (b1 & 0x10u) != 0u;
    m->emac_saturated = (b1 & 0x20u) != 0u;
    m->cmd_stamp = b4;
    *counter = (uint16_t)(b1 & COUNTER_MASK);
    return ABS_MSG_OK;
}

/* ---------------------------------------------------------- PILOT_DEMAND */

abs_msg_status_t abs_encode_pilot_demand(const abs_pilot_demand_t *m, uint16_t counter, abs_can_frame_t *f)
{
    uint16_t p;

    if (!scale_unsigned(m->demand_pa, PRESSURE_MAX, PRESSURE_SCALE, &p)) {
        return ABS_MSG_ERR_RANGE;
    }

    if (m->cmd_echo > 0xFFu) {
        return ABS_MSG_ERR_RANGE;
    }

    abs_frame_begin(f, ABS_ID_PILOT_DEMAND, ABS_DLC_PILOT_DEMAND);
    abs_frame_put_octet(f, 1u, ((uint32_t)counter & COUNTER_MASK) | (m->parking ? 0x10u : 0u) |
                                   (m->echo_valid ? 0x20u : 0u));
    abs_frame_put_u16le(f, 2u, p);
    abs_frame_put_octet(f, 4u, m->echo_valid ? (uint32_t)m->cmd_echo : 0u);
    abs_frame_seal(f);
    return ABS_MSG_OK;
}

abs_msg_status_t abs_decode_pilot_demand(const abs_can_frame_t *f, abs_pilot_demand_t *m, uint16_t *counter)
{
    abs_msg_status_t st;
    uint16_t b1;
    uint16_t p;
    uint16_t b4;

    st = abs_frame_check(f, ABS_ID_PILOT_DEMAND, ABS_DLC_PILOT_DEMAND);
    if (st != ABS_MSG_OK) {
        return st;
    }
    b1 = abs_frame_octet(f, 1u);
    p = abs_frame_get_u16le(f, 2u);
    b4 = abs_frame_octet(f, 4u);
    /* reserved bits 0; without an echo its byte is 0 too */
    if (((b1 & 0xC0u) != 0u) || (p > PRESSURE_RAW_MAX) || (((b1 & 0x20u) == 0u) && (b4 != 0u))) {
        return ABS_MSG_ERR_RANGE;
    }

    m->demand_pa = (float)p * PRESSURE_FACTOR;
    m->parking = (b1 & 0x10u) != 0u;
    m->echo_valid = (b1 & 0x20u) != 0u;
    m->cmd_echo = b4;
    *counter = (uint16_t)(b1 & COUNTER_MASK);
    return ABS_MSG_OK;
}

/* --------------------------------------------------------------- BCU_CMD */

static uint32_t bcu_cmd_id(uint16_t bank)
{
    return (bank == 0u) ? ABS_ID_BCU_CMD_A : ABS_ID_BCU_CMD_B;
}

abs_msg_status_t abs_encode_bcu_cmd(const abs_bcu_cmd_t *m, uint16_t bank, uint16_t counter, abs_can_frame_t *f)
{
    uint16_t s0;
    uint16_t s1;

    if (bank > 1u) {
        return ABS_MSG_ERR_ID;
    }
    if (!scale_signed(m->motor_speed_radps[0], MOTOR_SPEED_MAX, MOTOR_SPEED_SCALE, &s0) ||
        !scale_signed(m->motor_speed_radps[1], MOTOR_SPEED_MAX, MOTOR_SPEED_SCALE, &s1)) {
        return ABS_MSG_ERR_RANGE;
    }

    abs_frame_begin(f, bcu_cmd_id(bank), ABS_DLC_BCU_CMD);
    /* echo is an alive counter too: taken mod 16 like counter. */
    abs_frame_put_octet(f, 1u, ((uint32_t)counter & COUNTER_MASK) | (((uint32_t)m->echo & COUNTER_MASK) << 4));
    abs_frame_put_u16le(f, 2u, s0);
    abs_frame_put_u16le(f, 4u, s1);
    abs_frame_put_octet(f, 6u, (uint32_t)(m->stamp & 0xFFu));
    abs_frame_seal(f);
    return ABS_MSG_OK;
}

abs_msg_status_t abs_decode_bcu_cmd(const abs_can_frame_t *f, uint16_t bank, abs_bcu_cmd_t *m, uint16_t *counter)
{
    abs_msg_status_t st;
    uint16_t b1;
    int32_t s0;
    int32_t s1;

    if (bank > 1u) {
        return ABS_MSG_ERR_ID;
    }
    st = abs_frame_check(f, bcu_cmd_id(bank), ABS_DLC_BCU_CMD);
    if (st != ABS_MSG_OK) {
        return st;
    }
    b1 = abs_frame_octet(f, 1u);
    s0 = int16_from_raw(abs_frame_get_u16le(f, 2u));
    s1 = int16_from_raw(abs_frame_get_u16le(f, 4u));
    if ((s0 < -MOTOR_SPEED_RAW_MAX) || (s0 > MOTOR_SPEED_RAW_MAX) ||
        (s1 < -MOTOR_SPEED_RAW_MAX) || (s1 > MOTOR_SPEED_RAW_MAX)) {
        return ABS_MSG_ERR_RANGE;
    }

    m->motor_speed_radps[0] = (float)s0 * MOTOR_SPEED_FACTOR;
    m->motor_speed_radps[1] = (float)s1 * MOTOR_SPEED_FACTOR;
    m->echo = (uint16_t)((b1 >> 4) & COUNTER_MASK);
    m->stamp = abs_frame_octet(f, 6u);
    *counter = (uint16_t)(b1 & COUNTER_MASK);
    return ABS_MSG_OK;
}

/* ------------------------------------------------------------ BCU_STATUS */

abs_msg_status_t abs_encode_bcu_status(const abs_bcu_status_t *m, uint16_t counter, abs_can_frame_t *f)
{
    if ((m->wheel_modes > 0xFFu) || (m->follow_pedal > 0xFu)) {
        return ABS_MSG_ERR_RANGE;
    }

    abs_frame_begin(f, ABS_ID_BCU_STATUS, ABS_DLC_BCU_STATUS);
    abs_frame_put_octet(f, 1u, ((uint32_t)counter & COUNTER_MASK) | ((uint32_t)m->follow_pedal << 4));
    abs_frame_put_u16le(f, 2u, m->status_word);
    abs_frame_put_u16le(f, 4u, m->fault_word);
    abs_frame_put_octet(f, 6u, (uint32_t)m->wheel_modes);
    /* A saturating counter: 255 means "255 or more". */
    abs_frame_put_octet(f, 7u, (m->bus_errors > 0xFFu) ? 0xFFu : (uint32_t)m->bus_errors);
    abs_frame_seal(f);
    return ABS_MSG_OK;
}

abs_msg_status_t abs_decode_bcu_status(const abs_can_frame_t *f, abs_bcu_status_t *m, uint16_t *counter)
{
    abs_msg_status_t st;
    uint16_t b1;

    st = abs_frame_check(f, ABS_ID_BCU_STATUS, ABS_DLC_BCU_STATUS);
    if (st != ABS_MSG_OK) {
        return st;
    }
    b1 = abs_frame_octet(f, 1u);

    m->follow_pedal = (uint16_t)((b1 >> 4) & 0xFu);
    m->status_word = abs_frame_get_u16le(f, 2u);
    m->fault_word = abs_frame_get_u16le(f, 4u);
    m->wheel_modes = abs_frame_octet(f, 6u);
    m->bus_errors = abs_frame_octet(f, 7u);
    *counter = (uint16_t)(b1 & COUNTER_MASK);
    return ABS_MSG_OK;
}
