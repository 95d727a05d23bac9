/* Unit tests for oa_latency: a drive with a varying acceleration and GPS speeds valid a
 * known number of ticks before their receipt; the estimate finds that lag (with a bias on
 * the samples, which the residual variance ignores), skips gaps, freezes, refuses bad config. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "oa_latency.h"
#include "oa_nav.h"

#define RATE 10
#define Q32 4294967296.0

static oa_nav_t nav;
static oa_latency_t lat;

static oa_q32_t q32(double v)
{
    return (oa_q32_t)llround(v * Q32);
}

/* true acceleration: a few incommensurate sines, so every lag looks different */
static double accel(uint32_t tick)
{
    double t = tick / (double)RATE;
    return 0.8 * sin(0.9 * t) + 0.5 * sin(2.3 * t + 1.0) + 0.3 * sin(0.37 * t);
}

static uint8_t estimate(uint32_t true_lag, uint32_t gap_every, bool *done)
{
    oa_nav_config_t ncfg;
    oa_nav_default_config(&ncfg);
    assert_int_equal(oa_nav_init(&nav, &ncfg), OA_OK);
    oa_latency_config_t cfg;
    oa_latency_default_config(&cfg);
    assert_int_equal(oa_latency_init(&lat, &cfg), OA_OK);
    static double speed[2000];
    speed[0] = 10.0;
    for (uint32_t tick = 0; tick < 1500; tick++) {
        oa_nav_sample(&nav, q32(accel(tick) - 0.2)); /* with a bias */
        speed[tick + 1] = speed[tick] + accel(tick) / RATE;
        uint32_t now = tick + 1;
        if (now % RATE == 0 && now > 60 && (gap_every == 0 || (now / RATE) % gap_every != 0)) {
            (void)oa_latency_epoch(&lat, &nav, now, q32(speed[now - true_lag]));
        }
    }
    return oa_latency_ticks(&lat, done);
}

static void test_finds_lag(void **state)
{
    (void)state;
    const uint32_t lags[] = {0, 7, 17, 20, 33, 40};
    for (size_t i = 0; i < sizeof lags / sizeof lags[0]; i++) {
        bool done = false;
        assert_int_equal(estimate(lags[i], 0, &done), lags[i]);
        assert_true(done);
        assert_int_equal(lat.pairs, 60);
    }
}

static void test_gaps_skipped(void **state)
{
    (void)state;
    bool done = false;
    assert_int_equal(estimate(23, 5, &done), 23);
    assert_true(lat.skipped > 0);
}

static void test_bad_config(void **state)
{
    (void)state;
    oa_latency_config_t cfg;
    oa_latency_default_config(&cfg);
    cfg.max_lag_ticks = OA_LATENCY_LAGS_MAX;
    assert_int_equal(oa_latency_init(&lat, &cfg), OA_ERR_INVAL);
    oa_latency_default_config(&cfg);
    cfg.epochs = 1;
    assert_int_equal(oa_latency_init(&lat, &cfg), OA_ERR_INVAL);
    oa_latency_default_config(&cfg);
    cfg.max_gap_ticks = 0;
    assert_int_equal(oa_latency_init(&lat, &cfg), OA_ERR_INVAL);
}

/* A flat curve: at a constant speed (the accelerometer reads only its bias, the receiver adds
 * a little noise) every lag explains the data equally, so the minimum never stands out: the
 * estimator keeps collecting to max_epochs and stops without freezing (indistinct), so `use`
 * never applies it; a distinct drive (above) freezes at `epochs` with a deep minimum. */
static void test_flat_curve_never_freezes(void **state)
{
    (void)state;
    oa_nav_config_t ncfg;
    oa_nav_default_config(&ncfg);
    assert_int_equal(oa_nav_init(&nav, &ncfg), OA_OK);
    oa_latency_config_t cfg;
    oa_latency_default_config(&cfg);
    cfg.epochs = 20;
    cfg.max_epochs = 40;
    assert_int_equal(oa_latency_init(&lat, &cfg), OA_OK);
    for (uint32_t tick = 0; tick < 1000; tick++) {
        oa_nav_sample(&nav, q32(-0.2));
        uint32_t now = tick + 1;
        if (now % RATE == 0 && now > 60) {
            double noise = ((now / RATE) * 7u % 5u) * 0.02 - 0.04;
            (void)oa_latency_epoch(&lat, &nav, now, q32(10.0 + noise));
        }
    }
    bool done = true;
    (void)oa_latency_ticks(&lat, &done);
    assert_false(done);
    assert_true(lat.indistinct);
    assert_int_equal(lat.pairs, 40);
    assert_true(lat.depth_permille < cfg.min_depth_permille);
    /* the distinct drive: frozen, deep */
    assert_int_equal(estimate(20, 0, &done), 20);
    assert_true(done && !lat.indistinct && lat.depth_permille >= 200u);
    cfg.max_epochs = 10; /* fewer than epochs */
    assert_int_equal(oa_latency_init(&lat, &cfg), OA_ERR_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_finds_lag),
        cmocka_unit_test(test_gaps_skipped),
        cmocka_unit_test(test_bad_config),
        cmocka_unit_test(test_flat_curve_never_freezes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
