/*
 * The BCU period task, one for every target (docs/hal.md "The BCU task").
 *
 * C99 on the HAL (hal.h) and the firmware (abs/bcu.h) only. One period is
 *
 *   abs_bcu_task_drain   hal_can_receive -> abs_bcu_rx_frame, every pending
 *                        frame up to rx_max; a frame with the identifier
 *                        end_id (the harness's HIL_TICK) is not the BCU's:
 *                        it ends the drain and is handed back to the target
 *   abs_bcu_task_step    hal_time_take_overruns -> abs_bcu_report_overruns,
 *                        hal_can_poll_status, hal_can_take_error_events ->
 *                        abs_bcu_report_bus_errors, abs_bcu_step, hal_can_send
 *                        of each frame produced, HAL_FAULT_BCU from
 *                        abs_bcu_fault_output, hal_watchdog_service_period
 *
 * and abs_bcu_task_period is the two in that order (the F28335 timer ISR).
 * What stays per target is the HAL implementation (timer, CAN, GPIO, clock)
 * and the target's period source: the DSP's timer interrupt acknowledges and
 * counts its tick before calling abs_bcu_task_period; the Linux process
 * drains until the plant's HIL_TICK (end_id) and then steps, sending its
 * HIL_ACK after abs_bcu_task_step.
 *
 * There is no function pointer in the task: the stack bound of the period
 * (tests/dsp/stack_bound.py) refuses indirect calls, so target-specific
 * frames are handed back by identifier instead of through a callback.
 *
 * The task has no state of its own beyond this context struct, which the
 * target owns (on the DSP a field of c28x_dev): no heap, no statics.
 */
#ifndef APP_BCU_TASK_H
#define APP_BCU_TASK_H

#include <stdint.h>
#include <stdbool.h>
#include "abs/bcu.h"
#include "hal/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* end_id of a task without a boundary frame (no 11-bit identifier matches). */
#define ABS_BCU_TASK_NO_END_ID 0xFFFFFFFFUL

/* Why abs_bcu_task_drain returned. */
typedef enum {
    ABS_BCU_TASK_DRAIN_EMPTY = 0,  /* hal_can_receive had nothing more */
    ABS_BCU_TASK_DRAIN_LIMIT,      /* rx_max frames taken; more may be pending */
    ABS_BCU_TASK_DRAIN_END         /* a frame with end_id arrived: it is in end_frame */
} abs_bcu_task_drain_t;

typedef struct {
    /* set by abs_bcu_task_init, owned by the target */
    abs_bcu_t *bcu;
    abs_can_frame_t *tx;        /* tx_cap frames: what abs_bcu_step produced */
    uint16_t tx_cap;
    uint16_t rx_max;            /* bound of one drain (the DSP: its receive mailboxes) */
    uint32_t end_id;            /* ABS_BCU_TASK_NO_END_ID: every frame goes to the BCU */
    /* written by the task */
    uint16_t tx_n;              /* frames produced by the last step, in tx[0..tx_n-1] */
    uint32_t tx_refused;        /* hal_can_send results other than HAL_CAN_OK */
    uint32_t rx_refused;        /* frames abs_bcu_rx_frame did not accept */
    uint32_t steps;             /* abs_bcu_task_step calls */
    bool fault_output;          /* the value last driven on HAL_FAULT_BCU */
    abs_can_frame_t end_frame;  /* the frame that ended the last drain (DRAIN_END) */
} abs_bcu_task_t;

/* Binds the task to a BCU instance and a transmit buffer; no end_id. */
void abs_bcu_task_init(abs_bcu_task_t *t, abs_bcu_t *bcu, abs_can_frame_t *tx, uint16_t tx_cap,
                       uint16_t rx_max);

/* Frames with this identifier end a drain instead of reaching the BCU
 * (ABS_BCU_TASK_NO_END_ID: none, the default). */
void abs_bcu_task_set_end_id(abs_bcu_task_t *t, uint32_t end_id);

/* Received frames into the BCU, at most rx_max, up to the first end_id frame. */
abs_bcu_task_drain_t abs_bcu_task_drain(abs_bcu_task_t *t);

/* One BCU step of dt_s seconds: CAN status and error events, abs_bcu_step,
 * transmit, fault output, periodic watchdog half. */
void abs_bcu_task_step(abs_bcu_task_t *t, float dt_s);

/* A whole period: abs_bcu_task_drain, then abs_bcu_task_step. */
void abs_bcu_task_period(abs_bcu_task_t *t, float dt_s);

#ifdef __cplusplus
}
#endif

#endif /* APP_BCU_TASK_H */
