/*
 * The LCM transport's own calls, beside the interface every transport has
 * (hal_linux/can_transport.h): its lcm_t, so that a process publishes its
 * typed telemetry on the same instance, the direct udpm mode's publishing and
 * raw handler, and an LCM instance checked to hear itself.
 */
#ifndef HAL_LINUX_LCM_TRANSPORT_H
#define HAL_LINUX_LCM_TRANSPORT_H

#include <stddef.h>
#include <stdbool.h>
#include "hal_linux/can_transport.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The LCM handle of an LCM transport (NULL for SocketCAN), so that the process
 * can publish and receive its typed telemetry on the same instance. Its
 * subscriptions are dispatched from abs_can_transport_receive. */
struct _lcm_t *abs_can_transport_lcm(abs_can_transport_t *t);

/* Direct udpm mode (the LCM transport on a udpm URL, unless the environment
 * sets ABS_LCM_VIA_LIBLCM): the transport owns the socket and there is no
 * lcm_t (abs_can_transport_lcm returns NULL). Typed messages are published
 * with lcm-gen's *_encode and abs_can_transport_lcm_publish (same wire format
 * as lcm_publish), and messages on channels other than the bus reach the
 * handler from inside abs_can_transport_receive. */
typedef void (*abs_lcm_raw_handler_t)(const char *channel, const void *payload, size_t len, void *user);
bool abs_can_transport_lcm_direct(abs_can_transport_t *t);
bool abs_can_transport_lcm_publish(abs_can_transport_t *t, const char *channel, const void *data, size_t len);
void abs_can_transport_lcm_set_handler(abs_can_transport_t *t, abs_lcm_raw_handler_t fn, void *user);

/* Opens an LCM instance on url and checks that it can hear itself (udpm needs
 * a multicast route); NULL and a message in err when not. Used by the LCM
 * transport and by processes that publish telemetry beside SocketCAN. */
struct _lcm_t *abs_lcm_open_checked(const char *url, char *err, size_t err_len);

#ifdef __cplusplus
}
#endif

#endif /* HAL_LINUX_LCM_TRANSPORT_H */
