/*
 * oa_dr.h - position through GPS outages: the last good fix advanced by the INS along-track
 * distance along the last good course, with its 1 sigma.
 *
 * Each accepted epoch with a position (and, above min_course_speed_mps, a course) becomes the
 * fix, tied to the INS distance at the epoch's obs_tick. Per sample the position is
 *     north = (d_now - d_fix) cos(course),  east = (d_now - d_fix) sin(course)
 * on a local sphere (111 132 m per degree of latitude, 111 320 cos(lat) per degree of
 * longitude, as the simulator draws its fixes); sin/cos by a 9th-order Taylor series after
 * reduction to [-90, 90] deg (error below 4e-6: 4 mm per km). The 1 sigma is
 * sqrt(fix_sigma^2 + ds^2 + ((d_now - d_fix) course_sigma)^2): along track ds, the growth of
 * the navigator's distance sigma since the fix, across it the course error.
 */
#ifndef OA_DR_H
#define OA_DR_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_align.h"
#include "oa_err.h"
#include "oa_fix.h"

/* Settings. */
typedef struct {
    oa_q32_t fix_sigma_m;          /* 1 sigma of a GPS fix, m, > 0 */
    oa_q32_t course_sigma_deg;     /* 1 sigma of a GPS course, deg, >= 0 */
    oa_q32_t min_course_speed_mps; /* below this the course is not taken (held), > 0 */
} oa_dr_config_t;

/* The dead reckoner: caller-owned, filled by oa_dr_init. */
typedef struct {
    oa_dr_config_t cfg;
    bool have_fix;
    bool have_course;
    int64_t fix_lat_ndeg, fix_lon_ndeg;
    oa_q32_t course_deg;
    oa_q32_t fix_distance_m;       /* INS distance at the fix's tick */
    oa_q32_t fix_distance_sigma_m; /* the navigator's distance sigma then (its growth since counts) */
    int64_t lat_ndeg, lon_ndeg;    /* the current position */
    oa_q32_t sigma_m;
    uint32_t fixes;
    uint32_t flags;                /* OA_FIX_* raised here */
} oa_dr_t;

/* 3 m fix, 1 deg course, 2 m/s. */
void oa_dr_default_config(oa_dr_config_t *cfg);

/* Check cfg and reset. OA_ERR_INVAL for a non-positive fix sigma or speed, negative course sigma. */
oa_err_t oa_dr_init(oa_dr_t *dr, const oa_dr_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_dr_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_dr_check_config(const oa_dr_config_t *cfg, oa_init_error_t *why);
#endif

/* An accepted epoch; distance_at_obs_m is the INS distance at its obs_tick. OA_ERR_EMPTY
 * (nothing changed) without a valid position. */
oa_err_t oa_dr_fix(oa_dr_t *dr, const oa_gps_obs_t *obs, oa_q32_t distance_at_obs_m, oa_q32_t distance_sigma_m);

/* Advance to the current INS distance. OA_ERR_EMPTY before the first fix or course. */
oa_err_t oa_dr_update(oa_dr_t *dr, oa_q32_t distance_m, oa_q32_t distance_sigma_m);

/* Course over ground, deg in [0, 360), clockwise from north, of the velocity (east, north)
 * (Q32 m/s): atan2(east, north) by 32 CORDIC steps (error below 2e-6 deg). 0 for a zero
 * vector. Used when an epoch has a PGRMV but no RMC/VTG course (the Garmin set-up). */
oa_q32_t oa_dr_course_deg(oa_q32_t east_mps, oa_q32_t north_mps);

/* sin of an angle in degrees (any value), Q32. Exposed for its test. */
oa_q32_t oa_dr_sin_deg(oa_q32_t deg, uint32_t *flags);

#endif /* OA_DR_H */
