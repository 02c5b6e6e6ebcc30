/* Private: the open functions of the transport implementations behind
 * can_transport.h (the dispatch's table); their shared helpers are public in
 * can_transport.h and defined in transport_base.c. */
#ifndef HAL_LINUX_CAN_TRANSPORT_IMPL_H
#define HAL_LINUX_CAN_TRANSPORT_IMPL_H

#include "hal_linux/can_transport.h"
#include "hal_linux/hal_linux.h"
#include "hal_linux/lcm_transport.h"

bool abs_socketcan_open(abs_can_transport_t *t, char *err, size_t err_len);
bool abs_lcm_transport_open(abs_can_transport_t *t, char *err, size_t err_len);
bool abs_slcan_open(abs_can_transport_t *t, char *err, size_t err_len);

#endif
