/*
 * oa_nav_vehicle.h - the vehicle strategy (the default: --vehicle car|ultralight): the vehicle
 * filter [speed, bias, scale error] at every epoch (oa_vkf.h), its speed, bias and scale error
 * taken by the navigator, and its own P for the speed sigma through an outage. Its state is
 * the filter itself (oa_nav_t.vkf); built out with OA_WITH_VKF 0 (oa_nav_init then refuses
 * the strategy).
 */
#ifndef OA_NAV_VEHICLE_H
#define OA_NAV_VEHICLE_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_fix.h"
#include "oa_nav_strategy.h"

/* Set the filter up from the navigator's settings (vkf, rate), whatever the strategy; built
 * out: OA_ERR_INVAL for the vehicle strategy, OA_OK otherwise. */
oa_err_t oa_nav_vehicle_init(oa_nav_t *nav);

/* The vehicle strategy's epoch: the filter's update, taken (oa_nav_take_filter). */
oa_err_t oa_nav_vehicle_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep);

/* oa_nav_vehicle_coast_sigma, its speed sigma through an outage, is inline in oa_nav_filter.h. */

#if OA_WITH_VKF_PITCH
/* The vehicle filter's pitch (its cfg.vkf.pitch_on): the raw gyro angle (rad, Q32) at the
 * obs_tick of the next oa_nav_gps, which propagates the filter's pitch by it. */
void oa_nav_vehicle_gyro_angle(oa_nav_t *nav, oa_q32_t gyro_angle_rad);

/* The GPS grade of the epoch just taken by oa_nav_gps as a measurement of the filter's pitch
 * (oa_vkf_grade). */
oa_err_t oa_nav_vehicle_grade(oa_nav_t *nav, oa_q32_t sin_grade, oa_q32_t speed_mps, bool from_alt);

/* The filter's pitch (rad) and gyro bias (rad/s) at its last observation's tick, the tick. */
uint32_t oa_nav_vehicle_pitch(const oa_nav_t *nav, oa_q32_t *pitch_rad, oa_q32_t *gyro_bias_rad_s);
#endif

#endif /* OA_NAV_VEHICLE_H */
