/* The loop HAL: an in-memory bus for a harness in the same process (loop_hal.h). */
#include "loop_hal.h"

typedef struct {
    abs_can_frame_t to_bcu[ABS_LOOP_HAL_QUEUE]; /* FIFO */
    uint16_t to_bcu_head;
    uint16_t to_bcu_n;
    abs_can_frame_t from_bcu[ABS_LOOP_HAL_QUEUE];
    uint16_t from_bcu_n;
    uint32_t dropped;
    uint16_t overruns;
    bool fault[HAL_FAULT_COUNT];
} abs_loop_hal_t;

static abs_loop_hal_t loop_hal;

void abs_loop_hal_reset(void)
{
    uint16_t k;

    loop_hal.to_bcu_head = 0u;
    loop_hal.to_bcu_n = 0u;
    loop_hal.from_bcu_n = 0u;
    loop_hal.dropped = 0u;
    loop_hal.overruns = 0u;
    for (k = 0u; k < (uint16_t)HAL_FAULT_COUNT; k++) {
        loop_hal.fault[k] = true;
    }
}

bool abs_loop_hal_put(const abs_can_frame_t *f)
{
    if (loop_hal.to_bcu_n >= ABS_LOOP_HAL_QUEUE) {
        loop_hal.dropped++;
        return false;
    }
    loop_hal.to_bcu[(uint16_t)((loop_hal.to_bcu_head + loop_hal.to_bcu_n) % ABS_LOOP_HAL_QUEUE)] = *f;
    loop_hal.to_bcu_n++;
    return true;
}

uint16_t abs_loop_hal_take(abs_can_frame_t *out, uint16_t cap)
{
    uint16_t k;
    uint16_t n = (loop_hal.from_bcu_n < cap) ? loop_hal.from_bcu_n : cap;

    for (k = 0u; k < n; k++) {
        out[k] = loop_hal.from_bcu[k];
    }
    loop_hal.from_bcu_n = 0u;
    return n;
}

uint32_t abs_loop_hal_dropped(void)
{
    return loop_hal.dropped;
}

void abs_loop_hal_overrun(void)
{
    if (loop_hal.overruns < 0xFFFFu) {
        loop_hal.overruns++;
    }
}

/* ---------------------------------------------------------------- time */
uint16_t hal_time_take_overruns(void)
{
    uint16_t n = loop_hal.overruns;
    loop_hal.overruns = 0u;
    return n;
}

/* ----------------------------------------------------------------- CAN */
hal_can_status_t hal_can_init(uint32_t bitrate_bps)
{
    (void)bitrate_bps;
    abs_loop_hal_reset();
    return HAL_CAN_OK;
}

hal_can_status_t hal_can_send(const abs_can_frame_t *f)
{
    if ((f == 0) || (f->dlc > 8u)) {
        return HAL_CAN_ERR_PARAM;
    }
    if (loop_hal.from_bcu_n >= ABS_LOOP_HAL_QUEUE) {
        loop_hal.dropped++;
        return HAL_CAN_BUSY;
    }
    loop_hal.from_bcu[loop_hal.from_bcu_n++] = *f;
    return HAL_CAN_OK;
}

hal_can_status_t hal_can_receive(abs_can_frame_t *f)
{
    if (loop_hal.to_bcu_n == 0u) {
        return HAL_CAN_EMPTY;
    }
    *f = loop_hal.to_bcu[loop_hal.to_bcu_head];
    loop_hal.to_bcu_head = (uint16_t)((loop_hal.to_bcu_head + 1u) % ABS_LOOP_HAL_QUEUE);
    loop_hal.to_bcu_n--;
    return HAL_CAN_OK;
}

void hal_can_poll_status(void)
{
}

uint16_t hal_can_take_error_events(void)
{
    return 0u;
}

/* ------------------------------------------------- fault outputs, watchdog */
void hal_fault_set(hal_fault_output_t out, bool asserted)
{
    if ((uint16_t)out < (uint16_t)HAL_FAULT_COUNT) {
        loop_hal.fault[out] = asserted;
    }
}

bool hal_fault_get(hal_fault_output_t out)
{
    return ((uint16_t)out < (uint16_t)HAL_FAULT_COUNT) ? loop_hal.fault[out] : true;
}

void hal_watchdog_service_period(void)
{
}
