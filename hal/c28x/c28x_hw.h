/*
 * The thin register-access layer of the DSP shim.
 *
 * Every register access of the hal/c28x sources goes through these macros, so the
 * same sources build in two ways:
 *   - on the C28x (TI cl2000, __TMS320C28XX__ defined): the blocks are the
 *     device addresses of c28x_regs.h and an access is a plain volatile load
 *     or store (32-bit registers with a 32-bit MOVL);
 *   - anywhere else: the blocks are fields of one RAM struct, the register
 *     model (regmodel/c28x_regmodel.h), and every write goes through a
 *     function that applies the hardware's write semantics (write-1-to-clear
 *     flags, watchdog key sequence, CCR/CCE handshake, PLL lock, ...), so
 *     that unit tests can drive the shim and inspect the registers.
 */
#ifndef C28X_HW_H
#define C28X_HW_H

#include <stdint.h>
#include "c28x_regs.h"

#if defined(__TMS320C28XX__)
#define C28X_ON_TARGET 1
#else
#define C28X_ON_TARGET 0
#endif

#if !C28X_ON_TARGET
#include "regmodel/c28x_regmodel.h"
#endif

#if C28X_ON_TARGET

#define C28X_SYSCTRL   ((volatile c28x_sysctrl_regs_t *)C28X_ADDR_SYSCTRL)
#define C28X_TIMER0    ((volatile c28x_cputimer_regs_t *)C28X_ADDR_CPUTIMER0)
#define C28X_PIE       ((volatile c28x_pie_ctrl_regs_t *)C28X_ADDR_PIE_CTRL)
#define C28X_PIEVECT   ((volatile c28x_pie_vect_t *)C28X_ADDR_PIE_VECT)
#define C28X_ECANA     ((volatile c28x_ecan_regs_t *)C28X_ADDR_ECANA)
#define C28X_ECANA_MB  ((volatile c28x_ecan_mboxes_t *)C28X_ADDR_ECANA_MBOX)
#define C28X_GPIOCTRL  ((volatile c28x_gpio_ctrl_regs_t *)C28X_ADDR_GPIO_CTRL)
#define C28X_GPIODATA  ((volatile c28x_gpio_data_regs_t *)C28X_ADDR_GPIO_DATA)

#define C28X_RD16(reg)     (reg)
#define C28X_WR16(reg, v)  ((reg) = (uint16_t)(v))
#define C28X_RD32(reg)     (reg)
#define C28X_WR32(reg, v)  ((reg) = (uint32_t)(v))

/* Protected registers (EALLOW / EDIS). */
#define C28X_EALLOW()  __asm(" EALLOW")
#define C28X_EDIS()    __asm(" EDIS")

/* CPU interrupt enable register and the global interrupt mask. */
extern __cregister volatile unsigned int IER;
#define C28X_CPU_IER_SET(mask) (IER |= (unsigned int)(mask))
#define C28X_CPU_IER_CLEAR_ALL() (IER = 0u)
#define C28X_CPU_IFR_CLEAR_ALL() __asm(" AND IFR, #0")
#define C28X_ENABLE_INTERRUPTS()  __asm(" CLRC INTM, DBGM")
#define C28X_DISABLE_INTERRUPTS() __asm(" SETC INTM, DBGM")

#else /* register model (regmodel/c28x_regmodel.h, included above) */

#define C28X_SYSCTRL   (&c28x_model.sysctrl)
#define C28X_TIMER0    (&c28x_model.timer0)
#define C28X_PIE       (&c28x_model.pie)
#define C28X_PIEVECT   (&c28x_model.pievect)
#define C28X_ECANA     (&c28x_model.ecana)
#define C28X_ECANA_MB  (&c28x_model.ecana_mbox)
#define C28X_GPIOCTRL  (&c28x_model.gpioctrl)
#define C28X_GPIODATA  (&c28x_model.gpiodata)

#define C28X_RD16(reg)     c28x_model_rd16(&(reg))
#define C28X_WR16(reg, v)  c28x_model_wr16(&(reg), (uint16_t)(v))
#define C28X_RD32(reg)     c28x_model_rd32(&(reg))
#define C28X_WR32(reg, v)  c28x_model_wr32(&(reg), (uint32_t)(v))

#define C28X_EALLOW()  c28x_model_eallow(1)
#define C28X_EDIS()    c28x_model_eallow(0)

#define C28X_CPU_IER_SET(mask) (c28x_model.cpu_ier = (uint16_t)(c28x_model.cpu_ier | (uint16_t)(mask)))
#define C28X_CPU_IER_CLEAR_ALL() (c28x_model.cpu_ier = 0u)
#define C28X_CPU_IFR_CLEAR_ALL() (c28x_model.cpu_ifr = 0u)
#define C28X_ENABLE_INTERRUPTS()  (c28x_model.intm = 0u)
#define C28X_DISABLE_INTERRUPTS() (c28x_model.intm = 1u)

#endif

#endif /* C28X_HW_H */
