/*
 * The BCU core's period (abs/bcu.h, bcu_internal.h): reset, abs_bcu_step
 * (input supervision, aircraft state, protections, the escalation of the
 * reference, the channels and their event triggers, the status and fault
 * words), the command and status frames it transmits, and the one fault
 * output rule of every target.
 */
#include <stddef.h>
#include "bcu_internal.h"

static void signals_clear(abs_bcu_channel_signals_t *s)
{
    s->mode = ABS_WHEEL_OFF;
    s->lambda = 0.0f;
    s->lambda_ref = 0.0f;
    s->e1 = 0.0f;
    s->z = 0.0f;
    s->x2d_pa = 0.0f;
    s->e2_pa = 0.0f;
    s->f1 = 0.0f;
    s->g1 = 0.0f;
    s->u_radps = 0.0f;
    s->u_sent_radps = 0.0f;
    s->d1_hat = 0.0f;
    s->d2_hat = 0.0f;
    s->triggered = false;
}

static void channel_reset(abs_bcu_channel_t *c)
{
    bcu_laws_reset(c);
    abs_etm_reset(&c->etm);
    c->lambda_start = 0.0f;
    c->onset_elapsed_s = 0.0f;
    c->x2d_prev_pa = 0.0f;
    c->p_est_pa = 0.0f;
    c->follow_pedal = false;
    c->follow_sent = false;
    c->holding = false;
    c->hold_left = 0u;
    c->resp_anchor_pa = 0.0f;
    c->resp_expect_pa = 0.0f;
    c->resp_bad = false;
    c->frz_last_pa = 0.0f; /* = p_est: the first reading starts a run from itself */
    c->frz_drive_pa = 0.0f;
    c->frz_change_pa = 0.0f;
    c->frz_stuck = false;
    c->scr_w_radps = 0.0f;
    c->scr_p_pa = 0.0f;
    c->scr_e_pa = 0.0f;
    c->scr_o_pa = 0.0f;
    c->scr_cu_hi = 0.0f;
    c->scr_cu_lo = 0.0f;
    c->scr_on = false;
    c->scr_settle = 0u;
    c->scr_cmd_radps = 0.0f;
    c->scr_bad = false;
    c->scr_agree = 0u;
    c->scr_lo_pa = 0.0f;
    c->scr_hi_pa = 0.0f;
    c->mu_nom_at = -1.0f; /* no slip evaluated yet (a slip is never below -1) */
    c->mu_nom = 0.0f;
    signals_clear(&c->sig);
}

void abs_bcu_reset(abs_bcu_t *b)
{
    uint16_t k;

    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        channel_reset(&b->ch[k]);
    }
    bcu_rx_reset(b);
    b->cnt.cmd_frames_sent = 0u;
    b->cnt.periods = 0u;
    b->v_prev_mps = 0.0f;
    b->v_est_mps = 0.0f;
    b->decel_hold_mps2 = 0.0f;
    b->decel_gap_mps2 = 0.0f;
    b->free_periods = 0u;
    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        b->free_count[k] = 0u;
        b->free_rim_mps[k] = 0.0f;
        b->free_spun[k] = false;
        b->free_live[k] = false;
    }
    b->probe_countdown = ABS_PROBE_EVERY_PERIODS;
    b->probe_left = 0u;
    b->probe_wheel = 0u;
    b->ref_escalated = false;
    b->nonfinite_now = false;
    b->escalate_request = false;
    b->ax_mps2 = 0.0f;
    b->ax_primed = false;
    b->status_word = 0u;
    b->fault_word = 0u;
    b->fault_latched = ABS_FAULT_RESTART; /* reported once, in the first status frame */
    b->caution_word = 0u;
    b->caution_confirm = 0u;
    b->gap_level = 0u;
    b->caution = false;
    abs_prot_init(&b->prot);
    b->status_countdown = 1u; /* first status frame in the first period */
    b->cmd_counter[0] = 0u;
    b->cmd_counter[1] = 0u;
    b->status_counter = 0u;
}

static uint16_t emit_status(abs_bcu_t *b, abs_can_frame_t *out, uint16_t n, uint16_t cap)
{
    abs_bcu_status_t st;
    uint16_t k;
    uint32_t errs;

    if (n >= cap) {
        return n;
    }
    st.status_word = b->overrun_unsent ? (uint16_t)(b->status_word | ABS_STATUS_OVERRUN) : b->status_word;
    st.fault_word = (uint16_t)(b->fault_word | b->fault_latched | b->caution_word);
    st.wheel_modes = 0u;
    st.follow_pedal = 0u;
    for (k = 0u; k < b->p.n_wheels; ++k) {
        if (b->ch[k].follow_pedal) {
            st.follow_pedal = (uint16_t)(st.follow_pedal | (1u << k));
        }
        b->ch[k].follow_sent = b->ch[k].follow_pedal;
        uint16_t m = (b->ch[k].sig.mode == ABS_WHEEL_MANUAL) ? (uint16_t)ABS_WHEEL_DEGRADED
                                                              : (uint16_t)b->ch[k].sig.mode;
        st.wheel_modes = (uint16_t)(st.wheel_modes | ((m & 3u) << (2u * k)));
    }
    errs = b->cnt.rejected_dlc + b->cnt.rejected_crc + b->cnt.rejected_range +
           b->cnt.counter_repeat + b->cnt.counter_jump + (uint32_t)b->bus_errors_external;
    st.bus_errors = (uint16_t)((errs > 255u) ? 255u : errs);
    if (abs_encode_bcu_status(&st, b->status_counter, &out[n]) == ABS_MSG_OK) {
        b->status_counter = (uint16_t)((b->status_counter + 1u) & 0xFu);
        b->fault_latched = 0u;
        b->overrun_unsent = false;
        return (uint16_t)(n + 1u);
    }
    return n;
}

/* The cockpit caution (docs/safety.md "The caution"): a condition of
 * ABS_FAULT_CAUTION_MASK, or inputs that pause (INPUT_GAP) in more periods than
 * a healthy stream does, standing for ABS_CAUTION_CONFIRM_PERIODS lights it,
 * latched with its conditions until the aircraft is airborne again. Until every
 * input has been seen once or the pilot brakes (power-up) it shows the
 * conditions without latching them. Returns ABS_STATUS_CAUTION while it is lit. */
static uint16_t caution_step(abs_bcu_t *b, uint16_t fault)
{
    const abs_bcu_inputs_t *in = &b->in;
    uint16_t cond = (uint16_t)(fault & ABS_FAULT_CAUTION_MASK);
    /* armed once every input has been seen, or once the pilot brakes: a
     * condition that stands at brake application is no power-up transient */
    bool armed = in->seen_demand && in->seen_rdu[0] && in->seen_rdu[(b->p.n_wheels - 1u) / 2u];
    uint16_t k;

    for (k = 0u; k < b->p.n_wheels; ++k) {
        armed = armed && in->seen_fb[k];
    }
    armed = armed || ((b->status_word & ABS_STATUS_BRAKING) != 0u);
    if ((fault & ABS_FAULT_INPUT_GAP) != 0u) {
        b->gap_level = (b->gap_level < (ABS_GAP_LEVEL_MAX - ABS_GAP_LEVEL_UP))
                           ? (uint16_t)(b->gap_level + ABS_GAP_LEVEL_UP)
                           : (uint16_t)ABS_GAP_LEVEL_MAX;
    } else {
        b->gap_level = (b->gap_level > 0u) ? (uint16_t)(b->gap_level - 1u) : 0u;
    }
    if (b->gap_level >= ABS_GAP_LEVEL_LIT) {
        cond |= ABS_FAULT_INPUT_GAP; /* intermittent inputs */
    }
    b->caution_confirm = (cond != 0u) ? bcu_age_inc(b->caution_confirm) : 0u;
    /* confirmed, or shown already (power-up) and still standing: latch */
    if (armed && (cond != 0u) &&
        ((b->caution_confirm >= ABS_CAUTION_CONFIRM_PERIODS) || ((b->status_word & ABS_STATUS_CAUTION) != 0u))) {
        b->caution = true;
        b->caution_word |= cond;
    }
    /* airborne only on live RDU frames: without them the weight-on-wheels bit is not known */
    if ((b->prot.airborne_time_s >= b->p.prot.airborne_rearm_s) && in->seen_rdu[0] &&
        (in->age_rdu[0] <= b->p.sensor_timeout_periods)) {
        b->caution = false; /* a new landing */
        b->caution_word = 0u;
    }
    return (b->caution || !b->config_ok || (!armed && (cond != 0u))) ? ABS_STATUS_CAUTION : 0u;
}

/* The aircraft state of the period in ctx: the ground speed, its filtered
 * derivative, the nominal wheel load and the pedal's demand. */
static void aircraft_state(abs_bcu_t *b, bcu_step_ctx_t *ctx, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;
    const abs_bcu_inputs_t *in = &b->in;

    ctx->v = in->ground_speed_mps;
    if (b->ax_primed) {
        b->ax_mps2 = abs_lowpass(b->ax_mps2, (ctx->v - b->v_prev_mps) / dt_s, p->ax_tau_s, dt_s);
    } else {
        b->ax_mps2 = 0.0f;
        b->ax_primed = ctx->rdu_ok[0];
    }
    b->v_prev_mps = ctx->v;
    ctx->ax = abs_clampf(b->ax_mps2, -30.0f, 30.0f);
    ctx->v_eff = abs_maxf(ctx->v, p->v_min_mps);
    ctx->n_m = bcu_nominal_wheel_load(b, ctx->v, ctx->ax);
    ctx->demand = abs_clampf(in->demand_pa, 0.0f, p->p_max_pa);
}

/* The configuration's, the pedal's and the protections' fault and status
 * bits; the protections run on this period's inputs. Returns the status. */
static uint16_t protections_words(abs_bcu_t *b, bcu_step_ctx_t *ctx, float dt_s, uint16_t *fault)
{
    const abs_bcu_params_t *p = &b->p;
    uint16_t status;

    if (!b->config_ok) {
        *fault |= ABS_FAULT_CONFIG;
    }
    status = b->config_ok ? ABS_STATUS_CONFIG_OK : 0u;
    if (ctx->demand >= p->min_demand_pa) {
        status |= ABS_STATUS_BRAKING;
    }
    if (ctx->demand_late) {
        status |= ABS_STATUS_DEMAND_LATE;
    }
    bcu_protections(b, ctx, dt_s);
    *fault |= b->prot_out.fault;
    status |= b->prot_out.status;
    return status;
}

/* Runway surprise (P7): a fixed reference that locked a wheel, or whose
 * slip loop ran out of adaptation range, is beyond this runway's peak;
 * the automatic reference takes over for the rest of the landing (until
 * the aircraft is airborne again). Sets ctx->auto_ref (and ctx->ref_switched);
 * returns the status bit. */
static uint16_t reference_escalation(abs_bcu_t *b, bcu_step_ctx_t *ctx)
{
    const abs_bcu_params_t *p = &b->p;

    if (b->ref_escalated && (b->prot.airborne_time_s >= p->prot.airborne_rearm_s)) {
        b->ref_escalated = false;
    }
    if (p->escalate_reference && !p->lambda_auto && !b->ref_escalated &&
        (b->escalate_request || ((b->prot_out.latch & ABS_FAULT_LOCKED_WHEEL) != 0u))) {
        b->ref_escalated = true; /* d1_hat pinned last period, or a wheel released now */
        ctx->ref_switched = true;
    }
    b->escalate_request = false;
    ctx->auto_ref = p->lambda_auto || b->ref_escalated;
    return b->ref_escalated ? ABS_STATUS_REF_ESCALATED : 0u;
}

/* command frames: a bank goes out when any of its channels fires; the other
 * channel repeats the value its EMAC already holds. Returns the frames in
 * out[] (n before). */
static uint16_t emit_commands(abs_bcu_t *b, const bool send_bank[2], abs_can_frame_t *out, uint16_t n_in,
                              uint16_t cap)
{
    const abs_bcu_params_t *p = &b->p;
    uint16_t banks = (uint16_t)((p->n_wheels + 1u) / 2u);
    uint16_t n = n_in;
    uint16_t k;

    for (k = 0u; k < banks; ++k) {
        abs_bcu_cmd_t cmd;
        uint16_t w0 = (uint16_t)(2u * k);
        if (!send_bank[k] || (n >= cap)) {
            continue;
        }
        cmd.motor_speed_radps[0] = b->ch[w0].etm.held;
        cmd.motor_speed_radps[1] = ((w0 + 1u) < p->n_wheels) ? b->ch[w0 + 1u].etm.held : 0.0f;
        cmd.echo = b->in.rdu_counter_a;
        cmd.stamp = STAMP_NOW(b);
        if (abs_encode_bcu_cmd(&cmd, k, b->cmd_counter[k], &out[n]) == ABS_MSG_OK) {
            abs_bcu_rtt_t *r = &b->rtt[k];
            if (!r->waiting) {
                r->waiting = true;
                r->wait_since = cmd.stamp;
            }
            b->cmd_counter[k] = (uint16_t)((b->cmd_counter[k] + 1u) & 0xFu);
            b->cnt.cmd_frames_sent++;
            n++;
        } else {
            b->fault_latched |= ABS_FAULT_NONFINITE;
        }
    }
    return n;
}

/* The status frame, every status_every_periods or at once on a MANUAL change.
 * Returns the frames in out[] (n before). */
static uint16_t status_due(abs_bcu_t *b, abs_can_frame_t *out, uint16_t n_in, uint16_t cap)
{
    const abs_bcu_params_t *p = &b->p;
    uint16_t n = n_in;
    uint16_t k;

    b->status_countdown = (uint16_t)(b->status_countdown - 1u);
    for (k = 0u; k < p->n_wheels; ++k) {
        if (b->ch[k].follow_pedal != b->ch[k].follow_sent) {
            b->status_countdown = 0u; /* the EMACs learn a MANUAL change at once */
        }
    }
    if (b->status_countdown == 0u) {
        b->status_countdown = p->status_every_periods;
        n = emit_status(b, out, n, cap);
    }
    return n;
}

uint16_t abs_bcu_step(abs_bcu_t *b, float dt_arg_s, abs_can_frame_t *out, uint16_t cap)
{
    float dt_s = dt_arg_s;
    const abs_bcu_params_t *p = &b->p;
    bcu_step_ctx_t ctx = {0};
    uint16_t n = 0u;
    bool send_bank[2] = {false, false};
    uint16_t fault;
    uint16_t status = 0u;

    b->cnt.periods++;
    ctx.law = bcu_law_of(p->algorithm);
    if (!(dt_s > 0.0f) || !abs_is_finite(dt_s)) {
        dt_s = 1.0e-3f;
    }

    fault = bcu_rx_supervise(b, &ctx); /* input supervision */

    /* aircraft state */
    aircraft_state(b, &ctx, dt_s);

    status = protections_words(b, &ctx, dt_s, &fault);
    status |= reference_escalation(b, &ctx);

    b->nonfinite_now = false;
    bcu_channels_step(b, &ctx, dt_s, send_bank, &fault, &status);
    if (b->nonfinite_now) {
        fault |= ABS_FAULT_NONFINITE; /* stands while a law keeps producing NaN/Inf */
    }
    b->fault_word = fault;
    b->fault_latched |= fault; /* the status frame reports every fault of its interval */
    b->status_word = (uint16_t)(status | caution_step(b, fault));

    n = emit_commands(b, send_bank, out, n, cap);
    n = status_due(b, out, n, cap);
    return n;
}

/* ------------------------------------------------------------------------- */
/* Fault output (one rule for every target, docs/safety.md "Fault output")   */
/* ------------------------------------------------------------------------- */
bool abs_bcu_fault_output(const abs_bcu_t *b)
{
    if (b == NULL) {
        return true;
    }
    return !b->config_ok || ((b->status_word & ABS_STATUS_CAUTION) != 0u);
}
