/*
 * oa_nav_limit.h - the limit family (thesis 4.3.1, 4.4): open-loop's learning phase, then at
 * each epoch a breach |V_ins(t_obs) - GPS| > limit_mps is counted as a reset (OA_STATUS_RESET)
 * and corrected; no state of its own beyond open-loop's.
 */
#ifndef OA_NAV_LIMIT_H
#define OA_NAV_LIMIT_H

#include "oa_err.h"
#include "oa_nav_strategy.h"

/* The family's epoch, the member from the configuration (one body for the three, as the
 * thesis describes them: they differ only in the correction):
 *   limit          at a breach the speed is re-seeded from GPS;
 *   limit-nudge    at a breach bias += nudge_gain (V_ins - V_gps), then re-seeded from GPS;
 *   limit-relearn  at a breach a window fit re-seeds speed and bias (from GPS if it is refused). */
oa_err_t oa_nav_limit_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep);

#endif /* OA_NAV_LIMIT_H */
