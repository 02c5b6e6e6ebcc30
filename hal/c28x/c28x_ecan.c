/*
 * eCAN-A of the F28335 behind hal_can.h.
 *
 * One mailbox per message of docs/abs.dbc (c28x_mbox_map). Receive mailboxes
 * accept exactly their identifier (AME = 0, no acceptance mask); transmit
 * mailboxes carry the BCU's three messages with the command frames on the
 * highest priority. The timer ISR polls: no CAN interrupt is used, so the BCU
 * period stays the only interrupt and its timing is deterministic.
 *
 * Data bytes: CANMC.DBO = 0, so frame byte 0 is MDL[31:24], byte 3 MDL[7:0],
 * byte 4 MDH[31:24], byte 7 MDH[7:0]. Each byte travels in a uint_least8_t
 * (16 bits wide on the C28x) and is masked with 0xFF.
 */
#include <stddef.h>
#include "c28x_shim.h"
#include "c28x_hw.h"

const c28x_mbox_map_t c28x_mbox_map[C28X_MBOX_COUNT] = {
    /* id                        mbox dlc                   receive tpl */
    { ABS_ID_RDU_SENSOR_A,        0u, ABS_DLC_RDU_SENSOR,   true,  0u },
    { ABS_ID_RDU_SENSOR_B,        1u, ABS_DLC_RDU_SENSOR,   true,  0u },
    { ABS_ID_EMAC_FB_BASE + 0u,   2u, ABS_DLC_EMAC_FB,      true,  0u },
    { ABS_ID_EMAC_FB_BASE + 1u,   3u, ABS_DLC_EMAC_FB,      true,  0u },
    { ABS_ID_EMAC_FB_BASE + 2u,   4u, ABS_DLC_EMAC_FB,      true,  0u },
    { ABS_ID_EMAC_FB_BASE + 3u,   5u, ABS_DLC_EMAC_FB,      true,  0u },
    { ABS_ID_PILOT_DEMAND,        6u, ABS_DLC_PILOT_DEMAND, true,  0u },
    { ABS_ID_BCU_STATUS,         29u, ABS_DLC_BCU_STATUS,   false, 1u },
    { ABS_ID_BCU_CMD_B,          30u, ABS_DLC_BCU_CMD,      false, 30u },
    { ABS_ID_BCU_CMD_A,          31u, ABS_DLC_BCU_CMD,      false, 31u },
};

/* ------------------------------------------------------------- bit timing */
/*
 * Bit time = tq_per_bit time quanta of brp / CAN clock each, with
 * tq_per_bit = 1 (sync) + tseg1 + tseg2 and the sample point after 1 + tseg1.
 * Module limits: brp 1..256, tseg1 3..16, tseg2 2..8, tseg1 >= tseg2,
 * tq_per_bit 8..25, sjw <= min(4, tseg2). The eCAN clock is SYSCLKOUT / 2.
 * Among the exact divisions, take the one whose sample point is closest to
 * the target, more quanta winning a tie. For 150 MHz and 1 Mbit/s:
 * 75 MHz / 1 Mbit/s = 75 = 5 x 15 -> brp 5, 15 TQ, tseg1 11, tseg2 3,
 * sample point 12/15 = 80 %, sjw 3, CANBTC 0x00040252.
 */
bool c28x_can_timing(uint32_t sysclk_hz, uint32_t bitrate_bps, uint16_t sample_point_permille,
                     c28x_can_timing_t *t)
{
    uint32_t can_clk;
    uint32_t quanta;
    uint16_t n;
    bool found = false;
    uint32_t best_err = 0xFFFFFFFFUL;

    if ((t == NULL) || (bitrate_bps == 0u) || (sysclk_hz == 0u) ||
        (sample_point_permille < 500u) || (sample_point_permille > 950u)) {
        return false;
    }
    can_clk = sysclk_hz / 2u;
    if ((can_clk % bitrate_bps) != 0u) {
        return false;
    }
    quanta = can_clk / bitrate_bps;        /* brp * tq_per_bit */
    for (n = 8u; n <= 25u; n++) {
        uint32_t brp;
        uint32_t tseg2;
        uint32_t tseg1;
        uint32_t sp;
        uint32_t err;
        if ((quanta % n) != 0u) {
            continue;
        }
        brp = quanta / n;
        if ((brp < 1u) || (brp > 256u)) {
            continue;
        }
        /* tseg2 = n - round(n * sp) with the sample point after sync + tseg1 */
        tseg2 = (uint32_t)n - ((((uint32_t)n * sample_point_permille) + 500u) / 1000u);
        if (tseg2 < 2u) { tseg2 = 2u; }
        if (tseg2 > 8u) { tseg2 = 8u; }
        tseg1 = (uint32_t)n - 1u - tseg2;
        if ((tseg1 < 3u) || (tseg1 > 16u) || (tseg1 < tseg2)) {
            continue;
        }
        sp = (1000u * (1u + tseg1)) / (uint32_t)n;
        err = (sp > sample_point_permille) ? (sp - (uint32_t)sample_point_permille)
                                           : ((uint32_t)sample_point_permille - sp);
        if (!found || (err <= best_err)) {
            uint32_t sjw = (tseg2 < 4u) ? tseg2 : 4u;
            found = true;
            best_err = err;
            t->can_clk_hz = can_clk;
            t->brp = (uint16_t)brp;
            t->tq_per_bit = n;
            t->tseg1 = (uint16_t)tseg1;
            t->tseg2 = (uint16_t)tseg2;
            t->sjw = (uint16_t)sjw;
            t->sample_point_permille = (uint16_t)sp;
            t->btc = ((brp - 1u) << C28X_CANBTC_BRP_SHIFT) |
                     ((sjw - 1u) << C28X_CANBTC_SJW_SHIFT) |
                     ((tseg1 - 1u) << C28X_CANBTC_TSEG1_SHIFT) |
                     ((tseg2 - 1u) << C28X_CANBTC_TSEG2_SHIFT);
        }
    }
    return found;
}

/* -------------------------------------------------------------------- pins */
/* GPIO30 = CANRXA, GPIO31 = CANTXA (peripheral function 1), pull-ups on,
 * CANRXA input asynchronous (no qualification). */
static void ecan_pins(void)
{
    uint32_t mux;
    uint32_t qsel;
    uint32_t pud;
    C28X_EALLOW();
    pud = C28X_RD32(C28X_GPIOCTRL->GPAPUD);
    C28X_WR32(C28X_GPIOCTRL->GPAPUD, pud & ~((1UL << 30) | (1UL << 31)));
    qsel = C28X_RD32(C28X_GPIOCTRL->GPAQSEL2);
    C28X_WR32(C28X_GPIOCTRL->GPAQSEL2, qsel | (3UL << 28));
    mux = C28X_RD32(C28X_GPIOCTRL->GPAMUX2);
    mux &= (uint32_t)~((3UL << 28) | (3UL << 30));
    mux |= (1UL << 28) | (1UL << 30);
    C28X_WR32(C28X_GPIOCTRL->GPAMUX2, mux);
    C28X_EDIS();
}

static bool wait_cce(bool set)
{
    uint32_t n;
    for (n = 0u; n < C28X_POLL_LIMIT; n++) {
        bool cce = (C28X_RD32(C28X_ECANA->CANES) & C28X_CANES_CCE) != 0u;
        if (cce == set) {
            return true;
        }
    }
    return false;
}

static const c28x_mbox_map_t *map_for_id(uint32_t id)
{
    uint16_t k;
    for (k = 0u; k < C28X_MBOX_COUNT; k++) {
        if (c28x_mbox_map[k].id == id) {
            return &c28x_mbox_map[k];
        }
    }
    return 0;
}

/* -------------------------------------------------------------------- init */
hal_can_status_t hal_can_init(uint32_t bitrate_bps)
{
    c28x_device_t *d = &c28x_dev;
    uint32_t mc;
    uint32_t me = 0u;
    uint32_t md = 0u;
    uint16_t k;

    d->can_ready = false;
    if (!c28x_can_timing(d->sysclk_hz, bitrate_bps, C28X_CAN_SAMPLE_POINT_PERMILLE, &d->can_timing)) {
        return HAL_CAN_ERR_PARAM;
    }
    ecan_pins();

    C28X_EALLOW();
    C28X_WR32(C28X_ECANA->CANTIOC, C28X_CANTIOC_TXFUNC);
    C28X_WR32(C28X_ECANA->CANRIOC, C28X_CANRIOC_RXFUNC);
    /* eCAN mode, byte 0 in MDL[31:24], automatic bus-on, run under debug halt. */
    C28X_WR32(C28X_ECANA->CANMC, C28X_CANMC_SCB | C28X_CANMC_ABO | C28X_CANMC_SUSP);
    C28X_WR32(C28X_ECANA->CANGIM, 0u);
    C28X_WR32(C28X_ECANA->CANMIM, 0u);
    C28X_EDIS();

    /* Mailbox RAM is undefined after reset: control fields to zero, flags cleared. */
    C28X_WR32(C28X_ECANA->CANME, 0u);
    for (k = 0u; k < C28X_ECAN_MBOXES; k++) {
        C28X_WR32(C28X_ECANA_MB->mbox[k].MSGCTRL, 0u);
    }
    C28X_WR32(C28X_ECANA->CANTA, 0xFFFFFFFFUL);
    C28X_WR32(C28X_ECANA->CANRMP, 0xFFFFFFFFUL);
    C28X_WR32(C28X_ECANA->CANGIF0, 0xFFFFFFFFUL);
    C28X_WR32(C28X_ECANA->CANGIF1, 0xFFFFFFFFUL);

    /* Bit timing: request configuration mode, wait for CCE, write, leave. */
    C28X_EALLOW();
    mc = C28X_RD32(C28X_ECANA->CANMC);
    C28X_WR32(C28X_ECANA->CANMC, mc | C28X_CANMC_CCR);
    C28X_EDIS();
    if (!wait_cce(true)) {
        return HAL_CAN_ERR_HW;
    }
    C28X_EALLOW();
    C28X_WR32(C28X_ECANA->CANBTC, d->can_timing.btc);
    mc = C28X_RD32(C28X_ECANA->CANMC);
    C28X_WR32(C28X_ECANA->CANMC, mc & ~C28X_CANMC_CCR);
    C28X_EDIS();
    if (!wait_cce(false)) {
        return HAL_CAN_ERR_HW;
    }

    /* Identifiers (only writable while the mailbox is disabled), directions. */
    for (k = 0u; k < C28X_MBOX_COUNT; k++) {
        const c28x_mbox_map_t *m = &c28x_mbox_map[k];
        uint32_t bit = (uint32_t)1u << m->mbox; /* 32-bit on every target: 1u is 16-bit on the C28x, 1UL 64-bit on LP64 */
        C28X_WR32(C28X_ECANA_MB->mbox[m->mbox].MSGID, (m->id & C28X_MSGID_STD_MASK) << C28X_MSGID_STD_SHIFT);
        C28X_WR32(C28X_ECANA_MB->mbox[m->mbox].MSGCTRL,
                  ((uint32_t)m->tpl << C28X_MSGCTRL_TPL_SHIFT) | ((uint32_t)m->dlc & C28X_MSGCTRL_DLC_MASK));
        if (m->receive) {
            md |= bit;
        }
        me |= bit;
    }
    C28X_WR32(C28X_ECANA->CANMD, md);
    C28X_WR32(C28X_ECANA->CANME, me);

    d->can_es_prev = 0u;
    d->can_error_events = 0u;
    d->rx_next = 0u;
    d->can_ready = true;
    return HAL_CAN_OK;
}

/* -------------------------------------------------------------------- send */
HAL_RAMFUNC hal_can_status_t hal_can_send(const abs_can_frame_t *f)
{
    c28x_device_t *d = &c28x_dev;
    const c28x_mbox_map_t *m;
    uint32_t bit;
    uint32_t me;
    uint32_t lo = 0u;
    uint32_t hi = 0u;
    uint16_t k;
    volatile c28x_ecan_mbox_t *mb;

    if ((f == NULL) || (f->dlc > 8u) || !d->can_ready) {
        return HAL_CAN_ERR_PARAM;
    }
    m = map_for_id(f->id);
    if ((m == NULL) || m->receive) {
        return HAL_CAN_ERR_ID;
    }
    if ((C28X_RD32(C28X_ECANA->CANES) & C28X_CANES_BO) != 0u) {
        d->can_stats.tx_dropped++;
        return HAL_CAN_ERR_BUS_OFF;
    }
    bit = (uint32_t)1u << m->mbox;
    if ((C28X_RD32(C28X_ECANA->CANTRS) & bit) != 0u) {
        d->can_stats.tx_dropped++;
        return HAL_CAN_BUSY;
    }
    for (k = 0u; k < f->dlc; k++) {
        uint32_t byte = (uint32_t)f->data[k] & 0xFFu;
        if (k < 4u) {
            lo |= byte << (24u - (8u * (uint32_t)k));
        } else {
            hi |= byte << (24u - (8u * ((uint32_t)k - 4u)));
        }
    }
    mb = &C28X_ECANA_MB->mbox[m->mbox];
    C28X_WR32(C28X_ECANA->CANTA, bit);                 /* clear a stale acknowledge */
    me = C28X_RD32(C28X_ECANA->CANME);
    C28X_WR32(C28X_ECANA->CANME, me & ~bit);           /* the ID is writable only while disabled */
    C28X_WR32(mb->MSGID, (f->id & C28X_MSGID_STD_MASK) << C28X_MSGID_STD_SHIFT);
    C28X_WR32(mb->MSGCTRL, ((uint32_t)m->tpl << C28X_MSGCTRL_TPL_SHIFT) | ((uint32_t)f->dlc & C28X_MSGCTRL_DLC_MASK));
    C28X_WR32(mb->MDL, lo);
    C28X_WR32(mb->MDH, hi);
    C28X_WR32(C28X_ECANA->CANME, me | bit);
    C28X_WR32(C28X_ECANA->CANTRS, bit);                /* write-1-to-set: only this mailbox */
    d->can_stats.frames_tx++;
    return HAL_CAN_OK;
}

/* ----------------------------------------------------------------- receive */
HAL_RAMFUNC hal_can_status_t hal_can_receive(abs_can_frame_t *f)
{
    c28x_device_t *d = &c28x_dev;
    uint32_t rmp;
    uint16_t i;

    if ((f == NULL) || !d->can_ready) {
        return HAL_CAN_ERR_PARAM;
    }
    rmp = C28X_RD32(C28X_ECANA->CANRMP);
    if (rmp == 0u) {
        return HAL_CAN_EMPTY;
    }
    /* Round-robin over the receive mailboxes so no stream starves another. */
    for (i = 0u; i < C28X_MBOX_COUNT; i++) {
        uint16_t k = (uint16_t)((d->rx_next + i) % C28X_MBOX_COUNT);
        const c28x_mbox_map_t *m = &c28x_mbox_map[k];
        uint32_t bit = (uint32_t)1u << m->mbox;
        if (m->receive && (rmp & bit) != 0u) {
            volatile c28x_ecan_mbox_t *mb = &C28X_ECANA_MB->mbox[m->mbox];
            uint32_t lo = C28X_RD32(mb->MDL);
            uint32_t hi = C28X_RD32(mb->MDH);
            uint32_t id = C28X_RD32(mb->MSGID);
            uint32_t ctrl = C28X_RD32(mb->MSGCTRL);
            uint16_t dlc = (uint16_t)(ctrl & C28X_MSGCTRL_DLC_MASK);
            uint16_t b;
            if ((C28X_RD32(C28X_ECANA->CANRML) & bit) != 0u) {
                d->can_stats.rx_overruns++;
            }
            C28X_WR32(C28X_ECANA->CANRMP, bit);        /* write-1-to-clear: only this mailbox */
            if (dlc > 8u) {
                dlc = 8u;                              /* DLC 9..15 means 8 data bytes */
            }
            f->id = (id >> C28X_MSGID_STD_SHIFT) & C28X_MSGID_STD_MASK;
            f->dlc = dlc;
            for (b = 0u; b < 8u; b++) {
                uint32_t w = (b < 4u) ? lo : hi;
                uint32_t shift = 24u - (8u * ((uint32_t)b & 3u));
                f->data[b] = (uint_least8_t)((b < dlc) ? ((w >> shift) & 0xFFu) : 0u);
            }
            d->rx_next = (uint16_t)((k + 1u) % C28X_MBOX_COUNT);
            d->can_stats.frames_rx++;
            return HAL_CAN_OK;
        }
    }
    return HAL_CAN_EMPTY;
}

/* ------------------------------------------------------------------ status */
static uint16_t sat_add16(uint16_t a, uint16_t b)
{
    uint32_t s = (uint32_t)a + (uint32_t)b;
    return (uint16_t)((s > 0xFFFFu) ? 0xFFFFu : s);
}

HAL_RAMFUNC void hal_can_poll_status(void)
{
    c28x_device_t *d = &c28x_dev;
    uint32_t es = C28X_RD32(C28X_ECANA->CANES);
    uint32_t rising = es & ~d->can_es_prev;

    if ((rising & C28X_CANES_BO) != 0u) {
        d->can_stats.bus_off_events++;
        d->can_error_events = sat_add16(d->can_error_events, 1u);
    }
    if ((rising & C28X_CANES_EP) != 0u) {
        d->can_stats.error_passive_events++;
        d->can_error_events = sat_add16(d->can_error_events, 1u);
    }
    d->can_stats.bus_off = (es & C28X_CANES_BO) != 0u;
    d->can_stats.error_passive = (es & C28X_CANES_EP) != 0u;
    d->can_stats.tx_error_counter = (uint16_t)(C28X_RD32(C28X_ECANA->CANTEC) & 0xFFu);
    d->can_stats.rx_error_counter = (uint16_t)(C28X_RD32(C28X_ECANA->CANREC) & 0xFFu);
    d->can_es_prev = es;
}

void hal_can_get_stats(hal_can_stats_t *s)
{
    if (s != NULL) {
        *s = c28x_dev.can_stats;
    }
}

HAL_RAMFUNC uint16_t hal_can_take_error_events(void)
{
    uint16_t n = c28x_dev.can_error_events;
    c28x_dev.can_error_events = 0u;
    return n;
}
