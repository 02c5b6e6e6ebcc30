/*
 * Linker command file of the BCU on a TMS320F28335, written for this project
 * from the F2833x data sheet memory map. COFF ABI, large memory model, boot to
 * flash, run-time initialisation at load (--rom_model).
 *
 * Word addresses (the C28x addresses 16-bit words).
 *   PAGE 0 program                       PAGE 1 data
 *   0x008000-0x00DFFF  L0-L5 SARAM        0x000000-0x0003FF  M0 SARAM
 *                      (RAM functions)    0x000400-0x0007FF  M1 SARAM (stack)
 *   0x300000-0x33FF7F  flash H..A          0x00E000-0x00FFFF  L6-L7 SARAM (data)
 *   0x33FF80-0x33FFF5  CSM reserved (0 if the code security module is used)
 *   0x33FFF6-0x33FFF7  boot-to-flash entry (a branch to code_start)
 *   0x33FFF8-0x33FFFF  CSM password
 * Peripheral frames are not placed: the shim addresses its registers directly
 * (hal/c28x/c28x_regs.h).
 *
 * RAM functions: the timer ISR, the CAN, watchdog and fault paths of the shim
 * and the BCU task (marked HAL_RAMFUNC, hal/include/hal/hal_ramfunc.h) and the
 * whole firmware (compiled with --ramfunc=on) are in .TI.ramfunc,
 * loaded into flash and run from L0-L5 (L4 joined the code on 2026-12-23,
 * L5 on 2026-12-24: the data used a third of L5-L7, docs/dsp.md). c28x_main.c copies them with the
 * three symbols defined below before anything else runs.
 */

MEMORY
{
PAGE 0 :
   RAML0_L5   : origin = 0x008000, length = 0x006000
   FLASH      : origin = 0x300000, length = 0x03FF80
   CSM_RSVD   : origin = 0x33FF80, length = 0x000076
   BEGIN      : origin = 0x33FFF6, length = 0x000002
   CSM_PWL    : origin = 0x33FFF8, length = 0x000008
   RESET      : origin = 0x3FFFC0, length = 0x000002

PAGE 1 :
   RAMM0      : origin = 0x000050, length = 0x0003B0
   RAMM1      : origin = 0x000400, length = 0x000400
   RAML6_L7   : origin = 0x00E000, length = 0x002000
}

SECTIONS
{
   codestart   : > BEGIN,      PAGE = 0
   .cinit      : > FLASH,      PAGE = 0
   .pinit      : > FLASH,      PAGE = 0
   .text       : > FLASH,      PAGE = 0
   .econst     : > FLASH,      PAGE = 0
   .switch     : > FLASH,      PAGE = 0
   .binit      : > FLASH,      PAGE = 0
   .ovly       : > FLASH,      PAGE = 0

   .TI.ramfunc : LOAD = FLASH,    PAGE = 0,
                 RUN  = RAML0_L5, PAGE = 0,
                 LOAD_START(_RamfuncsLoadStart),
                 LOAD_SIZE(_RamfuncsLoadSize),
                 RUN_START(_RamfuncsRunStart)

   .ebss       : > RAML6_L7,   PAGE = 1
   .esysmem    : > RAMM0,      PAGE = 1
   .cio        : > RAMM0,      PAGE = 1
   .stack      : > RAMM1,      PAGE = 1

   /* CSM_RSVD and CSM_PWL stay erased (0xFFFF): code security unused.
    * Program CSM_RSVD to 0x0000 before ever setting a password. */

   /* The boot ROM owns the reset vector; keep the linker's out of the image. */
   .reset      : > RESET,      PAGE = 0, TYPE = DSECT
}
