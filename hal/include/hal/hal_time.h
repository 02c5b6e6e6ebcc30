/*
 * HAL time: the period source that drives the BCU task, and a monotonic clock.
 *
 * The BCU control core never reads a clock: it gets dt as an argument of
 * abs_bcu_step. This header is what the target glue (the DSP shim's timer ISR,
 * the Linux shim's clock_nanosleep loop or lockstep clock) offers to the rest
 * of the BCU application.
 *
 * Implemented once per target, chosen at link time:
 *   hal/c28x/   CPU Timer 0 of the F28335, period interrupt at the BCU rate
 *   hal/linux/  CLOCK_MONOTONIC (real time) or the plant's sensor frames (lockstep)
 */
#ifndef HAL_TIME_H
#define HAL_TIME_H

#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Starts the periodic BCU tick with the given period in microseconds.
 * Returns false if the target cannot produce that period exactly. */
bool hal_time_start(uint32_t period_us);

/* The configured BCU period in microseconds (0 before hal_time_start). */
uint32_t hal_time_period_us(void);

/* Number of BCU periods since hal_time_start (wraps modulo 2^32).
 * In lockstep this counts sensor frames, not wall-clock time. */
uint32_t hal_time_periods(void);

/* Monotonic time in microseconds since hal_time_start, wrapping modulo 2^32
 * (about 71.6 minutes). Compare two values by unsigned subtraction. */
uint32_t hal_time_now_us(void);

/* Period tasks that ran past their period since the last call (saturating at
 * 0xFFFF); the call clears the count. The BCU task hands it to the firmware
 * at the start of each step (abs_bcu_report_overruns: ABS_STATUS_OVERRUN in
 * the next status frame). What "ran past" means is the target's:
 *   hal/c28x/     Timer 0's flag was set again when the task ended: the next
 *                 tick came while it ran (however many ticks were lost, one)
 *   hal/linux/    abs-bcu judged a step's own thread CPU time over the period
 *                 (a late wake-up of the host is a deadline miss, not this)
 *   hal/loop/     what the harness declares (a bcu_hang the watchdog did not end)
 *   hal/arm_m4f/  none: the self-test image counts its periods, it has no timer */
uint16_t hal_time_take_overruns(void);

#ifdef __cplusplus
}
#endif

#endif /* HAL_TIME_H */
