/*
 * oa_nav_filter.h - the step the two recursive-filter strategies share (oa_nav_rls.c,
 * oa_nav_vehicle.c), inline so the board image, which builds only one of them, pays no call
 * for it. For the navigator's own files.
 */
#ifndef OA_NAV_FILTER_H
#define OA_NAV_FILTER_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_nav.h"

/* A recursive filter's epoch: its speed at obs_tick re-seeds the history forward with its bias
 * (a scale error is set by the caller first), and its sigmas become the navigator's; the bias
 * counts as learned after 2 updates; cov_reinit raises COV_REINIT until oa_nav_clear_flags. */
static inline void oa_nav_take_filter(oa_nav_t *nav, uint32_t obs_tick, oa_q32_t speed_mps, oa_q32_t bias_mps2,
                                      uint32_t updates, oa_q32_t bias_sigma_mps2, oa_q32_t speed_sigma_mps,
                                      bool cov_reinit)
{
    nav->bias_mps2 = bias_mps2;
    nav->bias_rate_mps3 = 0;
    nav->bias_ref_tick = obs_tick;
    nav->have_bias = updates >= 2u;
    oa_nav_reseed(nav, obs_tick, speed_mps);
    nav->bias_sigma_mps2 = bias_sigma_mps2;
    oa_nav_set_speed_sigma(nav, speed_sigma_mps, (int64_t)nav->tick - (int64_t)obs_tick, speed_sigma_mps);
    if (cov_reinit) {
        nav->sticky |= OA_STATUS_COV_REINIT;
    }
}

#endif /* OA_NAV_FILTER_H */
