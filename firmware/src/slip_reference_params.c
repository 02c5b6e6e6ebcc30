/*
 * The automatic slip reference's initialisation: its parameters checked
 * (slip_reference.h). Boot-time code, apart from slip_reference.c: the C28x
 * build keeps it in flash with the other initialisation (bcu_params.c), out
 * of the RAM the period runs from (docs/dsp.md, "Code and data size").
 */
#include "abs/slip_reference.h"

bool abs_slipref_init(abs_slipref_t *s, const abs_slipref_params_t *p)
{
    s->p = *p;
    abs_slipref_reset(s);
    return (p->lambda_min > 0.0f) && (p->lambda_max > p->lambda_min) && (p->lambda_max < 0.5f) &&
           (p->lambda_init >= p->lambda_min) && (p->lambda_init <= p->lambda_max) &&
           (p->k_b > 0.0f) && (p->k_b < 0.2f) && (p->search_gain >= 0.0f) && (p->search_rate_max > 0.0f) &&
           (p->filter_wn > 0.0f) && (p->dither_amp >= 0.0f) && (p->dither_amp < (0.5f * p->k_b)) &&
           (p->dither_hz >= 0.0f) && (p->meas_tau_s >= 0.0f) && (p->highpass_tau_s > 0.0f) &&
           (p->demod_tau_s > 0.0f) && (p->min_excitation > 0.0f) && (p->mu_tau_s >= 0.0f) && (p->settle_s >= 0.0f) &&
           (p->wheel_inertia > 0.0f) && (p->wheel_radius_m > 0.0f) && (p->kb > 0.0f);
}
