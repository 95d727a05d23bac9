/*
 * oa_nav_rls.c - the rls strategy (oa_nav_rls.h).
 */
#include "oa_nav_rls.h"

#include "oa_nav.h"
#include "oa_nav_filter.h"

#if OA_WITH_RLS
/* The filter's settings from the navigator's (init and the check build the same). */
static void rls_config(const oa_nav_config_t *cfg, oa_rls_config_t *rls_cfg)
{
    oa_rls_default_config(rls_cfg);
    rls_cfg->sample_rate_hz = cfg->sample_rate_hz;
    rls_cfg->lambda = cfg->rls_lambda;
    rls_cfg->gps_sigma_mps = cfg->gps_sigma_mps;
    rls_cfg->accel_noise_mps2 = cfg->rls_accel_noise_mps2;
    rls_cfg->bias_walk_mps2 = cfg->rls_bias_walk_mps2;
    rls_cfg->jump_sigmas = cfg->rls_jump_sigmas;
}
#endif

oa_err_t oa_nav_rls_init(oa_nav_t *nav)
{
    const oa_nav_config_t *cfg = &nav->cfg;
#if OA_WITH_RLS
    oa_rls_config_t rls_cfg;
    rls_config(cfg, &rls_cfg);
    return oa_rls_init(&nav->rls, &rls_cfg);
#else
    return cfg->strategy == OA_STRATEGY_RLS ? OA_ERR_INVAL : OA_OK; /* built out (OA_WITH_RLS 0) */
#endif
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_nav_rls_check(const oa_nav_config_t *cfg, oa_init_error_t *why)
{
#if OA_WITH_RLS
    oa_rls_config_t rls_cfg;
    rls_config(cfg, &rls_cfg);
    return oa_rls_check_config(&rls_cfg, why);
#else
    if (cfg->strategy == OA_STRATEGY_RLS) {
        OA_REFUSE(why, "oa_nav", "strategy", "built out", "OA_WITH_RLS 0", cfg->strategy, 0, OA_INIT_VALUE_NONE);
    }
    return OA_OK;
#endif
}
#endif

oa_err_t oa_nav_rls_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
#if OA_WITH_RLS
    const oa_rls_t *rls = &nav->rls;
    (void)oa_rls_update(&nav->rls, ep->obs_tick, ep->accel_sum, ep->gps_speed_mps);
    oa_nav_take_filter(nav, ep->obs_tick, rls->speed_mps, rls->bias_mps2, rls->updates, oa_rls_bias_sigma(rls),
                       oa_rls_speed_sigma(rls), rls->cov_reinit);
    return OA_OK;
#else
    (void)nav, (void)ep;
    return OA_ERR_INVAL; /* unreachable: oa_nav_init refuses the strategy */
#endif
}
