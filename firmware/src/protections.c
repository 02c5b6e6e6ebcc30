/*
 * Protections around the anti-skid law: touchdown / spin-up, locked wheel,
 * sensor plausibility and actuator supervision (protections.h; the state
 * machine and the figures are in docs/safety.md). This file decides: it reads
 * numbers (abs_prot_input_t) and returns verdicts (abs_prot_output_t), and
 * applies nothing; bcu_protect.c is the BCU core's side, which gathers the
 * inputs and applies the verdicts to the channels.
 */
#include "abs/protections.h"
#include "abs/bcu_status.h"
#include "abs/abs_math.h"
#include <math.h>

#define PROT_TIME_CAP_S 1000.0f
/* A wheel whose brake is released (below ABS_PROT_FREE_BRAKE_PA) reads a slip
 * of 1 % or more, and is not spinning up, is not free only because the
 * ground speed says so. The slip loop that releases a brake for a slip it
 * reads drives it to 0. */
#define ABS_FREE_RIM_RATIO   0.99f
/* ... less what the ground speed's noise (0.1 m/s rms) and a few periods of
 * its lag at a braked deceleration can take off a free wheel's reading */
#define ABS_FREE_RIM_MARGIN_MPS 0.2f
/* A free wheel spinning up gains at least mu R^2 N / (J V) of slip a second
 * (0.66 /s on ice at 80 m/s): 2 % in the confirmation time; a slip the ground
 * speed gives it falls by less than this per wheel (3 sigma of 0.1 m/s noise
 * on two readings at 80 m/s) */
#define ABS_FREE_SLIP_FALL 0.005f
/* The ground observer's innovation is smoothed on this (s): 0.16 of the
 * reading's noise per sample is left */
#define ABS_OBS_SMOOTH_S 0.02f
/* ... and runs while every wheel rolls at this fraction of the ground speed */
#define ABS_OBS_ROLLING 0.7f
/* ... and puts its alarm on the wheel whose brake is this much above the
 * lowest (else on the ground speed) */
#define ABS_OBS_ASYM_PA 1.5e6f
/* the longest stretch of refused ground-speed samples the observer bridges
 * (0.25 s at 1 ms, the default obs_tau_s: a model error at the allowance's
 * rate over it stays within the allowance) */
#define ABS_OBS_COAST_PERIODS 250u
/* after a start: 2.5 of ABS_OBS_SMOOTH_S at 1 ms */
#define ABS_OBS_SETTLE_PERIODS 50u
/* Do the wheels follow the aircraft (wheels_follow): the ground speed and the
 * rims, smoothed on ABS_TRACK_SMOOTH_S (a freeze's noise), are kept whenever
 * the ground speed has fallen by ABS_TRACK_DV_MPS since the last snapshot
 * (two kept, each with every rim's range since), and judged against a
 * snapshot the ground speed has fallen ABS_TRACK_DV_MPS or more from: rims
 * whose range stayed within ABS_TRACK_STILL of that fall follow no wheel; a
 * rim that moved by ABS_TRACK_MOVED_MPS since the newest is a live reading
 * (docs/safety.md section 2). By the ground speed's fall, not by
 * time: on ice it falls 0.5 m/s in half a second, on dry in 80 ms */
#define ABS_TRACK_SMOOTH_S 0.05f
#define ABS_TRACK_DV_MPS 0.5f
#define ABS_TRACK_STILL 0.25f
/* ... and STILL only where no brake let go since (its pressure fell by no more
 * than this fraction, or ABS_TRACK_LET_GO_PA): a wheel whose brake is let go
 * spins up, its rim falling slower than the aircraft or rising */
#define ABS_TRACK_LET_GO 0.1f
#define ABS_TRACK_LET_GO_PA 0.1e6f
#define ABS_TRACK_MOVED_MPS 0.125f
/* ... and another wheel's rim that moved by this fraction of the fall is a
 * live one (wheel_stands) */
#define ABS_TRACK_FOLLOWS 0.5f
#define ABS_TRACK_RISE_PA 0.15e6f
#define ABS_TRACK_RISE 0.04f
/* ... above this speed: below it the slip is ill-defined (0.5 m/s of fall is
 * 5 % of slip at 10 m/s) and a slip loop chattering at 5 m/s on a noisy
 * reading swings its brake by 1 MPa (a fault-free wheel would be condemned
 * at 5.3 m/s) */
#define ABS_TRACK_MIN_MPS 10.0f
/* a check that cannot tell yet waits at most this long (periods), then
 * blames the ground speed as the other checks do (an aircraft that does not
 * slow: 0.5 s covers 0.5 m/s at the 1 m/s^2 of ice) */
#define ABS_FOLLOW_WAIT_PERIODS 500u

/* Range and rate check of one new sample; returns true on a violation. The
 * change from the last good sample may be rate_max times the time since it,
 * plus margin (the sensor's noise). */
static inline bool signal_check(abs_prot_t *s, abs_prot_signal_t *g, float x, bool fresh, float max,
                         float rate_max, float margin, float dt_s, uint16_t reseed, uint16_t recover)
{
    bool bad = false;
    if (g->age < 0xFFFFu) {
        g->age++;
    }
    if (fresh) {
        bad = !(x >= 0.0f) || !(x <= max);
        if (!bad && g->have && (g->age <= reseed)) {
            bad = !(fabsf(x - g->last_good) <= rate_max * ((float)g->age * dt_s) + margin);
        }
        if (bad) {
            g->bad_countdown = recover;
            s->implausible_samples++;
        } else {
            g->last_good = x;
            g->age = 0u;
            g->have = true;
        }
    }
    if (!bad && (g->bad_countdown > 0u)) {
        g->bad_countdown--;
    }
    return bad;
}

static float time_add(float t, float dt_s)
{
    return abs_minf(t + dt_s, PROT_TIME_CAP_S);
}

/* Wheel k's speed sensor condemned by a cross check for the landing. If it
 * was trusted until now and its partner is, the wheel is first released (its
 * reading was wrong for an unknown time: the wheel may be locked), and pair
 * control brakes it afterwards. The release lasts sensor_release_s, or as
 * long as a locked wheel takes to spin up if that is longer: the tyre's
 * force, about what the partner's brake passes to the ground (K_b P_q / R),
 * turns the wheel up to V / R in J V / (R K_b P_q), J / K_b being
 * spin_per_radps / decel_per_pa; ABS_SPIN_MARGIN of it for a locked tyre's
 * lower friction, at most ABS_SPIN_MAX_S (Table 1 ice at 77 m/s, the partner
 * at 0.2 MPa: 1.3 s, 2.0 s with the margin, where 0.3 s left the wheel locked
 * when pair control braked it again; dry at 65 m/s and 4.6 MPa: 0.05 s).
 * Without a partner to follow, the channel's DEGRADED braking holds its last
 * slip-controlled pressure, which a release would have set to 0. */
#define ABS_SPIN_MARGIN 1.5f
#define ABS_SPIN_MAX_S 2.0f
static void condemn_wheel(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in, uint16_t k,
                          uint16_t n)
{
    uint16_t q = (uint16_t)(k ^ 1u);
    if (!s->wheel_bad[k]) {
        s->wheel_bad[k] = true;
        s->frozen_count[k] = 0u;
        if ((q < n) && !s->wheel_bad[q]) {
            float release_s = p->sensor_release_s;
            /* the partner's brake torque per kg of aircraft, K_b P_q / m */
            float torque_per_kg = in->decel_per_pa * in->wheel_radius_m * in->pressure_pa[q];
            float v = in->ground_speed_mps;
            if ((torque_per_kg > 0.0f) && (in->spin_per_radps > 0.0f) && (v > 0.0f) &&
                abs_is_finite(torque_per_kg + v)) {
                release_s = abs_maxf(release_s, abs_minf(ABS_SPIN_MARGIN * v * in->spin_per_radps / torque_per_kg,
                                                         ABS_SPIN_MAX_S));
            }
            s->fault_release[k] = (uint16_t)abs_minf((release_s / in->dt_s) + 0.5f, 60000.0f);
        }
    }
}

/* The snapshots of the ground speed and the rims, at the end of a period
 * with a fresh and plausible ground speed (none: they restart). */
static void snapshot(abs_prot_t *s, const abs_prot_input_t *in, uint16_t n, bool ground_ok)
{
    uint16_t j;
    uint16_t k;
    float a = in->dt_s / ABS_TRACK_SMOOTH_S;
    if (!ground_ok) {
        s->sn_have = 0u;
    } else {
        bool take = s->sn_have == 0u;
        s->sn_vf_mps = take ? in->ground_speed_mps : (s->sn_vf_mps + ((in->ground_speed_mps - s->sn_vf_mps) * a));
        for (k = 0u; k < n; ++k) {
            float rim = in->wheel_radius_m * in->wheel_speed_radps[k];
            float p = abs_is_finite(in->pressure_pa[k]) ? in->pressure_pa[k] : s->sn_pf_pa[k];
            s->sn_rf_mps[k] = take ? rim : (s->sn_rf_mps[k] + ((rim - s->sn_rf_mps[k]) * a));
            s->sn_pf_pa[k] = take ? p : (s->sn_pf_pa[k] + ((p - s->sn_pf_pa[k]) * a));
            s->sn_xf_pa[k] = take ? in->x2d_prev_pa[k] : (s->sn_xf_pa[k] + ((in->x2d_prev_pa[k] - s->sn_xf_pa[k]) * a));
            for (j = 0u; j < s->sn_have; ++j) {
                s->sn_rmin_mps[j][k] = abs_minf(s->sn_rmin_mps[j][k], s->sn_rf_mps[k]);
                s->sn_rmax_mps[j][k] = abs_maxf(s->sn_rmax_mps[j][k], s->sn_rf_mps[k]);
                s->sn_pmin_pa[j][k] = abs_minf(s->sn_pmin_pa[j][k], in->pressure_pa[k]);
            }
        }
        if (take || ((s->sn_v_mps[0] - s->sn_vf_mps) >= ABS_TRACK_DV_MPS)) {
            s->sn_v_mps[1] = s->sn_v_mps[0];
            s->sn_v_mps[0] = s->sn_vf_mps;
            for (k = 0u; k < n; ++k) {
                s->sn_rim_mps[1][k] = s->sn_rim_mps[0][k];
                s->sn_rmin_mps[1][k] = s->sn_rmin_mps[0][k];
                s->sn_rmax_mps[1][k] = s->sn_rmax_mps[0][k];
                s->sn_p_pa[1][k] = s->sn_p_pa[0][k];
                s->sn_xs_pa[1][k] = s->sn_xs_pa[0][k];
                s->sn_xs_pa[0][k] = s->sn_xf_pa[k];
                s->sn_ps_pa[1][k] = s->sn_ps_pa[0][k];
                s->sn_ps_pa[0][k] = s->sn_pf_pa[k];
                s->sn_pmin_pa[1][k] = s->sn_pmin_pa[0][k];
                s->sn_p_pa[0][k] = in->pressure_pa[k];
                s->sn_pmin_pa[0][k] = in->pressure_pa[k];
                s->sn_rim_mps[0][k] = s->sn_rf_mps[k];
                s->sn_rmin_mps[0][k] = s->sn_rf_mps[k];
                s->sn_rmax_mps[0][k] = s->sn_rf_mps[k];
            }
            s->sn_have = (s->sn_have < 2u) ? (uint16_t)(s->sn_have + 1u) : 2u;
        }
    }
}

/* wheels_follow: the rims stood still while the ground speed fell (every
 * wheel speed wrong), moved with the aircraft (a ground speed that disagrees
 * with them is the ground speed's fault), or not yet known */
#define ABS_FOLLOW_UNSURE 0u
#define ABS_FOLLOW_STILL  1u
#define ABS_FOLLOW_MOVING 2u

/* Every wheel's reading wrong at once (the RDU's wheel data frozen, with or
 * without noise on it: a common-mode fault). Wheels that roll follow the
 * aircraft: their rims fall as the ground speed falls, (1 - slip) of it, and
 * under a ground speed that drifts down they still fall with the aircraft,
 * most of the way; a wheel whose brake let go spins up, its rim rising. Rims
 * that stayed put, each within ABS_TRACK_STILL of it all along, while the
 * ground speed fell by ABS_TRACK_DV_MPS since one of the last snapshots are
 * no wheel's (STILL); a rim that moved (fell with the aircraft, or rose as
 * its wheel spun up) is a live wheel's (MOVING: the disagreement is the
 * ground speed's). It decides, wherever the other checks would
 * blame the ground speed for disagreeing with every wheel, between the ground
 * speed and every wheel speed; a check that cannot tell yet waits, at most
 * ABS_FOLLOW_WAIT_PERIODS. Blaming the ground speed whenever every wheel
 * disagrees would run the estimate on frozen readings: no slip, every brake
 * applied, both wheels locked for the stop (11.8-14.8 s on dry, 139-142 s on
 * ice). */
/* wheel k's brake did not let go since snapshot j */
static bool held_since(const abs_prot_t *s, uint16_t j, uint16_t k)
{
    return s->sn_pmin_pa[j][k] >=
           (s->sn_p_pa[j][k] - abs_maxf(ABS_TRACK_LET_GO * s->sn_p_pa[j][k], ABS_TRACK_LET_GO_PA));
}

/* how far wheel k's brake rose since snapshot j, by its demand and by its
 * reading, smoothed: the smaller (a screw short of its demand did not
 * rise), or the larger (upper) */
static float rise_since(const abs_prot_t *s, uint16_t j, uint16_t k, bool upper)
{
    float dx = s->sn_xf_pa[k] - s->sn_xs_pa[j][k];
    float dp = s->sn_pf_pa[k] - s->sn_ps_pa[j][k];
    return upper ? abs_maxf(dx, dp) : abs_minf(dx, dp);
}

/* ... and was applied then */
static bool braked_since(const abs_prot_t *s, uint16_t j, uint16_t k)
{
    return (s->sn_p_pa[j][k] >= ABS_PROT_FREE_BRAKE_PA) && held_since(s, j, k);
}

static uint16_t wheels_follow(const abs_prot_t *s, uint16_t n, bool free_wheels)
{
    uint16_t j;
    uint16_t k;
    bool still = false;
    bool live = false;
    for (j = 0u; j < s->sn_have; ++j) {
        float dv = s->sn_v_mps[j] - s->sn_vf_mps;
        bool flat = (n > 0u) && (dv >= ABS_TRACK_DV_MPS);
        for (k = 0u; k < n; ++k) {
            float range = s->sn_rmax_mps[j][k] - s->sn_rmin_mps[j][k];
            /* neither fallen with the aircraft nor risen (a wheel spinning up
             * after its brake let go is live) at any time since, under a
             * brake that did not let go since, or (free_wheels) that was
             * already free then */
            flat = flat && (range < (ABS_TRACK_STILL * dv)) && (free_wheels || held_since(s, j, k));
            /* a reading that moved since the newest snapshot is a live one */
            live = live || ((j == 0u) && (range >= ABS_TRACK_MOVED_MPS));
        }
        still = still || flat;
    }
    return still ? ABS_FOLLOW_STILL
                 : ((live || (s->fw_wait >= ABS_FOLLOW_WAIT_PERIODS)) ? ABS_FOLLOW_MOVING : ABS_FOLLOW_UNSURE);
}

/* Every wheel's reading frozen (the RDU's wheel data, with or without noise
 * on it) while the slip loops raise every brake: since a snapshot the ground
 * speed has fallen ABS_FROZEN_DV_MPS or more from, every rim stayed within
 * ABS_FROZEN_STILL of the fall, under a brake that rose by max(ABS_TRACK_RISE_PA,
 * ABS_TRACK_RISE of it), let go on the way or not (a live wheel whose brake
 * is let go spins up, its rim rising out of the band; the automatic
 * reference's search lets the brakes go 0.3 s after a freeze on wet). A
 * live rim follows the aircraft, (1 - slip) of its
 * fall, and a brake that rises drives its slip deeper, not shallower: to
 * stand within a tenth of a 1 m/s fall a healthy wheel's slip would have to
 * fall by 1.5 % at 60 m/s within 0.13 s on dry under a rising brake. The
 * tighter band than wheels_follow's quarter is what tells them apart:
 * frozen readings with 0.2 rad/s of noise stand within 0.03-0.05 of the
 * fall (smoothed on 50 ms), while fault-free rims that stand within a
 * quarter under rising brakes (friction rising as the speed falls) stand at
 * 0.24-0.25, or do so at 2 m/s, below ABS_TRACK_MIN_MPS. Without this check
 * every wheel's reading frozen 2 s into the stop is found only once the
 * readings are above the aircraft: MANUAL 0.6-1.3 s after the freeze, the
 * wheels locked 0.9-1.5 s (P1). */
#define ABS_FROZEN_DV_MPS 0.9f
#define ABS_FROZEN_STILL 0.125f
static bool rims_frozen(const abs_prot_t *s, uint16_t n)
{
    uint16_t j;
    uint16_t k;
    bool frozen = false;
    for (j = 0u; j < s->sn_have; ++j) {
        float dv = s->sn_v_mps[j] - s->sn_vf_mps;
        bool flat = (n > 0u) && (dv >= ABS_FROZEN_DV_MPS);
        for (k = 0u; k < n; ++k) {
            flat = flat && ((s->sn_rmax_mps[j][k] - s->sn_rmin_mps[j][k]) < (ABS_FROZEN_STILL * dv)) &&
                   (rise_since(s, j, k, false) >= abs_maxf(ABS_TRACK_RISE_PA, ABS_TRACK_RISE * s->sn_ps_pa[j][k]));
        }
        frozen = frozen || flat;
    }
    return frozen;
}

/* One wheel's reading stands (a freeze of its sensor, with or without noise
 * on it): since a snapshot the ground speed has fallen ABS_TRACK_DV_MPS or
 * more from, its rim stayed within ABS_TRACK_STILL of that fall under a brake
 * that did not let go and rose by max(ABS_TRACK_RISE_PA, ABS_TRACK_RISE of
 * it) more than a partner's, the partner plausible, its brake applied and
 * held and its rim fallen by ABS_TRACK_FOLLOWS of the fall. A standing rim
 * alone is no evidence: on a flat tyre peak a healthy slip falls as far under
 * a brake within 2 % (a lower reference, friction rising as the speed
 * falls), and the partner, on the same runway, moves alike. The slip loop
 * raising this brake alone on a reading that does not answer is the fault's
 * mark. Without this check only a reading repeated bit for bit is stuck; a
 * reading frozen with noise on it lets the slip loop lock the wheel in
 * 0.3-0.5 s on dry (docs/safety.md section 2). */
static bool wheel_stands(const abs_prot_t *s, const abs_prot_input_t *in, uint16_t k, uint16_t n,
                         const bool *wheel_ok)
{
    uint16_t j;
    uint16_t q;
    bool stands = false;
    for (j = 0u; j < s->sn_have; ++j) {
        float dv = s->sn_v_mps[j] - s->sn_vf_mps;
        bool other = false;
        float rise = rise_since(s, j, k, false);
        for (q = 0u; q < n; ++q) {
            float q_rise = rise_since(s, j, q, true);
            other = other || ((q != k) && wheel_ok[q] && in->pressure_trusted[q] && braked_since(s, j, q) &&
                              (s->sn_xf_pa[q] >= (s->sn_xs_pa[j][q] * (1.0f - ABS_TRACK_LET_GO))) &&
                              ((s->sn_rim_mps[j][q] - s->sn_rf_mps[q]) >= (ABS_TRACK_FOLLOWS * dv)) &&
                              ((rise - abs_maxf(q_rise, 0.0f)) >=
                               abs_maxf(ABS_TRACK_RISE_PA, ABS_TRACK_RISE * s->sn_ps_pa[j][k])));
        }
        stands = stands || ((dv >= ABS_TRACK_DV_MPS) && other && in->pressure_trusted[k] &&
                            ((s->sn_rmax_mps[j][k] - s->sn_rmin_mps[j][k]) < (ABS_TRACK_STILL * dv)) &&
                            held_since(s, j, k));
    }
    return stands;
}

/* Too little slip for its brake (a reading frozen at brake application, or
 * held near no slip by a reference that followed a drifting reading down,
 * with or without noise: wheel_stands needs the aircraft to have slowed, and
 * the slip loop, reading no slip, locks the wheel in 0.15 s on dry). A tyre
 * passes no force without slip, and no more than its curve's initial slope
 * times the slip: the curves are concave up to the peak, and the steepest of
 * the project is Table 1 dry (c1 c2 = 31 a unit of slip; Pacejka's B C D at
 * most 19). A brake whose torque would need mu on a wheel carrying
 * ABS_NOSLIP_LOAD of its share of the weight (K_b P / (R m) = decel_per_pa P
 * against mu g ABS_NOSLIP_LOAD / n) above ABS_NOSLIP_MU0 + ABS_NOSLIP_SLOPE
 * times the read slip cannot hold its wheel at that slip: it turns a rolling
 * wheel deeper within milliseconds. ABS_NOSLIP_MU0 covers the wheel's own
 * deceleration while it dives into slip under the screw's full-speed apply
 * (J dw/dt / (N R): about 0.02), the load ABS_NOSLIP_LOAD (the main wheels
 * carry 0.9 of their share on the reference aircraft); the bound is 0.49
 * MPa at no slip there, 3.6 MPa at 1 %, 9.6 MPa at 3 %. A reading that stays
 * under it for ABS_NOSLIP_PERIODS is no wheel's (firm_no_slip), or every one
 * reads so and the ground speed reads low (thin_every). The brake by its
 * reading above what it read at rest (rest_track) and by its demand, the
 * smaller: a reading biased high under a light demand is no brake. */
#define ABS_NOSLIP_MU0 0.05f
#define ABS_NOSLIP_SLOPE 31.0f
#define ABS_NOSLIP_LOAD 1.2f
#define ABS_G_MPS2 9.81f
#define ABS_NOSLIP_PERIODS 20u
/* the partner reads a slip: below the free-wheel ratio less
 * ABS_NOSLIP_MARGIN_MPS; and only above ABS_NOSLIP_MIN_MPS, where the slip
 * a wheel reads is sharp (0.1 m/s is 0.5 % of it at 20 m/s) */
#define ABS_NOSLIP_MARGIN_MPS 0.1f
#define ABS_NOSLIP_MIN_MPS 20.0f
static bool thin_slip(const abs_prot_t *s, const abs_prot_input_t *in, uint16_t k, uint16_t n, float v)
{
    bool thin = false;
    if ((in->decel_per_pa > 0.0f) && (v > 0.0f) && (n > 0u)) {
        float brake = abs_minf(in->pressure_pa[k] - s->rest_pa[k], in->x2d_prev_pa[k]);
        float slip = abs_maxf(1.0f - ((in->wheel_radius_m * in->wheel_speed_radps[k]) / v), 0.0f);
        float mu = ABS_NOSLIP_MU0 + (ABS_NOSLIP_SLOPE * slip);
        thin = in->pressure_trusted[k] &&
               ((in->decel_per_pa * brake) >= ((mu * ABS_G_MPS2 * ABS_NOSLIP_LOAD) / (float)n));
    }
    return thin;
}

/* The pressure a brake reads at rest (its demand 0: the screw retracted to
 * its stop), the lowest of each stretch at rest: what thin_slip counts as
 * brake is the reading above it. A reading offset from before the screw
 * model starts (present at power-up) is invisible to the screw check, and
 * the slip loop closing on it puts the true brake that far below the
 * reading: counted from 0, an offset of 1.6 MPa read as a brake on a wheel
 * that rolls at no slip, and a healthy wheel speed was condemned at brake
 * application (P10 on dry and wet, P4 on ice, in the run that tried it). */
static void rest_track(abs_prot_t *s, const abs_prot_input_t *in, uint16_t k)
{
    float pk = in->pressure_pa[k];
    if ((in->x2d_prev_pa[k] > 0.0f) || !abs_is_finite(pk)) {
        s->rest_on[k] = false;
    } else if (!s->rest_on[k]) {
        s->rest_on[k] = true;
        s->rest_pa[k] = abs_maxf(pk, 0.0f);
    } else {
        s->rest_pa[k] = abs_maxf(abs_minf(s->rest_pa[k], pk), 0.0f);
    }
}

/* ... wheel k's alone: its partner, braked, reads a slip its brake can hold */
static bool firm_no_slip(const abs_prot_input_t *in, uint16_t k, uint16_t n, float v, const bool *wheel_ok,
                         const bool *thin)
{
    uint16_t q = (uint16_t)(k ^ 1u);
    return thin[k] && (q < n) && wheel_ok[q] && !thin[q] &&
           ((in->wheel_radius_m * in->wheel_speed_radps[q]) < ((v * ABS_FREE_RIM_RATIO) - ABS_NOSLIP_MARGIN_MPS)) &&
           (in->pressure_pa[q] >= ABS_PROT_FREE_BRAKE_PA);
}

/* One wheel's reading drifting off its wheel while the slip loop holds what
 * it reads: the two wheels of a pair read the same slip, and their brakes
 * part. The pair rolls on one runway with one load, so at one slip its tyres
 * pass one force, and a brake balances that force (K_b P = R F - J dw/dt,
 * the last term alike at one read slip): brakes apart by a fifth at equal
 * read slips mean frictions apart by a fifth, one slip read wrong. The
 * wheel whose brake is the lower one is the wrong one, on either side of the
 * peak: a reading drifting up holds its wheel deeper, past the peak, where
 * the friction falls (0.76 locked against 1.17 at the peak on dry); one
 * drifting down holds it shallower, where the friction is lower too. (From
 * a reference below the peak a deeper wheel first gains up to 2 %, never a
 * fifth.) Without this check a reading drifting up 10 rad/s a second holds
 * the slip loop on 0.12 of read slip while its wheel goes from 0.12 to lock
 * in 6 s, found by the overspeed check 0.7-0.9 s after the lock on dry and
 * wet.
 * Only a parting that grew at a drift's pace while the slips stayed equal:
 * the ratio left ABS_PAIR_HELD ABS_PAIR_SLOW_PERIODS or more before it stood
 * at ABS_PAIR_PARTED or below, for ABS_PAIR_PERIODS, without going below
 * ABS_PAIR_DEEP on the way. A brake that differs from its partner's from the
 * start (a gain) never was within; a wheel that runs onto a slicker surface
 * than its partner dives into slip before its loop lets its brake go, and
 * the run restarts; a slip loop's transient (a restart, a limit cycle of
 * slowed EMACs, the slip a biased ground speed gives at low speed) parts the
 * brakes by a third within 70 ms, a drift up or down of 10 rad/s a second
 * by a tenth in 0.14-1.8 s.
 * And this wheel's own brake fell (ABS_PAIR_FELL of its highest in the
 * run): a partner's brake rising alone is not this wheel's fault (a frozen
 * partner reading, which the slip loop raises). Brakes by their smoothed
 * reading and demand: the partner's by the smaller, this one's by the
 * larger, both firm (ABS_PAIR_MIN_PA: on ice the brakes are 0.2-0.3 MPa and
 * the friction curve flat, no parting to see); above ABS_PAIR_MIN_MPS,
 * where a ground speed's offset is a small part of the slip. */
#define ABS_PAIR_SLIP 0.015f
#define ABS_PAIR_DEEPER 0.05f
#define ABS_PAIR_MIN_PA 1.0e6f
#define ABS_PAIR_MIN_MPS 20.0f
#define ABS_PAIR_HELD 0.9f
#define ABS_PAIR_PARTED 0.8f
#define ABS_PAIR_DEEP 0.7f
#define ABS_PAIR_FELL 0.95f
#define ABS_PAIR_SLOW_PERIODS 100u
#define ABS_PAIR_PERIODS 50u
static bool pair_parts(abs_prot_t *s, const abs_prot_input_t *in, uint16_t k, uint16_t n, bool run,
                       const bool *wheel_ok)
{
    uint16_t q = (uint16_t)(k ^ 1u);
    float v = in->ground_speed_mps;
    float lo = 0.0f;
    float hi = 0.0f;
    float ratio = 0.0f;
    bool on = run && (q < n) && (s->sn_have > 0u) && (v > ABS_PAIR_MIN_MPS);
    if (on) {
        lo = abs_minf(s->sn_pf_pa[q], s->sn_xf_pa[q]);
        on = wheel_ok[q] && in->pressure_trusted[k] && in->pressure_trusted[q] && (lo >= ABS_PAIR_MIN_PA) &&
             ((s->sn_rf_mps[k] - s->sn_rf_mps[q]) <= (ABS_PAIR_SLIP * v)) &&
             ((s->sn_rf_mps[q] - s->sn_rf_mps[k]) <= (ABS_PAIR_DEEPER * v));
    }
    if (on) {
        hi = abs_maxf(s->sn_pf_pa[k], s->sn_xf_pa[k]);
        ratio = hi / lo;
        s->pair_hi_pa[k] = abs_maxf(s->pair_hi_pa[k], hi);
        if (ratio >= ABS_PAIR_HELD) {
            s->pair_since[k] = 0u;
        } else if (ratio < ABS_PAIR_DEEP) {
            s->pair_since[k] = ABS_PROT_PAIR_UNSEEN; /* parted too far too fast: a transient */
        } else if (s->pair_since[k] < 60000u) {
            s->pair_since[k] = (uint16_t)(s->pair_since[k] + 1u);
        } else {
            /* saturated (or unseen) */
        }
    } else {
        s->pair_since[k] = ABS_PROT_PAIR_UNSEEN;
        s->pair_hi_pa[k] = 0.0f;
    }
    if (!(on && (ratio <= ABS_PAIR_PARTED) && (s->pair_since[k] >= ABS_PAIR_SLOW_PERIODS) &&
          (s->pair_since[k] != ABS_PROT_PAIR_UNSEEN) && (hi <= (ABS_PAIR_FELL * s->pair_hi_pa[k])))) {
        s->pair_count[k] = 0u;
    } else if (s->pair_count[k] < ABS_PAIR_PERIODS) {
        s->pair_count[k] = (uint16_t)(s->pair_count[k] + 1u);
    } else {
        /* confirmed: held */
    }
    return s->pair_count[k] >= ABS_PAIR_PERIODS;
}

/* A brake its tyre cannot be holding (one wheel's reading frozen, with or
 * without noise on it, while its slip loop drives the brake up: the wheel
 * locks within 25-60 ms at the brakes of dry and wet, 0.3-1.4 s on ice,
 * before the aircraft has slowed enough for wheel_stands). A wheel obeys
 * J dw/dt = R F - K_b P: its tyre's force, as the pressure that balances
 * it, is P + (J / K_b) dw/dt, whatever the slip loop does (tyre_track; a
 * brake swinging 0 to 5.4 MPa on wet over a tyre that passes 2.0-3.2 MPa of
 * it). No tyre passes more
 * than the runway's peak, and the two wheels of a pair roll on one runway
 * with one load. The bound on wheel k's tyre is ABS_TYRE_RATIO times the
 * most of: its partner's force now, the most the partner's has passed (its
 * hold), and k's own most (risen no faster than ABS_TYRE_GROW a second once
 * the pair has agreed, so that a freeze's rise is not its own bound, while a
 * partner that reads wrong from before never sets k's); and
 * ABS_TYRE_MARGIN_PA. A brake above it (its reading above rest, rest_track,
 * and its demand, the smaller) spins the wheel down by (J / K_b) of the
 * excess a second: summed (a CUSUM), the speed the wheel must have lost by
 * now, and a reading that has not lost ABS_TYRE_SLIP of its speed by then is
 * no wheel's. A live wheel whose brake passes what its tyre holds dives at
 * once (833 rad/s^2 a MPa of excess on the reference aircraft), its force
 * still the tyre's. Judged only while the partner's hold has stood for
 * ABS_TYRE_RISEN (a runway turned grippier raises both wheels' forces, not
 * at the same pace) and is firm (ABS_TYRE_FLOOR_PA), and the partner reads
 * a slip at least ABS_TYRE_DEEP of this wheel's (a partner held shallower,
 * on the rising part of its curve, passes less than the runway holds). A
 * hold that jumps ABS_TYRE_JUMP above the one that last stood while its
 * wheel spins up (its tyre passing ABS_TYRE_SPIN more than its brake, which
 * a frozen reading never shows) is a runway turned grippier: the pair agrees
 * again before its own most is rate-limited. A hold that the force
 * has not come within ABS_TYRE_NEAR of for ABS_TYRE_STALE_S starts again (a
 * runway turned slicker; a partner released; the tyres' load rises as the
 * lift falls, by a third on wet in the 3.8 s a partner whose reading read
 * low stood released). The partner's force by its brake's raw reading (a
 * rest taken while its screw still retracts is too high a rest). Filters of
 * ABS_TYRE_SMOOTH_S on the fresh samples; a change no brake and no tyre can
 * give (ABS_TYRE_STEP of the largest pressure) restarts them. */
#define ABS_TYRE_SMOOTH_S 0.005f
#define ABS_TYRE_GROW 0.1f
#define ABS_TYRE_RISE 1.05f
#define ABS_TYRE_RISEN 50u
#define ABS_TYRE_JUMP 1.5f
#define ABS_TYRE_SPIN_PA 0.2e6f
#define ABS_TYRE_SPIN 0.2f
#define ABS_TYRE_DEEP 0.7f
#define ABS_TYRE_LOOP 0.95f
#define ABS_TYRE_DEEP_SLIP 0.005f
#define ABS_TYRE_AGREE 0.1f
#define ABS_TYRE_GAP 10u
#define ABS_TYRE_STEP 2.0f
#define ABS_TYRE_NEAR 0.8f
#define ABS_TYRE_STALE_S 0.5f
#define ABS_TYRE_RATIO 1.2f
#define ABS_TYRE_MARGIN_PA 0.05e6f
#define ABS_TYRE_FLOOR_PA 0.15e6f
#define ABS_TYRE_SLIP 0.1f
/* tyre_track's filters on a usable sample: the wheel's reading, the brake's
 * and the tyre's force as a pressure (ty_pa, the brake and J / K_b dw/dt) */
static void tyre_force(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in, uint16_t k, float w,
                       float b)
{
    float dt = ((float)s->ty_age[k] + 1.0f) * in->dt_s;
    float a = abs_minf(dt / ABS_TYRE_SMOOTH_S, 1.0f);
    float jk = in->spin_per_radps / in->decel_per_pa; /* J / K_b */
    float f;
    if (s->ty_n[k] == 0u) {
        s->ty_wf[k] = w;
        s->ty_pf[k] = b;
        s->ty_pa[k] = b;
        s->ty_hold_pa[k] = abs_maxf(s->ty_hold_pa[k], 0.0f);
    }
    s->ty_wf[k] += (w - s->ty_wf[k]) * a;
    s->ty_pf[k] += (b - s->ty_pf[k]) * a;
    /* a first-order filter lags a ramp by (ABS_TYRE_SMOOTH_S - dt) of its slope */
    f = (jk * (w - s->ty_wf[k])) / abs_maxf(ABS_TYRE_SMOOTH_S - in->dt_s, in->dt_s);
    if (!(fabsf(f) <= (ABS_TYRE_STEP * p->pressure_max_pa))) {
        /* a change no brake and no tyre can give the wheel (a stuck
         * bit's step of 41 rad/s in a sample is 49 MPa of it): the
         * reading is no measure of its tyre until it settles again */
        s->ty_n[k] = 0u;
    }
    s->ty_pa[k] += ((s->ty_pf[k] + f) - s->ty_pa[k]) * a;
}

/* tyre_track's most: the force's hold once settled, started again when the
 * force has not come near it for ABS_TYRE_STALE_S */
static void tyre_hold(abs_prot_t *s, const abs_prot_input_t *in, uint16_t k)
{
    if (s->ty_n[k] < ABS_PROT_TYRE_SETTLE) {
        s->ty_n[k] = (uint16_t)(s->ty_n[k] + 1u);
        s->ty_hold_pa[k] = abs_maxf(s->ty_hold_pa[k], 0.0f);
    } else if (s->ty_pa[k] >= (ABS_TYRE_NEAR * s->ty_hold_pa[k])) {
        s->ty_hold_pa[k] = abs_maxf(s->ty_hold_pa[k], s->ty_pa[k]);
        s->ty_seen[k] = 0u;
    } else if (((float)s->ty_seen[k] * in->dt_s) < ABS_TYRE_STALE_S) {
        s->ty_seen[k] = (uint16_t)(s->ty_seen[k] + s->ty_age[k] + 1u);
    } else {
        /* not near its most for ABS_TYRE_STALE_S: a runway turned
         * slicker, or a brake that no longer tests its tyre; its most
         * starts again from now */
        s->ty_hold_pa[k] = s->ty_pa[k];
        s->ty_seen[k] = 0u;
    }
}

/* tyre_track's verdicts on the most: whether it has stood (ty_stood_pa), the
 * wheel spins up (ty_spun) and the most jumped (ty_jumped) */
static void tyre_stood(abs_prot_t *s, uint16_t k)
{
    if ((s->ty_hold_pa[k] > (ABS_TYRE_RISE * s->ty_mark_pa[k])) || (s->ty_hold_pa[k] < s->ty_mark_pa[k])) {
        s->ty_mark_pa[k] = s->ty_hold_pa[k];
        s->ty_risen[k] = 0u;
    } else if (s->ty_risen[k] < ABS_TYRE_RISEN) {
        s->ty_risen[k] = (uint16_t)(s->ty_risen[k] + s->ty_age[k] + 1u);
    } else {
        s->ty_stood_pa[k] = s->ty_hold_pa[k]; /* its most has stood: the tyre has shown the runway */
    }
    /* a most far above the one that last stood, risen with the wheel
     * spinning up (its tyre's own force, which a frozen reading never
     * shows: its force is its brake): the runway has turned grippier
     * (ice to wet: 0.28 to 1.07 MPa within 6 ms) */
    if ((s->ty_pa[k] - s->ty_pf[k]) >= abs_maxf(ABS_TYRE_SPIN_PA, ABS_TYRE_SPIN * s->ty_pf[k])) {
        s->ty_spun[k] = 0u; /* its tyre passes more than its brake: the wheel spins up */
    } else if (s->ty_spun[k] < ABS_TYRE_RISEN) {
        s->ty_spun[k] = (uint16_t)(s->ty_spun[k] + s->ty_age[k] + 1u);
    } else {
        /* no spin-up lately */
    }
    if ((s->ty_hold_pa[k] > (ABS_TYRE_JUMP * s->ty_stood_pa[k])) && (s->ty_spun[k] < ABS_TYRE_RISEN)) {
        s->ty_stood_pa[k] = s->ty_hold_pa[k];
        s->ty_jumped[k] = 0u;
    } else if (s->ty_jumped[k] < ABS_TYRE_RISEN) {
        s->ty_jumped[k] = (uint16_t)(s->ty_jumped[k] + s->ty_age[k] + 1u);
    } else {
        /* no jump lately */
    }
}

static void tyre_track(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in, uint16_t k,
                       bool fresh)
{
    float w = in->wheel_speed_radps[k];
    float b = in->pressure_pa[k];
    if (!fresh || !abs_is_finite(w + b) || !(in->decel_per_pa > 0.0f)) {
        s->ty_age[k] = (s->ty_age[k] < ABS_TYRE_GAP) ? (uint16_t)(s->ty_age[k] + 1u) : ABS_TYRE_GAP;
        s->ty_n[k] = (s->ty_age[k] >= ABS_TYRE_GAP) ? 0u : s->ty_n[k]; /* a long gap restarts it */
    } else {
        tyre_force(s, p, in, k, w, b);
        tyre_hold(s, in, k);
        tyre_stood(s, k);
        s->ty_age[k] = 0u;
    }
}

static bool tyre_exceeded(abs_prot_t *s, const abs_prot_input_t *in, uint16_t k, uint16_t n,
                          const bool *wheel_ok, bool judge)
{
    uint16_t q = (uint16_t)(k ^ 1u);
    bool on = false;
    float excess = 0.0f;
    if ((q < n) && (s->ty_n[k] >= ABS_PROT_TYRE_SETTLE) && (s->ty_n[q] >= ABS_PROT_TYRE_SETTLE)) {
        float ref = abs_maxf(s->ty_hold_pa[q], s->ty_pa[q]);
        float lim;
        /* the pair has agreed on the runway: both tyres' forces settled
         * (their most stood for ABS_TYRE_RISEN) within ABS_TYRE_AGREE of
         * each other for as long, in this application, both brakes set by
         * their slip loops (their demands below ABS_TYRE_LOOP of the
         * pilot's: a pair held by the pedal agrees on the pedal, not the
         * runway, and a pedal step then parts it) */
        bool agree = in->braking && (s->ty_risen[k] >= ABS_TYRE_RISEN) && (s->ty_risen[q] >= ABS_TYRE_RISEN) &&
                     (s->sn_xf_pa[k] < (ABS_TYRE_LOOP * in->demand_pa)) &&
                     (s->sn_xf_pa[q] < (ABS_TYRE_LOOP * in->demand_pa)) &&
                     (s->ty_pa[q] >= ABS_TYRE_FLOOR_PA) &&
                     (fabsf(s->ty_pa[k] - s->ty_pa[q]) <= (ABS_TYRE_AGREE * abs_maxf(s->ty_pa[k], s->ty_pa[q])));
        float grown;
        if (!in->braking || (s->ty_jumped[k] < ABS_TYRE_RISEN) || (s->ty_jumped[q] < ABS_TYRE_RISEN)) {
            /* a new application, or a new runway (a tyre's most jumped with
             * its wheel spinning up, within ABS_TYRE_RISEN: the loops may
             * hold the two wheels at different slips for a while, on ice
             * turning dry one at 0.2 %, one at 1 %):
             * the pair agrees again */
            s->ty_agree[k] = 0u;
        } else if (agree && (s->ty_agree[k] < ABS_TYRE_RISEN)) {
            s->ty_agree[k] = (uint16_t)(s->ty_agree[k] + 1u);
        } else if (s->ty_agree[k] < ABS_TYRE_RISEN) {
            s->ty_agree[k] = 0u;
        } else {
            /* agreed: held for the application */
        }
        /* its own most: until the pair has agreed, all of it (a partner
         * that reads wrong from before may never pass what this tyre
         * does); after, risen no faster than ABS_TYRE_GROW a second beyond
         * the partner's */
        grown = (s->ty_agree[k] >= ABS_TYRE_RISEN)
                    ? abs_maxf(ref, s->ty_own_pa[k] * (1.0f + (ABS_TYRE_GROW * in->dt_s)))
                    : s->ty_pa[k];
        s->ty_own_pa[k] = abs_minf(abs_maxf(s->ty_own_pa[k], abs_minf(s->ty_pa[k], grown)), s->ty_hold_pa[k]);
        lim = (ABS_TYRE_RATIO * abs_maxf(ref, s->ty_own_pa[k])) + ABS_TYRE_MARGIN_PA;
        excess = abs_minf(s->ty_pa[k] - s->rest_pa[k], in->x2d_prev_pa[k]) - lim;
        /* the partner at least as deep in slip as this wheel reads (a
         * partner held shallower, on the rising part of the curve, passes
         * less than its runway: the automatic reference after ice turns
         * wet can hold the pair at 1 % and 5 %) */
        float v = s->sn_vf_mps;
        bool deep = (s->sn_have > 0u) && (v > 0.0f) &&
                    ((v - s->sn_rf_mps[q]) >= ((ABS_TYRE_DEEP * (v - s->sn_rf_mps[k])) - (ABS_TYRE_DEEP_SLIP * v)));
        on = judge && deep && (s->ty_risen[q] >= ABS_TYRE_RISEN) && wheel_ok[q] && in->pressure_trusted[k] &&
             in->pressure_trusted[q] && (s->ty_hold_pa[q] >= ABS_TYRE_FLOOR_PA) && abs_is_finite(excess);
    }
    /* the speed the wheel must have lost by now if its tyre passed no more
     * than the bound, J / K_b times it (a CUSUM of the excess) */
    s->ty_cusum[k] = on ? abs_maxf(s->ty_cusum[k] + (excess * in->dt_s), 0.0f) : 0.0f;
    return on && (s->ty_cusum[k] >= ((ABS_TYRE_SLIP * in->wheel_speed_radps[k] * in->spin_per_radps) /
                                     in->decel_per_pa));
}

/* a check waits on wheels_follow this period */
static void follow_wait(abs_prot_t *s)
{
    s->fw_deferred = true;
}

/* Every wheel's sensor condemned at once: each released for sensor_release_s
 * (every one read no slip under a brake: they may all be locked), then the
 * channels, with no wheel to follow, hold and go MANUAL (section 1). */
static void condemn_every_wheel(abs_prot_t *s, const abs_prot_params_t *p, uint16_t n, float dt_s)
{
    uint16_t k;
    for (k = 0u; k < n; ++k) {
        if (!s->wheel_bad[k]) {
            s->wheel_bad[k] = true;
            s->frozen_count[k] = 0u;
            s->fault_release[k] = (uint16_t)abs_minf((p->sensor_release_s / dt_s) + 0.5f, 60000.0f);
        }
    }
}

/* true when every one of the n wheels is in the given condition */
static bool all_read(const bool *cond, uint16_t n)
{
    uint16_t k;
    bool every = n > 0u;
    for (k = 0u; k < n; ++k) {
        every = every && cond[k];
    }
    return every;
}

/* true when every braking wheel other than w is in the given condition */
static bool all_others(const bool *cond, const abs_prot_input_t *in, uint16_t w)
{
    uint16_t k;
    if (in->n_wheels < 2u) {
        return false;
    }
    for (k = 0u; k < in->n_wheels; ++k) {
        if ((k != w) && !cond[k]) {
            return false;
        }
    }
    return true;
}

/* The ground speed against the deceleration the brakes imply (analytical
 * redundancy, docs/safety.md section 2): V predicted from the trusted brake
 * pressures (K_b P / (R_g m) each, less the torque that changes the wheels'
 * speed, J dw / (R_g m)) and the aerodynamic drag, and corrected on
 * obs_tau_s by the reading. The innovation is allowed the model's
 * uncertainty (obs_decel_rel of the deceleration and obs_decel_abs_mps2)
 * times obs_tau_s either way. A reading that runs ahead (frozen, with or
 * without noise on it, drifting up, high by a stuck bit) or falls behind
 * (faster than brakes and drag can slow the aircraft: drifting down, low by
 * an offset) is blamed for the landing. */
/* The brakes' model holds this period: feedback from every brake, each
 * pressure trusted, each wheel's reading plausible and its wheel rolling at
 * ABS_OBS_ROLLING of v or more (a wheel in deep slip, a lock or its spin-up,
 * holds its brake static: the brake's torque is then a bound, not the
 * ground's). */
static bool obs_model_holds(const abs_prot_input_t *in, const abs_prot_output_t *o, uint16_t n, float v)
{
    uint16_t k;
    bool holds = (in->rdu_ok[0] || in->rdu_ok[1]) && (in->decel_per_pa > 0.0f) && (n > 0u);
    for (k = 0u; k < n; ++k) {
        holds = holds && in->fb_ok[k] && o->pressure_ok[k] && in->pressure_trusted[k] && o->wheel_ok[k] &&
                ((in->wheel_radius_m * in->wheel_speed_radps[k]) >= (ABS_OBS_ROLLING * v));
    }
    return holds;
}

/* The observer's innovation past its allowance: which reading is wrong. A
 * ground speed that runs ahead makes the slip loop release every brake
 * alike; a wheel whose brake the loop drives well above the others' (its
 * reading stands, frozen over a wheel the brake is locking, whose torque then
 * no longer reaches the ground) is that wheel's reading, and the ground speed
 * is kept. A ground speed that falls behind (slower than the brakes and the
 * drag can make it: the tyres pass on no more than the brake torque, less
 * the wheels' spin-down) is the ground speed's. */
static void obs_alarm(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in, uint16_t n,
                      bool ahead)
{
    uint16_t k;
    uint16_t hi = 0u;
    float p_lo = in->pressure_pa[0];
    for (k = 1u; k < n; ++k) {
        hi = (in->pressure_pa[k] > in->pressure_pa[hi]) ? k : hi;
        p_lo = abs_minf(p_lo, in->pressure_pa[k]);
    }
    uint16_t follow = ahead ? wheels_follow(s, n, false) : ABS_FOLLOW_MOVING;
    if (ahead && (n > 1u) && ((in->pressure_pa[hi] - p_lo) > ABS_OBS_ASYM_PA)) {
        condemn_wheel(s, p, in, hi, n);
        s->obs_on = false;
    } else if (follow == ABS_FOLLOW_STILL) {
        /* the brakes' torque does not reach the ground, and no wheel's
         * reading follows the aircraft: every wheel locked under frozen
         * readings, not a ground speed that runs ahead */
        condemn_every_wheel(s, p, n, in->dt_s);
        s->obs_on = false;
    } else if (follow == ABS_FOLLOW_MOVING) {
        s->ground_bad |= ABS_PROT_GROUND_CROSS;
        s->obs_on = false;
    } else {
        follow_wait(s); /* not known yet: the observer runs on and alarms again */
    }
}

/* One period of the observer on a reading it judges: the prediction
 * corrected on tau, the innovation smoothed and held to its allowance. */
static void observe(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in, uint16_t n, float v,
                    float a, float allow, float tau, float spin)
{
    s->v_obs_mps += ((v - s->v_obs_mps) * (in->dt_s / tau)) - (a * in->dt_s) -
                    (in->spin_per_radps * spin);
    /* the innovation, smoothed on ABS_OBS_SMOOTH_S against the reading's noise */
    s->obs_e_mps += ((v - s->v_obs_mps) - s->obs_e_mps) * (in->dt_s / ABS_OBS_SMOOTH_S);
    if (s->obs_settle > 0u) {
        s->obs_settle = (uint16_t)(s->obs_settle - 1u);
        s->obs_e_mps = 0.0f;
    } else if ((s->obs_e_mps > allow) || (s->obs_e_mps < -allow)) {
        obs_alarm(s, p, in, n, s->obs_e_mps > 0.0f);
    } else {
        /* within the model's uncertainty */
    }
}

/* The deceleration the brakes (sum: their pressures) and the drag at v imply,
 * and the observer's allowance on it. */
static float obs_decel(const abs_prot_input_t *in, float sum, float v)
{
    return (in->decel_per_pa * sum) + (in->drag_per_v2 * v * v);
}

static float obs_allow(const abs_prot_params_t *p, float a)
{
    return ((p->obs_decel_rel * a) + p->obs_decel_abs_mps2) * p->obs_tau_s;
}

static void ground_observer(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                            const abs_prot_output_t *o, uint16_t n)
{
    uint16_t k;
    float v = in->ground_speed_mps;
    float sum = 0.0f;
    float spin = 0.0f; /* the wheels' change of speed this period: J dw / R_g of it is not on the ground */
    bool reading = o->ground_ok && (v > p->lock_min_speed_mps);
    /* a reading the rate check refuses for a while (a step: an offset's
     * onset, a spike) is bridged by the prediction, so that the reading it
     * comes back at is judged against it */
    bool coast = !reading && s->obs_on && (s->ground_bad == 0u) && (s->ground.bad_countdown > 0u) &&
                 (s->obs_coast < ABS_OBS_COAST_PERIODS);
    /* the first reading believed after the bridge, at any speed (a reading
     * stuck at 0 too), is judged against the bridge */
    bool back = o->ground_ok && s->obs_on && (s->obs_coast > 0u);
    float vref = (reading && !back) ? v : s->v_obs_mps;
    for (k = 0u; k < n; ++k) {
        sum += in->pressure_pa[k];
        spin += in->wheel_speed_radps[k] - s->obs_w_prev[k];
        s->obs_w_prev[k] = in->wheel_speed_radps[k];
    }
    if (!(reading || coast || back) || !obs_model_holds(in, o, n, vref)) {
        s->obs_on = false;
    } else if (!s->obs_on) {
        s->obs_on = true;
        s->v_obs_mps = v;
        s->obs_e_mps = 0.0f;
        s->obs_coast = 0u;
        s->obs_settle = ABS_OBS_SETTLE_PERIODS;
    } else if (back && (fabsf(v - s->v_obs_mps) > (obs_allow(p, obs_decel(in, sum, vref)) + p->ground_noise_mps))) {
        /* the reading the rate check refused comes back where the aircraft
         * cannot be: the reading stepped (an offset's onset, a stuck or
         * flipped bit, a reading stuck at 0), not the aircraft */
        s->ground_bad |= ABS_PROT_GROUND_STEP;
        s->obs_on = false;
        s->obs_coast = 0u;
    } else if (back && !reading) {
        s->obs_on = false; /* back where the bridge is, below the observer's speeds */
    } else if (!reading) {
        s->v_obs_mps -= (obs_decel(in, sum, vref) * in->dt_s) + (in->spin_per_radps * spin);
        s->obs_coast = (uint16_t)(s->obs_coast + 1u);
    } else {
        float a = obs_decel(in, sum, v);
        /* settling: the first sample's noise (0.1 m/s rms is ordinary, and
         * 4 sigma passes the allowance at 0.2 m/s^2) averaged out on
         * ABS_OBS_SMOOTH_S before anything is judged */
        float tau = (s->obs_settle > 0u) ? ABS_OBS_SMOOTH_S : p->obs_tau_s;
        s->obs_coast = 0u;
        observe(s, p, in, n, v, a, obs_allow(p, a), tau, spin);
    }
}

/* Every wheel reading too little slip for its brake (thin_slip) for
 * ABS_NOSLIP_PERIODS: the ground speed reads low (a drift down, an offset, a
 * gain) if the wheels follow the aircraft, every wheel speed if none does;
 * not known yet: judged again next period. Without it, a ground speed
 * drifting down 2 m/s^2 with the automatic reference drives both references
 * to the search's floor and locks both wheels for 2.4 s with the caution
 * off, and thin_slip alone condemns one healthy wheel speed for it. Judged by
 * wheels_follow once the ground speed has fallen twice ABS_TRACK_DV_MPS since
 * the readings began to disagree with the brakes. */
static void thin_every(abs_prot_t *s, const abs_prot_params_t *p, uint16_t n, float dt_s, const bool *thin)
{
    if (!all_read(thin, n)) {
        s->thin_count = 0u;
    } else if (s->thin_count < ABS_NOSLIP_PERIODS) {
        if (s->thin_count == 0u) {
            s->thin_v_mps = s->sn_vf_mps;
        }
        s->thin_count = (uint16_t)(s->thin_count + 1u);
    } else if ((s->thin_v_mps - s->sn_vf_mps) < (2.0f * ABS_TRACK_DV_MPS)) {
        /* judged once both snapshots have been taken since it began: a rim
         * that moved before, or whose smoothing settled after a freeze, is
         * no evidence of a live wheel now */
    } else {
        uint16_t follow = wheels_follow(s, n, false);
        if (follow == ABS_FOLLOW_STILL) {
            condemn_every_wheel(s, p, n, dt_s);
            s->thin_count = 0u;
        } else if (follow == ABS_FOLLOW_MOVING) {
            s->ground_bad |= ABS_PROT_GROUND_CROSS;
            s->thin_count = 0u;
        } else {
            follow_wait(s);
        }
    }
}

/* A wheel speed condemned by a cross check is believed again once it reads
 * like a live wheel: its reading has moved ABS_READMIT_MOVE_MPS from where it
 * stood when condemned (a frozen reading, with or without noise on it, does
 * not), and then for ABS_READMIT_PERIODS fresh samples, and as long as the
 * ground speed takes to fall ABS_READMIT_DV_MPS, it has passed its range and
 * rate checks, stood no faster than the overspeed limit, and either moved by
 * ABS_TRACK_STILL of that fall (it follows the aircraft, or spins up) or read
 * a lock (below lock_ratio V: the locked-wheel check then releases it, and a
 * reading that does not spin up is condemned again at release_timeout_s).
 * ABS_PROT_READMITS times a landing; after, it stays condemned. A freeze of
 * the RDU's wheel data that ends (a fraction of a second, a restart of the
 * RDU) would otherwise cost anti-skid for the rest of the landing: the
 * pilot's manual technique on wet from 45 m/s, 2.8 x the oracle, even with
 * the freeze found within 0.17 s. */
#define ABS_READMIT_MOVE_MPS 1.0f
#define ABS_READMIT_PERIODS 500u
#define ABS_READMIT_DV_MPS 0.3f
static void readmit_wheel(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in, uint16_t k,
                          bool judge)
{
    float v = s->sn_vf_mps;
    float rim = in->wheel_radius_m * in->wheel_speed_radps[k];
    if (!s->wheel_bad[k]) {
        s->ra_armed[k] = false;
    } else if (!s->ra_armed[k]) {
        s->ra_armed[k] = true;
        s->ra_moved[k] = false;
        s->ra_count[k] = 0u;
        s->ra_r0_mps[k] = s->sn_rf_mps[k];
    } else if (!judge || (s->sn_have == 0u) || (s->ra_left[k] == 0u)) {
        s->ra_count[k] = 0u;
    } else {
        bool plausible = (s->wheel[k].bad_countdown == 0u) && in->wheel_valid[k] &&
                         (rim <= ((p->overspeed_ratio * v) + p->overspeed_margin_mps));
        s->ra_moved[k] = s->ra_moved[k] || (fabsf(s->sn_rf_mps[k] - s->ra_r0_mps[k]) >= ABS_READMIT_MOVE_MPS);
        if (!(plausible && s->ra_moved[k])) {
            s->ra_count[k] = 0u;
        } else {
            float fall;
            if (s->ra_count[k] == 0u) {
                s->ra_vw_mps[k] = v;
                s->ra_rw_mps[k] = s->sn_rf_mps[k];
            }
            s->ra_count[k] = (s->ra_count[k] < ABS_READMIT_PERIODS) ? (uint16_t)(s->ra_count[k] + 1u)
                                                                    : ABS_READMIT_PERIODS;
            fall = s->ra_vw_mps[k] - v;
            if ((s->ra_count[k] >= ABS_READMIT_PERIODS) && (fall >= ABS_READMIT_DV_MPS) &&
                ((rim < (p->lock_ratio * v)) ||
                 (fabsf(s->ra_rw_mps[k] - s->sn_rf_mps[k]) >= (ABS_TRACK_STILL * fall)))) {
                s->wheel_bad[k] = false;
                s->ra_armed[k] = false;
                s->ra_left[k] = (uint16_t)(s->ra_left[k] - 1u);
            }
        }
    }
}

/* The brakes' torque against the aircraft's deceleration. No tyre force
 * pushes the aircraft on (a wheel is not driven), so the fall of the ground
 * speed, less the drag's, is at least what the tyres of the wheels that roll
 * pass: K_b P + J dw/dt over R_g each, K_b P / (R_g m) = decel_per_pa P of
 * the aircraft's deceleration, J dw / (R_g m) = spin_per_radps dw of its
 * speed (a wheel that dives into slip takes its brake's excess itself, and
 * its reading shows it). A locked wheel's brake holds it static, its torque a
 * bound, so a wheel that reads rolling (ABS_OBS_ROLLING of V) and whose brake
 * does not reach the ground is a wheel whose reading is wrong: frozen, with
 * or without noise on it, over a wheel the slip loop has locked. The ratio
 * of the fall to the brakes' is learnt while every wheel rolls under firm
 * brakes (ABS_BG_LEARN_S: the BCU's mass and K_b may be 20 % off each,
 * and the thrust, the nose wheel and a slope are in it), and a CUSUM sums
 * the brakes' excess over the fall past ABS_BG_REL of that ratio and
 * ABS_BG_ABS_MPS2; unlearnt, the ratio is taken at ABS_BG_KAPPA_MIN. All on
 * the signals smoothed alike (snapshot, ABS_TRACK_SMOOTH_S). At
 * ABS_BG_THRESHOLD_MPS it decides, once the ground speed has fallen
 * ABS_BG_DV_MPS since the sum left 0: the rims that stood within
 * ABS_BG_STILL of that fall are no wheel's (a live rim follows the aircraft,
 * and a live wheel whose brake passes its tyre dives out of the sum), every
 * one of them if every wheel stood. Rims that moved leave it to the other
 * checks (a pressure reading high, a ground speed that runs ahead: the
 * observer). */
#define ABS_BG_LEARN_S 0.5f
#define ABS_BG_LEARN_MIN_MPS2 1.5f
#define ABS_BG_LEARN_PERIODS 200u
#define ABS_BG_KAPPA_MIN 0.6f
#define ABS_BG_KAPPA_MAX 1.6f
#define ABS_BG_REL 0.15f
#define ABS_BG_ABS_MPS2 0.3f
#define ABS_BG_THRESHOLD_MPS 0.05f
#define ABS_BG_DV_MPS 0.2f
#define ABS_BG_STILL 0.25f
#define ABS_BG_RAW_MPS 1.2f
#define ABS_BG_FAST 3.0f
#define ABS_BG_FAST_DV_MPS 0.05f
/* the smoothed signals settle after a start of the snapshots: 3 of ABS_TRACK_SMOOTH_S at 1 ms (their
 * first sample's noise, 0.1 m/s, drew a 0.035 m/s sum on pilot/partial_noisy_wet) */
#define ABS_BG_SETTLE_PERIODS 150u
static uint16_t bg_rolling(const abs_prot_t *s, const abs_prot_input_t *in, const abs_prot_output_t *o,
                           uint16_t n)
{
    uint16_t k;
    uint16_t set = 0u;
    for (k = 0u; k < n; ++k) {
        if (in->rdu_ok[k / 2u] && o->wheel_ok[k] && in->fb_fresh[k] && o->pressure_ok[k] && in->pressure_trusted[k] &&
            (s->sn_rf_mps[k] >= (ABS_OBS_ROLLING * s->sn_vf_mps))) {
            set |= (uint16_t)(1u << k);
        }
    }
    return set;
}

/* the rims of set that stood since the sum left 0 (a bit each): smoothed,
 * within ABS_BG_STILL of the fall, and raw within ABS_BG_RAW_MPS (a wheel in
 * a slip loop's limit cycle swings 4.5 m/s at 25 Hz, which the smoothing
 * hides, and its brake's torque passes the ground in phase with the swing:
 * the balance, rectified by the CUSUM, can reach its threshold on a
 * fault-free stop; a reading frozen with 0.44 rad/s of noise on it spans
 * 0.8 m/s over 100 samples) */
static uint16_t bg_stood(const abs_prot_t *s, uint16_t set, uint16_t n, float fall)
{
    uint16_t k;
    uint16_t stood = 0u;
    for (k = 0u; k < n; ++k) {
        if (((set & (1u << k)) != 0u) && (fabsf(s->bg_r0_mps[k] - s->sn_rf_mps[k]) <= (ABS_BG_STILL * fall)) &&
            ((s->bg_rmax_mps[k] - s->bg_rmin_mps[k]) <= ABS_BG_RAW_MPS)) {
            stood |= (uint16_t)(1u << k);
        }
    }
    return stood;
}

/* every raw rim of set within ABS_BG_RAW_MPS since the sum left 0 */
static bool bg_raw_still(const abs_prot_t *s, uint16_t set, uint16_t n)
{
    uint16_t k;
    bool still = true;
    for (k = 0u; k < n; ++k) {
        still = still && (((set & (1u << k)) == 0u) || ((s->bg_rmax_mps[k] - s->bg_rmin_mps[k]) <= ABS_BG_RAW_MPS));
    }
    return still;
}

/* The aircraft does not speed up under its brakes: with the pedal pressed
 * on the ground, the smoothed ground speed risen ABS_GROUND_RISE_MPS above
 * the newest snapshot (within ABS_TRACK_DV_MPS of its lowest since), while no
 * rim rose by ABS_GROUND_RISE_RIMS of that (a wheel rolls with the aircraft:
 * had the aircraft sped up, the free wheels would have too), is the reading's
 * (a drift up, slower than the rate check sees). Without this check a ground
 * speed drifting up at 1.2 m/s^2 after the observer has condemned a wheel
 * for it holds both brakes released for 3 s under a 10 MPa pedal (P5). */
#define ABS_GROUND_RISE_MPS 1.0f
#define ABS_GROUND_RISE_RIMS 0.5f
static void ground_rises(abs_prot_t *s, const abs_prot_input_t *in, uint16_t n, bool ground_ok)
{
    uint16_t k;
    float rise = s->sn_vf_mps - s->sn_v_mps[0];
    bool rims_stay = n > 0u;
    for (k = 0u; k < n; ++k) {
        rims_stay = rims_stay && ((s->sn_rf_mps[k] - s->sn_rim_mps[0][k]) < (ABS_GROUND_RISE_RIMS * rise));
    }
    if (ground_ok && in->wow && in->braking && (s->sn_have > 0u) && (rise > ABS_GROUND_RISE_MPS) && rims_stay) {
        s->ground_bad |= ABS_PROT_GROUND_RISE;
    }
}

/* A wheel's reading that the rate check refused and then took further from
 * where it was than one period's allowance (wheel_accel_max_radps2 dt; a
 * spike that ends comes back where it was) stepped: remembered for
 * ABS_WHEEL_STEP_MEMORY periods, long enough for the overspeed check to
 * confirm. Returns whether a step is remembered. */
#define ABS_WHEEL_STEP_MEMORY 250u
static bool wheel_step_track(abs_prot_t *s, uint16_t k, bool stepped)
{
    if (stepped) {
        s->wheel_stepped[k] = ABS_WHEEL_STEP_MEMORY;
    } else if (s->wheel_stepped[k] > 0u) {
        s->wheel_stepped[k] = (uint16_t)(s->wheel_stepped[k] - 1u);
    } else {
        /* no step remembered */
    }
    return s->wheel_stepped[k] > 0u;
}

/* every brake of set rose (smoothed reading) by max(ABS_TRACK_RISE_PA, ABS_TRACK_RISE of it) since then */
static bool bg_brakes_rose(const abs_prot_t *s, uint16_t set, uint16_t n)
{
    uint16_t k;
    bool rose = true;
    for (k = 0u; k < n; ++k) {
        rose = rose && (((set & (1u << k)) == 0u) ||
                        ((s->sn_pf_pa[k] - s->bg_p0_pa[k]) >= abs_maxf(ABS_TRACK_RISE_PA, ABS_TRACK_RISE * s->bg_p0_pa[k])));
    }
    return rose;
}

/* the brakes' share of the fall this period: each rolling brake's
 * deceleration less what changed its wheel's speed */
static float bg_predict(const abs_prot_t *s, const abs_prot_input_t *in, uint16_t set, uint16_t n, float span)
{
    uint16_t k;
    float pred = 0.0f;
    for (k = 0u; k < n; ++k) {
        if ((set & (1u << k)) != 0u) {
            float brake = abs_maxf(s->sn_pf_pa[k], 0.0f); /* a trusted reading: linear, unlike a min with x_2d */
            pred += (in->decel_per_pa * brake * span) +
                    ((in->spin_per_radps * (s->sn_rf_mps[k] - s->bg_rf_mps[k])) / in->wheel_radius_m);
        }
    }
    return pred;
}

/* the ratio of the fall to the brakes' share, learnt while every wheel rolls
 * and the sum stands at 0; ABS_BG_KAPPA_MIN until it is learnt */
static float bg_kappa(abs_prot_t *s, uint16_t set, uint16_t every, float net, float pred, float span)
{
    float kappa = ABS_BG_KAPPA_MIN;
    if ((set == every) && (s->bg_cusum_mps <= 0.0f) && (pred >= (ABS_BG_LEARN_MIN_MPS2 * span))) {
        float a = span / ABS_BG_LEARN_S;
        s->bg_net_mps2 += ((net / span) - s->bg_net_mps2) * a;
        s->bg_pred_mps2 += ((pred / span) - s->bg_pred_mps2) * a;
        s->bg_learnt = (s->bg_learnt < ABS_BG_LEARN_PERIODS) ? (uint16_t)(s->bg_learnt + 1u) : ABS_BG_LEARN_PERIODS;
    }
    if ((s->bg_learnt >= ABS_BG_LEARN_PERIODS) && (s->bg_pred_mps2 > 0.0f)) {
        kappa = abs_clampf(s->bg_net_mps2 / s->bg_pred_mps2, ABS_BG_KAPPA_MIN, ABS_BG_KAPPA_MAX) *
                (1.0f - ABS_BG_REL);
    }
    return kappa;
}

/* the sum leaving 0 starts the rims' and brakes' record (x, this period's
 * excess), and every raw rim's range is kept since */
static void bg_record(abs_prot_t *s, const abs_prot_input_t *in, uint16_t set, uint16_t n, float x)
{
    uint16_t k;
    if ((s->bg_cusum_mps <= 0.0f) && (x > 0.0f)) {
        s->bg_set = set;
        s->bg_v0_mps = s->bg_vf_mps;
        for (k = 0u; k < n; ++k) {
            s->bg_r0_mps[k] = s->bg_rf_mps[k];
            s->bg_p0_pa[k] = s->sn_pf_pa[k];
            s->bg_rmin_mps[k] = in->wheel_radius_m * in->wheel_speed_radps[k];
            s->bg_rmax_mps[k] = s->bg_rmin_mps[k];
        }
    }
    for (k = 0u; k < n; ++k) {
        float rim = in->wheel_radius_m * in->wheel_speed_radps[k];
        s->bg_rmin_mps[k] = abs_minf(s->bg_rmin_mps[k], rim);
        s->bg_rmax_mps[k] = abs_maxf(s->bg_rmax_mps[k], rim);
    }
}

/* the sum at its threshold: the rims that stood condemned once the ground
 * speed has fallen ABS_BG_DV_MPS (or at once, when overwhelming) */
static void bg_verdict(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in, uint16_t set,
                       uint16_t n, float v)
{
    uint16_t k;
    uint16_t every = (uint16_t)((1u << n) - 1u);
    float fall = s->bg_v0_mps - v;
    uint16_t stood = bg_stood(s, set, n, fall);
    if ((fall < ABS_BG_DV_MPS) && (fall >= ABS_BG_FAST_DV_MPS) &&
        (s->bg_cusum_mps >= (ABS_BG_FAST * ABS_BG_THRESHOLD_MPS)) &&
        (set == every) && bg_raw_still(s, set, n) && bg_brakes_rose(s, set, n)) {
        /* overwhelming: the brakes' share ABS_BG_FAST times the
         * threshold past the fall, every raw reading still and every
         * brake driven up by its slip loop (a ground speed that runs
         * ahead has them let go), and the ground speed falling (the
         * locked tyres still slow the aircraft; one that stands is
         * no witness): on ice the 0.2 m/s of fall takes 0.4 s, and a
         * frozen rim's smoothing settles for 0.15 s */
        fall = ABS_BG_DV_MPS;
        stood = set;
    }
    s->bg_cusum_mps = abs_minf(s->bg_cusum_mps, ABS_BG_FAST * ABS_BG_THRESHOLD_MPS); /* held while it waits */
    if ((fall < ABS_BG_DV_MPS) || (stood == 0u)) {
        /* not known yet, or rims that moved: the other checks' */
    } else if (stood == every) {
        condemn_every_wheel(s, p, n, in->dt_s);
        s->bg_cusum_mps = 0.0f;
    } else {
        for (k = 0u; k < n; ++k) {
            if ((stood & (1u << k)) != 0u) {
                condemn_wheel(s, p, in, k, n);
            }
        }
        s->bg_cusum_mps = 0.0f;
    }
}

/* one period of brakes_reach_ground while it runs: the brakes' share of the
 * fall against the fall, summed (a CUSUM), and judged at its threshold */
static void bg_balance(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                       const abs_prot_output_t *o, uint16_t n, float v)
{
    uint16_t set = bg_rolling(s, in, o, n);
    uint16_t every = (uint16_t)((1u << n) - 1u);
    float span = in->dt_s; /* since the last fresh sample: a gap restarts the snapshots */
    float pred = bg_predict(s, in, set, n, span);
    float net = (s->bg_vf_mps - v) - (in->drag_per_v2 * v * v * span);
    float kappa = bg_kappa(s, set, every, net, pred, span);
    float x = (kappa * pred) - net - (ABS_BG_ABS_MPS2 * span);
    bg_record(s, in, set, n, x);
    s->bg_cusum_mps = ((set == s->bg_set) && abs_is_finite(x)) ? abs_maxf(s->bg_cusum_mps + x, 0.0f) : 0.0f;
    if (s->bg_cusum_mps >= ABS_BG_THRESHOLD_MPS) {
        bg_verdict(s, p, in, set, n, v);
    }
}

static void brakes_reach_ground(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                                const abs_prot_output_t *o, uint16_t n, bool fresh)
{
    uint16_t k;
    float v = s->sn_vf_mps;
    bool run = fresh && s->bg_on && (s->bg_settle == 0u) && in->braking && (n > 0u) &&
               (in->decel_per_pa > 0.0f) && (v > p->lock_min_speed_mps);
    if (!run) {
        s->bg_cusum_mps = 0.0f;
        s->bg_settle = (fresh && s->bg_on) ? ((s->bg_settle > 0u) ? (uint16_t)(s->bg_settle - 1u) : 0u)
                                            : ABS_BG_SETTLE_PERIODS;
    } else {
        bg_balance(s, p, in, o, n, v);
    }
    s->bg_on = fresh;
    s->bg_vf_mps = v;
    for (k = 0u; k < n; ++k) {
        s->bg_rf_mps[k] = s->sn_rf_mps[k];
    }
}

/* One period of abs_prot_step: its inputs' shorthands and the per-wheel
 * findings its phases pass on (on the caller's stack) */
typedef struct {
    uint16_t n;
    float dt;
    float r;
    float v;  /* the ground speed's reading */
    /* a bank whose frames come and whose RDU does not flag the ground speed
     * invalid carries it */
    bool ground_valid;
    bool ground_fresh;
    float vmax; /* the fastest plausible wheel (spin-up loop), for the wheel-based estimate */
    bool over[ABS_MAX_WHEELS];
    bool no_slip[ABS_MAX_WHEELS]; /* braked, reading no slip at all */
    bool released_now[ABS_MAX_WHEELS];
    bool stuck[ABS_MAX_WHEELS];
    bool repeating[ABS_MAX_WHEELS];
    bool stands[ABS_MAX_WHEELS];
    bool thin[ABS_MAX_WHEELS]; /* too little slip for its brake */
    bool judged[ABS_MAX_WHEELS]; /* the cross checks ran on it */
    bool stepped[ABS_MAX_WHEELS]; /* its reading stepped lately */
} prot_period_t;

/* plausibility: range and rate of every new sample */
static void prot_plausibility(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                              abs_prot_output_t *o, prot_period_t *c)
{
    uint16_t k;
    float dt = c->dt;
    (void)signal_check(s, &s->ground, c->v, c->ground_fresh, p->ground_speed_max_mps, p->ground_accel_max_mps2,
                       p->ground_noise_mps, dt, p->reseed_periods, p->recover_periods);
    for (k = 0u; k < c->n; ++k) {  /* channels beyond n_wheels are never read */
        bool refusing = s->wheel[k].have && (s->wheel[k].bad_countdown > 0u);
        float from = s->wheel[k].last_good;
        (void)signal_check(s, &s->wheel[k], in->wheel_speed_radps[k], in->rdu_fresh[k / 2u] && in->wheel_valid[k],
                           p->wheel_speed_max_radps, p->wheel_accel_max_radps2, 0.0f, dt, p->reseed_periods,
                           p->recover_periods);
        c->stepped[k] = wheel_step_track(s, k, refusing && (s->wheel[k].age == 0u) &&
                                                   (fabsf(in->wheel_speed_radps[k] - from) >
                                                    (p->wheel_accel_max_radps2 * dt)));
        (void)signal_check(s, &s->pressure[k], in->pressure_pa[k], in->fb_fresh[k],
                           p->pressure_max_pa, p->pressure_rate_max_pa_s, 0.0f, dt, p->reseed_periods,
                           p->recover_periods);
        o->wheel_ok[k] = (s->wheel[k].bad_countdown == 0u) && !s->wheel_bad[k] && in->wheel_valid[k];
        o->pressure_ok[k] = s->pressure[k].bad_countdown == 0u;
    }
    o->ground_ok = (s->ground.bad_countdown == 0u) && (s->ground_bad == 0u) && c->ground_valid;
}

/* the cross checks' rules on wheel k: faster than the aircraft, stuck, no
 * slip, standing, its pair parted or its tyre exceeded */
static void prot_wheel_rules(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                             const abs_prot_output_t *o, prot_period_t *c, uint16_t k)
{
    uint16_t n = c->n;
    float r = c->r;
    float v = c->v;
    float w = in->wheel_speed_radps[k];
    bool usable = in->rdu_ok[k / 2u] && o->wheel_ok[k] && o->ground_ok && in->braking;
    c->over[k] = usable && ((r * w) > ((p->overspeed_ratio * v) + p->overspeed_margin_mps));
    c->no_slip[k] = usable && ((r * w) >= v);
    s->over_count[k] = c->over[k] ? (uint16_t)(s->over_count[k] + 1u) : 0u;
    /* stuck: rolling (not a lock, which the locked-wheel check owns) and
     * braked. A period without a fresh sample repeats the last one too,
     * but only until the bank times out (sensor_timeout_periods, 20 by
     * default, fewer than the 30 repeats needed) and the count restarts. */
    if (usable && (w == s->frozen_last[k]) && (v > p->lock_min_speed_mps) &&
        ((r * w) >= (p->lock_ratio * v))) {
        if (s->frozen_count[k] == 0u) {
            s->frozen_v[k] = v; /* the aircraft's speed at the first repeat */
        }
        s->frozen_count[k] = (uint16_t)(s->frozen_count[k] + 1u);
        c->repeating[k] = true;
        c->stuck[k] = (s->frozen_count[k] >= p->frozen_confirm_periods) && ((s->frozen_v[k] - v) >= p->frozen_dv_mps);
    } else {
        s->frozen_count[k] = 0u;
        s->frozen_last[k] = w;
    }
    c->stands[k] = usable && (v > ABS_TRACK_MIN_MPS) && ((r * w) >= (p->lock_ratio * v)) &&
                   wheel_stands(s, in, k, n, o->wheel_ok);
    if (!firm_no_slip(in, k, n, v, o->wheel_ok, c->thin)) {
        s->noslip_count[k] = 0u;
    } else if (s->noslip_count[k] < ABS_NOSLIP_PERIODS) {
        s->noslip_count[k] = (uint16_t)(s->noslip_count[k] + 1u);
    } else {
        /* confirmed: held */
    }
    c->stands[k] = c->stands[k] || (s->noslip_count[k] >= ABS_NOSLIP_PERIODS);
    c->stands[k] = pair_parts(s, in, k, n, usable && ((r * w) >= (p->lock_ratio * v)), o->wheel_ok) || c->stands[k];
    c->stands[k] = tyre_exceeded(s, in, k, n, o->wheel_ok,
                                 usable && (v > p->lock_min_speed_mps) && ((r * w) >= (ABS_OBS_ROLLING * v))) ||
                   c->stands[k];
    c->judged[k] = usable;
}

/* cross checks: a wheel faster than the aircraft; a reading stuck */
static void prot_cross_checks(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                              const abs_prot_output_t *o, prot_period_t *c)
{
    uint16_t k;
    for (k = 0u; k < c->n; ++k) {
        rest_track(s, in, k);
        tyre_track(s, p, in, k, in->rdu_fresh[k / 2u] && in->wheel_valid[k] && (s->wheel[k].age == 0u));
        c->thin[k] = in->rdu_ok[k / 2u] && o->wheel_ok[k] && o->ground_ok && in->braking &&
                     (c->v > ABS_NOSLIP_MIN_MPS) && thin_slip(s, in, k, c->n, c->v);
    }
    thin_every(s, p, c->n, c->dt, c->thin);
    for (k = 0u; k < c->n; ++k) {
        prot_wheel_rules(s, p, in, o, c, k);
    }
}

/* wheel k faster than the aircraft for overspeed_confirm_periods: its
 * sensor, every wheel's, or the ground speed */
static void prot_overspeed(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                           const prot_period_t *c, uint16_t k)
{
    uint16_t n = c->n;
    float dt = c->dt;
    if (s->over_count[k] >= p->overspeed_confirm_periods) {
        if (all_others(c->over, in, k) && all_read(c->stepped, n)) {
            /* every wheel's reading stepped above the aircraft together:
             * the RDU's wheel data (a bit flipped on every wheel), not
             * the ground speed. Blaming the ground speed would let the slip
             * loops brake on readings 54 m/s above wheels that lock on ice
             * for 4 s under a 10 MPa pedal */
            condemn_every_wheel(s, p, n, dt);
            s->over_count[k] = 0u;
        } else if (all_others(c->over, in, k) || all_others(c->no_slip, in, k)) {
            /* every wheel faster than the aircraft, or the others braked
             * and reading no slip at all: the ground speed, unless no
             * wheel follows the aircraft (then every wheel speed); not
             * known yet: judged again next period */
            uint16_t follow = wheels_follow(s, n, false);
            if (follow == ABS_FOLLOW_STILL) {
                condemn_every_wheel(s, p, n, dt);
                s->over_count[k] = 0u;
            } else if (follow == ABS_FOLLOW_MOVING) {
                s->ground_bad |= ABS_PROT_GROUND_CROSS;
                s->over_count[k] = 0u;
            } else {
                follow_wait(s); /* wait for the ground speed to fall */
            }
        } else {
            condemn_wheel(s, p, in, k, n);
            s->over_count[k] = 0u;
        }
    }
}

/* the cross checks' verdicts: every wheel's rims frozen or reading no slip,
 * then each wheel stuck, standing or too fast */
static void prot_cross_verdicts(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                                const prot_period_t *c)
{
    uint16_t k;
    uint16_t n = c->n;
    float dt = c->dt;
    float v = c->v;
    if (all_read(c->judged, n) && (v > ABS_TRACK_MIN_MPS) && rims_frozen(s, n)) {
        condemn_every_wheel(s, p, n, dt);
    }
    if (all_read(c->no_slip, n) && (v > p->lock_min_speed_mps) && (wheels_follow(s, n, false) == ABS_FOLLOW_STILL)) {
        /* every braked wheel reads no slip, and none follows the aircraft
         * (which still moves: rims and ground speed at 0 are a stop) */
        condemn_every_wheel(s, p, n, dt);
    }
    for (k = 0u; k < n; ++k) {
        if ((c->stuck[k] && !all_others(c->repeating, in, k)) || c->stands[k]) {
            /* one reading stuck while another is alive; every reading
             * repeating at once is the RDU's data, not one sensor: left to the
             * other checks (condemning every wheel for the landing leaves no
             * wheel to follow: a stop of 90 x the oracle) */
            condemn_wheel(s, p, in, k, n);
        }
        prot_overspeed(s, p, in, c, k);
    }
}

/* the free wheels' slip: true while every wheel reads one with its brake
 * off, the sum of their slips through slip_sum */
static bool prot_free_slip(const abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                           const abs_prot_output_t *o, const prot_period_t *c, float *slip_sum)
{
    uint16_t k;
    float r = c->r;
    float v = c->v;
    float sum = 0.0f;
    bool free_slip = o->ground_ok && in->braking && (c->n > 0u) && (v > p->lock_min_speed_mps);
    for (k = 0u; (k < c->n) && free_slip; ++k) {
        /* every braked wheel free (its brake released, not in a
         * locked-wheel release) and still reading a slip no free wheel
         * has, but rolling (a wheel that reads far below the aircraft
         * with its brake off is a dead reading, or the RDU's, not a
         * slip) */
        float rim = r * in->wheel_speed_radps[k];
        free_slip = in->rdu_ok[k / 2u] && o->wheel_ok[k] && in->fb_ok[k] && o->pressure_ok[k] &&
                    in->pressure_trusted[k] && !s->released[k] && (in->pressure_pa[k] < ABS_PROT_FREE_BRAKE_PA) &&
                    (rim < ((ABS_FREE_RIM_RATIO * v) - ABS_FREE_RIM_MARGIN_MPS)) &&
                    (rim >= (ABS_OBS_ROLLING * v));
        sum += 1.0f - (rim / v);
    }
    *slip_sum = sum;
    return free_slip;
}

/* the free wheels' slip confirmed for frozen_confirm_periods: the wheel
 * speeds, or the ground speed frozen or high */
static void prot_ground_verdict(abs_prot_t *s, const abs_prot_params_t *p, const prot_period_t *c)
{
    if (s->ground_repeat >= p->frozen_confirm_periods) {
        /* the free wheels say the aircraft is slower than the reading:
         * frozen bit for bit (until it changes), or else high by an
         * offset, a gain, a drift, a stuck bit or a freeze with noise on
         * it (for the landing). In the verdicts at the end now, in the
         * spin-up and lock checks next period. */
        uint16_t follow = wheels_follow(s, c->n, true);
        if (follow == ABS_FOLLOW_STILL) {
            /* free wheels whose readings stand while the aircraft slows:
             * the wheel speeds, every one */
            condemn_every_wheel(s, p, c->n, c->dt);
            s->ground_repeat = 0u;
        } else if (follow == ABS_FOLLOW_UNSURE) {
            follow_wait(s); /* readings that have not moved yet: judged again next period */
        } else if (s->ground_same && !s->ground_frozen_once) {
            s->ground_bad |= ABS_PROT_GROUND_FROZEN;
            s->ground_frozen_once = true;
            s->ground_repeat = 0u;
        } else {
            s->ground_bad |= ABS_PROT_GROUND_CROSS; /* a second time: no freeze, an offset */
            s->ground_repeat = 0u;
        }
    }
}

/* a ground speed stuck high (frozen 0.5 m/s above the aircraft: 2.8 % of
 * slip on every wheel; the slip loop releases both brakes, and the free
 * wheels go on reading that slip for as long as the fault lasts). A live
 * reading with noise does not repeat bit for bit; a
 * noiseless, quantised one can, but then free wheels read no slip. The
 * repeat is tested first: the wheel loop runs only on repeats. */
static void prot_ground_frozen(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                               const abs_prot_output_t *o, const prot_period_t *c)
{
    float v = c->v;
    if (c->ground_fresh) {
        float slip_sum = 0.0f;
        bool free_slip = prot_free_slip(s, p, in, o, c, &slip_sum);
        if (free_slip && (s->ground_repeat == 0u)) {
            s->ground_slip0 = slip_sum;
        }
        /* ... and not spinning up: a free wheel's slip falls by several
         * percent in the confirmation time, one the ground speed gives it
         * stands */
        free_slip = free_slip && ((s->ground_slip0 - slip_sum) < ((float)c->n * ABS_FREE_SLIP_FALL));
        s->ground_same = v == s->ground_last;
        s->ground_repeat = free_slip ? (uint16_t)(s->ground_repeat + 1u) : 0u;
        if (!s->ground_same) {
            /* a reading that changes is believed again after a freeze (not
             * latched: the wheel-based estimate for the rest of a landing
             * cost more than a short freeze) */
            s->ground_bad = (uint16_t)(s->ground_bad & ~ABS_PROT_GROUND_FROZEN);
        }
        prot_ground_verdict(s, p, c);
        s->ground_last = v;
    }
}

/* touchdown: the time on the wheels, and a new landing after
 * airborne_rearm_s in the air */
static void prot_touchdown(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in, float dt)
{
    uint16_t k;
    if (in->wow) {
        s->wow_time_s = time_add(s->wow_time_s, dt);
        s->airborne_time_s = 0.0f;
    } else if (s->rolling) {
        /* weight off the wheels while a wheel rolled at the spin-up criterion
         * last period is not believed as airborne: a glitch of the switch
         * clears nothing (the landing's verdicts, the escalation). In the air
         * the braked wheels stop within a second, the free ones spin down,
         * and until they have there is no locked wheel to protect at
         * touchdown. */
        s->airborne_time_s = 0.0f;
    } else {
        s->airborne_time_s = time_add(s->airborne_time_s, dt);
        if (s->airborne_time_s >= p->airborne_rearm_s) {
            /* a new landing: touchdown protection re-armed, and the
             * cross-check verdicts, which hold for the whole landing (a
             * stuck sensor does not heal when the pilot lifts the pedal),
             * cleared */
            s->wow_time_s = 0.0f;
            s->ground_bad = 0u;
            s->ground_frozen_once = false;
            for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
                s->spun[k] = false;
                s->wheel_bad[k] = false;
                s->ra_left[k] = ABS_PROT_READMITS;
            }
        }
    }
}

/* spin-up: a wheel that has rolled at the criterion is no longer inhibited;
 * the fastest plausible wheel into vmax */
static void prot_spinup(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                        abs_prot_output_t *o, prot_period_t *c)
{
    uint16_t k;
    bool rolling = false;
    for (k = 0u; k < c->n; ++k) {
        float need = p->spinup_speed_mps;
        if (o->ground_ok && in->rdu_ok[k / 2u]) {
            need = abs_minf(need, p->spinup_ratio * c->v);
        }
        if (in->rdu_ok[k / 2u] && o->wheel_ok[k]) {
            float rim = c->r * in->wheel_speed_radps[k];
            c->vmax = abs_maxf(c->vmax, rim);
            if (rim >= need) {
                s->spun[k] = true;
                rolling = true;
            }
        }
        /* only while the RDU reports: without wheel-speed frames there is no
         * spin-up to wait for, and the channel brakes DEGRADED (P4) */
        o->inhibit[k] = in->rdu_ok[k / 2u] && !s->spun[k] && !(in->wow && (s->wow_time_s >= p->wow_delay_s));
        if (o->inhibit[k]) {
            o->status |= ABS_STATUS_TOUCHDOWN;
        }
    }
    s->rolling = rolling;
}

/* wheel k against the aircraft's speed v: released once its lock is
 * confirmed, rearmed once it has spun up again */
static void prot_lock_wheel(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                            abs_prot_output_t *o, prot_period_t *c, uint16_t k, float v)
{
    uint16_t n = c->n;
    float r = c->r;
    uint16_t partner = (uint16_t)(k ^ 1u);
    float rim = r * in->wheel_speed_radps[k];
    bool usable = in->active[k] && in->braking && in->rdu_ok[k / 2u] && o->wheel_ok[k] &&
                  (v > p->lock_min_speed_mps);
    if (!usable) {
        s->released[k] = false;
        s->lock_count[k] = 0u;
        s->release_time_s[k] = 0.0f;
    } else {
        if (s->released[k]) {
            if (rim >= (p->lock_release_ratio * v)) {
                s->released[k] = false;
                s->release_time_s[k] = 0.0f;
                o->rearm[k] = true;
            } else {
                s->release_time_s[k] = time_add(s->release_time_s[k], c->dt);
            }
        } else {
            bool locked = rim < (p->lock_ratio * v);
            if ((partner < n) && o->wheel_ok[partner]) {
                float prim = r * in->wheel_speed_radps[partner];
                locked = locked || ((prim > p->lock_min_speed_mps) && (rim < (p->lock_partner_ratio * prim)));
            }
            s->lock_count[k] = locked ? (uint16_t)(s->lock_count[k] + 1u) : 0u;
            if (s->lock_count[k] >= p->lock_confirm_periods) {
                s->released[k] = true;
                s->release_time_s[k] = 0.0f;
                s->lock_count[k] = 0u;
                s->lock_releases++;
                o->latch |= ABS_FAULT_LOCKED_WHEEL;
            }
        }
        c->released_now[k] = s->released[k];
    }
}

/* locked wheel: against the ground speed, or, when that is lost or
 * implausible, against the wheel-based estimate (P5) */
static void prot_locked_wheel(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                              abs_prot_output_t *o, prot_period_t *c)
{
    uint16_t k;
    float v = c->v;
    float vmax = c->vmax;
    s->v_wheels_mps = abs_maxf(vmax, s->v_wheels_mps - (p->ref_decel_mps2 * c->dt));
    if (!o->ground_ok) {
        /* no higher than the task's estimate, which its free wheels bring
         * down (after every wheel's reading flips high for 1.7 s, the fall
         * at ref_decel_mps2 reads the wheels, rolling free at the aircraft's
         * speed, as locked for 7 s) */
        if (in->v_est_mps > 0.0f) {
            s->v_wheels_mps = abs_minf(s->v_wheels_mps, abs_maxf(in->v_est_mps, vmax));
        }
        v = s->v_wheels_mps;
    }
    for (k = 0u; k < c->n; ++k) {
        prot_lock_wheel(s, p, in, o, c, k, v);
    }
}

/* a release that has not spun its wheel up in release_timeout_s, and the
 * releases (locked wheel, condemned sensor) into the output */
static void prot_release_timeouts(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                                  abs_prot_output_t *o, const prot_period_t *c)
{
    uint16_t k;
    uint16_t n = c->n;
    for (k = 0u; k < n; ++k) {
        if (s->released[k] && (s->release_time_s[k] >= p->release_timeout_s)) {
            /* released but not spinning up: the sensor, or the ground speed if
             * every wheel is in the same state */
            if (all_others(c->released_now, in, k) && (wheels_follow(s, n, false) == ABS_FOLLOW_STILL)) {
                condemn_every_wheel(s, p, n, c->dt); /* readings that stand while the aircraft slows */
            } else if (all_others(c->released_now, in, k)) {
                s->ground_bad |= ABS_PROT_GROUND_CROSS;
            } else {
                s->wheel_bad[k] = true;
            }
            s->released[k] = false;
            s->release_time_s[k] = 0.0f;
        }
        o->release[k] = s->released[k];
        if (s->fault_release[k] > 0u) {
            s->fault_release[k]--; /* a condemned sensor's release (sensor_release_s) */
            o->release[k] = true;
        }
        if (o->release[k]) {
            o->status |= ABS_STATUS_LOCK_RELEASE;
        }
    }
}

/* actuator supervision of channel k (its brake against the reference within
 * track_allow), and the wheel's and the pressure's verdicts */
static void prot_actuator_watch(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                                abs_prot_output_t *o, float dt, uint16_t k, float track_allow)
{
    /* in OFF too: a brake that does not release (x_2d = 0) is a fault.
     * The reference is x_2d followed at the screw's full speed from the
     * pressure the watch last started on, and a healthy screw lags it by
     * up to its motor's time constant at full speed (a reversal), so the
     * allowance grows by that: a demand swung faster than any screw
     * follows (a slip loop's limit cycle on ice, the motor reversing at
     * every swing) is no fault. */
    bool watch = in->fb_ok[k] && o->pressure_ok[k];
    if (watch) {
        float ref = s->track_ref_pa[k];
        float step = in->slew_pa_s * dt;
        ref = (step > 0.0f) ? (ref + abs_clampf(in->x2d_prev_pa[k] - ref, -step, step)) : in->x2d_prev_pa[k];
        s->track_ref_pa[k] = ref;
    } else {
        s->track_ref_pa[k] = abs_is_finite(in->pressure_pa[k]) ? in->pressure_pa[k] : 0.0f;
    }
    if (watch && (fabsf(s->track_ref_pa[k] - in->pressure_pa[k]) > track_allow)) {
        s->track_time_s[k] = time_add(s->track_time_s[k], dt);
    } else {
        s->track_time_s[k] = 0.0f;
    }
    if (in->limited[k]) {
        s->limited_s[k] = time_add(s->limited_s[k], dt);
    } else {
        s->limited_s[k] = abs_maxf(s->limited_s[k] - (0.25f * dt), 0.0f);
    }
    if ((s->track_time_s[k] >= p->track_timeout_s) || (s->limited_s[k] >= p->track_timeout_s)) {
        o->fault |= ABS_FAULT_ACTUATOR;
    }
    o->wheel_ok[k] = (s->wheel[k].bad_countdown == 0u) && !s->wheel_bad[k] && in->wheel_valid[k];
    if (!o->wheel_ok[k]) {
        o->fault |= ABS_FAULT_WHEEL_SENSOR;
    }
    if (!o->pressure_ok[k]) {
        o->fault |= ABS_FAULT_PRESSURE_SENSOR;
    }
}

/* verdicts after the cross checks, and the actuator supervision */
static void prot_verdicts(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in,
                          abs_prot_output_t *o, const prot_period_t *c)
{
    uint16_t k;
    float track_allow; /* the actuator check's allowance: its error and the motor's lag at full speed */
    o->ground_ok = (s->ground.bad_countdown == 0u) && (s->ground_bad == 0u) && c->ground_valid;
    if (!o->ground_ok) {
        o->fault |= ABS_FAULT_GROUND_SENSOR;
    }
    track_allow = p->track_error_pa + (abs_maxf(in->slew_pa_s, 0.0f) * p->track_lag_s);
    for (k = 0u; k < c->n; ++k) {
        prot_actuator_watch(s, p, in, o, c->dt, k, track_allow);
    }
}

/* the end of the period: the snapshots and the checks on them, the wait on
 * wheels_follow, and the latched faults */
static void prot_end(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in, abs_prot_output_t *o,
                     const prot_period_t *c)
{
    uint16_t n = c->n;
    bool ground_fresh = c->ground_fresh;
    snapshot(s, in, n, o->ground_ok && ground_fresh);
    ground_rises(s, in, n, o->ground_ok && ground_fresh);
    brakes_reach_ground(s, p, in, o, n, o->ground_ok && ground_fresh);
    if (!s->fw_deferred) {
        s->fw_wait = 0u;
    } else if (s->fw_wait < 60000u) {
        s->fw_wait = (uint16_t)(s->fw_wait + 1u);
    } else {
        /* saturated */
    }
    s->fw_deferred = false;
    o->latch |= o->fault;
}

abs_prot_output_t abs_prot_step(abs_prot_t *s, const abs_prot_params_t *p, const abs_prot_input_t *in)
{
    abs_prot_output_t o = {0}; /* every flag false, every word 0, channels beyond n_wheels too */
    prot_period_t c = {0}; /* every per-wheel finding false */
    uint16_t k;
    c.n = (in->n_wheels > ABS_MAX_WHEELS) ? ABS_MAX_WHEELS : in->n_wheels;
    c.dt = in->dt_s;
    c.r = in->wheel_radius_m;
    c.v = in->ground_speed_mps;
    c.ground_valid = (in->rdu_ok[0] && in->ground_valid[0]) || (in->rdu_ok[1] && in->ground_valid[1]);
    c.ground_fresh = (in->rdu_fresh[0] && in->ground_valid[0]) || (in->rdu_fresh[1] && in->ground_valid[1]);
    c.vmax = 0.0f;

    prot_plausibility(s, p, in, &o, &c);
    prot_cross_checks(s, p, in, &o, &c);
    prot_cross_verdicts(s, p, in, &c);
    prot_ground_frozen(s, p, in, &o, &c);
    ground_observer(s, p, in, &o, c.n);
    prot_touchdown(s, p, in, c.dt);
    prot_spinup(s, p, in, &o, &c);
    prot_locked_wheel(s, p, in, &o, &c);
    prot_release_timeouts(s, p, in, &o, &c);
    for (k = 0u; k < c.n; ++k) {
        readmit_wheel(s, p, in, k, o.ground_ok && c.ground_fresh && in->rdu_fresh[k / 2u]);
    }
    prot_verdicts(s, p, in, &o, &c);
    prot_end(s, p, in, &o, &c);
    return o;
}
