/*
 * HAL watchdog.
 *
 * Servicing is split in two halves so that either context stalling resets the
 * unit: the background (main loop) arms, the periodic task confirms. On the
 * F28335 these are the 0x55 and 0xAA writes to WDKEY; on Linux the pair feeds
 * a software supervisor (or does nothing when no supervisor is configured).
 */
#ifndef HAL_WATCHDOG_H
#define HAL_WATCHDOG_H

#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Enables the watchdog; from now on both halves must run every period. */
void hal_watchdog_start(void);

/* Background half: call from the main loop as often as it runs. It arms the
 * watchdog once per completed period (the periodic half tells it when). */
void hal_watchdog_service_background(void);

/* Periodic half: call once at the end of every BCU period. */
void hal_watchdog_service_period(void);

/* true if the last reset was caused by the watchdog (false where unknown). */
bool hal_watchdog_caused_reset(void);

#ifdef __cplusplus
}
#endif

#endif /* HAL_WATCHDOG_H */
