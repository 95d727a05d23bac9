/*
 * oa_solution.h - the navigation solution the core hands to its outputs.
 *
 * Filled by oa_nav (estimator and navigation state) and oa_app (time of day), read by the
 * output encoders (serial sentence, CAN frames) and the host tools. All values Q31.32.
 */
#ifndef OA_SOLUTION_H
#define OA_SOLUTION_H

#include <stdint.h>

#include "oa_fix.h"

/* Status flags: what a consumer must know to trust (or not) the numbers. */
enum {
    OA_STATUS_GPS_VALID = 1u << 0,        /* a GPS velocity was used within the last 2 epochs */
    OA_STATUS_COASTING = 1u << 1,         /* no GPS: speed is dead-reckoned */
    OA_STATUS_BIAS_UNCONVERGED = 1u << 2, /* no bias estimate yet, or its sigma is above the limit */
    OA_STATUS_SATURATED = 1u << 3,        /* a fixed-point value saturated since the last output */
    OA_STATUS_COV_REINIT = 1u << 4,       /* the RLS covariance was re-initialised */
    OA_STATUS_RESET = 1u << 5,            /* speed re-seeded from GPS at the last epoch */
    OA_STATUS_GPS_REJECTED = 1u << 6,     /* the last GPS velocity failed its gate */
    OA_STATUS_INPUT_FAULT = 1u << 7       /* sample gap, rail, or input counters rose */
};

typedef struct {
    uint32_t tick;              /* samples integrated since start (10 Hz) */
    uint32_t utc_ms;            /* UTC time of day of this tick, ms; UINT32_MAX if unknown */
    oa_q32_t speed_mps;         /* corrected along-track speed, m/s */
    oa_q32_t distance_m;        /* along-track distance since start, m */
    oa_q32_t accel_mps2;        /* corrected acceleration of the last sample, m/s^2 */
    oa_q32_t bias_mps2;         /* accelerometer bias estimate, m/s^2 (measured = true + bias) */
    oa_q32_t bias_rate_mps3;    /* bias rate estimate, m/s^3 (0 with the 2-state model) */
    oa_q32_t speed_sigma_mps;   /* 1 sigma of speed, m/s */
    oa_q32_t distance_sigma_m;  /* 1 sigma of distance, m */
    oa_q32_t gps_speed_mps;     /* last GPS speed used, m/s */
    uint32_t resets;            /* speed re-seeds from GPS since start */
    uint32_t epochs;            /* GPS epochs used since start */
    uint32_t status;            /* OA_STATUS_* */
} oa_solution_t;

#endif /* OA_SOLUTION_H */
