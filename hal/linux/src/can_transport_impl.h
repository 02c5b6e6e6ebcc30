/* Private: the two transport implementations behind can_transport.h. */
#ifndef HAL_LINUX_CAN_TRANSPORT_IMPL_H
#define HAL_LINUX_CAN_TRANSPORT_IMPL_H

#include "hal_linux/can_transport.h"

bool abs_socketcan_open(abs_can_transport_t *t, char *err, size_t err_len);
bool abs_lcm_transport_open(abs_can_transport_t *t, char *err, size_t err_len);
bool abs_slcan_open(abs_can_transport_t *t, char *err, size_t err_len);
bool abs_slcan_pending(abs_can_transport_t *t);
struct _lcm_t *abs_lcm_transport_handle(abs_can_transport_t *t);
/* Frames already queued inside the transport (LCM decodes into a queue). */
bool abs_can_transport_pending(abs_can_transport_t *t);

#endif
