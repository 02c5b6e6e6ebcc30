/*
 * The control laws' boot-time initialisation: each law's parameters copied
 * and checked, its state reset (abs_bcu_init calls them, bcu_params.c). Kept
 * apart from the laws' period code so that the C28x build leaves it in flash
 * (--ramfunc=off, hal/c28x/CMakeLists.txt; docs/dsp.md, "Code and data
 * size"): it runs before the timer starts and at a BCU restart.
 */
#include "abs/comparison_laws.h"
#include "abs/etm.h"
#include "abs/pressure_csmc.h"
#include "abs/slip_blf.h"

bool abs_pid_init(abs_pid_t *s, const abs_pid_params_t *p)
{
    s->p = *p;
    abs_pid_reset(s);
    return (p->kp >= 0.0f) && (p->ki >= 0.0f) && (p->kd >= 0.0f) && (p->d_tau >= 0.0f) &&
           (p->out_max > p->out_min);
}

bool abs_slip_qlf_init(abs_slip_qlf_t *s, const abs_slip_qlf_params_t *p)
{
    s->p = *p;
    abs_slip_qlf_reset(s);
    return (p->c1 > 0.0f) && (p->r1 >= 0.0f) && (p->d1_min <= 0.0f) && (p->d1_max >= 0.0f);
}

bool abs_pressure_bs_init(abs_pressure_bs_t *s, const abs_pressure_bs_params_t *p)
{
    s->p = *p;
    abs_pressure_bs_reset(s);
    return (p->c2 > 0.0f) && (p->r2 >= 0.0f) && (p->d2_min <= 0.0f) && (p->d2_max >= 0.0f) &&
           (p->g2 > 0.0f) && (p->u_max > 0.0f) && (p->dx2d_tau >= 0.0f);
}

bool abs_pressure_pi_init(abs_pressure_pi_t *s, const abs_pressure_pi_params_t *p)
{
    s->p = *p;
    abs_pressure_pi_reset(s);
    return (p->kp > 0.0f) && (p->ki >= 0.0f) && (p->g2 > 0.0f) && (p->u_max > 0.0f);
}

bool abs_pressure_smc_init(abs_pressure_smc_t *s, const abs_pressure_smc_params_t *p)
{
    s->p = *p;
    abs_pressure_smc_reset(s);
    return (p->c > 0.0f) && (p->k >= 0.0f) && (p->g2 > 0.0f) && (p->u_max > 0.0f) && (p->dx2d_tau >= 0.0f);
}

bool abs_etm_init(abs_etm_t *e, const abs_etm_params_t *p)
{
    e->p = *p;
    abs_etm_reset(e);
    return (p->heartbeat_periods >= 1u) && (p->min_interval_periods >= 1u) &&
           (p->zeta >= 0.0f) && (p->theta >= 0.0f) && (p->gamma >= 0.0f) &&
           ((p->mode == ABS_ETM_NONE) || (p->mode == ABS_ETM_FIXED) || (p->mode == ABS_ETM_RELATIVE));
}

bool abs_csmc_init(abs_csmc_t *s, const abs_csmc_params_t *p)
{
    s->p = *p;
    abs_csmc_reset(s);
    return (p->c >= 0.0f) && (p->eps1 > 0.0f) && (p->eps2 >= 0.0f) && (p->phi > 0.0f) &&
           (p->r2 >= 0.0f) && (p->d2_min <= 0.0f) && (p->d2_max >= 0.0f) && (p->g2 > 0.0f) &&
           (p->u_max > 0.0f) && (p->dx2d_tau >= 0.0f);
}

bool abs_slip_blf_init(abs_slip_blf_t *s, const abs_slip_blf_params_t *p)
{
    s->p = *p;
    abs_slip_blf_reset(s);
    return (p->c1 > 0.0f) && (p->r1 >= 0.0f) && (p->d1_min <= 0.0f) && (p->d1_max >= 0.0f) &&
           (p->barrier_guard >= ABS_BLF_GUARD_MIN) && (p->barrier_guard < 1.0f);
}
