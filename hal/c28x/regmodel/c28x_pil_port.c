/* The F28335 shim on its register model for a processor-in-the-loop host
 * (include/c28x/pil_port.h). */
#include "c28x/pil_port.h"

#include "../c28x_hw.h"
#include "../c28x_shim.h"

#if C28X_PIL_TX_CAP != C28X_TX_CAP
#error "C28X_PIL_TX_CAP must be the shim's C28X_TX_CAP"
#endif

bool c28x_pil_power_up(const abs_bcu_params_t *p)
{
    c28x_model_reset();
    return c28x_bcu_unit_init(p);
}

void c28x_pil_period(void)
{
    c28x_timer0_isr();
}

void c28x_pil_background(void)
{
    c28x_background_once();
}

bool c28x_pil_deliver(const abs_can_frame_t *f)
{
    bool placed = false;
    uint16_t k;
    for (k = 0u; (k < C28X_MBOX_COUNT) && !placed; k++) {
        if (c28x_mbox_map[k].receive && (c28x_mbox_map[k].id == f->id)) {
            c28x_model_ecan_deliver(c28x_mbox_map[k].mbox, f->id, f->dlc, f->data);
            placed = true;
        }
    }
    return placed;
}

/* The frame mailbox m holds. */
static abs_can_frame_t mailbox_frame(const c28x_mbox_map_t *m)
{
    const volatile c28x_ecan_mbox_t *b = &c28x_model.ecana_mbox.mbox[m->mbox];
    abs_can_frame_t f;
    uint16_t j;
    f.id = (b->MSGID >> C28X_MSGID_STD_SHIFT) & C28X_MSGID_STD_MASK;
    f.dlc = (uint16_t)(b->MSGCTRL & C28X_MSGCTRL_DLC_MASK);
    for (j = 0u; j < 8u; j++) {
        uint32_t w = (j < 4u) ? b->MDL : b->MDH;
        uint32_t byte_in_word = (uint32_t)j & 3u;
        f.data[j] = (uint_least8_t)((w >> (24u - (8u * byte_in_word))) & 0xFFu);
    }
    return f;
}

uint16_t c28x_pil_collect_tx(abs_can_frame_t out[C28X_PIL_TX_CAP])
{
    const uint32_t trs = c28x_model.ecana.CANTRS;
    uint16_t n = 0u;
    uint16_t i;
    uint16_t k;
    for (i = 0u; (i < c28x_dev.task.tx_n) && (n < C28X_PIL_TX_CAP); i++) {
        for (k = 0u; k < C28X_MBOX_COUNT; k++) {
            const c28x_mbox_map_t *m = &c28x_mbox_map[k];
            if (!m->receive && (m->id == c28x_dev.tx[i].id) && ((trs & (1UL << m->mbox)) != 0u)) {
                out[n] = mailbox_frame(m);
                n++;
                break;
            }
        }
    }
    c28x_model_ecan_complete_tx();
    return n;
}

bool c28x_pil_bcu_ok(void)
{
    return c28x_dev.bcu_ok;
}

uint32_t c28x_pil_tx_refused(void)
{
    return c28x_dev.task.tx_refused;
}
