/* HAL of the self-test image: in-memory bus, counted periods (m4f_loop_hal.h). */
#include "m4f_loop_hal.h"

m4f_loop_t m4f_loop;

bool m4f_loop_put(const abs_can_frame_t *f)
{
    if (m4f_loop.to_bcu_n >= M4F_LOOP_QUEUE) {
        m4f_loop.dropped++;
        return false;
    }
    m4f_loop.to_bcu[(uint16_t)((m4f_loop.to_bcu_head + m4f_loop.to_bcu_n) % M4F_LOOP_QUEUE)] = *f;
    m4f_loop.to_bcu_n++;
    return true;
}

uint16_t m4f_loop_take(abs_can_frame_t *out, uint16_t cap)
{
    uint16_t k;
    uint16_t n = (m4f_loop.from_bcu_n < cap) ? m4f_loop.from_bcu_n : cap;
    for (k = 0u; k < n; k++) {
        out[k] = m4f_loop.from_bcu[k];
    }
    m4f_loop.from_bcu_n = 0u;
    return n;
}

void m4f_loop_tick(void)
{
    m4f_loop.periods++;
}

/* ---------------------------------------------------------------- time */
bool hal_time_start(uint32_t period_us)
{
    if (period_us == 0u) {
        return false;
    }
    m4f_loop.period_us = period_us;
    m4f_loop.periods = 0u;
    return true;
}

uint32_t hal_time_period_us(void)
{
    return m4f_loop.period_us;
}

uint32_t hal_time_periods(void)
{
    return m4f_loop.periods;
}

uint32_t hal_time_now_us(void)
{
    return m4f_loop.periods * m4f_loop.period_us;
}

uint16_t hal_time_take_overruns(void)
{
    return 0u; /* periods are counted, not timed: nothing can run past one */
}

/* ----------------------------------------------------------------- CAN */
hal_can_status_t hal_can_init(uint32_t bitrate_bps)
{
    if (bitrate_bps != 1000000UL) {
        return HAL_CAN_ERR_PARAM;
    }
    m4f_loop.to_bcu_head = 0u;
    m4f_loop.to_bcu_n = 0u;
    m4f_loop.from_bcu_n = 0u;
    m4f_loop.can_ready = true;
    return HAL_CAN_OK;
}

hal_can_status_t hal_can_send(const abs_can_frame_t *f)
{
    if (f == 0 || f->dlc > 8u) {
        return HAL_CAN_ERR_PARAM;
    }
    if (m4f_loop.from_bcu_n >= M4F_LOOP_QUEUE) {
        m4f_loop.dropped++;
        return HAL_CAN_BUSY;
    }
    m4f_loop.from_bcu[m4f_loop.from_bcu_n++] = *f;
    return HAL_CAN_OK;
}

hal_can_status_t hal_can_receive(abs_can_frame_t *f)
{
    if (m4f_loop.to_bcu_n == 0u) {
        return HAL_CAN_EMPTY;
    }
    *f = m4f_loop.to_bcu[m4f_loop.to_bcu_head];
    m4f_loop.to_bcu_head = (uint16_t)((m4f_loop.to_bcu_head + 1u) % M4F_LOOP_QUEUE);
    m4f_loop.to_bcu_n--;
    return HAL_CAN_OK;
}

void hal_can_poll_status(void)
{
}

void hal_can_get_stats(hal_can_stats_t *s)
{
    s->frames_rx = 0u;
    s->frames_tx = 0u;
    s->tx_dropped = m4f_loop.dropped;
    s->rx_overruns = 0u;
    s->bus_off_events = 0u;
    s->error_passive_events = 0u;
    s->tx_error_counter = 0u;
    s->rx_error_counter = 0u;
    s->bus_off = false;
    s->error_passive = false;
}

uint16_t hal_can_take_error_events(void)
{
    return 0u;
}

/* ------------------------------------------------- watchdog: none in QEMU */
void hal_watchdog_start(void)
{
}

void hal_watchdog_service_background(void)
{
}

void hal_watchdog_service_period(void)
{
}

bool hal_watchdog_caused_reset(void)
{
    return false;
}

/* -------------------------------------------------------- fault output */
void hal_fault_init(void)
{
    m4f_loop.fault = true;
}

void hal_fault_set(hal_fault_output_t out, bool asserted)
{
    if (out == HAL_FAULT_BCU) {
        m4f_loop.fault = asserted;
    }
}

bool hal_fault_get(hal_fault_output_t out)
{
    return (out == HAL_FAULT_BCU) ? m4f_loop.fault : false;
}
