/* oa_app with the scale-factor estimator (asf_est): a drive through the ISR entry points
 * with a part whose true Asf is 4.12 m/s^2 per volt while the core assumes 3.92. Off, the
 * estimator is idle; report and use estimate the same k from the raw samples (use must not
 * feed back into its own estimate); use hands the navigator the corrected samples; a mode
 * out of range is refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "app_feed.h"
#include "oa_app.h"

#define RATE 10
#define SECONDS 300
#define ASF_TRUE 4.12
#define BIAS 0.2

static oa_app_t app;

#if OA_WITH_ASF_EST
/* GGA + PGRMV of one second, the speed all north (PGRMV is m/s with 2 decimals). */
static void feed_epoch(uint32_t second, double speed_mps)
{
    char body[100];
    snprintf(body, sizeof body, "GPGGA,%02u%02u%02u,2259.000,N,12013.000,E,1,08,0.9,12.0,M,18.0,M,,",
             (unsigned)(12u + second / 3600u), (unsigned)((second / 60u) % 60u), (unsigned)(second % 60u));
    app_feed_sentence(&app, body);
    snprintf(body, sizeof body, "PGRMV,0.00,%.2f,0.00", speed_mps);
    app_feed_sentence(&app, body);
}

static double true_accel(uint32_t tick)
{
    double t = tick / (double)RATE;
    return 0.9 * sin(0.19 * t) + 0.5 * sin(0.47 * t + 1.0);
}

/* Run the drive with asf_est = mode; the GPS speed of each second is the true speed 2 s
 * before (the core's default latency), integrated from the quantised samples themselves. */
static oa_err_t drive(uint8_t mode)
{
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.asf_est = mode;
    oa_err_t err = oa_app_init(&app, &cfg);
    if (err != OA_OK) {
        return err;
    }
    static double speed[SECONDS * RATE + 1];
    speed[0] = 15.0;
    for (uint32_t tick = 0; tick < SECONDS * RATE; tick++) {
        if (tick % RATE == 0u && tick >= 2u * RATE) {
            feed_epoch(tick / RATE, speed[tick - 2u * RATE]);
        }
        double volts = (true_accel(tick) + BIAS) / ASF_TRUE + 2.5;
        uint16_t code = (uint16_t)lround(volts / 5.0 * 4096.0);
        double measured_true = ((double)code / 4096.0 * 5.0 - 2.5) * ASF_TRUE; /* what the part saw */
        speed[tick + 1] = speed[tick] + (measured_true - BIAS) / RATE;
        oa_app_isr_adc(&app, code, tick);
        while (oa_app_poll(&app) != 0u) {
        }
    }
    return OA_OK;
}

static void test_off_is_idle(void **state)
{
    (void)state;
    assert_int_equal(drive(0), OA_OK);
    assert_int_equal(app.asf.tick, 0u);
    assert_int_equal(app.asf.updates + app.asf.low_excitation + app.asf.rejected, 0u);
    assert_int_equal(app.asf.scale_err, 0);
}

static void test_report_and_use_estimate_the_same_k(void **state)
{
    (void)state;
    const double k_true = ASF_TRUE / 3.92 - 1.0;
    assert_int_equal(drive(1), OA_OK);
    oa_q32_t k_report = 0, sigma = 0;
    assert_true(oa_asf_estimate(&app.asf, &k_report, &sigma));
    assert_true(fabs((double)k_report / 4294967296.0 - k_true) < 0.01);
    assert_int_equal(app.asf.tick, app.counters.samples);
    assert_true(app.asf.updates >= 100u);
    /* report: the navigator integrated the raw samples */
    assert_int_equal(app.nav.accel_sum, app.asf.accel_sum);
    const oa_q32_t raw_sum = app.asf.accel_sum;

    assert_int_equal(drive(2), OA_OK);
    oa_q32_t k_use = 0;
    assert_true(oa_asf_estimate(&app.asf, &k_use, NULL));
    assert_int_equal(k_use, k_report); /* the correction never reached the estimator */
    assert_int_equal(app.asf.accel_sum, raw_sum);
    assert_true(app.nav.accel_sum != raw_sum); /* the navigator got the corrected samples */
    assert_int_equal(app.solution.status & OA_STATUS_SATURATED, 0u);
}

static void test_mode_out_of_range(void **state)
{
    (void)state;
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    assert_int_equal(cfg.asf_est, 0);
    cfg.asf_est = 3;
    assert_int_equal(oa_app_init(&app, &cfg), OA_ERR_INVAL);
    oa_app_default_config(&cfg);
    cfg.asf_est = 1;
    cfg.asf.memory_epochs = 1; /* the estimator's own config is checked through the app */
    assert_int_equal(oa_app_init(&app, &cfg), OA_ERR_INVAL);
}
#else
/* Built without the estimator (OA_WITH_ASF_EST 0, the STM32 board's options; the host-board
 * preset runs this): the default (off) starts, every other mode is refused. */
static void test_built_out_refuses_every_mode(void **state)
{
    (void)state;
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    assert_int_equal(cfg.asf_est, 0);
    assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
    for (uint8_t mode = 1; mode <= 3; mode++) {
        oa_app_default_config(&cfg);
        cfg.asf_est = mode;
        assert_int_equal(oa_app_init(&app, &cfg), OA_ERR_INVAL);
    }
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
#if OA_WITH_ASF_EST
        cmocka_unit_test(test_off_is_idle),
        cmocka_unit_test(test_report_and_use_estimate_the_same_k),
        cmocka_unit_test(test_mode_out_of_range),
#else
        cmocka_unit_test(test_built_out_refuses_every_mode),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
