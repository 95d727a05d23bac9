/*
 * oa_nav_window.c - the window strategy and the LS fit it shares (oa_nav_window.h).
 */
#include "oa_nav_window.h"

#include <stddef.h>

#include "oa_nav.h"

/* Sigmas of a solve: a-posteriori sigma floored at the GPS sigma, times the variance gains. */
static void ls_sigmas(oa_nav_t *nav, const oa_ls_result_t *res)
{
    uint32_t *fl = &nav->fix_flags;
    oa_q32_t sigma = nav->cfg.gps_sigma_mps;
    if (res->residual_var > 0) {
        oa_q32_t post = oa_q32_sqrt(res->residual_var, fl);
        sigma = post > sigma ? post : sigma;
    }
    oa_q32_t speed0 = oa_q32_mul(sigma, oa_q32_sqrt(res->speed_var_gain, fl), fl);
    nav->bias_sigma_mps2 = oa_q32_mul(sigma, oa_q32_sqrt(res->bias_var_gain, fl), fl);
    int64_t age = (int64_t)nav->tick - (int64_t)res->ref_tick;
    oa_nav_set_speed_sigma(nav, speed0, age,
                           oa_q32_add(speed0, oa_q32_div_int(oa_q32_mul_int(nav->bias_sigma_mps2, age, fl),
                                                             nav->cfg.sample_rate_hz, fl), fl));
}

/* Take speed and bias from a solve (oa_nav_window_fit). Not inlined: under the solve only the
 * result sits on the stack, not this. */
__attribute__((noinline)) static void take_fit(oa_nav_t *nav, const oa_nav_epoch_t *ep, const oa_ls_result_t *res,
                                               const oa_nav_bias_t *mean_with)
{
    uint32_t *fl = &nav->fix_flags;
    oa_q32_t bias = res->bias_mps2;
    oa_q32_t rate = res->bias_rate_mps3;
    if (mean_with != NULL) { /* mean of the two, halving the sum so nothing can overflow */
        bias = oa_q32_div_int(oa_q32_add(mean_with->bias_mps2, bias, fl), 2, fl);
        rate = oa_q32_div_int(oa_q32_add(mean_with->bias_rate_mps3, rate, fl), 2, fl);
    }
    /* speed at obs_tick from the LS model */
    oa_q32_t speed = oa_ls_speed_at(res, nav->cfg.sample_rate_hz, ep->obs_tick, ep->accel_sum, fl);
    nav->bias_mps2 = bias;
    nav->bias_rate_mps3 = rate;
    nav->bias_ref_tick = res->ref_tick;
    nav->have_bias = true;
    oa_nav_reseed(nav, ep->obs_tick, speed);
    ls_sigmas(nav, res);
}

bool oa_nav_window_fit(oa_nav_t *nav, const oa_nav_epoch_t *ep, const oa_nav_bias_t *mean_with)
{
    oa_ls_result_t res;
    uint8_t epochs = (uint8_t)(nav->cfg.window_s * nav->cfg.gps_rate_hz + 1u);
    if (oa_ls_solve(&nav->ls, epochs, &res) != OA_OK) {
        nav->counters.ls_failures++;
        return false;
    }
    take_fit(nav, ep, &res, mean_with);
    return true;
}

oa_err_t oa_nav_window_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
    /* every window_s (the thesis' "LS every 3 s"), or every epoch with a sliding window */
    const uint16_t every = nav->cfg.window_slide != 0u ? 1u : (uint16_t)(nav->cfg.window_s * nav->cfg.gps_rate_hz);
    if (++nav->window.epochs_since_solve < every) {
        return OA_OK;
    }
    nav->window.epochs_since_solve = 0;
    (void)oa_nav_window_fit(nav, ep, NULL); /* a refused solve changes nothing */
    return OA_OK;
}
