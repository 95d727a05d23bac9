/*
 * q32_test.h - Q32 <-> double for the unit tests' figures and synthetic inputs (the tests'
 * arithmetic, not the firmware's: oa_fix has no float on purpose).
 */
#ifndef Q32_TEST_H
#define Q32_TEST_H

#include <math.h>

#include "oa_fix.h"

#define Q32_TEST_ONE 4294967296.0

static inline double q32d(oa_q32_t v)
{
    return (double)v / Q32_TEST_ONE;
}

/* The nearest Q32 of v. */
static inline oa_q32_t q32_of(double v)
{
    return (oa_q32_t)llround(v * Q32_TEST_ONE);
}

#endif /* Q32_TEST_H */
