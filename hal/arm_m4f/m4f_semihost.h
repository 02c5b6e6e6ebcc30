/* Minimal Arm semihosting (SYS_WRITE0, SYS_EXIT) for the M4F self-test. */
#ifndef M4F_SEMIHOST_H
#define M4F_SEMIHOST_H
#include <stdint.h>
#include <stdbool.h>
void m4f_puts(const char *s);
void m4f_put_int(int32_t v);
/* Prints v / 1000 with three decimals. */
void m4f_put_milli(int32_t v);
void m4f_exit(bool success);
#endif
