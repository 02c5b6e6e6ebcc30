/*
 * SLCAN transport (--transport slcan --iface unix:PATH | /dev/ttyX | PATH):
 * classic CAN frames as the ASCII lines of the LAWICEL/slcand protocol,
 * "tIIIL<2L hex digits>\r" for an 11-bit frame, over a byte stream: a serial
 * device (a USB-serial CAN adapter, a pty) or a Unix stream socket (QEMU's
 * -serial unix:PATH,server=on). Used for the Cortex-M4F processor in the loop
 * (docs/dsp.md). On open it sends "S8\r" (1 Mbit/s) and "O\r" (open); on
 * close "C\r". Received lines other than 't' frames (command replies: a bare
 * CR or BEL) are skipped; a malformed 't' line is counted in t->error_frames.
 */
#define _DEFAULT_SOURCE 1
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "can_transport_impl.h"
#include "hal_common/slcan_codec.h"

#define SLCAN_LINE_MAX 40u
#define SLCAN_QUEUE 64u

typedef struct {
    int fd;
    bool is_socket;
    char line[SLCAN_LINE_MAX];
    size_t len;
    bool overlong;
    abs_can_frame_t q[SLCAN_QUEUE];
    unsigned head;
    unsigned tail;
} slcan_t;

/* send(MSG_NOSIGNAL) on a socket: a peer that is gone is an error, not SIGPIPE. */
static bool write_all(int fd, bool is_socket, const char *buf, size_t n)
{
    while (n > 0u) {
        ssize_t w = is_socket ? send(fd, buf, n, MSG_NOSIGNAL) : write(fd, buf, n);
        if (w > 0) {
            buf += w;
            n -= (size_t)w;
            continue;
        }
        if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
            struct pollfd p;
            p.fd = fd;
            p.events = POLLOUT;
            p.revents = 0;
            if (poll(&p, 1u, 1000) <= 0) {
                return false;
            }
            continue;
        }
        return false;
    }
    return true;
}

static hal_can_status_t sl_send(abs_can_transport_t *t, const abs_can_frame_t *f)
{
    slcan_t *s = (slcan_t *)t->impl;
    char buf[ABS_SLCAN_LINE_MAX];
    uint16_t n = abs_slcan_format(f, buf);
    return write_all(s->fd, s->is_socket, buf, n) ? HAL_CAN_OK : HAL_CAN_ERR_HW;
}

static void parse_line(abs_can_transport_t *t, slcan_t *s)
{
    abs_can_frame_t f;
    const char *l = s->line;
    if (s->len == 0u || l[0] != 't') {
        return;  /* a command reply or an empty line */
    }
    if (s->overlong || !abs_slcan_parse(l, (uint16_t)s->len, &f)) {
        t->error_frames++;
        return;
    }
    if (!abs_can_transport_accepts(t, f.id)) {
        return;
    }
    if (((s->tail + 1u) % SLCAN_QUEUE) == s->head) {
        t->stats.rx_overruns++;
        return;
    }
    s->q[s->tail] = f;
    s->tail = (s->tail + 1u) % SLCAN_QUEUE;
}

static void pump(abs_can_transport_t *t, slcan_t *s)
{
    char buf[512];
    for (;;) {
        ssize_t r = read(s->fd, buf, sizeof buf);
        ssize_t i;
        if (r <= 0) {
            return;
        }
        for (i = 0; i < r; ++i) {
            char c = buf[i];
            if (c == '\r' || c == '\n' || c == '\a') {
                parse_line(t, s);
                s->len = 0u;
                s->overlong = false;
            } else if (s->len < SLCAN_LINE_MAX - 1u) {
                s->line[s->len++] = c;
            } else {
                s->overlong = true;
            }
        }
        if (s->tail != s->head && ((s->tail + 1u) % SLCAN_QUEUE) == s->head) {
            return;  /* queue full: leave the rest in the kernel */
        }
    }
}

static hal_can_status_t sl_receive(abs_can_transport_t *t, abs_can_frame_t *f)
{
    slcan_t *s = (slcan_t *)t->impl;
    if (s->head == s->tail) {
        pump(t, s);
    }
    if (s->head == s->tail) {
        return HAL_CAN_EMPTY;
    }
    *f = s->q[s->head];
    s->head = (s->head + 1u) % SLCAN_QUEUE;
    return HAL_CAN_OK;
}

static int sl_fd(abs_can_transport_t *t)
{
    return ((slcan_t *)t->impl)->fd;
}

static void sl_close(abs_can_transport_t *t)
{
    slcan_t *s = (slcan_t *)t->impl;
    if (s != NULL) {
        if (s->fd >= 0) {
            /* Close the channel, then give the peer time to read it: QEMU
             * drops what is still unread when the socket hangs up, so wait for
             * its end of the stream (the PIL image exits on "C"), at most 2 s
             * on a socket and 100 ms on a device. */
            const int64_t until = abs_monotonic_ns() + (s->is_socket ? 2000000000LL : 100000000LL);
            if (write_all(s->fd, s->is_socket, "C\r", 2u)) {
                for (;;) {
                    char buf[256];
                    struct pollfd p;
                    int64_t left = until - abs_monotonic_ns();
                    ssize_t r;
                    if (left <= 0) break;
                    p.fd = s->fd;
                    p.events = POLLIN;
                    p.revents = 0;
                    if (poll(&p, 1u, (int)(left / 1000000LL) + 1) <= 0) break;
                    r = read(s->fd, buf, sizeof buf);
                    if (r == 0 || (r < 0 && errno != EAGAIN && errno != EINTR)) break;
                }
            }
            close(s->fd);
        }
        free(s);
    }
}

/* Frames parsed into the queue but not yet taken. */
static bool sl_pending(abs_can_transport_t *t)
{
    const slcan_t *s = (const slcan_t *)t->impl;
    return s->head != s->tail;
}

static const abs_can_transport_ops_t slcan_ops = {
    "slcan", sl_send, sl_receive, sl_fd, sl_close, sl_pending
};

/* A Unix stream socket, retried for up to 10 s (QEMU creates it when it starts). */
static int open_unix(const char *path, char *err, size_t err_len)
{
    struct sockaddr_un a;
    int tries;
    if (strlen(path) >= sizeof a.sun_path) {
        snprintf(err, err_len, "SLCAN: socket path '%s' too long", path);
        return -1;
    }
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    memcpy(a.sun_path, path, strlen(path) + 1u);
    for (tries = 0; tries < 200; ++tries) {
        int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
        struct timespec ts = {0, 50000000L};
        if (fd < 0) {
            snprintf(err, err_len, "SLCAN: socket(AF_UNIX): %s", strerror(errno));
            return -1;
        }
        if (connect(fd, (struct sockaddr *)&a, sizeof a) == 0) {
            return fd;
        }
        if (errno != ENOENT && errno != ECONNREFUSED) {
            snprintf(err, err_len, "SLCAN: connect to %s: %s", path, strerror(errno));
            close(fd);
            return -1;
        }
        close(fd);
        nanosleep(&ts, NULL);
    }
    snprintf(err, err_len, "SLCAN: nothing listens on %s after 10 s (start QEMU with -serial unix:%s,server=on)",
             path, path);
    return -1;
}

bool abs_slcan_open(abs_can_transport_t *t, char *err, size_t err_len)
{
    const char *iface = t->cfg.iface;
    slcan_t *s;
    int fd;
    if (iface == NULL || iface[0] == '\0') {
        snprintf(err, err_len, "SLCAN: give the serial device or socket (--iface /dev/ttyACM0 or unix:PATH)");
        return false;
    }
    if (strncmp(iface, "unix:", 5u) == 0) {
        fd = open_unix(iface + 5, err, err_len);
        if (fd < 0) {
            return false;
        }
    } else {
        struct termios tio;
        fd = open(iface, O_RDWR | O_NOCTTY | O_CLOEXEC);
        if (fd < 0) {
            snprintf(err, err_len, "SLCAN: cannot open %s: %s", iface, strerror(errno));
            return false;
        }
        if (isatty(fd) && tcgetattr(fd, &tio) == 0) {
            cfmakeraw(&tio);
            (void)cfsetspeed(&tio, B115200);
            (void)tcsetattr(fd, TCSANOW, &tio);
        }
    }
    if (fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK) != 0) {
        snprintf(err, err_len, "SLCAN: fcntl(O_NONBLOCK) on %s: %s", iface, strerror(errno));
        close(fd);
        return false;
    }
    s = (slcan_t *)calloc(1u, sizeof *s);
    if (s == NULL) {
        close(fd);
        snprintf(err, err_len, "SLCAN: out of memory");
        return false;
    }
    s->fd = fd;
    s->is_socket = strncmp(iface, "unix:", 5u) == 0;
    t->impl = s;
    t->ops = &slcan_ops;
    if (!write_all(fd, s->is_socket, "S8\rO\r", 5u)) {
        snprintf(err, err_len, "SLCAN: cannot write to %s: %s", iface, strerror(errno));
        sl_close(t);
        t->ops = NULL;
        t->impl = NULL;
        return false;
    }
    return true;
}
