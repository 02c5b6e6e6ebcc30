/*
 * LCM transport: each classic CAN frame travels as one abs_lcm_can_frame_t on
 * one channel, which plays the bus. The handler decodes into a small queue,
 * dropping identifiers outside the node's receive filter (what a SocketCAN
 * filter or a DSP mailbox would do).
 */
#define _POSIX_C_SOURCE 200809L
#include "can_transport_impl.h"

#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "abs_lcm_can_frame_t.h"

#define RX_QUEUE 1024u

typedef struct {
    lcm_t *lcm;
    lcm_subscription_t *sub;
    char channel[64];
    abs_can_frame_t q[RX_QUEUE];
    unsigned head, tail;   /* head: next to read; tail: next to write */
} lcm_transport_t;

static void on_frame(const lcm_recv_buf_t *rbuf, const char *channel, const abs_lcm_can_frame_t *m, void *user)
{
    abs_can_transport_t *t = (abs_can_transport_t *)user;
    lcm_transport_t *l = (lcm_transport_t *)t->impl;
    abs_can_frame_t *f;
    unsigned next;
    int k;
    (void)rbuf;
    (void)channel;
    if (m->id < 0 || m->id > 0x7FF || m->dlc < 0 || m->dlc > 8) {
        return;
    }
    if (!abs_can_transport_accepts(t, (uint32_t)m->id)) {
        return;
    }
    next = (l->tail + 1u) % RX_QUEUE;
    if (next == l->head) {
        t->stats.rx_overruns++;
        return;
    }
    f = &l->q[l->tail];
    f->id = (uint32_t)m->id;
    f->dlc = (uint16_t)m->dlc;
    for (k = 0; k < 8; ++k) {
        f->data[k] = (uint_least8_t)(k < m->dlc ? m->data[k] : 0u);
    }
    l->tail = next;
}

static hal_can_status_t lt_send(abs_can_transport_t *t, const abs_can_frame_t *f)
{
    lcm_transport_t *l = (lcm_transport_t *)t->impl;
    abs_lcm_can_frame_t m;
    uint16_t k;
    memset(&m, 0, sizeof m);
    m.utime = abs_monotonic_ns() / 1000;
    m.id = (int32_t)f->id;
    m.dlc = (int8_t)f->dlc;
    for (k = 0u; k < f->dlc; ++k) {
        m.data[k] = (uint8_t)(f->data[k] & 0xFFu);
    }
    return abs_lcm_can_frame_t_publish(l->lcm, l->channel, &m) == 0 ? HAL_CAN_OK : HAL_CAN_ERR_HW;
}

static bool lt_readable(lcm_transport_t *l)
{
    struct pollfd p;
    p.fd = lcm_get_fileno(l->lcm);
    p.events = POLLIN;
    p.revents = 0;
    return poll(&p, 1u, 0) > 0 && (p.revents & POLLIN) != 0;
}

static hal_can_status_t lt_receive(abs_can_transport_t *t, abs_can_frame_t *f)
{
    lcm_transport_t *l = (lcm_transport_t *)t->impl;
    /* dispatch until a frame for us is queued or nothing is pending */
    while (l->head == l->tail && lt_readable(l)) {
        if (lcm_handle(l->lcm) != 0) {
            break;
        }
    }
    if (l->head == l->tail) {
        return HAL_CAN_EMPTY;
    }
    *f = l->q[l->head];
    l->head = (l->head + 1u) % RX_QUEUE;
    return HAL_CAN_OK;
}

static int lt_fd(abs_can_transport_t *t)
{
    return lcm_get_fileno(((lcm_transport_t *)t->impl)->lcm);
}

static void lt_close(abs_can_transport_t *t)
{
    lcm_transport_t *l = (lcm_transport_t *)t->impl;
    if (l != NULL) {
        if (l->sub != NULL) {
            abs_lcm_can_frame_t_unsubscribe(l->lcm, (abs_lcm_can_frame_t_subscription_t *)l->sub);
        }
        lcm_destroy(l->lcm);
        free(l);
    }
}

static const abs_can_transport_ops_t lcm_ops = {
    "lcm", lt_send, lt_receive, lt_fd, lt_close
};

/* --- self-checked LCM instance ---------------------------------------- */

typedef struct {
    int got;
} probe_t;

static void on_probe(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)rbuf;
    (void)channel;
    ((probe_t *)user)->got = 1;
}

lcm_t *abs_lcm_open_checked(const char *url, char *err, size_t err_len)
{
    lcm_t *lcm;
    lcm_subscription_t *sub;
    probe_t probe = {0};
    char channel[64];
    int64_t until;
    const unsigned char payload[4] = {0x41u, 0x42u, 0x53u, 0x00u};
    int fd;
    bool udpm;

    if (url == NULL || url[0] == '\0') {
        url = ABS_LCM_DEFAULT_URL;
    }
    udpm = strncmp(url, "udpm://", 7u) == 0;
    lcm = lcm_create(url);
    if (lcm == NULL) {
        snprintf(err, err_len, "LCM: cannot open '%s'%s", url,
                 udpm ? ": no multicast route (udpm needs 224.0.0.0/4 routed; inside a private network namespace: "
                        "ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo -- "
                        "abs-hil does this)"
                      : "");
        return NULL;
    }
    snprintf(channel, sizeof channel, "ABS_SELFTEST_%ld", (long)getpid());
    sub = lcm_subscribe(lcm, channel, on_probe, &probe);
    fd = lcm_get_fileno(lcm);
    if (sub == NULL || fd < 0) {
        snprintf(err, err_len, "LCM: '%s' cannot receive%s", url,
                 udpm ? ": no multicast route (run inside a private network namespace with "
                        "'ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo')"
                      : "");
        lcm_destroy(lcm);
        return NULL;
    }
    until = abs_monotonic_ns() + 500000000LL;
    while (!probe.got && abs_monotonic_ns() < until) {
        struct pollfd p;
        if (lcm_publish(lcm, channel, payload, sizeof payload) < 0) {
            snprintf(err, err_len, "LCM: cannot send on '%s' (%s)%s", url, strerror(errno),
                     udpm ? ": no multicast route to 239.255.76.67; run inside a private network namespace "
                            "with 'ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo' "
                            "(abs-hil does this)"
                          : "");
            lcm_unsubscribe(lcm, sub);
            lcm_destroy(lcm);
            return NULL;
        }
        p.fd = fd;
        p.events = POLLIN;
        p.revents = 0;
        if (poll(&p, 1u, 50) > 0) {
            lcm_handle(lcm);
        }
    }
    lcm_unsubscribe(lcm, sub);
    if (!probe.got) {
        snprintf(err, err_len, "LCM: '%s' does not hear itself within 0.5 s%s", url,
                 udpm ? ": no multicast route or multicast off on lo (ip link set lo multicast on; "
                        "ip route add 224.0.0.0/4 dev lo)"
                      : "");
        lcm_destroy(lcm);
        return NULL;
    }
    return lcm;
}

bool abs_lcm_transport_open(abs_can_transport_t *t, char *err, size_t err_len)
{
    lcm_transport_t *l = (lcm_transport_t *)calloc(1u, sizeof *l);
    const char *ch = (t->cfg.lcm_channel != NULL && t->cfg.lcm_channel[0] != '\0') ? t->cfg.lcm_channel
                                                                                   : ABS_LCM_DEFAULT_CHANNEL;
    if (l == NULL) {
        snprintf(err, err_len, "LCM: out of memory");
        return false;
    }
    l->lcm = abs_lcm_open_checked(t->cfg.lcm_url, err, err_len);
    if (l->lcm == NULL) {
        free(l);
        return false;
    }
    snprintf(l->channel, sizeof l->channel, "%s", ch);
    t->impl = l;
    t->ops = &lcm_ops;
    l->sub = (lcm_subscription_t *)abs_lcm_can_frame_t_subscribe(l->lcm, l->channel, on_frame, t);
    if (l->sub == NULL) {
        snprintf(err, err_len, "LCM: cannot subscribe to channel %s", l->channel);
        lt_close(t);
        t->ops = NULL;
        t->impl = NULL;
        return false;
    }
    abs_lcm_can_frame_t_subscription_set_queue_capacity(
        (abs_lcm_can_frame_t_subscription_t *)l->sub, 1000);
    return true;
}

lcm_t *abs_lcm_transport_handle(abs_can_transport_t *t)
{
    return ((lcm_transport_t *)t->impl)->lcm;
}

bool abs_can_transport_pending(abs_can_transport_t *t)
{
    lcm_transport_t *l;
    if (t == NULL || t->ops != &lcm_ops) {
        return false;
    }
    l = (lcm_transport_t *)t->impl;
    return l->head != l->tail;
}
