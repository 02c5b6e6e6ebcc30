#include <stddef.h>
#include "abs/bcu.h"

/* Without a ground speed (P5) the speed estimate falls at the deceleration
 * measured before the loss; every ABS_PROBE_EVERY_PERIODS one wheel in turn is
 * released for ABS_PROBE_PERIODS so that it spins up to the aircraft's speed
 * and re-anchors the estimate (a slicker runway than at the loss would
 * otherwise let the estimate drift below the true speed). */
#define ABS_PROBE_EVERY_PERIODS 1000u
#define ABS_PROBE_PERIODS       100u
/* Time constant of the pressure's fall in a release (OFF). */
#define ABS_RELEASE_TAU_S       0.010f
/* Pressure response check: after the screw has driven this much rise (at full
 * speed about 13 ms), the reading must have risen by this fraction of it;
 * a reading that is not trusted again when it is this close to the estimate. */
#define ABS_RESPONSE_MIN_PA     2.0e6f
#define ABS_RESPONSE_RATIO      0.2f
#define ABS_RESPONSE_AGREE_PA   0.5e6f
#define ABS_RESPONSE_BLEED_S    1.0f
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
#define STAMP_NOW(b)            ((uint16_t)((b)->cnt.periods & 0xFFu))
#define STAMP_AGE(b, s)         ((uint16_t)((STAMP_NOW(b) + 256u - (s)) & 0xFFu))
#include "abs/abs_math.h"

#define BANK_OF(w) ((uint16_t)((w) / 2u))

/* ------------------------------------------------------------------------- */
/* Defaults: reference aircraft of SPEC section 2, gains of docs/control-law.md */

void abs_bcu_default_params(abs_bcu_params_t *p, abs_algorithm_t alg)
{
    p->algorithm = alg;
    p->n_wheels = 2u;

    p->model.mass_kg = 12000.0f;
    p->model.g_mps2 = 9.81f;
    p->model.rho = 1.225f;
    p->model.cy = 0.25f;
    p->model.sy_m2 = 50.0f;
    p->model.a_m = 0.6f;
    p->model.b_m = 5.4f;
    p->model.hc_m = 1.4f;
    p->model.wheel_radius_m = 0.35f;
    p->model.wheel_inertia = 3.0f;
    p->model.wheel_damping = 0.5f;
    p->model.kb = 2.5e-3f;
    p->model.cb = 5.0e9f;
    p->model.l0 = 2.0e-4f;
    p->model.tyre = abs_tyre_dry_asphalt();

    p->lambda_d = 0.12f;
    p->lambda_p = 0.17f;
    p->onset_time_s = 0.25f;
    p->v_min_mps = 1.0f;
    p->handover_speed_mps = 4.0f;
    p->handover_hyst_mps = 1.0f;
    p->handover_rate_pa_s = 2.0e7f;
    p->min_demand_pa = 1.0e5f;
    p->p_max_pa = 10.0e6f;
    p->u_max_radps = 1000.0f;
    p->degraded_pressure_pa = 3.0e6f;
    p->ax_tau_s = 0.2f;
    p->f1_at_reference = true;
    p->lambda_auto = false;
    /* the paper's laws escalate; the comparison laws keep the fixed reference */
    p->escalate_reference = (alg == ABS_ALG_NSMC) || (alg == ABS_ALG_NSMCF) || (alg == ABS_ALG_NSMCR);
    p->escalate_d1_s = 0.1f;
    p->slipref.lambda_init = 0.10f;
    p->slipref.lambda_min = 0.01f;
    p->slipref.lambda_max = 0.25f;
    p->slipref.k_b = 0.03f;
    p->slipref.s_target = 0.5f;
    p->slipref.search_gain = 0.1f;
    p->slipref.search_rate_max = 0.2f;
    p->slipref.filter_wn = 15.0f;
    p->slipref.dither_amp = 0.003f;
    p->slipref.dither_hz = 4.0f;
    p->slipref.meas_tau_s = 0.01f;
    p->slipref.highpass_tau_s = 0.1f;
    p->slipref.demod_tau_s = 0.1f;
    p->slipref.min_excitation = 2.0e-4f;
    p->slipref.mu_tau_s = 0.03f;
    p->slipref.settle_s = 0.3f;
    p->slipref.wheel_inertia = 0.0f; /* copied from the model by init */
    p->slipref.wheel_damping = 0.0f;
    p->slipref.wheel_radius_m = 0.0f;
    p->slipref.kb = 0.0f;

    p->blf.c1 = 0.05f;
    p->blf.r1 = 0.5f;
    p->blf.d1_min = -60.0f;
    p->blf.d1_max = 60.0f;
    p->blf.barrier_guard = 0.02f;

    p->qlf.c1 = 20.0f;
    p->qlf.r1 = 2000.0f;
    p->qlf.d1_min = -60.0f;
    p->qlf.d1_max = 60.0f;

    p->csmc.c = 3.0f;
    p->csmc.eps1 = 80.0f;
    p->csmc.eps2 = 2.0e6f;
    p->csmc.phi = 2.0e5f;
    p->csmc.r2 = 100.0f;
    p->csmc.d2_min = -5.0e7f;
    p->csmc.d2_max = 5.0e7f;
    p->csmc.g2 = 0.0f;      /* derived */
    p->csmc.u_max = 0.0f;   /* derived */
    p->csmc.dx2d_tau = 0.002f;

    p->bs.c2 = 80.0f;
    p->bs.r2 = 20.0f;
    p->bs.d2_min = -5.0e7f;
    p->bs.d2_max = 5.0e7f;
    p->bs.g2 = 0.0f;
    p->bs.u_max = 0.0f;
    p->bs.dx2d_tau = 0.005f;

    p->pi.kp = 240.0f;
    p->pi.ki = 400.0f;
    p->pi.g2 = 0.0f;
    p->pi.u_max = 0.0f;

    p->pid_servo.kp = 80.0f;
    p->pid_servo.ki = 0.0f;
    p->pid_servo.g2 = 0.0f;
    p->pid_servo.u_max = 0.0f;

    p->smc.c = 80.0f;
    p->smc.k = 5.0e6f;
    p->smc.g2 = 0.0f;
    p->smc.u_max = 0.0f;
    p->smc.dx2d_tau = 0.005f;

    p->pid.kp = 1.0e7f;
    p->pid.ki = 3.0e8f;
    p->pid.kd = 0.0f;
    p->pid.d_tau = 0.005f;
    p->pid.out_min = 0.0f;
    p->pid.out_max = 10.0e6f;

    p->etm.mode = ABS_ETM_NONE;
    p->etm.zeta = 20.0f;
    p->etm.theta = 0.5f;
    p->etm.gamma = 10.0f;
    p->etm.heartbeat_periods = 20u;
    p->etm.min_interval_periods = 1u;

    p->sensor_timeout_periods = 20u; /* P8: a gap of up to 20 ms is ridden through */
    p->fb_timeout_periods = 20u;
    p->demand_timeout_periods = 50u;
    p->status_every_periods = 10u;
    p->counter_max_delta = 1u;
    p->counter_max_jump = 4u; /* up to three frames lost: 3 ms of a 1 kHz stream */
    p->gap_hold_periods = 2u;
    abs_prot_default_params(&p->prot);
}

const char *abs_algorithm_name(abs_algorithm_t a)
{
    switch (a) {
    case ABS_ALG_PID:   return "pid";
    case ABS_ALG_QLF:   return "qlf";
    case ABS_ALG_BLF:   return "blf";
    case ABS_ALG_BSMC:  return "bsmc";
    case ABS_ALG_NSMC:  return "nsmc";
    case ABS_ALG_NSMCF: return "nsmcf";
    case ABS_ALG_NSMCR: return "nsmcr";
    default:            return "unknown";
    }
}

static bool same_name(const char *a, const char *b)
{
    uint16_t k = 0u;
    while ((a[k] != '\0') && (b[k] != '\0')) {
        if (a[k] != b[k]) {
            return false;
        }
        k++;
        if (k > 16u) {
            return false;
        }
    }
    return a[k] == b[k];
}

bool abs_algorithm_from_name(const char *name, abs_algorithm_t *out)
{
    uint16_t k;
    if (name == NULL) {
        return false;
    }
    for (k = 0u; k < (uint16_t)ABS_ALG_COUNT; ++k) {
        if (same_name(name, abs_algorithm_name((abs_algorithm_t)k))) {
            *out = (abs_algorithm_t)k;
            return true;
        }
    }
    return false;
}

/* ------------------------------------------------------------------------- */

static bool params_sane(const abs_bcu_params_t *p)
{
    const abs_bcu_model_t *m = &p->model;
    return ((uint16_t)p->algorithm < (uint16_t)ABS_ALG_COUNT) &&
           (p->n_wheels >= 1u) && (p->n_wheels <= ABS_MAX_WHEELS) &&
           (m->mass_kg > 0.0f) && (m->g_mps2 > 0.0f) && (m->rho >= 0.0f) &&
           (m->a_m > 0.0f) && (m->b_m > 0.0f) && (m->hc_m >= 0.0f) &&
           (m->wheel_radius_m > 0.0f) && (m->wheel_inertia > 0.0f) && (m->wheel_damping >= 0.0f) &&
           (m->kb > 0.0f) && (m->cb > 0.0f) && (m->l0 > 0.0f) &&
           (p->lambda_auto || ((p->lambda_d > 0.0f) && (p->lambda_p > p->lambda_d) && (p->lambda_p < 1.0f))) &&
           (p->onset_time_s >= 0.0f) && (p->v_min_mps > 0.0f) && (p->escalate_d1_s > 0.0f) &&
           (p->handover_speed_mps >= p->v_min_mps) && (p->handover_hyst_mps >= 0.0f) &&
           (p->handover_rate_pa_s > 0.0f) && (p->min_demand_pa >= 0.0f) &&
           (p->p_max_pa > 0.0f) && (p->u_max_radps > 0.0f) &&
           (p->degraded_pressure_pa >= 0.0f) && (p->ax_tau_s >= 0.0f) &&
           (p->sensor_timeout_periods >= 1u) && (p->fb_timeout_periods >= 1u) &&
           (p->demand_timeout_periods >= 1u) && (p->status_every_periods >= 1u) &&
           (p->counter_max_delta >= 1u) && (p->counter_max_delta <= 14u) &&
           (p->counter_max_jump >= p->counter_max_delta) && (p->counter_max_jump <= 14u) &&
           (p->gap_hold_periods >= 1u) && (p->gap_hold_periods <= p->sensor_timeout_periods) &&
           (p->gap_hold_periods <= p->fb_timeout_periods) &&
           abs_prot_params_valid(&p->prot);
}

static void channel_reset_laws(abs_bcu_channel_t *c)
{
    abs_slip_blf_reset(&c->blf);
    abs_slip_qlf_reset(&c->qlf);
    abs_csmc_reset(&c->csmc);
    abs_pressure_bs_reset(&c->bs);
    abs_pressure_pi_reset(&c->pi);
    abs_pressure_pi_reset(&c->servo);
    abs_pressure_smc_reset(&c->smc);
    abs_pid_reset(&c->pid);
    abs_slipref_reset(&c->slipref);
    c->d1_pinned_s = 0.0f;
}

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

/* Derives b->p's constants and initialises every module on it; false if a
 * module refuses its parameters. */
static bool configure(abs_bcu_t *b)
{
    uint16_t k;
    bool ok = true;
    abs_bcu_params_t *q = &b->p;

    b->g2 = q->model.cb * q->model.l0 / (2.0f * ABS_PI_F);
    q->csmc.g2 = b->g2;      q->csmc.u_max = q->u_max_radps;
    q->bs.g2 = b->g2;        q->bs.u_max = q->u_max_radps;
    q->pi.g2 = b->g2;        q->pi.u_max = q->u_max_radps;
    q->pid_servo.g2 = b->g2; q->pid_servo.u_max = q->u_max_radps;
    q->smc.g2 = b->g2;       q->smc.u_max = q->u_max_radps;
    q->pid.out_max = abs_minf(q->pid.out_max, q->p_max_pa);
    q->slipref.wheel_inertia = q->model.wheel_inertia;
    q->slipref.wheel_damping = q->model.wheel_damping;
    q->slipref.wheel_radius_m = q->model.wheel_radius_m;
    q->slipref.kb = q->model.kb;
    switch (q->algorithm) {
    case ABS_ALG_NSMCF: q->etm.mode = ABS_ETM_FIXED; break;
    case ABS_ALG_NSMCR: q->etm.mode = ABS_ETM_RELATIVE; break;
    default:            q->etm.mode = ABS_ETM_NONE; break;
    }

    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        abs_bcu_channel_t *c = &b->ch[k];
        ok = abs_slip_blf_init(&c->blf, &q->blf) && ok;
        ok = abs_slip_qlf_init(&c->qlf, &q->qlf) && ok;
        ok = abs_csmc_init(&c->csmc, &q->csmc) && ok;
        ok = abs_pressure_bs_init(&c->bs, &q->bs) && ok;
        ok = abs_pressure_pi_init(&c->pi, &q->pi) && ok;
        ok = abs_pressure_pi_init(&c->servo, &q->pid_servo) && ok;
        ok = abs_pressure_smc_init(&c->smc, &q->smc) && ok;
        ok = abs_pid_init(&c->pid, &q->pid) && ok;
        ok = abs_etm_init(&c->etm, &q->etm) && ok;
        ok = abs_slipref_init(&c->slipref, &q->slipref) && ok;
    }
    ok = abs_tyre_init(&b->tyre, &q->model.tyre) && ok;
    return ok && abs_is_finite(b->g2) && (b->g2 > 0.0f);
}

bool abs_bcu_init(abs_bcu_t *b, const abs_bcu_params_t *p)
{
    bool ok;
    uint16_t n = p->n_wheels;

    b->p = *p;
    if (b->p.status_every_periods < 1u) {
        b->p.status_every_periods = 1u;
    }
    ok = params_sane(p) && configure(b);
    if (!ok) {
        /* Refused (issue 12): the built-in set takes over, the F28335
         * image's default (NSMCR, declared dry, escalating reference), on the
         * channels wired if their number is valid, so that the pilot still
         * brakes with anti-skid; ABS_FAULT_CONFIG stands (fault output). */
        abs_bcu_default_params(&b->p, ABS_ALG_NSMCR);
        if ((n >= 1u) && (n <= ABS_MAX_WHEELS)) {
            b->p.n_wheels = n;
        }
        (void)configure(b); /* always accepted: DefaultsOfEveryAlgorithmAndWheelCountAreAccepted */
    }
    b->config_ok = ok;
    abs_bcu_reset(b);
    return ok;
}

void abs_bcu_reset(abs_bcu_t *b)
{
    uint16_t k;
    abs_bcu_inputs_t *in = &b->in;

    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        abs_bcu_channel_t *c = &b->ch[k];
        channel_reset_laws(c);
        abs_etm_reset(&c->etm);
        c->lambda_start = 0.0f;
        c->onset_elapsed_s = 0.0f;
        c->x2d_prev_pa = 0.0f;
        c->p_est_pa = 0.0f;
        c->slip_controlled = false;
        c->resp_anchor_pa = 0.0f;
        c->resp_expect_pa = 0.0f;
        c->resp_bad = false;
        c->mu_nom_at = -1.0f; /* no slip evaluated yet (a slip is never below -1) */
        c->mu_nom = 0.0f;
        signals_clear(&c->sig);
        in->wheel_speed_radps[k] = 0.0f;
        in->pressure_pa[k] = 0.0f;
        in->emac_fault[k] = false;
        in->emac_saturated[k] = false;
        in->age_fb[k] = 0xFFFFu;
        in->seen_fb[k] = false;
        abs_e2e_rx_init(&in->e2e_fb[k], b->p.counter_max_delta);
    }
    for (k = 0u; k < 2u; ++k) {
        in->age_rdu[k] = 0xFFFFu;
        in->seen_rdu[k] = false;
        abs_e2e_rx_init(&in->e2e_rdu[k], b->p.counter_max_delta);
    }
    in->ground_speed_mps = 0.0f;
    in->weight_on_wheels = false;
    in->demand_pa = 0.0f;
    in->age_demand = 0xFFFFu;
    in->seen_demand = false;
    in->rdu_counter_a = 0u;
    abs_e2e_rx_init(&in->e2e_demand, b->p.counter_max_delta);

    b->cnt.frames_ok = 0u;
    b->cnt.rejected_id = 0u;
    b->cnt.rejected_dlc = 0u;
    b->cnt.rejected_crc = 0u;
    b->cnt.rejected_range = 0u;
    b->cnt.counter_repeat = 0u;
    b->cnt.counter_jump = 0u;
    b->cnt.cmd_frames_sent = 0u;
    b->cnt.periods = 0u;
    b->v_prev_mps = 0.0f;
    b->v_est_mps = 0.0f;
    b->decel_hold_mps2 = 0.0f;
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
    abs_prot_init(&b->prot);
    b->status_countdown = 1u; /* first status frame in the first period */
    b->cmd_counter[0] = 0u;
    b->cmd_counter[1] = 0u;
    for (k = 0u; k < 2u; ++k) {
        b->rtt[k].wait_since = 0u;
        b->rtt[k].waiting = false;
        b->rtt[k].late = false;
    }
    b->status_counter = 0u;
    b->bus_errors_external = 0u;
}

/* ------------------------------------------------------------------------- */
/* Receive                                                                    */

static abs_msg_status_t account(abs_bcu_t *b, abs_msg_status_t st)
{
    switch (st) {
    case ABS_MSG_OK:          b->cnt.frames_ok++; break;
    case ABS_MSG_ERR_ID:      b->cnt.rejected_id++; break;
    case ABS_MSG_ERR_DLC:     b->cnt.rejected_dlc++; b->fault_latched |= ABS_FAULT_BAD_FRAME; break;
    case ABS_MSG_ERR_CRC:     b->cnt.rejected_crc++; b->fault_latched |= ABS_FAULT_BAD_FRAME; break;
    case ABS_MSG_ERR_RANGE:   b->cnt.rejected_range++; b->fault_latched |= ABS_FAULT_BAD_FRAME; break;
    case ABS_MSG_ERR_REPEAT:  b->cnt.counter_repeat++; b->fault_latched |= ABS_FAULT_COUNTER; break;
    case ABS_MSG_ERR_COUNTER: b->cnt.counter_jump++; b->fault_latched |= ABS_FAULT_COUNTER; break;
    default:                  break;
    }
    return st;
}

/* Counter supervision (AUTOSAR E2E style): a repeat is stale and rejected; an
 * advance of up to counter_max_jump means frames were lost, the data itself is
 * fresh and is used (the jump is counted); a larger advance is an old or
 * foreign frame and is rejected, the counter re-synchronised on it so that the
 * next frame in sequence is accepted. */
static bool counter_accepts(abs_bcu_t *b, abs_e2e_rx_t *rx, uint16_t counter, abs_msg_status_t *st)
{
    uint16_t before = rx->last;
    bool had = rx->valid;
    *st = abs_e2e_rx_check(rx, counter);
    if (*st == ABS_MSG_ERR_REPEAT) {
        return false;
    }
    if (*st == ABS_MSG_ERR_COUNTER) {
        uint16_t delta = (uint16_t)((uint16_t)((counter & 0xFu) + 16u - before) & 0xFu);
        (void)account(b, *st);
        if (had && (delta > b->p.counter_max_jump)) {
            return false;
        }
        *st = ABS_MSG_OK;
    }
    return true;
}

abs_msg_status_t abs_bcu_rx_frame(abs_bcu_t *b, const abs_can_frame_t *f)
{
    abs_msg_status_t st = ABS_MSG_ERR_ID;
    uint16_t counter = 0u;
    abs_bcu_inputs_t *in = &b->in;
    uint32_t id = f->id;

    if ((id == ABS_ID_RDU_SENSOR_A) || (id == ABS_ID_RDU_SENSOR_B)) {
        abs_rdu_sensor_t m;
        uint16_t bank = (uint16_t)((id == ABS_ID_RDU_SENSOR_A) ? 0u : 1u);
        st = abs_decode_rdu_sensor(f, bank, &m, &counter);
        if ((st == ABS_MSG_OK) && counter_accepts(b, &in->e2e_rdu[bank], counter, &st)) {
            in->wheel_speed_radps[2u * bank] = m.wheel_speed_radps[0];
            in->wheel_speed_radps[(2u * bank) + 1u] = m.wheel_speed_radps[1];
            in->ground_speed_mps = m.ground_speed_mps;
            in->weight_on_wheels = m.weight_on_wheels;
            in->age_rdu[bank] = 0u;
            in->seen_rdu[bank] = true;
            if (bank == 0u) {
                in->rdu_counter_a = counter;
            }
        }
    } else if ((id >= ABS_ID_EMAC_FB_BASE) && (id < (ABS_ID_EMAC_FB_BASE + ABS_MAX_WHEELS))) {
        abs_emac_fb_t m;
        uint16_t i = (uint16_t)((id - ABS_ID_EMAC_FB_BASE) & 0x3u);
        st = abs_decode_emac_fb(f, i, &m, &counter);
        if ((st == ABS_MSG_OK) && counter_accepts(b, &in->e2e_fb[i], counter, &st)) {
            abs_bcu_rtt_t *r = &b->rtt[BANK_OF(i)];
            in->pressure_pa[i] = m.pressure_pa;
            in->emac_fault[i] = m.emac_fault;
            in->emac_saturated[i] = m.emac_saturated;
            /* the EMAC applied a command sent at or after the oldest one
             * waiting (a lost one is passed by a later one): its round trip */
            if (r->waiting) {
                uint16_t rtt = STAMP_AGE(b, m.cmd_stamp);
                if (rtt <= STAMP_AGE(b, r->wait_since)) {
                    r->late = rtt > ABS_LATENCY_MAX_PERIODS;
                    r->waiting = false;
                }
            }
            in->age_fb[i] = 0u;
            in->seen_fb[i] = true;
        }
    } else if (id == ABS_ID_PILOT_DEMAND) {
        abs_pilot_demand_t m;
        st = abs_decode_pilot_demand(f, &m, &counter);
        if ((st == ABS_MSG_OK) && counter_accepts(b, &in->e2e_demand, counter, &st)) {
            in->demand_pa = m.parking ? 0.0f : m.demand_pa;
            in->age_demand = 0u;
            in->seen_demand = true;
        }
    } else {
        st = ABS_MSG_ERR_ID;
    }
    return account(b, st);
}

void abs_bcu_report_bus_errors(abs_bcu_t *b, uint16_t count)
{
    uint32_t sum = (uint32_t)b->bus_errors_external + (uint32_t)count;
    b->bus_errors_external = (uint16_t)((sum > 0xFFFFu) ? 0xFFFFu : sum);
}

/* ------------------------------------------------------------------------- */
/* Step                                                                       */

static uint16_t age_inc(uint16_t a)
{
    return (a < 0xFFFFu) ? (uint16_t)(a + 1u) : a;
}

/* Nominal main-wheel load from the vertical and pitch balance of eq. (1) with the
 * measured deceleration (load transfer to the nose under braking), per wheel. */
static float nominal_wheel_load(const abs_bcu_t *b, float v, float ax)
{
    const abs_bcu_model_t *m = &b->p.model;
    float lift = 0.5f * m->cy * m->rho * m->sy_m2 * v * v;
    float total = ((((m->mass_kg * m->g_mps2) - lift) * m->b_m) + (m->mass_kg * ax * m->hc_m)) / (m->a_m + m->b_m);
    return abs_maxf(total, 0.0f) / (float)b->p.n_wheels;
}

typedef struct {
    float v;          /* ground speed (m/s) */
    float v_eff;      /* max(V, v_min) */
    float ax;         /* filtered dV/dt */
    float n_m;        /* nominal load per main wheel (N) */
    float demand;     /* pressure upper bound (Pa) */
    bool  rdu_ok[2];
    bool  wheel_ok[ABS_MAX_WHEELS]; /* wheel speed plausible (protections.h) */
    bool  demand_stale;
    bool  auto_ref;   /* the automatic reference: configured, or escalated to (P7) */
    bool  ref_switched; /* escalated this period: every slip loop starts again */
    int16_t probe;    /* the wheel released to re-anchor the speed estimate, or -1 */
} step_ctx_t;

static abs_pressure_output_t run_pressure_law(abs_bcu_t *b, abs_bcu_channel_t *c,
                                              const abs_pressure_input_t *pin, float dt_s)
{
    switch (b->p.algorithm) {
    case ABS_ALG_PID:  return abs_pressure_pi_step(&c->servo, pin, dt_s);
    case ABS_ALG_QLF:  return abs_pressure_bs_step(&c->bs, pin, dt_s);
    case ABS_ALG_BLF:  return abs_pressure_pi_step(&c->pi, pin, dt_s);
    case ABS_ALG_BSMC: return abs_pressure_smc_step(&c->smc, pin, dt_s);
    default:           return abs_csmc_step(&c->csmc, pin, dt_s);
    }
}

static float current_d2_hat(const abs_bcu_t *b, const abs_bcu_channel_t *c)
{
    if (b->p.algorithm == ABS_ALG_QLF) {
        return c->bs.d2_hat;
    }
    if (b->p.algorithm >= ABS_ALG_NSMC) {
        return c->csmc.d2_hat;
    }
    return 0.0f;
}

static abs_wheel_mode_t next_mode(const abs_bcu_t *b, const abs_bcu_channel_t *c,
                                  const step_ctx_t *x, uint16_t w)
{
    const abs_bcu_params_t *p = &b->p;
    abs_wheel_mode_t prev = c->sig.mode;
    if (x->demand < p->min_demand_pa) {
        return ABS_WHEEL_OFF;
    }
    if (!x->rdu_ok[BANK_OF(w)] || !x->wheel_ok[w] || b->rtt[BANK_OF(w)].late) {
        return ABS_WHEEL_DEGRADED;
    }
    if (prev == ABS_WHEEL_LOWSPEED) {
        return (x->v > (p->handover_speed_mps + p->handover_hyst_mps)) ? ABS_WHEEL_ANTISKID : ABS_WHEEL_LOWSPEED;
    }
    return (x->v < p->handover_speed_mps) ? ABS_WHEEL_LOWSPEED : ABS_WHEEL_ANTISKID;
}

/* Protections (protections.h) on this period's inputs; their verdicts go to
 * b->prot_out and into x (plausibility), the channels apply the rest. */
static void run_protections(abs_bcu_t *b, step_ctx_t *x, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;
    const abs_bcu_inputs_t *in = &b->in;
    abs_prot_input_t pi;
    uint16_t k;

    pi.n_wheels = p->n_wheels;
    pi.wheel_radius_m = p->model.wheel_radius_m;
    pi.dt_s = dt_s;
    pi.wow = in->weight_on_wheels;
    pi.braking = x->demand >= p->min_demand_pa;
    for (k = 0u; k < 2u; ++k) {
        pi.rdu_fresh[k] = in->seen_rdu[k] && (in->age_rdu[k] == 1u);
        pi.rdu_ok[k] = x->rdu_ok[k];
    }
    pi.ground_speed_mps = in->ground_speed_mps;
    for (k = 0u; k < p->n_wheels; ++k) { /* the protections read the configured wheels only */
        pi.wheel_speed_radps[k] = in->wheel_speed_radps[k];
        pi.fb_fresh[k] = in->seen_fb[k] && (in->age_fb[k] == 1u);
        pi.fb_ok[k] = in->age_fb[k] <= p->fb_timeout_periods;
        pi.pressure_pa[k] = in->pressure_pa[k];
        pi.active[k] = b->ch[k].sig.mode != ABS_WHEEL_OFF;
        pi.x2d_prev_pa[k] = b->ch[k].x2d_prev_pa;
    }
    b->prot_out = abs_prot_step(&b->prot, &p->prot, &pi);
    b->fault_latched |= b->prot_out.latch;
    x->probe = -1;
    if (b->prot_out.ground_ok) {
        b->probe_countdown = ABS_PROBE_EVERY_PERIODS;
        b->probe_left = 0u;
        b->v_est_mps = x->v;
        if ((x->ax < 0.0f) && (x->ax > -15.0f)) {
            b->decel_hold_mps2 = -x->ax;
        }
    } else {
        /* No usable ground speed (P5): V from the fastest plausible wheel,
         * falling no faster than the deceleration measured before the loss,
         * so that slip control and the locked-wheel checks go on. Without a
         * plausible wheel either, every channel is DEGRADED. */
        float vmax = -1.0f;
        for (k = 0u; k < p->n_wheels; ++k) {
            if (x->rdu_ok[BANK_OF(k)] && b->prot_out.wheel_ok[k]) {
                vmax = abs_maxf(vmax, p->model.wheel_radius_m * in->wheel_speed_radps[k]);
            }
        }
        if (vmax >= 0.0f) {
            if (b->probe_left > 0u) {
                b->probe_left--;
                if (b->probe_left == 0u) {
                    b->probe_wheel = (uint16_t)((b->probe_wheel + 1u) % p->n_wheels);
                }
            } else {
                b->probe_countdown--;
                if (b->probe_countdown == 0u) {
                    b->probe_countdown = ABS_PROBE_EVERY_PERIODS;
                    b->probe_left = ABS_PROBE_PERIODS;
                }
            }
            x->probe = (b->probe_left > 0u) ? (int16_t)b->probe_wheel : (int16_t)-1;
            b->v_est_mps = abs_maxf(vmax, b->v_est_mps - abs_maxf(b->decel_hold_mps2, 0.5f) * dt_s);
            x->v = b->v_est_mps;
            x->v_eff = abs_maxf(x->v, p->v_min_mps);
            x->ax = -b->decel_hold_mps2;
            x->n_m = nominal_wheel_load(b, x->v, x->ax);
        } else {
            x->rdu_ok[0] = false;
            x->rdu_ok[1] = false;
        }
    }
    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        x->wheel_ok[k] = b->prot_out.wheel_ok[k];
    }
}

/* Runs one channel; returns the computed command u(t) (finite). */
static float channel_step(abs_bcu_t *b, uint16_t w, const step_ctx_t *x, float dt_s)
{
    const abs_bcu_params_t *p = &b->p;
    const abs_bcu_model_t *m = &p->model;
    abs_bcu_channel_t *c = &b->ch[w];
    abs_bcu_channel_signals_t *s = &c->sig;
    abs_wheel_mode_t mode = next_mode(b, c, x, w);
    abs_pressure_input_t pin;
    abs_pressure_output_t pout;
    float wheel = b->in.wheel_speed_radps[w];
    float lambda = abs_clampf((x->v - (m->wheel_radius_m * wheel)) / x->v_eff, -1.0f, 1.0f);
    float upper = abs_minf(p->p_max_pa, x->demand);
    float kb = p->lambda_p - p->lambda_d;
    float x2d;

    /* a locked-wheel release ended, or the reference escalated: onset again */
    bool rearm = b->prot_out.rearm[w] || x->ref_switched;
    uint16_t age_rdu = b->in.age_rdu[BANK_OF(w)];
    uint16_t age_fb = b->in.age_fb[w];
    /* a short gap (P8): this wheel's speed or pressure frames missed for more
     * than gap_hold_periods but not yet timed out: ride it through */
    bool gap = (mode != ABS_WHEEL_OFF) &&
               (((age_rdu > p->gap_hold_periods) && (age_rdu <= p->sensor_timeout_periods)) ||
                ((age_fb > p->gap_hold_periods) && (age_fb <= p->fb_timeout_periods)));

    if ((mode == ABS_WHEEL_ANTISKID) && ((s->mode != ABS_WHEEL_ANTISKID) || rearm)) {
        /* brake onset (or return from hand-over): start the reference at the
         * measured slip so that |e_1(0)| < k_b (SPEC section 3) */
        c->lambda_start = abs_clampf(lambda, 0.0f, x->auto_ref ? p->slipref.lambda_init : p->lambda_d);
        c->onset_elapsed_s = 0.0f;
        if ((s->mode == ABS_WHEEL_OFF) || rearm) {
            channel_reset_laws(c);
        }
    }
    if ((mode == ABS_WHEEL_OFF) && (s->mode != ABS_WHEEL_OFF)) {
        channel_reset_laws(c);
    }
    c->slip_controlled = (mode == ABS_WHEEL_ANTISKID) || (c->slip_controlled && (mode != ABS_WHEEL_OFF));

    s->lambda = lambda;
    s->f1 = 0.0f;
    s->g1 = 0.0f;
    s->e1 = 0.0f;
    s->z = 0.0f;
    pin.g1 = 0.0f;
    pin.z = 0.0f;

    if ((mode == ABS_WHEEL_ANTISKID) && gap) {
        x2d = c->x2d_prev_pa; /* laws frozen through the gap, reference kept */
    } else if (mode == ABS_WHEEL_ANTISKID) {
        abs_slip_input_t sin;
        abs_slip_output_t sout;
        float r = m->wheel_radius_m;
        float sph;
        float mu_nom;

        float target = p->lambda_d;     /* where the reference goes */
        float dtarget = 0.0f;
        float mu_measured = 0.0f;
        if (x->auto_ref) {
            /* runway-agnostic reference (slip_reference.h) */
            abs_slipref_output_t ro = abs_slipref_step(&c->slipref, lambda, wheel, b->in.pressure_pa[w],
                                                       x->n_m, dt_s);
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
            sin.lambda_ref = c->lambda_start + (target - c->lambda_start) * sm;
            sin.dlambda_ref = (dtarget * sm) + ((target - c->lambda_start) * abs_smoothstep_deriv(sph) / p->onset_time_s);
        } else {
            sin.lambda_ref = target;
            sin.dlambda_ref = dtarget;
        }
        c->onset_elapsed_s = abs_minf(c->onset_elapsed_s + dt_s, p->onset_time_s + 1.0f);

        /* nominal model, SPEC section 3 */
        /* With the friction term at the reference, the plant's own friction slope
         * f_1(lambda) - f_1(lambda_ref) stays in the loop as damping instead of being
         * cancelled through the lagging actuator (docs/control-law.md). */
        if (x->auto_ref) {
            mu_nom = mu_measured;  /* no runway is declared: the measured friction */
        } else {
            float at = p->f1_at_reference ? sin.lambda_ref : lambda;
            if (!(at == c->mu_nom_at)) { /* the reference mostly stands still: evaluate once */
                c->mu_nom_at = at;
                c->mu_nom = abs_tyre_mu(&b->tyre, at);
            }
            mu_nom = c->mu_nom;
        }
        sin.lambda = lambda;
        sin.k_b = kb;
        sin.g1 = m->kb * r / (m->wheel_inertia * x->v_eff);
        sin.f1 = (((1.0f - lambda) * x->ax) -
                  ((r / m->wheel_inertia) * ((r * mu_nom * x->n_m) - (m->wheel_damping * wheel)))) / x->v_eff;
        if (p->algorithm == ABS_ALG_PID) {
            float e1 = sin.lambda_ref - lambda;
            x2d = abs_pid_step(&c->pid, e1, upper, dt_s);
            sout.e1 = e1;
            sout.z = 0.0f;
            sout.x2d = x2d;
        } else if (p->algorithm == ABS_ALG_QLF) {
            float d1_before = c->qlf.d1_hat;
            sout = abs_slip_qlf_step(&c->qlf, &sin, dt_s);
            if (!(sout.x2d < upper) && (upper < p->p_max_pa)) {
                c->qlf.d1_hat = d1_before; /* clamped by the pedal: no wind-up */
            }
        } else {
            float d1_before = c->blf.d1_hat;
            sout = abs_slip_blf_step(&c->blf, &sin, dt_s);
            /* Clamped by the pedal (issue 12, finding 3): d1_hat would integrate
             * a slip error the pedal, not the runway, causes, and release it
             * as an overshoot when the pedal rises. At p_max it adapts on:
             * there the estimate is what follows a runway change. */
            if (!(sout.x2d < upper) && (upper < p->p_max_pa)) {
                c->blf.d1_hat = d1_before;
            }
        }
        x2d = sout.x2d;
        if (p->escalate_reference && !x->auto_ref) {
            /* P7: the BLF's disturbance estimate pinned at its bound (the
             * projection holds it there exactly): the declared runway is not
             * the one under the wheel */
            float d1 = c->blf.d1_hat;
            c->d1_pinned_s = ((d1 >= p->blf.d1_max) || (d1 <= p->blf.d1_min)) ? (c->d1_pinned_s + dt_s) : 0.0f;
            b->escalate_request = b->escalate_request || (c->d1_pinned_s >= p->escalate_d1_s);
        }
        s->lambda_ref = sin.lambda_ref;
        s->e1 = sout.e1;
        s->z = sout.z;
        s->f1 = sin.f1;
        s->g1 = sin.g1;
        pin.g1 = sin.g1;
        pin.z = sout.z;
    } else if (mode == ABS_WHEEL_LOWSPEED) {
        /* hand-over: pressure control toward the demand, rate limited */
        /* rate limited on the way up only: a lower demand is followed at once */
        x2d = abs_minf(upper, c->x2d_prev_pa + (p->handover_rate_pa_s * dt_s));
        s->lambda_ref = 0.0f;
    } else if (mode == ABS_WHEEL_DEGRADED) {
        uint16_t q = (uint16_t)(w ^ 1u);
        if ((q < p->n_wheels) && x->rdu_ok[BANK_OF(w)] && x->wheel_ok[q] &&
            (b->ch[q].sig.mode == ABS_WHEEL_ANTISKID)) {
            /* this wheel's speed lost, its partner's good and in slip
             * control: brake as the partner does but never above the
             * degraded limit (pair control: a fixed 3 MPa locks a wheel on
             * ice; the partner's full pressure can hold a wheel that is past
             * the peak locked on wet) */
            x2d = abs_minf(abs_minf(upper, p->degraded_pressure_pa), b->ch[q].x2d_prev_pa);
        } else {
            /* no wheel-speed data: anti-skid off, pressure limited; after slip
             * control the last slip-controlled pressure is held (ramping to
             * 3 MPa locked both wheels on ice in 0.15 s of lost RDU frames) */
            float lim = abs_minf(upper, p->degraded_pressure_pa);
            x2d = c->slip_controlled ? abs_minf(lim, c->x2d_prev_pa)
                                     : abs_minf(lim, c->x2d_prev_pa + (p->handover_rate_pa_s * dt_s));
        }
        s->lambda_ref = 0.0f;
    } else {
        x2d = 0.0f;
        s->lambda_ref = 0.0f;
    }

    if (b->prot_out.inhibit[w] || b->prot_out.release[w] || (x->probe == (int16_t)w)) {
        x2d = 0.0f; /* touchdown or locked-wheel protection, or a re-anchoring probe: released */
    }
    if (!abs_is_finite(x2d)) {
        channel_reset_laws(c); /* a NaN in a law's state would otherwise stay */
        x2d = 0.0f;
        b->nonfinite_now = true;
    }
    x2d = abs_clampf(x2d, 0.0f, upper);
    c->x2d_prev_pa = x2d;
    s->x2d_pa = x2d;

    /* The pressure the laws close on: the measured one, or, while feedback is
     * lost or implausible, the last one advanced by the motor speed the EMAC
     * holds (dP/dt = g2 w_m, docs/safety.md). Release and braking keep their
     * authority without feedback (P2, P4). */
    bool fb_trusted = (b->in.age_fb[w] <= p->fb_timeout_periods) && b->prot_out.pressure_ok[w];
    if (fb_trusted) {
        /* Pressure response: while the EMAC holds an apply speed the reading
         * must rise with the screw (a reading stuck low, or one that arrives
         * late, does not). Untrusted until it meets the estimate again. */
        float meas = b->in.pressure_pa[w];
        if (c->resp_bad) {
            /* an open-loop estimate drifts (the screw may not have moved: a
             * command late or lost): it is drawn to the reading on
             * ABS_RESPONSE_BLEED_S, so the distrust ends within a few of those */
            c->p_est_pa += (meas - c->p_est_pa) * (dt_s / ABS_RESPONSE_BLEED_S);
            c->resp_bad = (meas > (c->p_est_pa + ABS_RESPONSE_AGREE_PA)) || (meas < (c->p_est_pa - ABS_RESPONSE_AGREE_PA));
        } else if ((c->etm.held > 0.0f) && !b->in.emac_saturated[w]) {
            c->resp_expect_pa += b->g2 * c->etm.held * dt_s;
            if (c->resp_expect_pa >= ABS_RESPONSE_MIN_PA) {
                c->resp_bad = (meas - c->resp_anchor_pa) < (ABS_RESPONSE_RATIO * c->resp_expect_pa);
                c->p_est_pa = c->resp_anchor_pa + c->resp_expect_pa;
                c->resp_anchor_pa = meas;
                c->resp_expect_pa = 0.0f;
            }
        } else {
            c->resp_anchor_pa = meas;
            c->resp_expect_pa = 0.0f;
        }
        fb_trusted = !c->resp_bad;
    }
    if (fb_trusted) {
        c->p_est_pa = b->in.pressure_pa[w];
    } else {
        c->p_est_pa = abs_clampf(c->p_est_pa + (b->g2 * c->etm.held * dt_s), 0.0f, p->p_max_pa);
    }
    pin.x2d = x2d;
    pin.pressure = c->p_est_pa;
    if (gap) {
        /* a short gap in the inputs (P8): hold the pressure, laws frozen */
        pout.u = 0.0f;
        pout.e2 = x2d - pin.pressure;
        pout.dx2d = 0.0f;
        pout.saturated = false;
    } else if ((mode != ABS_WHEEL_OFF) && b->prot_out.release[w]) {
        /* locked-wheel release: retract at full speed whatever the pressure
         * reading says (a reading stuck at 0 held 10 MPa on a locked wheel) */
        pout.e2 = -pin.pressure;
        pout.u = -p->u_max_radps;
        pout.dx2d = 0.0f;
        pout.saturated = false;
    } else if (mode == ABS_WHEEL_OFF) {
        /* release: drive the screw back with the pressure falling on a 10 ms
         * time constant (at most full speed) until P ~ 0: all brakes below
         * 0.5 MPa within 0.25 s of a pedal release (P2), the pressure never
         * long above a falling pedal (P3). A tenth of full speed, as before,
         * took 0.29 s from 5 MPa. */
        pout.e2 = -pin.pressure;
        if (!fb_trusted && b->in.seen_fb[w]) {
            /* blind (feedback lost or implausible): the estimate runs ahead of
             * the lagging screw, so retract at full speed to the end stop */
            pout.u = -p->u_max_radps;
        } else {
            pout.u = (pin.pressure > p->min_demand_pa)
                         ? -abs_minf(p->u_max_radps, pin.pressure / (b->g2 * ABS_RELEASE_TAU_S))
                         : 0.0f;
        }
        pout.dx2d = 0.0f;
        pout.saturated = false;
    } else {
        pout = run_pressure_law(b, c, &pin, dt_s);
    }
    if (!abs_is_finite(pout.u)) {
        channel_reset_laws(c);
        pout.u = 0.0f;
        b->nonfinite_now = true;
    }
    s->e2_pa = pout.e2;
    s->u_radps = abs_clampf(pout.u, -p->u_max_radps, p->u_max_radps);
    s->d1_hat = (p->algorithm == ABS_ALG_QLF) ? c->qlf.d1_hat : c->blf.d1_hat;
    s->d2_hat = current_d2_hat(b, c);
    s->mode = mode;
    return s->u_radps;
}

static uint16_t emit_status(abs_bcu_t *b, abs_can_frame_t *out, uint16_t n, uint16_t cap)
{
    abs_bcu_status_t st;
    uint16_t k;
    uint32_t errs;

    if (n >= cap) {
        return n;
    }
    st.status_word = b->status_word;
    st.fault_word = (uint16_t)(b->fault_word | b->fault_latched);
    st.wheel_modes = 0u;
    for (k = 0u; k < b->p.n_wheels; ++k) {
        st.wheel_modes = (uint16_t)(st.wheel_modes | (((uint16_t)b->ch[k].sig.mode & 3u) << (2u * k)));
    }
    errs = b->cnt.rejected_dlc + b->cnt.rejected_crc + b->cnt.rejected_range +
           b->cnt.counter_repeat + b->cnt.counter_jump + (uint32_t)b->bus_errors_external;
    st.bus_errors = (uint16_t)((errs > 255u) ? 255u : errs);
    if (abs_encode_bcu_status(&st, b->status_counter, &out[n]) == ABS_MSG_OK) {
        b->status_counter = (uint16_t)((b->status_counter + 1u) & 0xFu);
        b->fault_latched = 0u;
        return (uint16_t)(n + 1u);
    }
    return n;
}

uint16_t abs_bcu_step(abs_bcu_t *b, float dt_arg_s, abs_can_frame_t *out, uint16_t cap)
{
    float dt_s = dt_arg_s;
    const abs_bcu_params_t *p = &b->p;
    abs_bcu_inputs_t *in = &b->in;
    step_ctx_t x = {0};
    uint16_t n = 0u;
    uint16_t k;
    uint16_t banks = (uint16_t)((p->n_wheels + 1u) / 2u);
    bool send_bank[2] = {false, false};
    uint16_t fault = 0u;
    uint16_t status = 0u;

    b->cnt.periods++;
    if (!(dt_s > 0.0f) || !abs_is_finite(dt_s)) {
        dt_s = 1.0e-3f;
    }

    /* input supervision */
    for (k = 0u; k < 2u; ++k) {
        in->age_rdu[k] = age_inc(in->age_rdu[k]);
        x.rdu_ok[k] = in->seen_rdu[k] && (in->age_rdu[k] <= p->sensor_timeout_periods);
        if ((k < banks) && !x.rdu_ok[k]) {
            fault |= ABS_FAULT_RDU_TIMEOUT;
        } else if ((k < banks) && in->seen_rdu[k] && (in->age_rdu[k] > p->gap_hold_periods)) {
            fault |= ABS_FAULT_INPUT_GAP;
        } else {
            /* fresh, or a bank this unit does not have */
        }
    }
    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        in->age_fb[k] = age_inc(in->age_fb[k]);
        if ((k < p->n_wheels) && (in->age_fb[k] > p->fb_timeout_periods)) {
            fault |= ABS_FAULT_FB_TIMEOUT;
        } else if ((k < p->n_wheels) && in->seen_fb[k] && (in->age_fb[k] > p->gap_hold_periods)) {
            fault |= ABS_FAULT_INPUT_GAP;
        } else {
            /* fresh, or a wheel this unit does not have */
        }
        if ((k < p->n_wheels) && in->emac_fault[k]) {
            fault |= ABS_FAULT_EMAC;
        }
    }
    for (k = 0u; k < banks; ++k) {
        abs_bcu_rtt_t *r = &b->rtt[k];
        if (r->waiting) {
            /* pressure frames come in, none answers: late too (with no frames
             * at all it is the feedback time-out's, not this) */
            uint16_t age = STAMP_AGE(b, r->wait_since);
            r->late = r->late || ((age > ABS_LATENCY_MAX_PERIODS) && (in->age_fb[2u * k] == 1u));
            r->waiting = age < ABS_STAMP_SPAN_PERIODS;
        }
        if (r->late) {
            fault |= ABS_FAULT_LATENCY;
        }
    }
    in->age_demand = age_inc(in->age_demand);
    x.demand_stale = !in->seen_demand || (in->age_demand > p->demand_timeout_periods);
    if (x.demand_stale) {
        fault |= ABS_FAULT_DEMAND_TIMEOUT; /* last valid demand is held (0 if none yet) */
    }

    /* aircraft state */
    x.v = in->ground_speed_mps;
    if (b->ax_primed) {
        b->ax_mps2 = abs_lowpass(b->ax_mps2, (x.v - b->v_prev_mps) / dt_s, p->ax_tau_s, dt_s);
    } else {
        b->ax_mps2 = 0.0f;
        b->ax_primed = x.rdu_ok[0];
    }
    b->v_prev_mps = x.v;
    x.ax = abs_clampf(b->ax_mps2, -30.0f, 30.0f);
    x.v_eff = abs_maxf(x.v, p->v_min_mps);
    x.n_m = nominal_wheel_load(b, x.v, x.ax);
    x.demand = abs_clampf(in->demand_pa, 0.0f, p->p_max_pa);

    if (!b->config_ok) {
        fault |= ABS_FAULT_CONFIG;
    }
    status = b->config_ok ? ABS_STATUS_CONFIG_OK : 0u;
    if (x.demand >= p->min_demand_pa) {
        status |= ABS_STATUS_BRAKING;
    }
    run_protections(b, &x, dt_s);
    fault |= b->prot_out.fault;
    status |= b->prot_out.status;

    /* Runway surprise (P7): a fixed reference that locked a wheel, or whose
     * slip loop ran out of adaptation range, is beyond this runway's peak;
     * the automatic reference takes over for the rest of the landing (until
     * the aircraft is airborne again). */
    if (b->ref_escalated && (b->prot.airborne_time_s >= p->prot.airborne_rearm_s)) {
        b->ref_escalated = false;
    }
    if (p->escalate_reference && !p->lambda_auto && !b->ref_escalated &&
        (b->escalate_request || ((b->prot_out.latch & ABS_FAULT_LOCKED_WHEEL) != 0u))) {
        b->ref_escalated = true; /* d1_hat pinned last period, or a wheel released now */
        x.ref_switched = true;
    }
    b->escalate_request = false;
    x.auto_ref = p->lambda_auto || b->ref_escalated;
    if (b->ref_escalated) {
        status |= ABS_STATUS_REF_ESCALATED;
    }

    b->nonfinite_now = false;
    for (k = 0u; k < p->n_wheels; ++k) {
        abs_bcu_channel_t *c = &b->ch[k];
        float u = channel_step(b, k, &x, dt_s);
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
        if (c->resp_bad) {
            fault |= ABS_FAULT_PRESSURE_SENSOR; /* the reading does not follow the screw */
        }
        switch (c->sig.mode) {
        case ABS_WHEEL_ANTISKID: status |= ABS_STATUS_ANTISKID; break;
        case ABS_WHEEL_LOWSPEED: status |= ABS_STATUS_LOWSPEED; break;
        case ABS_WHEEL_DEGRADED: status |= ABS_STATUS_DEGRADED; break;
        default: break;
        }
    }
    if (b->nonfinite_now) {
        fault |= ABS_FAULT_NONFINITE; /* stands while a law keeps producing NaN/Inf */
    }
    b->fault_word = fault;
    b->fault_latched |= fault; /* the status frame reports every fault of its interval */
    b->status_word = status;

    /* command frames: a bank goes out when any of its channels fires; the other
     * channel repeats the value its EMAC already holds */
    for (k = 0u; k < banks; ++k) {
        abs_bcu_cmd_t cmd;
        uint16_t w0 = (uint16_t)(2u * k);
        if (!send_bank[k] || (n >= cap)) {
            continue;
        }
        cmd.motor_speed_radps[0] = b->ch[w0].etm.held;
        cmd.motor_speed_radps[1] = ((w0 + 1u) < p->n_wheels) ? b->ch[w0 + 1u].etm.held : 0.0f;
        cmd.echo = in->rdu_counter_a;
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

    b->status_countdown = (uint16_t)(b->status_countdown - 1u);
    if (b->status_countdown == 0u) {
        b->status_countdown = p->status_every_periods;
        n = emit_status(b, out, n, cap);
    }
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
    return !b->config_ok || ((b->fault_word & ABS_FAULT_CAUTION_MASK) != 0u) ||
           ((b->status_word & ABS_STATUS_DEGRADED) != 0u);
}
