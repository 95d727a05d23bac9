/*
 * oa_accel.c - ADC code to acceleration for the analog accelerometer.
 */
#include "oa_accel.h"

void oa_accel_default_config(oa_accel_config_t *cfg)
{
    cfg->adc_bits = 12;
    cfg->vref_uv = 5000000;
    cfg->zero_g_uv = 2500000;
    cfg->asf_umps2_per_v = OA_ASF_UMPS2_PER_V;
}

static oa_err_t check(const oa_accel_config_t *cfg, oa_init_error_t *why)
{
    OA_CHECK_MIN(why, "oa_accel", cfg, adc_bits, 8u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_accel", cfg, adc_bits, 16u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_ABOVE(why, "oa_accel", cfg, vref_uv, 0, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_ABOVE(why, "oa_accel", cfg, asf_umps2_per_v, 0, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_accel", cfg, zero_g_uv, 0, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_accel", cfg, zero_g_uv, cfg->vref_uv, "vref_uv", OA_INIT_VALUE_INT);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_accel_check_config(const oa_accel_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_accel_init(oa_accel_t *acc, const oa_accel_config_t *cfg)
{
    if (check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    uint32_t flags = 0;
    acc->adc_bits = cfg->adc_bits;
    acc->code_max = (uint16_t)((1u << cfg->adc_bits) - 1u);
    acc->vref_q32 = oa_q32_from_decimal(cfg->vref_uv, 6, &flags);
    acc->zero_g_q32 = oa_q32_from_decimal(cfg->zero_g_uv, 6, &flags);
    acc->asf_q32 = oa_q32_from_decimal(cfg->asf_umps2_per_v, 6, &flags);
    return flags == 0 ? OA_OK : OA_ERR_RANGE;
}

oa_q32_t oa_accel_volts(const oa_accel_t *acc, uint16_t code, uint32_t *flags)
{
    if (code > acc->code_max) {
        code = acc->code_max;
        if (flags != 0) {
            *flags |= OA_FIX_SATURATED;
        }
    }
    /* vref * code / 2^bits: exact for a dyadic vref (5 V / 4096 is), rounded otherwise */
    return oa_i128_shr_round(oa_i128_mul64(acc->vref_q32, code), acc->adc_bits, flags);
}

oa_q32_t oa_accel_mps2(const oa_accel_t *acc, uint16_t code, uint32_t *flags)
{
    oa_q32_t volts = oa_accel_volts(acc, code, flags);
    return oa_q32_mul(acc->asf_q32, oa_q32_sub(volts, acc->zero_g_q32, flags), flags);
}

oa_q32_t oa_accel_asf(const oa_accel_t *acc)
{
    return acc->asf_q32;
}

int oa_accel_at_rail(const oa_accel_t *acc, uint16_t code)
{
    return code == 0u || code >= acc->code_max;
}
