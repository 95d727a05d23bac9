/*
 * oa_gyro.c - decode the pitch-rate gyro's 4-byte record.
 */
#include "oa_gyro.h"

#include <string.h>

void oa_gyro_default_config(oa_gyro_config_t *cfg)
{
    cfg->nrad_per_lsb = 174533; /* 0.01 deg/s */
    cfg->zero_lsb = 0;
}

static oa_err_t check(const oa_gyro_config_t *cfg, oa_init_error_t *why)
{
    OA_CHECK_ABOVE(why, "oa_gyro", cfg, nrad_per_lsb, 0, NULL, OA_INIT_VALUE_INT);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_gyro_check_config(const oa_gyro_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_gyro_init(oa_gyro_t *gyro, const oa_gyro_config_t *cfg)
{
    if (check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    uint32_t flags = 0;
    memset(gyro, 0, sizeof *gyro);
    gyro->cfg = *cfg;
    gyro->rad_per_lsb = oa_q32_from_decimal(cfg->nrad_per_lsb, 9, &flags);
    return flags == 0u ? OA_OK : OA_ERR_INVAL;
}

oa_err_t oa_gyro_decode(oa_gyro_t *gyro, const uint8_t rec[OA_GYRO_RECORD_BYTES], oa_q32_t *rate_rad_s,
                        uint32_t *flags)
{
    if ((uint8_t)(rec[0] ^ rec[1] ^ rec[2]) != rec[3]) {
        gyro->counters.bad_check++;
        return OA_ERR_CHECKSUM;
    }
    if (rec[2] != 0u) {
        gyro->counters.bad_status++;
        return OA_ERR_IO;
    }
    /* two's complement big-endian, assembled without relying on a signed shift */
    uint16_t raw_u = (uint16_t)(((uint16_t)rec[0] << 8) | rec[1]);
    int32_t raw = raw_u >= 0x8000u ? (int32_t)raw_u - 0x10000 : (int32_t)raw_u;
    int64_t counts = (int64_t)raw - gyro->cfg.zero_lsb;
    *rate_rad_s = oa_q32_mul_int(gyro->rad_per_lsb, counts, flags);
    gyro->counters.records++;
    return OA_OK;
}

const oa_gyro_counters_t *oa_gyro_counters(const oa_gyro_t *gyro)
{
    return &gyro->counters;
}
