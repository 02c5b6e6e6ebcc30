/*
 * F28335 entry point (device build only; the host tests drive the shim
 * functions directly). The boot ROM jumps to code_start (c28x_codestart.asm),
 * which disables the watchdog and enters the C run-time; with --rom_model the
 * run-time initialises .ebss from .cinit and calls main().
 */
#include <string.h>
#include "c28x_shim.h"

/* Defined by F28335.cmd (the addresses are the values). */
extern uint16_t RamfuncsLoadStart;
extern uint16_t RamfuncsLoadSize;
extern uint16_t RamfuncsRunStart;

/* The parameter set lives in .ebss, not in main's frame: main never returns,
 * so a local would sit below every interrupt for ever (docs/dsp.md, stack). */
static abs_bcu_params_t c28x_params;

int main(void)
{
    abs_bcu_params_t *p = &c28x_params;

    /* Copy .TI.ramfunc from flash to L0-L3 before any RAM function runs. */
    (void)memcpy(&RamfuncsRunStart, &RamfuncsLoadStart, (size_t)&RamfuncsLoadSize);

    abs_bcu_default_params(p, ABS_ALG_NSMCR);
    if (!c28x_bcu_unit_init(p)) {
        /* Clock or CAN failure: the fault output stays asserted, no frames are
         * sent; the watchdog was never re-enabled, so the unit stays here. */
        for (;;) {
        }
    }
    for (;;) {
        c28x_background_once();
    }
}
