/*
 * The Linux shim of hal/include/hal (hal_linux/hal_linux.h): time on
 * CLOCK_MONOTONIC with absolute deadlines, CAN through the run-time transport,
 * a software watchdog, and fault outputs as log lines plus a status field.
 * Process-wide state lives here because the HAL is a process-wide device, the
 * same way the DSP's registers are; the firmware core itself holds none.
 */
#define _GNU_SOURCE
#include "hal_linux/hal_linux.h"

#include <errno.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

/* --- real-time hygiene ------------------------------------------------ */

bool hal_linux_rt_setup(int priority, char *warn, size_t warn_len)
{
    bool ok = true;
    char what[192] = "";
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        snprintf(what, sizeof what, "mlockall: %s", strerror(errno));
        ok = false;
    }
    if (priority > 0) {
        struct sched_param sp;
        memset(&sp, 0, sizeof sp);
        sp.sched_priority = priority;
        if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
            size_t n = strlen(what);
            snprintf(what + n, sizeof what - n, "%sSCHED_FIFO %d: %s", n ? ", " : "", priority, strerror(errno));
            ok = false;
        }
    }
    if (!ok) {
        snprintf(warn, warn_len,
                 "warning: running without real-time guarantees (%s); run as root or grant CAP_SYS_NICE "
                 "and CAP_IPC_LOCK for mlockall + SCHED_FIFO", what);
    } else if (warn_len > 0u) {
        warn[0] = '\0';
    }
    return ok;
}

bool hal_linux_pin_cpu(int cpu, char *warn, size_t warn_len)
{
    cpu_set_t set;
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    if (cpu < 0) {
        return true;
    }
    if (n > 0 && cpu >= n) {
        cpu = cpu % (int)n;
    }
    CPU_ZERO(&set);
    CPU_SET((size_t)cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
        snprintf(warn, warn_len, "warning: cannot pin to CPU %d: %s", cpu, strerror(errno));
        return false;
    }
    return true;
}

/* --- time --------------------------------------------------------------- */

static uint32_t g_period_us;
static int64_t g_origin_ns;
static uint32_t g_periods;
static uint16_t g_overruns;

bool hal_time_start(uint32_t period_us)
{
    if (period_us == 0u) {
        return false;
    }
    g_period_us = period_us;
    g_origin_ns = abs_monotonic_ns();
    g_periods = 0u;
    g_overruns = 0u;
    return true;
}

uint32_t hal_time_period_us(void)
{
    return g_period_us;
}

uint32_t hal_time_periods(void)
{
    return g_periods;
}

uint32_t hal_time_now_us(void)
{
    return (uint32_t)((uint64_t)((abs_monotonic_ns() - g_origin_ns) / 1000) & 0xFFFFFFFFu);
}

int64_t hal_linux_sleep_until_ns(int64_t d, int64_t spin_ns, const volatile int *stop)
{
    int64_t wake = d - (spin_ns > 0 ? spin_ns : 0);
    struct timespec ts;
    ts.tv_sec = (time_t)(wake / 1000000000LL);
    ts.tv_nsec = (long)(wake % 1000000000LL);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
        if (stop != NULL && *stop) {
            return abs_monotonic_ns() - d;
        }
    }
    if (spin_ns > 0) {
        /* the last spin_ns spent awake: a halted (v)CPU takes tens of us to wake */
        while (abs_monotonic_ns() < d && (stop == NULL || !*stop)) {
        }
    }
    return abs_monotonic_ns() - d;
}

void hal_linux_time_tick(void)
{
    g_periods++;
}

void hal_linux_time_overrun(void)
{
    if (g_overruns < 0xFFFFu) {
        g_overruns++;
    }
}

uint16_t hal_time_take_overruns(void)
{
    uint16_t n = g_overruns;
    g_overruns = 0u;
    return n;
}

/* --- CAN ---------------------------------------------------------------- */

static abs_can_transport_t *g_can;

void hal_linux_can_attach(abs_can_transport_t *t)
{
    g_can = t;
}

hal_can_status_t hal_can_init(uint32_t bitrate_bps)
{
    (void)bitrate_bps;  /* the bit rate belongs to the interface (ip link ... bitrate) or to nobody (LCM) */
    return g_can != NULL ? HAL_CAN_OK : HAL_CAN_ERR_HW;
}

hal_can_status_t hal_can_send(const abs_can_frame_t *f)
{
    return g_can != NULL ? abs_can_transport_send(g_can, f) : HAL_CAN_ERR_HW;
}

hal_can_status_t hal_can_receive(abs_can_frame_t *f)
{
    return g_can != NULL ? abs_can_transport_receive(g_can, f) : HAL_CAN_EMPTY;
}

void hal_can_poll_status(void)
{
}

void hal_can_get_stats(hal_can_stats_t *s)
{
    if (g_can != NULL) {
        *s = g_can->stats;
    } else {
        memset(s, 0, sizeof *s);
    }
}

uint16_t hal_can_take_error_events(void)
{
    uint16_t n = 0u;
    if (g_can != NULL) {
        n = g_can->pending_error_events;
        g_can->pending_error_events = 0u;
    }
    return n;
}

/* --- watchdog ----------------------------------------------------------- */

static bool g_wd_on;
static int64_t g_wd_last_ns;
static uint32_t g_wd_misses;

void hal_watchdog_start(void)
{
    g_wd_on = true;
    g_wd_last_ns = 0;
    g_wd_misses = 0u;
}

void hal_watchdog_service_background(void)
{
}

void hal_watchdog_service_period(void)
{
    int64_t now = abs_monotonic_ns();
    if (!g_wd_on) {
        return;
    }
    if (g_wd_last_ns != 0 && g_period_us != 0u &&
        now - g_wd_last_ns > 2LL * (int64_t)g_period_us * 1000LL) {
        g_wd_misses++;
    }
    g_wd_last_ns = now;
}

bool hal_watchdog_caused_reset(void)
{
    return false;
}

uint32_t hal_linux_watchdog_misses(void)
{
    return g_wd_misses;
}

/* --- fault outputs ------------------------------------------------------ */

static bool g_fault[HAL_FAULT_COUNT];
static const char *g_log_name = "bcu";

void hal_linux_fault_set_log_name(const char *name)
{
    g_log_name = name;
}

void hal_fault_init(void)
{
    unsigned k;
    for (k = 0u; k < (unsigned)HAL_FAULT_COUNT; ++k) {
        g_fault[k] = true;
    }
}

void hal_fault_set(hal_fault_output_t out, bool asserted)
{
    if ((unsigned)out >= (unsigned)HAL_FAULT_COUNT) {
        return;
    }
    if (g_fault[out] != asserted) {
        fprintf(stderr, "%s: fault output BCU %s\n", g_log_name, asserted ? "asserted" : "cleared");
    }
    g_fault[out] = asserted;
}

bool hal_fault_get(hal_fault_output_t out)
{
    return ((unsigned)out < (unsigned)HAL_FAULT_COUNT) ? g_fault[out] : false;
}
