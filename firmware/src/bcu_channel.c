/*
 * The wheel channels of the BCU, every period (bcu_internal.h): each one's
 * mode (OFF, ANTISKID, LOWSPEED, DEGRADED, MANUAL), the desired pressure x_2d of that
 * mode (in ANTISKID the reference, the nominal model of SPEC section 3 and the
 * slip law), the protections' releases, the pressure law and the motor-speed
 * command, and the event trigger that decides whether it goes out. The laws
 * are those of the algorithm's row of bcu_laws (bcu_law.c), looked up once a
 * period; everything a channel runs per period is in this file, so that the
 * compiler keeps it inline (docs/performance.md).
 */
#include "bcu_internal.h"

static abs_wheel_mode_t next_mode(const abs_bcu_t *b, const abs_bcu_channel_t *c,
                                  const bcu_step_ctx_t *ctx, uint16_t w)
{
    const abs_bcu_params_t *p = &b->p;
    abs_wheel_mode_t prev = c->sig.mode;
    uint16_t q = (uint16_t)(w ^ 1u);
    if (ctx->demand_stale) {
        return ABS_WHEEL_MANUAL; /* the BCU does not know the pedal: the EMACs, who hear it, follow it */
    }
    if (ctx->demand < p->min_demand_pa) {
        return ABS_WHEEL_OFF;
    }
    if (!ctx->rdu_ok[BANK_OF(w)] || b->rtt[BANK_OF(w)].late) {
        return ABS_WHEEL_MANUAL; /* no wheel speeds, or a slip loop through a late link */
    }
    if (!ctx->wheel_ok[w]) {
        /* pair control while the partner's speed is good and in slip control */
        return ((q < p->n_wheels) && ctx->wheel_ok[q] && (b->ch[q].sig.mode == ABS_WHEEL_ANTISKID))
                   ? ABS_WHEEL_DEGRADED
                   : ABS_WHEEL_MANUAL;
    }
    if (prev == ABS_WHEEL_LOWSPEED) {
        return (ctx->v > (p->handover_speed_mps + p->handover_hyst_mps)) ? ABS_WHEEL_ANTISKID : ABS_WHEEL_LOWSPEED;
    }
    return (ctx->v < p->handover_speed_mps) ? ABS_WHEEL_LOWSPEED : ABS_WHEEL_ANTISKID;
}

/* The reference of channel w's slip control: the automatic one's (ctx->auto_ref)
 * or lambda_d, through the onset ramp; fills slip_in's lambda_ref, dlambda_ref
 * and k_b. Returns the friction the automatic reference measures (else 0). */
static float channel_reference(abs_bcu_t *b, uint16_t w, const bcu_step_ctx_t *ctx, float lambda, float dt_s,
                              abs_slip_input_t *slip_in)
{
    const abs_bcu_params_t *p = &b->p;
    abs_bcu_channel_t *c = &b->ch[w];
    float wheel = b->in.wheel_speed_radps[w];
    float kb = p->lambda_p - p->lambda_d;
    float sph;

    float target = p->lambda_d;     /* where the reference goes */
    float dtarget = 0.0f;
    float mu_measured = 0.0f;
    if (ctx->auto_ref) {
        /* runway-agnostic reference (slip_reference.h) */
        /* the friction it measures from the brake's pressure: the reading
         * while it is trusted, else the screw's estimate (a drifting or
         * frozen reading would have it measure a friction the runway does
         * not have) */
        float p_brake = bcu_pressure_trusted(b, w) ? b->in.pressure_pa[w] : c->p_est_pa;
        abs_slipref_output_t ro = abs_slipref_step(&c->slipref, lambda, wheel, p_brake, ctx->n_m, dt_s);
        target = ro.lambda_ref;
        dtarget = ro.dlambda_ref;
        kb = ro.k_b;
        mu_measured = ro.mu_hat;
    }
    /* onset ramp (smoothstep) from the measured slip to the target, its
     * derivative fed forward */
    if ((p->onset_time_s > 0.0f) && (c->onset_elapsed_s < p->onset_time_s)) {
        float sm;
        sph = c->onset_elapsed_s / p->onset_time_s;
        sm = abs_smoothstep(sph);
        slip_in->lambda_ref = c->lambda_start + (target - c->lambda_start) * sm;
        slip_in->dlambda_ref = (dtarget * sm) +
                               ((target - c->lambda_start) * abs_smoothstep_deriv(sph) / p->onset_time_s);
    } else {
        slip_in->lambda_ref = target;
        slip_in->dlambda_ref = dtarget;
    }
    c->onset_elapsed_s = abs_minf(c->onset_elapsed_s + dt_s, p->onset_time_s + 1.0f);
    slip_in->k_b = kb;
    return mu_measured;
}

/* The nominal model of channel w (SPEC section 3) at the slip lambda: fills
 * slip_in's lambda, g1 and f1 (slip_in->lambda_ref set already). */
static void nominal_model(abs_bcu_t *b, uint16_t w, const bcu_step_ctx_t *ctx, float lambda, float mu_measured,
                          abs_slip_input_t *slip_in)
{
    const abs_bcu_params_t *p = &b->p;
    const abs_bcu_model_t *m = &p->model;
    abs_bcu_channel_t *c = &b->ch[w];
    float wheel = b->in.wheel_speed_radps[w];
    float r = m->wheel_radius_m;
    float mu_nom;

    /* With the friction term at the reference, the plant's own friction slope
     * f_1(lambda) - f_1(lambda_ref) stays in the loop as damping instead of being
     * cancelled through the lagging actuator (docs/control-law.md). */
    if (ctx->auto_ref) {
        mu_nom = mu_measured;  /* no runway is declared: the measured friction */
    } else {
        float at = p->f1_at_reference ? slip_in->lambda_ref : lambda;
        if (!(at == c->mu_nom_at)) { /* the reference mostly stands still: evaluate once */
            c->mu_nom_at = at;
            c->mu_nom = abs_tyre_mu(&b->tyre, at);
        }
        mu_nom = c->mu_nom;
    }
    slip_in->lambda = lambda;
    slip_in->g1 = m->kb * r / (m->wheel_inertia * ctx->v_eff);
    slip_in->f1 = (((1.0f - lambda) * ctx->ax) -
                   ((r / m->wheel_inertia) * ((r * mu_nom * ctx->n_m) - (m->wheel_damping * wheel)))) / ctx->v_eff;
}

/* The slip law of law on slip_in, with the pedal anti-windup of the adaptive
 * laws (no adaptation while the pedal, not p_max, clamps x_2d at upper). */
static abs_slip_output_t slip_law(abs_bcu_channel_t *c, const abs_bcu_params_t *p, const bcu_law_t *law,
                                  const abs_slip_input_t *slip_in, float lambda, float upper, float dt_s)
{
    abs_slip_output_t slip_out;

    if (law->slip == BCU_SLIP_PID) {
        float e1 = slip_in->lambda_ref - lambda;
        slip_out.x2d = abs_pid_step(&c->pid, e1, upper, dt_s);
        slip_out.e1 = e1;
        slip_out.z = 0.0f;
    } else if (law->slip == BCU_SLIP_QLF) {
        float d1_before = c->qlf.d1_hat;
        slip_out = abs_slip_qlf_step(&c->qlf, slip_in, dt_s);
        if (!(slip_out.x2d < upper) && (upper < p->p_max_pa)) {
            c->qlf.d1_hat = d1_before; /* clamped by the pedal: no wind-up */
        }
    } else {
        float d1_before = c->blf.d1_hat;
        slip_out = abs_slip_blf_step(&c->blf, slip_in, dt_s);
        /* Clamped by the pedal: d1_hat would integrate a slip error the
         * pedal, not the runway, causes, and release it as an overshoot
         * when the pedal rises. At p_max it adapts on: there the estimate
         * is what follows a runway change. */
        if (!(slip_out.x2d < upper) && (upper < p->p_max_pa)) {
            c->blf.d1_hat = d1_before;
        }
    }
    return slip_out;
}

/* The escalation request of channel c (P7), with a declared runway and
 * escalation configured. */
static void escalation_watch(abs_bcu_t *b, abs_bcu_channel_t *c, const bcu_step_ctx_t *ctx, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;

    if (p->escalate_reference && !ctx->auto_ref) {
        /* P7: the BLF's disturbance estimate pinned at its bound (the
         * projection holds it there exactly): the declared runway is not
         * the one under the wheel */
        float d1 = c->blf.d1_hat;
        c->d1_pinned_s = ((d1 >= p->blf.d1_max) || (d1 <= p->blf.d1_min)) ? (c->d1_pinned_s + dt_s) : 0.0f;
        b->escalate_request = b->escalate_request || (c->d1_pinned_s >= p->escalate_d1_s);
    }
}

/* Slip control of channel w (ANTISKID, no gap): the reference (onset ramp or
 * the automatic one), the nominal model, the slip law of ctx->law, the pedal
 * anti-windup and the escalation request (P7). Returns x_2d before clamping;
 * fills the channel's slip signals and press_in's coupling terms (g1, z). */
static float slip_control(abs_bcu_t *b, uint16_t w, const bcu_step_ctx_t *ctx, float lambda, float upper,
                          float dt_s, abs_pressure_input_t *press_in)
{
    abs_bcu_channel_t *c = &b->ch[w];
    abs_bcu_channel_signals_t *s = &c->sig;
    abs_slip_input_t slip_in;
    abs_slip_output_t slip_out;
    float mu_measured;

    mu_measured = channel_reference(b, w, ctx, lambda, dt_s, &slip_in);
    /* nominal model, SPEC section 3 */
    nominal_model(b, w, ctx, lambda, mu_measured, &slip_in);
    slip_out = slip_law(c, &b->p, ctx->law, &slip_in, lambda, upper, dt_s);
    escalation_watch(b, c, ctx, dt_s);
    s->lambda_ref = slip_in.lambda_ref;
    s->e1 = slip_out.e1;
    s->z = slip_out.z;
    s->f1 = slip_in.f1;
    s->g1 = slip_in.g1;
    press_in->g1 = slip_in.g1;
    press_in->z = slip_out.z;
    return slip_out.x2d;
}

/* The pressure law of law on press_in. */
static abs_pressure_output_t pressure_law(abs_bcu_channel_t *c, const bcu_law_t *law,
                                          const abs_pressure_input_t *press_in, float dt_s)
{
    switch (law->pressure) {
    case BCU_PRESSURE_SERVO: return abs_pressure_pi_step(&c->servo, press_in, dt_s);
    case BCU_PRESSURE_BS:    return abs_pressure_bs_step(&c->bs, press_in, dt_s);
    case BCU_PRESSURE_PI:    return abs_pressure_pi_step(&c->pi, press_in, dt_s);
    case BCU_PRESSURE_SMC:   return abs_pressure_smc_step(&c->smc, press_in, dt_s);
    default:                 return abs_csmc_step(&c->csmc, press_in, dt_s);
    }
}

/* The channel's d1_hat and d2_hat signals from law's estimates. */
static void law_estimates(abs_bcu_channel_t *c, const bcu_law_t *law)
{
    abs_bcu_channel_signals_t *s = &c->sig;

    s->d1_hat = (law->slip == BCU_SLIP_QLF) ? c->qlf.d1_hat : c->blf.d1_hat;
    if (law->pressure == BCU_PRESSURE_BS) {
        s->d2_hat = c->bs.d2_hat;
    } else if (law->pressure == BCU_PRESSURE_CSMC) {
        s->d2_hat = c->csmc.d2_hat;
    } else {
        s->d2_hat = 0.0f;
    }
}

/* Into MANUAL from slip control (wheel speeds or the round trip lost):
 * first hold the last slip-controlled pressure, following a lower pedal at
 * once, for ABS_MANUAL_HOLD_PERIODS (DEGRADED): a short loss is ridden
 * through without a lock or a loss of braking; then the pedal. Returns the
 * mode channel c runs in, given next_mode's. */
static abs_wheel_mode_t manual_hold(abs_bcu_channel_t *c, const bcu_step_ctx_t *ctx, abs_wheel_mode_t next)
{
    const abs_bcu_channel_signals_t *s = &c->sig;
    abs_wheel_mode_t mode = next;

    bool was_holding = c->holding;
    c->holding = false;
    if ((mode == ABS_WHEEL_MANUAL) && !ctx->demand_stale) {
        if ((s->mode == ABS_WHEEL_ANTISKID) || ((s->mode == ABS_WHEEL_DEGRADED) && !was_holding)) {
            c->hold_left = ABS_MANUAL_HOLD_PERIODS;
        }
        if (c->hold_left > 0u) {
            c->hold_left--;
            c->holding = true;
            mode = ABS_WHEEL_DEGRADED;
        }
    } else {
        c->hold_left = 0u;
    }
    return mode;
}

/* Whether channel w, in mode, rides through a short gap in its inputs. */
static bool input_gap(const abs_bcu_t *b, uint16_t w, abs_wheel_mode_t mode)
{
    const abs_bcu_params_t *p = &b->p;
    uint16_t age_rdu = b->in.age_rdu[BANK_OF(w)];
    uint16_t age_fb = b->in.age_fb[w];
    /* a short gap (P8): this wheel's speed or pressure frames missed for more
     * than gap_hold_periods but not yet timed out: ride it through */
    return (mode != ABS_WHEEL_OFF) &&
           (((age_rdu > p->gap_hold_periods) && (age_rdu <= p->sensor_timeout_periods)) ||
            ((age_fb > p->gap_hold_periods) && (age_fb <= p->fb_timeout_periods)));
}

/* Channel c's laws at a change of mode: the onset of slip control (or its
 * re-arming) starts the reference at the measured slip; OFF resets the laws. */
static void mode_change(abs_bcu_channel_t *c, const abs_bcu_params_t *p, const bcu_step_ctx_t *ctx,
                        abs_wheel_mode_t mode, float lambda, bool rearm)
{
    const abs_bcu_channel_signals_t *s = &c->sig;

    if ((mode == ABS_WHEEL_ANTISKID) && ((s->mode != ABS_WHEEL_ANTISKID) || rearm)) {
        /* brake onset (or return from hand-over): start the reference at the
         * measured slip so that |e_1(0)| < k_b (SPEC section 3) */
        c->lambda_start = abs_clampf(lambda, 0.0f, ctx->auto_ref ? p->slipref.lambda_init : p->lambda_d);
        c->onset_elapsed_s = 0.0f;
        if ((s->mode == ABS_WHEEL_OFF) || (s->mode == ABS_WHEEL_MANUAL) || rearm) {
            bcu_laws_reset(c);
        }
    }
    if ((mode == ABS_WHEEL_OFF) && (s->mode != ABS_WHEEL_OFF)) {
        bcu_laws_reset(c);
    }
}

/* The desired pressure x_2d of channel w in mode, before the releases and the
 * clamp: slip control, or the gap's, the hand-over's, DEGRADED's, MANUAL's or
 * OFF's; lambda_ref 0 outside slip control. */
static float desired_pressure(abs_bcu_t *b, uint16_t w, const bcu_step_ctx_t *ctx, abs_wheel_mode_t mode, bool gap,
                              float lambda, float upper, float dt_s, abs_pressure_input_t *press_in)
{
    const abs_bcu_params_t *p = &b->p;
    abs_bcu_channel_t *c = &b->ch[w];
    abs_bcu_channel_signals_t *s = &c->sig;
    float x2d;

    if ((mode == ABS_WHEEL_ANTISKID) && gap) {
        x2d = c->x2d_prev_pa; /* laws frozen through the gap, reference kept */
    } else if (mode == ABS_WHEEL_ANTISKID) {
        x2d = slip_control(b, w, ctx, lambda, upper, dt_s, press_in);
    } else if (mode == ABS_WHEEL_LOWSPEED) {
        /* hand-over: pressure control toward the demand, rate limited */
        /* rate limited on the way up only: a lower demand is followed at once */
        x2d = abs_minf(upper, c->x2d_prev_pa + (p->handover_rate_pa_s * dt_s));
        s->lambda_ref = 0.0f;
    } else if (mode == ABS_WHEEL_DEGRADED) {
        /* holding on the way to MANUAL (manual_hold); or this wheel's speed lost,
         * its partner's good and in slip control (next_mode, pair control):
         * brake as the partner does but never above the degraded
         * limit (a fixed 3 MPa locks a wheel on ice; the partner's full
         * pressure can hold a wheel that is past the peak locked on wet) */
        x2d = c->holding ? abs_minf(upper, c->x2d_prev_pa)
                         : abs_minf(abs_minf(upper, p->degraded_pressure_pa), b->ch[w ^ 1u].x2d_prev_pa);
        s->lambda_ref = 0.0f;
    } else if (mode == ABS_WHEEL_MANUAL) {
        x2d = upper; /* the pedal: the EMAC follows it (BCU_STATUS FollowPedal) */
        s->lambda_ref = 0.0f;
    } else {
        x2d = 0.0f;
        s->lambda_ref = 0.0f;
    }
    return x2d;
}

/* Channel w's x_2d released by the protections or a probe, a non-finite one
 * replaced by 0 (laws reset), clamped to [0, upper] and recorded. */
static float released_desired(abs_bcu_t *b, uint16_t w, const bcu_step_ctx_t *ctx, float x2d_law, float upper)
{
    abs_bcu_channel_t *c = &b->ch[w];
    float x2d = x2d_law;

    if (b->prot_out.inhibit[w] || b->prot_out.release[w] || (ctx->probe == (int16_t)w)) {
        x2d = 0.0f; /* touchdown or locked-wheel protection, or a re-anchoring probe: released */
    }
    if (!abs_is_finite(x2d)) {
        bcu_laws_reset(c); /* a NaN in a law's state would otherwise stay */
        x2d = 0.0f;
        b->nonfinite_now = true;
    }
    x2d = abs_clampf(x2d, 0.0f, upper);
    c->x2d_prev_pa = x2d;
    c->sig.x2d_pa = x2d;
    return x2d;
}

/* OFF's command on press_in: the screw driven back until the pressure is
 * released, at full speed while blind. */
static abs_pressure_output_t release_command(const abs_bcu_t *b, uint16_t w, const abs_pressure_input_t *press_in,
                                             bool fb_trusted)
{
    const abs_bcu_params_t *p = &b->p;
    abs_pressure_output_t press_out;

    /* release: drive the screw back with the pressure falling on a 10 ms
     * time constant (at most full speed) until P ~ 0: all brakes below
     * 0.5 MPa within 0.25 s of a pedal release (P2), the pressure never
     * long above a falling pedal (P3). A tenth of full speed would take
     * 0.29 s from 5 MPa. */
    press_out.e2 = -press_in->pressure;
    if (!fb_trusted && b->in.seen_fb[w]) {
        /* blind (feedback lost or implausible): the estimate runs ahead of
         * the lagging screw, so retract at full speed to the end stop */
        press_out.u = -p->u_max_radps;
    } else {
        press_out.u = (press_in->pressure > p->min_demand_pa)
                          ? -abs_minf(p->u_max_radps, press_in->pressure / (b->g2 * ABS_RELEASE_TAU_S))
                          : 0.0f;
    }
    press_out.dx2d = 0.0f;
    press_out.saturated = false;
    return press_out;
}

/* The motor-speed command of channel w in mode on press_in (x_2d and the
 * pressure the laws close on set): a locked-wheel release, MANUAL's, the gap's
 * hold, OFF's release, or the pressure law of ctx->law held below the pedal. */
static abs_pressure_output_t pressure_command(abs_bcu_t *b, uint16_t w, const bcu_step_ctx_t *ctx,
                                              abs_wheel_mode_t mode, bool gap, bool fb_trusted, float upper,
                                              float dt_s, const abs_pressure_input_t *press_in)
{
    const abs_bcu_params_t *p = &b->p;
    abs_bcu_channel_t *c = &b->ch[w];
    abs_pressure_output_t press_out;

    if ((mode != ABS_WHEEL_OFF) && (b->prot_out.release[w] || ((mode == ABS_WHEEL_MANUAL) && !c->follow_pedal))) {
        /* locked-wheel release: retract at full speed whatever the pressure
         * reading says (a reading stuck at 0 held 10 MPa on a locked wheel),
         * through a short gap too: the gap's hold would keep a locked wheel's
         * pressure until the time-out */
        press_out.e2 = -press_in->pressure;
        press_out.u = -p->u_max_radps;
        press_out.dx2d = 0.0f;
        press_out.saturated = false;
    } else if (c->follow_pedal) {
        /* MANUAL: the EMAC drives its pressure toward the pedal and ignores u */
        press_out.u = 0.0f;
        press_out.e2 = press_in->x2d - press_in->pressure;
        press_out.dx2d = 0.0f;
        press_out.saturated = false;
    } else if (gap) {
        /* a short gap in the inputs (P8): hold the pressure, laws frozen */
        press_out.u = 0.0f;
        press_out.e2 = press_in->x2d - press_in->pressure;
        press_out.dx2d = 0.0f;
        press_out.saturated = false;
    } else if (mode == ABS_WHEEL_OFF) {
        press_out = release_command(b, w, press_in, fb_trusted);
    } else {
        press_out = pressure_law(c, ctx->law, press_in, dt_s);
        if ((press_out.u > 0.0f) && (press_in->pressure > (upper + ABS_PEDAL_MARGIN_PA))) {
            press_out.u = 0.0f; /* above the pedal: never apply (P3) */
        }
    }
    return press_out;
}

/* Runs channel w; returns the computed command u(t) (finite). */
static float channel_step(abs_bcu_t *b, uint16_t w, const bcu_step_ctx_t *ctx, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;
    const abs_bcu_model_t *m = &p->model;
    abs_bcu_channel_t *c = &b->ch[w];
    abs_bcu_channel_signals_t *s = &c->sig;
    abs_wheel_mode_t mode = next_mode(b, c, ctx, w);
    abs_pressure_input_t press_in;
    abs_pressure_output_t press_out;
    float wheel = b->in.wheel_speed_radps[w];
    float lambda = abs_clampf((ctx->v - (m->wheel_radius_m * wheel)) / ctx->v_eff, -1.0f, 1.0f);
    float upper = abs_minf(p->p_max_pa, ctx->demand);
    float x2d;

    mode = manual_hold(c, ctx, mode);

    /* a locked-wheel release ended, or the reference escalated: onset again */
    bool rearm = b->prot_out.rearm[w] || ctx->ref_switched;
    bool gap = input_gap(b, w, mode);

    mode_change(c, p, ctx, mode, lambda, rearm);

    s->lambda = lambda;
    s->f1 = 0.0f;
    s->g1 = 0.0f;
    s->e1 = 0.0f;
    s->z = 0.0f;
    press_in.g1 = 0.0f;
    press_in.z = 0.0f;

    x2d = desired_pressure(b, w, ctx, mode, gap, lambda, upper, dt_s, &press_in);
    x2d = released_desired(b, w, ctx, x2d, upper);

    bool fb_trusted = bcu_pressure_estimate(b, w, dt_s);
    press_in.x2d = x2d;
    press_in.pressure = c->p_est_pa;
    c->follow_pedal = (mode == ABS_WHEEL_MANUAL) && !b->prot_out.release[w] && !b->prot_out.inhibit[w];
    press_out = pressure_command(b, w, ctx, mode, gap, fb_trusted, upper, dt_s, &press_in);
    if (!abs_is_finite(press_out.u)) {
        bcu_laws_reset(c);
        press_out.u = 0.0f;
        b->nonfinite_now = true;
    }
    s->e2_pa = press_out.e2;
    s->u_radps = abs_clampf(press_out.u, -p->u_max_radps, p->u_max_radps);
    law_estimates(c, ctx->law);
    s->mode = mode;
    return s->u_radps;
}

void bcu_channels_step(abs_bcu_t *b, const bcu_step_ctx_t *ctx, float dt_s, bool send_bank[2],
                       uint16_t *fault, uint16_t *status)
{
    uint16_t k;
    uint16_t f = 0u;
    uint16_t st = 0u;

    for (k = 0u; k < b->p.n_wheels; ++k) {
        abs_bcu_channel_t *c = &b->ch[k];
        float u = channel_step(b, k, ctx, dt_s);
        abs_etm_decision_t d;
        const abs_bcu_rtt_t *r = &b->rtt[BANK_OF(k)];
        if (b->prot_out.release[k] || (r->waiting && (b->in.age_fb[k] == 1u) &&
                                       (STAMP_AGE(b, r->wait_since) >= ABS_RESEND_PERIODS))) {
            /* a locked-wheel release goes out every period (a lost frame costs
             * 1 ms); a command not echoed in time goes out again (it was lost,
             * and the event trigger might not fire for long) */
            abs_etm_force(&c->etm);
        }
        d = abs_etm_step(&c->etm, u);
        c->sig.triggered = (d != ABS_ETM_HOLD);
        c->sig.u_sent_radps = c->etm.held;
        if (c->sig.triggered) {
            send_bank[BANK_OF(k)] = true;
        }
        if (!bcu_pressure_follows(c)) {
            f |= ABS_FAULT_PRESSURE_SENSOR; /* the reading does not follow the screw */
        }
        switch (c->sig.mode) {
        case ABS_WHEEL_ANTISKID: st |= ABS_STATUS_ANTISKID; break;
        case ABS_WHEEL_LOWSPEED: st |= ABS_STATUS_LOWSPEED; break;
        case ABS_WHEEL_DEGRADED: /* the hold on the way to MANUAL is anti-skid inoperative already */
            st |= c->holding ? (ABS_STATUS_DEGRADED | ABS_STATUS_MANUAL) : ABS_STATUS_DEGRADED;
            break;
        case ABS_WHEEL_MANUAL:   st |= ABS_STATUS_DEGRADED | ABS_STATUS_MANUAL; break;
        default: break;
        }
    }
    *fault |= f;
    *status |= st;
}
