/*
 * Private to the BCU core (firmware/src/bcu*.c): the constants, the period's
 * shared context, the table that maps an algorithm to its laws, and the calls
 * between the task's files. Not installed, not for the HAL or the harness:
 * their interface is abs/bcu.h.
 *
 *   bcu_params.c   defaults, validation, derived constants, init
 *   bcu_law.c      the algorithms' table (names, laws, ETM mode, reference
 *                  policy), name look-up, the reset of a channel's laws
 *   bcu_rx.c       frame intake, E2E accounting, input ageing and time-outs,
 *                  round-trip supervision, bus errors
 *   bcu_protect.c  the protections on this period's inputs, the speed
 *                  estimate without a ground speed (P5), the pressure the laws
 *                  close on and its response check
 *   bcu_channel.c  the wheel channels: mode, reference, nominal model, slip
 *                  and pressure laws, command, event trigger
 *   bcu.c          reset, the period step, command and status frames, fault output
 *
 * Every object lives in abs_bcu_t (the caller's); the table is const.
 */
#ifndef ABS_BCU_INTERNAL_H
#define ABS_BCU_INTERNAL_H

#include <stdint.h>
#include <stdbool.h>
#include "abs/bcu.h"
#include "abs/abs_math.h"

/* ------------------------------------------------------------------------- */
/* Constants of the task                                                      */

/* Without a ground speed (P5) the speed estimate falls at the deceleration
 * the trusted brake pressures imply (bcu_protect.c), with the part they did
 * not explain while the ground speed was good (learnt on ABS_DECEL_GAP_S, at
 * most ABS_DECEL_GAP_MAX either way), or without trusted pressures at the
 * deceleration measured before the loss; never slower than
 * ABS_DECEL_FLOOR_MPS2. Every ABS_PROBE_EVERY_PERIODS one wheel in turn is
 * released for ABS_PROBE_PERIODS so that it spins up to the aircraft's speed
 * and re-anchors the estimate, up or down (down by at most ABS_PROBE_DOWN of
 * it). A wheel rolls when its rim is at ABS_ROLLING_RATIO of the speed or
 * more: below, its brake is held static, and its torque is not the ground's. */
#define ABS_PROBE_EVERY_PERIODS 1000u
#define ABS_PROBE_PERIODS       100u
#define ABS_PROBE_DOWN          0.05f
#define ABS_DECEL_GAP_S         1.0f
#define ABS_DECEL_GAP_MAX       3.0f
#define ABS_DECEL_FLOOR_MPS2    0.5f
#define ABS_ROLLING_RATIO       0.7f
/* Every brake released (below ABS_PROT_FREE_BRAKE_PA, protections.h) for
 * ABS_FREE_ANCHOR_PERIODS (the wheels have spun up): the estimate is the
 * fastest wheel, down too. */
#define ABS_FREE_ANCHOR_PERIODS 50u
/* ... and when that takes the estimate down by more than ABS_REARM_DROP of
 * it (beyond a probe's ABS_PROBE_DOWN: a wheel not quite spun up), the slip
 * loops adapted on a wrong speed and start again (their disturbance estimate
 * wound up to its bound would hold the brakes released for 2.5 s at the
 * right speed) */
#define ABS_REARM_DROP          0.05f
/* One brake released that long, and its wheel no longer speeding up: its rim
 * speed checked every ABS_SPUN_CHECK_PERIODS has risen by at most
 * ABS_SPUN_RISE_MPS (a wheel spinning up on ice gains 2 m/s in that time, a
 * free wheel loses what the aircraft does): the estimate is the fastest wheel,
 * down too. */
#define ABS_SPUN_CHECK_PERIODS  20u
#define ABS_SPUN_RISE_MPS       0.05f
/* The pedal is an upper bound (P3): with the pressure this far above
 * min(demand, p_max), no channel applies, whatever its law asks (a pressure
 * law chattering at full speed both ways on a noisy slip lets the pressure
 * creep 0.7 MPa above a partial pedal for 0.1 s). */
#define ABS_PEDAL_MARGIN_PA     1.0e5f
/* Time constant of the pressure's fall in a release (OFF). */
#define ABS_RELEASE_TAU_S       0.010f
/* Pressure response check: after the screw has driven this much rise (at full
 * speed about 13 ms), the reading must have risen by this fraction of it;
 * a reading that is not trusted again when it is this close to the estimate. */
#define ABS_RESPONSE_MIN_PA     2.0e6f
#define ABS_RESPONSE_RATIO      0.2f
#define ABS_RESPONSE_AGREE_PA   0.5e6f
#define ABS_RESPONSE_BLEED_S    1.0f
/* Stuck pressure reading: the reading repeats bit for bit while the screw has
 * driven this much change, either way (a release counted only while the
 * estimate is above ABS_RESPONSE_AGREE_PA: at the end stop a true reading
 * stays at 0), and at least this many periods' worth of its present speed.
 * A healthy reading changes by 500 steps of the frame's 200 Pa, 10 of a
 * coarse 10 kPa quantiser, over 0.1 MPa; the periods cover a reading that
 * lags the command by up to 3 periods (one is the loop's own: at full speed
 * 0.16 MPa a period, so 0.64 MPa). */
#define ABS_FROZEN_DRIVE_PA     0.1e6f
/* The screw model (bcu_pressure_estimate): the pressure the EMAC's motor
 * drives, c_b L_0 / (2 pi) times the command lagged by track_lag_s, held at
 * the end stops, corrected by the reading on ABS_SCREW_TAU_S; the innovation
 * smoothed on ABS_SCREW_SMOOTH_S may not leave ABS_SCREW_ALLOW_PA (the
 * fault-free runs stay within ABS_SCREW_CALIBRATED of it, docs/safety.md). */
#define ABS_SCREW_TAU_S         0.25f
#define ABS_SCREW_SMOOTH_S      0.02f
#define ABS_SCREW_ALLOW_PA      0.15e6f
/* the open-loop estimate a condemned reading leaves the loop starts from the
 * model as it was when the innovation was last within this band */
#define ABS_SCREW_ANCHOR_PA     (0.25f * ABS_SCREW_ALLOW_PA)
/* the CUSUM of the innovation past the anchor band that condemns a reading:
 * the allowance held for 50 ms */
#define ABS_SCREW_CUSUM_PA_S    (0.05f * ABS_SCREW_ALLOW_PA)
/* after a restart of the model: four of the motor's 5 ms time constants */
#define ABS_SCREW_SETTLE_PERIODS 20u
/* a condemned reading that meets the open-loop estimate this long, while
 * that estimate travels at least ABS_SCREW_READMIT_TRAVEL_PA, is believed
 * again: three allowances, so that a reading standing still cannot stay
 * within the allowance of an estimate that moved past it */
#define ABS_SCREW_READMIT_PERIODS 500u
#define ABS_SCREW_READMIT_TRAVEL_PA (3.0f * ABS_SCREW_ALLOW_PA)
#define ABS_FROZEN_LAG_PERIODS  4.0f
/* Sustained saturation (the actuator check): the BCU never commands more
 * than u_max, the EMAC's rated speed, which a healthy motor reaches; so an
 * EMAC that reports its motor held short of the command while its pressure
 * is this far from both end stops (0 and p_max) is limited below it. */
#define ABS_LIMITED_STROKE_END_PA  0.2e6f
/* Longest round trip (a BCU_CMD out, an EMAC_FB echoing it in) the slip loop
 * is closed through. In a healthy loop it is 1-2 periods; with every frame
 * late by 4 periods or more (8 of round trip) the slip loop on ice goes
 * unstable (docs/safety.md), and the bank's channels hold their pressure. */
#define ABS_LATENCY_MAX_PERIODS 8u
/* A command not answered after this many periods, while pressure frames come
 * in, is sent again every period until one is (it was lost, and the event
 * trigger might not fire again for long). */
#define ABS_RESEND_PERIODS      3u
/* Stamps are compared mod 256: a wait this long is given up (still late). */
#define ABS_STAMP_SPAN_PERIODS  100u
/* A pilot demand whose echoed BCU_CMD stamp is older than the ETM's heartbeat
 * and this margin is late (ABS_STATUS_DEMAND_LATE, DEMAND_TIMEOUT's caution):
 * a healthy one is at most a heartbeat and a period old. */
#define ABS_DEMAND_LATE_MARGIN_PERIODS 20u
#define STAMP_NOW(b)            ((uint16_t)((b)->cnt.periods & 0xFFu))
#define STAMP_AGE(b, s)         ((uint16_t)((STAMP_NOW(b) + 256u - (s)) & 0xFFu))

/* The caution (bcu.c caution_step): a condition lights it after standing this
 * many periods; inputs that pause raise a level by ABS_GAP_LEVEL_UP a period
 * (one down a period without), intermittent at ABS_GAP_LEVEL_LIT: a stream
 * that loses 70 % of its frames at random gets there in about 0.1 s, a single
 * 20 ms gap (P8) and a 30 % loss never do. */
#define ABS_CAUTION_CONFIRM_PERIODS 10u
#define ABS_GAP_LEVEL_UP            8u
#define ABS_GAP_LEVEL_MAX           400u
#define ABS_GAP_LEVEL_LIT           200u

/* Into MANUAL from slip control: the last slip-controlled pressure is held
 * this long first (bcu_channel.c; a 0.2-0.3 s loss of the wheel speeds or of
 * the command link then locks no wheel, docs/safety.md "Modes"). */
#define ABS_MANUAL_HOLD_PERIODS 300u

#define BANK_OF(w) ((uint16_t)((w) / 2u))

/* ------------------------------------------------------------------------- */
/* The laws of each algorithm (bcu_law.c): the one place an algorithm is      */
/* turned into a slip law, a pressure law, an ETM mode and a reference.       */

typedef enum {
    BCU_SLIP_PID = 0,      /* PID on the slip error (abs_pid_t) */
    BCU_SLIP_QLF,          /* QLF backstepping (abs_slip_qlf_t) */
    BCU_SLIP_BLF           /* BLF backstepping (abs_slip_blf_t) */
} bcu_slip_law_t;

typedef enum {
    BCU_PRESSURE_SERVO = 0, /* P servo of the PID composition (abs_pressure_pi_t servo) */
    BCU_PRESSURE_BS,        /* QLF backstepping (abs_pressure_bs_t) */
    BCU_PRESSURE_PI,        /* PI (abs_pressure_pi_t pi) */
    BCU_PRESSURE_SMC,       /* conventional SMC (abs_pressure_smc_t) */
    BCU_PRESSURE_CSMC       /* CSMC (abs_csmc_t) */
} bcu_pressure_law_t;

typedef struct {
    const char *name;              /* as in scenario files ("nsmcr") */
    bcu_slip_law_t slip;
    bcu_pressure_law_t pressure;
    abs_etm_mode_t etm;            /* the event trigger of the command frames */
    bool escalates;                /* default of escalate_reference (P7) */
} bcu_law_t;

/* Indexed by abs_algorithm_t. */
extern const bcu_law_t bcu_laws[ABS_ALG_COUNT];

static inline bool bcu_algorithm_valid(abs_algorithm_t a)
{
    return (uint16_t)a < (uint16_t)ABS_ALG_COUNT;
}

/* The laws of algorithm a; an algorithm out of range (abs_bcu_init never
 * leaves one) runs NSMC's BLF and CSMC. */
static inline const bcu_law_t *bcu_law_of(abs_algorithm_t a)
{
    return bcu_algorithm_valid(a) ? &bcu_laws[a] : &bcu_laws[ABS_ALG_NSMC];
}

/* What one period's channels share (filled by abs_bcu_step, bcu_rx_supervise
 * and bcu_protections). */
typedef struct {
    float v;          /* ground speed (m/s) */
    float v_eff;      /* max(V, v_min) */
    float ax;         /* filtered dV/dt */
    float n_m;        /* nominal load per main wheel (N) */
    float demand;     /* pressure upper bound (Pa) */
    bool  rdu_ok[2];
    bool  wheel_ok[ABS_MAX_WHEELS]; /* wheel speed plausible (protections.h) */
    bool  demand_stale;
    bool  demand_late;  /* the demand frames come, but late by their echoed stamp */
    bool  auto_ref;   /* the automatic reference: configured, or escalated to (P7) */
    bool  ref_switched; /* escalated this period, or the speed estimate corrected: every slip loop starts again */
    int16_t probe;    /* the wheel released to re-anchor the speed estimate, or -1 */
    const bcu_law_t *law; /* the algorithm's laws (bcu_law_of, once a period) */
} bcu_step_ctx_t;

/* Every law state of the channel reset (brake onset, release, a NaN). */
void bcu_laws_reset(abs_bcu_channel_t *c);

/* ------------------------------------------------------------------------- */
/* bcu_rx.c                                                                   */

/* Inputs, their supervision, the frame counters and the round trips reset. */
void bcu_rx_reset(abs_bcu_t *b);

/* The period's input supervision: every input one period older, ctx->rdu_ok and
 * ctx->demand_stale, the round trips' lateness. Returns the fault bits. */
uint16_t bcu_rx_supervise(abs_bcu_t *b, bcu_step_ctx_t *ctx);

/* ------------------------------------------------------------------------- */
/* bcu_protect.c, bcu_channel.c                                               */

/* Protections (protections.h) on this period's inputs; their verdicts go to
 * b->prot_out and into ctx (plausibility, the speed estimate), the channels
 * apply the rest. */
void bcu_protections(abs_bcu_t *b, bcu_step_ctx_t *ctx, float dt_s);

/* The pressure channel w's laws close on this period (c->p_est_pa): the
 * reading, or, while feedback is lost, implausible or does not follow the
 * screw (c->resp_bad), the last one advanced by the command the EMAC holds.
 * Returns whether the reading is trusted. */
bool bcu_pressure_estimate(abs_bcu_t *b, uint16_t w, float dt_s);

/* Every configured channel this period: its mode, x_2d and command, its
 * event trigger (forced for a locked-wheel release and for a command not
 * echoed in time), send_bank[k] set when bank k's frame goes out; ORs the
 * channels' fault and status bits into *fault and *status. */
void bcu_channels_step(abs_bcu_t *b, const bcu_step_ctx_t *ctx, float dt_s, bool send_bank[2],
                       uint16_t *fault, uint16_t *status);

/* ------------------------------------------------------------------------- */
/* Small helpers of the hot path                                              */

/* Channel c's pressure reading follows the screw: not stuck bit for bit,
 * answering an apply, within the screw model's allowance (bcu_protect.c). */
static inline bool bcu_pressure_follows(const abs_bcu_channel_t *c)
{
    return !c->frz_stuck && !c->resp_bad && !c->scr_bad;
}

/* Channel w's pressure reading is the brake's pressure: fresh enough,
 * plausible, and following the screw. */
static inline bool bcu_pressure_trusted(const abs_bcu_t *b, uint16_t w)
{
    return (b->in.age_fb[w] <= b->p.fb_timeout_periods) && b->prot_out.pressure_ok[w] &&
           bcu_pressure_follows(&b->ch[w]);
}

static inline uint16_t bcu_age_inc(uint16_t a)
{
    return (a < 0xFFFFu) ? (uint16_t)(a + 1u) : a;
}

/* Nominal main-wheel load from the vertical and pitch balance of eq. (1) with the
 * measured deceleration (load transfer to the nose under braking), per wheel. */
static inline float bcu_nominal_wheel_load(const abs_bcu_t *b, float v, float ax)
{
    const abs_bcu_model_t *m = &b->p.model;
    float lift = 0.5f * m->cy * m->rho * m->sy_m2 * v * v;
    float total = ((((m->mass_kg * m->g_mps2) - lift) * m->b_m) + (m->mass_kg * ax * m->hc_m)) / (m->a_m + m->b_m);
    return abs_maxf(total, 0.0f) / (float)b->p.n_wheels;
}

#endif /* ABS_BCU_INTERNAL_H */
