/* Closed-loop self-test of the BCU against a tiny embedded plant. */
#ifndef M4F_SELFTEST_H
#define M4F_SELFTEST_H
#include <stdint.h>
#include <stdbool.h>
#include "abs/bcu.h"

typedef struct {
    uint32_t periods;
    float    stop_time_s;
    float    distance_m;
    float    v_end_mps;
    float    mean_slip;      /* wheel 0, while V > 10 m/s after onset */
    float    max_slip;
    uint32_t cmd_frames;
    uint32_t bad_frames;
    bool     stopped;
    uint32_t fault_periods;  /* periods with the fault output asserted */
    bool     fault_at_end;   /* the fault output after the last period */
    uint32_t rx_refused;     /* frames the BCU refused (abs_bcu_task_t) */
    uint32_t tx_refused;     /* sends refused, or dropped by the in-memory bus */
} m4f_selftest_result_t;

/* Runs one stop through the BCU task on the image's HAL (m4f_loop_hal.h);
 * the BCU instance and the result are the caller's. */
bool m4f_selftest_run(abs_bcu_t *bcu, m4f_selftest_result_t *r);
#endif
