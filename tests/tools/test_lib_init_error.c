/* tools.lib_init_error: an init refusal as the CLI prints it (lib_init_error.h), for each kind of
 * detail (an integer with and without the limit's name, a Q31.32, no number), an empty detail,
 * a short buffer; and one straight from oa_app_init_detail. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "lib_init_error.h"
#include "oa_app.h"

static void test_each_kind(void **state)
{
    (void)state;
    char buf[160];
    oa_init_error_t e = {"oa_nav", "window_s", "above", "OA_LS_WINDOW_MAX_S", 25, 20, OA_INIT_VALUE_INT};
    assert_string_equal(oa_init_error_text(&e, buf, sizeof buf), "oa_nav.window_s 25 above OA_LS_WINDOW_MAX_S 20");
    e = (oa_init_error_t){"oa_accel", "adc_bits", "below", NULL, 7, 8, OA_INIT_VALUE_INT};
    assert_string_equal(oa_init_error_text(&e, buf, sizeof buf), "oa_accel.adc_bits 7 below 8");
    e = (oa_init_error_t){"oa_align", "speed_max_mps", "above", NULL, OA_Q32_FROM_INT(2000) + OA_Q32_ONE / 2,
                          OA_Q32_FROM_INT(1000), OA_INIT_VALUE_Q32};
    assert_string_equal(oa_init_error_text(&e, buf, sizeof buf), "oa_align.speed_max_mps 2000.5 above 1000");
    e = (oa_init_error_t){"oa_app", "dr_output", "built out", "OA_WITH_DR 0", 1, 0, OA_INIT_VALUE_NONE};
    assert_string_equal(oa_init_error_text(&e, buf, sizeof buf), "oa_app.dr_output built out (OA_WITH_DR 0)");
    e = (oa_init_error_t){"oa_sampler", "to_mps2", "missing", NULL, 0, 0, OA_INIT_VALUE_NONE};
    assert_string_equal(oa_init_error_text(&e, buf, sizeof buf), "oa_sampler.to_mps2 missing");
    /* a module that refused for a reason its check does not see */
    e = (oa_init_error_t){"oa_rls", NULL, NULL, NULL, OA_ERR_INVAL, 0, OA_INIT_VALUE_NONE};
    assert_string_equal(oa_init_error_text(&e, buf, sizeof buf), "oa_rls.(its init) refused");
    e = (oa_init_error_t){0};
    assert_string_equal(oa_init_error_text(&e, buf, sizeof buf), "no detail");
    assert_string_equal(oa_init_error_text(NULL, buf, sizeof buf), "no detail");
    /* a short buffer: cut, still a string */
    e = (oa_init_error_t){"oa_nav", "window_s", "above", "OA_LS_WINDOW_MAX_S", 25, 20, OA_INIT_VALUE_INT};
    char small[10];
    assert_string_equal(oa_init_error_text(&e, small, sizeof small), "oa_nav.wi");
}

static void test_from_the_core(void **state)
{
    (void)state;
    static oa_app_t app;
    oa_app_config_t cfg;
    oa_init_error_t why;
    char buf[160];
    oa_app_default_config(&cfg);
    cfg.nav.window_s = 0;
    assert_int_equal(oa_app_init_detail(&app, &cfg, &why), OA_ERR_INVAL);
    assert_string_equal(oa_init_error_text(&why, buf, sizeof buf), "oa_nav.window_s 0 below 1");
    oa_app_default_config(&cfg);
    cfg.can.j1939_priority = 9;
    assert_int_equal(oa_app_init_detail(&app, &cfg, &why), OA_ERR_INVAL);
    assert_string_equal(oa_init_error_text(&why, buf, sizeof buf), "oa_can.j1939_priority 9 above 7");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_kind),
        cmocka_unit_test(test_from_the_core),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
