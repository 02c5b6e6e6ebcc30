/*
 * The HAL of the Cortex-M4F self-test image (abs_bcu_m4f.elf): the bus is two
 * in-memory queues between the embedded plant (m4f_selftest.c) and the BCU
 * task (hal/app/bcu_task.c), the period counts calls of m4f_loop_tick, the
 * watchdog is absent (QEMU has none) and the fault output is a variable.
 * Its state is one struct, m4f_loop, the image's only mutable HAL state.
 */
#ifndef M4F_LOOP_HAL_H
#define M4F_LOOP_HAL_H
#include <stdint.h>
#include <stdbool.h>
#include "hal/hal.h"

#define M4F_LOOP_QUEUE 8u

typedef struct {
    abs_can_frame_t to_bcu[M4F_LOOP_QUEUE];   /* plant -> BCU, FIFO */
    uint16_t to_bcu_head;
    uint16_t to_bcu_n;
    abs_can_frame_t from_bcu[M4F_LOOP_QUEUE]; /* BCU -> plant, this period's */
    uint16_t from_bcu_n;
    uint32_t dropped;                         /* a queue was full */
    uint32_t period_us;
    uint32_t periods;
    bool can_ready;
    bool fault;
} m4f_loop_t;

extern m4f_loop_t m4f_loop;

/* The plant puts one frame on the bus to the BCU; false if the queue is full. */
bool m4f_loop_put(const abs_can_frame_t *f);
/* The plant takes what the BCU sent since the last call (at most cap). */
uint16_t m4f_loop_take(abs_can_frame_t *out, uint16_t cap);
/* One BCU period has passed (the image's period source). */
void m4f_loop_tick(void);
#endif
