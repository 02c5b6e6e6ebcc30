#include "abs/etm.h"
#include "abs/abs_math.h"
#include <math.h>

void abs_etm_reset(abs_etm_t *e)
{
    e->held = 0.0f;
    e->since = 0u;
    e->primed = false;
    e->sent = 0u;
    e->periods = 0u;
}

void abs_etm_force(abs_etm_t *e)
{
    e->primed = false;
}

abs_etm_decision_t abs_etm_step(abs_etm_t *e, float u)
{
    abs_etm_decision_t d = ABS_ETM_HOLD;
    float threshold;

    e->periods++;
    if (e->since < 0xFFFFu) {
        e->since++;
    }
    if (!e->primed) {
        d = ABS_ETM_SEND_FIRST;
    } else if (e->p.mode == ABS_ETM_NONE) {
        d = ABS_ETM_SEND_ALWAYS;
    } else if (e->since >= e->p.heartbeat_periods) {
        d = ABS_ETM_SEND_HEARTBEAT;
    } else if (e->since >= e->p.min_interval_periods) {
        /* eq. (25)-(26) */
        threshold = (e->p.mode == ABS_ETM_FIXED) ? e->p.zeta : (e->p.theta * fabsf(u) + e->p.gamma);
        if (fabsf(u - e->held) >= threshold) {
            d = ABS_ETM_SEND_EVENT;
        }
    } else {
        d = ABS_ETM_HOLD;
    }
    if (d != ABS_ETM_HOLD) {
        e->held = u;
        e->since = 0u;
        e->primed = true;
        e->sent++;
    }
    return d;
}
