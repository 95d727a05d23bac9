/*
 * oa_nav_grade.c - the navigator's grade term (oa_nav_grade.h).
 */
#include "oa_nav_grade.h"

#include "oa_nav.h"

void oa_nav_grade(oa_nav_t *nav, oa_q32_t grade_accel_mps2, uint32_t obs_tick)
{
    oa_q32_t delta = oa_q32_sub(grade_accel_mps2, nav->grade.accel_mps2, &nav->fix_flags);
    nav->grade.accel_mps2 = grade_accel_mps2;
    if (delta == 0 || obs_tick >= nav->tick || nav->tick - obs_tick >= OA_DELAY_BUFFER_SAMPLES) {
        return;
    }
    /* every buffered sample since obs_tick carries the previous term (each call re-corrects
     * from its own obs_tick on, and obs ticks rise): move them all by the difference */
    for (uint32_t t = obs_tick; t < nav->tick; t++) {
        oa_nav_hist_t *h = oa_nav_hist_at(nav, t);
        h->accel_mps2 = oa_q32_sub(h->accel_mps2, delta, &nav->fix_flags);
        nav->accel_sum = oa_q32_sub(nav->accel_sum, delta, &nav->fix_flags);
    }
    oa_nav_reseed(nav, obs_tick, oa_nav_hist_at(nav, obs_tick)->speed_mps);
}
