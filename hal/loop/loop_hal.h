/*
 * The loop HAL (docs/hal.md "The loop HAL"): the HAL of hal/include/hal as an
 * in-memory bus, so that a harness in the same process (abs-sim's in-process
 * run, the tests) steps the one BCU task of every target (hal/app/bcu_task.c)
 * instead of calling the firmware directly: the frames it puts in are what
 * hal_can_receive hands the task, the frames the task sends are what it takes
 * out, the fault output (the cockpit caution) is a flag.
 *
 * One instance per process (the HAL is a set of free functions, as on every
 * target): a harness runs one in-process loop at a time and resets it first.
 */
#ifndef ABS_LOOP_HAL_H
#define ABS_LOOP_HAL_H

#include <stdint.h>
#include <stdbool.h>
#include "hal/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ABS_LOOP_HAL_QUEUE 64u

/* Empties both queues, clears the counters, the fault output asserted (as at power-up). */
void abs_loop_hal_reset(void);

/* A frame for the BCU (hal_can_receive hands them out in order); false when
 * the queue is full (the frame is counted as dropped). */
bool abs_loop_hal_put(const abs_can_frame_t *f);

/* The frames the BCU sent since the last take, at most cap of them, in order. */
uint16_t abs_loop_hal_take(abs_can_frame_t *out, uint16_t cap);

/* Frames dropped on a full queue, either way. */
uint32_t abs_loop_hal_dropped(void);

/* The harness declares that the BCU's period task ran past its period (a
 * bcu_hang that ended before the watchdog did): hal_time_take_overruns hands
 * it to the task's next step. */
void abs_loop_hal_overrun(void);

#ifdef __cplusplus
}
#endif

#endif /* ABS_LOOP_HAL_H */
