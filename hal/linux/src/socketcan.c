/*
 * SocketCAN transport: CAN_RAW on a named interface. Kernel receive filters
 * for the node's identifiers, error frames enabled and counted, non-blocking.
 * These build machines have no CAN in their kernel, so open() fails here with
 * a message saying so; it is exercised inside a VM (docs/hil.md).
 */
#define _DEFAULT_SOURCE
#include "can_transport_impl.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

typedef struct {
    int fd;
} socketcan_t;

static hal_can_status_t sc_send(abs_can_transport_t *t, const abs_can_frame_t *f)
{
    socketcan_t *s = (socketcan_t *)t->impl;
    struct can_frame cf;
    uint16_t k;
    ssize_t n;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id & CAN_SFF_MASK;
    cf.can_dlc = (__u8)f->dlc;
    for (k = 0u; k < f->dlc; ++k) {
        cf.data[k] = (__u8)(f->data[k] & 0xFFu);
    }
    n = write(s->fd, &cf, sizeof cf);
    if (n == (ssize_t)sizeof cf) {
        return HAL_CAN_OK;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
        return HAL_CAN_BUSY;
    }
    if (n < 0 && errno == ENETDOWN) {
        return HAL_CAN_ERR_BUS_OFF;
    }
    return HAL_CAN_ERR_HW;
}

static void sc_error_frame(abs_can_transport_t *t, const struct can_frame *cf)
{
    t->error_frames++;
    if ((cf->can_id & CAN_ERR_BUSOFF) != 0u) {
        t->stats.bus_off_events++;
        t->stats.bus_off = true;
        if (t->pending_error_events < 0xFFFFu) {
            t->pending_error_events++;
        }
    }
    if ((cf->can_id & CAN_ERR_RESTARTED) != 0u) {
        t->stats.bus_off = false;
    }
    if ((cf->can_id & CAN_ERR_CRTL) != 0u) {
        if ((cf->data[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0u) {
            t->stats.error_passive_events++;
            t->stats.error_passive = true;
            if (t->pending_error_events < 0xFFFFu) {
                t->pending_error_events++;
            }
        }
        if ((cf->data[1] & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0u) {
            t->stats.rx_overruns++;
        }
    }
    if ((cf->can_id & CAN_ERR_CNT) != 0u) {
        t->stats.tx_error_counter = cf->data[6];
        t->stats.rx_error_counter = cf->data[7];
    }
}

static hal_can_status_t sc_receive(abs_can_transport_t *t, abs_can_frame_t *f)
{
    socketcan_t *s = (socketcan_t *)t->impl;
    for (;;) {
        struct can_frame cf;
        uint16_t k;
        ssize_t n = read(s->fd, &cf, sizeof cf);
        if (n < 0) {
            return HAL_CAN_EMPTY;  /* EAGAIN: nothing pending; other errors: treated alike */
        }
        if (n != (ssize_t)sizeof cf) {
            continue;
        }
        if ((cf.can_id & CAN_ERR_FLAG) != 0u) {
            sc_error_frame(t, &cf);
            continue;
        }
        if ((cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0u || cf.can_dlc > 8u) {
            continue;  /* the filters should not let these through */
        }
        f->id = cf.can_id & CAN_SFF_MASK;
        f->dlc = cf.can_dlc;
        for (k = 0u; k < 8u; ++k) {
            f->data[k] = (uint_least8_t)(k < cf.can_dlc ? cf.data[k] : 0u);
        }
        return HAL_CAN_OK;
    }
}

static int sc_fd(abs_can_transport_t *t)
{
    return ((socketcan_t *)t->impl)->fd;
}

static void sc_close(abs_can_transport_t *t)
{
    socketcan_t *s = (socketcan_t *)t->impl;
    if (s != NULL) {
        if (s->fd >= 0) {
            close(s->fd);
        }
        free(s);
    }
}

static const abs_can_transport_ops_t socketcan_ops = {
    "socketcan", sc_send, sc_receive, sc_fd, sc_close, NULL  /* the kernel queues: fd() tells */
};

bool abs_socketcan_open(abs_can_transport_t *t, char *err, size_t err_len)
{
    const char *iface = t->cfg.iface;
    struct can_filter filters[ABS_CAN_MAX_FILTERS];
    can_err_mask_t err_mask = CAN_ERR_MASK;
    struct sockaddr_can addr;
    unsigned int ifindex;
    socketcan_t *s;
    uint16_t k;
    int fd;

    if (iface == NULL || iface[0] == '\0' || strlen(iface) >= IFNAMSIZ) {
        snprintf(err, err_len, "SocketCAN: give the CAN interface name (--iface can0 or vcan0)");
        return false;
    }
    fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        int e = errno;
        if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT || e == EINVAL) {
            snprintf(err, err_len,
                     "SocketCAN unavailable: this kernel has no AF_CAN support (socket(PF_CAN, CAN_RAW): %s). "
                     "Load the modules (modprobe can_raw; for a virtual bus: modprobe vcan; "
                     "ip link add %s type vcan; ip link set %s up), run inside the VM (docs/hil.md), "
                     "or use --transport lcm",
                     strerror(e), iface, iface);
        } else {
            snprintf(err, err_len, "SocketCAN: socket(PF_CAN, CAN_RAW) failed: %s", strerror(e));
        }
        return false;
    }
    ifindex = if_nametoindex(iface);
    if (ifindex == 0u) {
        int e = errno;
        snprintf(err, err_len,
                 "SocketCAN: no interface '%s' (%s); create it (ip link add %s type vcan; ip link set %s up) "
                 "or bring up the real controller (ip link set can0 up type can bitrate 1000000)",
                 iface, strerror(e), iface, iface);
        close(fd);
        return false;
    }
    for (k = 0u; k < t->cfg.n_rx_ids; ++k) {
        filters[k].can_id = t->cfg.rx_ids[k] & CAN_SFF_MASK;
        filters[k].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                   (socklen_t)(sizeof filters[0] * t->cfg.n_rx_ids)) != 0 ||
        setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
        snprintf(err, err_len, "SocketCAN: setsockopt(CAN_RAW_FILTER) on %s: %s", iface, strerror(errno));
        close(fd);
        return false;
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        snprintf(err, err_len, "SocketCAN: bind to %s: %s (is it up? ip link set %s up)", iface,
                 strerror(errno), iface);
        close(fd);
        return false;
    }
    s = (socketcan_t *)calloc(1u, sizeof *s);
    if (s == NULL) {
        close(fd);
        snprintf(err, err_len, "SocketCAN: out of memory");
        return false;
    }
    s->fd = fd;
    t->impl = s;
    t->ops = &socketcan_ops;
    return true;
}

