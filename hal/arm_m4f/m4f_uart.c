/* CMSDK APB UART0 (base 0x40004000) and SysTick of the Cortex-M4 (m4f_uart.h). */
#include "m4f_uart.h"

#define UART0_BASE   0x40004000u
#define UART_DATA    (*(volatile uint32_t *)(UART0_BASE + 0x00u))
#define UART_STATE   (*(volatile uint32_t *)(UART0_BASE + 0x04u))
#define UART_CTRL    (*(volatile uint32_t *)(UART0_BASE + 0x08u))
#define UART_BAUDDIV (*(volatile uint32_t *)(UART0_BASE + 0x10u))
#define UART_STATE_TXFULL 0x1u
#define UART_STATE_RXFULL 0x2u
#define UART_CTRL_TXEN    0x1u
#define UART_CTRL_RXEN    0x2u

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_CSR_ENABLE    0x1u
#define SYST_CSR_CLKSOURCE 0x4u  /* processor clock */
#define SYST_MASK          0x00FFFFFFu

void m4f_uart_init(void)
{
    UART_BAUDDIV = 16u;   /* the smallest valid divider; QEMU ignores the rate */
    UART_CTRL = UART_CTRL_TXEN | UART_CTRL_RXEN;
}

uint8_t m4f_uart_getc(void)
{
    while ((UART_STATE & UART_STATE_RXFULL) == 0u) {
    }
    return (uint8_t)(UART_DATA & 0xFFu);
}

void m4f_uart_putc(uint8_t c)
{
    while ((UART_STATE & UART_STATE_TXFULL) != 0u) {
    }
    UART_DATA = c;
}

void m4f_uart_puts(const char *s)
{
    while (*s != '\0') {
        m4f_uart_putc((uint8_t)*s);
        s++;
    }
}

void m4f_systick_start(void)
{
    SYST_CSR = 0u;
    SYST_RVR = SYST_MASK;
    SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_CLKSOURCE;
}

uint32_t m4f_systick_now(void)
{
    return SYST_CVR & SYST_MASK;
}

uint32_t m4f_systick_elapsed(uint32_t start, uint32_t end)
{
    return (start - end) & SYST_MASK;   /* counts down */
}
