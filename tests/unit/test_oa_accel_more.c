/* oa_accel: the configuration checks, a code above the converter's range (saturated and
 * clamped, not wrapped), the scale factor accessor, and the rails of a 16-bit part. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "oa_accel.h"

static void test_bad_configs_are_refused(void **state)
{
    (void)state;
    oa_accel_t acc;
    oa_accel_config_t cfg;
    int32_t *fields[] = {&cfg.vref_uv, &cfg.asf_umps2_per_v};
    for (unsigned i = 0; i < 2; i++) {
        oa_accel_default_config(&cfg);
        *fields[i] = 0;
        assert_int_equal(oa_accel_init(&acc, &cfg), OA_ERR_INVAL);
    }
    const uint8_t bad_bits[] = {7, 17};
    for (unsigned i = 0; i < 2; i++) {
        oa_accel_default_config(&cfg);
        cfg.adc_bits = bad_bits[i];
        assert_int_equal(oa_accel_init(&acc, &cfg), OA_ERR_INVAL);
    }
    oa_accel_default_config(&cfg);
    cfg.zero_g_uv = -1;
    assert_int_equal(oa_accel_init(&acc, &cfg), OA_ERR_INVAL);
    cfg.zero_g_uv = cfg.vref_uv + 1;
    assert_int_equal(oa_accel_init(&acc, &cfg), OA_ERR_INVAL);
}

static void test_code_above_range_saturates_to_full_scale(void **state)
{
    (void)state;
    oa_accel_t acc;
    oa_accel_config_t cfg;
    oa_accel_default_config(&cfg);
    assert_int_equal(oa_accel_init(&acc, &cfg), OA_OK);
    uint32_t flags = 0;
    const oa_q32_t top = oa_accel_volts(&acc, 4095, &flags);
    assert_int_equal(flags, 0);
    const oa_q32_t over = oa_accel_volts(&acc, 40000, &flags);
    assert_true(flags & OA_FIX_SATURATED);
    assert_true(over == top);
    /* a NULL flag word is allowed: the value is still clamped */
    assert_true(oa_accel_volts(&acc, 65535, NULL) == top);
    /* the scale factor the part was configured with, 3.92 (m/s^2)/V, in Q31.32 */
    flags = 0;
    assert_true(oa_accel_asf(&acc) == oa_q32_from_decimal(cfg.asf_umps2_per_v, 6, &flags));
}

static void test_sixteen_bit_rails(void **state)
{
    (void)state;
    oa_accel_t acc;
    oa_accel_config_t cfg;
    oa_accel_default_config(&cfg);
    cfg.adc_bits = 16;
    assert_int_equal(oa_accel_init(&acc, &cfg), OA_OK);
    assert_true(oa_accel_at_rail(&acc, 0));
    assert_true(oa_accel_at_rail(&acc, 65535));
    assert_false(oa_accel_at_rail(&acc, 32768));
    assert_false(oa_accel_at_rail(&acc, 4095)); /* full scale of a 12-bit part is mid-range here */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_configs_are_refused),
        cmocka_unit_test(test_code_above_range_saturates_to_full_scale),
        cmocka_unit_test(test_sixteen_bit_rails),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
