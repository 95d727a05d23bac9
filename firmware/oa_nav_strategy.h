/*
 * oa_nav_strategy.h - the interface between the navigator (oa_nav.c) and its parts: one
 * *_gps_update per strategy (oa_nav_window.c, oa_nav_open_loop.c, oa_nav_limit.c,
 * oa_nav_rls.c, oa_nav_vehicle.c), the innovation gate (oa_nav_gate.c), zero-velocity
 * updates (oa_nav_zupt.c) and the grade term (oa_nav_grade.c), and the services of oa_nav.c
 * they call. Callers of the navigator use oa_nav.h; this is for the navigator's own files.
 *
 * oa_nav_gps checks a GPS speed (order, age, gate), adds it to the LS ring and counts it, then
 * hands it to the configured strategy's *_gps_update as one oa_nav_epoch_t; a strategy owns
 * its state (a sub-struct of oa_nav_t named after it) and corrects the navigator only
 * through the services below.
 */
#ifndef OA_NAV_STRATEGY_H
#define OA_NAV_STRATEGY_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_fix.h"

typedef struct oa_nav oa_nav_t;
typedef struct oa_nav_hist oa_nav_hist_t;

/* One GPS speed the navigator took, as a strategy sees it. */
typedef struct {
    oa_q32_t gps_speed_mps;  /* the GPS speed */
    oa_q32_t accel_sum;      /* A(obs_tick): the sum of the samples before obs_tick */
    oa_q32_t ins_speed_mps;  /* the INS speed at obs_tick, before this epoch */
    uint32_t obs_tick;       /* the tick the speed is valid at (<= now, in the delay buffer) */
} oa_nav_epoch_t;

/* oa_nav_hist_at(nav, tick), the history entry of a tick still in the delay buffer, is inline
 * in oa_nav.h. */

/* Speed at obs_tick := speed_mps; the buffer re-integrated forward to now with the current bias
 * (speed and distance since obs_tick carry the correction; distance before it stays). */
void oa_nav_reseed(oa_nav_t *nav, uint32_t obs_tick, oa_q32_t speed_mps);

/* Re-seed from the GPS speed itself, with the GPS sigma (first epoch, limit breaches). */
void oa_nav_reseed_from_gps(oa_nav_t *nav, uint32_t obs_tick, oa_q32_t gps_speed_mps);

/* A correction of 1 sigma sigma0, valid age_ticks ago: the speed sigma from it. linear is the
 * thesis' path (sigma0 + bias_sigma age), used when the sigma model is off. */
void oa_nav_set_speed_sigma(oa_nav_t *nav, oa_q32_t sigma0, int64_t age_ticks, oa_q32_t linear);

/* oa_nav_take_filter, the recursive filters' shared step, is inline in oa_nav_filter.h. */

#endif /* OA_NAV_STRATEGY_H */
