/*
 * F28335 system control: PLL, peripheral clocks, PIE vector table, watchdog.
 * Sequences follow the TMS320x2833x system control and interrupts reference
 * guide; register addresses and bits are in c28x_regs.h.
 */
#include "c28x_shim.h"
#include "c28x_hw.h"

/* ------------------------------------------------------------------ watchdog */
/*
 * WDCLK = OSCCLK / 512 / prescale = 30 MHz / 512 = 58.6 kHz with prescale 1;
 * the 8-bit counter overflows after 256 WDCLK = 4.37 ms, i.e. about four BCU
 * periods. The counter is cleared only by 0x55 followed by 0xAA in WDKEY: the
 * background loop writes 0x55 once per completed period and the timer ISR
 * writes 0xAA at the end of every period, so either one stopping lets the
 * counter run out and resets the chip (SCSR.WDENINT = 0).
 */
static void wd_write_wdcr(uint16_t bits)
{
    /* WDCHK must read back 101 in every write, or the device resets at once. */
    C28X_EALLOW();
    C28X_WR16(C28X_SYSCTRL->WDCR, (uint16_t)(C28X_WDCR_WDCHK | bits));
    C28X_EDIS();
}

void hal_watchdog_start(void)
{
    uint16_t wdcr = C28X_RD16(C28X_SYSCTRL->WDCR);
    c28x_dev.wd_reset_seen = (wdcr & C28X_WDCR_WDFLAG) != 0u;
    C28X_EALLOW();
    C28X_WR16(C28X_SYSCTRL->SCSR, 0u);           /* overflow resets the device */
    C28X_EDIS();
    /* Clear the counter before enabling, so the first window is a full one. */
    C28X_WR16(C28X_SYSCTRL->WDKEY, C28X_WDKEY_ARM);
    C28X_WR16(C28X_SYSCTRL->WDKEY, C28X_WDKEY_CONFIRM);
    /* enabled, prescale /1, WDFLAG cleared (write 1) */
    wd_write_wdcr(C28X_WDCR_WDFLAG);
    c28x_dev.wd_started = true;
    c28x_dev.wd_period_done = true;              /* lets the background arm first */
}

void hal_watchdog_service_background(void)
{
    if (c28x_dev.wd_started && c28x_dev.wd_period_done) {
        /* Clear the flag before arming: if the ISR runs between the two
         * statements it sets the flag again and we simply arm twice. */
        c28x_dev.wd_period_done = false;
        C28X_WR16(C28X_SYSCTRL->WDKEY, C28X_WDKEY_ARM);
    }
}

HAL_RAMFUNC void hal_watchdog_service_period(void)
{
    if (c28x_dev.wd_started) {
        C28X_WR16(C28X_SYSCTRL->WDKEY, C28X_WDKEY_CONFIRM);
        c28x_dev.wd_period_done = true;
    }
}

bool hal_watchdog_caused_reset(void)
{
    return c28x_dev.wd_reset_seen;
}

/* ----------------------------------------------------------------------- PLL */
static bool wait_pll_lock(void)
{
    uint32_t n;
    for (n = 0u; n < C28X_POLL_LIMIT; n++) {
        if ((C28X_RD16(C28X_SYSCTRL->PLLSTS) & C28X_PLLSTS_PLLLOCKS) != 0u) {
            return true;
        }
    }
    return false;
}

/*
 * SYSCLKOUT = OSCCLK * PLLCR.DIV / 2 = 30 MHz * 10 / 2 = 150 MHz.
 * Order required by the reference guide: not in limp mode; DIVSEL back to /4
 * before the multiplier changes; missing-clock detection off while the PLL
 * relocks; then /2.
 */
static bool pll_init(void)
{
    uint16_t sts = C28X_RD16(C28X_SYSCTRL->PLLSTS);
    bool locked = true;

    if ((sts & C28X_PLLSTS_MCLKSTS) != 0u) {
        return false; /* oscillator missing: the device runs from its limp clock */
    }
    C28X_EALLOW();
    if ((sts & C28X_PLLSTS_DIVSEL_MASK) != 0u) {
        C28X_WR16(C28X_SYSCTRL->PLLSTS, (uint16_t)(sts & (uint16_t)~C28X_PLLSTS_DIVSEL_MASK));
    }
    if ((C28X_RD16(C28X_SYSCTRL->PLLCR) & C28X_PLLCR_DIV_MASK) != C28X_PLL_MULT) {
        sts = C28X_RD16(C28X_SYSCTRL->PLLSTS);
        C28X_WR16(C28X_SYSCTRL->PLLSTS, (uint16_t)(sts | C28X_PLLSTS_MCLKOFF));
        C28X_WR16(C28X_SYSCTRL->PLLCR, C28X_PLL_MULT);
        C28X_EDIS();
        locked = wait_pll_lock();
        C28X_EALLOW();
        sts = C28X_RD16(C28X_SYSCTRL->PLLSTS);
        C28X_WR16(C28X_SYSCTRL->PLLSTS, (uint16_t)(sts & (uint16_t)~C28X_PLLSTS_MCLKOFF));
    }
    sts = C28X_RD16(C28X_SYSCTRL->PLLSTS);
    C28X_WR16(C28X_SYSCTRL->PLLSTS,
              (uint16_t)((sts & (uint16_t)~C28X_PLLSTS_DIVSEL_MASK) | C28X_PLLSTS_DIVSEL_DIV2));
    C28X_EDIS();
    return locked;
}

/* ----------------------------------------------------------------------- PIE */
C28X_INTERRUPT void c28x_isr_unexpected(void)
{
    /* A vector nobody installed fired: count it and stop servicing the
     * watchdog, so the unit resets into a known state. */
    c28x_dev.unexpected_interrupts++;
    c28x_dev.wd_started = false;
}

static void pie_init(void)
{
    uint16_t g;
    uint16_t v;

    C28X_DISABLE_INTERRUPTS();
    C28X_CPU_IER_CLEAR_ALL();
    C28X_CPU_IFR_CLEAR_ALL();
    C28X_WR16(C28X_PIE->PIECTRL, 0u);
    for (g = 0u; g < 12u; g++) {
        C28X_WR16(C28X_PIE->group[g].IER, 0u);
        C28X_WR16(C28X_PIE->group[g].IFR, 0u);
    }
    C28X_EALLOW();
    for (v = C28X_PIE_VECT_FIRST_CPU; v < C28X_PIE_VECTORS; v++) {
        C28X_PIEVECT->vector[v] = c28x_isr_unexpected;
    }
    C28X_EDIS();
    C28X_WR16(C28X_PIE->PIECTRL, C28X_PIECTRL_ENPIE);
}

void c28x_pie_install_timer0(c28x_isr_t isr)
{
    C28X_EALLOW();
    C28X_PIEVECT->vector[C28X_PIE_VECT_TINT0] = isr;
    C28X_EDIS();
    C28X_WR16(C28X_PIE->group[0].IER,
              (uint16_t)(C28X_RD16(C28X_PIE->group[0].IER) | C28X_PIEIER1_TINT0));
    C28X_CPU_IER_SET(C28X_CPU_IER_INT1);
}

/* -------------------------------------------------------------- system init */
bool c28x_system_init(void)
{
    bool ok;

    /* The PLL relock takes longer than one watchdog window: watchdog off. */
    wd_write_wdcr(C28X_WDCR_WDDIS);
    ok = pll_init();
    C28X_EALLOW();
    C28X_WR16(C28X_SYSCTRL->PCLKCR0,
              (uint16_t)(C28X_RD16(C28X_SYSCTRL->PCLKCR0) | C28X_PCLKCR0_ECANAENCLK));
    C28X_WR16(C28X_SYSCTRL->PCLKCR3,
              (uint16_t)(C28X_RD16(C28X_SYSCTRL->PCLKCR3) |
                         C28X_PCLKCR3_CPUTIMER0ENCLK | C28X_PCLKCR3_GPIOINENCLK));
    C28X_EDIS();
    pie_init();
    c28x_dev.sysclk_hz = C28X_SYSCLK_HZ;
    return ok;
}
