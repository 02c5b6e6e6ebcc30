/*
 * The BCU period task of every target (hal/app/include/app/bcu_task.h,
 * docs/hal.md "The BCU task").
 */
#include "app/bcu_task.h"
#include "hal/hal_ramfunc.h"   /* HAL_RAMFUNC: the DSP runs the task from RAM */

void abs_bcu_task_init(abs_bcu_task_t *t, abs_bcu_t *bcu, abs_can_frame_t *tx, uint16_t tx_cap,
                       uint16_t rx_max)
{
    uint16_t k;

    t->bcu = bcu;
    t->tx = tx;
    t->tx_cap = tx_cap;
    t->rx_max = rx_max;
    t->end_id = ABS_BCU_TASK_NO_END_ID;
    t->tx_n = 0u;
    t->tx_refused = 0u;
    t->rx_refused = 0u;
    t->steps = 0u;
    t->fault_output = true;
    t->end_frame.id = 0u;
    t->end_frame.dlc = 0u;
    for (k = 0u; k < 8u; k++) {
        t->end_frame.data[k] = 0u;
    }
}

void abs_bcu_task_set_end_id(abs_bcu_task_t *t, uint32_t end_id)
{
    t->end_id = end_id;
}

HAL_RAMFUNC abs_bcu_task_drain_t abs_bcu_task_drain(abs_bcu_task_t *t)
{
    abs_can_frame_t f;
    uint16_t k;

    for (k = 0u; k < t->rx_max; k++) {
        if (hal_can_receive(&f) != HAL_CAN_OK) {
            return ABS_BCU_TASK_DRAIN_EMPTY;
        }
        if (f.id == t->end_id) {
            t->end_frame = f;
            return ABS_BCU_TASK_DRAIN_END;
        }
        if (abs_bcu_rx_frame(t->bcu, &f) != ABS_MSG_OK) {
            t->rx_refused++;
        }
    }
    return ABS_BCU_TASK_DRAIN_LIMIT;
}

HAL_RAMFUNC void abs_bcu_task_step(abs_bcu_task_t *t, float dt_s)
{
    uint16_t events;
    uint16_t overruns;
    uint16_t k;

    overruns = hal_time_take_overruns();
    if (overruns != 0u) {
        abs_bcu_report_overruns(t->bcu, overruns);
    }
    hal_can_poll_status();
    events = hal_can_take_error_events();
    if (events != 0u) {
        abs_bcu_report_bus_errors(t->bcu, events);
    }
    t->tx_n = abs_bcu_step(t->bcu, dt_s, t->tx, t->tx_cap);
    for (k = 0u; k < t->tx_n; k++) {
        if (hal_can_send(&t->tx[k]) != HAL_CAN_OK) {
            t->tx_refused++;
        }
    }
    t->fault_output = abs_bcu_fault_output(t->bcu);
    hal_fault_set(HAL_FAULT_BCU, t->fault_output);
    hal_watchdog_service_period();
    t->steps++;
}

HAL_RAMFUNC void abs_bcu_task_period(abs_bcu_task_t *t, float dt_s)
{
    (void)abs_bcu_task_drain(t);
    abs_bcu_task_step(t, dt_s);
}
