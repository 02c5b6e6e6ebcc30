/*
 * abs-vm-tool: the small static helper the SocketCAN VM (hil/vm, docs/hil.md)
 * needs inside its initramfs, where there is only busybox.
 *
 *   abs-vm-tool vcan-add NAME           create a vcan interface over rtnetlink
 *                                       (what `ip link add dev NAME type vcan`
 *                                       does; busybox ip cannot) and set it up
 *   abs-vm-tool candump IFACE FILE      record every CAN frame on IFACE in
 *                                       candump log format until SIGTERM/SIGINT:
 *                                       "(sec.usec) IFACE 123#DEADBEEF"
 *                                       kernel receive timestamps, large socket
 *                                       buffer, drops counted (SO_RXQ_OVFL),
 *                                       queue drained every --batch-ms (20)
 *   abs-vm-tool pong IFACE              echo every frame with ID 0x7A0 back as 0x7A1
 *   abs-vm-tool ping IFACE N            send N frames 0x7A0 at 1 kHz on absolute
 *                                       deadlines, wait for each 0x7A1, print the
 *                                       round-trip statistics as one JSON line
 *
 * Options of candump/ping/pong: --rt PRIO (SCHED_FIFO + mlockall),
 * --ready FILE (created once the socket is bound).
 * Exit status: 0 ok, 1 failure (message on stderr), 2 usage.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>

#define PING_ID 0x7A0u
#define PONG_ID 0x7A1u

static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static void install_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGINT, &sa, NULL);
}

static int64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static void rt_setup(int prio)
{
    struct sched_param sp;
    if (prio <= 0) {
        return;
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        fprintf(stderr, "abs-vm-tool: warning: mlockall: %s\n", strerror(errno));
    }
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = prio;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
        fprintf(stderr, "abs-vm-tool: warning: SCHED_FIFO %d: %s\n", prio, strerror(errno));
    }
}

static void touch(const char *path)
{
    FILE *f;
    if (path == NULL) {
        return;
    }
    f = fopen(path, "w");
    if (f != NULL) {
        fclose(f);
    }
}

/* --- vcan-add ------------------------------------------------------------ */

static void nla_put(struct nlmsghdr *h, size_t cap, unsigned short type, const void *data, size_t len)
{
    struct rtattr *a = (struct rtattr *)((char *)h + NLMSG_ALIGN(h->nlmsg_len));
    size_t need = NLMSG_ALIGN(h->nlmsg_len) + RTA_SPACE(len);
    if (need > cap) {
        fprintf(stderr, "abs-vm-tool: netlink message too long\n");
        exit(1);
    }
    a->rta_type = type;
    a->rta_len = (unsigned short)RTA_LENGTH(len);
    if (len > 0u) {
        memcpy(RTA_DATA(a), data, len);
    }
    h->nlmsg_len = (unsigned int)need;
}

static int vcan_add(const char *name)
{
    union {
        struct nlmsghdr h;
        char buf[512];
    } req;
    char reply[1024];
    struct ifinfomsg *ifi;
    struct rtattr *linkinfo;
    struct sockaddr_nl sa;
    struct ifreq ifr;
    ssize_t n;
    int fd, sfd;

    if (strlen(name) >= IFNAMSIZ) {
        fprintf(stderr, "abs-vm-tool: interface name too long: %s\n", name);
        return 1;
    }
    memset(&req, 0, sizeof req);
    req.h.nlmsg_len = NLMSG_LENGTH(sizeof(struct ifinfomsg));
    req.h.nlmsg_type = RTM_NEWLINK;
    req.h.nlmsg_flags = NLM_F_REQUEST | NLM_F_CREATE | NLM_F_EXCL | NLM_F_ACK;
    req.h.nlmsg_seq = 1;
    ifi = (struct ifinfomsg *)NLMSG_DATA(&req.h);
    ifi->ifi_family = AF_UNSPEC;
    nla_put(&req.h, sizeof req, IFLA_IFNAME, name, strlen(name) + 1u);
    linkinfo = (struct rtattr *)((char *)&req.h + NLMSG_ALIGN(req.h.nlmsg_len));
    nla_put(&req.h, sizeof req, IFLA_LINKINFO, NULL, 0u);
    nla_put(&req.h, sizeof req, IFLA_INFO_KIND, "vcan", 4u);
    linkinfo->rta_len = (unsigned short)((char *)&req.h + req.h.nlmsg_len - (char *)linkinfo);

    fd = socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
    if (fd < 0) {
        fprintf(stderr, "abs-vm-tool: netlink socket: %s\n", strerror(errno));
        return 1;
    }
    memset(&sa, 0, sizeof sa);
    sa.nl_family = AF_NETLINK;
    if (sendto(fd, &req, req.h.nlmsg_len, 0, (struct sockaddr *)&sa, sizeof sa) < 0) {
        fprintf(stderr, "abs-vm-tool: netlink send: %s\n", strerror(errno));
        close(fd);
        return 1;
    }
    n = recv(fd, reply, sizeof reply, 0);
    close(fd);
    if (n < (ssize_t)NLMSG_LENGTH(sizeof(struct nlmsgerr))) {
        fprintf(stderr, "abs-vm-tool: no netlink answer\n");
        return 1;
    }
    {
        struct nlmsghdr *rh = (struct nlmsghdr *)reply;
        if (rh->nlmsg_type == NLMSG_ERROR) {
            struct nlmsgerr *e = (struct nlmsgerr *)NLMSG_DATA(rh);
            if (e->error != 0) {
                fprintf(stderr, "abs-vm-tool: RTM_NEWLINK %s type vcan: %s%s\n", name, strerror(-e->error),
                        -e->error == EOPNOTSUPP ? " (vcan module not loaded?)" : "");
                return 1;
            }
        }
    }
    sfd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (sfd < 0) {
        sfd = socket(AF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    }
    if (sfd < 0) {
        fprintf(stderr, "abs-vm-tool: socket for SIOCSIFFLAGS: %s\n", strerror(errno));
        return 1;
    }
    memset(&ifr, 0, sizeof ifr);
    strncpy(ifr.ifr_name, name, IFNAMSIZ - 1);
    if (ioctl(sfd, SIOCGIFFLAGS, &ifr) != 0) {
        fprintf(stderr, "abs-vm-tool: SIOCGIFFLAGS %s: %s\n", name, strerror(errno));
        close(sfd);
        return 1;
    }
    ifr.ifr_flags = (short)(ifr.ifr_flags | IFF_UP);
    if (ioctl(sfd, SIOCSIFFLAGS, &ifr) != 0) {
        fprintf(stderr, "abs-vm-tool: SIOCSIFFLAGS %s up: %s\n", name, strerror(errno));
        close(sfd);
        return 1;
    }
    close(sfd);
    printf("abs-vm-tool: %s (vcan) is up\n", name);
    return 0;
}

/* --- CAN_RAW helpers ------------------------------------------------------ */

static int can_open(const char *iface, const struct can_filter *filters, int n_filters, int rcvbuf)
{
    struct sockaddr_can addr;
    unsigned int idx;
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        fprintf(stderr, "abs-vm-tool: socket(PF_CAN, CAN_RAW): %s\n", strerror(errno));
        return -1;
    }
    idx = if_nametoindex(iface);
    if (idx == 0u) {
        fprintf(stderr, "abs-vm-tool: no interface %s: %s\n", iface, strerror(errno));
        close(fd);
        return -1;
    }
    if (n_filters >= 0 &&
        setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, (socklen_t)(sizeof *filters * (size_t)n_filters)) != 0) {
        fprintf(stderr, "abs-vm-tool: CAN_RAW_FILTER: %s\n", strerror(errno));
        close(fd);
        return -1;
    }
    if (rcvbuf > 0 && setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) != 0 &&
        setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf) != 0) {
        fprintf(stderr, "abs-vm-tool: warning: SO_RCVBUF: %s\n", strerror(errno));
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        fprintf(stderr, "abs-vm-tool: bind %s: %s\n", iface, strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

/* --- candump ---------------------------------------------------------------- */

/* A received frame and its kernel receive time, kept in memory during the run. */
typedef struct {
    struct can_frame cf;
    struct timeval tv;
} logged_frame_t;

typedef struct {
    logged_frame_t *v;
    size_t n, cap;
    uint32_t dropped;  /* SO_RXQ_OVFL: frames the socket queue dropped */
} frame_log_t;

#define LOG_BATCH 256

/* Takes every frame queued on fd (recvmmsg, never blocks); -1 on error. */
static int log_drain(int fd, frame_log_t *lg)
{
    static char ctrl[LOG_BATCH][CMSG_SPACE(sizeof(struct timeval)) + CMSG_SPACE(sizeof(uint32_t))];
    static struct can_frame cfs[LOG_BATCH];
    static struct iovec iov[LOG_BATCH];
    static struct mmsghdr mm[LOG_BATCH];
    for (;;) {
        int n, i;
        if (lg->cap - lg->n < LOG_BATCH) {
            size_t cap = lg->cap ? lg->cap * 2u : (size_t)1 << 16;
            logged_frame_t *v = realloc(lg->v, cap * sizeof *v);
            if (v == NULL) {
                fprintf(stderr, "abs-vm-tool: out of memory for the bus log\n");
                return -1;
            }
            lg->v = v;
            lg->cap = cap;
        }
        for (i = 0; i < LOG_BATCH; ++i) {
            iov[i].iov_base = &cfs[i];
            iov[i].iov_len = sizeof cfs[i];
            memset(&mm[i], 0, sizeof mm[i]);
            mm[i].msg_hdr.msg_iov = &iov[i];
            mm[i].msg_hdr.msg_iovlen = 1;
            mm[i].msg_hdr.msg_control = ctrl[i];
            mm[i].msg_hdr.msg_controllen = sizeof ctrl[i];
        }
        n = recvmmsg(fd, mm, LOG_BATCH, MSG_DONTWAIT, NULL);
        if (n < 0) {
            if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) {
                return 0;
            }
            fprintf(stderr, "abs-vm-tool: recvmmsg: %s\n", strerror(errno));
            return -1;
        }
        for (i = 0; i < n; ++i) {
            logged_frame_t *e = &lg->v[lg->n];
            struct cmsghdr *c;
            if (mm[i].msg_len != sizeof(struct can_frame)) {
                continue;
            }
            e->cf = cfs[i];
            memset(&e->tv, 0, sizeof e->tv);
            for (c = CMSG_FIRSTHDR(&mm[i].msg_hdr); c != NULL; c = CMSG_NXTHDR(&mm[i].msg_hdr, c)) {
                if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
                    memcpy(&e->tv, CMSG_DATA(c), sizeof e->tv);
                } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
                    memcpy(&lg->dropped, CMSG_DATA(c), sizeof lg->dropped);
                }
            }
            lg->n++;
        }
        if (n < LOG_BATCH) {
            return 0;
        }
    }
}

/* One candump log line: "(sec.usec) IFACE ID#DATA". */
static void log_line(FILE *out, const char *iface, const logged_frame_t *e)
{
    int k;
    fprintf(out, "(%010lld.%06ld) %s ", (long long)e->tv.tv_sec, (long)e->tv.tv_usec, iface);
    if ((e->cf.can_id & (CAN_EFF_FLAG | CAN_ERR_FLAG)) != 0u) {
        fprintf(out, "%08X#", (unsigned)(e->cf.can_id & (CAN_EFF_MASK | CAN_ERR_FLAG)));
    } else {
        fprintf(out, "%03X#", (unsigned)(e->cf.can_id & CAN_SFF_MASK));
    }
    if ((e->cf.can_id & CAN_RTR_FLAG) != 0u) {
        fputc('R', out);
    } else {
        for (k = 0; k < e->cf.can_dlc && k < 8; ++k) {
            fprintf(out, "%02X", e->cf.data[k]);
        }
    }
    fputc('\n', out);
}

static int candump(const char *iface, const char *path, const char *ready, int prio, long batch_ms)
{
    static char iobuf[1 << 20];
    const int one = 1;
    frame_log_t lg = {NULL, 0u, 0u, 0u};
    FILE *out;
    size_t i;
    int fd, r = 0;

    install_signals();
    rt_setup(prio);
    fd = can_open(iface, NULL, -1, 32 << 20);
    if (fd < 0) {
        return 1;
    }
    if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof one) != 0 ||
        setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
        fprintf(stderr, "abs-vm-tool: SO_TIMESTAMP/SO_RXQ_OVFL: %s\n", strerror(errno));
        close(fd);
        return 1;
    }
    out = fopen(path, "w");
    if (out == NULL) {
        fprintf(stderr, "abs-vm-tool: cannot write %s: %s\n", path, strerror(errno));
        close(fd);
        return 1;
    }
    setvbuf(out, iobuf, _IOFBF, sizeof iobuf);
    touch(ready);
    /* During the run: wake every batch_ms and move the queue into memory with
     * recvmmsg, instead of a wake-up, a read and a formatted line per frame: on
     * a one-vCPU TCG guest every context switch and syscall costs the processes
     * under test real time. The kernel stamps each frame on arrival, so the
     * log's times are the bus's. The lines are written after the stop. */
    while (!g_stop && r == 0) {
        r = log_drain(fd, &lg);
        if (batch_ms > 0) {
            struct timespec ts = {0, batch_ms * 1000000L};
            nanosleep(&ts, NULL);
        } else {
            struct pollfd p = {fd, POLLIN, 0};
            (void)poll(&p, 1, 200);
        }
    }
    if (r == 0) {
        r = log_drain(fd, &lg);  /* frames still queued when the stop came */
    }
    close(fd);
    for (i = 0; i < lg.n; ++i) {
        log_line(out, iface, &lg.v[i]);
    }
    free(lg.v);
    if (fclose(out) != 0) {
        fprintf(stderr, "abs-vm-tool: writing %s: %s\n", path, strerror(errno));
        return 1;
    }
    fprintf(stderr, "abs-vm-tool: candump %s: %zu frames, %u dropped by the socket\n", iface, lg.n,
            (unsigned)lg.dropped);
    return (r == 0 && lg.dropped == 0u) ? 0 : 1;
}

/* --- ping / pong -------------------------------------------------------------- */

static int pong(const char *iface, const char *ready, int prio)
{
    struct can_filter f = {PING_ID, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
    uint64_t n_echo = 0;
    int fd;
    install_signals();
    rt_setup(prio);
    fd = can_open(iface, &f, 1, 0);
    if (fd < 0) {
        return 1;
    }
    touch(ready);
    while (!g_stop) {
        struct can_frame cf;
        ssize_t n = read(fd, &cf, sizeof cf);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n != (ssize_t)sizeof cf) {
            fprintf(stderr, "abs-vm-tool: pong read: %s\n", n < 0 ? strerror(errno) : "short frame");
            close(fd);
            return 1;
        }
        cf.can_id = PONG_ID;
        if (write(fd, &cf, sizeof cf) != (ssize_t)sizeof cf) {
            fprintf(stderr, "abs-vm-tool: pong write: %s\n", strerror(errno));
            close(fd);
            return 1;
        }
        ++n_echo;
    }
    close(fd);
    fprintf(stderr, "abs-vm-tool: pong: %llu frames echoed\n", (unsigned long long)n_echo);
    return 0;
}

static int cmp_i64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

static int ping(const char *iface, long count, int prio)
{
    struct can_filter f = {PONG_ID, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
    const int64_t T = 1000000LL;
    int64_t *rtt, t0;
    long k, got = 0, lost = 0, late_wakeups = 0;
    int fd;

    if (count < 1 || count > 10000000L) {
        fprintf(stderr, "abs-vm-tool: ping count out of range\n");
        return 2;
    }
    install_signals();
    rt_setup(prio);
    fd = can_open(iface, &f, 1, 0);
    if (fd < 0) {
        return 1;
    }
    rtt = calloc((size_t)count, sizeof *rtt);
    if (rtt == NULL) {
        close(fd);
        return 1;
    }
    t0 = now_ns() + 10000000LL;
    for (k = 0; k < count && !g_stop; ++k) {
        const int64_t due = t0 + k * T;
        struct timespec ts = {(time_t)(due / 1000000000LL), (long)(due % 1000000000LL)};
        struct can_frame cf;
        int64_t sent;
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !g_stop) {
        }
        sent = now_ns();
        if (sent - due > T / 2) {
            ++late_wakeups;
        }
        memset(&cf, 0, sizeof cf);
        cf.can_id = PING_ID;
        cf.can_dlc = 8;
        memcpy(cf.data, &k, sizeof k < 8 ? sizeof k : 8);
        if (write(fd, &cf, sizeof cf) != (ssize_t)sizeof cf) {
            fprintf(stderr, "abs-vm-tool: ping write: %s\n", strerror(errno));
            break;
        }
        for (;;) {
            struct pollfd p = {fd, POLLIN, 0};
            int64_t left = (due + 20 * T - now_ns()) / 1000000LL;
            long seq = -1;
            if (left < 0 || poll(&p, 1, (int)left) <= 0) {
                ++lost;
                break;
            }
            if (read(fd, &cf, sizeof cf) != (ssize_t)sizeof cf) {
                continue;
            }
            memcpy(&seq, cf.data, sizeof seq < 8 ? sizeof seq : 8);
            if (seq == k) {
                rtt[got++] = now_ns() - sent;
                break;
            }
        }
    }
    close(fd);
    if (got == 0) {
        fprintf(stderr, "abs-vm-tool: ping: no frame came back over %s\n", iface);
        printf("{\"sent\": %ld, \"received\": 0, \"lost\": %ld}\n", k, lost);
        free(rtt);
        return 1;
    }
    qsort(rtt, (size_t)got, sizeof *rtt, cmp_i64);
    printf("{\"sent\": %ld, \"received\": %ld, \"lost\": %ld, \"rtt_p50_us\": %.1f, \"rtt_p99_us\": %.1f, "
           "\"rtt_max_us\": %.1f, \"late_wakeups\": %ld}\n",
           k, got, lost, (double)rtt[got / 2] / 1000.0, (double)rtt[(got * 99) / 100] / 1000.0,
           (double)rtt[got - 1] / 1000.0, late_wakeups);
    free(rtt);
    return lost == 0 ? 0 : 1;
}

/* --- main ---------------------------------------------------------------------- */

static int usage(void)
{
    fprintf(stderr,
            "usage: abs-vm-tool vcan-add NAME\n"
            "       abs-vm-tool candump IFACE FILE [--rt PRIO] [--ready FILE] [--batch-ms N (20; 0: per frame)]\n"
            "       abs-vm-tool pong IFACE [--rt PRIO] [--ready FILE]\n"
            "       abs-vm-tool ping IFACE COUNT [--rt PRIO]\n");
    return 2;
}

int main(int argc, char **argv)
{
    const char *pos[3] = {NULL, NULL, NULL};
    const char *ready = NULL;
    long batch_ms = 20;
    int npos = 0, prio = 0, i;
    if (argc < 2) {
        return usage();
    }
    for (i = 2; i < argc; ++i) {
        if (strcmp(argv[i], "--rt") == 0 && i + 1 < argc) {
            prio = atoi(argv[++i]);
        } else if (strcmp(argv[i], "--batch-ms") == 0 && i + 1 < argc) {
            batch_ms = atol(argv[++i]);
            if (batch_ms < 0 || batch_ms > 999) {
                return usage();
            }
        } else if (strcmp(argv[i], "--ready") == 0 && i + 1 < argc) {
            ready = argv[++i];
        } else if (argv[i][0] == '-' || npos >= 3) {
            return usage();
        } else {
            pos[npos++] = argv[i];
        }
    }
    if (strcmp(argv[1], "vcan-add") == 0 && npos == 1) {
        return vcan_add(pos[0]);
    }
    if (strcmp(argv[1], "candump") == 0 && npos == 2) {
        return candump(pos[0], pos[1], ready, prio, batch_ms);
    }
    if (strcmp(argv[1], "pong") == 0 && npos == 1) {
        return pong(pos[0], ready, prio);
    }
    if (strcmp(argv[1], "ping") == 0 && npos == 2) {
        return ping(pos[0], atol(pos[1]), prio);
    }
    return usage();
}
