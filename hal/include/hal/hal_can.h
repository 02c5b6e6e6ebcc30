/*
 * HAL CAN: classic CAN 2.0A frames in and out of the BCU.
 *
 * Frames are abs_can_frame_t (firmware/include/abs/can_frame.h): data[k] holds
 * one octet whatever CHAR_BIT is, so the same frame type works on the C28x
 * (16-bit char), on Cortex-M and in a Linux process.
 *
 * Implemented once per target, chosen at link time:
 *   hal/c28x/   eCAN-A, one mailbox per message of docs/abs.dbc
 *   hal/linux/  SocketCAN or LCM behind one run-time transport interface
 *
 * None of these functions block. Receive filtering is part of the transport:
 * only the identifiers the BCU consumes are delivered (the DSP has one receive
 * mailbox per such message; SocketCAN installs filters).
 */
#ifndef HAL_CAN_H
#define HAL_CAN_H

#include <stdint.h>
#include <stdbool.h>
#include "abs/can_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    HAL_CAN_OK = 0,
    HAL_CAN_EMPTY,        /* receive: nothing pending */
    HAL_CAN_BUSY,         /* send: the previous frame with this ID is still queued; frame dropped */
    HAL_CAN_ERR_ID,       /* send: no transmit slot for this identifier */
    HAL_CAN_ERR_PARAM,    /* NULL pointer, DLC > 8, or an unsupported bit rate */
    HAL_CAN_ERR_BUS_OFF,  /* send: controller is bus-off; frame dropped */
    HAL_CAN_ERR_HW        /* the controller did not respond (init timed out) */
} hal_can_status_t;

/* Controller health, as far as the target can tell. */
typedef struct {
    uint32_t frames_rx;
    uint32_t frames_tx;          /* frames queued for transmission */
    uint32_t tx_dropped;         /* HAL_CAN_BUSY and HAL_CAN_ERR_BUS_OFF results */
    uint32_t rx_overruns;        /* a frame was overwritten before it was read */
    uint32_t bus_off_events;     /* entries into bus-off */
    uint32_t error_passive_events;
    uint16_t tx_error_counter;   /* TEC, 0..255 */
    uint16_t rx_error_counter;   /* REC, 0..255 */
    bool     bus_off;
    bool     error_passive;
} hal_can_stats_t;

/* Initialises the controller at bitrate_bps (the BCU uses 1 000 000). */
hal_can_status_t hal_can_init(uint32_t bitrate_bps);

/* Queues one frame for transmission. */
hal_can_status_t hal_can_send(const abs_can_frame_t *f);

/* Takes one received frame (HAL_CAN_OK) or reports HAL_CAN_EMPTY. */
hal_can_status_t hal_can_receive(abs_can_frame_t *f);

/* Samples the controller's error state and counters (call once per period). */
void hal_can_poll_status(void);

/* Copies the current statistics. */
void hal_can_get_stats(hal_can_stats_t *s);

/* Bus-level error events (bus-off and error-passive entries) since the last
 * call, saturated to 0xFFFF; the caller hands them to abs_bcu_report_bus_errors
 * so that they appear in BCU_STATUS.bus_errors. */
uint16_t hal_can_take_error_events(void);

#ifdef __cplusplus
}
#endif

#endif /* HAL_CAN_H */
