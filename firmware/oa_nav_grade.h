/*
 * oa_nav_grade.h - the navigator's grade term: g sin(grade), m/s^2 (from oa_grade or the gyro's
 * pitch, set by the app), taken out of every sample before it is integrated.
 */
#ifndef OA_NAV_GRADE_H
#define OA_NAV_GRADE_H

#include <stdint.h>

#include "oa_fix.h"
#include "oa_nav_strategy.h"

/* The grade term's state. */
typedef struct {
    oa_q32_t accel_mps2; /* g sin(grade) taken out of every sample; 0 = off (the thesis') */
} oa_nav_grade_t;

/* A new gravity-along-the-road term (oa_grade: g sin(grade), m/s^2), valid from obs_tick
 * on: subtracted from every later sample, and from the buffered samples since obs_tick
 * (which were integrated with the previous term), whose speeds and distances are then
 * re-integrated, so the LS sums and the INS history see the corrected acceleration. Never
 * called, the navigator is the thesis' (term 0). obs_tick outside the buffer or after now
 * only sets the term for later samples. */
void oa_nav_grade(oa_nav_t *nav, oa_q32_t grade_accel_mps2, uint32_t obs_tick);

#endif /* OA_NAV_GRADE_H */
