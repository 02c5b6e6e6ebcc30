/*
 * Protections around the anti-skid law (SPEC section 3, "what every real BCU
 * has"; docs/safety.md has the state machine):
 *
 *   touchdown    no pressure on a wheel until it has spun up
 *                (R w >= min(spinup_speed, spinup_ratio V)) or until weight
 *                on wheels has been true for wow_delay_s; re-armed after
 *                airborne_rearm_s without weight on wheels.
 *   locked wheel a wheel far slower than the ground speed (R w < lock_ratio V)
 *                or than its partner wheel (R w < lock_partner_ratio R w_p),
 *                for lock_confirm_periods above lock_min_speed_mps, is
 *                released (x_2d = 0) until R w >= lock_release_ratio V.
 *   plausibility range and rate checks on every new wheel speed, ground speed
 *                and pressure sample (a violation makes the signal invalid
 *                for recover_periods); cross checks: a wheel faster than the
 *                aircraft (overspeed) or a released wheel that does not spin
 *                up within release_timeout_s marks that wheel's sensor bad,
 *                the same on every wheel at once marks the ground speed bad
 *                (both held for the landing: cleared when airborne again; a
 *                wheel speed whose reading comes back live is believed
 *                again, ABS_PROT_READMITS times a landing, readmit_wheel);
 *                a rolling, braked wheel whose reading repeats bit for bit
 *                for frozen_confirm_periods periods while the ground speed
 *                falls by frozen_dv_mps is stuck (a real reading of a braked
 *                wheel changes every few milliseconds), unless every wheel's
 *                reading repeats at once (the RDU's data, not one sensor).
 *                A ground-speed reading that repeats bit for bit for
 *                frozen_confirm_periods fresh samples while every braked
 *                wheel, its brake released, reads a slip no free wheel has
 *                is frozen above the aircraft's speed (it made the slip loop
 *                release, and the free wheels read the slip it gives them):
 *                not believed until it changes (not latched).
 *                A wheel whose sensor the cross checks condemn while its
 *                partner is trusted is released for sensor_release_s first:
 *                its reading was wrong for an unknown time, so the wheel may
 *                be locked, and the pair control that follows cannot unlock it.
 *   actuator     the pressure farther from where a healthy EMAC would have
 *                it than track_error_pa + slew_pa_s track_lag_s, for
 *                track_timeout_s (in OFF too: a brake that does not
 *                release): the EMAC does not follow (flag only). Where a
 *                healthy EMAC would have it is x_2d followed at the screw's
 *                full speed (slew_pa_s, g_2 u_max); its motor lags that by
 *                up to track_lag_s at full speed (a reversal). A slip loop
 *                that swings x_2d faster than any screw follows is then no
 *                actuator fault; a screw that does not move is. An EMAC that
 *                reports its motor held short of its command in mid-stroke
 *                (limited[]: the BCU commands at most u_max, the rated
 *                speed, so a healthy motor is never limited there) is
 *                degraded too once that has stood for track_timeout_s net
 *                (a leaky sum: it rises while limited and falls at a quarter
 *                of that rate otherwise): a sustained saturation, a slow
 *                release.
 *
 * The module only decides; the BCU core applies its outputs (bcu_protect.c,
 * bcu_channel.c). No globals, no statics:
 * everything lives in abs_prot_t, inside abs_bcu_t.
 */
#ifndef ABS_PROTECTIONS_H
#define ABS_PROTECTIONS_H

#include <stdint.h>
#include <stdbool.h>
#include "abs/messages.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A brake below this pressure holds a rolling wheel's slip to a few tenths of
 * a percent even on ice (K_b P = mu R_g N: 125 N m at 0.05 MPa, mu 0.014 of a
 * main wheel's load; 0.1 % of slip on Table 1 ice): the brake is released and
 * its wheel rolls free (the free-wheel check here, the speed estimate without
 * a ground speed in bcu_protect.c). */
#define ABS_PROT_FREE_BRAKE_PA 0.05e6f

typedef struct {
    /* touchdown / spin-up */
    float spinup_speed_mps;        /* wheel rim speed that counts as spun up */
    float spinup_ratio;            /* ... or this fraction of the ground speed */
    float wow_delay_s;             /* pressure allowed this long after weight on wheels */
    float airborne_rearm_s;        /* no weight on wheels this long: touchdown protection re-armed */
    /* locked wheel */
    float lock_min_speed_mps;      /* protection active above this ground speed */
    float lock_ratio;              /* locked: R w < lock_ratio V */
    float lock_partner_ratio;      /* locked: R w < lock_partner_ratio R w_partner */
    float lock_release_ratio;      /* release ends: R w >= lock_release_ratio V */
    float ref_decel_mps2;          /* without a usable ground speed, V is estimated from the
                                    * wheels: the fastest, falling at most this fast */
    uint16_t lock_confirm_periods;
    /* plausibility */
    float wheel_speed_max_radps;
    float wheel_accel_max_radps2;
    float ground_speed_max_mps;
    float ground_accel_max_mps2;
    float ground_noise_mps;        /* the ground-speed rate check allows this much besides
                                    * ground_accel_max_mps2 times the time since the last good
                                    * sample (sensor noise: 0.1 m/s rms is ordinary) */
    float pressure_max_pa;
    float pressure_rate_max_pa_s;
    uint16_t reseed_periods;       /* no good sample for this long: next one restarts the rate check */
    uint16_t recover_periods;      /* a range/rate violation invalidates the signal this long */
    float overspeed_ratio;         /* overspeed: R w > overspeed_ratio V + overspeed_margin_mps */
    float overspeed_margin_mps;
    uint16_t overspeed_confirm_periods;
    float release_timeout_s;       /* a released wheel must spin up within this */
    uint16_t frozen_confirm_periods; /* stuck: the same reading this many periods ... */
    float frozen_dv_mps;           /* ... while the ground speed fell by this much */
    float sensor_release_s;        /* release of a wheel whose sensor was just condemned */
    /* the ground speed against the deceleration the brake pressures imply */
    float obs_tau_s;               /* the observer's correction time constant (0.05..5 s) */
    float obs_decel_rel;           /* the reading may decelerate this fraction ... */
    float obs_decel_abs_mps2;      /* ... and this much less than the brakes imply */
    /* actuator supervision */
    float track_error_pa;
    float track_timeout_s;
    float track_lag_s;             /* the EMAC motor's time constant (0..0.1 s): a healthy screw
                                    * lags a full-speed reference by up to this at full speed */
} abs_prot_params_t;

/* What the BCU knows this period (after its own input supervision). */
typedef struct {
    uint16_t n_wheels;
    float wheel_radius_m;
    float dt_s;
    bool  wow;                              /* weight on wheels (last RDU frame) */
    bool  braking;                          /* brake demand present */
    float demand_pa;                        /* the pilot's demand (every brake's upper bound) */
    bool  rdu_fresh[2];                     /* a new RDU sample arrived this period, per bank */
    bool  rdu_ok[2];                        /* the bank is not timed out */
    float wheel_speed_radps[ABS_MAX_WHEELS];
    bool  wheel_valid[ABS_MAX_WHEELS];      /* the RDU does not flag the reading invalid */
    float ground_speed_mps;
    float v_est_mps;           /* the task's own speed estimate without the ground speed, last
                                * period (its free wheels correct it); <= 0: none */
    bool  ground_valid[2];                  /* ... the ground speed, per bank */
    bool  fb_fresh[ABS_MAX_WHEELS];         /* a new pressure sample this period */
    bool  fb_ok[ABS_MAX_WHEELS];            /* pressure feedback not timed out */
    float pressure_pa[ABS_MAX_WHEELS];
    bool  pressure_trusted[ABS_MAX_WHEELS]; /* the reading follows the screw (bcu_protect.c) */
    bool  active[ABS_MAX_WHEELS];           /* the channel brakes (mode != OFF) */
    float x2d_prev_pa[ABS_MAX_WHEELS];      /* last period's desired pressure */
    bool  limited[ABS_MAX_WHEELS];          /* the EMAC's motor held short of its command (at most
                                             * the rated speed), mid-stroke (bcu_protect.c) */
    float slew_pa_s;                        /* the screw's pressure rate at full motor speed
                                             * (g_2 u_max); <= 0: x_2d itself is the reference */
    float decel_per_pa;                     /* the aircraft's deceleration per Pa of one brake,
                                             * K_b / (R_g m); <= 0: no observer */
    float spin_per_radps;                   /* the aircraft's speed per rad/s of one wheel's
                                             * spin-up, J / (R_g m) */
    float drag_per_v2;                      /* the aircraft's deceleration per (m/s)^2 of
                                             * airspeed, rho C_x S_x / (2 m) (aerodynamic drag) */
} abs_prot_input_t;

typedef struct {
    bool  wheel_ok[ABS_MAX_WHEELS];         /* wheel speed plausible */
    bool  ground_ok;                        /* ground speed plausible */
    bool  pressure_ok[ABS_MAX_WHEELS];      /* pressure plausible */
    bool  inhibit[ABS_MAX_WHEELS];          /* touchdown protection: x_2d = 0 */
    bool  release[ABS_MAX_WHEELS];          /* locked-wheel protection: x_2d = 0 */
    bool  rearm[ABS_MAX_WHEELS];            /* a release ended this period: restart the onset */
    uint16_t fault;                         /* ABS_FAULT_* bits standing this period */
    uint16_t latch;                         /* ABS_FAULT_* events to latch */
    uint16_t status;                        /* ABS_STATUS_* bits */
} abs_prot_output_t;

/* Why the ground speed is not believed (abs_prot_t.ground_bad). */
#define ABS_PROT_GROUND_CROSS  0x0001u /* a cross check blamed it: latched for the landing */
#define ABS_PROT_GROUND_FROZEN 0x0002u /* frozen above the aircraft: until the reading changes */
#define ABS_PROT_GROUND_STEP   0x0004u /* stepped away from the observer's bridge: latched for the landing */
#define ABS_PROT_GROUND_RISE   0x0008u /* rose under the brakes, the rims not: latched for the landing */
#define ABS_PROT_READMITS      2u     /* readmissions of a condemned wheel speed a landing (readmit_wheel) */
#define ABS_PROT_TYRE_SETTLE   30u    /* tyre_track: samples before its force is judged */
#define ABS_PROT_PAIR_UNSEEN   0xFFFFu /* pair_since: no run of equal read slips with the brakes near each other */

/* One plausibility-checked signal. */
typedef struct {
    float    last_good;
    uint16_t age;                           /* periods since last_good */
    bool     have;
    uint16_t bad_countdown;
} abs_prot_signal_t;

typedef struct {
    abs_prot_signal_t wheel[ABS_MAX_WHEELS];
    abs_prot_signal_t ground;
    abs_prot_signal_t pressure[ABS_MAX_WHEELS];
    bool     spun[ABS_MAX_WHEELS];
    float    wow_time_s;
    float    airborne_time_s;
    bool     rolling;       /* a wheel rolled at the spin-up criterion last period (a WOW-off then is a glitch) */
    uint16_t lock_count[ABS_MAX_WHEELS];
    bool     released[ABS_MAX_WHEELS];
    float    release_time_s[ABS_MAX_WHEELS];
    uint16_t over_count[ABS_MAX_WHEELS];
    uint16_t noslip_count[ABS_MAX_WHEELS];  /* periods a wheel read no slip under a firm brake */
    float    rest_pa[ABS_MAX_WHEELS];       /* a brake's lowest reading at rest (thin_slip counts above it) */
    bool     rest_on[ABS_MAX_WHEELS];       /* its demand was 0 last period */
    uint16_t thin_count;                    /* periods every wheel read too little slip for its brake */
    float    thin_v_mps;                    /* the smoothed ground speed when that began */
    uint16_t pair_since[ABS_MAX_WHEELS];    /* periods since the ratio of its brake to its partner's was
                                             * last near 1 at equal read slips (pair_parts; 0xFFFF: not) */
    float    pair_hi_pa[ABS_MAX_WHEELS];    /* its brake's highest since then */
    uint16_t pair_count[ABS_MAX_WHEELS];    /* periods the brakes have stood parted since */
    /* each tyre's force, as the brake pressure that balances it (K_b P + J dw/dt
     * over K_b), and the most its partner has shown (tyre_track, tyre_exceeded) */
    float    ty_wf[ABS_MAX_WHEELS];         /* the wheel's reading, smoothed on ABS_TYRE_SMOOTH_S */
    float    ty_pf[ABS_MAX_WHEELS];         /* its brake's reading, likewise */
    float    ty_pa[ABS_MAX_WHEELS];         /* the tyre's force in Pa of brake, smoothed again */
    float    ty_hold_pa[ABS_MAX_WHEELS];    /* the most it has passed (since it last stood near it) */
    float    ty_own_pa[ABS_MAX_WHEELS];     /* ... and risen at most ABS_TYRE_GROW a second beyond its partner's */
    uint16_t ty_agree[ABS_MAX_WHEELS];      /* periods its pair agreed on the runway (ABS_TYRE_RISEN: it has) */
    float    ty_mark_pa[ABS_MAX_WHEELS];    /* its most when it last rose by ABS_TYRE_RISE */
    uint16_t ty_risen[ABS_MAX_WHEELS];      /* periods since (at most ABS_TYRE_RISEN) */
    float    ty_stood_pa[ABS_MAX_WHEELS];   /* its most when it last stood that long */
    uint16_t ty_spun[ABS_MAX_WHEELS];       /* periods since its tyre passed more than its brake (at most ABS_TYRE_RISEN) */
    uint16_t ty_jumped[ABS_MAX_WHEELS];     /* periods since its most rose ABS_TYRE_JUMP above that (at most ABS_TYRE_RISEN) */
    uint16_t ty_n[ABS_MAX_WHEELS];          /* samples since its filters started (at most ABS_PROT_TYRE_SETTLE) */
    uint16_t ty_age[ABS_MAX_WHEELS];        /* periods since its last fresh sample */
    uint16_t ty_seen[ABS_MAX_WHEELS];       /* periods since its force last stood near that most */
    float    ty_cusum[ABS_MAX_WHEELS];      /* the brake's excess over that, summed (Pa s; tyre_exceeded) */
    bool     wheel_bad[ABS_MAX_WHEELS];     /* cross-check failure: until readmitted (readmit_wheel) */
    uint16_t wheel_stepped[ABS_MAX_WHEELS]; /* periods left of its reading's last step (wheel_step_track) */
    bool     ra_armed[ABS_MAX_WHEELS];      /* its readmission watch runs (wheel_bad seen) */
    bool     ra_moved[ABS_MAX_WHEELS];      /* its reading has moved ABS_READMIT_MOVE_MPS from where it stood */
    float    ra_r0_mps[ABS_MAX_WHEELS];     /* its smoothed rim when condemned */
    float    ra_vw_mps[ABS_MAX_WHEELS];     /* the smoothed ground speed when its plausible stretch began */
    float    ra_rw_mps[ABS_MAX_WHEELS];     /* ... and its smoothed rim then */
    uint16_t ra_count[ABS_MAX_WHEELS];      /* fresh periods of that stretch */
    uint16_t ra_left[ABS_MAX_WHEELS];       /* readmissions left this landing */
    float    frozen_last[ABS_MAX_WHEELS];   /* the last reading that differed from the one before */
    float    frozen_v[ABS_MAX_WHEELS];      /* the ground speed at its first repeat */
    uint16_t frozen_count[ABS_MAX_WHEELS];  /* periods equal to it since, rolling and braked */
    uint16_t fault_release[ABS_MAX_WHEELS]; /* periods of release left (sensor_release_s) */
    uint16_t ground_bad;                    /* ABS_PROT_GROUND_* bits; 0: the ground speed is not blamed */
    float    ground_last;                   /* the last fresh ground-speed reading */
    bool     ground_same;                   /* the last fresh reading repeated the one before */
    float    ground_slip0;                  /* the free wheels' summed slip when ground_repeat began */
    bool     ground_frozen_once;            /* the free wheels contradicted a repeating reading once this
                                             * landing (FROZEN); a second time is an offset (CROSS) */
    uint16_t ground_repeat;                 /* fresh repeats of it with every braked wheel free and
                                             * slipping; at frozen_confirm_periods the reading is frozen
                                             * (ABS_PROT_GROUND_FROZEN) until it changes */
    float    v_wheels_mps;                  /* the wheel-based speed estimate (ref_decel_mps2) */
    float    v_obs_mps;                     /* the ground speed predicted by the brakes' deceleration */
    bool     obs_on;                        /* v_obs_mps follows the reading */
    float    obs_e_mps;                     /* the reading less v_obs_mps, smoothed */
    uint16_t obs_coast;                     /* periods v_obs_mps has run on without a reading */
    uint16_t obs_settle;                    /* periods left of its settling after a start */
    float    obs_w_prev[ABS_MAX_WHEELS];    /* last period's wheel speeds (their change) */
    /* the brakes' torque against the aircraft's deceleration (brakes_reach_ground) */
    bool     bg_on;                         /* bg_vf_mps and bg_rf_mps hold last period's (a fresh sample) */
    uint16_t bg_settle;                     /* periods left before it judges, after a start */
    float    bg_vf_mps;                     /* the smoothed ground speed last period */
    float    bg_rf_mps[ABS_MAX_WHEELS];     /* the smoothed rims last period */
    float    bg_net_mps2;                   /* the fall the tyres made, smoothed on ABS_BG_LEARN_S */
    float    bg_pred_mps2;                  /* ... and the one the brakes imply, likewise */
    uint16_t bg_learnt;                     /* periods learnt (at most ABS_BG_LEARN_PERIODS) */
    float    bg_cusum_mps;                  /* the brakes' excess over the fall, summed (m/s) */
    uint16_t bg_set;                        /* the wheels in the sum when it left 0 (a bit each) */
    float    bg_v0_mps;                     /* the smoothed ground speed then */
    float    bg_r0_mps[ABS_MAX_WHEELS];     /* each smoothed rim then */
    float    bg_p0_pa[ABS_MAX_WHEELS];      /* each smoothed brake reading then */
    float    bg_rmin_mps[ABS_MAX_WHEELS];   /* each raw rim's range since */
    float    bg_rmax_mps[ABS_MAX_WHEELS];
    /* snapshots of the ground speed and the rims each ABS_TRACK_DV_MPS of the
     * ground speed's fall, the newest [0] and the one before [1]: do the
     * wheels follow the aircraft (wheels_follow, wheel_stands) */
    uint16_t sn_have;                       /* snapshots taken (0..2) */
    float    sn_vf_mps;                     /* the ground speed, smoothed on ABS_TRACK_SMOOTH_S */
    float    sn_rf_mps[ABS_MAX_WHEELS];     /* the rims, likewise */
    float    sn_rmin_mps[2][ABS_MAX_WHEELS];/* each rim's range since each snapshot */
    float    sn_rmax_mps[2][ABS_MAX_WHEELS];
    float    sn_p_pa[2][ABS_MAX_WHEELS];    /* each brake's pressure at each snapshot ... */
    float    sn_pmin_pa[2][ABS_MAX_WHEELS]; /* ... and its lowest since */
    float    sn_xf_pa[ABS_MAX_WHEELS];      /* x_2d and the pressure, smoothed like the rims ... */
    float    sn_pf_pa[ABS_MAX_WHEELS];
    float    sn_xs_pa[2][ABS_MAX_WHEELS];   /* ... and at each snapshot (wheel_stands) */
    float    sn_ps_pa[2][ABS_MAX_WHEELS];
    bool     fw_deferred;                   /* a check waited on wheels_follow this period */
    uint16_t fw_wait;                       /* periods in a row one has waited */
    float    sn_v_mps[2];                   /* the smoothed ground speed at each snapshot */
    float    sn_rim_mps[2][ABS_MAX_WHEELS]; /* each smoothed rim at each snapshot */
    float    track_time_s[ABS_MAX_WHEELS];
    float    track_ref_pa[ABS_MAX_WHEELS];  /* x_2d at the screw's full speed (the actuator check) */
    float    limited_s[ABS_MAX_WHEELS];     /* leaky sum of the time limited[] stood */
    uint32_t implausible_samples;           /* range/rate violations seen */
    uint32_t lock_releases;                 /* locked-wheel releases */
} abs_prot_t;

void abs_prot_default_params(abs_prot_params_t *p);
bool abs_prot_params_valid(const abs_prot_params_t *p);
void abs_prot_init(abs_prot_t *s);
void abs_prot_reset(abs_prot_t *s);
abs_prot_output_t abs_prot_step(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in);

#ifdef __cplusplus
}
#endif

#endif /* ABS_PROTECTIONS_H */
