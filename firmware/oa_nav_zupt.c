/*
 * oa_nav_zupt.c - zero-velocity updates (oa_nav_zupt.h).
 */
#include "oa_nav_zupt.h"

#include "oa_nav.h"

/* Stationary by the test of oa_nav_zupt.h (the last second of samples in the delay buffer: at
 * most 100, bounded). */
static bool stationary(oa_nav_t *nav)
{
    uint32_t *fl = &nav->fix_flags;
    const uint32_t n = nav->cfg.sample_rate_hz;
    if (nav->tick < n || !nav->have_gps) {
        return false; /* before any GPS the INS speed is only its initial 0: no evidence */
    }
    oa_q32_t slow_ref = (nav->tick - nav->last_gps_tick) <= 2u * n / nav->cfg.gps_rate_hz
                            ? nav->gps_speed_mps
                            : nav->speed_mps;
    if (oa_q32_abs(slow_ref) > nav->cfg.zupt_speed_mps) {
        return false;
    }
    oa_q32_t sum = 0;
    for (uint32_t t = nav->tick - n; t < nav->tick; t++) {
        sum = oa_q32_add(sum, oa_nav_hist_at(nav, t)->accel_mps2, fl);
    }
    oa_q32_t mean = oa_q32_div_int(sum, (int64_t)n, fl);
    oa_q32_t var = 0;
    for (uint32_t t = nav->tick - n; t < nav->tick; t++) {
        oa_q32_t d = oa_q32_sub(oa_nav_hist_at(nav, t)->accel_mps2, mean, fl);
        var = oa_q32_add(var, oa_q32_mul(d, d, fl), fl);
    }
    var = oa_q32_div_int(var, (int64_t)n, fl);
    return var <= oa_q32_mul(nav->cfg.zupt_accel_sigma_mps2, nav->cfg.zupt_accel_sigma_mps2, fl);
}

void oa_nav_zupt_sample(oa_nav_t *nav)
{
    if (nav->cfg.zupt == 0u || !stationary(nav)) {
        return;
    }
    nav->speed_mps = 0;
    oa_nav_hist_at(nav, nav->tick)->speed_mps = 0;
    oa_nav_set_speed_sigma(nav, nav->cfg.zupt_sigma_mps, 0, nav->cfg.zupt_sigma_mps);
    nav->counters.zupt_updates++;
}
