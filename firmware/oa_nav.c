/*
 * oa_nav.c - speed and distance from corrected acceleration, corrected by delayed GPS
 * speeds through the strategies of oa_nav.h.
 */
#include "oa_nav.h"
#include "oa_nav_filter.h"

#include <string.h>

static const char *const strategy_names[OA_STRATEGY_ALL_COUNT] = {
    "window", "open-loop", "limit", "limit-nudge", "limit-relearn", "rls", "vehicle"};

void oa_nav_default_config(oa_nav_config_t *cfg)
{
    uint32_t flags = 0;
    oa_rls_config_t rls;
    oa_rls_default_config(&rls);
    /* the thesis' window; a build without the LS strategies starts from the vehicle filter (or,
     * without it, RLS: oa_config.h refuses a build with none of them) */
    cfg->strategy = OA_WITH_LS_STRATEGIES ? OA_STRATEGY_WINDOW : (OA_WITH_VKF ? OA_STRATEGY_VEHICLE : OA_STRATEGY_RLS);
    cfg->sample_rate_hz = OA_SAMPLE_RATE_HZ;
    cfg->window_s = OA_LS_WINDOW_DEFAULT_S;
    cfg->limit_mps = oa_q32_from_decimal(OA_NAV_LIMIT_MMPS, 3, &flags);
    cfg->nudge_gain = oa_q32_from_decimal(OA_NAV_NUDGE_GAIN_PERMILLE, 3, &flags);
    cfg->bias_rate_state = 0;
    cfg->window_slide = 0;
    cfg->rls_lambda = rls.lambda;
    cfg->rls_accel_noise_mps2 = rls.accel_noise_mps2;
    cfg->rls_bias_walk_mps2 = rls.bias_walk_mps2;
    cfg->rls_jump_sigmas = rls.jump_sigmas;
    cfg->gps_sigma_mps = rls.gps_sigma_mps;
    cfg->gps_rate_hz = OA_GPS_RATE_HZ;
    cfg->bias_sigma_max_mps2 = oa_q32_from_decimal(OA_NAV_BIAS_SIGMA_MAX_MMPS2, 3, &flags);
    cfg->gate_sigmas = 0;
    cfg->gate_floor_mps = oa_q32_from_decimal(OA_NAV_GATE_FLOOR_MMPS, 3, &flags);
    cfg->gate_max_rejects = OA_NAV_GATE_MAX_REJECTS;
    cfg->accel_noise_mps2 = 0;
    cfg->zupt = 0;
    cfg->zupt_accel_sigma_mps2 = oa_q32_from_decimal(OA_NAV_ZUPT_ACCEL_SIGMA_MMPS2, 3, &flags);
    cfg->zupt_speed_mps = oa_q32_from_decimal(OA_NAV_ZUPT_SPEED_MMPS, 3, &flags);
    cfg->zupt_sigma_mps = oa_q32_from_decimal(OA_NAV_ZUPT_SIGMA_MMPS, 3, &flags);
#if OA_WITH_VKF
    oa_vkf_default_config(&cfg->vkf);
#endif
    cfg->allow_reverse = 0;
    cfg->coast_grade_sigma_mps2 = oa_q32_from_decimal(OA_VKF_COAST_GRADE_SIGMA_MMPS2, 3, &flags);
}

static oa_err_t check(const oa_nav_config_t *cfg, oa_init_error_t *why)
{
    if ((unsigned)cfg->strategy >= OA_STRATEGY_ALL_COUNT) {
        OA_REFUSE(why, "oa_nav", "strategy", "not below", "OA_STRATEGY_ALL_COUNT", (unsigned)cfg->strategy,
                  OA_STRATEGY_ALL_COUNT, OA_INIT_VALUE_INT);
    }
#if !OA_WITH_LS_STRATEGIES
    if (cfg->strategy <= OA_STRATEGY_LIMIT_RELEARN) { /* window .. limit-relearn: the LS strategies */
        OA_REFUSE(why, "oa_nav", "strategy", "built out", "OA_WITH_LS_STRATEGIES 0", cfg->strategy, 0,
                  OA_INIT_VALUE_NONE);
    }
#endif
    OA_CHECK_MIN(why, "oa_nav", cfg, sample_rate_hz, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_nav", cfg, sample_rate_hz, 100u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_nav", cfg, window_s, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_nav", cfg, window_s, OA_LS_WINDOW_MAX_S, "OA_LS_WINDOW_MAX_S", OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_nav", cfg, gps_rate_hz, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_nav", cfg, gps_rate_hz, cfg->sample_rate_hz, "sample_rate_hz", OA_INIT_VALUE_INT);
    OA_CHECK_ABOVE(why, "oa_nav", cfg, limit_mps, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_nav", cfg, nudge_gain, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_nav", cfg, bias_rate_state, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_ABOVE(why, "oa_nav", cfg, bias_sigma_max_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_nav", cfg, gate_sigmas, 20u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_ABOVE(why, "oa_nav", cfg, gate_floor_mps, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_nav", cfg, gate_max_rejects, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_nav", cfg, accel_noise_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_nav", cfg, zupt, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_ABOVE(why, "oa_nav", cfg, zupt_accel_sigma_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_nav", cfg, zupt_speed_mps, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_nav", cfg, zupt_sigma_mps, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_nav", cfg, allow_reverse, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_nav", cfg, coast_grade_sigma_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    /* the LS ring must hold a whole window plus its shared boundary epoch, and the window's
     * span must fit the solver's exact-integer bound */
    if ((unsigned)cfg->window_s * cfg->gps_rate_hz + 1u > OA_LS_EPOCHS_MAX) {
        OA_REFUSE(why, "oa_nav", "window_s", "x gps_rate_hz + 1 epochs above", "OA_LS_EPOCHS_MAX", cfg->window_s,
                  OA_LS_EPOCHS_MAX, OA_INIT_VALUE_INT);
    }
    if ((unsigned)cfg->window_s * cfg->sample_rate_hz > OA_LS_SPAN_MAX_TICKS) {
        OA_REFUSE(why, "oa_nav", "window_s", "x sample_rate_hz ticks above", "OA_LS_SPAN_MAX_TICKS", cfg->window_s,
                  OA_LS_SPAN_MAX_TICKS, OA_INIT_VALUE_INT);
    }
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_nav_check_config(const oa_nav_config_t *cfg, oa_init_error_t *why)
{
    oa_err_t err = check(cfg, why);
    if (err == OA_OK) {
        err = oa_nav_rls_check(cfg, why);
    }
    if (err == OA_OK) {
        err = oa_nav_vehicle_check(cfg, why);
    }
    return err;
}
#endif

oa_err_t oa_nav_init(oa_nav_t *nav, const oa_nav_config_t *cfg)
{
    if (check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(nav, 0, sizeof(*nav));
    nav->cfg = *cfg;
    oa_ls_config_t ls_cfg;
    oa_ls_default_config(&ls_cfg);
    ls_cfg.states = cfg->bias_rate_state != 0u ? 3u : 2u;
    ls_cfg.sample_rate_hz = cfg->sample_rate_hz;
    oa_err_t err = oa_ls_init(&nav->ls, &ls_cfg);
    if (err != OA_OK) {
        return err;
    }
    err = oa_nav_rls_init(nav);
    if (err != OA_OK) {
        return err;
    }
    err = oa_nav_vehicle_init(nav);
    if (err != OA_OK) {
        return err;
    }
    nav->speed_sigma_mps = 0;
    nav->bias_sigma_mps2 = 0;
    return OA_OK;
}

/* The bias at (2 * half_ticks) / 2 ticks after t_b: b + bdot (half_ticks / 2) / rate;
 * exactly b with the 2-state model. */
static oa_q32_t bias_at_half(const oa_nav_t *nav, int64_t half_ticks, uint32_t *flags)
{
    if (nav->bias_rate_mps3 == 0) {
        return nav->bias_mps2;
    }
    oa_q32_t drift = oa_q32_div_int(oa_q32_mul_int(nav->bias_rate_mps3, half_ticks, flags),
                                    2 * (int64_t)nav->cfg.sample_rate_hz, flags);
    return oa_q32_add(nav->bias_mps2, drift, flags);
}

/* The bias integrated over sample t: b at the middle of its tick, t + 1/2. Summed over
 * k samples this gives b k + bdot k^2 / (2 rate), the LS model's dt^2/2 term, exactly. */
static oa_q32_t bias_of_sample(oa_nav_t *nav, uint32_t tick)
{
    int64_t k = (int64_t)tick - (int64_t)nav->bias_ref_tick;
    return bias_at_half(nav, 2 * k + 1, &nav->fix_flags);
}

/* One tick of integration from (speed, distance) with sample a taken at `tick`. */
static void integrate(oa_nav_t *nav, uint32_t tick, oa_q32_t accel_mps2, oa_q32_t *speed,
                      oa_q32_t *distance, oa_q32_t *accel_corr)
{
    const int64_t rate = nav->cfg.sample_rate_hz;
    oa_q32_t corrected = oa_q32_sub(accel_mps2, bias_of_sample(nav, tick), &nav->fix_flags);
    if (nav->scale_err != 0) { /* the vehicle filter's scale error; 0 keeps the thesis' path exact */
        corrected = oa_q32_sub(corrected, oa_q32_mul(corrected, nav->scale_err, &nav->fix_flags), &nav->fix_flags);
    }
    oa_q32_t next = oa_q32_add(*speed, oa_q32_div_int(corrected, rate, &nav->fix_flags), &nav->fix_flags);
    oa_q32_t mean2 = oa_q32_add(*speed, next, &nav->fix_flags);
    *distance = oa_q32_add(*distance, oa_q32_div_int(mean2, 2 * rate, &nav->fix_flags), &nav->fix_flags);
    *speed = next;
    *accel_corr = corrected;
}

/* The sigma model's speed sigma for the current coast ticks (oa_nav.h). */
static oa_q32_t model_sigma(oa_nav_t *nav)
{
    uint32_t *fl = &nav->fix_flags;
#if OA_WITH_VKF
    const oa_q32_t filter_sigma = oa_nav_vehicle_coast_sigma(nav); /* the filter's own P through the coast */
    if (filter_sigma >= 0) {
        return filter_sigma;
    }
#endif
    const int64_t rate = nav->cfg.sample_rate_hz;
    oa_q32_t coast_s = oa_q32_div_int(OA_Q32_FROM_INT(nav->coast_ticks), rate, fl);
    oa_q32_t drift = oa_q32_mul(nav->bias_sigma_mps2, coast_s, fl);
    oa_q32_t noise = oa_q32_div_int(nav->cfg.accel_noise_mps2, rate, fl); /* per tick, m/s */
    oa_q32_t var = oa_q32_mul(nav->sigma0_mps, nav->sigma0_mps, fl);
    var = oa_q32_add(var, oa_q32_mul(drift, drift, fl), fl);
    var = oa_q32_add(var, oa_q32_mul_int(oa_q32_mul(noise, noise, fl), nav->coast_ticks, fl), fl);
    return oa_q32_sqrt(var, fl);
}

void oa_nav_set_speed_sigma(oa_nav_t *nav, oa_q32_t sigma0, int64_t age_ticks, oa_q32_t linear)
{
    nav->sigma0_mps = sigma0;
    nav->coast_ticks = age_ticks > 0 ? (uint32_t)age_ticks : 0u;
    nav->speed_sigma_mps = nav->cfg.accel_noise_mps2 > 0 ? model_sigma(nav) : linear;
}

void oa_nav_sample(oa_nav_t *nav, oa_q32_t accel_mps2)
{
    if (nav->tick == UINT32_MAX) {
        nav->fix_flags |= OA_FIX_SATURATED; /* 13.6 years at 10 Hz: hold, never wrap */
        return;
    }
    const int64_t rate = nav->cfg.sample_rate_hz;
    uint32_t t = nav->tick;
    if (nav->grade.accel_mps2 != 0) {
        accel_mps2 = oa_q32_sub(accel_mps2, nav->grade.accel_mps2, &nav->fix_flags);
    }
    oa_nav_hist_at(nav, t)->accel_mps2 = accel_mps2;
    integrate(nav, t, accel_mps2, &nav->speed_mps, &nav->distance_m, &nav->accel_corr_mps2);
    nav->accel_sum = oa_q32_add(nav->accel_sum, accel_mps2, &nav->fix_flags);
    nav->tick = t + 1u;
    oa_nav_hist_t *h = oa_nav_hist_at(nav, nav->tick);
    h->speed_mps = nav->speed_mps;
    h->distance_m = nav->distance_m;
    h->accel_mps2 = 0;
    /* coasting: the speed error grows with the bias error, the distance error with both */
    if (nav->cfg.accel_noise_mps2 > 0) {
        if (nav->coast_ticks < UINT32_MAX) {
            nav->coast_ticks++;
        }
        nav->speed_sigma_mps = model_sigma(nav);
    } else {
        nav->speed_sigma_mps = oa_q32_add(nav->speed_sigma_mps,
                                          oa_q32_div_int(nav->bias_sigma_mps2, rate, &nav->fix_flags), &nav->fix_flags);
    }
    nav->distance_sigma_m = oa_q32_add(nav->distance_sigma_m,
                                       oa_q32_div_int(nav->speed_sigma_mps, rate, &nav->fix_flags), &nav->fix_flags);
    oa_nav_zupt_sample(nav);
}

/* A(tick) for a tick still in the buffer: A(now) minus the samples since (bounded by the
 * buffer; sums of Q32 integers, so exactly the value A had at that tick). */
static oa_q32_t accel_sum_at(oa_nav_t *nav, uint32_t tick)
{
    oa_q32_t sum = nav->accel_sum;
    for (uint32_t t = tick; t < nav->tick; t++) {
        sum = oa_q32_sub(sum, oa_nav_hist_at(nav, t)->accel_mps2, &nav->fix_flags);
    }
    return sum;
}

void oa_nav_reseed(oa_nav_t *nav, uint32_t obs_tick, oa_q32_t speed_mps)
{
    oa_nav_hist_t *h = oa_nav_hist_at(nav, obs_tick);
    oa_q32_t speed = speed_mps;
    oa_q32_t distance = h->distance_m;
    oa_q32_t corr = nav->accel_corr_mps2;
    h->speed_mps = speed;
    for (uint32_t t = obs_tick; t < nav->tick; t++) {
        integrate(nav, t, oa_nav_hist_at(nav, t)->accel_mps2, &speed, &distance, &corr);
        oa_nav_hist_t *next = oa_nav_hist_at(nav, t + 1u);
        next->speed_mps = speed;
        next->distance_m = distance;
    }
    if (obs_tick < nav->tick) {
        nav->accel_corr_mps2 = corr;
    }
    nav->speed_mps = speed;
    nav->distance_m = distance;
}

/* ---- the recursive filters ---- */

void oa_nav_reseed_from_gps(oa_nav_t *nav, uint32_t obs_tick, oa_q32_t gps_speed_mps)
{
    oa_nav_reseed(nav, obs_tick, gps_speed_mps);
    oa_nav_set_speed_sigma(nav, nav->cfg.gps_sigma_mps, (int64_t)nav->tick - (int64_t)obs_tick, nav->cfg.gps_sigma_mps);
}

/* ---- the dispatch ---- */

/* Each strategy's update for a GPS speed the navigator took (oa_nav_strategy.h), by strategy; a
 * table rather than a switch: 80 B less on the image. NULL: built out (oa_nav_init refuses the
 * strategy). hal/stm32f2/tools/footprint.py follows this indirect call to every *_gps_update
 * for the worst-case stack. */
static oa_err_t (*const gps_updates[OA_STRATEGY_ALL_COUNT])(oa_nav_t *nav, const oa_nav_epoch_t *ep) = {
#if OA_WITH_LS_STRATEGIES
    [OA_STRATEGY_WINDOW] = oa_nav_window_gps_update,
    [OA_STRATEGY_OPEN_LOOP] = oa_nav_open_loop_gps_update,
    [OA_STRATEGY_LIMIT] = oa_nav_limit_gps_update,
    [OA_STRATEGY_LIMIT_NUDGE] = oa_nav_limit_gps_update,
    [OA_STRATEGY_LIMIT_RELEARN] = oa_nav_limit_gps_update,
#endif
#if OA_WITH_RLS
    [OA_STRATEGY_RLS] = oa_nav_rls_gps_update,
#endif
#if OA_WITH_VKF
    [OA_STRATEGY_VEHICLE] = oa_nav_vehicle_gps_update,
#endif
};

/* The configured strategy's update. */
static oa_err_t strategy_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
    oa_err_t (*const update)(oa_nav_t *, const oa_nav_epoch_t *) = gps_updates[nav->cfg.strategy];
    return update != NULL ? update(nav, ep) : OA_ERR_INVAL; /* NULL: unreachable, see above */
}

/* A refused GPS speed: counted by the caller, and the epoch's status says so. */
static oa_err_t refuse(oa_nav_t *nav, uint32_t *counter, oa_err_t err)
{
    (*counter)++;
    nav->status_epoch = OA_STATUS_GPS_REJECTED;
    return err;
}

oa_err_t oa_nav_gps(oa_nav_t *nav, oa_q32_t gps_speed_mps, uint32_t obs_tick)
{
    nav->status_epoch = 0;
    if (obs_tick > nav->tick) {
        return refuse(nav, &nav->counters.rejected_future, OA_ERR_RANGE);
    }
    if (nav->tick - obs_tick >= OA_DELAY_BUFFER_SAMPLES) {
        return refuse(nav, &nav->counters.rejected_old, OA_ERR_RANGE);
    }
    if (nav->have_gps && obs_tick <= nav->last_obs_tick) {
        return refuse(nav, &nav->counters.rejected_order, OA_ERR_INVAL);
    }
    /* in the navigator, not on our stack: under the strategy's LS fit this is the deepest
     * stack of an epoch */
    oa_nav_epoch_t *ep = &nav->epoch;
    ep->obs_tick = obs_tick;
    ep->gps_speed_mps = gps_speed_mps;
    ep->accel_sum = accel_sum_at(nav, obs_tick);
    ep->ins_speed_mps = oa_nav_hist_at(nav, obs_tick)->speed_mps;
    if (!oa_nav_gate_admit(nav, ep)) {
        nav->status_epoch = OA_STATUS_GPS_REJECTED; /* counted by the gate */
        return OA_ERR_RANGE;
    }
    if (oa_ls_add(&nav->ls, obs_tick, gps_speed_mps, ep->accel_sum) != OA_OK) {
        return refuse(nav, &nav->counters.rejected_order, OA_ERR_INVAL);
    }
    const bool first = !nav->have_gps;
    nav->have_gps = true;
    nav->last_obs_tick = obs_tick;
    nav->last_gps_tick = nav->tick;
    nav->gps_speed_mps = gps_speed_mps;
    nav->counters.epochs++;
    /* initial alignment of the LS strategies: the speed starts from the first GPS speed (the
     * recursive filters seed themselves from it) */
    if (first && nav->cfg.strategy != OA_STRATEGY_RLS && nav->cfg.strategy != OA_STRATEGY_VEHICLE) {
        oa_nav_reseed_from_gps(nav, obs_tick, gps_speed_mps);
        return OA_OK;
    }
    return strategy_gps_update(nav, ep);
}

oa_err_t oa_nav_accel_sum(const oa_nav_t *nav, uint32_t from_tick, uint32_t to_tick, oa_q32_t *sum)
{
    if (from_tick > to_tick || to_tick > nav->tick || nav->tick - from_tick >= OA_DELAY_BUFFER_SAMPLES) {
        return OA_ERR_RANGE;
    }
    uint32_t flags = 0;
    oa_q32_t s = 0;
    for (uint32_t t = from_tick; t < to_tick; t++) {
        s = oa_q32_add(s, nav->hist[t % OA_DELAY_BUFFER_SAMPLES].accel_mps2, &flags);
    }
    *sum = s;
    return flags == 0u ? OA_OK : OA_ERR_RANGE;
}

void oa_nav_solution(const oa_nav_t *nav, oa_solution_t *out)
{
    const uint32_t coast_ticks = 2u * nav->cfg.sample_rate_hz / nav->cfg.gps_rate_hz;
    uint32_t status = nav->status_epoch | nav->sticky;
    if (nav->have_gps && nav->tick - nav->last_gps_tick <= coast_ticks) {
        status |= OA_STATUS_GPS_VALID;
    } else {
        status |= OA_STATUS_COASTING;
    }
    if (!nav->have_bias || nav->bias_sigma_mps2 > nav->cfg.bias_sigma_max_mps2) {
        status |= OA_STATUS_BIAS_UNCONVERGED;
    }
    uint32_t module_flags = nav->fix_flags | nav->ls.fix_flags;
#if OA_WITH_RLS
    module_flags |= nav->rls.fix_flags;
#endif
#if OA_WITH_VKF
    module_flags |= nav->vkf.fix_flags;
#endif
    if (module_flags != 0u) {
        status |= OA_STATUS_SATURATED;
    }
    out->tick = nav->tick;
    out->utc_ms = UINT32_MAX;
    out->speed_mps = nav->speed_mps;
    if (nav->cfg.strategy == OA_STRATEGY_VEHICLE && nav->cfg.allow_reverse == 0u && nav->speed_mps < 0) {
        out->speed_mps = 0; /* a car does not reverse: the state keeps its value (oa_vkf.h) */
    }
    out->distance_m = nav->distance_m;
    out->accel_mps2 = nav->accel_corr_mps2;
    uint32_t flags = 0;
    out->bias_mps2 = bias_at_half(nav, 2 * ((int64_t)nav->tick - (int64_t)nav->bias_ref_tick), &flags);
    if (flags != 0u) {
        status |= OA_STATUS_SATURATED; /* const nav: report it here, it cannot be stored */
    }
    out->bias_rate_mps3 = nav->bias_rate_mps3;
    out->speed_sigma_mps = nav->speed_sigma_mps;
    out->distance_sigma_m = nav->distance_sigma_m;
    out->gps_speed_mps = nav->gps_speed_mps;
    out->resets = nav->counters.resets;
    out->epochs = nav->counters.epochs;
    out->status = status;
}

void oa_nav_clear_flags(oa_nav_t *nav)
{
    nav->sticky = 0;
    nav->fix_flags = 0;
    nav->ls.fix_flags = 0;
#if OA_WITH_RLS
    nav->rls.fix_flags = 0;
#endif
#if OA_WITH_VKF
    nav->vkf.fix_flags = 0;
#endif
}

const char *oa_nav_strategy_name(oa_strategy_t s)
{
    return (unsigned)s < OA_STRATEGY_ALL_COUNT ? strategy_names[s] : "?";
}

oa_err_t oa_nav_strategy_from_name(const char *name, oa_strategy_t *out)
{
    if (name == NULL) {
        return OA_ERR_INVAL;
    }
    for (unsigned i = 0; i < OA_STRATEGY_ALL_COUNT; i++) {
        if (strcmp(name, strategy_names[i]) == 0) {
            *out = (oa_strategy_t)i;
            return OA_OK;
        }
    }
    return OA_ERR_INVAL;
}
