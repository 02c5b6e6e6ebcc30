/*
 * Harness-only frames of the HIL rig (docs/messages.md, "Harness-only frames").
 * They never appear on the aircraft bus: the plant process sends HIL_TICK after
 * a period's sensor frames, and the BCU process answers every BCU step with
 * HIL_ACK. In lockstep the tick is the BCU's clock; in real time it is only a
 * marker from which the plant measures sensor-to-command latency.
 *
 * Both carry the same E2E protection as every frame of docs/abs.dbc (byte 0
 * CRC-8 SAE J1850 over ID low, ID high, bytes 1..dlc-1; byte 1 bits 3:0 alive
 * counter), so a candump of a lockstep run decodes completely with the DBC.
 * The BCU shim intercepts them: the firmware (abs_bcu_rx_frame) never sees them
 * and the scorer does not count them in the bus load.
 */
#ifndef HAL_COMMON_HIL_FRAMES_H
#define HAL_COMMON_HIL_FRAMES_H

#include <stdint.h>
#include <stdbool.h>
#include "abs/messages.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ABS_ID_HIL_TICK  0x7F0u /* plant -> BCU, last frame of every plant period, DLC 4 (harness only) */
#define ABS_ID_HIL_ACK   0x7F1u /* BCU -> plant, after every BCU step, DLC 8 (harness only) */

#define ABS_DLC_HIL_TICK 4u
#define ABS_DLC_HIL_ACK  8u

/* Processor in the loop only (docs/dsp.md): the plant hands the scenario's
 * parameter set to a target BCU, which has no scenario loader. BEGIN: size
 * (u16), layout fingerprint (u32, abs_pil_params_layout), Fletcher-16 of the
 * bytes (u16); then DATA frames: byte offset (u16) and 6 bytes. The target
 * refuses a set whose size or layout differs from its own. */
#define ABS_ID_PIL_PARAM_BEGIN 0x7F2u
#define ABS_ID_PIL_PARAM_DATA  0x7F3u
#define ABS_PIL_PARAM_CHUNK    6u

#define ABS_HIL_ACK_READY 0x1u  /* flags: the BCU is up and waits for ticks (no step answered) */
#define ABS_HIL_ACK_STALE 0x2u  /* flags: real time only; no new tick since the last step */

typedef struct {
    uint16_t seq;            /* plant period number mod 2^16 */
} abs_hil_tick_t;

typedef struct {
    uint16_t seq;            /* sequence number of the tick this step answers */
    uint16_t flags;          /* ABS_HIL_ACK_* (2 bits) */
    uint16_t frames;         /* BCU frames sent by this step before the ack (0..255) */
    uint16_t deadline_misses;/* BCU periods that started late, saturating at 65535 */
} abs_hil_ack_t;

void abs_encode_hil_tick(const abs_hil_tick_t *m, uint16_t counter, abs_can_frame_t *f);
void abs_encode_hil_ack(const abs_hil_ack_t *m, uint16_t counter, abs_can_frame_t *f);
/* ID, DLC, CRC and reserved-bit checks like the firmware's decoders. */
abs_msg_status_t abs_decode_hil_tick(const abs_can_frame_t *f, abs_hil_tick_t *m, uint16_t *counter);
abs_msg_status_t abs_decode_hil_ack(const abs_can_frame_t *f, abs_hil_ack_t *m, uint16_t *counter);

/* FNV-1a over sizeof(abs_bcu_params_t) and the offset and size of each of
 * its members: equal on two compilers only if they lay the struct out alike. */
uint32_t abs_pil_params_layout(void);
uint16_t abs_pil_fletcher16(const uint_least8_t *b, uint16_t n);

#ifdef __cplusplus
}
#endif

#endif /* HAL_COMMON_HIL_FRAMES_H */
