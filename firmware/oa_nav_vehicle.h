/*
 * oa_nav_vehicle.h - the vehicle strategy (the default: --vehicle car|ultralight): the vehicle
 * filter [speed, bias, scale error] at every epoch (oa_vkf.h), its speed, bias and scale error
 * taken by the navigator, and its own P for the speed sigma through an outage. Its state is
 * the filter itself (oa_nav_t.vkf); built out with OA_WITH_VKF 0 (oa_nav_init then refuses
 * the strategy).
 */
#ifndef OA_NAV_VEHICLE_H
#define OA_NAV_VEHICLE_H

#include "oa_err.h"
#include "oa_fix.h"
#include "oa_nav_strategy.h"

/* Set the filter up from the navigator's settings (vkf, rate), whatever the strategy; built
 * out: OA_ERR_INVAL for the vehicle strategy, OA_OK otherwise. */
oa_err_t oa_nav_vehicle_init(oa_nav_t *nav);

/* The vehicle strategy's epoch: the filter's update, taken (oa_nav_take_filter). */
oa_err_t oa_nav_vehicle_gps_update(oa_nav_t *nav, const oa_nav_epoch_t *ep);

/* oa_nav_vehicle_coast_sigma, its speed sigma through an outage, is inline in oa_nav_filter.h. */

#endif /* OA_NAV_VEHICLE_H */
