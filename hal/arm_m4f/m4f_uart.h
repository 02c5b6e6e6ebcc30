/* CMSDK APB UART0 of the MPS2 AN386 (QEMU mps2-an386 connects it to the first
 * -serial) and the SysTick counter, for the processor-in-the-loop image. */
#ifndef M4F_UART_H
#define M4F_UART_H
#include <stdint.h>
#include <stdbool.h>

void m4f_uart_init(void);
/* UART0 receive interrupt (IRQ 0): wakes the core from WFI in m4f_uart_getc. */
void m4f_uart0_rx_irq(void);
/* Blocks until one byte is received. */
uint8_t m4f_uart_getc(void);
void m4f_uart_putc(uint8_t c);
void m4f_uart_puts(const char *s);

/* SysTick on the processor clock, free-running down from 2^24 - 1. */
void m4f_systick_start(void);
uint32_t m4f_systick_now(void);
/* Ticks elapsed from start to end (one wrap at most). */
uint32_t m4f_systick_elapsed(uint32_t start, uint32_t end);
#endif
