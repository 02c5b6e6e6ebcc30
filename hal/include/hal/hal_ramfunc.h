/*
 * HAL_RAMFUNC marks a function that the target runs from RAM. With TI's C2000
 * compiler (cl2000 defines __TMS320C2000__ and __TI_COMPILER_VERSION__) it is
 * the ramfunc attribute: the function goes to .TI.ramfunc, which
 * hal/c28x/F28335.cmd loads into flash and c28x_main.c copies to L0-L3 SARAM
 * before the timer starts (docs/dsp.md "Memory map"). With every other
 * compiler it is empty. The firmware core does not use it: its library is
 * compiled with --ramfunc=on on the C28x (hal/c28x/CMakeLists.txt).
 */
#ifndef HAL_RAMFUNC_H
#define HAL_RAMFUNC_H

#if defined(__TMS320C2000__) || defined(__TI_COMPILER_VERSION__)
#define HAL_RAMFUNC __attribute__((ramfunc))
#else
#define HAL_RAMFUNC
#endif

#endif /* HAL_RAMFUNC_H */
