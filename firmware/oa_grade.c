/*
 * oa_grade.c - sin(grade) from GPS vertical velocity (or altitude rate) over 3-D speed.
 */
#include "oa_grade.h"

#include <string.h>

static const char *const source_names[] = {"off", "auto", "up", "alt"};
#define SOURCE_COUNT 4u
#define MS_PER_DAY 86400000u

void oa_grade_default_config(oa_grade_config_t *cfg)
{
    uint32_t flags = 0;
    cfg->source = OA_GRADE_OFF;
    cfg->smoothing_shift = OA_GRADE_SMOOTHING_SHIFT;
    cfg->min_speed_mps = oa_q32_from_decimal(OA_GRADE_MIN_SPEED_MMPS, 3, &flags);
    cfg->max_sin = oa_q32_from_decimal(OA_GRADE_MAX_SIN_PERMILLE, 3, &flags);
    cfg->max_alt_gap_ms = OA_GRADE_MAX_ALT_GAP_MS;
}

static oa_err_t check(const oa_grade_config_t *cfg, oa_init_error_t *why)
{
    if ((unsigned)cfg->source >= SOURCE_COUNT) {
        OA_REFUSE(why, "oa_grade", "source", "not below", "the source count", (unsigned)cfg->source, SOURCE_COUNT,
                  OA_INIT_VALUE_INT);
    }
    OA_CHECK_MAX(why, "oa_grade", cfg, smoothing_shift, 6u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_ABOVE(why, "oa_grade", cfg, min_speed_mps, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_grade", cfg, max_sin, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_grade", cfg, max_sin, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_grade_check_config(const oa_grade_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_grade_init(oa_grade_t *grade, const oa_grade_config_t *cfg)
{
    if (check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(grade, 0, sizeof *grade);
    grade->cfg = *cfg;
    return OA_OK;
}

/* The epoch's vertical velocity, m/s, by the configured source; false if it has none.
 * The altitude is remembered whatever the source, so a switch finds a fresh pair. */
static bool vertical_velocity(oa_grade_t *grade, const oa_gps_obs_t *obs, oa_q32_t *vel_up, bool *from_alt)
{
    bool have = false;
    *from_alt = false;
    const bool use_up = grade->cfg.source == OA_GRADE_AUTO || grade->cfg.source == OA_GRADE_VEL_UP;
    const bool use_alt = grade->cfg.source == OA_GRADE_ALTITUDE ||
                         (grade->cfg.source == OA_GRADE_AUTO && (obs->have & OA_OBS_HAVE_VEL_UP) == 0u);
    if (use_up && (obs->have & OA_OBS_HAVE_VEL_UP) != 0u) {
        *vel_up = obs->vel_up_mps;
        have = true;
    }
    if ((obs->have & OA_OBS_HAVE_ALT) != 0u && obs->utc_ms < MS_PER_DAY) {
        if (use_alt && grade->have_alt) {
            /* the 24 h clock: a gap through midnight is still a small forward step */
            uint32_t gap_ms = (obs->utc_ms + MS_PER_DAY - grade->last_utc_ms) % MS_PER_DAY;
            if (gap_ms > 0u && gap_ms <= grade->cfg.max_alt_gap_ms) {
                oa_q32_t climb = oa_q32_sub(obs->alt_m, grade->last_alt_m, &grade->flags);
                *vel_up = oa_q32_div_int(oa_q32_mul_int(climb, 1000, &grade->flags), (int64_t)gap_ms, &grade->flags);
                have = true;
                *from_alt = true;
            }
        }
        grade->last_alt_m = obs->alt_m;
        grade->last_utc_ms = obs->utc_ms;
        grade->have_alt = true;
    }
    return have;
}

oa_err_t oa_grade_epoch(oa_grade_t *grade, const oa_gps_obs_t *obs)
{
    if (grade->cfg.source == OA_GRADE_OFF) {
        return OA_ERR_EMPTY;
    }
    oa_q32_t vel_up = 0;
    bool from_alt = false;
    if (!vertical_velocity(grade, obs, &vel_up, &from_alt) || (obs->have & OA_OBS_HAVE_SPEED) == 0u) {
        grade->counters.no_vertical++;
        return OA_ERR_EMPTY;
    }
    /* 3-D speed: the vertical velocity is part of the motion along the road */
    oa_q32_t h = obs->speed_mps;
    oa_q32_t speed_sq = oa_q32_add(oa_q32_mul(h, h, &grade->flags), oa_q32_mul(vel_up, vel_up, &grade->flags),
                                   &grade->flags);
    oa_q32_t speed = oa_q32_sqrt(speed_sq, &grade->flags);
    if (speed < grade->cfg.min_speed_mps) {
        grade->counters.held_slow++;
        return OA_ERR_EMPTY;
    }
    oa_q32_t sin_now = oa_q32_div(vel_up, speed, &grade->flags);
    if (oa_q32_abs(sin_now) > grade->cfg.max_sin) {
        grade->counters.rejected_steep++;
        return OA_ERR_RANGE;
    }
    if (!grade->have_grade) {
        grade->sin_grade = sin_now; /* the first grade starts the smoother, not zero */
        grade->have_grade = true;
    } else {
        /* a bounded difference (|sin| <= 1) scaled down: no overflow */
        oa_q32_t step = oa_q32_sub(sin_now, grade->sin_grade, &grade->flags);
        grade->sin_grade = oa_q32_add(grade->sin_grade,
                                      oa_q32_div_int(step, (int64_t)1 << grade->cfg.smoothing_shift, &grade->flags),
                                      &grade->flags);
    }
#if OA_WITH_VKF_PITCH
    grade->sin_epoch = sin_now;
    grade->speed_epoch_mps = speed;
    grade->epoch_from_alt = from_alt;
#else
    (void)from_alt;
#endif
    grade->counters.updates++;
    return OA_OK;
}

#if OA_WITH_VKF_PITCH
void oa_grade_epoch_measure(const oa_grade_t *grade, oa_q32_t *sin_grade, oa_q32_t *speed_mps, bool *from_alt)
{
    *sin_grade = grade->sin_epoch;
    *speed_mps = grade->speed_epoch_mps;
    *from_alt = grade->epoch_from_alt;
}
#endif

oa_q32_t oa_grade_sin(const oa_grade_t *grade)
{
    return grade->sin_grade;
}

oa_q32_t oa_grade_accel_mps2(const oa_grade_t *grade, uint32_t *flags)
{
    oa_q32_t g = oa_q32_from_decimal(OA_GRAVITY_UMPS2, 6, flags);
    return oa_q32_mul(g, grade->sin_grade, flags);
}

oa_q32_t oa_grade_speed_3d(const oa_grade_t *grade, const oa_gps_obs_t *obs, uint32_t *flags)
{
    const bool use_up = grade->cfg.source == OA_GRADE_AUTO || grade->cfg.source == OA_GRADE_VEL_UP;
    if (!use_up || (obs->have & OA_OBS_HAVE_VEL_UP) == 0u) {
        return obs->speed_mps;
    }
    oa_q32_t sq = oa_q32_add(oa_q32_mul(obs->speed_mps, obs->speed_mps, flags),
                             oa_q32_mul(obs->vel_up_mps, obs->vel_up_mps, flags), flags);
    return oa_q32_sqrt(sq, flags);
}

const char *oa_grade_source_name(oa_grade_source_t s)
{
    return (unsigned)s < SOURCE_COUNT ? source_names[s] : "?";
}

oa_err_t oa_grade_source_from_name(const char *name, oa_grade_source_t *out)
{
    if (name == NULL) {
        return OA_ERR_INVAL;
    }
    for (unsigned i = 0; i < SOURCE_COUNT; i++) {
        if (strcmp(name, source_names[i]) == 0) {
            *out = (oa_grade_source_t)i;
            return OA_OK;
        }
    }
    return OA_ERR_INVAL;
}

const oa_grade_counters_t *oa_grade_counters(const oa_grade_t *grade)
{
    return &grade->counters;
}
