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

#if OA_WITH_INIT_DETAIL
/* What oa_nav_rls_init / oa_nav_vehicle_init would refuse in cfg, named in why: the filter's
 * own settings (oa_rls, oa_vkf), or the strategy where the filter is built out. For
 * oa_nav_check_config. */
oa_err_t oa_nav_rls_check(const oa_nav_config_t *cfg, oa_init_error_t *why);
oa_err_t oa_nav_vehicle_check(const oa_nav_config_t *cfg, oa_init_error_t *why);
#endif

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

/* The vehicle filter's speed sigma coasting on its P, the grade unknown once GPS is out (the
 * sigma model, oa_nav.h), >= 0; -1 when the strategy is not vehicle or the filter has not
 * started. Inline: it is one branch of the sigma model, run at every sample. */
static inline oa_q32_t oa_nav_vehicle_coast_sigma(oa_nav_t *nav)
{
#if OA_WITH_VKF
    if (nav->cfg.strategy != OA_STRATEGY_VEHICLE || !nav->vkf.started) {
        return -1;
    }
    uint32_t *fl = &nav->fix_flags;
    const uint32_t gps_ticks = 2u * nav->cfg.sample_rate_hz / nav->cfg.gps_rate_hz;
    const uint32_t since_gps = nav->tick - nav->last_gps_tick;
    const uint32_t unknown = since_gps > gps_ticks ? since_gps : 0u; /* from the last GPS speed on */
    return oa_vkf_coast_sigma(&nav->vkf, nav->coast_ticks, oa_q32_sub(nav->speed_mps, nav->vkf.speed_mps, fl),
                              nav->cfg.coast_grade_sigma_mps2, unknown, fl);
#else
    (void)nav;
    return -1;
#endif
}

#endif /* OA_NAV_FILTER_H */
