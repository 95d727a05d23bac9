/*
 * oa_nav_limit.c - limit, limit-nudge and limit-relearn (oa_nav_limit.h).
 */
#include "oa_nav_limit.h"

#include <stddef.h>

#include "oa_nav.h"

/* After the learning phase, |V_ins(t_obs) - GPS| > L: counted as a reset; *diff := V_ins - GPS. */
static bool breach(oa_nav_t *nav, const oa_nav_epoch_t *ep, oa_q32_t *diff)
{
    if (oa_nav_open_loop_learn(nav, ep)) {
        return false;
    }
    *diff = oa_q32_sub(ep->ins_speed_mps, ep->gps_speed_mps, &nav->fix_flags);
    if (oa_q32_abs(*diff) <= nav->cfg.limit_mps) {
        return false;
    }
    nav->counters.resets++;
    nav->status_epoch |= OA_STATUS_RESET;
    return true;
}

oa_err_t oa_nav_limit_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
    oa_q32_t diff;
    if (breach(nav, ep, &diff)) {
        oa_nav_reseed_from_gps(nav, ep->obs_tick, ep->gps_speed_mps);
    }
    return OA_OK;
}

oa_err_t oa_nav_limit_nudge_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
    oa_q32_t diff;
    if (breach(nav, ep, &diff)) {
        /* thesis (4.3.1): the INS ran fast, so the bias is larger than assumed */
        nav->bias_mps2 = oa_q32_add(nav->bias_mps2, oa_q32_mul(nav->cfg.nudge_gain, diff, &nav->fix_flags),
                                    &nav->fix_flags);
        oa_nav_reseed_from_gps(nav, ep->obs_tick, ep->gps_speed_mps);
    }
    return OA_OK;
}

oa_err_t oa_nav_limit_relearn_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
    oa_q32_t diff;
    if (breach(nav, ep, &diff) && !oa_nav_window_fit(nav, ep, NULL, NULL)) {
        oa_nav_reseed_from_gps(nav, ep->obs_tick, ep->gps_speed_mps); /* the solve refused: as limit */
    }
    return OA_OK;
}
