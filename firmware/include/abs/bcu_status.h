/*
 * The BCU's status and fault words (BCU_STATUS.status_word, .fault_word) and
 * the wheel modes of BCU_STATUS.wheel_modes: what the BCU reports, shared by
 * the BCU core (bcu*.c), the protections (protections.c), the targets' glue
 * and the harness. docs/safety.md says when each bit is set.
 */
#ifndef ABS_BCU_STATUS_H
#define ABS_BCU_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* Status word bits (BCU_STATUS.status_word). */
#define ABS_STATUS_CONFIG_OK   0x0001u /* parameters accepted by abs_bcu_init */
#define ABS_STATUS_BRAKING     0x0002u /* brake demand present */
#define ABS_STATUS_ANTISKID    0x0004u /* at least one channel in slip control */
#define ABS_STATUS_LOWSPEED    0x0008u /* at least one channel handed over to pressure control */
#define ABS_STATUS_DEGRADED    0x0010u /* at least one channel in a degraded mode */
#define ABS_STATUS_TOUCHDOWN   0x0020u /* touchdown protection holds a wheel released (not spun up) */
#define ABS_STATUS_LOCK_RELEASE 0x0040u /* locked-wheel protection holds a wheel released */
#define ABS_STATUS_REF_ESCALATED 0x0080u /* the fixed slip reference was abandoned for the automatic
                                          * one: the runway is slicker than declared (P7) */
#define ABS_STATUS_MANUAL      0x0100u /* at least one channel in MANUAL: anti-skid inoperative, the
                                        * EMAC follows the pedal (reported as DEGRADED in wheel_modes) */
#define ABS_STATUS_CAUTION     0x0200u /* the cockpit caution is lit (latched for the landing; its
                                        * conditions stay in the frame's fault word) */
#define ABS_STATUS_DEMAND_LATE 0x0400u /* the pilot demand frames come, but late: the BCU_CMD stamp
                                        * they echo is older than a heartbeat and 20 periods
                                        * (DEMAND_TIMEOUT in the fault word; anti-skid goes on) */
#define ABS_STATUS_OVERRUN     0x0800u /* the BCU's period task ran past its period since the last
                                        * status frame, as the HAL counted it (hal_time_take_overruns:
                                        * on the F28335 the next tick came before the task ended;
                                        * abs_bcu_report_overruns);
                                        * a maintenance report, no caution (docs/safety.md section 5) */

/* Fault word bits (BCU_STATUS.fault_word); bits marked "latched" stay set until
 * the next status frame has reported them. */
#define ABS_FAULT_RDU_TIMEOUT    0x0001u /* no valid wheel/ground speed frame for sensor_timeout periods */
#define ABS_FAULT_FB_TIMEOUT     0x0002u /* no valid pressure feedback for fb_timeout periods (any EMAC) */
#define ABS_FAULT_DEMAND_TIMEOUT 0x0004u /* no fresh pilot demand: none for demand_timeout periods
                                          * (every channel MANUAL), or the frames are late
                                          * (ABS_STATUS_DEMAND_LATE) */
#define ABS_FAULT_BAD_FRAME      0x0008u /* latched: a frame failed ID/DLC/CRC/range checks */
#define ABS_FAULT_COUNTER        0x0010u /* latched: an alive counter repeated or jumped */
#define ABS_FAULT_NONFINITE      0x0020u /* latched: a law produced NaN/Inf; channel reset, command held */
#define ABS_FAULT_CONFIG         0x0040u /* parameters refused: the built-in set brakes (abs_bcu_init) */
#define ABS_FAULT_EMAC           0x0080u /* an EMAC reports a fault */
/* protections.h, docs/safety.md */
#define ABS_FAULT_WHEEL_SENSOR   0x0100u /* a wheel speed failed a range, rate or cross check: channel DEGRADED */
#define ABS_FAULT_GROUND_SENSOR  0x0200u /* the ground speed failed a range, rate or cross check: all DEGRADED */
#define ABS_FAULT_PRESSURE_SENSOR 0x0400u /* a pressure failed a range or rate check: pressure loop open */
#define ABS_FAULT_LOCKED_WHEEL   0x0800u /* latched: locked-wheel protection released a wheel */
#define ABS_FAULT_ACTUATOR       0x1000u /* an EMAC does not follow x_2d at its screw's speed, or its motor is held short */
#define ABS_FAULT_RESTART        0x2000u /* latched: the BCU (re)started since the last status frame */
#define ABS_FAULT_INPUT_GAP      0x4000u /* a wheel/ground speed or pressure stream paused for more than
                                          * gap_hold_periods, short of its time-out: pressure held (P8) */
#define ABS_FAULT_LATENCY        0x8000u /* a bank's round trip (a BCU_CMD out, an EMAC_FB echoing its
                                          * stamp in) took longer than 8 periods: its channels DEGRADED */

typedef enum {
    ABS_WHEEL_OFF = 0,
    ABS_WHEEL_ANTISKID = 1,
    ABS_WHEEL_LOWSPEED = 2,
    ABS_WHEEL_DEGRADED = 3,  /* degraded anti-skid: pair control on the partner wheel */
    ABS_WHEEL_MANUAL = 4     /* anti-skid inoperative: the EMAC follows the pedal itself (BCU_CMD's
                              * follow-pedal bit), the BCU only releases a locked wheel it still
                              * sees; 3 (DEGRADED) in BCU_STATUS.wheel_modes, with ABS_STATUS_MANUAL */
} abs_wheel_mode_t;

/* The faults that assert the BCU fault output (abs_bcu_fault_output in bcu.h,
 * docs/safety.md "Fault output"), with a refused configuration and a channel
 * in DEGRADED. */
#define ABS_FAULT_CAUTION_MASK (ABS_FAULT_CONFIG | ABS_FAULT_RDU_TIMEOUT | ABS_FAULT_FB_TIMEOUT | \
                                ABS_FAULT_DEMAND_TIMEOUT | ABS_FAULT_NONFINITE | ABS_FAULT_EMAC | \
                                ABS_FAULT_WHEEL_SENSOR | ABS_FAULT_GROUND_SENSOR | \
                                ABS_FAULT_PRESSURE_SENSOR | ABS_FAULT_ACTUATOR | ABS_FAULT_LATENCY)

#ifdef __cplusplus
}
#endif

#endif /* ABS_BCU_STATUS_H */
