/*
 * oa_sampler.c - ADC record checks and conversion.
 */
#include "oa_sampler.h"

#include <string.h>

static void count_n(uint32_t *counter, uint32_t n)
{
    *counter = UINT32_MAX - *counter < n ? UINT32_MAX : *counter + n;
}

void oa_sampler_default_config(oa_sampler_config_t *cfg)
{
    cfg->part = NULL;
    cfg->to_mps2 = NULL;
    cfg->at_rail = NULL;
    cfg->stuck_samples = OA_SAMPLER_STUCK_SAMPLES;
}

static oa_err_t check(const oa_sampler_config_t *cfg, oa_init_error_t *why)
{
    if (cfg->to_mps2 == NULL) {
        OA_REFUSE(why, "oa_sampler", "to_mps2", "missing", NULL, 0, 0, OA_INIT_VALUE_NONE);
    }
    if (cfg->at_rail == NULL) {
        OA_REFUSE(why, "oa_sampler", "at_rail", "missing", NULL, 0, 0, OA_INIT_VALUE_NONE);
    }
    OA_CHECK_MIN(why, "oa_sampler", cfg, stuck_samples, 1u, NULL, OA_INIT_VALUE_INT);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_sampler_check_config(const oa_sampler_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_sampler_init(oa_sampler_t *sampler, const oa_sampler_config_t *cfg)
{
    if (sampler == NULL || cfg == NULL || check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(sampler, 0, sizeof *sampler);
    sampler->part = cfg->part;
    sampler->to_mps2 = cfg->to_mps2;
    sampler->at_rail = cfg->at_rail;
    sampler->stuck_samples = cfg->stuck_samples;
    return OA_OK;
}

oa_err_t oa_sampler_take(oa_sampler_t *s, const oa_adc_record_t *rec, oa_sample_t *out)
{
    uint32_t missing = 0;
    if (s->started) {
        uint32_t ahead = rec->index - s->next_index; /* modulo 2^32 */
        if (ahead >= (UINT32_C(1) << 31)) {
            count_n(&s->counters.duplicates, 1);
            return OA_ERR_RANGE;
        }
        missing = ahead;
    }
    s->started = true;
    s->next_index = rec->index + 1u;

    uint32_t fix_flags = 0;
    memset(out, 0, sizeof *out);
    out->index = rec->index;
    out->code = rec->code;
    out->accel_mps2 = s->to_mps2(s->part, rec->code, &fix_flags);
    if (missing != 0u) {
        out->flags |= OA_SAMPLE_GAP;
        out->missing = missing;
        count_n(&s->counters.gaps, 1);
        count_n(&s->counters.missing, missing);
    }
    if (s->at_rail(s->part, rec->code) != 0) {
        out->flags |= OA_SAMPLE_AT_RAIL;
        count_n(&s->counters.rail, 1);
        if (s->rail_run < UINT16_MAX) {
            s->rail_run++;
        }
        if (s->rail_run >= s->stuck_samples) {
            out->flags |= OA_SAMPLE_STUCK;
            if (s->rail_run == s->stuck_samples) {
                count_n(&s->counters.stuck, 1);
            }
        }
    } else {
        s->rail_run = 0;
    }
    if (fix_flags != 0u) {
        out->flags |= OA_SAMPLE_SATURATED;
    }
    count_n(&s->counters.samples, 1);
    return OA_OK;
}

const oa_sampler_counters_t *oa_sampler_counters(const oa_sampler_t *sampler)
{
    return &sampler->counters;
}
