/* Estimator health (issue 8): the status flags say what the numbers are worth. Each test
 * drives oa_nav through its public API and checks the flag appears where the condition
 * holds and goes away when it no longer does:
 *   BIAS_UNCONVERGED before the first bias estimate, gone after the first window;
 *   GPS_VALID while epochs arrive, COASTING (and not GPS_VALID) from 2 epochs after the last;
 *   COV_REINIT and SATURATED when an RLS update saturates, both cleared by oa_nav_clear_flags;
 *   SATURATED when the integrated speed saturates. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "oa_nav.h"

#if !OA_WITH_LS_STRATEGIES /* the board's options: the LS-strategy cases are not registered */
#pragma GCC diagnostic ignored "-Wunused-function"
#endif

#define LATENCY_TICKS 20

static oa_nav_t nav;

static uint32_t status_now(void)
{
    oa_solution_t sol;
    oa_nav_solution(&nav, &sol);
    return sol.status;
}

static void start(oa_strategy_t strategy)
{
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    cfg.strategy = strategy;
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_OK);
}

/* One second at constant speed (zero measured acceleration, zero bias), GPS at its end. */
static void second_with_gps(oa_q32_t gps_speed_mps)
{
    for (int i = 0; i < 10; i++) {
        oa_nav_sample(&nav, 0);
    }
    if (nav.tick > LATENCY_TICKS) {
        (void)oa_nav_gps(&nav, gps_speed_mps, nav.tick - LATENCY_TICKS);
    }
}

static void test_bias_unconverged_until_first_window(void **state)
{
    (void)state;
    start(OA_STRATEGY_WINDOW);
    assert_true(status_now() & OA_STATUS_BIAS_UNCONVERGED);
    assert_true(status_now() & OA_STATUS_COASTING); /* no GPS yet: dead reckoning from 0 */
    uint32_t first_converged = 0;
    for (uint32_t s = 1; s <= 20 && first_converged == 0; s++) {
        second_with_gps((oa_q32_t)10 << 32);
        if ((status_now() & OA_STATUS_BIAS_UNCONVERGED) == 0u) {
            first_converged = s;
        }
    }
    assert_true(first_converged > 0u);
    /* a bias needs a window of epochs (window_s = 3 at 1 Hz) after the first one */
    assert_true(first_converged >= 4u);
    assert_true(status_now() & OA_STATUS_GPS_VALID);
    assert_false(status_now() & OA_STATUS_COASTING);
}

static void test_coasting_two_epochs_after_the_last(void **state)
{
    (void)state;
    start(OA_STRATEGY_WINDOW);
    for (int s = 0; s < 10; s++) {
        second_with_gps((oa_q32_t)5 << 32);
    }
    assert_true(status_now() & OA_STATUS_GPS_VALID);
    uint32_t ticks_to_coast = 0;
    for (uint32_t i = 1; i <= 100 && ticks_to_coast == 0; i++) {
        oa_nav_sample(&nav, 0);
        uint32_t st = status_now();
        assert_true(((st & OA_STATUS_GPS_VALID) != 0u) != ((st & OA_STATUS_COASTING) != 0u));
        if (st & OA_STATUS_COASTING) {
            ticks_to_coast = i;
        }
    }
    /* GPS_VALID holds for 2 epochs (20 ticks) after the last GPS speed was used */
    assert_int_equal(ticks_to_coast, 21);
    second_with_gps((oa_q32_t)5 << 32);
    assert_true(status_now() & OA_STATUS_GPS_VALID);
}

#if OA_WITH_RLS /* built out on the STM32 board (test_oa_rls checks the refusal) */
static void test_rls_saturation_reinitialises_covariance(void **state)
{
    (void)state;
    start(OA_STRATEGY_RLS);
    for (int s = 0; s < 5; s++) {
        second_with_gps((oa_q32_t)3 << 32);
    }
    oa_nav_clear_flags(&nav);
    assert_false(status_now() & (OA_STATUS_COV_REINIT | OA_STATUS_SATURATED));
    /* a GPS speed at the bottom of Q31.32: the innovation (gps - speed) saturates */
    second_with_gps(INT64_MIN + 1);
    uint32_t st = status_now();
    assert_true(st & OA_STATUS_COV_REINIT);
    assert_true(st & OA_STATUS_SATURATED);
    assert_true(nav.rls.reinits >= 1u);
    oa_nav_clear_flags(&nav);
    assert_false(status_now() & (OA_STATUS_COV_REINIT | OA_STATUS_SATURATED));
}
#endif

static void test_speed_saturation_is_flagged(void **state)
{
    (void)state;
    start(OA_STRATEGY_OPEN_LOOP);
    oa_nav_clear_flags(&nav);
    assert_false(status_now() & OA_STATUS_SATURATED);
    /* 2^30 m/s^2 for 10 s at 10 Hz: the speed passes 2^31 m/s and must saturate */
    for (int i = 0; i < 100; i++) {
        oa_nav_sample(&nav, (oa_q32_t)1 << 62);
    }
    oa_solution_t sol;
    oa_nav_solution(&nav, &sol);
    assert_true(sol.status & OA_STATUS_SATURATED);
    assert_true(sol.speed_mps == INT64_MAX || sol.distance_m == INT64_MAX);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_bias_unconverged_until_first_window),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_coasting_two_epochs_after_the_last),
#endif
#if OA_WITH_RLS
        cmocka_unit_test(test_rls_saturation_reinitialises_covariance),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_speed_saturation_is_flagged),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
