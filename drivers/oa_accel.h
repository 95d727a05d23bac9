/*
 * oa_accel.h - the analog single-axis accelerometer (Jewell-type) behind a unipolar ADC.
 *
 * Code -> volts -> m/s^2: volts = code * vref / 2^bits; accel = Asf * (volts - zero_g).
 * The thesis part: 2.5 V/g, i.e. Asf = 3.92 m/s^2 per volt; its bias (< 0.010 g) is what
 * the estimator learns, so zero_g is the nominal 2.5 V, not a calibration.
 */
#ifndef OA_ACCEL_H
#define OA_ACCEL_H

#include <stdint.h>

#include "oa_err.h"
#include "oa_config.h"
#include "oa_fix.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Accelerometer scale factor Asf, micro-(m/s^2 per volt): 3.92 m/s^2/V (2.5 V/g). */
#ifndef OA_ASF_UMPS2_PER_V
#define OA_ASF_UMPS2_PER_V 3920000
#endif

/* Part and ADC parameters, in integer micro-units so a config file needs no float. */
typedef struct {
    uint8_t adc_bits;          /* ADC resolution, 8..16 (DAQCard-500 and STM32 ADC: 12) */
    int32_t vref_uv;           /* ADC full scale, microvolts (default 5 000 000) */
    int32_t zero_g_uv;         /* sensor output at 0 g, microvolts (default 2 500 000) */
    int32_t asf_umps2_per_v;   /* scale factor, micro-(m/s^2)/V (default 3 920 000) */
} oa_accel_config_t;

/* The converter: caller-owned, filled by oa_accel_init. */
typedef struct {
    uint8_t adc_bits;
    uint16_t code_max;
    oa_q32_t vref_q32;
    oa_q32_t zero_g_q32;
    oa_q32_t asf_q32;
} oa_accel_t;

/* Fill cfg with the thesis part's defaults (12 bits, 5 V, 2.5 V at 0 g, 3.92 m/s^2/V). */
void oa_accel_default_config(oa_accel_config_t *cfg);

/* Check cfg and prepare acc. OA_ERR_INVAL for bits outside 8..16 or a non-positive vref/Asf. */
oa_err_t oa_accel_init(oa_accel_t *acc, const oa_accel_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_accel_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_accel_check_config(const oa_accel_config_t *cfg, oa_init_error_t *why);
#endif

/* Volts for an ADC code (codes above full scale saturate to full scale and flag). */
oa_q32_t oa_accel_volts(const oa_accel_t *acc, uint16_t code, uint32_t *flags);

/* Measured acceleration, m/s^2 (bias included: that is the estimator's job). */
oa_q32_t oa_accel_mps2(const oa_accel_t *acc, uint16_t code, uint32_t *flags);

/* The scale factor Asf in Q32 (m/s^2 per volt). */
oa_q32_t oa_accel_asf(const oa_accel_t *acc);

/* true when code is at either rail (0 or full scale): a stuck or clipped sensor. */
int oa_accel_at_rail(const oa_accel_t *acc, uint16_t code);

#endif /* OA_ACCEL_H */
