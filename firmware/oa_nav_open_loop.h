/*
 * oa_nav_open_loop.h - the open-loop strategy (thesis 4.4): the bias is the mean of the first
 * two window biases, then dead reckoning only. Its learning phase is also the limit family's
 * (oa_nav_limit.h).
 */
#ifndef OA_NAV_OPEN_LOOP_H
#define OA_NAV_OPEN_LOOP_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_err.h"
#include "oa_nav_strategy.h"
#include "oa_nav_window.h"

/* open-loop's state: its learning phase. */
typedef struct {
    oa_nav_bias_t first;         /* the first window's bias and rate */
    uint16_t epochs_since_solve; /* GPS epochs since the last learning solve */
    uint8_t biases_learned;      /* 0, 1, 2 window biases seen */
} oa_nav_open_loop_t;

/* The learning phase's epoch: every window_s a window fit, the first taken as it is, the
 * second averaged with it. true while learning (this epoch included), false once both are in. */
bool oa_nav_open_loop_learn(oa_nav_t *nav, const oa_nav_epoch_t *ep);

/* The open-loop strategy's epoch: learning, then nothing. */
oa_err_t oa_nav_open_loop_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep);

#endif /* OA_NAV_OPEN_LOOP_H */
