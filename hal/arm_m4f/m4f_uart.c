/* CMSDK APB UART0 (base 0x40004000) and SysTick of the Cortex-M4 (m4f_uart.h). */
#include "m4f_uart.h"

#define UART0_BASE   0x40004000u
#define UART_DATA    (*(volatile uint32_t *)(UART0_BASE + 0x00u))
#define UART_STATE   (*(volatile uint32_t *)(UART0_BASE + 0x04u))
#define UART_CTRL    (*(volatile uint32_t *)(UART0_BASE + 0x08u))
#define UART_INTCLR  (*(volatile uint32_t *)(UART0_BASE + 0x0Cu))
#define UART_BAUDDIV (*(volatile uint32_t *)(UART0_BASE + 0x10u))
#define UART_CTRL_RXINTEN 0x8u
#define UART_INT_RX       0x2u
#define NVIC_ISER0   (*(volatile uint32_t *)0xE000E100u)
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

/* The receive interrupt only wakes the core from WFI (the handler clears it):
 * a core that sleeps while it waits leaves the host's CPU to QEMU's I/O
 * thread and the plant, instead of spinning on the status register. */
void m4f_uart0_rx_irq(void)
{
    UART_INTCLR = UART_INT_RX;
}

void m4f_uart_init(void)
{
    UART_BAUDDIV = 16u;   /* the smallest valid divider; QEMU ignores the rate */
    UART_CTRL = UART_CTRL_TXEN | UART_CTRL_RXEN | UART_CTRL_RXINTEN;
    NVIC_ISER0 = 1u;      /* IRQ 0: UART0 receive */
}

uint8_t m4f_uart_getc(void)
{
    /* Masked check-then-sleep: WFI wakes on a pending interrupt even with
     * PRIMASK set, so a byte that arrives between the check and the WFI is
     * not slept through; the handler runs once interrupts are on again. */
    for (;;) {
        __asm volatile("cpsid i" ::: "memory");
        if ((UART_STATE & UART_STATE_RXFULL) != 0u) {
            __asm volatile("cpsie i" ::: "memory");
            break;
        }
        __asm volatile("wfi\n\tcpsie i\n\tisb" ::: "memory");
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
