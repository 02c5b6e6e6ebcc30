/*
 * The BCU message set. The schema is docs/abs.dbc; this header and
 * src/messages.c implement it by shifts and masks (no struct memcpy, no
 * assumption of 8-bit char: each payload byte is held in a uint_least8_t,
 * which is 16 bits wide on the C28x, and masked with 0xFF).
 *
 * Every frame carries E2E protection in the style of AUTOSAR profile 11:
 *   byte 0        CRC-8 SAE J1850 over (CAN ID low byte, CAN ID high byte, bytes 1..dlc-1)
 *   byte 1 [3:0]  4-bit alive counter, +1 (mod 16) per transmission
 * Multi-byte signals are little-endian (Intel byte order in the DBC).
 *
 * Resolutions (raw * factor = physical):
 *   wheel speed    uint16 * 0.01 rad/s   valid 0 .. 600 rad/s
 *   ground speed   uint16 * 0.01 m/s     valid 0 .. 150 m/s
 *   pressure       uint16 * 200 Pa       valid 0 .. 12.0 MPa   (feedback and demand)
 *   motor speed    int16  * 0.05 rad/s   valid -1500 .. +1500 rad/s
 */
#ifndef ABS_MESSAGES_H
#define ABS_MESSAGES_H

#include <stdint.h>
#include <stdbool.h>
#include "abs/can_frame.h"   /* abs_can_frame_t, abs_msg_status_t, the pack helpers */
#include "abs/e2e.h"         /* CRC-8, frame seal/check, alive-counter supervision */

#ifdef __cplusplus
extern "C" {
#endif

/* CAN 2.0A identifiers (lower = higher priority: commands win arbitration). */
#define ABS_ID_BCU_CMD_A      0x0A0u /* BCU -> EMAC 0,1   1 kHz or event-triggered, DLC 7 */
#define ABS_ID_BCU_CMD_B      0x0A1u /* BCU -> EMAC 2,3   (4-wheel aircraft only)          */
#define ABS_ID_RDU_SENSOR_A   0x100u /* RDU -> BCU  wheels 0,1 + ground speed, 1 kHz, DLC 8 */
#define ABS_ID_RDU_SENSOR_B   0x101u /* RDU -> BCU  wheels 2,3 + ground speed              */
#define ABS_ID_EMAC_FB_BASE   0x110u /* EMAC i -> BCU at 0x110 + i, pressure, 1 kHz, DLC 5   */
#define ABS_ID_PILOT_DEMAND   0x180u /* cockpit -> BCU brake demand, 100 Hz, DLC 4          */
#define ABS_ID_BCU_STATUS     0x200u /* BCU -> all  status and faults, 100 Hz, DLC 8         */

#define ABS_MAX_WHEELS 4u

#define ABS_DLC_BCU_CMD      7u
#define ABS_DLC_RDU_SENSOR   8u
#define ABS_DLC_EMAC_FB      5u
#define ABS_DLC_PILOT_DEMAND 5u
#define ABS_DLC_BCU_STATUS   8u

/* RDU_SENSOR_A/B: two wheel speeds and the ground speed, each with the RDU's
 * verdict on its sensor: a signal the RDU flags invalid (a sensor it has lost)
 * is sent as 0 in a frame that stays alive, and its value is not to be used. */
typedef struct {
    float wheel_speed_radps[2];
    float ground_speed_mps;
    bool  weight_on_wheels;
    bool  wheel_invalid[2];  /* b1[5], b1[6] */
    bool  ground_invalid;    /* b1[7] */
} abs_rdu_sensor_t;

/* EMAC_FB_i: measured brake pressure (clamp force / area) of EMAC i. */
typedef struct {
    float pressure_pa;
    bool  emac_fault;        /* EMAC reports an internal fault */
    bool  emac_saturated;    /* motor at its speed or stroke limit */
    uint16_t cmd_stamp;      /* the stamp (0..255) of the last BCU_CMD frame of this EMAC's
                              * bank that it applied: the BCU measures the round trip with it */
} abs_emac_fb_t;

/* PILOT_DEMAND: pedal brake demand expressed as a pressure, with the stamp of
 * the last BCU_CMD the cockpit heard: the BCU measures the demand's age by it. */
typedef struct {
    float demand_pa;
    bool  parking;           /* parking brake set (no anti-skid) */
    bool  echo_valid;        /* the cockpit has heard a BCU_CMD (cmd_echo holds its stamp) */
    uint16_t cmd_echo;       /* the Stamp of the last BCU_CMD_A/B the cockpit heard (0..255) */
} abs_pilot_demand_t;

/* BCU_CMD_A/B: motor-speed commands for two EMACs. */
typedef struct {
    float motor_speed_radps[2];
    uint16_t echo;           /* 4-bit alive counter of the RDU_SENSOR frame this answers */
    uint16_t stamp;          /* the BCU's period count mod 256 when sent (echoed in EMAC_FB) */
} abs_bcu_cmd_t;

/* BCU_STATUS. */
typedef struct {
    uint16_t status_word;    /* ABS_STATUS_* bits, see bcu_status.h */
    uint16_t fault_word;     /* ABS_FAULT_* bits, see bcu_status.h */
    uint16_t wheel_modes;    /* 2 bits per wheel (wheel 0 in bits 1:0) */
    uint16_t bus_errors;     /* saturating count 0..255 of rejected frames and bus-off events */
    uint16_t follow_pedal;   /* bit k: EMAC k drives its pressure toward the pedal demand it hears
                              * itself, never above it, and ignores its BCU_CMD motor speed
                              * (the channel is MANUAL, docs/safety.md "Modes") */
} abs_bcu_status_t;

/*
 * Encoders fill *f completely (id, dlc, data, counter and CRC). counter is
 * taken mod 16. A NaN/Inf or out-of-range signal returns ABS_MSG_ERR_RANGE and
 * leaves *f untouched: no NaN ever reaches a frame.
 * bank selects A (0) or B (1) for the two-wheel-pair messages; index is the EMAC.
 */
abs_msg_status_t abs_encode_rdu_sensor(const abs_rdu_sensor_t *m, uint16_t bank, uint16_t counter, abs_can_frame_t *f);
abs_msg_status_t abs_encode_emac_fb(const abs_emac_fb_t *m, uint16_t index, uint16_t counter, abs_can_frame_t *f);
abs_msg_status_t abs_encode_pilot_demand(const abs_pilot_demand_t *m, uint16_t counter, abs_can_frame_t *f);
abs_msg_status_t abs_encode_bcu_cmd(const abs_bcu_cmd_t *m, uint16_t bank, uint16_t counter, abs_can_frame_t *f);
abs_msg_status_t abs_encode_bcu_status(const abs_bcu_status_t *m, uint16_t counter, abs_can_frame_t *f);

/*
 * Decoders check, in this order: ID, DLC, CRC, range. On success they fill *m
 * and *counter (0..15). Counter continuity is checked separately (abs_e2e_rx_*),
 * because only the receiver knows the previous value.
 */
abs_msg_status_t abs_decode_rdu_sensor(const abs_can_frame_t *f, uint16_t bank, abs_rdu_sensor_t *m, uint16_t *counter);
abs_msg_status_t abs_decode_emac_fb(const abs_can_frame_t *f, uint16_t index, abs_emac_fb_t *m, uint16_t *counter);
abs_msg_status_t abs_decode_pilot_demand(const abs_can_frame_t *f, abs_pilot_demand_t *m, uint16_t *counter);
abs_msg_status_t abs_decode_bcu_cmd(const abs_can_frame_t *f, uint16_t bank, abs_bcu_cmd_t *m, uint16_t *counter);
abs_msg_status_t abs_decode_bcu_status(const abs_can_frame_t *f, abs_bcu_status_t *m, uint16_t *counter);

#ifdef __cplusplus
}
#endif

#endif /* ABS_MESSAGES_H */
