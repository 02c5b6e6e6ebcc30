/*
 * LCM transport: each classic CAN frame travels as one abs_lcm_can_frame_t on
 * one channel, which plays the bus. The handler decodes into a small queue,
 * dropping identifiers outside the node's receive filter (what a SocketCAN
 * filter or a DSP mailbox would do).
 *
 * For udpm URLs the transport speaks LCM's udpm wire format itself on one
 * non-blocking UDP socket joined to the group ("direct" mode): short messages
 * (magic "LC02", sequence number, channel, NUL, lcm-gen payload), which is what
 * liblcm sends, so lcm-logger, lcm-spy and liblcm peers see the same traffic.
 * liblcm 1.3's udpm provider receives on a thread of its own and hands each
 * packet to lcm_handle through a pipe: two thread wake-ups and two copies per
 * packet, and a second runnable thread per process. Direct mode receives in the
 * caller's thread with recv(MSG_DONTWAIT), so the period loop can poll or spin
 * on the socket itself. Other URLs (memq://, file://, ...) go through liblcm.
 */
#define _DEFAULT_SOURCE
#define _POSIX_C_SOURCE 200809L
#include "can_transport_impl.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "abs_lcm_can_frame_t.h"

#define RX_QUEUE 1024u

#define LCM2_MAGIC_SHORT 0x4c433032u   /* "LC02" */
#define LCM_SHORT_MAX    1400u

typedef struct {
    lcm_t *lcm;            /* liblcm mode; NULL in direct mode */
    lcm_subscription_t *sub;
    char channel[64];
    size_t channel_len;
    int fd;                /* direct mode: the udpm socket; -1 otherwise */
    struct sockaddr_in group;
    uint32_t seqno;
    abs_lcm_raw_handler_t other;   /* direct mode: messages on other channels */
    void *other_user;
    unsigned char rx[65536];
    abs_can_frame_t q[RX_QUEUE];
    unsigned head, tail;   /* head: next to read; tail: next to write */
} lcm_transport_t;

static void enqueue(abs_can_transport_t *t, const abs_lcm_can_frame_t *m)
{
    lcm_transport_t *l = (lcm_transport_t *)t->impl;
    abs_can_frame_t *f;
    unsigned next;
    int k;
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

static void on_frame(const lcm_recv_buf_t *rbuf, const char *channel, const abs_lcm_can_frame_t *m, void *user)
{
    (void)rbuf;
    (void)channel;
    enqueue((abs_can_transport_t *)user, m);
}

/* --- direct udpm --------------------------------------------------------- */

static void put_be32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

/* One LC02 message: header, channel, NUL, payload. */
static bool direct_publish(lcm_transport_t *l, const char *channel, const void *data, size_t len)
{
    unsigned char buf[LCM_SHORT_MAX + 128u];
    size_t cl = strlen(channel);
    size_t n = 8u + cl + 1u + len;
    if (cl > 63u || n > sizeof buf) {
        return false;
    }
    put_be32(buf, LCM2_MAGIC_SHORT);
    put_be32(buf + 4, l->seqno++);
    memcpy(buf + 8, channel, cl + 1u);
    memcpy(buf + 8 + cl + 1u, data, len);
    return sendto(l->fd, buf, n, 0, (const struct sockaddr *)&l->group, sizeof l->group) == (ssize_t)n;
}

/* --- the self-hearing probe, one loop for both paths ------------------ */
/* A node that cannot hear itself cannot hear its peers (no multicast route,
 * multicast off on lo): opening publishes a probe on a channel of this
 * process, ABS_SELFTEST_<pid>, every 50 ms until it comes back, for at most
 * 0.5 s. The direct socket and a liblcm instance differ only in how they
 * publish and take what arrived; each says in its own words what failed. */
typedef enum { PROBE_HEARD, PROBE_SEND_FAILED, PROBE_SILENT } probe_result_t;

typedef struct {
    bool (*publish)(void *ctx, const char *channel, const void *data, size_t len);
    bool (*take)(void *ctx, const char *channel); /* fd readable: true once the probe is back */
    int fd;
    void *ctx;
} probe_path_t;

static void probe_channel(char *buf, size_t len)
{
    snprintf(buf, len, "ABS_SELFTEST_%ld", (long)getpid());
}

static probe_result_t hear_self(const probe_path_t *p, const char *channel)
{
    const unsigned char payload[4] = {0x41u, 0x42u, 0x53u, 0x00u};
    const int64_t until = abs_monotonic_ns() + 500000000LL;
    while (abs_monotonic_ns() < until) {
        struct pollfd pf;
        if (!p->publish(p->ctx, channel, payload, sizeof payload)) {
            return PROBE_SEND_FAILED;
        }
        pf.fd = p->fd;
        pf.events = POLLIN;
        pf.revents = 0;
        if (poll(&pf, 1u, 50) > 0 && p->take(p->ctx, channel)) {
            return PROBE_HEARD;
        }
    }
    return PROBE_SILENT;
}

static bool direct_probe_publish(void *ctx, const char *channel, const void *data, size_t len)
{
    return direct_publish((lcm_transport_t *)ctx, channel, data, len);
}

static bool direct_probe_take(void *ctx, const char *channel)
{
    lcm_transport_t *l = (lcm_transport_t *)ctx;
    const size_t cl = strlen(channel);
    ssize_t n;
    while ((n = recv(l->fd, l->rx, sizeof l->rx, MSG_DONTWAIT)) >= 0) {
        if ((size_t)n >= 8u + cl + 1u && memcmp(l->rx + 8, channel, cl + 1u) == 0) {
            return true;
        }
    }
    return false;
}

/* Reads datagrams until a frame for this node is queued or the socket is
 * empty. Other channels go to the registered handler (if any). */
static void direct_pump(abs_can_transport_t *t)
{
    lcm_transport_t *l = (lcm_transport_t *)t->impl;
    while (l->head == l->tail) {
        ssize_t n = recv(l->fd, l->rx, sizeof l->rx, MSG_DONTWAIT);
        const unsigned char *p = l->rx;
        const unsigned char *nul;
        size_t off;
        if (n < 0) {
            return;   /* EAGAIN: empty (errors: nothing to read either) */
        }
        if (n < 10 || ((uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]) != LCM2_MAGIC_SHORT) {
            continue;  /* fragments (LC03) and foreign datagrams: not ours */
        }
        nul = memchr(p + 8, 0, (size_t)n - 8u);
        if (nul == NULL) {
            continue;
        }
        off = (size_t)(nul - p) + 1u;
        if ((size_t)(nul - (p + 8)) == l->channel_len && memcmp(p + 8, l->channel, l->channel_len) == 0) {
            abs_lcm_can_frame_t m;
            if (abs_lcm_can_frame_t_decode(p + off, 0, (int)((size_t)n - off), &m) >= 0) {
                enqueue(t, &m);
            }
        } else if (l->other != NULL) {
            l->other((const char *)(p + 8), p + off, (size_t)n - off, l->other_user);
        }
    }
}

/* Parses udpm://A.B.C.D:PORT?ttl=N (LCM's defaults for missing parts). */
static bool parse_udpm(const char *url, struct sockaddr_in *group, int *ttl)
{
    char host[64] = "239.255.76.67";
    const char *p = url + 7;
    const char *q = strchr(p, '?');
    const char *colon = strchr(p, ':');
    size_t hl;
    long port = 7667;
    memset(group, 0, sizeof *group);
    *ttl = 0;
    if (colon != NULL && (q == NULL || colon < q)) {
        hl = (size_t)(colon - p);
        port = strtol(colon + 1, NULL, 10);
    } else {
        hl = q != NULL ? (size_t)(q - p) : strlen(p);
    }
    if (hl > 0u) {
        if (hl >= sizeof host) {
            return false;
        }
        memcpy(host, p, hl);
        host[hl] = '\0';
    }
    if (port <= 0 || port > 65535 || inet_pton(AF_INET, host, &group->sin_addr) != 1) {
        return false;
    }
    group->sin_family = AF_INET;
    group->sin_port = htons((uint16_t)port);
    if (q != NULL) {
        const char *tt = strstr(q, "ttl=");
        if (tt != NULL) {
            *ttl = (int)strtol(tt + 4, NULL, 10);
        }
    }
    return true;
}

#define NO_ROUTE_HINT                                                                                    \
    ": no multicast route (udpm needs 224.0.0.0/4 routed; inside a private network namespace: "       \
    "ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo -- abs-hil does this)"

typedef struct {
    const char *channel;
    int got;
} direct_probe_t;

/* Opens the udpm socket and checks that it hears itself, like abs_lcm_open_checked. */
static bool direct_open(lcm_transport_t *l, const char *url, char *err, size_t err_len)
{
    int one = 1;
    int ttl;
    unsigned char loop = 1u;
    struct sockaddr_in any;
    struct ip_mreq mr;
    char probe_ch[64];
    probe_path_t path;
    probe_result_t heard;
    if (!parse_udpm(url, &l->group, &ttl)) {
        snprintf(err, err_len, "LCM: cannot parse udpm URL '%s' (udpm://A.B.C.D:PORT?ttl=N)", url);
        return false;
    }
    l->fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (l->fd < 0) {
        snprintf(err, err_len, "LCM: cannot open '%s': socket: %s", url, strerror(errno));
        return false;
    }
    memset(&any, 0, sizeof any);
    any.sin_family = AF_INET;
    any.sin_addr.s_addr = htonl(INADDR_ANY);
    any.sin_port = l->group.sin_port;
    memset(&mr, 0, sizeof mr);
    mr.imr_multiaddr = l->group.sin_addr;
    mr.imr_interface.s_addr = htonl(INADDR_ANY);
    {
        /* 2 MB like LCM recommends: a stalled reader must not lose frames */
        int rcvbuf = 2 * 1024 * 1024;
        (void)setsockopt(l->fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    }
    if (setsockopt(l->fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
        bind(l->fd, (const struct sockaddr *)&any, sizeof any) != 0) {
        snprintf(err, err_len, "LCM: cannot open '%s': bind port %u: %s", url, (unsigned)ntohs(any.sin_port),
                 strerror(errno));
        return false;
    }
    if (setsockopt(l->fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mr, sizeof mr) != 0) {
        snprintf(err, err_len, "LCM: cannot open '%s' (join group: %s)%s", url, strerror(errno), NO_ROUTE_HINT);
        return false;
    }
    {
        unsigned char t8 = (unsigned char)(ttl < 0 ? 0 : ttl > 255 ? 255 : ttl);
        (void)setsockopt(l->fd, IPPROTO_IP, IP_MULTICAST_TTL, &t8, sizeof t8);
        (void)setsockopt(l->fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
    }
    (void)fcntl(l->fd, F_SETFL, fcntl(l->fd, F_GETFL) | O_NONBLOCK);

    path.publish = direct_probe_publish;
    path.take = direct_probe_take;
    path.fd = l->fd;
    path.ctx = l;
    probe_channel(probe_ch, sizeof probe_ch);
    heard = hear_self(&path, probe_ch);
    if (heard == PROBE_HEARD) {
        return true;
    }
    if (heard == PROBE_SEND_FAILED) {
        snprintf(err, err_len, "LCM: cannot send on '%s' (%s): no multicast route to %s; run inside a private "
                 "network namespace with 'ip link set lo up; ip link set lo multicast on; ip route add "
                 "224.0.0.0/4 dev lo' (abs-hil does this)", url, strerror(errno), inet_ntoa(l->group.sin_addr));
        return false;
    }
    snprintf(err, err_len, "LCM: '%s' does not hear itself within 0.5 s: no multicast route or multicast off on lo "
             "(ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo)", url);
    return false;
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
    if (l->lcm == NULL) {
        unsigned char buf[64];
        int n = abs_lcm_can_frame_t_encode(buf, 0, (int)sizeof buf, &m);
        return n > 0 && direct_publish(l, l->channel, buf, (size_t)n) ? HAL_CAN_OK : HAL_CAN_ERR_HW;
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
    if (l->lcm == NULL) {
        direct_pump(t);
    }
    /* dispatch until a frame for us is queued or nothing is pending */
    while (l->lcm != NULL && l->head == l->tail && lt_readable(l)) {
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
    lcm_transport_t *l = (lcm_transport_t *)t->impl;
    return l->lcm != NULL ? lcm_get_fileno(l->lcm) : l->fd;
}

static void lt_close(abs_can_transport_t *t)
{
    lcm_transport_t *l = (lcm_transport_t *)t->impl;
    if (l != NULL) {
        if (l->sub != NULL) {
            abs_lcm_can_frame_t_unsubscribe(l->lcm, (abs_lcm_can_frame_t_subscription_t *)l->sub);
        }
        if (l->lcm != NULL) {
            lcm_destroy(l->lcm);
        }
        if (l->fd >= 0) {
            close(l->fd);
        }
        free(l);
    }
}

/* Frames decoded into the queue (by liblcm's handler or the direct pump) but not yet taken. */
static bool lt_pending(abs_can_transport_t *t)
{
    const lcm_transport_t *l = (const lcm_transport_t *)t->impl;
    return l->head != l->tail;
}

static const abs_can_transport_ops_t lcm_ops = {
    "lcm", lt_send, lt_receive, lt_fd, lt_close, lt_pending
};

/* --- self-checked LCM instance ---------------------------------------- */

typedef struct {
    lcm_t *lcm;
    int got;
} probe_t;

static void on_probe(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)rbuf;
    (void)channel;
    ((probe_t *)user)->got = 1;
}

static bool lcm_probe_publish(void *ctx, const char *channel, const void *data, size_t len)
{
    return lcm_publish(((probe_t *)ctx)->lcm, channel, data, (unsigned int)len) >= 0;
}

static bool lcm_probe_take(void *ctx, const char *channel)
{
    probe_t *p = (probe_t *)ctx;
    (void)channel;
    lcm_handle(p->lcm);
    return p->got != 0;
}

lcm_t *abs_lcm_open_checked(const char *url, char *err, size_t err_len)
{
    lcm_t *lcm;
    lcm_subscription_t *sub;
    probe_t probe = {0};
    char channel[64];
    probe_path_t path;
    probe_result_t heard;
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
    probe_channel(channel, sizeof channel);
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
    probe.lcm = lcm;
    path.publish = lcm_probe_publish;
    path.take = lcm_probe_take;
    path.fd = fd;
    path.ctx = &probe;
    heard = hear_self(&path, channel);
    if (heard == PROBE_SEND_FAILED) {
        snprintf(err, err_len, "LCM: cannot send on '%s' (%s)%s", url, strerror(errno),
                 udpm ? ": no multicast route to 239.255.76.67; run inside a private network namespace "
                        "with 'ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo' "
                        "(abs-hil does this)"
                      : "");
        lcm_unsubscribe(lcm, sub);
        lcm_destroy(lcm);
        return NULL;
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
    const char *url = (t->cfg.lcm_url != NULL && t->cfg.lcm_url[0] != '\0') ? t->cfg.lcm_url : ABS_LCM_DEFAULT_URL;
    if (l == NULL) {
        snprintf(err, err_len, "LCM: out of memory");
        return false;
    }
    l->fd = -1;
    snprintf(l->channel, sizeof l->channel, "%s", ch);
    l->channel_len = strlen(l->channel);
    if (strncmp(url, "udpm://", 7u) == 0 && getenv("ABS_LCM_VIA_LIBLCM") == NULL) {
        if (!direct_open(l, url, err, err_len)) {
            if (l->fd >= 0) {
                close(l->fd);
            }
            free(l);
            return false;
        }
        t->impl = l;
        t->ops = &lcm_ops;
        return true;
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

lcm_t *abs_can_transport_lcm(abs_can_transport_t *t)
{
    if (t == NULL || t->ops != &lcm_ops) {
        return NULL;
    }
    return ((lcm_transport_t *)t->impl)->lcm;
}

bool abs_can_transport_lcm_direct(abs_can_transport_t *t)
{
    return t != NULL && t->ops == &lcm_ops && ((lcm_transport_t *)t->impl)->lcm == NULL;
}

bool abs_can_transport_lcm_publish(abs_can_transport_t *t, const char *channel, const void *data, size_t len)
{
    if (!abs_can_transport_lcm_direct(t)) {
        return false;
    }
    return direct_publish((lcm_transport_t *)t->impl, channel, data, len);
}

void abs_can_transport_lcm_set_handler(abs_can_transport_t *t, abs_lcm_raw_handler_t fn, void *user)
{
    if (abs_can_transport_lcm_direct(t)) {
        ((lcm_transport_t *)t->impl)->other = fn;
        ((lcm_transport_t *)t->impl)->other_user = user;
    }
}
