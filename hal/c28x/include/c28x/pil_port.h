/*
 * The F28335 shim on its register model as a processor-in-the-loop host drives
 * it (hal/arm_m4f/m4f_pil_main.c): the unit's power-up, its period and
 * background entry points, the unit's state it reports, and the bus side of
 * the eCAN model. It is the one interface another target uses to run the
 * F28335's own task, so that target includes none of hal/c28x's headers.
 * Off-target only (regmodel/c28x_pil_port.c): on the device a real bus and
 * CAN core do what c28x_pil_deliver and c28x_pil_collect_tx do here.
 */
#ifndef C28X_PIL_PORT_H
#define C28X_PIL_PORT_H

#include <stdint.h>
#include <stdbool.h>
#include "abs/bcu.h"

#ifdef __cplusplus
extern "C" {
#endif

#define C28X_PIL_TX_CAP 4u /* frames one period may send (the shim's C28X_TX_CAP) */

/* Power-on: the register model at its reset values, then the unit brought up
 * with p (c28x_bcu_unit_init); false when the firmware refused p and runs its
 * built-in set. */
bool c28x_pil_power_up(const abs_bcu_params_t *p);

/* One BCU period: the timer 0 interrupt (c28x_timer0_isr). */
void c28x_pil_period(void);

/* One pass of the background loop (the watchdog service). */
void c28x_pil_background(void);

/* The bus delivers f into the receive mailbox of its identifier; false when
 * no receive mailbox takes it. */
bool c28x_pil_deliver(const abs_can_frame_t *f);

/* The CAN core sends what the last period requested: the frames, in the order
 * the task queued them, into out; then every request completes (TRS -> TA).
 * Returns how many. */
uint16_t c28x_pil_collect_tx(abs_can_frame_t out[C28X_PIL_TX_CAP]);

bool c28x_pil_bcu_ok(void);          /* the firmware took the parameter set */
uint32_t c28x_pil_tx_refused(void);  /* frames the transmit mailboxes refused */

#ifdef __cplusplus
}
#endif

#endif /* C28X_PIL_PORT_H */
