/* What the Linux CAN transports share (hal_linux/can_transport.h): the
 * monotonic clock, the receive filter every transport applies, the names of
 * the transport kinds. The dispatch (can_transport.c) and the three
 * implementations (socketcan.c, lcm_transport.c, slcan.c) build on this file;
 * it depends on none of them. */
#define _GNU_SOURCE
#include "hal_linux/can_transport.h"
#include "hal_linux/hal_linux.h"

#include <string.h>
#include <time.h>

int64_t abs_monotonic_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + (int64_t)ts.tv_nsec;
}

bool abs_can_transport_kind_from_name(const char *name, abs_can_transport_kind_t *out)
{
    if (name == NULL) {
        return false;
    }
    if (strcmp(name, "socketcan") == 0) {
        *out = ABS_CAN_TRANSPORT_SOCKETCAN;
        return true;
    }
    if (strcmp(name, "lcm") == 0) {
        *out = ABS_CAN_TRANSPORT_LCM;
        return true;
    }
    if (strcmp(name, "slcan") == 0) {
        *out = ABS_CAN_TRANSPORT_SLCAN;
        return true;
    }
    return false;
}

bool abs_can_transport_accepts(const abs_can_transport_t *t, uint32_t id)
{
    uint16_t k;
    for (k = 0u; k < t->cfg.n_rx_ids; ++k) {
        if (t->cfg.rx_ids[k] == id) {
            return true;
        }
    }
    return false;
}
