/*
 * oa_grade.h - road grade from GPS, so the bias state learns the sensor and not the hill.
 *
 * On a road the along-track accelerometer measures a + g sin(grade) + bias: a climb of 3
 * degrees reads as 0.51 m/s^2 of "bias" that changes with every hill. While GPS is up this
 * module estimates sin(grade) = vertical velocity / 3-D speed from each epoch, either from
 * PGRMV's up velocity or, where the receiver gives none, from the rate of GGA altitude
 * between consecutive epochs; a first-order smoother (gain 2^-smoothing_shift per epoch)
 * takes out the receiver's vertical noise. The navigator subtracts g sin(grade) from every
 * sample (oa_nav_grade). Without an epoch (a GPS outage) the last grade is held.
 * Below min_speed_mps the ratio is meaningless (a car at rest has no course to climb along)
 * and the grade is held too, counted as held_slow.
 */
#ifndef OA_GRADE_H
#define OA_GRADE_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_align.h"
#include "oa_config.h"
#include "oa_err.h"
#include "oa_fix.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Road grade from GPS: the smoother's shift (gain 2^-shift per epoch), the 3-D speed below
 * which the grade is held (mm/s), the steepest plausible grade as sin x 1000, and the longest
 * epoch gap for an altitude rate. */
#ifndef OA_GRADE_SMOOTHING_SHIFT
#define OA_GRADE_SMOOTHING_SHIFT 2
#endif
#ifndef OA_GRADE_MIN_SPEED_MMPS
#define OA_GRADE_MIN_SPEED_MMPS 2000
#endif
#ifndef OA_GRADE_MAX_SIN_PERMILLE
#define OA_GRADE_MAX_SIN_PERMILLE 300
#endif
#ifndef OA_GRADE_MAX_ALT_GAP_MS
#define OA_GRADE_MAX_ALT_GAP_MS 2500
#endif

/* Where the vertical velocity comes from. */
typedef enum {
    OA_GRADE_OFF,      /* no grade removal (the thesis' path) */
    OA_GRADE_AUTO,     /* PGRMV up where the epoch has it, else the GGA altitude rate */
    OA_GRADE_VEL_UP,   /* PGRMV up only */
    OA_GRADE_ALTITUDE  /* GGA altitude rate only (receivers whose PGRMV up is not real) */
} oa_grade_source_t;

/* Settings. */
typedef struct {
    oa_grade_source_t source;
    uint8_t smoothing_shift;  /* smoother gain 2^-shift per epoch, 0..6 (0: the raw value) */
    oa_q32_t min_speed_mps;   /* below this 3-D speed the grade is held */
    oa_q32_t max_sin;         /* |sin(grade)| above this is a bad epoch: rejected, counted */
    uint32_t max_alt_gap_ms;  /* altitude rate only across epochs at most this far apart */
} oa_grade_config_t;

/* Counters since init. */
typedef struct {
    uint32_t updates;         /* epochs that moved the grade */
    uint32_t held_slow;       /* epochs below min_speed_mps */
    uint32_t rejected_steep;  /* epochs whose |sin| passed max_sin */
    uint32_t no_vertical;     /* epochs with no usable vertical velocity */
} oa_grade_counters_t;

/* The estimator: caller-owned, filled by oa_grade_init. */
typedef struct {
    oa_grade_config_t cfg;
    oa_q32_t sin_grade;       /* smoothed sin(grade), positive uphill */
#if OA_WITH_VKF_PITCH
    oa_q32_t sin_epoch;       /* the last good epoch's own sin(grade), unsmoothed */
    oa_q32_t speed_epoch_mps; /* ... its 3-D speed */
    bool epoch_from_alt;      /* ... from the GGA altitude rate (else PGRMV up) */
#endif
    bool have_grade;
    bool have_alt;            /* last_alt_m / last_utc_ms valid */
    oa_q32_t last_alt_m;
    uint32_t last_utc_ms;
    uint32_t flags;           /* OA_FIX_* raised here */
    oa_grade_counters_t counters;
} oa_grade_t;

/* Off; smoothing 1/4 per epoch; 2 m/s; |sin| <= 0.3 (17 deg); altitude gap 2.5 s. */
void oa_grade_default_config(oa_grade_config_t *cfg);

/* Check cfg and reset (grade 0). OA_ERR_INVAL: unknown source, shift > 6, min speed or
 * max_sin not positive, max_sin above 1. */
oa_err_t oa_grade_init(oa_grade_t *grade, const oa_grade_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_grade_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_grade_check_config(const oa_grade_config_t *cfg, oa_init_error_t *why);
#endif

/* One GPS epoch with a valid fix. OA_OK when the grade moved; OA_ERR_EMPTY when it was
 * held (too slow, no vertical velocity: counted); OA_ERR_RANGE for an implausible grade
 * (counted, held). speed_mps is the horizontal speed. */
oa_err_t oa_grade_epoch(oa_grade_t *grade, const oa_gps_obs_t *obs);

/* The current sin(grade) (0 until the first update). */
oa_q32_t oa_grade_sin(const oa_grade_t *grade);

/* g sin(grade), m/s^2: what gravity adds to the along-track accelerometer. */
oa_q32_t oa_grade_accel_mps2(const oa_grade_t *grade, uint32_t *flags);

/* The last good epoch's own sin(grade) (not smoothed: a filter that weighs it wants each
 * epoch's noise independent), its 3-D speed and whether it came from the altitude rate. */
#if OA_WITH_VKF_PITCH
void oa_grade_epoch_measure(const oa_grade_t *grade, oa_q32_t *sin_grade, oa_q32_t *speed_mps, bool *from_alt);
#endif

/* The 3-D speed of an epoch, sqrt(horizontal^2 + up^2), when the epoch has PGRMV up and the
 * source uses it; otherwise the horizontal speed. The navigator integrates along the road. */
oa_q32_t oa_grade_speed_3d(const oa_grade_t *grade, const oa_gps_obs_t *obs, uint32_t *flags);

/* "off", "auto", "up", "alt"; "?" if unknown. */
const char *oa_grade_source_name(oa_grade_source_t s);

/* The source of a name as above; OA_ERR_INVAL (and *out untouched) if unknown. */
oa_err_t oa_grade_source_from_name(const char *name, oa_grade_source_t *out);

/* The counters. */
const oa_grade_counters_t *oa_grade_counters(const oa_grade_t *grade);

#endif /* OA_GRADE_H */
