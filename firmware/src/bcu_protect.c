/*
 * The protections around the anti-skid law, as the BCU core applies them
 * (bcu_internal.h; protections.c decides, this file applies): this period's
 * inputs handed to abs_prot_step, its verdicts kept for the channels, and without a
 * usable ground speed (P5) the aircraft's speed estimated from the wheels,
 * re-anchored by releasing one wheel in turn; per channel, the pressure the
 * laws close on, with the check that the reading follows the screw.
 */
#include "bcu_internal.h"

/* The aircraft's deceleration the trusted brake pressures imply, K_b P /
 * (R_g m) summed over the wheels that roll (a wheel in deep slip holds its
 * brake static: its torque is then a bound, not the ground's, and it is left
 * out); < 0 when a pressure is not trusted. */
static float brakes_decel(const abs_bcu_t *b, float v)
{
    const abs_bcu_params_t *p = &b->p;
    float sum = 0.0f;
    bool trusted = true;
    uint16_t k;
    for (k = 0u; k < p->n_wheels; ++k) {
        trusted = trusted && bcu_pressure_trusted(b, k);
        if ((p->model.wheel_radius_m * b->in.wheel_speed_radps[k]) >= (ABS_ROLLING_RATIO * v)) {
            sum += b->in.pressure_pa[k];
        }
    }
    return trusted ? (sum * p->model.kb / (p->model.wheel_radius_m * p->model.mass_kg)) : -1.0f;
}

/* Wheel k's brake released: its pressure, following the screw, below
 * ABS_PROT_FREE_BRAKE_PA, and its speed plausible. */
static bool brake_released(const abs_bcu_t *b, uint16_t k)
{
    return b->prot_out.wheel_ok[k] && bcu_pressure_follows(&b->ch[k]) &&
           (b->in.pressure_pa[k] < ABS_PROT_FREE_BRAKE_PA);
}

/* Wheel k's brake released and its wheel rolling at ABS_ROLLING_RATIO of the
 * estimate or more (readings that all fell far below it at once may be the
 * RDU's, not free wheels). */
static bool brake_free(const abs_bcu_t *b, uint16_t k)
{
    return brake_released(b, k) &&
           ((b->p.model.wheel_radius_m * b->in.wheel_speed_radps[k]) >= (ABS_ROLLING_RATIO * b->v_est_mps));
}

/* Every configured brake released. */
static bool all_free(const abs_bcu_t *b)
{
    uint16_t k;
    bool free = true;
    for (k = 0u; k < b->p.n_wheels; ++k) {
        free = free && brake_free(b, k);
    }
    return free;
}

/* The free wheels, counted while their brakes stay released (with feedback):
 * true when some wheel rolls free, released for ABS_FREE_ANCHOR_PERIODS,
 * spun up (no longer speeding up) and at ABS_ROLLING_RATIO of the estimate or
 * more. A free wheel rolls at the aircraft's speed: the slip loop that
 * released it read a slip the estimate gave it (an estimate that fell too
 * slowly after an early loss of the ground speed). *every_spun: every wheel
 * so, whatever the estimate, and its reading live (changed between two
 * checks): no brake holds any wheel back, so none rolls slower than the
 * aircraft (an estimate started on a ground speed that stepped high before
 * it was blamed keeps the brakes released under a firm pedal to the end of
 * the stop). A reading that repeats bit for bit is a dead one, not a free
 * wheel: every wheel's reading stuck at 0 would take the estimate to 0. */
static bool some_wheel_free(abs_bcu_t *b, bool *every_spun)
{
    uint16_t k;
    bool some = false;
    bool every = true;
    for (k = 0u; k < b->p.n_wheels; ++k) {
        float rim = b->p.model.wheel_radius_m * b->in.wheel_speed_radps[k];
        bool released = brake_released(b, k) && (b->in.age_fb[k] <= b->p.fb_timeout_periods);
        if (!released) {
            b->free_count[k] = 0u;
            b->free_spun[k] = false;
            b->free_live[k] = false;
            b->free_rim_mps[k] = rim;
        } else {
            b->free_count[k] = bcu_age_inc(b->free_count[k]);
            if ((b->free_count[k] % ABS_SPUN_CHECK_PERIODS) == 0u) {
                b->free_spun[k] = (rim - b->free_rim_mps[k]) <= ABS_SPUN_RISE_MPS;
                b->free_live[k] = rim != b->free_rim_mps[k];
                b->free_rim_mps[k] = rim;
            }
        }
        bool spun = b->free_spun[k] && (b->free_count[k] >= ABS_FREE_ANCHOR_PERIODS);
        some = some || (spun && brake_free(b, k));
        every = every && spun && b->free_live[k];
    }
    *every_spun = every;
    return some;
}

/* This period's inputs to the protections (abs_prot_step): the BCU's inputs,
 * its channels' state and its model's constants. */
static void prot_inputs(const abs_bcu_t *b, const bcu_step_ctx_t *ctx, float dt_s, abs_prot_input_t *pi)
{
    const abs_bcu_params_t *p = &b->p;
    const abs_bcu_inputs_t *in = &b->in;
    uint16_t k;

    pi->n_wheels = p->n_wheels;
    pi->wheel_radius_m = p->model.wheel_radius_m;
    pi->dt_s = dt_s;
    pi->wow = in->weight_on_wheels;
    pi->braking = ctx->demand >= p->min_demand_pa;
    pi->demand_pa = ctx->demand;
    for (k = 0u; k < 2u; ++k) {
        pi->rdu_fresh[k] = in->seen_rdu[k] && (in->age_rdu[k] == 1u);
        pi->rdu_ok[k] = ctx->rdu_ok[k];
        pi->ground_valid[k] = !in->ground_invalid[k];
    }
    pi->ground_speed_mps = in->ground_speed_mps;
    pi->v_est_mps = b->v_est_mps;
    pi->slew_pa_s = b->g2 * p->u_max_radps;
    pi->decel_per_pa = p->model.kb / (p->model.wheel_radius_m * p->model.mass_kg);
    pi->spin_per_radps = p->model.wheel_inertia / (p->model.wheel_radius_m * p->model.mass_kg);
    pi->drag_per_v2 = (0.5f * p->model.rho * p->model.cx * p->model.sx_m2) / p->model.mass_kg;
    for (k = 0u; k < p->n_wheels; ++k) { /* the protections read the configured wheels only */
        pi->wheel_speed_radps[k] = in->wheel_speed_radps[k];
        pi->wheel_valid[k] = !in->wheel_invalid[k];
        pi->fb_fresh[k] = in->seen_fb[k] && (in->age_fb[k] == 1u);
        pi->fb_ok[k] = in->age_fb[k] <= p->fb_timeout_periods;
        pi->pressure_pa[k] = in->pressure_pa[k];
        pi->pressure_trusted[k] = bcu_pressure_follows(&b->ch[k]);
        pi->active[k] = b->ch[k].sig.mode != ABS_WHEEL_OFF;
        pi->x2d_prev_pa[k] = b->ch[k].x2d_prev_pa;
        /* held short of a command of at most u_max, the screw away from its
         * end stops (0 and p_max): no healthy motor is (docs/safety.md section 2) */
        pi->limited[k] = in->emac_saturated[k] && (in->age_fb[k] == 1u) &&
                         (in->pressure_pa[k] > ABS_LIMITED_STROKE_END_PA) &&
                         (in->pressure_pa[k] < (p->p_max_pa - ABS_LIMITED_STROKE_END_PA));
    }
}

/* With a usable ground speed: the free wheels and the probes start again, the
 * estimate is the ground speed, and the deceleration is learnt for a loss. */
static void ground_anchor(abs_bcu_t *b, const bcu_step_ctx_t *ctx, float dt_s)
{
    uint16_t k;
    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        b->free_count[k] = 0u; /* the free wheels are counted without a ground speed */
        b->free_spun[k] = false;
    }
    b->probe_countdown = ABS_PROBE_EVERY_PERIODS;
    b->probe_left = 0u;
    b->v_est_mps = ctx->v;
    /* the deceleration is measured on readings that change: a ground
     * speed that froze (and is condemned later) leaves the one measured
     * before it, not the 0 it drew the filtered derivative to */
    if ((ctx->ax < 0.0f) && (ctx->ax > -15.0f) && !b->prot.ground_same) {
        float a = brakes_decel(b, ctx->v);
        b->decel_hold_mps2 = -ctx->ax;
        if (a >= 0.0f) {
            /* what the brakes do not explain (drag, thrust, the model's
             * mass and gain), learnt on ABS_DECEL_GAP_S for the loss */
            b->decel_gap_mps2 = abs_clampf(b->decel_gap_mps2 +
                                           ((-ctx->ax - a - b->decel_gap_mps2) * (dt_s / ABS_DECEL_GAP_S)),
                                           -ABS_DECEL_GAP_MAX, ABS_DECEL_GAP_MAX);
        }
    }
}

/* The rim speed of the fastest plausible wheel on a plausible RDU, or -1
 * without one. */
static float fastest_wheel(const abs_bcu_t *b, const bcu_step_ctx_t *ctx)
{
    const abs_bcu_params_t *p = &b->p;
    float vmax = -1.0f;
    uint16_t k;
    for (k = 0u; k < p->n_wheels; ++k) {
        if (ctx->rdu_ok[BANK_OF(k)] && b->prot_out.wheel_ok[k]) {
            vmax = abs_maxf(vmax, p->model.wheel_radius_m * b->in.wheel_speed_radps[k]);
        }
    }
    return vmax;
}

/* The probes' schedule: every ABS_PROBE_EVERY_PERIODS the next wheel released
 * for ABS_PROBE_PERIODS (ctx->probe). Returns whether a probe ended this period. */
static bool probe_step(abs_bcu_t *b, bcu_step_ctx_t *ctx)
{
    bool probe_end = false;
    if (b->probe_left > 0u) {
        b->probe_left--;
        if (b->probe_left == 0u) {
            b->probe_wheel = (uint16_t)((b->probe_wheel + 1u) % b->p.n_wheels);
            probe_end = true;
        }
    } else {
        b->probe_countdown--;
        if (b->probe_countdown == 0u) {
            b->probe_countdown = ABS_PROBE_EVERY_PERIODS;
            b->probe_left = ABS_PROBE_PERIODS;
        }
    }
    ctx->probe = (b->probe_left > 0u) ? (int16_t)b->probe_wheel : (int16_t)-1;
    return probe_end;
}

/* The estimate re-anchored on the fastest plausible wheel (vmax): on the free
 * wheels whenever they roll free, on the probed wheel when its probe ends. */
static void free_anchor(abs_bcu_t *b, bcu_step_ctx_t *ctx, float vmax, bool probe_end)
{
    bool every_spun = false;
    bool one_free = some_wheel_free(b, &every_spun);
    b->free_periods = all_free(b) ? bcu_age_inc(b->free_periods) : 0u;
    if ((b->free_periods >= ABS_FREE_ANCHOR_PERIODS) || one_free || every_spun) {
        /* every brake released for a while: the free wheels roll at
         * the aircraft's speed (a too high estimate released the
         * brakes, and the floor's slow fall kept them off). An
         * estimate that was well above them was the speed every slip
         * loop adapted on: they start again from the slip they read */
        ctx->ref_switched = ctx->ref_switched || (vmax < ((1.0f - ABS_REARM_DROP) * b->v_est_mps));
        b->v_est_mps = vmax;
    } else if (probe_end) {
        /* the released wheel has spun up to the aircraft's speed:
         * the estimate re-anchored on it, downwards too (by at most
         * ABS_PROBE_DOWN of it: a wheel not quite spun up) */
        b->v_est_mps = abs_maxf(vmax, (1.0f - ABS_PROBE_DOWN) * b->v_est_mps);
    } else {
        /* between probes: the brakes' deceleration alone */
    }
}

/* Without a usable ground speed but with a plausible wheel (vmax, its rim
 * speed): the estimate's fall, its re-anchoring, and the period's speed,
 * deceleration and nominal load from it. */
static void wheels_estimate(abs_bcu_t *b, bcu_step_ctx_t *ctx, float vmax, float dt_s)
{
    float a = brakes_decel(b, b->v_est_mps);
    bool probe_end = probe_step(b, ctx);
    /* the deceleration the brakes imply, with what they did not
     * explain before the loss; without trusted pressures the one
     * measured before it */
    a = (a >= 0.0f) ? (a + b->decel_gap_mps2) : b->decel_hold_mps2;
    b->v_est_mps = abs_maxf(vmax, b->v_est_mps - (abs_maxf(a, ABS_DECEL_FLOOR_MPS2) * dt_s));
    free_anchor(b, ctx, vmax, probe_end);
    ctx->v = b->v_est_mps;
    ctx->v_eff = abs_maxf(ctx->v, b->p.v_min_mps);
    ctx->ax = -abs_maxf(a, ABS_DECEL_FLOOR_MPS2);
    ctx->n_m = bcu_nominal_wheel_load(b, ctx->v, ctx->ax);
}

void bcu_protections(abs_bcu_t *b, bcu_step_ctx_t *ctx, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;
    abs_prot_input_t pi = {0}; /* the channels beyond n_wheels too (never read, always defined) */
    uint16_t k;

    prot_inputs(b, ctx, dt_s, &pi);
    b->prot_out = abs_prot_step(&b->prot, &p->prot, &pi);
    b->fault_latched |= b->prot_out.latch;
    ctx->probe = -1;
    if (b->prot_out.ground_ok) {
        ground_anchor(b, ctx, dt_s);
    } else {
        /* No usable ground speed (P5): V from the fastest plausible wheel,
         * falling no faster than the deceleration measured before the loss,
         * so that slip control and the locked-wheel checks go on. Without a
         * plausible wheel either, every channel is DEGRADED. */
        float vmax = fastest_wheel(b, ctx);
        if (vmax >= 0.0f) {
            wheels_estimate(b, ctx, vmax, dt_s);
        } else {
            ctx->rdu_ok[0] = false;
            ctx->rdu_ok[1] = false;
        }
    }
    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        ctx->wheel_ok[k] = b->prot_out.wheel_ok[k];
    }
}

/* A condemned reading of channel w (meas, fresh: this period's): its agreement
 * with the open-loop estimate counted, and the reading believed again once it lasts. */
static void screw_readmit(abs_bcu_t *b, uint16_t w, float meas, bool fresh)
{
    const abs_bcu_params_t *p = &b->p;
    abs_bcu_channel_t *c = &b->ch[w];
    /* condemned: believed again once the reading has met the screw's
     * own estimate (open loop meanwhile) and followed it for
     * ABS_SCREW_READMIT_PERIODS while the screw moved
     * ABS_SCREW_READMIT_TRAVEL_PA (a transient fault); a reading that
     * drifts, or stands while the screw moves, does not. Agreement
     * while the screw stands shows nothing: a reading frozen at the
     * pressure the loop holds agrees with it (believed again every
     * 0.5 s, condemned again as the loop chases its noise, the brake
     * goes 0.5 MPa above a partial pedal) */
    bool agree = fresh && !c->follow_pedal && (meas <= (c->p_est_pa + ABS_SCREW_ALLOW_PA)) &&
                 (meas >= (c->p_est_pa - ABS_SCREW_ALLOW_PA));
    if (!agree) {
        c->scr_agree = 0u;
    } else if (c->scr_agree == 0u) {
        c->scr_agree = 1u;
        c->scr_lo_pa = c->p_est_pa;
        c->scr_hi_pa = c->p_est_pa;
    } else {
        c->scr_agree = bcu_age_inc(c->scr_agree);
        c->scr_lo_pa = abs_minf(c->scr_lo_pa, c->p_est_pa);
        c->scr_hi_pa = abs_maxf(c->scr_hi_pa, c->p_est_pa);
    }
    if (((c->scr_agree >= ABS_SCREW_READMIT_PERIODS) &&
         ((c->scr_hi_pa - c->scr_lo_pa) >= ABS_SCREW_READMIT_TRAVEL_PA)) ||
        (b->prot.airborne_time_s >= p->prot.airborne_rearm_s)) {
        c->scr_bad = false;
    }
}

/* The screw model of channel c started again on the reading meas. */
static void screw_restart(abs_bcu_channel_t *c, float meas)
{
    /* the motor's speed is not known: for ABS_SCREW_SETTLE_PERIODS the
     * model is held on the reading while its motor and the real one
     * settle on the command */
    c->scr_on = true;
    c->scr_settle = ABS_SCREW_SETTLE_PERIODS;
    c->scr_p_pa = meas;
    c->scr_w_radps = 0.0f;
    c->scr_e_pa = 0.0f;
    c->scr_o_pa = meas;
    c->scr_cu_hi = 0.0f;
    c->scr_cu_lo = 0.0f;
}

/* The screw model of channel w advanced a period: its motor lagged (lag) on
 * the command cmd, the screw driven by it and held at the end stops. */
static void screw_advance(abs_bcu_t *b, uint16_t w, float meas, float cmd, float lag, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;
    abs_bcu_channel_t *c = &b->ch[w];
    c->scr_w_radps += (cmd - c->scr_w_radps) * lag;
    c->scr_p_pa += b->g2 * c->scr_w_radps * dt_s;
    c->scr_o_pa = abs_clampf(c->scr_o_pa + (b->g2 * c->scr_w_radps * dt_s), 0.0f, p->p_max_pa);
    if ((c->scr_p_pa <= 0.0f) || (c->scr_p_pa >= p->p_max_pa)) {
        /* an end stop blocks the screw and its motor; when and how fast
         * the real one met it is not known to a period, and the motor
         * leaves it from rest: with the reading at the stop too (within
         * twice the allowance: a period at full speed) the model is held
         * on the reading until it has left the stop for
         * ABS_SCREW_SETTLE_PERIODS. A reading far from the stop the
         * model is at goes on being judged. */
        float stop = (c->scr_p_pa <= 0.0f) ? 0.0f : p->p_max_pa;
        c->scr_p_pa = stop;
        c->scr_w_radps = 0.0f;
        if ((meas - stop) <= (2.0f * ABS_SCREW_ALLOW_PA) && (stop - meas) <= (2.0f * ABS_SCREW_ALLOW_PA)) {
            c->scr_settle = ABS_SCREW_SETTLE_PERIODS;
        }
    } else {
        /* mid-stroke */
    }
}

/* A fresh reading meas judged against the screw model of channel c: the model
 * corrected by it, the reading condemned when the innovation leaves its allowance. */
static void screw_judge(abs_bcu_channel_t *c, float meas, float dt_s)
{
    c->scr_p_pa += (meas - c->scr_p_pa) * (dt_s / ABS_SCREW_TAU_S);
    c->scr_e_pa += ((meas - c->scr_p_pa) - c->scr_e_pa) * (dt_s / ABS_SCREW_SMOOTH_S);
    if ((c->scr_e_pa <= ABS_SCREW_ANCHOR_PA) && (c->scr_e_pa >= -ABS_SCREW_ANCHOR_PA)) {
        c->scr_o_pa = c->scr_p_pa;
    }
    /* the innovation's one-sided sums past the anchor band (a CUSUM):
     * a reading that stands while the screw wanders under a loop
     * chasing its noise holds the innovation on one side below the
     * allowance for seconds (0.03-0.13 MPa) */
    c->scr_cu_hi = abs_maxf(c->scr_cu_hi + ((c->scr_e_pa - ABS_SCREW_ANCHOR_PA) * dt_s), 0.0f);
    c->scr_cu_lo = abs_maxf(c->scr_cu_lo + ((-c->scr_e_pa - ABS_SCREW_ANCHOR_PA) * dt_s), 0.0f);
    if ((c->scr_e_pa > ABS_SCREW_ALLOW_PA) || (c->scr_e_pa < -ABS_SCREW_ALLOW_PA) ||
        (c->scr_cu_hi >= ABS_SCREW_CUSUM_PA_S) || (c->scr_cu_lo >= ABS_SCREW_CUSUM_PA_S)) {
        /* the estimate goes on from the model, which the bad reading
         * has drawn on 0.25 s only, not from that reading: a bit
         * flipped for 26 ms is believed for a few periods, and an
         * open-loop estimate started on it stands 1.6 MPa below
         * the brake (P3). Which of the
         * two is wrong is not known: a reading above the model may
         * be right, the model behind (frames reordered in a
         * full-speed ramp, a frozen reading that came back after it
         * had drawn the model down), so the estimate takes the
         * higher by at most the allowance: at worst the brake stands
         * that much lower, never above the pedal on a model that
         * lags (P3) */
        c->scr_bad = true;
        c->scr_agree = 0u;
        c->p_est_pa = c->scr_o_pa + abs_clampf(meas - c->scr_o_pa, 0.0f, ABS_SCREW_ALLOW_PA);
    }
}

/* The screw model of channel c after its advance: held on a fresh reading
 * (meas) while it settles, else corrected by it and the reading judged. */
static void screw_correct(abs_bcu_channel_t *c, float meas, bool fresh, float dt_s)
{
    if (c->scr_settle > 0u) {
        /* a sample the rate check refused does not hold the model */
        c->scr_settle--;
        if (fresh) {
            c->scr_p_pa = meas;
            c->scr_o_pa = meas;
        }
    } else if (fresh) {
        /* a sample held through a frame gap is not judged; the model
         * bridges the gap */
        screw_judge(c, meas, dt_s);
    } else {
        /* no new sample: the model runs on */
    }
}

/* The screw model of channel w (analytical redundancy for the pressure
 * reading, docs/safety.md section 2): the EMAC's motor follows the command it
 * holds with its lag (track_lag_s), the screw drives dP/dt = g2 w_m, held at
 * the end stops 0 and p_max, and the reading corrects the model on
 * ABS_SCREW_TAU_S. A reading that moves without the screw (a drift, an
 * offset's or a stuck bit's step, a gain error's excess as the pressure
 * changes) or stands while the screw moves (a freeze, with noise on it or
 * not) leaves the innovation's allowance: the reading is not the screw's
 * pressure until it has met the open-loop estimate again for
 * ABS_SCREW_READMIT_PERIODS. The model runs only while the EMAC does what the
 * BCU commands: not while it follows the pedal, reports its motor held short
 * (saturated) or leaves a command unanswered past the resend time; it
 * restarts from the reading afterwards. */
static void screw_check(abs_bcu_t *b, uint16_t w, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;
    abs_bcu_channel_t *c = &b->ch[w];
    const abs_bcu_rtt_t *r = &b->rtt[BANK_OF(w)];
    float meas = b->in.pressure_pa[w];
    float cmd = c->scr_cmd_radps; /* the command that drove the pressure this reading shows */
    bool fresh = b->in.seen_fb[w] && (b->in.age_fb[w] == 1u) && b->prot_out.pressure_ok[w];
    bool commanded = !c->follow_pedal && !b->in.emac_saturated[w] && !r->late &&
                     (!r->waiting || (STAMP_AGE(b, r->wait_since) < ABS_RESEND_PERIODS)) &&
                     (b->in.age_fb[w] <= p->fb_timeout_periods);
    float lag = (p->prot.track_lag_s > dt_s) ? (dt_s / p->prot.track_lag_s) : 1.0f; /* the motor's, a period */
    c->scr_cmd_radps = c->etm.held;
    if (c->scr_bad) {
        screw_readmit(b, w, meas, fresh);
        /* its motor goes on following the commands (the open-loop estimate
         * integrates it, bcu_pressure_estimate): a full-speed command that
         * reverses every few periods moves a lagged motor, and its screw,
         * far less than the commands would (0.7 MPa apart in 10 ms) */
        c->scr_w_radps += (cmd - c->scr_w_radps) * lag;
        c->scr_on = false; /* the model restarts from the reading it believes again */
    } else if (!commanded || (!c->scr_on && !fresh)) {
        c->scr_on = false;
    } else if (!c->scr_on) {
        screw_restart(c, meas);
    } else {
        screw_advance(b, w, meas, cmd, lag, dt_s);
        screw_correct(c, meas, fresh, dt_s);
    }
}

/* A repeat of channel w's reading (meas_now): the screw's drive since the run
 * began summed, and the reading stuck once that is too much for a live one. */
static void frozen_repeat(abs_bcu_t *b, uint16_t w, float meas_now, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;
    abs_bcu_channel_t *c = &b->ch[w];
    /* a repeat; only a fresh sample counts: a value held through a
     * frame gap is the gap rules' (P8), not a sensor's repeat */
    /* what the screw drove: the screw model's lagged motor while it
     * runs (a command chattering faster than the motor follows
     * drives 0.1 MPa net on paper over a healthy reading behind a
     * 9.7 kPa quantiser), else the command */
    float drive = b->g2 * (c->scr_on ? c->scr_w_radps : c->etm.held) * dt_s;
    float step = abs_maxf(drive, -drive);
    if ((b->in.age_fb[w] == 1u) && !b->in.emac_saturated[w] &&
        ((drive > 0.0f) || (c->p_est_pa > ABS_RESPONSE_AGREE_PA))) {
        /* the net drive: a screw that chatters both ways about a
         * steady pressure leaves a coarse reading where it is (a
         * 9.5 kPa quantiser repeated for 10 periods under a steady
         * wet stop, with the sum of |drive| past 0.1 MPa) */
        c->frz_drive_pa += drive;
        c->frz_change_pa += drive;
        if (!c->frz_stuck &&
            (abs_maxf(c->frz_drive_pa, -c->frz_drive_pa) >=
             abs_maxf(ABS_FROZEN_DRIVE_PA, ABS_FROZEN_LAG_PERIODS * step))) {
            c->frz_stuck = true;
            /* the pressure when the run began plus the drive since;
             * this period's drive is added below, with the estimate's */
            c->p_est_pa = abs_clampf(meas_now + c->frz_change_pa - drive, 0.0f, p->p_max_pa);
        }
    }
}

/* The stuck-reading check of channel w's trusted reading. Returns whether the
 * reading is live (not stuck). */
static bool reading_live(abs_bcu_t *b, uint16_t w, float dt_s)
{
    abs_bcu_channel_t *c = &b->ch[w];
    /* Stuck reading: bit for bit the same while the screw moves. The
     * pressure then is the reading when it froze plus what the screw
     * drove since; the reading is not believed, nor the estimate drawn to
     * it, until it changes (else a stuck reading draws the estimate to
     * itself and is trusted again). */
    float meas_now = b->in.pressure_pa[w];
    if (meas_now == c->frz_last_pa) {
        frozen_repeat(b, w, meas_now, dt_s);
    } else {
        /* a new value: a run of repeats may start here. It starts from
         * the new value, or from the pressure the loop closed on until now
         * if that is higher: a reading that jumped from 6.45 MPa to 0, was
         * refused by the rate check and froze there is not the pressure,
         * and a reading stuck low must not make the BCU apply (P3). The
         * excess starts the signed sum. */
        c->frz_change_pa = abs_maxf(c->p_est_pa - meas_now, 0.0f);
        c->frz_last_pa = meas_now;
        c->frz_drive_pa = 0.0f;
        c->frz_stuck = false;
    }
    return !c->frz_stuck;
}

/* The response check of channel w's live reading. Returns whether the reading
 * responds (follows the screw's apply). */
static bool reading_responds(abs_bcu_t *b, uint16_t w, float dt_s)
{
    abs_bcu_channel_t *c = &b->ch[w];
    /* Pressure response: while the EMAC holds an apply speed the reading
     * must rise with the screw (a reading stuck low, or one that arrives
     * late, does not). Untrusted until it meets the estimate again. */
    float meas = b->in.pressure_pa[w];
    if (c->resp_bad) {
        /* an open-loop estimate drifts (the screw may not have moved: a
         * command late or lost): it is drawn to the reading on
         * ABS_RESPONSE_BLEED_S, so the distrust ends within a few of those */
        c->p_est_pa += (meas - c->p_est_pa) * (dt_s / ABS_RESPONSE_BLEED_S);
        c->resp_bad = (meas > (c->p_est_pa + ABS_RESPONSE_AGREE_PA)) ||
                      (meas < (c->p_est_pa - ABS_RESPONSE_AGREE_PA));
    } else if ((c->etm.held > 0.0f) && !b->in.emac_saturated[w]) {
        c->resp_expect_pa += b->g2 * c->etm.held * dt_s;
        if (c->resp_expect_pa >= ABS_RESPONSE_MIN_PA) {
            c->resp_bad = (meas - c->resp_anchor_pa) < (ABS_RESPONSE_RATIO * c->resp_expect_pa);
            if (c->resp_bad) {
                c->p_est_pa = c->resp_anchor_pa + c->resp_expect_pa; /* what the screw drove */
            }
            c->resp_anchor_pa = meas;
            c->resp_expect_pa = 0.0f;
        }
    } else {
        c->resp_anchor_pa = meas;
        c->resp_expect_pa = 0.0f;
    }
    return !c->resp_bad;
}

/* Channel w's pressure estimate: the reading when trusted (fb_trusted), else
 * advanced by the screw model or by the command the EMAC holds. */
static void estimate_update(abs_bcu_t *b, uint16_t w, bool fb_trusted, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;
    abs_bcu_channel_t *c = &b->ch[w];
    if (fb_trusted) {
        c->p_est_pa = b->in.pressure_pa[w];
    } else if (c->scr_bad) {
        /* condemned by the screw model: its lagged motor drives the
         * estimate; an end stop blocks screw and motor */
        c->p_est_pa = abs_clampf(c->p_est_pa + (b->g2 * c->scr_w_radps * dt_s), 0.0f, p->p_max_pa);
        if ((c->p_est_pa <= 0.0f) || (c->p_est_pa >= p->p_max_pa)) {
            c->scr_w_radps = 0.0f;
        }
    } else if (!b->prot_out.pressure_ok[w] && c->scr_on) {
        /* samples refused by the rate check while the screw model runs: the
         * model bridges them, not the last sample let through. Under heavy
         * noise on a reading (0.24 MPa) the last sample before a refusal
         * can stand 0.35 MPa below the brake, and the loop would close on
         * it (P3) */
        c->p_est_pa = c->scr_p_pa;
    } else {
        c->p_est_pa = abs_clampf(c->p_est_pa + (b->g2 * c->etm.held * dt_s), 0.0f, p->p_max_pa);
    }
}

/* The pressure the laws close on: the measured one, or, while feedback is
 * lost or implausible, the last one advanced by the motor speed the EMAC
 * holds (dP/dt = g2 w_m, docs/safety.md). Release and braking keep their
 * authority without feedback (P2, P4). Returns whether the reading is
 * trusted this period. */
bool bcu_pressure_estimate(abs_bcu_t *b, uint16_t w, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;
    const abs_bcu_channel_t *c = &b->ch[w];
    bool fb_trusted;
    screw_check(b, w, dt_s);
    fb_trusted = (b->in.age_fb[w] <= p->fb_timeout_periods) && b->prot_out.pressure_ok[w];
    if (fb_trusted) {
        fb_trusted = reading_live(b, w, dt_s);
    }
    if (fb_trusted) {
        fb_trusted = reading_responds(b, w, dt_s);
    }
    fb_trusted = fb_trusted && !c->scr_bad; /* the screw model's verdict (screw_check) */
    estimate_update(b, w, fb_trusted, dt_s);
    return fb_trusted;
}
