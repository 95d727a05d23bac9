/*
 * oa_nav_open_loop.c - the open-loop strategy and the learning phase (oa_nav_open_loop.h).
 */
#include "oa_nav_open_loop.h"

#include <stddef.h>

#include "oa_nav.h"

bool oa_nav_open_loop_learn(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
    oa_nav_open_loop_t *ol = &nav->open_loop;
    if (ol->biases_learned >= 2u) {
        return false;
    }
    if (++ol->epochs_since_solve < (uint16_t)(nav->cfg.window_s * nav->cfg.gps_rate_hz)) {
        return true;
    }
    ol->epochs_since_solve = 0;
    /* the first window's bias is taken as it is, and kept; the second's is averaged with it */
    const bool second = ol->biases_learned == 1u;
    if (!oa_nav_window_fit(nav, ep, second ? &ol->first : NULL)) {
        return true;
    }
    if (!second) {
        ol->first.bias_mps2 = nav->bias_mps2;
        ol->first.bias_rate_mps3 = nav->bias_rate_mps3;
    }
    ol->biases_learned++;
    return true;
}

oa_err_t oa_nav_open_loop_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
    (void)oa_nav_open_loop_learn(nav, ep); /* then dead reckoning only */
    return OA_OK;
}
