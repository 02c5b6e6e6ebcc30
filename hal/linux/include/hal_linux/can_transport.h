/*
 * The Linux CAN transport: one interface, three implementations chosen at run
 * time through a function-pointer table (docs/hil.md, "The Linux shim"):
 *
 *   SocketCAN  CAN_RAW on a named interface (can0, vcan0): kernel receive
 *              filters for the identifiers the node consumes, non-blocking,
 *              error frames counted (bus-off, error passive).
 *   LCM        the same classic CAN frames carried one per LCM message of type
 *              abs_lcm.can_frame_t (hal/linux/lcm/can_frame_t.lcm) on one channel
 *              (default "ABS_CAN"): the channel is the bus, every node sees
 *              every frame and filters by identifier in software.
 *   SLCAN      slcand's ASCII frame lines over a serial device or a Unix
 *              socket (unix:PATH), e.g. QEMU's UART for the M4F processor in
 *              the loop; software filtering (src/slcan.c).
 *
 * All three are non-blocking; abs_can_transport_fd() gives a descriptor to
 * poll() for "a frame may be pending". This header names what every transport
 * has; the LCM transport's own calls (its lcm_t, direct udpm publishing) are in
 * hal_linux/lcm_transport.h, the process clock in hal_linux/hal_linux.h.
 */
#ifndef HAL_LINUX_CAN_TRANSPORT_H
#define HAL_LINUX_CAN_TRANSPORT_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>
#include "abs/can_frame.h"
#include "hal/hal_can.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ABS_LCM_DEFAULT_URL     "udpm://239.255.76.67:7667?ttl=0"
#define ABS_LCM_DEFAULT_CHANNEL "ABS_CAN"
#define ABS_CAN_MAX_FILTERS     32u

typedef enum {
    ABS_CAN_TRANSPORT_SOCKETCAN = 0,
    ABS_CAN_TRANSPORT_LCM = 1,
    ABS_CAN_TRANSPORT_SLCAN = 2   /* slcand's ASCII lines over a serial device or unix:PATH (src/slcan.c) */
} abs_can_transport_kind_t;

typedef struct {
    abs_can_transport_kind_t kind;
    const char *iface;        /* SocketCAN interface name (can0, vcan0); SLCAN: device or unix:PATH */
    const char *lcm_url;      /* LCM provider URL; NULL: ABS_LCM_DEFAULT_URL */
    const char *lcm_channel;  /* LCM channel carrying the bus; NULL: ABS_LCM_DEFAULT_CHANNEL */
    uint32_t rx_ids[ABS_CAN_MAX_FILTERS]; /* identifiers this node receives */
    uint16_t n_rx_ids;
} abs_can_transport_config_t;

typedef struct abs_can_transport abs_can_transport_t;

typedef struct {
    const char *name;
    /* HAL_CAN_OK, HAL_CAN_BUSY (queue full: dropped), HAL_CAN_ERR_PARAM, HAL_CAN_ERR_HW */
    hal_can_status_t (*send)(abs_can_transport_t *t, const abs_can_frame_t *f);
    /* HAL_CAN_OK (one frame) or HAL_CAN_EMPTY; never blocks */
    hal_can_status_t (*receive)(abs_can_transport_t *t, abs_can_frame_t *f);
    int (*fd)(abs_can_transport_t *t);
    void (*close)(abs_can_transport_t *t);
    /* frames already decoded into the transport's own queue, not yet taken
     * (waiting on fd() would miss them); NULL: the transport keeps none */
    bool (*pending)(abs_can_transport_t *t);
} abs_can_transport_ops_t;

struct abs_can_transport {
    const abs_can_transport_ops_t *ops;
    void *impl;
    abs_can_transport_config_t cfg;
    hal_can_stats_t stats;
    uint32_t error_frames;       /* SocketCAN error frames received */
    uint16_t pending_error_events;
};

/* Opens the transport. On failure returns false and writes a one-line,
 * actionable message into err (e.g. "this kernel has no CAN support"). */
bool abs_can_transport_open(abs_can_transport_t *t, const abs_can_transport_config_t *cfg,
                            char *err, size_t err_len);
void abs_can_transport_close(abs_can_transport_t *t);

hal_can_status_t abs_can_transport_send(abs_can_transport_t *t, const abs_can_frame_t *f);
hal_can_status_t abs_can_transport_receive(abs_can_transport_t *t, abs_can_frame_t *f);
int abs_can_transport_fd(abs_can_transport_t *t);

/* Waits until a frame may be pending or the absolute CLOCK_MONOTONIC time
 * deadline_ns passes; true if the descriptor became readable. */
bool abs_can_transport_wait(abs_can_transport_t *t, int64_t deadline_ns);

/* true if id is in the receive filter list. */
bool abs_can_transport_accepts(const abs_can_transport_t *t, uint32_t id);

/* "socketcan" / "lcm" / "slcan" -> kind. */
bool abs_can_transport_kind_from_name(const char *name, abs_can_transport_kind_t *out);

#ifdef __cplusplus
}
#endif

#endif /* HAL_LINUX_CAN_TRANSPORT_H */
