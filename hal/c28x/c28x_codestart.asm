; F28335 boot-to-flash entry (written for this project).
; The boot ROM, with the boot pins set to "jump to flash", branches to
; 0x33FFF6, where F28335.cmd places the "codestart" section. The watchdog is
; running out of reset and the C run-time's initialisation of RAM can take
; longer than one 4.37 ms watchdog window, so it is disabled here (WDCR =
; WDDIS | WDCHK = 0x0068); c28x_bcu_unit_init enables it again once the BCU
; period is running. COFF ABI: C symbols carry a leading underscore.

        .ref    _c_int00
        .global code_start

        .sect   "codestart"
code_start:
        LB      wd_disable

        .text
wd_disable:
        SETC    OBJMODE
        EALLOW
        MOVW    DP, #0x01C0         ; page of 0x7000..0x703F (0x7029 >> 6)
        MOV     @0x29, #0x0068      ; WDCR (0x7029): disabled, check bits 101
        EDIS
        LB      _c_int00
