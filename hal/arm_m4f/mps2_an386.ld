/* Cortex-M4F image for the Arm MPS2 board with the AN386 FPGA image
 * (as QEMU's mps2-an386 models it): code in SSRAM1 at 0, data in SSRAM2/3. */
ENTRY(m4f_reset)

MEMORY
{
    CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 256K
}

_stack_size = 0x4000;

SECTIONS
{
    .vectors : { KEEP(*(.vectors)) } > CODE
    .text : {
        *(.text*)
        *(.rodata*)
        . = ALIGN(4);
    } > CODE
    .ARM.exidx : { *(.ARM.exidx*) } > CODE
    _data_load = LOADADDR(.data);
    .data : {
        _data_start = .;
        *(.data*)
        . = ALIGN(4);
        _data_end = .;
    } > RAM AT > CODE
    .bss (NOLOAD) : {
        _bss_start = .;
        *(.bss*)
        *(COMMON)
        . = ALIGN(4);
        _bss_end = .;
    } > RAM
    .stack (NOLOAD) : {
        . = ALIGN(8);
        _stack_bottom = .;
        . += _stack_size;
        _stack_top = .;
    } > RAM
}
