/*
 * Frame intake and input supervision of the BCU (bcu_internal.h): every
 * received frame decoded, its alive counter supervised (E2E) and counted; each
 * period the inputs aged, their time-outs and short gaps found, and the round
 * trip of each bank's commands timed from the stamps the EMACs echo.
 */
#include "bcu_internal.h"

void bcu_rx_reset(abs_bcu_t *b)
{
    uint16_t k;
    abs_bcu_inputs_t *in = &b->in;

    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        in->wheel_speed_radps[k] = 0.0f;
        in->pressure_pa[k] = 0.0f;
        in->emac_fault[k] = false;
        in->emac_saturated[k] = false;
        in->wheel_invalid[k] = false;
        in->age_fb[k] = 0xFFFFu;
        in->seen_fb[k] = false;
        abs_e2e_rx_init(&in->e2e_fb[k], b->p.counter_max_delta);
    }
    for (k = 0u; k < 2u; ++k) {
        in->age_rdu[k] = 0xFFFFu;
        in->seen_rdu[k] = false;
        in->ground_invalid[k] = false;
        abs_e2e_rx_init(&in->e2e_rdu[k], b->p.counter_max_delta);
    }
    in->ground_speed_mps = 0.0f;
    in->weight_on_wheels = false;
    in->demand_pa = 0.0f;
    in->age_demand = 0xFFFFu;
    in->demand_age_stamp = 0xFFFFu;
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
    for (k = 0u; k < 2u; ++k) {
        b->rtt[k].wait_since = 0u;
        b->rtt[k].waiting = false;
        b->rtt[k].late = false;
        b->rtt[k].fb_live = 0u;
        b->rtt[k].echo_prev = 0xFFFFu; /* no stamp echoed yet (stamps are 0..255) */
    }
    b->bus_errors_external = 0u;
    b->cnt.overruns = 0u;
    b->overrun_unsent = false;
}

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
static inline bool counter_accepts(abs_bcu_t *b, abs_e2e_rx_t *rx, uint16_t counter, abs_msg_status_t *st)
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

/* An RDU sensor frame (id A or B) decoded and, when accepted, into the
 * inputs of its bank. Returns its status. */
static abs_msg_status_t rx_rdu_sensor(abs_bcu_t *b, const abs_can_frame_t *f, uint32_t id)
{
    abs_msg_status_t st;
    uint16_t counter = 0u;
    abs_bcu_inputs_t *in = &b->in;
    abs_rdu_sensor_t m;
    uint16_t bank = (uint16_t)((id == ABS_ID_RDU_SENSOR_A) ? 0u : 1u);

    st = abs_decode_rdu_sensor(f, bank, &m, &counter);
    if ((st == ABS_MSG_OK) && counter_accepts(b, &in->e2e_rdu[bank], counter, &st)) {
        /* a signal the RDU flags invalid keeps its flag with its frame
         * (protections.c: not plausible while it stands); an invalid
         * ground speed does not overwrite the other bank's */
        in->wheel_speed_radps[2u * bank] = m.wheel_speed_radps[0];
        in->wheel_speed_radps[(2u * bank) + 1u] = m.wheel_speed_radps[1];
        in->wheel_invalid[2u * bank] = m.wheel_invalid[0];
        in->wheel_invalid[(2u * bank) + 1u] = m.wheel_invalid[1];
        in->ground_invalid[bank] = m.ground_invalid;
        if (!m.ground_invalid) {
            in->ground_speed_mps = m.ground_speed_mps;
        }
        in->weight_on_wheels = m.weight_on_wheels;
        in->age_rdu[bank] = 0u;
        in->seen_rdu[bank] = true;
        if (bank == 0u) {
            in->rdu_counter_a = counter;
        }
    }
    return st;
}

/* An EMAC feedback frame (id in the EMAC_FB range) decoded and, when
 * accepted, into its wheel's inputs, its echoed stamp timing its bank's round
 * trip. Returns its status. */
static abs_msg_status_t rx_emac_fb(abs_bcu_t *b, const abs_can_frame_t *f, uint32_t id)
{
    abs_msg_status_t st;
    uint16_t counter = 0u;
    abs_bcu_inputs_t *in = &b->in;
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
        /* ... and only a stamp it did not echo before: an EMAC that
         * applies nothing new keeps echoing an old one, which every 256
         * periods looks recent mod 256 */
        if (r->waiting && (m.cmd_stamp != r->echo_prev)) {
            uint16_t rtt = STAMP_AGE(b, m.cmd_stamp);
            if (rtt <= STAMP_AGE(b, r->wait_since)) {
                /* judged over a stream without a gap since the command: an
                 * echo that waited out a gap of the frames is the gap
                 * check's (ABS_FAULT_INPUT_GAP), not the EMAC's */
                r->late = (rtt > ABS_LATENCY_MAX_PERIODS) && (r->fb_live >= rtt);
                r->waiting = false;
            }
        }
        r->echo_prev = m.cmd_stamp;
        in->age_fb[i] = 0u;
        in->seen_fb[i] = true;
    }
    return st;
}

/* A pilot demand frame decoded and, when accepted, into the demand and its
 * age. Returns its status. */
static abs_msg_status_t rx_pilot_demand(abs_bcu_t *b, const abs_can_frame_t *f)
{
    abs_msg_status_t st;
    uint16_t counter = 0u;
    abs_bcu_inputs_t *in = &b->in;
    abs_pilot_demand_t m;

    st = abs_decode_pilot_demand(f, &m, &counter);
    if ((st == ABS_MSG_OK) && counter_accepts(b, &in->e2e_demand, counter, &st)) {
        in->demand_pa = m.parking ? 0.0f : m.demand_pa;
        in->age_demand = 0u;
        in->seen_demand = true;
        /* its age: the cockpit echoes the stamp of the last BCU_CMD it
         * heard, at most a heartbeat old when the frame left */
        in->demand_age_stamp = m.echo_valid ? STAMP_AGE(b, m.cmd_echo) : 0xFFFFu;
    }
    return st;
}

abs_msg_status_t abs_bcu_rx_frame(abs_bcu_t *b, const abs_can_frame_t *f)
{
    abs_msg_status_t st = ABS_MSG_ERR_ID;
    uint32_t id = f->id;

    if ((id == ABS_ID_RDU_SENSOR_A) || (id == ABS_ID_RDU_SENSOR_B)) {
        st = rx_rdu_sensor(b, f, id);
    } else if ((id >= ABS_ID_EMAC_FB_BASE) && (id < (ABS_ID_EMAC_FB_BASE + ABS_MAX_WHEELS))) {
        st = rx_emac_fb(b, f, id);
    } else if (id == ABS_ID_PILOT_DEMAND) {
        st = rx_pilot_demand(b, f);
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

void abs_bcu_report_overruns(abs_bcu_t *b, uint16_t count)
{
    uint32_t sum = b->cnt.overruns + (uint32_t)count;
    b->cnt.overruns = (sum < b->cnt.overruns) ? 0xFFFFFFFFu : sum;
    if (count > 0u) {
        b->overrun_unsent = true;
    }
}

/* The banks' round trips, once per period: ABS_FAULT_LATENCY or 0. */
static uint16_t rtt_supervise(abs_bcu_t *b, uint16_t banks)
{
    uint16_t k;
    uint16_t fault = 0u;

    for (k = 0u; k < banks; ++k) {
        abs_bcu_rtt_t *r = &b->rtt[k];
        /* a lost frame or two is no gap (gap_hold_periods, as INPUT_GAP) */
        r->fb_live = (b->in.age_fb[2u * k] <= b->p.gap_hold_periods) ? bcu_age_inc(r->fb_live) : 0u;
        if (r->waiting) {
            /* pressure frames come in for longer than the bound, none answers:
             * late too. With no frames at all it is the feedback time-out's;
             * the frames of a gap that also lost the commands come back
             * echoing the command before it, and the re-sent one (after
             * ABS_RESEND_PERIODS of frames) answers within the bound */
            uint16_t age = STAMP_AGE(b, r->wait_since);
            r->late = r->late || ((age > ABS_LATENCY_MAX_PERIODS) && (r->fb_live > ABS_LATENCY_MAX_PERIODS));
            r->waiting = age < ABS_STAMP_SPAN_PERIODS;
        }
        if (r->late) {
            fault |= ABS_FAULT_LATENCY;
        }
    }
    return fault;
}

uint16_t bcu_rx_supervise(abs_bcu_t *b, bcu_step_ctx_t *ctx)
{
    uint16_t late_limit;
    bool late_judged;
    const abs_bcu_params_t *p = &b->p;
    abs_bcu_inputs_t *in = &b->in;
    uint16_t k;
    uint16_t banks = (uint16_t)((p->n_wheels + 1u) / 2u);
    uint16_t fault = 0u;

    /* input supervision */
    for (k = 0u; k < 2u; ++k) {
        in->age_rdu[k] = bcu_age_inc(in->age_rdu[k]);
        ctx->rdu_ok[k] = in->seen_rdu[k] && (in->age_rdu[k] <= p->sensor_timeout_periods);
        if ((k < banks) && !ctx->rdu_ok[k]) {
            fault |= ABS_FAULT_RDU_TIMEOUT;
        } else if ((k < banks) && (in->age_rdu[k] > p->gap_hold_periods)) { /* rdu_ok here: seen */
            fault |= ABS_FAULT_INPUT_GAP;
        } else {
            /* fresh, or a bank this unit does not have */
        }
    }
    for (k = 0u; k < ABS_MAX_WHEELS; ++k) {
        in->age_fb[k] = bcu_age_inc(in->age_fb[k]);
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
    fault |= rtt_supervise(b, banks);
    in->age_demand = bcu_age_inc(in->age_demand);
    ctx->demand_stale = !in->seen_demand || (in->age_demand > p->demand_timeout_periods);
    /* late: frames still come, but what they say is older than a heartbeat
     * and a margin (beyond the 8-bit stamp's reach, the check is off) */
    late_judged = p->etm.heartbeat_periods < (ABS_STAMP_SPAN_PERIODS - ABS_DEMAND_LATE_MARGIN_PERIODS);
    late_limit = late_judged ? (uint16_t)(p->etm.heartbeat_periods + ABS_DEMAND_LATE_MARGIN_PERIODS) : 0u;
    ctx->demand_late = late_judged && !ctx->demand_stale && (in->demand_age_stamp != 0xFFFFu) &&
                     (in->demand_age_stamp > late_limit);
    if (ctx->demand_stale || ctx->demand_late) {
        fault |= ABS_FAULT_DEMAND_TIMEOUT; /* stale: last valid demand is held (0 if none yet); late: used */
    }
    return fault;
}
