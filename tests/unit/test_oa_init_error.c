/* Init errors that name the module and the field (oa_init_error_t, oa_app_init_detail and each
 * module's oa_*_check_config): one bad field at a time, through the app where the app owns the
 * settings and through the module's own check where it derives them (oa_ls, oa_rls); each must
 * be refused (OA_ERR_INVAL, as oa_app_init) with its module and field named, and the value and
 * limit where they are numbers. Built without OA_WITH_INIT_DETAIL (the board's options, the
 * host-board preset), the same bad fields are still refused, with the bare code. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "oa_app.h"

static oa_app_t app;

typedef struct {
    const char *module;
    const char *field;
} named_t;

/* Case i: one bad field of the app's configuration, and the module and field it must name. */
static named_t bad_field(int i, oa_app_config_t *c)
{
    switch (i) {
    case 0: c->nav.window_s = OA_LS_WINDOW_MAX_S + 1; return (named_t){"oa_nav", "window_s"};
    case 1: c->nav.window_s = 0; return (named_t){"oa_nav", "window_s"};
    /* the rate is the navigator's, handed to the scale-factor estimator too, which the app
     * initialises first: the first module that refuses it is named */
    case 2: c->nav.sample_rate_hz = 101; return (named_t){OA_WITH_ASF_EST ? "oa_asf" : "oa_nav", "sample_rate_hz"};
    case 3: c->nav.strategy = (oa_strategy_t)OA_STRATEGY_ALL_COUNT; return (named_t){"oa_nav", "strategy"};
    case 4: c->nav.limit_mps = 0; return (named_t){"oa_nav", "limit_mps"};
    case 5: c->nav.nudge_gain = -1; return (named_t){"oa_nav", "nudge_gain"};
    case 6: c->nav.bias_rate_state = 2; return (named_t){"oa_nav", "bias_rate_state"};
    case 7: c->nav.gate_sigmas = 21; return (named_t){"oa_nav", "gate_sigmas"};
    case 8: c->nav.gate_floor_mps = 0; return (named_t){"oa_nav", "gate_floor_mps"};
    case 9: c->nav.gate_max_rejects = 0; return (named_t){"oa_nav", "gate_max_rejects"};
    case 10: c->nav.zupt = 2; return (named_t){"oa_nav", "zupt"};
    case 11: c->nav.zupt_sigma_mps = 0; return (named_t){"oa_nav", "zupt_sigma_mps"};
    case 12: c->nav.allow_reverse = 2; return (named_t){"oa_nav", "allow_reverse"};
    case 13: c->nav.coast_grade_sigma_mps2 = -1; return (named_t){"oa_nav", "coast_grade_sigma_mps2"};
    case 14: c->nav.gps_rate_hz = 0; return (named_t){"oa_nav", "gps_rate_hz"};
    case 15: c->accel.adc_bits = 7; return (named_t){"oa_accel", "adc_bits"};
    case 16: c->accel.vref_uv = 0; return (named_t){"oa_accel", "vref_uv"};
    case 17: c->accel.zero_g_uv = c->accel.vref_uv + 1; return (named_t){"oa_accel", "zero_g_uv"};
    case 18: c->accel.asf_umps2_per_v = -5; return (named_t){"oa_accel", "asf_umps2_per_v"};
    case 19: c->gyro.nrad_per_lsb = 0; return (named_t){"oa_gyro", "nrad_per_lsb"};
    case 20: c->sampler.stuck_samples = 0; return (named_t){"oa_sampler", "stuck_samples"};
    case 21: c->line.max_len = 5; return (named_t){"oa_line", "max_len"};
    /* longer than the app's line buffer: the reader's own check names its buffer */
    case 22: c->line.max_len = OA_NMEA_LINE_MAX + 1; return (named_t){"oa_line", "buffer_size"};
    case 23: c->nmea.max_digits = 0; return (named_t){"oa_nmea", "max_digits"};
    case 24: c->nmea.max_digits = 16; return (named_t){"oa_nmea", "max_digits"};
    case 25: c->align.latency_ms = 60001; return (named_t){"oa_align", "latency_ms"};
    case 26: c->align.utc_slack_s = 0; return (named_t){"oa_align", "utc_slack_s"};
    case 27: c->align.speed_max_mps = OA_Q32_ONE - 1; return (named_t){"oa_align", "speed_max_mps"};
    case 28: c->align.accel_max_mps2 = OA_Q32_FROM_INT(1001); return (named_t){"oa_align", "accel_max_mps2"};
    case 29: c->sentence.rate_hz = 0; return (named_t){"oa_sentence", "rate_hz"};
    case 30: c->sentence.distance_decimals = 4; return (named_t){"oa_sentence", "distance_decimals"};
    case 31: c->can.base_id = 0x7FC; return (named_t){"oa_can", "base_id"};
    case 32: c->can.j1939_source_address = 254; return (named_t){"oa_can", "j1939_source_address"};
    case 33: c->can.j1939_priority = 8; return (named_t){"oa_can", "j1939_priority"};
    case 34: c->latency_est = (oa_latency_est_t)3; return (named_t){"oa_app", "latency_est"};
    case 35: c->asf_est = (oa_asf_est_t)3; return (named_t){"oa_app", "asf_est"};
#if OA_WITH_GRADE
    case 36: c->grade.smoothing_shift = 7; return (named_t){"oa_grade", "smoothing_shift"};
    case 37: c->grade.max_sin = OA_Q32_ONE + 1; return (named_t){"oa_grade", "max_sin"};
    case 38: c->grade.source = (oa_grade_source_t)9; return (named_t){"oa_grade", "source"};
#else
    case 36: case 37: case 38: c->grade.source = OA_GRADE_AUTO; return (named_t){"oa_grade", "source"};
#endif
#if OA_WITH_LATENCY_EST
    case 39: c->latency.epochs = 1; return (named_t){"oa_latency", "epochs"};
    case 40: c->latency.max_lag_ticks = OA_LATENCY_LAGS_MAX; return (named_t){"oa_latency", "max_lag_ticks"};
#else
    case 39: case 40: c->latency_est = OA_LATENCY_EST_REPORT; return (named_t){"oa_app", "latency_est"};
#endif
#if OA_WITH_DR
    case 41: c->dr.fix_sigma_m = 0; return (named_t){"oa_dr", "fix_sigma_m"};
    case 42: c->dr.course_sigma_deg = -1; return (named_t){"oa_dr", "course_sigma_deg"};
#else
    case 41: case 42: c->dr_output = OA_DR_OUTPUT_NMEA; return (named_t){"oa_app", "dr_output"};
#endif
#if OA_WITH_ASF_EST
    case 43: c->asf.gate_sigmas = 0; return (named_t){"oa_asf", "gate_sigmas"};
    case 44: c->asf.memory_epochs = 1; return (named_t){"oa_asf", "memory_epochs"};
    case 45: c->asf.report_sigma_max = 0; return (named_t){"oa_asf", "report_sigma_max"};
#else
    case 43: case 44: case 45: c->asf_est = OA_ASF_EST_REPORT; return (named_t){"oa_app", "asf_est"};
#endif
#if OA_WITH_RLS
    case 46: c->nav.rls_lambda = OA_Q32_ONE / 2; return (named_t){"oa_rls", "lambda"};
    case 47: c->nav.rls_jump_sigmas = 21; return (named_t){"oa_rls", "jump_sigmas"};
    case 48: c->nav.rls_accel_noise_mps2 = -1; return (named_t){"oa_rls", "accel_noise_mps2"};
#else
    case 46: case 47: case 48: c->nav.strategy = OA_STRATEGY_RLS; return (named_t){"oa_nav", "strategy"};
#endif
#if OA_WITH_VKF
    case 49: c->nav.vkf.bias_max_mps2 = 0; return (named_t){"oa_vkf", "bias_max_mps2"};
    case 50: c->nav.vkf.scale_max = OA_Q32_ONE; return (named_t){"oa_vkf", "scale_max"};
    case 51: c->nav.vkf.jump_sigmas = 21; return (named_t){"oa_vkf", "jump_sigmas"};
#else
    case 49: case 50: case 51: c->nav.strategy = OA_STRATEGY_VEHICLE; return (named_t){"oa_nav", "strategy"};
#endif
#if OA_WITH_VKF && !OA_WITH_VKF_PITCH
    case 52: c->nav.strategy = OA_STRATEGY_VEHICLE; c->gyro_pitch = OA_GYRO_PITCH; return (named_t){"oa_app", "gyro_pitch"};
#else
    case 52: c->nav.zupt_speed_mps = -1; return (named_t){"oa_nav", "zupt_speed_mps"};
#endif
    /* the app's own modes and 0/1 switches */
    case 53: c->dr_output = (oa_dr_output_t)3; return (named_t){"oa_app", "dr_output"};
    case 54: c->gyro_pitch = (oa_gyro_mode_t)2; return (named_t){"oa_app", "gyro_pitch"};
    case 55: c->serial_enabled = 2; return (named_t){"oa_app", "serial_enabled"};
    case 56: c->can_enabled = 2; return (named_t){"oa_app", "can_enabled"};
    case 57: c->record_raw = 2; return (named_t){"oa_app", "record_raw"};
    case 58: c->receiver_setup = 2; return (named_t){"oa_app", "receiver_setup"};
    default: return (named_t){NULL, NULL};
    }
}

static void test_every_bad_field_is_named(void **state)
{
    (void)state;
    int cases = 0;
    for (int i = 0;; i++) {
        oa_app_config_t cfg;
        oa_app_default_config(&cfg);
        named_t want = bad_field(i, &cfg);
        if (want.module == NULL) {
            break;
        }
        cases++;
        assert_int_equal(oa_app_init(&app, &cfg), OA_ERR_INVAL);
#if OA_WITH_INIT_DETAIL
        oa_init_error_t why;
        memset(&why, 0x5a, sizeof why); /* cleared by oa_app_init_detail */
        assert_int_equal(oa_app_init_detail(&app, &cfg, &why), OA_ERR_INVAL);
        if (why.module == NULL || why.field == NULL || strcmp(why.module, want.module) != 0 ||
            strcmp(why.field, want.field) != 0) {
            fail_msg("case %d: wanted %s.%s, got %s.%s", i, want.module, want.field,
                     why.module != NULL ? why.module : "(null)", why.field != NULL ? why.field : "(null)");
        }
        assert_non_null(why.rule);
#endif
    }
    assert_int_equal(cases, 59);
}

#if OA_WITH_INIT_DETAIL
/* The numbers: the value refused and the limit it broke, and the option that sets the limit. */
static void test_value_and_limit(void **state)
{
    (void)state;
    oa_app_config_t cfg;
    oa_init_error_t why;
    oa_app_default_config(&cfg);
    cfg.nav.window_s = OA_LS_WINDOW_MAX_S + 5;
    assert_int_equal(oa_app_init_detail(&app, &cfg, &why), OA_ERR_INVAL);
    assert_string_equal(why.rule, "above");
    assert_string_equal(why.limit_name, "OA_LS_WINDOW_MAX_S");
    assert_int_equal(why.value, OA_LS_WINDOW_MAX_S + 5);
    assert_int_equal(why.limit, OA_LS_WINDOW_MAX_S);
    assert_int_equal(why.kind, OA_INIT_VALUE_INT);
    /* a Q32 field: value and limit in Q31.32 */
    oa_app_default_config(&cfg);
    cfg.align.speed_max_mps = OA_Q32_FROM_INT(2000);
    assert_int_equal(oa_app_init_detail(&app, &cfg, &why), OA_ERR_INVAL);
    assert_string_equal(why.module, "oa_align");
    assert_string_equal(why.field, "speed_max_mps");
    assert_int_equal(why.kind, OA_INIT_VALUE_Q32);
    assert_true(why.value == OA_Q32_FROM_INT(2000) && why.limit == OA_Q32_FROM_INT(1000));
    /* a limit set by another field */
    oa_app_default_config(&cfg);
    cfg.nav.gps_rate_hz = (uint8_t)(cfg.nav.sample_rate_hz + 1u);
    assert_int_equal(oa_app_init_detail(&app, &cfg, &why), OA_ERR_INVAL);
    assert_string_equal(why.field, "gps_rate_hz");
    assert_string_equal(why.limit_name, "sample_rate_hz");
    assert_int_equal(why.limit, cfg.nav.sample_rate_hz);
    /* accepted: nothing named */
    oa_app_default_config(&cfg);
    assert_int_equal(oa_app_init_detail(&app, &cfg, &why), OA_OK);
    assert_null(why.module);
    /* why may be NULL */
    cfg.nav.window_s = 0;
    assert_int_equal(oa_app_init_detail(&app, &cfg, NULL), OA_ERR_INVAL);
}

/* The modules the app configures for itself (the LS solver, the RLS filter's settings built
 * from the navigator's): their own checks name their fields. */
static void test_module_checks_direct(void **state)
{
    (void)state;
    oa_init_error_t why = {0};
    oa_ls_config_t ls;
    oa_ls_default_config(&ls);
    assert_int_equal(oa_ls_check_config(&ls, &why), OA_OK);
    ls.states = 4;
    assert_int_equal(oa_ls_check_config(&ls, &why), OA_ERR_INVAL);
    assert_string_equal(why.module, "oa_ls");
    assert_string_equal(why.field, "states");
    oa_ls_default_config(&ls);
    ls.max_iterations = OA_LS_MAX_ITERATIONS + 1;
    assert_int_equal(oa_ls_check_config(&ls, &why), OA_ERR_INVAL);
    assert_string_equal(why.field, "max_iterations");
    assert_string_equal(why.limit_name, "OA_LS_MAX_ITERATIONS");
#if OA_WITH_RLS
    oa_rls_config_t rls;
    oa_rls_default_config(&rls);
    assert_int_equal(oa_rls_check_config(&rls, &why), OA_OK);
    rls.gps_sigma_mps = OA_Q32_FROM_INT(9);
    assert_int_equal(oa_rls_check_config(&rls, &why), OA_ERR_INVAL);
    assert_string_equal(why.module, "oa_rls");
    assert_string_equal(why.field, "gps_sigma_mps");
#endif
    oa_sampler_config_t smp;
    oa_sampler_default_config(&smp);
    smp.to_mps2 = NULL;
    assert_int_equal(oa_sampler_check_config(&smp, &why), OA_ERR_INVAL);
    assert_string_equal(why.module, "oa_sampler");
    assert_string_equal(why.field, "to_mps2");
    assert_int_equal(why.kind, OA_INIT_VALUE_NONE);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_bad_field_is_named),
#if OA_WITH_INIT_DETAIL
        cmocka_unit_test(test_value_and_limit),
        cmocka_unit_test(test_module_checks_direct),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
