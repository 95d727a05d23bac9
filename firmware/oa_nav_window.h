/*
 * oa_nav_window.h - the window strategy (thesis 4.4): an LS solve over the last window
 * (window_s * gps_rate_hz + 1 epochs) every window_s seconds, or every epoch with window_slide,
 * gives the speed at the epoch and the bias. Its fit also serves open-loop's learning phase
 * (oa_nav_open_loop.h) and limit-relearn (oa_nav_limit.h).
 */
#ifndef OA_NAV_WINDOW_H
#define OA_NAV_WINDOW_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_err.h"
#include "oa_fix.h"
#include "oa_nav_strategy.h"

/* A bias and its rate, as an LS window found them. */
typedef struct {
    oa_q32_t bias_mps2;
    oa_q32_t bias_rate_mps3;
} oa_nav_bias_t;

/* The window strategy's state. */
typedef struct {
    uint16_t epochs_since_solve; /* GPS epochs since the last solve */
} oa_nav_window_t;

/* Solve the last window and take the speed at ep->obs_tick and the bias from it: the solve's
 * bias and rate, or, with mean_with, their means with it. false when the LS refused the solve
 * (counted in ls_failures; nothing else changes). */
bool oa_nav_window_fit(oa_nav_t *nav, const oa_nav_epoch_t *ep, const oa_nav_bias_t *mean_with);

/* The window strategy's epoch: every window_s (or every epoch, sliding) a fit. */
oa_err_t oa_nav_window_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep);

#endif /* OA_NAV_WINDOW_H */
