/*
 * oa_latency.h - the receiver's velocity latency estimated from the data, not assumed.
 *
 * Between two consecutive GPS epochs received at ticks r1 < r2 the speed changed by
 * dV = V2 - V1; if the velocities were valid L ticks before their receipt, the INS saw the
 * same change in the samples of [r1 - L, r2 - L): dA(L) = sum a / rate. For every candidate
 * L = 0 .. max_lag_ticks (0.1 s steps at 10 Hz) the residual dV - dA(L) is accumulated; its
 * variance (the bias, a constant offset of the residual, drops out) is smallest at the true
 * latency. After `epochs` epoch pairs the estimate is frozen. Work per epoch: at most
 * (max_lag_ticks + 1) sums over one epoch's samples, read from the navigator's delay buffer.
 */
#ifndef OA_LATENCY_H
#define OA_LATENCY_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_err.h"
#include "oa_fix.h"
#include "oa_nav.h"

#define OA_LATENCY_LAGS_MAX 41

/* Settings. */
typedef struct {
    uint8_t max_lag_ticks;    /* candidates 0..this, < OA_LATENCY_LAGS_MAX (40: 4 s at 10 Hz) */
    uint16_t epochs;          /* epoch pairs before the estimate is frozen, >= 2 */
    uint8_t max_gap_ticks;    /* a pair farther apart than this is skipped (an outage) */
    /* The minimum must stand out: the variance OA_LATENCY_DEPTH_TICKS either side of it at
     * least this much (per mille) above it before the estimate freezes; until then the pairs
     * keep coming, up to max_epochs, after which the estimator stops without freezing
     * (indistinct): a flat curve is reported, never used. */
    uint16_t min_depth_permille;
    uint16_t max_epochs;      /* >= epochs */
} oa_latency_config_t;

/* How far either side of the best lag its distinctness is measured (0.5 s at 10 Hz). */
#define OA_LATENCY_DEPTH_TICKS 5u

/* The estimator: caller-owned, filled by oa_latency_init. */
typedef struct {
    oa_latency_config_t cfg;
    /* Q16 (RAM: the board keeps 41 lags of both in 328 bytes); saturating, flagged */
    int32_t sum[OA_LATENCY_LAGS_MAX];    /* residuals, m/s */
    int32_t sumsq[OA_LATENCY_LAGS_MAX];  /* squared residuals, m^2/s^2 */
    uint16_t pairs;
    bool have_prev;
    uint32_t prev_tick;
    oa_q32_t prev_speed_mps;
    uint8_t best_ticks;
    bool done;
    bool indistinct;          /* stopped at max_epochs without a distinct minimum: not frozen */
    uint16_t depth_permille;  /* the current minimum's depth (saturates at 65535) */
    uint32_t skipped;         /* pairs skipped: gap too long or samples no longer buffered */
    uint32_t flags;           /* OA_FIX_* raised here */
} oa_latency_t;

/* 0..40 ticks, 60 pairs, gap 15 ticks, depth 200 per mille, at most 240 pairs. */
void oa_latency_default_config(oa_latency_config_t *cfg);

/* Check cfg and reset. OA_ERR_INVAL: max lag >= OA_LATENCY_LAGS_MAX, epochs < 2, gap 0. */
oa_err_t oa_latency_init(oa_latency_t *lat, const oa_latency_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_latency_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_latency_check_config(const oa_latency_config_t *cfg, oa_init_error_t *why);
#endif

/* One GPS epoch's speed as received at receive_tick (the nav has integrated up to at least
 * that tick). OA_OK when it was used, OA_ERR_EMPTY when it only started a pair or the
 * estimate is frozen, OA_ERR_RANGE when the pair was skipped (counted). */
oa_err_t oa_latency_epoch(oa_latency_t *lat, const oa_nav_t *nav, uint32_t receive_tick, oa_q32_t speed_mps);

/* The current best lag in ticks (0 until two pairs); *done true once frozen. */
uint8_t oa_latency_ticks(const oa_latency_t *lat, bool *done);

#endif /* OA_LATENCY_H */
