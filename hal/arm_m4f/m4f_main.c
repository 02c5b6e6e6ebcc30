/* Bare-metal main of the Cortex-M4F image: run the closed-loop self-test and
 * report over semihosting (exit status 0 = pass). */
#include "m4f_semihost.h"
#include "m4f_selftest.h"

static abs_bcu_t m4f_bcu; /* the BCU instance, statically allocated as on the DSP */

static int32_t milli(float x)
{
    return (int32_t)(x * 1000.0f);
}

int main(void)
{
    m4f_selftest_result_t r;
    bool ok = m4f_selftest_run(&m4f_bcu, &r);

    m4f_puts("abs_bcu_m4f self-test: NSMCR, dry model, 70 m/s, 2 wheels\n");
    m4f_puts("  periods        "); m4f_put_int((int32_t)r.periods); m4f_puts("\n");
    m4f_puts("  stop time s    "); m4f_put_milli(milli(r.stop_time_s)); m4f_puts("\n");
    m4f_puts("  distance m     "); m4f_put_milli(milli(r.distance_m)); m4f_puts("\n");
    m4f_puts("  end speed m/s  "); m4f_put_milli(milli(r.v_end_mps)); m4f_puts("\n");
    m4f_puts("  mean slip      "); m4f_put_milli(milli(r.mean_slip)); m4f_puts("\n");
    m4f_puts("  max slip       "); m4f_put_milli(milli(r.max_slip)); m4f_puts("\n");
    m4f_puts("  command frames "); m4f_put_int((int32_t)r.cmd_frames); m4f_puts("\n");
    m4f_puts("  fault periods  "); m4f_put_int((int32_t)r.fault_periods); m4f_puts("\n");
    m4f_puts("  fault at end   "); m4f_put_int(r.fault_at_end ? 1 : 0); m4f_puts("\n");
    m4f_puts("  rx/tx refused  "); m4f_put_int((int32_t)r.rx_refused); m4f_puts(" ");
    m4f_put_int((int32_t)r.tx_refused); m4f_puts("\n");
    m4f_puts(ok ? "SELFTEST PASS\n" : "SELFTEST FAIL\n");
    m4f_exit(ok);
    return 0;
}
