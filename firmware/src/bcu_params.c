/*
 * The BCU's parameters (bcu_internal.h): the defaults of the reference
 * aircraft, validation, the derived constants and abs_bcu_init with its
 * fall-back to the built-in set.
 */
#include "bcu_internal.h"

/* ------------------------------------------------------------------------- */
/* Defaults: reference aircraft of SPEC section 2, gains of docs/control-law.md */

/* The reference aircraft of SPEC section 2 (the nominal model). */
static void model_defaults(abs_bcu_params_t *p)
{
    p->model.mass_kg = 12000.0f;
    p->model.g_mps2 = 9.81f;
    p->model.rho = 1.225f;
    p->model.cy = 0.25f;
    p->model.sy_m2 = 50.0f;
    p->model.cx = 0.05f;
    p->model.sx_m2 = 50.0f;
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
}

/* The slip loop of a channel: reference, onset, hand-over, limits, the
 * escalation of the reference (P7) of algorithm alg. */
static void channel_defaults(abs_bcu_params_t *p, abs_algorithm_t alg)
{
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
    p->escalate_reference = bcu_algorithm_valid(alg) && bcu_laws[alg].escalates;
    p->escalate_d1_s = 0.1f;
}

/* The automatic slip reference (slip_reference.h). */
static void slipref_defaults(abs_bcu_params_t *p)
{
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
}

/* The slip laws: BLF and QLF backstepping. */
static void slip_law_defaults(abs_bcu_params_t *p)
{
    p->blf.c1 = 0.05f;
    p->blf.r1 = 0.5f;
    p->blf.d1_min = -60.0f;
    p->blf.d1_max = 60.0f;
    p->blf.barrier_guard = 0.02f;

    p->qlf.c1 = 20.0f;
    p->qlf.r1 = 2000.0f;
    p->qlf.d1_min = -60.0f;
    p->qlf.d1_max = 60.0f;
}

/* The pressure laws: CSMC, backstepping, PI, the PID composition's servo, SMC
 * (g2 and u_max derived by init). */
static void pressure_law_defaults(abs_bcu_params_t *p)
{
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
}

/* The PID composition's slip PID. */
static void pid_defaults(abs_bcu_params_t *p)
{
    p->pid.kp = 1.0e7f;
    p->pid.ki = 3.0e8f;
    p->pid.kd = 0.0f;
    p->pid.d_tau = 0.005f;
    p->pid.out_min = 0.0f;
    p->pid.out_max = 10.0e6f;
}

/* The event trigger of the command frames (its mode set by init). */
static void etm_defaults(abs_bcu_params_t *p)
{
    p->etm.mode = ABS_ETM_NONE;
    p->etm.zeta = 20.0f;
    p->etm.theta = 0.5f;
    p->etm.gamma = 10.0f;
    p->etm.heartbeat_periods = 20u;
    p->etm.min_interval_periods = 1u;
}

/* Input supervision: time-outs, status period, counters, short gaps. */
static void supervision_defaults(abs_bcu_params_t *p)
{
    p->sensor_timeout_periods = 20u; /* P8: a gap of up to 20 ms is ridden through */
    p->fb_timeout_periods = 20u;
    p->demand_timeout_periods = 50u;
    p->status_every_periods = 10u;
    p->counter_max_delta = 1u;
    p->counter_max_jump = 4u; /* up to three frames lost: 3 ms of a 1 kHz stream */
    p->gap_hold_periods = 2u;
}

void abs_bcu_default_params(abs_bcu_params_t *p, abs_algorithm_t alg)
{
    p->algorithm = alg;
    p->n_wheels = 2u;

    model_defaults(p);
    channel_defaults(p, alg);
    slipref_defaults(p);
    slip_law_defaults(p);
    pressure_law_defaults(p);
    pid_defaults(p);
    etm_defaults(p);
    supervision_defaults(p);
    abs_prot_default_params(&p->prot);
}

static bool params_sane(const abs_bcu_params_t *p)
{
    const abs_bcu_model_t *m = &p->model;
    return bcu_algorithm_valid(p->algorithm) &&
           (p->n_wheels >= 1u) && (p->n_wheels <= ABS_MAX_WHEELS) &&
           (m->mass_kg > 0.0f) && (m->g_mps2 > 0.0f) && (m->rho >= 0.0f) && (m->cx >= 0.0f) && (m->sx_m2 >= 0.0f) &&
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
    q->etm.mode = bcu_law_of(q->algorithm)->etm;
    /* no speed band with anti-skid on and the locked-wheel, stuck-wheel and
     * frozen-ground checks off: they run down to the hand-over speed at least */
    q->prot.lock_min_speed_mps = abs_minf(q->prot.lock_min_speed_mps, q->handover_speed_mps);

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
        /* Refused: the built-in set takes over, the F28335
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
