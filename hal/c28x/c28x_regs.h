/*
 * F28335 peripheral registers used by the BCU shim: layouts, addresses and bit
 * positions written for this project from the TMS320F2833x data sheet (memory
 * map) and the TMS320x2833x system control, eCAN and CPU timer reference
 * guides. Only what the shim touches is named; the rest of each frame is kept
 * as reserved words so that the offsets stay right.
 *
 * Units: the C28x addresses 16-bit words. Every 32-bit register sits at an
 * even word offset, so the same structs, built from uint16_t and uint32_t with
 * no padding, have the device layout on the C28x and the same relative layout
 * on the host register model (hal/c28x/regmodel).
 *
 * eCAN rule: the eCAN control/status registers and mailboxes are only read and
 * written as whole 32-bit words (a read-modify-write goes through a local copy).
 */
#ifndef C28X_REGS_H
#define C28X_REGS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- addresses */
#define C28X_ADDR_CPUTIMER0   0x0C00UL
#define C28X_ADDR_PIE_CTRL    0x0CE0UL
#define C28X_ADDR_PIE_VECT    0x0D00UL
#define C28X_ADDR_ECANA       0x6000UL
#define C28X_ADDR_ECANA_MBOX  0x6100UL
#define C28X_ADDR_GPIO_CTRL   0x6F80UL
#define C28X_ADDR_GPIO_DATA   0x6FC0UL
#define C28X_ADDR_SYSCTRL     0x7010UL

/* ---------------------------------------------------- system control 0x7010 */
typedef struct {
    uint16_t XCLK;        /* 0x7010 */
    uint16_t PLLSTS;      /* 0x7011 */
    uint16_t rsvd1[8];    /* 0x7012..0x7019 */
    uint16_t HISPCP;      /* 0x701A */
    uint16_t LOSPCP;      /* 0x701B */
    uint16_t PCLKCR0;     /* 0x701C */
    uint16_t PCLKCR1;     /* 0x701D */
    uint16_t LPMCR0;      /* 0x701E */
    uint16_t rsvd2;       /* 0x701F */
    uint16_t PCLKCR3;     /* 0x7020 */
    uint16_t PLLCR;       /* 0x7021 */
    uint16_t SCSR;        /* 0x7022 */
    uint16_t WDCNTR;      /* 0x7023 */
    uint16_t rsvd3;       /* 0x7024 */
    uint16_t WDKEY;       /* 0x7025 */
    uint16_t rsvd4[3];    /* 0x7026..0x7028 */
    uint16_t WDCR;        /* 0x7029 */
    uint16_t rsvd5[6];    /* 0x702A..0x702F */
} c28x_sysctrl_regs_t;

#define C28X_PLLSTS_PLLLOCKS   0x0001u  /* bit 0: PLL locked */
#define C28X_PLLSTS_PLLOFF     0x0004u  /* bit 2 */
#define C28X_PLLSTS_MCLKSTS    0x0008u  /* bit 3: missing clock detected (limp mode) */
#define C28X_PLLSTS_OSCOFF     0x0020u  /* bit 5 */
#define C28X_PLLSTS_MCLKOFF    0x0040u  /* bit 6: missing clock detect disabled */
#define C28X_PLLSTS_DIVSEL_SHIFT 7u     /* bits 8:7: 0,1 = /4, 2 = /2, 3 = /1 */
#define C28X_PLLSTS_DIVSEL_MASK  0x0180u
#define C28X_PLLSTS_DIVSEL_DIV2  0x0100u
#define C28X_PLLCR_DIV_MASK    0x000Fu  /* bits 3:0: PLL multiplier 0..10 */

#define C28X_PCLKCR0_ECANAENCLK 0x4000u /* bit 14 */
#define C28X_PCLKCR3_CPUTIMER0ENCLK 0x0100u /* bit 8 */
#define C28X_PCLKCR3_GPIOINENCLK    0x2000u /* bit 13 */

#define C28X_SCSR_WDOVERRIDE   0x0001u  /* bit 0: write 1 to lock the WDDIS bit */
#define C28X_SCSR_WDENINT      0x0002u  /* bit 1: 0 = watchdog resets the device */
#define C28X_WDCR_WDPS_MASK    0x0007u  /* bits 2:0: prescaler, 000/001 = /1 */
#define C28X_WDCR_WDCHK        0x0028u  /* bits 5:3 must be written as 101 */
#define C28X_WDCR_WDCHK_MASK   0x0038u
#define C28X_WDCR_WDDIS        0x0040u  /* bit 6: 1 = disabled */
#define C28X_WDCR_WDFLAG       0x0080u  /* bit 7: last reset by the watchdog; write 1 to clear */
#define C28X_WDKEY_ARM         0x0055u
#define C28X_WDKEY_CONFIRM     0x00AAu

/* ------------------------------------------------------ CPU timer 0 0x0C00 */
typedef struct {
    uint32_t TIM;         /* 0x0C00 counter (counts down) */
    uint32_t PRD;         /* 0x0C02 period: the counter reloads PRD, period = PRD+1 cycles */
    uint16_t TCR;         /* 0x0C04 control */
    uint16_t rsvd1;       /* 0x0C05 */
    uint16_t TPR;         /* 0x0C06 prescale low (TDDR 7:0, PSC 15:8) */
    uint16_t TPRH;        /* 0x0C07 prescale high */
} c28x_cputimer_regs_t;

#define C28X_TCR_TSS   0x0010u  /* bit 4: 1 = stopped */
#define C28X_TCR_TRB   0x0020u  /* bit 5: write 1 to reload TIM and the prescaler */
#define C28X_TCR_TIE   0x4000u  /* bit 14: interrupt enable */
#define C28X_TCR_TIF   0x8000u  /* bit 15: interrupt flag; write 1 to clear */

/* ----------------------------------------------------- PIE control 0x0CE0 */
typedef struct {
    uint16_t IER;
    uint16_t IFR;
} c28x_pie_group_t;

typedef struct {
    uint16_t PIECTRL;            /* 0x0CE0 bit 0 ENPIE */
    uint16_t PIEACK;             /* 0x0CE1 bit n-1 = group n; write 1 to acknowledge */
    c28x_pie_group_t group[12];  /* 0x0CE2.. PIEIERx / PIEIFRx */
    uint16_t rsvd[6];            /* 0x0CFA..0x0CFF */
} c28x_pie_ctrl_regs_t;

#define C28X_PIECTRL_ENPIE   0x0001u
#define C28X_PIEACK_GROUP1   0x0001u
#define C28X_PIEIER1_TINT0   0x0040u   /* INT1.7 */
#define C28X_CPU_IER_INT1    0x0001u

/* ------------------------------------------------------ PIE vectors 0x0D00 */
/* Interrupt service routines: TI's __interrupt keyword on the device (context
 * save and IRET), a plain function in the register-model build. */
#if defined(__TMS320C28XX__)
#define C28X_INTERRUPT __interrupt
#else
#define C28X_INTERRUPT
#endif
typedef C28X_INTERRUPT void (*c28x_isr_t)(void);
#define C28X_PIE_VECTORS      128u
/* Vector index = (address - 0x0D00) / 2. INT1.7 (TINT0) is at 0x0D4C. */
#define C28X_PIE_VECT_TINT0   0x26u
/* Indices 0x0D..0x3F: INT13, INT14, DLOGINT, RTOSINT, EMUINT, NMI, ILLEGAL,
 * USER1..12; 0x20 onward are the 96 PIE peripheral vectors INT1.1..INT12.8. */
#define C28X_PIE_VECT_FIRST_CPU 0x0Du
typedef struct {
    c28x_isr_t vector[C28X_PIE_VECTORS];
} c28x_pie_vect_t;

/* ------------------------------------------------------------ eCAN-A 0x6000 */
typedef struct {
    uint32_t CANME;    /* 0x00 mailbox enable */
    uint32_t CANMD;    /* 0x02 mailbox direction, 1 = receive */
    uint32_t CANTRS;   /* 0x04 transmit request set (write 1 to set) */
    uint32_t CANTRR;   /* 0x06 transmit request reset (write 1 to set) */
    uint32_t CANTA;    /* 0x08 transmission acknowledge (write 1 to clear) */
    uint32_t CANAA;    /* 0x0A abort acknowledge (write 1 to clear) */
    uint32_t CANRMP;   /* 0x0C receive message pending (write 1 to clear) */
    uint32_t CANRML;   /* 0x0E receive message lost (cleared with RMP) */
    uint32_t CANRFP;   /* 0x10 remote frame pending */
    uint32_t CANGAM;   /* 0x12 global acceptance mask */
    uint32_t CANMC;    /* 0x14 master control (EALLOW) */
    uint32_t CANBTC;   /* 0x16 bit timing (EALLOW, only while CCE = 1) */
    uint32_t CANES;    /* 0x18 error and status */
    uint32_t CANTEC;   /* 0x1A transmit error counter */
    uint32_t CANREC;   /* 0x1C receive error counter */
    uint32_t CANGIF0;  /* 0x1E global interrupt flag 0 */
    uint32_t CANGIM;   /* 0x20 global interrupt mask (EALLOW) */
    uint32_t CANGIF1;  /* 0x22 global interrupt flag 1 */
    uint32_t CANMIM;   /* 0x24 mailbox interrupt mask (EALLOW) */
    uint32_t CANMIL;   /* 0x26 mailbox interrupt level */
    uint32_t CANOPC;   /* 0x28 overwrite protection */
    uint32_t CANTIOC;  /* 0x2A TX pin control (EALLOW) */
    uint32_t CANRIOC;  /* 0x2C RX pin control (EALLOW) */
    uint32_t CANTSC;   /* 0x2E time stamp counter */
    uint32_t CANTOC;   /* 0x30 time-out control */
    uint32_t CANTOS;   /* 0x32 time-out status */
} c28x_ecan_regs_t;

/* CANMC: MBNR 4:0, STM 6, CDR 8, WUBA 9, PDR 11, TCC 14, MBCC 15 are not used. */
#define C28X_CANMC_SRES   ((uint32_t)0x00000020UL)  /* bit 5: software reset */
#define C28X_CANMC_ABO    ((uint32_t)0x00000080UL)  /* bit 7: automatic bus-on after bus-off */
#define C28X_CANMC_DBO    ((uint32_t)0x00000400UL)  /* bit 10: 0 = data byte 0 in MDL[31:24] */
#define C28X_CANMC_CCR    ((uint32_t)0x00001000UL)  /* bit 12: change configuration request */
#define C28X_CANMC_SCB    ((uint32_t)0x00002000UL)  /* bit 13: eCAN mode (32 mailboxes) */
#define C28X_CANMC_SUSP   ((uint32_t)0x00010000UL)  /* bit 16: 1 = free run under emulation halt */

/* CANBTC: TSEG2REG 2:0, TSEG1REG 6:3, SAM 7, SJWREG 9:8, BRPREG 23:16. */
#define C28X_CANBTC_TSEG2_SHIFT 0u
#define C28X_CANBTC_TSEG1_SHIFT 3u
#define C28X_CANBTC_SJW_SHIFT   8u
#define C28X_CANBTC_BRP_SHIFT   16u

/* CANES: TM 0, RM 1, PDA 3, SMA 5 and the error flags ACKE 19 .. FE 24 are not used. */
#define C28X_CANES_CCE   ((uint32_t)0x00000010UL)   /* bit 4: configuration change enabled */
#define C28X_CANES_EW    ((uint32_t)0x00010000UL)   /* bit 16: warning level (96) */
#define C28X_CANES_EP    ((uint32_t)0x00020000UL)   /* bit 17: error passive */
#define C28X_CANES_BO    ((uint32_t)0x00040000UL)   /* bit 18: bus-off */

#define C28X_CANTIOC_TXFUNC ((uint32_t)0x00000008UL) /* bit 3: pin is CANTX */
#define C28X_CANRIOC_RXFUNC ((uint32_t)0x00000008UL) /* bit 3: pin is CANRX */

/* ---------------------------------------------------- eCAN-A mailboxes 0x6100 */
typedef struct {
    uint32_t MSGID;    /* IDE 31, AME 30, AAM 29, ID 28:0 (standard ID in 28:18) */
    uint32_t MSGCTRL;  /* DLC 3:0, RTR 4, TPL 12:8 */
    uint32_t MDL;      /* data bytes 0..3 (byte 0 in 31:24 with DBO = 0) */
    uint32_t MDH;      /* data bytes 4..7 (byte 4 in 31:24 with DBO = 0) */
} c28x_ecan_mbox_t;

#define C28X_ECAN_MBOXES 32u
typedef struct {
    c28x_ecan_mbox_t mbox[C28X_ECAN_MBOXES];
} c28x_ecan_mboxes_t;

/* MSGID.IDE (31) and MSGID.AME (30) stay 0: standard IDs, no acceptance mask. */
#define C28X_MSGID_STD_SHIFT  18u
#define C28X_MSGID_STD_MASK   ((uint32_t)0x7FFUL)
#define C28X_MSGCTRL_DLC_MASK ((uint32_t)0x0000000FUL)
#define C28X_MSGCTRL_TPL_SHIFT 8u

/* ----------------------------------------------------------- GPIO 0x6F80 */
typedef struct {
    uint32_t GPACTRL;   /* 0x00 */
    uint32_t GPAQSEL1;  /* 0x02 */
    uint32_t GPAQSEL2;  /* 0x04 */
    uint32_t GPAMUX1;   /* 0x06 GPIO0..15, 2 bits each */
    uint32_t GPAMUX2;   /* 0x08 GPIO16..31 */
    uint32_t GPADIR;    /* 0x0A 1 = output */
    uint32_t GPAPUD;    /* 0x0C 1 = pull-up disabled */
    uint32_t rsvd1;     /* 0x0E */
    uint32_t GPBCTRL;   /* 0x10 */
    uint32_t GPBQSEL1;  /* 0x12 */
    uint32_t GPBQSEL2;  /* 0x14 */
    uint32_t GPBMUX1;   /* 0x16 GPIO32..47 */
    uint32_t GPBMUX2;   /* 0x18 GPIO48..63 */
    uint32_t GPBDIR;    /* 0x1A */
    uint32_t GPBPUD;    /* 0x1C */
    uint16_t rsvd2[8];  /* 0x1E..0x25 */
    uint32_t GPCMUX1;   /* 0x26 */
    uint32_t GPCMUX2;   /* 0x28 */
    uint32_t GPCDIR;    /* 0x2A */
    uint32_t GPCPUD;    /* 0x2C */
} c28x_gpio_ctrl_regs_t;

typedef struct {
    uint32_t GPADAT;    /* 0x6FC0 */
    uint32_t GPASET;    /* write 1 to set */
    uint32_t GPACLEAR;  /* write 1 to clear */
    uint32_t GPATOGGLE;
    uint32_t GPBDAT;    /* 0x6FC8 */
    uint32_t GPBSET;
    uint32_t GPBCLEAR;
    uint32_t GPBTOGGLE;
} c28x_gpio_data_regs_t;

/* Layout checks (sizes in uint16_t units, so they hold on the C28x and the host). */
#define C28X_LAYOUT_CHECK(name, cond) typedef char c28x_layout_##name[(cond) ? 1 : -1]
C28X_LAYOUT_CHECK(sysctrl, sizeof(c28x_sysctrl_regs_t) == 0x20u * sizeof(uint16_t));
C28X_LAYOUT_CHECK(timer, sizeof(c28x_cputimer_regs_t) == 8u * sizeof(uint16_t));
C28X_LAYOUT_CHECK(pie, sizeof(c28x_pie_ctrl_regs_t) == 0x20u * sizeof(uint16_t));
C28X_LAYOUT_CHECK(ecan, sizeof(c28x_ecan_regs_t) == 0x34u * sizeof(uint16_t));
C28X_LAYOUT_CHECK(mbox, sizeof(c28x_ecan_mboxes_t) == 0x100u * sizeof(uint16_t));
C28X_LAYOUT_CHECK(gpioc, sizeof(c28x_gpio_ctrl_regs_t) == 0x2Eu * sizeof(uint16_t));
C28X_LAYOUT_CHECK(gpiod, sizeof(c28x_gpio_data_regs_t) == 0x10u * sizeof(uint16_t));

#ifdef __cplusplus
}
#endif

#endif /* C28X_REGS_H */
