/*
 * E2E protection of the BCU's frames in the style of AUTOSAR profile 11
 * (src/e2e.c, docs/messages.md):
 *   byte 0        CRC-8 SAE J1850 over (CAN ID low byte, CAN ID high byte, bytes 1..dlc-1)
 *   byte 1 [3:0]  4-bit alive counter, +1 (mod 16) per transmission
 * The sender seals a frame (abs_frame_seal); the receiver checks ID, DLC and
 * CRC (abs_frame_check) and supervises each stream's alive counter with an
 * abs_e2e_rx_t. No state outside the caller's abs_e2e_rx_t.
 */
#ifndef ABS_E2E_H
#define ABS_E2E_H

#include <stdint.h>
#include <stdbool.h>
#include "abs/can_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/* CRC-8 SAE J1850: poly 0x1D, init 0xFF, final XOR 0xFF ("123456789" -> 0x4B). */
uint16_t abs_crc8_j1850(const uint_least8_t *bytes, uint16_t n);

/* The E2E CRC of a frame: CRC-8 SAE J1850 over (ID low byte, ID high byte,
 * data bytes 1..dlc-1); byte 0 carries it. For frames outside this message
 * set that follow the same scheme (the harness-only HIL frames). */
uint16_t abs_frame_crc(const abs_can_frame_t *f);

/* Write the frame's E2E CRC into byte 0 (after every other byte is set). */
static inline void abs_frame_seal(abs_can_frame_t *f)
{
    abs_frame_put_octet(f, 0u, (uint32_t)abs_frame_crc(f));
}

/* ID, DLC and CRC checks shared by every decoder, in this order. */
static inline abs_msg_status_t abs_frame_check(const abs_can_frame_t *f, uint32_t id, uint16_t dlc)
{
    if (f->id != id) {
        return ABS_MSG_ERR_ID;
    }
    if (f->dlc != dlc) {
        return ABS_MSG_ERR_DLC;
    }
    if (abs_frame_crc(f) != abs_frame_octet(f, 0u)) {
        return ABS_MSG_ERR_CRC;
    }
    return ABS_MSG_OK;
}

/* Receiver-side alive-counter supervision of one message stream. */
typedef struct {
    uint16_t last;           /* last accepted counter */
    bool     valid;          /* a counter has been accepted since reset */
    uint16_t max_delta;      /* largest accepted advance (1 = no loss tolerated) */
} abs_e2e_rx_t;

void abs_e2e_rx_init(abs_e2e_rx_t *rx, uint16_t max_delta);
void abs_e2e_rx_reset(abs_e2e_rx_t *rx);
/* OK (and accept), ERR_REPEAT (delta 0) or ERR_COUNTER (delta > max_delta; the
 * counter is re-synchronised to the new value so one loss gives one error). */
abs_msg_status_t abs_e2e_rx_check(abs_e2e_rx_t *rx, uint16_t counter);

#ifdef __cplusplus
}
#endif

#endif /* ABS_E2E_H */
