/* Run-time CAN transport dispatch (hal_linux/can_transport.h): open by kind,
 * then every call through the transport's ops table. Knows no implementation
 * beyond its open function; the helpers the implementations share are in
 * transport_base.c. */
#define _GNU_SOURCE
#include "hal_linux/can_transport.h"

#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "can_transport_impl.h"

bool abs_can_transport_open(abs_can_transport_t *t, const abs_can_transport_config_t *cfg,
                            char *err, size_t err_len)
{
    memset(t, 0, sizeof *t);
    t->cfg = *cfg;
    if (t->cfg.n_rx_ids > ABS_CAN_MAX_FILTERS) {
        snprintf(err, err_len, "CAN transport: %u receive filters, at most %u",
                 (unsigned)t->cfg.n_rx_ids, (unsigned)ABS_CAN_MAX_FILTERS);
        return false;
    }
    switch (cfg->kind) {
    case ABS_CAN_TRANSPORT_SOCKETCAN:
        return abs_socketcan_open(t, err, err_len);
    case ABS_CAN_TRANSPORT_LCM:
        return abs_lcm_transport_open(t, err, err_len);
    case ABS_CAN_TRANSPORT_SLCAN:
        return abs_slcan_open(t, err, err_len);
    default:
        snprintf(err, err_len, "CAN transport: unknown kind %d", (int)cfg->kind);
        return false;
    }
}

void abs_can_transport_close(abs_can_transport_t *t)
{
    if (t->ops != NULL && t->ops->close != NULL) {
        t->ops->close(t);
    }
    t->ops = NULL;
    t->impl = NULL;
}

hal_can_status_t abs_can_transport_send(abs_can_transport_t *t, const abs_can_frame_t *f)
{
    hal_can_status_t st;
    if (t == NULL || t->ops == NULL || f == NULL || f->dlc > 8u || f->id > 0x7FFu) {
        return HAL_CAN_ERR_PARAM;
    }
    st = t->ops->send(t, f);
    if (st == HAL_CAN_OK) {
        t->stats.frames_tx++;
    } else if (st == HAL_CAN_BUSY || st == HAL_CAN_ERR_BUS_OFF) {
        t->stats.tx_dropped++;
    }
    return st;
}

hal_can_status_t abs_can_transport_receive(abs_can_transport_t *t, abs_can_frame_t *f)
{
    hal_can_status_t st;
    if (t == NULL || t->ops == NULL || f == NULL) {
        return HAL_CAN_ERR_PARAM;
    }
    st = t->ops->receive(t, f);
    if (st == HAL_CAN_OK) {
        t->stats.frames_rx++;
    }
    return st;
}

int abs_can_transport_fd(abs_can_transport_t *t)
{
    return (t != NULL && t->ops != NULL) ? t->ops->fd(t) : -1;
}

bool abs_can_transport_wait(abs_can_transport_t *t, int64_t deadline_ns)
{
    struct pollfd p;
    int64_t left_ns = deadline_ns - abs_monotonic_ns();
    int rc;
    if (t != NULL && t->ops != NULL && t->ops->pending != NULL && t->ops->pending(t)) {
        return true;
    }
    p.fd = abs_can_transport_fd(t);
    p.events = POLLIN;
    p.revents = 0;
    if (left_ns < 0) {
        left_ns = 0;
    }
    {
        /* ppoll for sub-millisecond timeouts */
        struct timespec ts;
        ts.tv_sec = (time_t)(left_ns / 1000000000LL);
        ts.tv_nsec = (long)(left_ns % 1000000000LL);
        rc = ppoll(&p, 1u, &ts, NULL);
    }
    return rc > 0 && (p.revents & POLLIN) != 0;
}
