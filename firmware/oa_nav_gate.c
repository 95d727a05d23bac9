/*
 * oa_nav_gate.c - the innovation gate (oa_nav_gate.h).
 */
#include "oa_nav_gate.h"

#include "oa_nav.h"

/* The innovation test: |GPS - INS| within max(k sqrt(sigma_v^2 + sigma_gps^2), floor). */
static bool passes(oa_nav_t *nav, oa_q32_t gps_speed_mps, oa_q32_t ins_speed_mps)
{
    uint32_t *fl = &nav->fix_flags;
    oa_q32_t innovation = oa_q32_abs(oa_q32_sub(gps_speed_mps, ins_speed_mps, fl));
    oa_q32_t var = oa_q32_add(oa_q32_mul(nav->speed_sigma_mps, nav->speed_sigma_mps, fl),
                              oa_q32_mul(nav->cfg.gps_sigma_mps, nav->cfg.gps_sigma_mps, fl), fl);
    oa_q32_t width = oa_q32_mul_int(oa_q32_sqrt(var, fl), nav->cfg.gate_sigmas, fl);
    if (width < nav->cfg.gate_floor_mps) {
        width = nav->cfg.gate_floor_mps;
    }
    return innovation <= width;
}

bool oa_nav_gate_admit(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
    oa_nav_gate_t *gate = &nav->gate;
    if (nav->cfg.gate_sigmas != 0u && nav->have_gps && !passes(nav, ep->gps_speed_mps, ep->ins_speed_mps)) {
        /* a lasting disagreement is the INS that is wrong: after gate_max_rejects in a row
         * whose GPS speeds agree with each other (within the floor, one epoch apart) the next
         * agreeing one is taken; an isolated spike never agrees with its neighbours, so it
         * cannot be the one taken, and a diverging INS cannot lock GPS out */
        bool agrees = gate->run > 0u &&
                      oa_q32_abs(oa_q32_sub(ep->gps_speed_mps, gate->gps_mps, &nav->fix_flags)) <=
                          nav->cfg.gate_floor_mps;
        if (!agrees) {
            gate->run = 0;
        }
        if (gate->run < nav->cfg.gate_max_rejects) {
            gate->run++;
            gate->gps_mps = ep->gps_speed_mps;
            nav->counters.rejected_gate++;
            return false;
        }
        nav->counters.gate_overrides++;
    }
    gate->run = 0;
    return true;
}
