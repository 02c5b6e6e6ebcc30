/* Host register model of the F28335 (see c28x_regmodel.h for what is modelled). */
#include "c28x_regmodel.h"

#include <string.h>

c28x_model_t c28x_model;

void c28x_model_reset(void)
{
    (void)memset(&c28x_model, 0, sizeof c28x_model);
    /* Reset values the shim depends on (reference guides). */
    c28x_model.sysctrl.PLLSTS = 0x0001u;   /* PLL locked at its reset multiplier, DIVSEL /4 */
    c28x_model.sysctrl.LOSPCP = 0x0002u;
    c28x_model.sysctrl.HISPCP = 0x0001u;
    c28x_model.sysctrl.WDCR = 0x0000u;     /* watchdog enabled, prescale /1 */
    c28x_model.timer0.TIM = 0xFFFFFFFFUL;
    c28x_model.timer0.PRD = 0xFFFFFFFFUL;
    c28x_model.timer0.TCR = 0x0000u;
    c28x_model.intm = 1u;
}

static bool is16(const volatile uint16_t *reg, const volatile uint16_t *r)
{
    return reg == r;
}

static bool is32(const volatile uint32_t *reg, const volatile uint32_t *r)
{
    return reg == r;
}

uint16_t c28x_model_rd16(const volatile uint16_t *reg)
{
    return *reg;
}

uint32_t c28x_model_rd32(const volatile uint32_t *reg)
{
    return *reg;
}

void c28x_model_eallow(int on)
{
    c28x_model.eallow = (uint16_t)(on ? 1u : 0u);
}

static bool protected_ok(void)
{
    if (c28x_model.eallow == 0u) {
        c28x_model.protected_write_violations++;
        return false;
    }
    return true;
}

static void wdkey_write(uint16_t v)
{
    c28x_model_t *m = &c28x_model;
    if (m->wdkey_writes < C28X_MODEL_WDKEY_LOG) {
        m->wdkey_log[m->wdkey_writes] = v;
        m->wdkey_writes++;
    }
    m->sysctrl.WDKEY = v;
    if (v == C28X_WDKEY_ARM) {
        m->wd_armed = true;
    } else if ((v == C28X_WDKEY_CONFIRM) && m->wd_armed) {
        m->wd_armed = false;
        m->sysctrl.WDCNTR = 0u;
        m->wd_counter_resets++;
    } else {
        /* any other value leaves the key machine where it is */
    }
}

void c28x_model_wr16(volatile uint16_t *reg, uint16_t v)
{
    c28x_model_t *m = &c28x_model;
    volatile c28x_sysctrl_regs_t *s = &m->sysctrl;

    if (is16(reg, &s->WDKEY)) {
        wdkey_write(v);
    } else if (is16(reg, &s->WDCR)) {
        if (!protected_ok()) { return; }
        if ((v & C28X_WDCR_WDCHK_MASK) != C28X_WDCR_WDCHK) {
            m->wd_check_violations++;
        }
        {
            uint16_t flag = (uint16_t)(s->WDCR & C28X_WDCR_WDFLAG);
            if ((v & C28X_WDCR_WDFLAG) != 0u) { flag = 0u; }
            s->WDCR = (uint16_t)((v & (C28X_WDCR_WDDIS | C28X_WDCR_WDPS_MASK)) | flag);
        }
    } else if (is16(reg, &s->PLLCR)) {
        if (!protected_ok()) { return; }
        s->PLLCR = (uint16_t)(v & C28X_PLLCR_DIV_MASK);
        s->PLLSTS = (uint16_t)(s->PLLSTS | C28X_PLLSTS_PLLLOCKS);
    } else if (is16(reg, &s->PLLSTS)) {
        if (!protected_ok()) { return; }
        s->PLLSTS = (uint16_t)((v & (C28X_PLLSTS_DIVSEL_MASK | C28X_PLLSTS_MCLKOFF | C28X_PLLSTS_OSCOFF | C28X_PLLSTS_PLLOFF))
                               | (s->PLLSTS & (C28X_PLLSTS_PLLLOCKS | C28X_PLLSTS_MCLKSTS)));
    } else if (is16(reg, &s->SCSR)) {
        if (!protected_ok()) { return; }
        /* WDOVERRIDE is write-1-to-clear (it locks); WDENINT is plain. */
        s->SCSR = (uint16_t)((s->SCSR & C28X_SCSR_WDOVERRIDE & (uint16_t)~(v & C28X_SCSR_WDOVERRIDE))
                             | (v & C28X_SCSR_WDENINT));
    } else if (is16(reg, &s->PCLKCR0) || is16(reg, &s->PCLKCR1) || is16(reg, &s->PCLKCR3) ||
               is16(reg, &s->HISPCP) || is16(reg, &s->LOSPCP) || is16(reg, &s->XCLK)) {
        if (!protected_ok()) { return; }
        *reg = v;
    } else if (is16(reg, &m->timer0.TCR)) {
        uint16_t tcr = (uint16_t)(v & (uint16_t)~(C28X_TCR_TIF | C28X_TCR_TRB));
        uint16_t tif = (uint16_t)(m->timer0.TCR & C28X_TCR_TIF);
        if ((v & C28X_TCR_TIF) != 0u) { tif = 0u; }
        if ((v & C28X_TCR_TRB) != 0u) { m->timer0.TIM = m->timer0.PRD; }
        m->timer0.TCR = (uint16_t)(tcr | tif);
    } else if (is16(reg, &m->pie.PIEACK)) {
        m->pie.PIEACK = (uint16_t)(m->pie.PIEACK & (uint16_t)~v);
        if (m->timer0_tick_during_task) {
            m->timer0_tick_during_task = false;
            m->timer0.TCR = (uint16_t)(m->timer0.TCR | C28X_TCR_TIF);
        }
    } else if (is16(reg, &m->pie.PIECTRL)) {
        m->pie.PIECTRL = (uint16_t)(v & C28X_PIECTRL_ENPIE);
    } else {
        *reg = v;
    }
}

void c28x_model_wr32(volatile uint32_t *reg, uint32_t v)
{
    c28x_model_t *m = &c28x_model;
    volatile c28x_ecan_regs_t *e = &m->ecana;
    volatile c28x_gpio_data_regs_t *g = &m->gpiodata;

    if (is32(reg, &e->CANTRS)) {
        e->CANTRS |= v;
    } else if (is32(reg, &e->CANTRR)) {
        e->CANTRR |= v;
    } else if (is32(reg, &e->CANTA) || is32(reg, &e->CANAA) ||
               is32(reg, &e->CANGIF0) || is32(reg, &e->CANGIF1)) {
        *reg &= ~v;
    } else if (is32(reg, &e->CANRMP)) {
        e->CANRMP &= ~v;
        e->CANRML &= ~v;
    } else if (is32(reg, &e->CANRML)) {
        /* read-only */
    } else if (is32(reg, &e->CANMC)) {
        if (!protected_ok()) { return; }
        e->CANMC = v & ~C28X_CANMC_SRES;
        if ((v & C28X_CANMC_CCR) != 0u) {
            e->CANES |= C28X_CANES_CCE;
        } else {
            e->CANES &= ~C28X_CANES_CCE;
        }
    } else if (is32(reg, &e->CANBTC)) {
        if (!protected_ok()) { return; }
        if ((e->CANES & C28X_CANES_CCE) == 0u) {
            return; /* the device ignores BTC writes unless CCE = 1 */
        }
        e->CANBTC = v;
    } else if (is32(reg, &e->CANTIOC) || is32(reg, &e->CANRIOC) ||
               is32(reg, &e->CANGIM) || is32(reg, &e->CANMIM)) {
        if (!protected_ok()) { return; }
        *reg = v;
    } else if (is32(reg, &e->CANES) || is32(reg, &e->CANTEC) || is32(reg, &e->CANREC)) {
        /* status registers: not writable by software in this model */
    } else if (is32(reg, &g->GPASET)) {
        g->GPADAT |= v;
    } else if (is32(reg, &g->GPACLEAR)) {
        g->GPADAT &= ~v;
    } else if (is32(reg, &g->GPATOGGLE)) {
        g->GPADAT ^= v;
    } else if (is32(reg, &g->GPBSET)) {
        g->GPBDAT |= v;
    } else if (is32(reg, &g->GPBCLEAR)) {
        g->GPBDAT &= ~v;
    } else if (is32(reg, &g->GPBTOGGLE)) {
        g->GPBDAT ^= v;
    } else if ((const volatile void *)reg >= (const volatile void *)&m->gpioctrl &&
               (const volatile void *)reg < (const volatile void *)(&m->gpioctrl + 1)) {
        if (!protected_ok()) { return; }
        *reg = v;
    } else {
        *reg = v;
    }
}

void c28x_model_ecan_deliver(uint16_t mb, uint32_t id, uint16_t dlc, const uint_least8_t *data)
{
    c28x_model_t *m = &c28x_model;
    volatile c28x_ecan_mbox_t *b;
    uint32_t bit;
    uint32_t lo = 0u;
    uint32_t hi = 0u;
    uint16_t k;

    if ((mb >= C28X_ECAN_MBOXES) || (dlc > 8u)) {
        return;
    }
    b = &m->ecana_mbox.mbox[mb];
    bit = 1UL << mb;
    for (k = 0u; k < dlc; k++) {
        uint32_t byte = (uint32_t)data[k] & 0xFFu;
        if (k < 4u) {
            lo |= byte << (24u - (8u * (uint32_t)k));
        } else {
            hi |= byte << (24u - (8u * ((uint32_t)k - 4u)));
        }
    }
    b->MSGID = (b->MSGID & ~(C28X_MSGID_STD_MASK << C28X_MSGID_STD_SHIFT)) |
               ((id & C28X_MSGID_STD_MASK) << C28X_MSGID_STD_SHIFT);
    b->MSGCTRL = (b->MSGCTRL & ~C28X_MSGCTRL_DLC_MASK) | ((uint32_t)dlc & C28X_MSGCTRL_DLC_MASK);
    b->MDL = lo;
    b->MDH = hi;
    if ((m->ecana.CANRMP & bit) != 0u) {
        m->ecana.CANRML |= bit;
    }
    m->ecana.CANRMP |= bit;
}

void c28x_model_ecan_complete_tx(void)
{
    c28x_model_t *m = &c28x_model;
    m->ecana.CANTA |= m->ecana.CANTRS;
    m->ecana.CANTRS = 0u;
}

void c28x_model_ecan_set_errors(uint32_t canes_error_bits, uint16_t tec, uint16_t rec)
{
    c28x_model_t *m = &c28x_model;
    const uint32_t err = C28X_CANES_EW | C28X_CANES_EP | C28X_CANES_BO;
    m->ecana.CANES = (m->ecana.CANES & ~err) | (canes_error_bits & err);
    m->ecana.CANTEC = tec;
    m->ecana.CANREC = rec;
}
