/*
 * A deliberately small plant, independent of plant_host/: one aircraft mass,
 * two braked main wheels with a Pacejka-style friction curve different from
 * the BCU's nominal one, and EMACs whose pressure integrates their motor's
 * speed (dP/dt = c_b L_0 / (2 pi) w_m, the motor following the command with
 * the 5 ms lag the BCU's parameters declare). Explicit Euler at 10 kHz inside
 * each 1 kHz BCU period. Frames go through the real encoders and decoders,
 * and the BCU runs as on every target: the BCU task (hal/app/bcu_task.c) on
 * this image's HAL, an in-memory bus (m4f_loop_hal.c).
 */
#include "m4f_selftest.h"

#include <math.h>
#include "abs/abs_math.h"
#include "app/bcu_task.h"
#include "m4f_loop_hal.h"

#define ST_DT_S        0.001f
#define ST_SUBSTEPS    10u
#define ST_V0_MPS      70.0f
#define ST_V_END_MPS   4.0f
#define ST_T_MAX_S     40.0f
#define ST_DEMAND_PA   8.0e6f
#define ST_LOAD_SHARE  0.45f    /* of the weight, per braked wheel */
#define ST_TYRE_B      6.0f     /* peak near lambda = 0.18, above lambda_d */
#define ST_TYRE_C      1.9f
#define ST_TYRE_D      0.85f
#define ST_MOTOR_LAG_S 0.005f   /* the EMAC motor's lag, as the BCU's parameters declare it */

typedef struct {
    float v_mps;
    float x_m;
    float w_radps[2];
    float p_pa[2];
    float u_radps[2];    /* the command each EMAC holds */
    float wm_radps[2];   /* its motor's speed, which follows the command with ST_MOTOR_LAG_S */
} st_plant_t;

static float st_mu(float lambda)
{
    return ST_TYRE_D * sinf(ST_TYRE_C * atanf(ST_TYRE_B * lambda));
}

static float st_slip(float v, float w, float r)
{
    float vv = (v > 1.0f) ? v : 1.0f;
    return (v - r * w) / vv;
}

static void st_plant_step(st_plant_t *s, const abs_bcu_model_t *m, float dt)
{
    const float n_load = ST_LOAD_SHARE * m->mass_kg * m->g_mps2;
    const float g2 = m->cb * m->l0 / (2.0f * ABS_PI_F);
    float fx_sum = 0.0f;
    uint16_t i;
    for (i = 0u; i < 2u; i++) {
        float lambda = st_slip(s->v_mps, s->w_radps[i], m->wheel_radius_m);
        float fx = st_mu(lambda) * n_load;
        float tb = m->kb * s->p_pa[i];
        float dw = (m->wheel_radius_m * fx - tb - m->wheel_damping * s->w_radps[i]) / m->wheel_inertia;
        s->w_radps[i] += dw * dt;
        if (s->w_radps[i] < 0.0f) {
            s->w_radps[i] = 0.0f;
        }
        s->wm_radps[i] += (s->u_radps[i] - s->wm_radps[i]) * (dt / ST_MOTOR_LAG_S);
        s->p_pa[i] += g2 * s->wm_radps[i] * dt;
        s->p_pa[i] = abs_clampf(s->p_pa[i], 0.0f, 12.0e6f);
        fx_sum += fx;
    }
    s->v_mps -= fx_sum / m->mass_kg * dt;
    if (s->v_mps < 0.0f) {
        s->v_mps = 0.0f;
    }
    s->x_m += s->v_mps * dt;
}

bool m4f_selftest_run(abs_bcu_t *bcu, m4f_selftest_result_t *r)
{
    abs_bcu_params_t p;
    st_plant_t s;
    abs_can_frame_t f;
    abs_can_frame_t out[4];
    abs_can_frame_t tx[4];
    abs_bcu_task_t task;
    uint16_t counter = 0u;
    uint16_t stamp = 0u;
    float slip_sum = 0.0f;
    uint32_t slip_n = 0u;
    uint32_t k;
    const abs_bcu_model_t *m;

    hal_fault_init();
    if (hal_can_init(1000000UL) != HAL_CAN_OK || !hal_time_start(1000u)) {
        return false;
    }
    abs_bcu_default_params(&p, ABS_ALG_NSMCR);
    if (!abs_bcu_init(bcu, &p)) {
        return false;
    }
    abs_bcu_task_init(&task, bcu, tx, 4u, M4F_LOOP_QUEUE);
    m = &bcu->p.model;
    s.v_mps = ST_V0_MPS;
    s.x_m = 0.0f;
    s.w_radps[0] = s.w_radps[1] = ST_V0_MPS / m->wheel_radius_m;
    s.p_pa[0] = s.p_pa[1] = 0.0f;
    s.u_radps[0] = s.u_radps[1] = 0.0f;
    s.wm_radps[0] = s.wm_radps[1] = 0.0f;
    r->cmd_frames = 0u;
    r->bad_frames = 0u;
    r->max_slip = 0.0f;
    r->stopped = false;
    r->fault_periods = 0u;

    for (k = 0u; (float)k * ST_DT_S < ST_T_MAX_S; k++) {
        abs_rdu_sensor_t rdu;
        abs_emac_fb_t fb;
        uint16_t i;
        uint16_t n;
        float lambda0;

        rdu.wheel_speed_radps[0] = s.w_radps[0];
        rdu.wheel_speed_radps[1] = s.w_radps[1];
        rdu.ground_speed_mps = s.v_mps;
        rdu.weight_on_wheels = true;
        rdu.wheel_invalid[0] = false;
        rdu.wheel_invalid[1] = false;
        rdu.ground_invalid = false;
        if (abs_encode_rdu_sensor(&rdu, 0u, counter, &f) == ABS_MSG_OK) {
            (void)m4f_loop_put(&f);
        }
        for (i = 0u; i < 2u; i++) {
            fb.pressure_pa = s.p_pa[i];
            fb.emac_fault = false;
            fb.emac_saturated = false;
            fb.cmd_stamp = stamp; /* of the last BCU_CMD_A applied */
            if (abs_encode_emac_fb(&fb, i, counter, &f) == ABS_MSG_OK) {
                (void)m4f_loop_put(&f);
            }
        }
        if ((k % 10u) == 0u) {
            abs_pilot_demand_t d;
            d.demand_pa = ST_DEMAND_PA;
            d.parking = false;
            d.echo_valid = true; /* the cockpit heard the BCU's commands: their last stamp */
            d.cmd_echo = stamp;
            if (abs_encode_pilot_demand(&d, (uint16_t)((k / 10u) & 0xFu), &f) == ABS_MSG_OK) {
                (void)m4f_loop_put(&f);
            }
        }
        counter = (uint16_t)((counter + 1u) & 0xFu);

        abs_bcu_task_period(&task, ST_DT_S);
        m4f_loop_tick();
        if (hal_fault_get(HAL_FAULT_BCU)) {
            r->fault_periods++;
        }
        n = m4f_loop_take(out, 4u);
        for (i = 0u; i < n; i++) {
            abs_bcu_cmd_t cmd;
            uint16_t c;
            if (out[i].id == ABS_ID_BCU_CMD_A) {
                if (abs_decode_bcu_cmd(&out[i], 0u, &cmd, &c) == ABS_MSG_OK) {
                    s.u_radps[0] = cmd.motor_speed_radps[0];
                    s.u_radps[1] = cmd.motor_speed_radps[1];
                    stamp = cmd.stamp;
                    r->cmd_frames++;
                } else {
                    r->bad_frames++;
                }
            }
        }
        for (i = 0u; i < ST_SUBSTEPS; i++) {
            st_plant_step(&s, m, ST_DT_S / (float)ST_SUBSTEPS);
        }
        lambda0 = st_slip(s.v_mps, s.w_radps[0], m->wheel_radius_m);
        if ((float)k * ST_DT_S > 1.0f && s.v_mps > 10.0f) {
            slip_sum += lambda0;
            slip_n++;
            if (lambda0 > r->max_slip) {
                r->max_slip = lambda0;
            }
        }
        if (s.v_mps < ST_V_END_MPS) {
            r->stopped = true;
            k++;
            break;
        }
    }
    r->periods = k;
    r->stop_time_s = (float)k * ST_DT_S;
    r->distance_m = s.x_m;
    r->v_end_mps = s.v_mps;
    r->mean_slip = (slip_n > 0u) ? slip_sum / (float)slip_n : 0.0f;
    r->fault_at_end = hal_fault_get(HAL_FAULT_BCU);
    r->rx_refused = task.rx_refused;
    r->tx_refused = task.tx_refused + m4f_loop.dropped;
    /* a healthy stop: frames all taken, the cockpit caution off at the end */
    return r->stopped && r->bad_frames == 0u && r->max_slip < 0.5f && !r->fault_at_end &&
           r->rx_refused == 0u && r->tx_refused == 0u &&
           r->mean_slip > 0.03f && r->mean_slip < 0.25f;
}
