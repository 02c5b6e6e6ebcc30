/*
 * F28335 shim: device state, CPU Timer 0 (hal_time.h), the GPIO fault output
 * (hal_fault.h) and the Timer 0 interrupt that runs the BCU task of every
 * target (hal/app/bcu_task.c).
 */
#include "c28x_shim.h"
#include "c28x_hw.h"

#include <string.h>

/* The one device-state struct of the DSP build (see c28x_shim.h). */
c28x_device_t c28x_dev;

void c28x_device_reset(void)
{
    (void)memset(&c28x_dev, 0, sizeof c28x_dev);
    c28x_dev.sysclk_hz = C28X_SYSCLK_HZ;
    /* at most one frame per receive mailbox and period */
    abs_bcu_task_init(&c28x_dev.task, &c28x_dev.bcu, c28x_dev.tx, C28X_TX_CAP, C28X_MBOX_COUNT);
}

/* ------------------------------------------------------------ CPU Timer 0 */
/*
 * The timer counts SYSCLKOUT down from PRD to 0 and reloads, so one period is
 * PRD + 1 cycles (prescaler 1): PRD = f_sysclk * T - 1 = 150 MHz * 1 ms - 1 =
 * 149999 for the 1 kHz BCU rate.
 */
uint32_t c28x_timer_period_counts(uint32_t sysclk_hz, uint32_t period_us)
{
    uint32_t mhz;
    if (((sysclk_hz % 1000000UL) != 0u) || (period_us == 0u)) {
        return 0u;
    }
    mhz = sysclk_hz / 1000000UL;
    if (period_us > (0xFFFFFFFFUL / mhz)) {
        return 0u;
    }
    return (mhz * period_us) - 1u;
}

bool hal_time_start(uint32_t period_us)
{
    c28x_device_t *d = &c28x_dev;
    uint32_t prd = c28x_timer_period_counts(d->sysclk_hz, period_us);
    if (prd == 0u) {
        return false;
    }
    /* stop, load period and prescaler 1, reload, then run with interrupt on */
    C28X_WR16(C28X_TIMER0->TCR, C28X_TCR_TSS);
    C28X_WR32(C28X_TIMER0->PRD, prd);
    C28X_WR16(C28X_TIMER0->TPR, 0u);
    C28X_WR16(C28X_TIMER0->TPRH, 0u);
    C28X_WR16(C28X_TIMER0->TCR, (uint16_t)(C28X_TCR_TSS | C28X_TCR_TRB | C28X_TCR_TIF));
    d->timer_prd = prd;
    d->period_us = period_us;
    d->periods = 0u;
    C28X_WR16(C28X_TIMER0->TCR, (uint16_t)(C28X_TCR_TIE | C28X_TCR_TIF));
    return true;
}

uint32_t hal_time_period_us(void)
{
    return c28x_dev.period_us;
}

uint32_t hal_time_periods(void)
{
    return c28x_dev.periods;
}

/* Counted at the end of c28x_bcu_period: TIF set again means the next
 * period's tick came while the task ran. */
HAL_RAMFUNC uint16_t hal_time_take_overruns(void)
{
    uint16_t n = c28x_dev.overruns;
    c28x_dev.overruns = 0u;
    return n;
}

uint32_t hal_time_now_us(void)
{
    const c28x_device_t *d = &c28x_dev;
    uint32_t mhz = d->sysclk_hz / 1000000UL;
    uint32_t before;
    uint32_t after;
    uint32_t tim;
    uint16_t tries = 0u;

    if ((d->period_us == 0u) || (mhz == 0u)) {
        return 0u;
    }
    /* Re-read if the ISR advanced the period count while we sampled TIM. */
    do {
        before = d->periods;
        tim = C28X_RD32(C28X_TIMER0->TIM);
        after = d->periods;
        tries++;
    } while ((before != after) && (tries < 4u));
    if (tim > d->timer_prd) {
        tim = d->timer_prd;
    }
    return (after * d->period_us) + ((d->timer_prd - tim) / mhz);
}

/* ------------------------------------------------------------ fault output */
/*
 * GPIO34 (port B bit 2), driven high for "fault". The internal pull-up stays
 * enabled, so a DSP held in reset (pins are inputs) also reads as fault.
 */
#define FAULT_BIT (1UL << (C28X_FAULT_GPIO - 32u))

void hal_fault_init(void)
{
    uint32_t v;
    C28X_EALLOW();
    v = C28X_RD32(C28X_GPIOCTRL->GPBMUX1);
    C28X_WR32(C28X_GPIOCTRL->GPBMUX1, v & ~(3UL << (2u * (C28X_FAULT_GPIO - 32u))));
    v = C28X_RD32(C28X_GPIOCTRL->GPBPUD);
    C28X_WR32(C28X_GPIOCTRL->GPBPUD, v & ~FAULT_BIT);
    C28X_EDIS();
    /* level first, then direction: no glitch to "healthy" */
    C28X_WR32(C28X_GPIODATA->GPBSET, FAULT_BIT);
    C28X_EALLOW();
    v = C28X_RD32(C28X_GPIOCTRL->GPBDIR);
    C28X_WR32(C28X_GPIOCTRL->GPBDIR, v | FAULT_BIT);
    C28X_EDIS();
    c28x_dev.fault_out[HAL_FAULT_BCU] = true;
}

HAL_RAMFUNC void hal_fault_set(hal_fault_output_t out, bool asserted)
{
    if (out != HAL_FAULT_BCU) {
        return;
    }
    if (asserted) {
        C28X_WR32(C28X_GPIODATA->GPBSET, FAULT_BIT);
    } else {
        C28X_WR32(C28X_GPIODATA->GPBCLEAR, FAULT_BIT);
    }
    c28x_dev.fault_out[HAL_FAULT_BCU] = asserted;
}

bool hal_fault_get(hal_fault_output_t out)
{
    return (out == HAL_FAULT_BCU) ? c28x_dev.fault_out[HAL_FAULT_BCU] : false;
}

/* -------------------------------------------------------------- the task */
HAL_RAMFUNC void c28x_bcu_period(void)
{
    c28x_device_t *d = &c28x_dev;
    const float dt_s = (float)d->period_us * 1.0e-6f;

    /* acknowledge: timer flag, then the PIE group so INT1 can fire again */
    C28X_WR16(C28X_TIMER0->TCR, (uint16_t)(C28X_RD16(C28X_TIMER0->TCR) | C28X_TCR_TIF));
    C28X_WR16(C28X_PIE->PIEACK, C28X_PIEACK_GROUP1);
    d->periods = d->periods + 1u;

    abs_bcu_task_period(&d->task, dt_s);

    /* an overrun: the next tick is pending already (its interrupt runs as soon
     * as this one returns, late; any tick beyond it was lost) */
    if (((C28X_RD16(C28X_TIMER0->TCR) & C28X_TCR_TIF) != 0u) && (d->overruns < 0xFFFFu)) {
        d->overruns = (uint16_t)(d->overruns + 1u);
    }
}

HAL_RAMFUNC C28X_INTERRUPT void c28x_timer0_isr(void)
{
    c28x_bcu_period();
}

void c28x_background_once(void)
{
    hal_watchdog_service_background();
}

bool c28x_bcu_unit_init(const abs_bcu_params_t *p)
{
    bool ok;

    c28x_device_reset();
    ok = c28x_system_init();
    hal_fault_init();
    if (hal_can_init(C28X_CAN_BITRATE_BPS) != HAL_CAN_OK) {
        ok = false;
    }
    c28x_dev.bcu_ok = abs_bcu_init(&c28x_dev.bcu, p);
    if (!ok) {
        return false;   /* no timer: the unit stays silent with the fault asserted */
    }
    c28x_pie_install_timer0(c28x_timer0_isr);
    if (!hal_time_start(C28X_BCU_PERIOD_US)) {
        return false;
    }
    hal_watchdog_start();
    C28X_ENABLE_INTERRUPTS();
    return true;
}
