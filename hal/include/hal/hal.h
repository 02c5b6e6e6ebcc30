/* The whole HAL boundary (docs/hal.md). */
#ifndef HAL_H
#define HAL_H
#include "hal/hal_time.h"
#include "hal/hal_can.h"
#include "hal/hal_watchdog.h"
#include "hal/hal_fault.h"
#endif /* HAL_H */
