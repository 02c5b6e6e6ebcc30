/*
 * The BCU core: what runs every BCU period on the DSP, in the Linux BCU process
 * and inside abs-sim. It owns up to four wheel channels (one EMAC each), receives
 * bus frames, runs the selected control law, decides per channel with the ETM
 * whether the command goes out, and produces the frames to transmit.
 *
 * Per channel, every period:
 *   mode    OFF (no demand) | ANTISKID | LOWSPEED (hand-over) | DEGRADED
 *   slip    lambda = (V - R_g w) / max(V, v_min)                    eq. (5)
 *   model   f_1, g_1, g_2 from the nominal model (SPEC section 3)
 *   slip law      -> x_2d, clamped to [0, min(P_max, demand)]     (demand = upper bound)
 *   pressure law  -> u = w_m, clamped to +-u_max
 *   ETM           -> transmit or hold
 *
 * The task holds no globals and no function-static state: everything lives in
 * abs_bcu_t, which the caller allocates (statically on the DSP).
 */
#ifndef ABS_BCU_H
#define ABS_BCU_H

#include <stdint.h>
#include <stdbool.h>
#include "abs/messages.h"
#include "abs/bcu_status.h"
#include "abs/tyre_nominal.h"
#include "abs/slip_blf.h"
#include "abs/pressure_csmc.h"
#include "abs/comparison_laws.h"
#include "abs/etm.h"
#include "abs/protections.h"
#include "abs/slip_reference.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The seven compositions of the paper's Section 4. */
typedef enum {
    ABS_ALG_PID = 0,   /* PID slip -> pressure, P pressure servo */
    ABS_ALG_QLF,       /* QLF backstepping, both loops */
    ABS_ALG_BLF,       /* BLF slip loop + PI pressure loop */
    ABS_ALG_BSMC,      /* BLF + conventional SMC (sign switching) */
    ABS_ALG_NSMC,      /* BLF + CSMC, time-triggered */
    ABS_ALG_NSMCF,     /* NSMC + fixed-threshold ETM */
    ABS_ALG_NSMCR,     /* NSMC + relative-threshold ETM */
    ABS_ALG_COUNT
} abs_algorithm_t;

/* The BCU's own nominal model of the aircraft (it never sees the plant's). */
typedef struct {
    float mass_kg;
    float g_mps2;
    float rho;              /* air density (kg/m^3) */
    float cy;               /* lift coefficient and area */
    float sy_m2;
    float cx;               /* drag coefficient and area */
    float sx_m2;
    float a_m;              /* main / nose gear to CG */
    float b_m;
    float hc_m;             /* CG height */
    float wheel_radius_m;
    float wheel_inertia;    /* kg m^2 */
    float wheel_damping;    /* N m s */
    float kb;               /* brake torque per pressure (N m / Pa) */
    float cb;               /* pressure per screw travel (Pa / m) */
    float l0;               /* screw lead (m / rev) */
    abs_tyre_params_t tyre; /* nominal runway */
} abs_bcu_model_t;

typedef struct {
    abs_algorithm_t algorithm;
    uint16_t n_wheels;          /* 1..4 */
    abs_bcu_model_t model;
    float lambda_d;             /* desired slip */
    float lambda_p;             /* slip constraint; k_b = lambda_p - lambda_d */
    float onset_time_s;         /* reference ramp from measured slip to lambda_d */
    float v_min_mps;            /* floor of V in slip and model (division guard) */
    float handover_speed_mps;   /* below: LOWSPEED, pressure control toward demand */
    float handover_hyst_mps;    /* back to ANTISKID above handover + hyst */
    float handover_rate_pa_s;   /* ramp rate of x_2d toward demand in LOWSPEED */
    float min_demand_pa;        /* below: OFF */
    float p_max_pa;             /* pressure limit */
    float u_max_radps;          /* motor-speed command limit */
    float degraded_pressure_pa; /* pressure limit without wheel-speed data */
    float ax_tau_s;             /* filter of the measured deceleration */
    bool  lambda_auto;          /* lambda_d = "auto": slip_reference.h finds the peak; lambda_d,
                                   lambda_p and the nominal tyre are then not used */
    abs_slipref_params_t slipref; /* wheel and brake fields are copied from model by init */
    bool  escalate_reference;   /* fixed reference (P7): abandon it for the automatic one, for the
                                   rest of the landing, at the first locked-wheel release or when
                                   d1_hat has sat at its bound for escalate_d1_s */
    float escalate_d1_s;
    bool  f1_at_reference;      /* evaluate the nominal friction term of f_1 at lambda_ref
                                   instead of the measured lambda (docs/control-law.md, section 4) */
    abs_slip_blf_params_t blf;
    abs_slip_qlf_params_t qlf;
    abs_csmc_params_t csmc;     /* g2 and u_max are derived by init */
    abs_pressure_bs_params_t bs;
    abs_pressure_pi_params_t pi;
    abs_pressure_pi_params_t pid_servo;
    abs_pressure_smc_params_t smc;
    abs_pid_params_t pid;
    abs_etm_params_t etm;       /* mode is set from the algorithm by init */
    uint16_t sensor_timeout_periods;
    uint16_t fb_timeout_periods;
    uint16_t demand_timeout_periods;
    uint16_t status_every_periods;
    uint16_t counter_max_delta; /* alive-counter advance accepted without error */
    uint16_t counter_max_jump;  /* largest advance accepted at all (frames lost between); a larger
                                 * one is an old or foreign frame: rejected, counter re-synchronised */
    uint16_t gap_hold_periods;  /* inputs older than this (but not yet timed out) hold the
                                 * brake pressure: laws frozen, screw still (a short gap) */
    abs_prot_params_t prot;     /* touchdown, locked wheel, plausibility (protections.h) */
} abs_bcu_params_t;

/* Per-channel signals for logging (e_1, e_2, x_2d, d1_hat, d2_hat, ...). */
typedef struct {
    abs_wheel_mode_t mode;
    float lambda;
    float lambda_ref;
    float e1;
    float z;
    float x2d_pa;
    float e2_pa;
    float f1;
    float g1;
    float u_radps;          /* computed command u(t) */
    float u_sent_radps;     /* held command u(t_j), what the EMAC has */
    float d1_hat;
    float d2_hat;
    bool  triggered;        /* this period's value was transmitted */
} abs_bcu_channel_signals_t;

typedef struct {
    abs_slip_blf_t blf;
    abs_slip_qlf_t qlf;
    abs_csmc_t csmc;
    abs_pressure_bs_t bs;
    abs_pressure_pi_t pi;
    abs_pressure_pi_t servo;   /* P servo of the PID composition */
    abs_pressure_smc_t smc;
    abs_pid_t pid;
    abs_etm_t etm;
    abs_slipref_t slipref;
    float lambda_start;
    float onset_elapsed_s;
    float x2d_prev_pa;
    float p_est_pa;         /* the measured pressure, or, while feedback is lost, the last
                             * one advanced by g2 times the command the EMAC holds */
    float d1_pinned_s;      /* how long the BLF's d1_hat has sat at its bound (fixed reference, P7) */
    bool  follow_pedal;     /* MANUAL and no release: BCU_STATUS tells the EMAC to follow the pedal */
    bool  follow_sent;      /* the follow_pedal bit of the last BCU_STATUS (a change sends one at once) */
    bool  holding;          /* on the way to MANUAL, the last slip-controlled pressure held (DEGRADED) */
    uint16_t hold_left;     /* periods of that hold left */
    float mu_nom_at;        /* the slip the nominal friction was last evaluated at, and its value */
    float mu_nom;
    float resp_anchor_pa;   /* pressure response check: the reading when the apply stretch began */
    float resp_expect_pa;   /* the rise g2 * w_held * dt the screw has driven since then */
    bool  resp_bad;         /* the reading did not follow the screw: not trusted until it meets
                             * the estimate again (docs/safety.md) */
    float frz_last_pa;      /* stuck pressure check: the last reading, */
    float frz_drive_pa;     /* the net change g2 w_held dt the screw has driven while it repeated */
    float frz_change_pa;    /* and the same signed (what the pressure did meanwhile), from
                             * the pressure the loop closed on when the run began */
    bool  frz_stuck;        /* the reading repeats bit for bit while the screw moves: not
                             * trusted, and not drawn to, until it changes (docs/safety.md) */
    float scr_w_radps;      /* screw model: the EMAC's motor speed (its lag on the command), */
    float scr_p_pa;         /* the pressure c_b x it drives, corrected on ABS_SCREW_TAU_S by the reading, */
    float scr_e_pa;         /* and the reading less it, smoothed (the innovation) */
    float scr_cu_hi;        /* the innovation's one-sided sums past ABS_SCREW_ANCHOR_PA (a CUSUM, Pa s) */
    float scr_cu_lo;
    float scr_o_pa;         /* the model open loop since the innovation was last within ABS_SCREW_ANCHOR_PA */
    bool  scr_on;           /* the model runs (the EMAC follows BCU_CMD, not saturated) */
    uint16_t scr_settle;    /* periods left in which the model is held on the reading */
    float scr_cmd_radps;    /* last period's command: the one that drove the pressure this
                             * period's reading shows (it comes back a period later) */
    bool  scr_bad;          /* the innovation left its allowance: the reading is not the
                             * screw's pressure (docs/safety.md) */
    uint16_t scr_agree;     /* periods a condemned reading has met the open-loop estimate */
    float scr_lo_pa;        /* and the least and the most that estimate was meanwhile: the */
    float scr_hi_pa;        /* screw must have moved for the reading to show it follows */
    abs_bcu_channel_signals_t sig;
} abs_bcu_channel_t;

/* Latest accepted inputs and their supervision. */
typedef struct {
    float wheel_speed_radps[ABS_MAX_WHEELS];
    float ground_speed_mps;
    bool  weight_on_wheels;
    float pressure_pa[ABS_MAX_WHEELS];
    bool  emac_fault[ABS_MAX_WHEELS];
    bool  emac_saturated[ABS_MAX_WHEELS]; /* the EMAC's motor is at a speed or stroke limit */
    bool  wheel_invalid[ABS_MAX_WHEELS];  /* the RDU flags the wheel's speed invalid (its last frame) */
    bool  ground_invalid[2];              /* ... the ground speed, per bank */
    float demand_pa;
    uint16_t age_rdu[2];             /* periods since last valid frame, per bank */
    uint16_t age_fb[ABS_MAX_WHEELS];
    uint16_t age_demand;
    uint16_t demand_age_stamp;       /* the last demand's age by its echoed command stamp
                                      * (periods; 0xFFFF: the cockpit echoed none) */
    bool  seen_rdu[2];
    bool  seen_fb[ABS_MAX_WHEELS];
    bool  seen_demand;
    uint16_t rdu_counter_a;          /* echoed in BCU_CMD */
    abs_e2e_rx_t e2e_rdu[2];
    abs_e2e_rx_t e2e_fb[ABS_MAX_WHEELS];
    abs_e2e_rx_t e2e_demand;
} abs_bcu_inputs_t;

typedef struct {
    uint32_t frames_ok;
    uint32_t rejected_id;      /* frames with an ID the BCU does not receive */
    uint32_t rejected_dlc;
    uint32_t rejected_crc;
    uint32_t rejected_range;
    uint32_t counter_repeat;   /* stale frames (rejected) */
    uint32_t counter_jump;     /* lost frames (data accepted, fault latched) */
    uint32_t cmd_frames_sent;  /* BCU_CMD frames, both banks */
    uint32_t periods;
    uint32_t overruns;         /* period tasks that ran past their period (the HAL's count) */
} abs_bcu_counters_t;

/* Round trip of one bank's commands (docs/safety.md): every BCU_CMD carries
 * the BCU's period count mod 256 (its stamp) and every EMAC_FB echoes the
 * stamp of the last command its EMAC applied. */
typedef struct {
    uint16_t wait_since;       /* stamp of the oldest command not yet answered */
    bool     waiting;          /* a command is out and no echo at or after it came back */
    uint16_t echo_prev;        /* the stamp the bank's EMAC_FB last echoed (0xFFFF: none yet) */
    bool     late;             /* the last round trip took longer than ABS_LATENCY_MAX_PERIODS,
                                * or pressure frames come in without answering in that time */
    uint16_t fb_live;          /* periods the bank's pressure frames have come without a gap
                                * (none missing for more than gap_hold_periods) */
} abs_bcu_rtt_t;

typedef struct {
    abs_bcu_params_t p;
    bool config_ok;
    float g2;                  /* c_b L_0 / (2 pi) */
    abs_tyre_t tyre;           /* nominal runway with its peak, derived once */
    abs_bcu_channel_t ch[ABS_MAX_WHEELS];
    abs_bcu_inputs_t in;
    abs_bcu_counters_t cnt;
    float v_prev_mps;
    float v_est_mps;           /* ground speed, or without one the wheels' estimate (P5) */
    float decel_hold_mps2;     /* deceleration measured while the ground speed was good */
    float decel_gap_mps2;      /* ... less what the brakes implied then (bcu_protect.c) */
    uint16_t free_periods;     /* periods with every brake released, ground speed lost */
    uint16_t free_count[ABS_MAX_WHEELS]; /* periods each wheel's brake has been released, */
    float free_rim_mps[ABS_MAX_WHEELS];  /* its rim speed at the last check of its spin-up, */
    bool  free_spun[ABS_MAX_WHEELS];     /* and whether it has spun up (no longer speeding up) */
    bool  free_live[ABS_MAX_WHEELS];     /* and whether its reading changed since the check before */
    uint16_t probe_countdown;  /* without a ground speed: periods to the next re-anchoring release */
    uint16_t probe_left;       /* periods left of the current one (0: none) */
    uint16_t probe_wheel;      /* the wheel released to spin up to the aircraft's speed */
    bool  ref_escalated;       /* the fixed reference was abandoned for the automatic one (P7) */
    bool  escalate_request;    /* a channel's d1_hat sat at its bound for escalate_d1_s */
    float ax_mps2;             /* filtered dV/dt */
    bool  ax_primed;
    uint16_t status_word;
    uint16_t fault_word;
    uint16_t fault_latched;
    uint16_t caution_word;     /* the conditions that lit the caution, latched for the landing */
    uint16_t caution_confirm;  /* periods a caution condition has stood */
    uint16_t gap_level;        /* intermittent inputs (bcu.c caution_step) */
    bool  caution;             /* the caution is lit, latched until the aircraft is airborne again */
    uint16_t status_countdown;
    uint16_t cmd_counter[2];
    abs_bcu_rtt_t rtt[2];      /* per bank */
    bool  nonfinite_now;       /* a law's output was NaN/Inf this period (ABS_FAULT_NONFINITE stands) */
    uint16_t status_counter;
    uint16_t bus_errors_external; /* from the CAN driver (bus-off etc.), added to the status frame */
    bool  overrun_unsent;      /* an overrun reported since the last status frame (ABS_STATUS_OVERRUN) */
    abs_prot_t prot;           /* protections state */
    abs_prot_output_t prot_out; /* this period's protection verdicts */
} abs_bcu_t;

/* Reference-aircraft model and the tuned gains of docs/control-law.md. */
void abs_bcu_default_params(abs_bcu_params_t *p, abs_algorithm_t alg);

/* Validates and derives; returns false if refused: the built-in set of
 * abs_bcu_default_params(NSMCR) then runs (on p's wheel count if that is
 * valid) and ABS_FAULT_CONFIG stands (docs/safety.md). */
bool abs_bcu_init(abs_bcu_t *b, const abs_bcu_params_t *p);
void abs_bcu_reset(abs_bcu_t *b);

/* Hand one received frame to the BCU. Frames the BCU does not consume return
 * ABS_MSG_ERR_ID and are counted but otherwise ignored. */
abs_msg_status_t abs_bcu_rx_frame(abs_bcu_t *b, const abs_can_frame_t *f);

/* Bus-level error events counted by the CAN driver (bus-off, error passive). */
void abs_bcu_report_bus_errors(abs_bcu_t *b, uint16_t count);

/* Period tasks that ran past their period, as the HAL counted them
 * (hal_time_take_overruns): counted in cnt.overruns (saturating) and shown by
 * ABS_STATUS_OVERRUN in the next status frame. 0 reports nothing. */
void abs_bcu_report_overruns(abs_bcu_t *b, uint16_t count);

/* One BCU period of dt_arg_s seconds (not positive or not finite: 1 ms).
 * Writes the frames to transmit this period (command frames when an ETM
 * fires, the status frame every status_every_periods) into out[0..cap-1]
 * and returns their number. */
uint16_t abs_bcu_step(abs_bcu_t *b, float dt_arg_s, abs_can_frame_t *out, uint16_t cap);

/* Algorithm names as used in scenario files ("nsmcr"); NULL-safe lookup. */
const char *abs_algorithm_name(abs_algorithm_t a);
bool abs_algorithm_from_name(const char *name, abs_algorithm_t *out);

/* The BCU fault output (HAL_FAULT_BCU, the cockpit caution), decided once for
 * every target (docs/safety.md "The caution"): ABS_STATUS_CAUTION of the last
 * period's status word, or a refused configuration. The caution lights when a
 * condition of ABS_FAULT_CAUTION_MASK (or intermittent inputs) has stood for
 * 10 periods and stays lit for the landing; before every input has been seen
 * once (power-up) it shows the conditions standing, unlatched. The one-off
 * events (bad frame, counter, locked-wheel release, restart) and a short input
 * gap do not light it. NULL (no BCU) reads as asserted. */
bool abs_bcu_fault_output(const abs_bcu_t *b);

#ifdef __cplusplus
}
#endif

#endif /* ABS_BCU_H */
