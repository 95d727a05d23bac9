/*
 * oa_nav_limit.c - limit, limit-nudge and limit-relearn (oa_nav_limit.h).
 */
#include "oa_nav_limit.h"

#include <stddef.h>

#include "oa_nav.h"

/* |V_ins(t_obs) - GPS| > L: counted as a reset, and limit-nudge's bias nudged. Not inlined, so
 * its frame is not under the window fit (the deepest stack of an epoch). */
__attribute__((noinline)) static bool breach(oa_nav_t *nav, const oa_nav_epoch_t *ep, oa_strategy_t s)
{
    oa_q32_t diff = oa_q32_sub(ep->ins_speed_mps, ep->gps_speed_mps, &nav->fix_flags);
    if (oa_q32_abs(diff) <= nav->cfg.limit_mps) {
        return false;
    }
    nav->counters.resets++;
    nav->status_epoch |= OA_STATUS_RESET;
    if (s == OA_STRATEGY_LIMIT_NUDGE) {
        /* thesis (4.3.1): the INS ran fast, so the bias is larger than assumed */
        nav->bias_mps2 = oa_q32_add(nav->bias_mps2, oa_q32_mul(nav->cfg.nudge_gain, diff, &nav->fix_flags),
                                    &nav->fix_flags);
    }
    return true;
}

oa_err_t oa_nav_limit_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
    const oa_strategy_t s = nav->cfg.strategy;
    if (oa_nav_open_loop_learn(nav, ep) || !breach(nav, ep, s)) {
        return OA_OK;
    }
    if (s == OA_STRATEGY_LIMIT_RELEARN && oa_nav_window_fit(nav, ep, NULL)) {
        return OA_OK; /* a refused solve falls back to limit's re-seed */
    }
    oa_nav_reseed_from_gps(nav, ep->obs_tick, ep->gps_speed_mps);
    return OA_OK;
}
