/*
 * oa_sampler.h - ADC records from the ISR ring to checked accelerations.
 *
 * The ADC interrupt pushes {code, index} into an oa_ring; index is the ISR's own sample
 * counter, so the main loop can tell what the ring or the ADC lost. For each record popped:
 *   - index == expected: a normal sample;
 *   - index ahead of expected: `gap` samples are missing (counted in gaps / missing); the
 *     sample is still returned, with OA_SAMPLE_GAP and the count, so the caller can hold
 *     the last sample over the gap or flag the solution;
 *   - index at or behind the last one: a duplicate (or a stale replay): dropped, counted.
 * Indices run free modulo 2^32 (a difference below 2^31 is "ahead"). The code goes through
 * the part's converter (drivers/oa_accel on this board) to m/s^2 Q32, bias included; a code
 * at either rail is flagged OA_SAMPLE_AT_RAIL, and after stuck_samples consecutive rail
 * codes OA_SAMPLE_STUCK. firmware/ knows no part, so the converter comes in as two
 * callbacks; for drivers/oa_accel they are (the app's three-line adapters):
 *     static oa_q32_t to_mps2(const void *acc, uint16_t code, uint32_t *flags)
 *     { return oa_accel_mps2((const oa_accel_t *)acc, code, flags); }
 *     static int at_rail(const void *acc, uint16_t code)
 *     { return oa_accel_at_rail((const oa_accel_t *)acc, code); }
 */
#ifndef OA_SAMPLER_H
#define OA_SAMPLER_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_fix.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Consecutive ADC codes at a rail (0 or full scale) before the sampler calls the sensor stuck. */
#ifndef OA_SAMPLER_STUCK_SAMPLES
#define OA_SAMPLER_STUCK_SAMPLES 10
#endif

/* What the ADC ISR pushes into the ring (the ring's element). */
typedef struct {
    uint16_t code;  /* raw ADC code */
    uint32_t index; /* the ISR's sample counter, +1 per conversion */
} oa_adc_record_t;

/* Bits of oa_sample_t.flags. */
enum {
    OA_SAMPLE_GAP = 1u << 0,       /* samples were missing before this one (see missing) */
    OA_SAMPLE_AT_RAIL = 1u << 1,   /* code 0 or full scale: clipped or stuck */
    OA_SAMPLE_STUCK = 1u << 2,     /* at a rail for stuck_samples in a row */
    OA_SAMPLE_SATURATED = 1u << 3  /* the conversion saturated (OA_FIX_* raised) */
};

/* One accepted sample. */
typedef struct {
    uint32_t index;       /* the record's index */
    oa_q32_t accel_mps2;  /* measured acceleration, m/s^2 (bias included) */
    uint32_t missing;     /* samples lost just before this one (0 unless OA_SAMPLE_GAP) */
    uint16_t code;        /* the raw code, for logs */
    uint8_t flags;        /* OA_SAMPLE_* */
} oa_sample_t;

/* Policy. */
typedef struct {
    const void *part;         /* the converter's state (an oa_accel_t), caller-owned */
    oa_q32_t (*to_mps2)(const void *part, uint16_t code, uint32_t *flags); /* code -> m/s^2 */
    int (*at_rail)(const void *part, uint16_t code); /* nonzero at 0 or full scale */
    uint16_t stuck_samples;   /* rail codes in a row that make "stuck" (default OA_SAMPLER_STUCK_SAMPLES), >= 1 */
} oa_sampler_config_t;

/* Counters since init. */
typedef struct {
    uint32_t samples;     /* accepted */
    uint32_t gaps;        /* gap events */
    uint32_t missing;     /* samples lost in gaps, total (saturates) */
    uint32_t duplicates;  /* records dropped: index not ahead of the last */
    uint32_t rail;        /* accepted samples at a rail */
    uint32_t stuck;       /* times the rail run reached stuck_samples */
} oa_sampler_counters_t;

/* The sampler: caller-owned, filled by oa_sampler_init. Fields are private. */
typedef struct {
    const void *part;
    oa_q32_t (*to_mps2)(const void *part, uint16_t code, uint32_t *flags);
    int (*at_rail)(const void *part, uint16_t code);
    uint16_t stuck_samples;
    uint16_t rail_run;
    bool started;
    uint32_t next_index;
    oa_sampler_counters_t counters;
} oa_sampler_t;

/* Defaults: no converter (part and callbacks must be set), stuck_samples OA_SAMPLER_STUCK_SAMPLES. */
void oa_sampler_default_config(oa_sampler_config_t *cfg);

/* Check cfg and reset. OA_ERR_INVAL: a NULL callback or stuck_samples 0. */
oa_err_t oa_sampler_init(oa_sampler_t *sampler, const oa_sampler_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_sampler_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_sampler_check_config(const oa_sampler_config_t *cfg, oa_init_error_t *why);
#endif

/* Take one record. OA_OK with *out filled (flags say gap / rail / stuck); OA_ERR_RANGE for a
 * duplicate or stale index: dropped, counted, *out untouched. The first record sets the
 * expected index. */
oa_err_t oa_sampler_take(oa_sampler_t *sampler, const oa_adc_record_t *rec, oa_sample_t *out);

/* The counters. */
const oa_sampler_counters_t *oa_sampler_counters(const oa_sampler_t *sampler);

#endif /* OA_SAMPLER_H */
