/*
 * The F28335 shim of the BCU: everything between the pure firmware
 * (firmware/) and the device. See docs/dsp.md.
 *
 *   c28x_sysctrl.c  PLL (30 MHz crystal -> 150 MHz SYSCLKOUT), peripheral
 *                   clocks, PIE vector table, watchdog (hal_watchdog.h)
 *   c28x_ecan.c     eCAN-A at 1 Mbit/s, one mailbox per DBC message (hal_can.h)
 *   c28x_shim.c     CPU Timer 0 at the BCU rate (hal_time.h), GPIO fault
 *                   output (hal_fault.h), the timer ISR that runs the BCU
 *                   task of every target (hal/app/bcu_task.c)
 *   c28x_main.c     main() and the interrupt entry points (device build only)
 *
 * Device-level state lives in ONE struct, c28x_dev (defined in c28x_shim.c).
 * It is the only mutable global of the DSP build; the BCU instance is one of
 * its fields and is handed to the firmware by pointer like everywhere else.
 * Fields written by the timer ISR and read by the background loop are volatile.
 */
#ifndef C28X_SHIM_H
#define C28X_SHIM_H

#include <stdint.h>
#include <stdbool.h>
#include "hal/hal_ramfunc.h"
#include "abs/bcu.h"
#include "hal/hal.h"
#include "app/bcu_task.h"
#include "c28x_regs.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Board configuration (TMS320F28335 controlCARD / experimenter kit style). */
#define C28X_OSCCLK_HZ        30000000UL   /* crystal */
#define C28X_PLL_MULT         10u          /* VCO = 30 MHz x 10 = 300 MHz */
#define C28X_SYSCLK_HZ        ((C28X_OSCCLK_HZ * C28X_PLL_MULT) / 2UL) /* VCO / 2 (PLLSTS.DIVSEL = 2): 150 MHz */
#define C28X_BCU_RATE_HZ      1000UL
#define C28X_BCU_PERIOD_US    (1000000UL / C28X_BCU_RATE_HZ)
#define C28X_CAN_BITRATE_BPS  1000000UL
#define C28X_CAN_SAMPLE_POINT_PERMILLE 800u /* target sample point */
#define C28X_FAULT_GPIO       34u          /* GPIO34 (port B bit 2): high = fault */
#define C28X_TX_CAP           4u           /* frames abs_bcu_step may emit per period */
#define C28X_POLL_LIMIT       100000UL     /* bound of every busy-wait on a status bit */

/* eCAN bit timing derived from SYSCLKOUT (the eCAN module clock is SYSCLKOUT/2). */
typedef struct {
    uint32_t can_clk_hz;
    uint16_t brp;          /* time-quantum prescaler, BRPREG = brp - 1 */
    uint16_t tq_per_bit;   /* 1 (sync) + tseg1 + tseg2 */
    uint16_t tseg1;        /* TSEG1REG = tseg1 - 1 (propagation + phase 1) */
    uint16_t tseg2;        /* TSEG2REG = tseg2 - 1 */
    uint16_t sjw;          /* SJWREG = sjw - 1 */
    uint16_t sample_point_permille;
    uint32_t btc;          /* the CANBTC value */
} c28x_can_timing_t;

/* One mailbox per DBC message. */
typedef struct {
    uint32_t id;
    uint16_t mbox;
    uint16_t dlc;
    bool     receive;
    uint16_t tpl;          /* transmit priority (higher wins inside the module) */
} c28x_mbox_map_t;

#define C28X_MBOX_COUNT 10u
extern const c28x_mbox_map_t c28x_mbox_map[C28X_MBOX_COUNT];

typedef struct {
    /* clocks and period */
    uint32_t sysclk_hz;
    uint32_t period_us;
    uint32_t timer_prd;
    volatile uint32_t periods;       /* written by the ISR */
    uint16_t overruns;               /* tasks that ended with the next tick pending, not yet taken */
    /* CAN */
    c28x_can_timing_t can_timing;
    hal_can_stats_t can_stats;
    uint16_t can_error_events;       /* not yet reported to the BCU */
    uint32_t can_es_prev;            /* CANES at the previous poll (edge detection) */
    bool     can_ready;
    uint16_t rx_next;                /* round-robin start of the receive scan */
    /* watchdog: ISR sets, background clears */
    volatile bool wd_period_done;
    bool     wd_started;
    bool     wd_reset_seen;
    /* fault output */
    bool     fault_out[HAL_FAULT_COUNT];
    /* BCU */
    bool     bcu_ok;
    abs_bcu_t bcu;
    abs_can_frame_t tx[C28X_TX_CAP];
    abs_bcu_task_t task;             /* the BCU task (hal/app/bcu_task.c) on bcu and tx:
                                      * task.tx_n frames of the last step, task.tx_refused */
    uint32_t unexpected_interrupts;
} c28x_device_t;

extern c28x_device_t c28x_dev;

/* -------- c28x_sysctrl.c */
/* Disables the watchdog, sets the PLL, enables the peripheral clocks and
 * prepares the PIE with every vector pointing to c28x_isr_unexpected.
 * Returns false if the oscillator failed (limp mode) or the PLL did not lock. */
bool c28x_system_init(void);
void c28x_pie_install_timer0(c28x_isr_t isr);
C28X_INTERRUPT void c28x_isr_unexpected(void);

/* -------- c28x_ecan.c */
/* Pure arithmetic, host-testable: returns false if no valid timing exists. */
bool c28x_can_timing(uint32_t sysclk_hz, uint32_t bitrate_bps, uint16_t sample_point_permille,
                     c28x_can_timing_t *t);

/* -------- c28x_shim.c */
/* Counts of SYSCLKOUT per BCU period minus one (CPU Timer 0 PRD); 0 on error. */
uint32_t c28x_timer_period_counts(uint32_t sysclk_hz, uint32_t period_us);

/* Device state to its power-on values (the host tests call it between cases). */
void c28x_device_reset(void);

/* Brings up the whole unit: system, fault output, CAN, BCU, timer, watchdog,
 * interrupts. Returns false if the clock or the CAN controller failed (the
 * fault output then stays asserted). */
bool c28x_bcu_unit_init(const abs_bcu_params_t *p);

/* The period, run by the CPU Timer 0 ISR: acknowledge the timer and the PIE,
 * count the period, then the BCU task (abs_bcu_task_period: receive, CAN
 * status, BCU step, transmit, fault output, periodic watchdog half). */
void c28x_bcu_period(void);
C28X_INTERRUPT void c28x_timer0_isr(void);

/* One pass of the background loop (watchdog background half). */
void c28x_background_once(void);

#ifdef __cplusplus
}
#endif

#endif /* C28X_SHIM_H */
