/*
 * The BCU's algorithms (bcu_internal.h): the table that turns each one into
 * its name, slip law, pressure law, ETM mode and reference policy, the one
 * place where an algorithm is decided (the channels, bcu_channel.c, and the
 * parameters, bcu_params.c, read their row); the names looked up both ways;
 * and the reset of every law state of a channel.
 */
#include <stddef.h>
#include "bcu_internal.h"

/* The seven compositions of the paper's Section 4 (abs_algorithm_t order). */
const bcu_law_t bcu_laws[ABS_ALG_COUNT] = {
    /* name   slip law      pressure law        ETM               escalates */
    {"pid",   BCU_SLIP_PID, BCU_PRESSURE_SERVO, ABS_ETM_NONE,     false},
    {"qlf",   BCU_SLIP_QLF, BCU_PRESSURE_BS,    ABS_ETM_NONE,     false},
    {"blf",   BCU_SLIP_BLF, BCU_PRESSURE_PI,    ABS_ETM_NONE,     false},
    {"bsmc",  BCU_SLIP_BLF, BCU_PRESSURE_SMC,   ABS_ETM_NONE,     false},
    {"nsmc",  BCU_SLIP_BLF, BCU_PRESSURE_CSMC,  ABS_ETM_NONE,     true},
    {"nsmcf", BCU_SLIP_BLF, BCU_PRESSURE_CSMC,  ABS_ETM_FIXED,    true},
    {"nsmcr", BCU_SLIP_BLF, BCU_PRESSURE_CSMC,  ABS_ETM_RELATIVE, true}
};

void bcu_laws_reset(abs_bcu_channel_t *c)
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

const char *abs_algorithm_name(abs_algorithm_t a)
{
    return bcu_algorithm_valid(a) ? bcu_laws[a].name : "unknown";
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
