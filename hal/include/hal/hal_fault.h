/*
 * HAL fault outputs: discrete signals to the cockpit / aircraft systems.
 *
 * Each target maps the outputs to pins (the DSP: a GPIO; Linux: a log line and
 * an LCM status field). Outputs are fail-safe at the pin: a unit that is held
 * in reset or unpowered must read as "fault" (docs/hal.md).
 */
#ifndef HAL_FAULT_H
#define HAL_FAULT_H

#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    HAL_FAULT_BCU = 0,   /* anti-skid inoperative or degraded: cockpit caution */
    HAL_FAULT_COUNT
} hal_fault_output_t;

/* Initialises every output in the asserted ("fault") state. */
void hal_fault_init(void);

/* Drives one output; unknown outputs are ignored. */
void hal_fault_set(hal_fault_output_t out, bool asserted);

/* Last value driven (false for unknown outputs). */
bool hal_fault_get(hal_fault_output_t out);

#ifdef __cplusplus
}
#endif

#endif /* HAL_FAULT_H */
