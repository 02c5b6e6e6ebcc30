/*
 * Event-triggered transmission of the motor-speed command, eq. (24)-(26):
 * each period the control law computes u(t); a frame is sent only when
 *     |u(t) - u(t_j)| >= zeta,
 *   fixed threshold     zeta = C                   (NSMCF)
 *   relative threshold  zeta = theta |u(t)| + gamma (NSMCR)
 * The EMAC holds u(t_j) between events (the buffer of Fig. 5).
 * Added for a real bus (SPEC section 3):
 *   - the first sample after reset is always sent;
 *   - heartbeat: at most heartbeat_periods periods of silence (so the EMAC can tell
 *     a quiet BCU from a dead one); heartbeats count as transmissions;
 *   - minimum inter-event time: no event earlier than min_interval_periods after
 *     the last one (a hard Zeno guard; Theorem 2 gives zeta/kappa in theory).
 *     The heartbeat wins over the minimum interval.
 */
#ifndef ABS_ETM_H
#define ABS_ETM_H

#include <stdint.h>
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    ABS_ETM_NONE = 0,      /* time-triggered: send every period */
    ABS_ETM_FIXED = 1,
    ABS_ETM_RELATIVE = 2
} abs_etm_mode_t;

typedef struct {
    abs_etm_mode_t mode;
    float zeta;                  /* C of the fixed threshold (rad/s) */
    float theta;                 /* relative part (dimensionless) */
    float gamma;                 /* absolute part (rad/s) */
    uint16_t heartbeat_periods;  /* >= 1 */
    uint16_t min_interval_periods; /* >= 1; 1 = may send every period */
} abs_etm_params_t;

typedef struct {
    abs_etm_params_t p;
    float held;                  /* u(t_j): last transmitted value */
    uint16_t since;              /* periods since the last transmission */
    bool primed;                 /* something has been sent since reset */
    uint32_t sent;               /* transmissions since reset */
    uint32_t periods;            /* steps since reset */
} abs_etm_t;

typedef enum {
    ABS_ETM_HOLD = 0,
    ABS_ETM_SEND_FIRST,
    ABS_ETM_SEND_EVENT,
    ABS_ETM_SEND_HEARTBEAT,
    ABS_ETM_SEND_ALWAYS
} abs_etm_decision_t;

bool abs_etm_init(abs_etm_t *e, const abs_etm_params_t *p);
void abs_etm_reset(abs_etm_t *e);
/* One period. Returns the decision; e->held is the value the EMAC now holds. */
abs_etm_decision_t abs_etm_step(abs_etm_t *e, float u);
/* Force the next step to transmit (e.g. a mode change the EMAC must see now). */
void abs_etm_force(abs_etm_t *e);

#ifdef __cplusplus
}
#endif

#endif /* ABS_ETM_H */
