/*
 * oa_latency.c - velocity latency by the smallest residual variance over candidate lags.
 */
#include "oa_latency.h"

#include <string.h>

void oa_latency_default_config(oa_latency_config_t *cfg)
{
    cfg->max_lag_ticks = 40;
    cfg->epochs = 60;
    cfg->max_gap_ticks = 15;
    cfg->min_depth_permille = 200;
    cfg->max_epochs = 240;
}

static oa_err_t check(const oa_latency_config_t *cfg, oa_init_error_t *why)
{
    OA_CHECK_BELOW(why, "oa_latency", cfg, max_lag_ticks, OA_LATENCY_LAGS_MAX, "OA_LATENCY_LAGS_MAX", OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_latency", cfg, epochs, 2u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_latency", cfg, max_gap_ticks, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_latency", cfg, max_epochs, cfg->epochs, "epochs", OA_INIT_VALUE_INT);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_latency_check_config(const oa_latency_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_latency_init(oa_latency_t *lat, const oa_latency_config_t *cfg)
{
    if (check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(lat, 0, sizeof *lat);
    lat->cfg = *cfg;
    return OA_OK;
}

/* A Q16 accumulator plus a Q32 value, saturating (flagged) at the int32 range. */
static int32_t add_q16(int32_t acc, oa_q32_t v, uint32_t *flags)
{
    int64_t sum = (int64_t)acc + oa_q32_to_q(v, 16, flags);
    if (sum > INT32_MAX || sum < -INT32_MAX) {
        *flags |= OA_FIX_SATURATED;
        return sum > 0 ? INT32_MAX : -INT32_MAX;
    }
    return (int32_t)sum;
}

/* The lag whose residuals spread least: n var = sumsq - sum^2 / n (Q16, in int64). */
/* The residual variance at a lag (Q32; the mean drops out: the bias). */
static int64_t lag_var(const oa_latency_t *lat, uint8_t lag)
{
    int64_t s = lat->sum[lag];
    return (int64_t)lat->sumsq[lag] * 65536 - s * s / (int64_t)lat->pairs;
}

/* The lag of least variance, and how far the variance OA_LATENCY_DEPTH_TICKS either side
 * of it rises above it (per mille, mean of the sides inside the range). */
static uint8_t best_lag(oa_latency_t *lat)
{
    uint8_t best = 0;
    int64_t best_var = INT64_MAX;
    for (uint8_t lag = 0; lag <= lat->cfg.max_lag_ticks; lag++) {
        int64_t var = lag_var(lat, lag);
        if (var < best_var) {
            best_var = var;
            best = lag;
        }
    }
    int64_t sides = 0, n = 0;
    if (best >= OA_LATENCY_DEPTH_TICKS) {
        sides += lag_var(lat, (uint8_t)(best - OA_LATENCY_DEPTH_TICKS));
        n++;
    }
    if ((unsigned)best + OA_LATENCY_DEPTH_TICKS <= lat->cfg.max_lag_ticks) {
        sides += lag_var(lat, (uint8_t)(best + OA_LATENCY_DEPTH_TICKS));
        n++;
    }
    int64_t depth = 0;
    if (n > 0) {
        int64_t rise = sides / n - best_var; /* >= 0: best is the least */
        depth = best_var > 0 ? rise / (best_var / 1000 + 1) : 65535; /* a perfect fit: as deep as can be */
    }
    lat->depth_permille = (uint16_t)(depth > 65535 ? 65535 : depth);
    return best;
}

oa_err_t oa_latency_epoch(oa_latency_t *lat, const oa_nav_t *nav, uint32_t receive_tick, oa_q32_t speed_mps)
{
    if (lat->done || lat->indistinct) {
        return OA_ERR_EMPTY;
    }
    const bool had = lat->have_prev;
    const uint32_t prev_tick = lat->prev_tick;
    const oa_q32_t prev_speed = lat->prev_speed_mps;
    lat->have_prev = true;
    lat->prev_tick = receive_tick;
    lat->prev_speed_mps = speed_mps;
    if (!had) {
        return OA_ERR_EMPTY;
    }
    if (receive_tick <= prev_tick || receive_tick - prev_tick > lat->cfg.max_gap_ticks ||
        prev_tick < lat->cfg.max_lag_ticks) {
        lat->skipped++;
        return OA_ERR_RANGE;
    }
    const oa_q32_t dv = oa_q32_sub(speed_mps, prev_speed, &lat->flags);
    oa_q32_t probe;
    if (oa_nav_accel_sum(nav, prev_tick - lat->cfg.max_lag_ticks, receive_tick, &probe) != OA_OK) {
        lat->skipped++;
        return OA_ERR_RANGE; /* the oldest lag's samples are gone: nothing accumulated */
    }
    for (uint8_t lag = 0; lag <= lat->cfg.max_lag_ticks; lag++) {
        oa_q32_t sum_a = 0;
        (void)oa_nav_accel_sum(nav, prev_tick - lag, receive_tick - lag, &sum_a); /* in range: checked above */
        oa_q32_t resid = oa_q32_sub(dv, oa_q32_div_int(sum_a, nav->cfg.sample_rate_hz, &lat->flags), &lat->flags);
        lat->sum[lag] = add_q16(lat->sum[lag], resid, &lat->flags);
        lat->sumsq[lag] = add_q16(lat->sumsq[lag], oa_q32_mul(resid, resid, &lat->flags), &lat->flags);
    }
    lat->pairs++;
    if (lat->pairs >= 2u) {
        lat->best_ticks = best_lag(lat);
    }
    if (lat->pairs >= lat->cfg.epochs && lat->depth_permille >= lat->cfg.min_depth_permille) {
        lat->done = true;
    } else if (lat->pairs >= lat->cfg.max_epochs) {
        lat->indistinct = true; /* a flat curve: reported, never used */
    }
    return OA_OK;
}

uint8_t oa_latency_ticks(const oa_latency_t *lat, bool *done)
{
    if (done != NULL) {
        *done = lat->done;
    }
    return lat->best_ticks;
}
