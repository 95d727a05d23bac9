/*
 * oa_dr.c - dead-reckoned latitude/longitude from the last fix, course and INS distance.
 */
#include "oa_dr.h"

#include <string.h>

void oa_dr_default_config(oa_dr_config_t *cfg)
{
    cfg->fix_sigma_m = OA_Q32_FROM_INT(3);
    cfg->course_sigma_deg = OA_Q32_ONE;
    cfg->min_course_speed_mps = OA_Q32_FROM_INT(2);
}

static oa_err_t check(const oa_dr_config_t *cfg, oa_init_error_t *why)
{
    OA_CHECK_ABOVE(why, "oa_dr", cfg, fix_sigma_m, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_dr", cfg, course_sigma_deg, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_dr", cfg, min_course_speed_mps, 0, NULL, OA_INIT_VALUE_Q32);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_dr_check_config(const oa_dr_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_dr_init(oa_dr_t *dr, const oa_dr_config_t *cfg)
{
    if (check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(dr, 0, sizeof *dr);
    dr->cfg = *cfg;
    return OA_OK;
}

oa_q32_t oa_dr_sin_deg(oa_q32_t deg, uint32_t *flags)
{
    /* reduce to (-180, 180] in degrees (exact), then to [-90, 90] by sin(180 - x) = sin(x) */
    const oa_q32_t full = OA_Q32_FROM_INT(360), half = OA_Q32_FROM_INT(180), quarter = OA_Q32_FROM_INT(90);
    oa_q32_t d = deg % full;
    if (d > half) {
        d -= full;
    } else if (d <= -half) {
        d += full;
    }
    if (d > quarter) {
        d = half - d;
    } else if (d < -quarter) {
        d = -half - d;
    }
    oa_q32_t x = oa_q32_mul(d, oa_q32_from_decimal(17453292520LL, 12, flags), flags); /* rad */
    oa_q32_t x2 = oa_q32_mul(x, x, flags);
    /* x (1 - x^2/6 (1 - x^2/20 (1 - x^2/42 (1 - x^2/72)))), Horner */
    oa_q32_t t = oa_q32_sub(OA_Q32_ONE, oa_q32_div_int(x2, 72, flags), flags);
    t = oa_q32_sub(OA_Q32_ONE, oa_q32_div_int(oa_q32_mul(x2, t, flags), 42, flags), flags);
    t = oa_q32_sub(OA_Q32_ONE, oa_q32_div_int(oa_q32_mul(x2, t, flags), 20, flags), flags);
    t = oa_q32_sub(OA_Q32_ONE, oa_q32_div_int(oa_q32_mul(x2, t, flags), 6, flags), flags);
    return oa_q32_mul(x, t, flags);
}

/* atan(2^-i) in Q32 degrees, i = 0..31 */
static const int64_t cordic_atan_deg[32] = {
    193273528320LL, 114096026022LL, 60285206653LL, 30601712202LL, 15360239180LL, 7687607525LL, 3844741810LL,
    1922488225LL, 961258780LL, 480631223LL, 240315841LL, 120157949LL, 60078978LL, 30039490LL, 15019745LL,
    7509872LL, 3754936LL, 1877468LL, 938734LL, 469367LL, 234684LL, 117342LL, 58671LL, 29335LL, 14668LL,
    7334LL, 3667LL, 1833LL, 917LL, 458LL, 229LL, 115LL};

oa_q32_t oa_dr_course_deg(oa_q32_t east_mps, oa_q32_t north_mps)
{
    int64_t x = north_mps, y = east_mps, z = 0;
    if (x == 0 && y == 0) {
        return 0;
    }
    /* |Q32| < 2^63; halve once so the negation and the CORDIC gain (1.65) cannot overflow,
     * then scale up while both stay below 2^60 for the resolution of small speeds */
    x /= 2;
    y /= 2;
    for (unsigned i = 0; i < 62u && x < ((int64_t)1 << 59) && x > -((int64_t)1 << 59) && y < ((int64_t)1 << 59) &&
                         y > -((int64_t)1 << 59);
         i++) {
        x *= 2;
        y *= 2;
    }
    if (x < 0) { /* the left half-plane: rotate by 180 deg first */
        x = -x;
        y = -y;
        z = OA_Q32_FROM_INT(180);
    }
    for (unsigned i = 0; i < 32u; i++) {
        int64_t xs = x >> i, ys = y >> i;
        if (y > 0) {
            x += ys;
            y -= xs;
            z += cordic_atan_deg[i];
        } else {
            x -= ys;
            y += xs;
            z -= cordic_atan_deg[i];
        }
    }
    if (z < 0) {
        z += OA_Q32_FROM_INT(360);
    }
    if (z >= OA_Q32_FROM_INT(360)) {
        z -= OA_Q32_FROM_INT(360);
    }
    return z;
}

oa_err_t oa_dr_fix(oa_dr_t *dr, const oa_gps_obs_t *obs, oa_q32_t distance_at_obs_m, oa_q32_t distance_sigma_m)
{
    if (obs->fix_valid == 0u || (obs->have & OA_OBS_HAVE_POS) == 0u) {
        return OA_ERR_EMPTY;
    }
    dr->fix_lat_ndeg = obs->lat_ndeg;
    dr->fix_lon_ndeg = obs->lon_ndeg;
    dr->fix_distance_m = distance_at_obs_m;
    dr->fix_distance_sigma_m = distance_sigma_m;
    dr->lat_ndeg = obs->lat_ndeg;
    dr->lon_ndeg = obs->lon_ndeg;
    dr->sigma_m = dr->cfg.fix_sigma_m;
    dr->have_fix = true;
    if ((obs->have & OA_OBS_HAVE_COURSE) != 0u && (obs->have & OA_OBS_HAVE_SPEED) != 0u &&
        obs->speed_mps >= dr->cfg.min_course_speed_mps) {
        dr->course_deg = obs->course_deg;
        dr->have_course = true;
    } else if ((obs->have & OA_OBS_HAVE_VEL_EN) != 0u && (obs->have & OA_OBS_HAVE_SPEED) != 0u &&
               obs->speed_mps >= dr->cfg.min_course_speed_mps) {
        dr->course_deg = oa_dr_course_deg(obs->vel_east_mps, obs->vel_north_mps);
        dr->have_course = true;
    }
    dr->fixes++;
    return OA_OK;
}

oa_err_t oa_dr_update(oa_dr_t *dr, oa_q32_t distance_m, oa_q32_t distance_sigma_m)
{
    if (!dr->have_fix || !dr->have_course) {
        return OA_ERR_EMPTY;
    }
    uint32_t *fl = &dr->flags;
    oa_q32_t along = oa_q32_sub(distance_m, dr->fix_distance_m, fl);
    oa_q32_t sin_c = oa_dr_sin_deg(dr->course_deg, fl);
    oa_q32_t cos_c = oa_dr_sin_deg(oa_q32_add(dr->course_deg, OA_Q32_FROM_INT(90), fl), fl);
    oa_q32_t north = oa_q32_mul(along, cos_c, fl);
    oa_q32_t east = oa_q32_mul(along, sin_c, fl);
    oa_q32_t lat_deg = oa_q32_from_decimal(dr->fix_lat_ndeg, 9, fl);
    oa_q32_t cos_lat = oa_dr_sin_deg(oa_q32_add(lat_deg, OA_Q32_FROM_INT(90), fl), fl);
    /* ndeg per m: 1e9 / 111132 = 8998.308318 north, 1e9 / 111320 = 8983.111749 / cos(lat) east */
    oa_q32_t k_lat = oa_q32_from_decimal(8998308318LL, 6, fl);
    oa_q32_t k_lon = oa_q32_div(oa_q32_from_decimal(8983111749LL, 6, fl), cos_lat, fl);
    dr->lat_ndeg = dr->fix_lat_ndeg + oa_q32_to_decimal(oa_q32_mul(north, k_lat, fl), 0, fl);
    dr->lon_ndeg = dr->fix_lon_ndeg + oa_q32_to_decimal(oa_q32_mul(east, k_lon, fl), 0, fl);
    oa_q32_t cross = oa_q32_mul(oa_q32_abs(along),
                                oa_q32_mul(dr->cfg.course_sigma_deg, oa_q32_from_decimal(17453292520LL, 12, fl), fl),
                                fl);
    oa_q32_t ds = oa_q32_sub(distance_sigma_m, dr->fix_distance_sigma_m, fl);
    oa_q32_t var = oa_q32_add(oa_q32_mul(dr->cfg.fix_sigma_m, dr->cfg.fix_sigma_m, fl),
                              oa_q32_mul(ds, ds, fl), fl);
    var = oa_q32_add(var, oa_q32_mul(cross, cross, fl), fl);
    dr->sigma_m = oa_q32_sqrt(var, fl);
    return OA_OK;
}
