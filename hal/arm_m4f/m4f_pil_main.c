/*
 * Processor-in-the-loop image of the Cortex-M4F (docs/dsp.md "Processor in the
 * loop"): the F28335's own period task, c28x_bcu_period() of hal/c28x (the
 * eCAN, fault and watchdog paths on the register model), stepped once per
 * HIL_TICK that arrives over UART0 as SLCAN text ("tIIIL<data>\r", the format
 * of slcand and python-can). Every other frame goes into the receive mailbox
 * the F28335 gives its identifier, as the eCAN module would; after the period
 * the transmit mailboxes the task filled are sent back as SLCAN frames,
 * followed by HIL_ACK(seq, frames), the same lockstep protocol as abs-bcu.
 *
 * Before the first tick the plant may send the scenario's parameter set
 * (abs-plant --pil-params: PIL_PARAM_BEGIN, then PIL_PARAM_DATA frames,
 * hil_frames.h); the image checks size, layout fingerprint and checksum and
 * re-initialises the unit with it, else keeps abs_bcu_default_params(NSMCR)
 * (a refused set ends the program with a message: nothing runs on a guess).
 *
 * The instruction cost of each period (SysTick on the processor clock around
 * the task, with QEMU's -icount the clock counts instructions) is kept in a
 * histogram; the SLCAN close command "C\r" prints the figures over
 * semihosting and ends the program.
 */
#include <stdint.h>
#include <stdbool.h>

#include "abs/bcu.h"
#include "c28x/pil_port.h"
#include "hal_common/hil_frames.h"
#include "hal_common/slcan_codec.h"
#include "m4f_semihost.h"
#include "m4f_uart.h"

#define PIL_LINE_MAX   32u
#define PIL_RX_MAX     16u    /* frames buffered between two ticks */
#define PIL_HIST_BINS  16384u
#define PIL_HIST_SHIFT 2u     /* 4 ticks per bin */

typedef struct {
    abs_can_frame_t rx[PIL_RX_MAX];
    uint16_t rx_n;
    abs_can_frame_t answer[C28X_PIL_TX_CAP + 1u];
    uint16_t answer_n;
    int32_t last_seq;
    uint16_t ack_counter;
    uint32_t periods;
    uint32_t bad_lines;
    uint32_t rx_dropped;      /* frames without a receive mailbox, or over PIL_RX_MAX */
    uint32_t ticks_max;
    uint32_t ticks_over;      /* periods beyond the histogram */
    uint64_t ticks_sum;
    uint32_t calib_ticks;
    uint16_t param_size;      /* announced by PIL_PARAM_BEGIN (0: none) */
    uint16_t param_sum;
    uint16_t param_got;       /* bytes received */
    bool params_from_plant;
    uint16_t hist[PIL_HIST_BINS];
} pil_state_t;

static pil_state_t pil;
static abs_bcu_params_t pil_params;

static void put_frame(const abs_can_frame_t *f)
{
    char line[ABS_SLCAN_LINE_MAX];
    (void)abs_slcan_format(f, line);
    m4f_uart_puts(line);
}

static void send_ack(uint16_t seq, uint16_t flags, uint16_t frames)
{
    abs_hil_ack_t a;
    abs_can_frame_t f;
    a.seq = seq;
    a.flags = flags;
    a.frames = frames;
    a.deadline_misses = 0u;
    abs_encode_hil_ack(&a, pil.ack_counter, &f);
    pil.ack_counter = (uint16_t)((pil.ack_counter + 1u) & 0xFu);
    put_frame(&f);
    pil.answer[pil.answer_n] = f;
}

/* The bus: each buffered frame into the receive mailbox of its identifier. */
static void deliver_pending(void)
{
    uint16_t i;
    for (i = 0u; i < pil.rx_n; i++) {
        if (!c28x_pil_deliver(&pil.rx[i])) {
            pil.rx_dropped++;
        }
    }
    pil.rx_n = 0u;
}

/* The CAN core: what the task sent this period, in its order, onto the line. */
static uint16_t collect_tx(void)
{
    uint16_t n = c28x_pil_collect_tx(pil.answer);
    uint16_t i;
    for (i = 0u; i < n; i++) {
        put_frame(&pil.answer[i]);
    }
    return n;
}

static void record_ticks(uint32_t t)
{
    uint32_t bin = t >> PIL_HIST_SHIFT;
    if (t > pil.ticks_max) {
        pil.ticks_max = t;
    }
    pil.ticks_sum += t;
    if (bin < PIL_HIST_BINS) {
        if (pil.hist[bin] < 0xFFFFu) {
            pil.hist[bin]++;
        }
    } else {
        pil.ticks_over++;
    }
}

static void period(uint16_t seq)
{
    uint32_t t0;
    uint32_t t1;
    uint16_t n;
    deliver_pending();
    /* the UART interrupt stays pending meanwhile: nothing but the task is counted */
    __asm volatile("cpsid i" ::: "memory");
    t0 = m4f_systick_now();
    c28x_pil_period();
    t1 = m4f_systick_now();
    __asm volatile("cpsie i" ::: "memory");
    record_ticks(m4f_systick_elapsed(t0, t1));
    pil.periods++;
    n = collect_tx();
    pil.answer_n = n;
    send_ack(seq, 0u, n);
    pil.last_seq = (int32_t)seq;
    c28x_pil_background();
}

static void refuse_params(const char *why)
{
    m4f_puts("PIL parameter set refused: ");
    m4f_puts(why);
    m4f_puts("\n");
    m4f_exit(false);
}

static void on_param_frame(const abs_can_frame_t *f)
{
    uint16_t k;
    if (f->dlc != 8u) {
        refuse_params("PIL_PARAM frame with DLC other than 8");
    }
    if (f->id == ABS_ID_PIL_PARAM_BEGIN) {
        uint32_t layout = (uint32_t)abs_frame_get_u16le(f, 2u) | ((uint32_t)abs_frame_get_u16le(f, 4u) << 16);
        pil.param_size = abs_frame_get_u16le(f, 0u);
        pil.param_sum = abs_frame_get_u16le(f, 6u);
        pil.param_got = 0u;
        if (pil.param_size != (uint16_t)sizeof pil_params) {
            refuse_params("size differs from this image's abs_bcu_params_t");
        }
        if (layout != abs_pil_params_layout()) {
            refuse_params("layout fingerprint differs (abs_pil_params_layout)");
        }
        return;
    }
    {
        uint16_t off = abs_frame_get_u16le(f, 0u);
        uint_least8_t *dst = (uint_least8_t *)&pil_params;
        if (pil.param_size == 0u || off != pil.param_got || off >= pil.param_size) {
            refuse_params("PIL_PARAM_DATA out of order or without BEGIN");
        }
        for (k = 0u; k < ABS_PIL_PARAM_CHUNK && (uint16_t)(off + k) < pil.param_size; k++) {
            dst[off + k] = f->data[2u + k];
            pil.param_got++;
        }
        if (pil.param_got == pil.param_size) {
            if (abs_pil_fletcher16(dst, pil.param_size) != pil.param_sum) {
                refuse_params("checksum mismatch");
            }
            (void)c28x_pil_power_up(&pil_params);
            pil.params_from_plant = true;
            pil.param_size = 0u;
            send_ack(0xFFFFu, ABS_HIL_ACK_READY, 0u);
        }
    }
}

static void on_frame(const abs_can_frame_t *f)
{
    if (f->id == ABS_ID_PIL_PARAM_BEGIN || f->id == ABS_ID_PIL_PARAM_DATA) {
        on_param_frame(f);
        return;
    }
    if (f->id == ABS_ID_HIL_TICK) {
        abs_hil_tick_t t;
        uint16_t ctr;
        uint16_t k;
        if (abs_decode_hil_tick(f, &t, &ctr) != ABS_MSG_OK) {
            pil.bad_lines++;
            return;
        }
        if ((int32_t)t.seq == pil.last_seq) {   /* the plant re-sent the tick: answer again */
            for (k = 0u; k <= pil.answer_n; k++) {
                put_frame(&pil.answer[k]);
            }
            return;
        }
        period(t.seq);
        return;
    }
    if (pil.rx_n < PIL_RX_MAX) {
        pil.rx[pil.rx_n++] = *f;
    } else {
        pil.rx_dropped++;
    }
}

/* Ticks for a loop of 2 x 4096 + a few instructions (subs + bne per pass). */
static uint32_t calibrate(void)
{
    uint32_t n = 4096u;
    uint32_t t0 = m4f_systick_now();
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    return m4f_systick_elapsed(t0, m4f_systick_now());
}

static uint32_t percentile_ticks(uint32_t permille)
{
    uint64_t want = ((uint64_t)pil.periods * permille + 999u) / 1000u;
    uint64_t seen = 0u;
    uint32_t b;
    for (b = 0u; b < PIL_HIST_BINS; b++) {
        seen += pil.hist[b];
        if (seen >= want) {
            return ((b + 1u) << PIL_HIST_SHIFT) - 1u;   /* upper edge of the bin */
        }
    }
    return pil.ticks_max;
}

static void report(void)
{
    m4f_puts("PIL periods ");
    m4f_put_int((int32_t)pil.periods);
    m4f_puts("\nPIL calib_ticks_8192 ");
    m4f_put_int((int32_t)pil.calib_ticks);
    m4f_puts("\nPIL ticks_max ");
    m4f_put_int((int32_t)pil.ticks_max);
    m4f_puts("\nPIL ticks_p99 ");
    m4f_put_int((int32_t)percentile_ticks(990u));
    m4f_puts("\nPIL ticks_p50 ");
    m4f_put_int((int32_t)percentile_ticks(500u));
    m4f_puts("\nPIL ticks_mean ");
    m4f_put_int((int32_t)((pil.periods > 0u) ? (pil.ticks_sum / pil.periods) : 0u));
    m4f_puts("\nPIL ticks_over_hist ");
    m4f_put_int((int32_t)pil.ticks_over);
    m4f_puts("\nPIL bad_lines ");
    m4f_put_int((int32_t)pil.bad_lines);
    m4f_puts("\nPIL rx_dropped ");
    m4f_put_int((int32_t)pil.rx_dropped);
    m4f_puts("\nPIL tx_refused ");
    m4f_put_int((int32_t)c28x_pil_tx_refused());
    m4f_puts("\nPIL params_from_plant ");
    m4f_put_int(pil.params_from_plant ? 1 : 0);
    m4f_puts("\nPIL bcu_ok ");
    m4f_put_int(c28x_pil_bcu_ok() ? 1 : 0);
    m4f_puts("\nPIL END\n");
}

int main(void)
{
    char line[PIL_LINE_MAX];
    uint16_t len = 0u;
    bool overlong = false;

    m4f_uart_init();
    m4f_systick_start();
    pil.calib_ticks = calibrate();
    pil.last_seq = -1;
    abs_bcu_default_params(&pil_params, ABS_ALG_NSMCR);
    (void)c28x_pil_power_up(&pil_params);
    send_ack(0xFFFFu, ABS_HIL_ACK_READY, 0u);

    for (;;) {
        char c = (char)m4f_uart_getc();
        if (c != '\r' && c != '\n') {
            if (len < PIL_LINE_MAX - 1u) {
                line[len++] = c;
            } else {
                overlong = true;
            }
            continue;
        }
        if (len == 0u) {
            continue;
        }
        if (overlong) {
            pil.bad_lines++;
        } else if (line[0] == 't') {
            abs_can_frame_t f;
            if (abs_slcan_parse(line, len, &f)) {
                on_frame(&f);
            } else {
                pil.bad_lines++;
            }
        } else if (line[0] == 'O') {          /* channel open: say we are up */
            send_ack(0xFFFFu, ABS_HIL_ACK_READY, 0u);
        } else if (line[0] == 'C') {          /* channel close: report and end */
            report();
            m4f_exit(pil.bad_lines == 0u && c28x_pil_bcu_ok());
        } else if (line[0] == 'S') {
            m4f_uart_putc('\r');              /* bit rate: accepted, the link has none */
        } else {
            pil.bad_lines++;
        }
        len = 0u;
        overlong = false;
    }
}
