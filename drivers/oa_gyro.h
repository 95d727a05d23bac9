/*
 * oa_gyro.h - the pitch-rate gyro (the thesis' Andrew part) as a fixed-length record per
 * accelerometer sample: 4 bytes, int16 big-endian pitch rate in 0.01 deg/s, a status byte
 * (0 = ok), and the XOR of those three bytes (docs/log-format.md, record type G).
 *
 * Decoding gives the rate in rad/s (Q32); a record whose check byte is wrong or whose
 * status is not ok is rejected and counted, never turned into a rate.
 */
#ifndef OA_GYRO_H
#define OA_GYRO_H

#include <stdint.h>

#include "oa_err.h"
#include "oa_fix.h"

#define OA_GYRO_RECORD_BYTES 4

/* Part parameters, integer units. */
typedef struct {
    int32_t nrad_per_lsb;   /* rate of one count, nano-rad/s (0.01 deg/s = 174533) */
    int16_t zero_lsb;       /* count at zero rate (a calibrated offset; default 0) */
} oa_gyro_config_t;

/* Counters since init. */
typedef struct {
    uint32_t records;       /* decoded to a rate */
    uint32_t bad_check;     /* check byte wrong */
    uint32_t bad_status;    /* the part reported a fault */
} oa_gyro_counters_t;

/* The decoder: caller-owned, filled by oa_gyro_init. */
typedef struct {
    oa_gyro_config_t cfg;
    oa_q32_t rad_per_lsb;
    oa_gyro_counters_t counters;
} oa_gyro_t;

/* The thesis part: 0.01 deg/s per count, zero at 0. */
void oa_gyro_default_config(oa_gyro_config_t *cfg);

/* Check cfg (a positive scale) and reset the counters. OA_ERR_INVAL otherwise. */
oa_err_t oa_gyro_init(oa_gyro_t *gyro, const oa_gyro_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_gyro_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_gyro_check_config(const oa_gyro_config_t *cfg, oa_init_error_t *why);
#endif

/* One record -> pitch rate, rad/s, positive nose up. OA_ERR_CHECKSUM (bad_check) or
 * OA_ERR_IO (bad_status) leave *rate untouched. */
oa_err_t oa_gyro_decode(oa_gyro_t *gyro, const uint8_t rec[OA_GYRO_RECORD_BYTES], oa_q32_t *rate_rad_s,
                        uint32_t *flags);

/* The counters. */
const oa_gyro_counters_t *oa_gyro_counters(const oa_gyro_t *gyro);

#endif /* OA_GYRO_H */
