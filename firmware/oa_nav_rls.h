/*
 * oa_nav_rls.h - the rls strategy: recursive LS with forgetting at every epoch (oa_rls.h), its
 * speed and bias taken by the navigator. Its state is the filter itself (oa_nav_t.rls); built
 * out with OA_WITH_RLS 0 (oa_nav_init then refuses the strategy).
 */
#ifndef OA_NAV_RLS_H
#define OA_NAV_RLS_H

#include "oa_err.h"
#include "oa_nav_strategy.h"

/* Set the filter up from the navigator's settings (rls_*, gps_sigma_mps, rate), whatever the
 * strategy, so a bad setting is refused in every one; built out: OA_ERR_INVAL for the rls
 * strategy, OA_OK otherwise. */
oa_err_t oa_nav_rls_init(oa_nav_t *nav);

/* The rls strategy's epoch: the filter's update, taken (oa_nav_take_filter). */
oa_err_t oa_nav_rls_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep);

#endif /* OA_NAV_RLS_H */
