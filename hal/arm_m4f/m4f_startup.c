/* Cortex-M4F start-up: vector table, .data/.bss initialisation, FPU enable. */
#include <stdint.h>

extern uint32_t _data_load, _data_start, _data_end, _bss_start, _bss_end, _stack_top;
int main(void);
void m4f_reset(void);
void m4f_fault(void);

void m4f_fault(void)
{
    for (;;) {
    }
}

/* IRQ 0 of the AN386 is UART0's receive interrupt; only the PIL image enables
 * it and defines the handler (m4f_uart.c). */
void m4f_uart0_rx_irq(void) __attribute__((weak));
void m4f_uart0_rx_irq(void)
{
    m4f_fault();
}

/* Initial SP, then reset, NMI, HardFault, MemManage, BusFault, UsageFault,
 * four reserved, SVCall, DebugMon, reserved, PendSV, SysTick; IRQ 0. */
typedef union {
    void (*handler)(void);
    void *stack;
} m4f_vector_t;

__attribute__((section(".vectors"), used))
static const m4f_vector_t m4f_vectors[17] = {
    { .stack = &_stack_top }, { .handler = m4f_reset }, { .handler = m4f_fault }, { .handler = m4f_fault },
    { .handler = m4f_fault }, { .handler = m4f_fault }, { .handler = m4f_fault }, { .handler = 0 },
    { .handler = 0 }, { .handler = 0 }, { .handler = 0 }, { .handler = m4f_fault },
    { .handler = m4f_fault }, { .handler = 0 }, { .handler = m4f_fault }, { .handler = m4f_fault },
    { .handler = m4f_uart0_rx_irq },
};

void m4f_reset(void)
{
    uint32_t *src = &_data_load;
    uint32_t *dst = &_data_start;
    volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;

    while (dst < &_data_end) {
        *dst++ = *src++;
    }
    for (dst = &_bss_start; dst < &_bss_end; dst++) {
        *dst = 0u;
    }
    /* CP10 and CP11 full access: the FPU must be on before any float code. */
    *cpacr |= (0xFu << 20);
    __asm volatile("dsb\n\tisb" ::: "memory");
    (void)main();
    m4f_fault();
}
