/*
 * oa_nav_vehicle.c - the vehicle strategy (oa_nav_vehicle.h).
 */
#include "oa_nav_vehicle.h"

#include "oa_nav.h"
#include "oa_nav_filter.h"

#if OA_WITH_INIT_DETAIL
oa_err_t oa_nav_vehicle_check(const oa_nav_config_t *cfg, oa_init_error_t *why)
{
#if OA_WITH_VKF
    oa_vkf_config_t vkf_cfg = cfg->vkf;
    vkf_cfg.sample_rate_hz = cfg->sample_rate_hz;
    return oa_vkf_check_config(&vkf_cfg, why);
#else
    if (cfg->strategy == OA_STRATEGY_VEHICLE) {
        OA_REFUSE(why, "oa_nav", "strategy", "built out", "OA_WITH_VKF 0", cfg->strategy, 0, OA_INIT_VALUE_NONE);
    }
    return OA_OK;
#endif
}
#endif

oa_err_t oa_nav_vehicle_init(oa_nav_t *nav)
{
#if OA_WITH_VKF
    oa_vkf_config_t vkf_cfg = nav->cfg.vkf;
    vkf_cfg.sample_rate_hz = nav->cfg.sample_rate_hz;
    return oa_vkf_init(&nav->vkf, &vkf_cfg);
#else
    return nav->cfg.strategy == OA_STRATEGY_VEHICLE ? OA_ERR_INVAL : OA_OK; /* built out (OA_WITH_VKF 0) */
#endif
}

oa_err_t oa_nav_vehicle_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep)
{
#if OA_WITH_VKF
    const oa_vkf_t *vkf = &nav->vkf;
    (void)oa_vkf_update(&nav->vkf, ep->obs_tick, ep->accel_sum, ep->gps_speed_mps);
    nav->scale_err = vkf->scale_err;
    oa_nav_take_filter(nav, ep->obs_tick, vkf->speed_mps, vkf->bias_mps2, vkf->updates, oa_vkf_bias_sigma(vkf),
                       oa_vkf_speed_sigma(vkf), vkf->cov_reinit);
    return OA_OK; /* the speed sigma then coasts on the filter's own P (oa_nav_vehicle_coast_sigma) */
#else
    (void)nav, (void)ep;
    return OA_ERR_INVAL; /* unreachable: oa_nav_init refuses the strategy */
#endif
}

#if OA_WITH_VKF_PITCH
void oa_nav_vehicle_gyro_angle(oa_nav_t *nav, oa_q32_t gyro_angle_rad)
{
    oa_vkf_set_gyro_angle(&nav->vkf, gyro_angle_rad);
}

oa_err_t oa_nav_vehicle_grade(oa_nav_t *nav, oa_q32_t sin_grade, oa_q32_t speed_mps, bool from_alt)
{
    return oa_vkf_grade(&nav->vkf, sin_grade, speed_mps, from_alt);
}

uint32_t oa_nav_vehicle_pitch(const oa_nav_t *nav, oa_q32_t *pitch_rad, oa_q32_t *gyro_bias_rad_s)
{
    *pitch_rad = nav->vkf.pitch_rad;
    *gyro_bias_rad_s = nav->vkf.gyro_bias_rad_s;
    return nav->vkf.tick;
}
#endif
