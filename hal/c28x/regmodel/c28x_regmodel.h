/*
 * Host register model of the F28335 peripherals the shim uses: one RAM struct
 * holding every register block, plus the write semantics of the real device
 * that matter to the shim's logic. Only built off-target (see c28x_hw.h).
 *
 * Modelled behaviour:
 *   eCAN   CANTRS/CANTRR write-1-to-set; CANTA, CANAA, CANRMP, CANGIF0/1
 *          write-1-to-clear (clearing RMP clears RML); CANMC.CCR sets or
 *          clears CANES.CCE at once; writes to EALLOW-protected registers
 *          outside EALLOW are ignored and counted.
 *   sysctrl PLLCR write sets PLLSTS.PLLLOCKS; WDKEY runs the 0x55/0xAA key
 *          machine (a confirmed pair clears WDCNTR); a WDCR write without
 *          WDCHK = 101 is recorded as a watchdog-check violation (on the
 *          device it resets the chip); WDFLAG is write-1-to-clear.
 *   timer  TCR.TIF write-1-to-clear, TCR.TRB reloads TIM from PRD.
 *   PIE    PIEACK write-1-to-clear.
 *   GPIO   GPxSET / GPxCLEAR / GPxTOGGLE act on GPxDAT.
 * Test helpers inject received frames, complete transmissions and set error
 * state; they are what a bus and the CAN core would do.
 */
#ifndef C28X_REGMODEL_H
#define C28X_REGMODEL_H

#include <stdint.h>
#include <stdbool.h>
#include "../c28x_regs.h"

#ifdef __cplusplus
extern "C" {
#endif

#define C28X_MODEL_WDKEY_LOG 32u

typedef struct {
    c28x_sysctrl_regs_t   sysctrl;
    c28x_cputimer_regs_t  timer0;
    c28x_pie_ctrl_regs_t  pie;
    c28x_pie_vect_t       pievect;
    c28x_ecan_regs_t      ecana;
    c28x_ecan_mboxes_t    ecana_mbox;
    c28x_gpio_ctrl_regs_t gpioctrl;
    c28x_gpio_data_regs_t gpiodata;
    /* CPU state */
    uint16_t cpu_ier;
    uint16_t cpu_ifr;
    uint16_t intm;            /* 1 = interrupts masked */
    uint16_t eallow;          /* 1 = protected registers writable */
    /* observation */
    uint32_t protected_write_violations; /* protected register written without EALLOW */
    uint32_t wd_check_violations;        /* WDCR written without WDCHK = 101 */
    uint32_t wd_counter_resets;          /* confirmed 0x55/0xAA pairs */
    bool     wd_armed;                   /* 0x55 seen, waiting for 0xAA */
    uint16_t wdkey_log[C28X_MODEL_WDKEY_LOG];
    uint16_t wdkey_writes;               /* entries used in wdkey_log (saturates) */
    /* test helper: Timer 0's next tick comes right after the next PIEACK write
     * (the ISR's acknowledge), so TCR.TIF is set again while the task runs:
     * a task that takes longer than its period. Cleared when it fires. */
    bool     timer0_tick_during_task;
} c28x_model_t;

extern c28x_model_t c28x_model;

/* Power-on reset values of the modelled registers. */
void c28x_model_reset(void);

uint16_t c28x_model_rd16(const volatile uint16_t *reg);
void     c28x_model_wr16(volatile uint16_t *reg, uint16_t v);
uint32_t c28x_model_rd32(const volatile uint32_t *reg);
void     c28x_model_wr32(volatile uint32_t *reg, uint32_t v);
void     c28x_model_eallow(int on);

/* The bus delivers a frame into mailbox mb (sets RMP; sets RML if RMP was set). */
void c28x_model_ecan_deliver(uint16_t mb, uint32_t id, uint16_t dlc, const uint_least8_t *data);
/* The CAN core finished sending every requested mailbox (TRS -> TA). */
void c28x_model_ecan_complete_tx(void);
/* Set the error state (CANES bits EP/BO/EW) and counters. */
void c28x_model_ecan_set_errors(uint32_t canes_error_bits, uint16_t tec, uint16_t rec);

#ifdef __cplusplus
}
#endif

#endif /* C28X_REGMODEL_H */
