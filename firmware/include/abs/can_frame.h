/*
 * One classic CAN frame and the helpers that pack and unpack it: the frame
 * type every layer passes around (firmware, HAL, harness), the status a codec
 * returns, and octet / little-endian 16-bit access by shifts and masks.
 *
 * data[k] holds one octet (0..255) in a uint_least8_t, which is 16 bits wide
 * on the C28x: every read is masked with 0xFF and every write stores only the
 * low 8 bits, so no helper assumes an 8-bit char. Arithmetic that shifts by 8
 * is done in uint32_t so that it never touches a 16-bit signed int.
 *
 * The helpers are static inline: the message codec calls them a few dozen
 * times per BCU period (docs/performance.md). Sealing and checking a frame's
 * E2E CRC are in e2e.h.
 */
#ifndef ABS_CAN_FRAME_H
#define ABS_CAN_FRAME_H

#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ABS_CAN_OCTET_MASK 0xFFu

/* One classic CAN frame. data[k] holds one octet (0..255) whatever CHAR_BIT is. */
typedef struct {
    uint32_t id;             /* 11-bit identifier */
    uint16_t dlc;            /* 0..8 */
    uint_least8_t data[8];
} abs_can_frame_t;

typedef enum {
    ABS_MSG_OK = 0,
    ABS_MSG_ERR_ID,          /* frame ID is not the message asked for */
    ABS_MSG_ERR_DLC,         /* wrong data length code */
    ABS_MSG_ERR_CRC,         /* CRC-8 mismatch */
    ABS_MSG_ERR_COUNTER,     /* alive counter jumped (a frame was lost) */
    ABS_MSG_ERR_REPEAT,      /* alive counter did not advance (stale frame) */
    ABS_MSG_ERR_RANGE        /* a signal is outside its valid range, or NaN/Inf on encode */
} abs_msg_status_t;

/* Octet k (0..7) of f, 0..255. */
static inline uint16_t abs_frame_octet(const abs_can_frame_t *f, uint16_t k)
{
    return (uint16_t)((uint16_t)f->data[k] & ABS_CAN_OCTET_MASK);
}

/* The little-endian 16-bit value in octets k and k+1. */
static inline uint16_t abs_frame_get_u16le(const abs_can_frame_t *f, uint16_t k)
{
    uint32_t lo = (uint32_t)abs_frame_octet(f, k);
    uint32_t hi = (uint32_t)abs_frame_octet(f, (uint16_t)(k + 1u));
    return (uint16_t)(lo | (hi << 8));
}

/* Octet k of f set to the low 8 bits of v. */
static inline void abs_frame_put_octet(abs_can_frame_t *f, uint16_t k, uint32_t v)
{
    f->data[k] = (uint_least8_t)(v & ABS_CAN_OCTET_MASK);
}

/* v little-endian into octets k and k+1. */
static inline void abs_frame_put_u16le(abs_can_frame_t *f, uint16_t k, uint16_t v)
{
    abs_frame_put_octet(f, k, (uint32_t)v);
    abs_frame_put_octet(f, (uint16_t)(k + 1u), (uint32_t)v >> 8);
}

/* Start a frame: ID, DLC, all data zero (unused bytes and reserved bits). */
static inline void abs_frame_begin(abs_can_frame_t *f, uint32_t id, uint16_t dlc)
{
    uint16_t k;
    f->id = id;
    f->dlc = dlc;
    for (k = 0u; k < 8u; ++k) {
        f->data[k] = 0u;
    }
}

/* Worst-case length in bits of a classic base-format frame with this DLC,
 * stuff bits counted worst case and the 3-bit interframe space included:
 * 8*dlc + 47 + floor((34 + 8*dlc - 1) / 4). */
uint16_t abs_can_frame_bits_worst(uint16_t dlc);

#ifdef __cplusplus
}
#endif

#endif /* ABS_CAN_FRAME_H */
