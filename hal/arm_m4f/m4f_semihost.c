/* Arm semihosting through BKPT 0xAB (M-profile). */
#include "m4f_semihost.h"

static uint32_t semihost(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void m4f_puts(const char *s)
{
    (void)semihost(0x04u, s); /* SYS_WRITE0 */
}

void m4f_put_int(int32_t v)
{
    char buf[12];
    uint32_t u = (v < 0) ? (uint32_t)(-(v + 1)) + 1u : (uint32_t)v;
    int16_t i = 11;
    buf[i] = '\0';
    do {
        i--;
        buf[i] = (char)('0' + (char)(u % 10u));
        u /= 10u;
    } while (u != 0u && i > 1);
    if (v < 0) {
        i--;
        buf[i] = '-';
    }
    m4f_puts(&buf[i]);
}

void m4f_put_milli(int32_t v)
{
    int32_t frac = (v < 0) ? -(v % 1000) : (v % 1000);
    char f[4];
    if (v < 0 && v > -1000) {
        m4f_puts("-");
    }
    m4f_put_int(v / 1000);
    f[0] = '.';
    f[1] = (char)('0' + (char)(frac / 100));
    f[2] = (char)('0' + (char)((frac / 10) % 10));
    f[3] = '\0';
    m4f_puts(f);
    f[0] = (char)('0' + (char)(frac % 10));
    f[1] = '\0';
    m4f_puts(f);
}

void m4f_exit(bool success)
{
    /* ADP_Stopped_ApplicationExit (exit status 0) or ADP_Stopped_RunTimeErrorUnknown */
    (void)semihost(0x18u, (const void *)(uintptr_t)(success ? 0x20026u : 0x20023u));
    for (;;) {
    }
}
