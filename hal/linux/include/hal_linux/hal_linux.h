/*
 * The Linux shim of the HAL (hal/include/hal): what the BCU process links
 * instead of the DSP shim.
 *
 *   time      CLOCK_MONOTONIC; the period loop sleeps with clock_nanosleep on
 *             absolute deadlines (real time), or counts the plant's ticks (lockstep)
 *   CAN       the run-time transport of can_transport.h, attached by the process
 *   watchdog  a software supervisor: a period whose confirmation comes later
 *             than 2 periods after the previous one counts as a miss; the
 *             process supervisor (abs-hil) is the reset authority
 *   fault     a log line on every change and a status field in the telemetry
 */
#ifndef HAL_LINUX_H
#define HAL_LINUX_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>
#include "hal/hal.h"
#include "hal_linux/can_transport.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Real-time hygiene: mlockall(MCL_CURRENT|MCL_FUTURE) and SCHED_FIFO at
 * priority (1..99; 0 skips it). Returns true if both took effect; otherwise
 * writes one warning line into warn (what failed and why). */
bool hal_linux_rt_setup(int priority, char *warn, size_t warn_len);

/* hal_can_* goes to this transport from now on (NULL detaches). */
void hal_linux_can_attach(abs_can_transport_t *t);

/* Time base: hal_time_start(period_us) sets the origin of hal_time_now_us to
 * "now"; the BCU's periods are counted by hal_linux_time_tick. */
/* Sleeps (clock_nanosleep TIMER_ABSTIME) until spin_ns before the absolute
 * CLOCK_MONOTONIC time d_ns, then spins on the clock until d_ns; returns how
 * late it returned (ns). spin_ns 0: sleep the whole way. */
int64_t hal_linux_sleep_until_ns(int64_t d_ns, int64_t spin_ns, const volatile int *stop);
/* Pins the calling thread to one CPU (cpu < 0: leaves it alone; cpu beyond the
 * online count wraps). false and a warning line when the kernel refuses. */
bool hal_linux_pin_cpu(int cpu, char *warn, size_t warn_len);
/* Marks one BCU period done (hal_time_periods counts these). */
void hal_linux_time_tick(void);
/* Marks one BCU step that ran past its period (hal_time_take_overruns hands
 * the count to the BCU task): abs-bcu calls it for a step whose own thread CPU
 * time exceeded the period. */
void hal_linux_time_overrun(void);

/* Software watchdog: misses counted since hal_watchdog_start. */
uint32_t hal_linux_watchdog_misses(void);

/* The process's log prefix for fault-output lines ("abs-bcu"). */
void hal_linux_fault_set_log_name(const char *name);

/* CLOCK_MONOTONIC in nanoseconds (the processes' clock). */
int64_t abs_monotonic_ns(void);

#ifdef __cplusplus
}
#endif

#endif /* HAL_LINUX_H */
