/*
 * oa_nav_zupt.h - zero-velocity updates (zupt = 1): after each sample, when the last second's
 * samples (sample_rate_hz of them) spread by at most zupt_accel_sigma_mps2 and the vehicle is
 * slow (the last GPS speed, or while coasting the INS speed, at most zupt_speed_mps), the speed
 * is an observation of 0 with zupt_sigma_mps: speed := 0 at this tick (the distance stays), the
 * speed sigma := zupt_sigma_mps; counted in zupt_updates. Also works through an outage; not
 * before the first GPS speed (a quiet sensor at a steady speed looks the same). No state of its
 * own: the test reads the delay buffer.
 */
#ifndef OA_NAV_ZUPT_H
#define OA_NAV_ZUPT_H

#include "oa_nav_strategy.h"

/* The update above after the sample just integrated (nothing with zupt 0). */
void oa_nav_zupt_sample(oa_nav_t *nav);

#endif /* OA_NAV_ZUPT_H */
