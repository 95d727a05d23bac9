/* Unit tests for oa_sampler: normal samples through drivers/oa_accel, an index gap
 * reported and counted, duplicates dropped and counted, index wrap, rail and stuck. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "oa_accel.h"
#include "oa_sampler.h"

static oa_accel_t accel;
static oa_sampler_t sampler;

static oa_q32_t to_mps2(const void *part, uint16_t code, uint32_t *flags)
{
    return oa_accel_mps2((const oa_accel_t *)part, code, flags);
}

static int at_rail(const void *part, uint16_t code)
{
    return oa_accel_at_rail((const oa_accel_t *)part, code);
}

static int setup(void **state)
{
    (void)state;
    oa_accel_config_t acfg;
    oa_accel_default_config(&acfg);
    if (oa_accel_init(&accel, &acfg) != OA_OK) {
        return -1;
    }
    oa_sampler_config_t cfg;
    oa_sampler_default_config(&cfg);
    assert_int_equal(oa_sampler_init(&sampler, &cfg), OA_ERR_INVAL); /* no converter */
    cfg.part = &accel;
    cfg.to_mps2 = to_mps2;
    cfg.at_rail = at_rail;
    return oa_sampler_init(&sampler, &cfg) == OA_OK ? 0 : -1;
}

static void test_normal_samples(void **state)
{
    setup(state);
    for (uint32_t i = 0; i < 5; i++) {
        oa_adc_record_t rec = {(uint16_t)(2048 + i), 1000 + i};
        oa_sample_t out;
        assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_OK);
        uint32_t flags = 0;
        assert_int_equal(out.accel_mps2, oa_accel_mps2(&accel, rec.code, &flags));
        assert_int_equal(out.index, rec.index);
        assert_int_equal(out.flags, 0);
        assert_int_equal(out.missing, 0);
    }
    assert_int_equal(oa_sampler_counters(&sampler)->samples, 5);
}

static void test_gap_reported(void **state)
{
    setup(state);
    oa_sample_t out;
    oa_adc_record_t rec = {2048, 7};
    assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_OK);
    oa_sampler_counters_t before = *oa_sampler_counters(&sampler);
    rec.index = 10; /* 8 and 9 lost */
    assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_OK);
    assert_true(out.flags & OA_SAMPLE_GAP);
    assert_int_equal(out.missing, 2);
    const oa_sampler_counters_t *c = oa_sampler_counters(&sampler);
    assert_int_equal(c->gaps, before.gaps + 1u);
    assert_int_equal(c->missing, before.missing + 2u);
    assert_int_equal(c->samples, before.samples + 1u);
    assert_int_equal(c->duplicates, before.duplicates);
    rec.index = 11;
    assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_OK);
    assert_int_equal(out.flags, 0);
}

static void test_duplicate_dropped(void **state)
{
    setup(state);
    oa_sample_t out, untouched;
    oa_adc_record_t rec = {2048, 42};
    assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_OK);
    memset(&untouched, 0x77, sizeof untouched);
    out = untouched;
    oa_sampler_t before = sampler;
    assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_ERR_RANGE);
    rec.index = 40; /* stale */
    assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_ERR_RANGE);
    assert_memory_equal(&out, &untouched, sizeof out);
    before.counters.duplicates += 2;
    assert_memory_equal(&sampler, &before, sizeof sampler); /* only the counter moved */
    rec.index = 43;
    assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_OK);
    assert_int_equal(out.flags, 0);
}

static void test_index_wraps(void **state)
{
    setup(state);
    oa_sample_t out;
    oa_adc_record_t rec = {2048, UINT32_MAX};
    assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_OK);
    rec.index = 0;
    assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_OK);
    assert_int_equal(out.flags, 0);
    assert_int_equal(oa_sampler_counters(&sampler)->duplicates, 0);
}

static void test_rail_and_stuck(void **state)
{
    setup(state);
    oa_sample_t out;
    uint32_t idx = 0;
    for (uint32_t i = 0; i < OA_SAMPLER_STUCK_SAMPLES + 2u; i++) {
        oa_adc_record_t rec = {4095, idx++};
        assert_int_equal(oa_sampler_take(&sampler, &rec, &out), OA_OK);
        assert_true(out.flags & OA_SAMPLE_AT_RAIL);
        if (i + 1u >= OA_SAMPLER_STUCK_SAMPLES) {
            assert_true(out.flags & OA_SAMPLE_STUCK);
        } else {
            assert_false(out.flags & OA_SAMPLE_STUCK);
        }
    }
    assert_int_equal(oa_sampler_counters(&sampler)->stuck, 1);
    assert_int_equal(oa_sampler_counters(&sampler)->rail, OA_SAMPLER_STUCK_SAMPLES + 2u);
    oa_adc_record_t mid = {2000, idx++};
    assert_int_equal(oa_sampler_take(&sampler, &mid, &out), OA_OK);
    assert_int_equal(out.flags, 0);
    oa_adc_record_t zero = {0, idx++};
    assert_int_equal(oa_sampler_take(&sampler, &zero, &out), OA_OK);
    assert_int_equal(out.flags, OA_SAMPLE_AT_RAIL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_normal_samples),
        cmocka_unit_test(test_gap_reported),
        cmocka_unit_test(test_duplicate_dropped),
        cmocka_unit_test(test_index_wraps),
        cmocka_unit_test(test_rail_and_stuck),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
