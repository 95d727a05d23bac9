/*
 * oa_asf.c - scale-factor error and bias by a 2-state Kalman filter on per-epoch velocity
 * changes (model and rules in oa_asf.h).
 */
#include "oa_asf.h"

#include <string.h>

void oa_asf_default_config(oa_asf_config_t *cfg)
{
    uint32_t flags = 0;
    cfg->sample_rate_hz = OA_SAMPLE_RATE_HZ;
    cfg->gate_sigmas = OA_ASF_GATE_SIGMAS;
    cfg->max_gap_ticks = OA_ASF_MAX_GAP_TICKS;
    cfg->memory_epochs = OA_ASF_MEMORY_EPOCHS;
    cfg->min_updates = OA_ASF_MIN_UPDATES;
    cfg->resid_sigma_mps = oa_q32_from_decimal(OA_ASF_RESID_SIGMA_MMPS, 3, &flags);
    cfg->init_sigma_k = oa_q32_from_decimal(OA_ASF_INIT_SIGMA_K_PERMILLE, 3, &flags);
    cfg->init_sigma_bias_mps2 = oa_q32_from_decimal(OA_ASF_INIT_SIGMA_BIAS_MMPS2, 3, &flags);
    cfg->bias_walk_mps2 = oa_q32_from_decimal(OA_ASF_BIAS_WALK_MMPS2, 3, &flags);
    cfg->excitation_min_mps2 = oa_q32_from_decimal(OA_ASF_EXCITATION_MIN_MMPS2, 3, &flags);
    cfg->report_sigma_max = oa_q32_from_decimal(OA_ASF_REPORT_SIGMA_MAX_PERMILLE, 3, &flags);
}

static oa_err_t check(const oa_asf_config_t *cfg, oa_init_error_t *why)
{
    /* a prior sigma above 2^15 would square beyond the Q32 range */
    const oa_q32_t sigma_max = OA_Q32_FROM_INT(32768);
    const char *const sigma_max_name = "2^15";
    OA_CHECK_MIN(why, "oa_asf", cfg, sample_rate_hz, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_asf", cfg, sample_rate_hz, 100u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_asf", cfg, gate_sigmas, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_asf", cfg, gate_sigmas, 20u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_asf", cfg, max_gap_ticks, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_asf", cfg, memory_epochs, 2u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_ABOVE(why, "oa_asf", cfg, resid_sigma_mps, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_asf", cfg, resid_sigma_mps, sigma_max, sigma_max_name, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_asf", cfg, init_sigma_k, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_asf", cfg, init_sigma_k, sigma_max, sigma_max_name, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_asf", cfg, init_sigma_bias_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_asf", cfg, init_sigma_bias_mps2, sigma_max, sigma_max_name, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_asf", cfg, bias_walk_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_asf", cfg, bias_walk_mps2, sigma_max, sigma_max_name, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_asf", cfg, excitation_min_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_asf", cfg, report_sigma_max, 0, NULL, OA_INIT_VALUE_Q32);
    (void)sigma_max_name;
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_asf_check_config(const oa_asf_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_asf_init(oa_asf_t *asf, const oa_asf_config_t *cfg)
{
    if (check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(asf, 0, sizeof *asf);
    asf->cfg = *cfg;
    asf->p_kk = oa_q32_mul(cfg->init_sigma_k, cfg->init_sigma_k, &asf->flags);
    asf->p_bb = oa_q32_mul(cfg->init_sigma_bias_mps2, cfg->init_sigma_bias_mps2, &asf->flags);
    return OA_OK;
}

void oa_asf_sample(oa_asf_t *asf, oa_q32_t accel_mps2)
{
    if (asf->tick == UINT32_MAX) {
        asf->flags |= OA_FIX_SATURATED; /* hold, never wrap */
        return;
    }
    asf->accel_sum = oa_q32_add(asf->accel_sum, accel_mps2, &asf->flags);
    asf->tick++;
    asf->sum_hist[asf->tick % OA_ASF_HISTORY_TICKS] = asf->accel_sum;
}

/* A variance held at most at its prior, the covariance scaled with it so P stays positive
 * definite (a long stationary stretch must not grow P without bound). */
static void cap_variance(oa_q32_t *var, oa_q32_t cap, oa_q32_t *cov, uint32_t *flags)
{
    if (*var > cap) {
        *cov = oa_q32_mul(*cov, oa_q32_div(cap, *var, flags), flags);
        *var = cap;
    }
}

/* Time update: forgetting on the whole P (k's memory), the bias random walk on P_bb. */
static void predict(oa_asf_t *asf)
{
    uint32_t *fl = &asf->flags;
    const int64_t mem = asf->cfg.memory_epochs;
    asf->p_kk = oa_q32_add(asf->p_kk, oa_q32_div_int(asf->p_kk, mem, fl), fl);
    asf->p_kb = oa_q32_add(asf->p_kb, oa_q32_div_int(asf->p_kb, mem, fl), fl);
    asf->p_bb = oa_q32_add(asf->p_bb, oa_q32_div_int(asf->p_bb, mem, fl), fl);
    asf->p_bb = oa_q32_add(asf->p_bb, oa_q32_mul(asf->cfg.bias_walk_mps2, asf->cfg.bias_walk_mps2, fl), fl);
    cap_variance(&asf->p_kk, oa_q32_mul(asf->cfg.init_sigma_k, asf->cfg.init_sigma_k, fl), &asf->p_kb, fl);
    cap_variance(&asf->p_bb, oa_q32_mul(asf->cfg.init_sigma_bias_mps2, asf->cfg.init_sigma_bias_mps2, fl),
                 &asf->p_kb, fl);
}

/* Innovation variance h P h' + R for h = (u, -dt); *g_k, *g_b = (h P). */
static oa_q32_t innovation_var(oa_asf_t *asf, oa_q32_t u, oa_q32_t dt, oa_q32_t *g_k, oa_q32_t *g_b)
{
    uint32_t *fl = &asf->flags;
    *g_k = oa_q32_sub(oa_q32_mul(u, asf->p_kk, fl), oa_q32_mul(dt, asf->p_kb, fl), fl);
    *g_b = oa_q32_sub(oa_q32_mul(u, asf->p_kb, fl), oa_q32_mul(dt, asf->p_bb, fl), fl);
    oa_q32_t s = oa_q32_sub(oa_q32_mul(u, *g_k, fl), oa_q32_mul(dt, *g_b, fl), fl);
    return oa_q32_add(s, oa_q32_mul(asf->cfg.resid_sigma_mps, asf->cfg.resid_sigma_mps, fl), fl);
}

/* Measurement update with innovation e. update_k false: a Schmidt (consider) update, k and
 * P_kk held, the bias gain still the optimal one for the full model. */
static void update(oa_asf_t *asf, oa_q32_t u, oa_q32_t dt, oa_q32_t e, bool update_k)
{
    uint32_t *fl = &asf->flags;
    oa_q32_t g_k, g_b;
    oa_q32_t s = innovation_var(asf, u, dt, &g_k, &g_b);
    oa_q32_t gain_b = oa_q32_div(g_b, s, fl);
    asf->bias_mps2 = oa_q32_add(asf->bias_mps2, oa_q32_mul(gain_b, e, fl), fl);
    asf->p_bb = oa_q32_sub(asf->p_bb, oa_q32_mul(gain_b, g_b, fl), fl);
    asf->p_kb = oa_q32_sub(asf->p_kb, oa_q32_mul(gain_b, g_k, fl), fl);
    if (update_k) {
        /* K_k g_b equals K_b g_k: the cross term is taken out once, above */
        oa_q32_t gain_k = oa_q32_div(g_k, s, fl);
        asf->scale_err = oa_q32_add(asf->scale_err, oa_q32_mul(gain_k, e, fl), fl);
        asf->p_kk = oa_q32_sub(asf->p_kk, oa_q32_mul(gain_k, g_k, fl), fl);
    }
    /* rounding must never leave a variance at or below zero */
    if (asf->p_kk <= 0 || asf->p_bb <= 0) {
        asf->p_kk = asf->p_kk > 0 ? asf->p_kk : 1;
        asf->p_bb = asf->p_bb > 0 ? asf->p_bb : 1;
        asf->flags |= OA_FIX_SATURATED;
    }
}

oa_err_t oa_asf_epoch(oa_asf_t *asf, uint32_t obs_tick, oa_q32_t speed_mps)
{
    uint32_t *fl = &asf->flags;
    if (obs_tick > asf->tick || (asf->have_prev && obs_tick <= asf->prev_tick)) {
        asf->rejected++;
        return obs_tick > asf->tick ? OA_ERR_RANGE : OA_ERR_INVAL;
    }
    if (asf->tick - obs_tick >= OA_ASF_HISTORY_TICKS) {
        asf->gaps++;
        asf->have_prev = false; /* A(obs_tick) is gone: no pair with this epoch */
        return OA_ERR_RANGE;
    }
    const oa_q32_t sum = asf->sum_hist[obs_tick % OA_ASF_HISTORY_TICKS];
    const bool had = asf->have_prev;
    const uint32_t prev_tick = asf->prev_tick;
    const oa_q32_t prev_sum = asf->prev_sum;
    const oa_q32_t prev_speed = asf->prev_speed_mps;
    asf->have_prev = true;
    asf->prev_tick = obs_tick;
    asf->prev_sum = sum;
    asf->prev_speed_mps = speed_mps;
    if (!had) {
        return OA_ERR_EMPTY;
    }
    if (obs_tick - prev_tick > asf->cfg.max_gap_ticks) {
        asf->gaps++;
        return OA_ERR_RANGE;
    }
    const int64_t rate = asf->cfg.sample_rate_hz;
    const oa_q32_t u = oa_q32_div_int(oa_q32_sub(sum, prev_sum, fl), rate, fl);
    const oa_q32_t dt = oa_q32_div_int(OA_Q32_FROM_INT(obs_tick - prev_tick), rate, fl);
    const oa_q32_t dz = oa_q32_sub(speed_mps, prev_speed, fl);
    const oa_q32_t r = oa_q32_sub(dz, u, fl);
    predict(asf);
    oa_q32_t predicted = oa_q32_sub(oa_q32_mul(asf->scale_err, u, fl), oa_q32_mul(asf->bias_mps2, dt, fl), fl);
    oa_q32_t e = oa_q32_sub(r, predicted, fl);
    asf->last_innovation_mps = e;
    oa_q32_t g_k, g_b;
    oa_q32_t s = innovation_var(asf, u, dt, &g_k, &g_b);
    oa_q32_t width = oa_q32_mul_int(oa_q32_sqrt(s, fl), asf->cfg.gate_sigmas, fl);
    if (oa_q32_abs(e) > width) {
        /* a step of the bias (tilt) explains one large residual without any scale error:
         * re-open the bias, forget its correlation with k, and let k alone */
        asf->bias_jumps++;
        asf->p_bb = oa_q32_mul(asf->cfg.init_sigma_bias_mps2, asf->cfg.init_sigma_bias_mps2, fl);
        asf->p_kb = 0;
        update(asf, u, dt, e, false);
        return OA_OK;
    }
    if (oa_q32_abs(dz) < oa_q32_mul(asf->cfg.excitation_min_mps2, dt, fl)) {
        asf->low_excitation++;
        update(asf, u, dt, e, false);
        return OA_OK;
    }
    asf->updates++;
    update(asf, u, dt, e, true);
    return OA_OK;
}

bool oa_asf_estimate(const oa_asf_t *asf, oa_q32_t *scale_err, oa_q32_t *sigma)
{
    uint32_t flags = 0;
    oa_q32_t sd = oa_q32_sqrt(asf->p_kk, &flags);
    if (scale_err != NULL) {
        *scale_err = asf->scale_err;
    }
    if (sigma != NULL) {
        *sigma = sd;
    }
    return asf->updates >= asf->cfg.min_updates && sd <= asf->cfg.report_sigma_max;
}

oa_q32_t oa_asf_correct(const oa_asf_t *asf, oa_q32_t accel_mps2, uint32_t *flags)
{
    oa_q32_t k = 0;
    if (!oa_asf_estimate(asf, &k, NULL)) {
        return accel_mps2;
    }
    oa_q32_t zero_reading = oa_q32_div(asf->bias_mps2, oa_q32_add(OA_Q32_ONE, k, flags), flags);
    return oa_q32_add(accel_mps2, oa_q32_mul(k, oa_q32_sub(accel_mps2, zero_reading, flags), flags), flags);
}
