/*
 * oa_nav_gate.h - the innovation gate (gate_sigmas > 0; oa_nav_gps in oa_nav.h): a GPS speed
 * whose innovation |GPS - INS(obs_tick)| is above max(gate_sigmas sqrt(speed_sigma^2 +
 * gps_sigma^2), gate_floor_mps) is refused, unless gate_max_rejects gated just before it agree
 * with it within the floor (then it is taken: a lasting disagreement is the INS that is wrong).
 */
#ifndef OA_NAV_GATE_H
#define OA_NAV_GATE_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_fix.h"
#include "oa_nav_strategy.h"

/* The gate's state. */
typedef struct {
    oa_q32_t gps_mps;  /* the last gated GPS speed */
    uint8_t run;       /* gated in a row so far, agreeing with each other */
} oa_nav_gate_t;

/* true: take ep (the gate is off, no GPS yet, it passes, or it is the override after a run;
 * counted in gate_overrides); false: refused, counted in rejected_gate. */
bool oa_nav_gate_admit(oa_nav_t *nav, const oa_nav_epoch_t *ep);

#endif /* OA_NAV_GATE_H */
