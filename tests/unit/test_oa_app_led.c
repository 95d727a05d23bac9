/* oa_app's status LED (set_led: off before the first GPS epoch, solid while GPS-aided,
 * blinking at 1 Hz while coasting, called only on a change) and dr_output 2 (the dead
 * reckoner runs for a host that formats the position itself, nothing printed). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "app_feed.h"
#include "oa_app.h"

#define SAMPLES 260
static oa_app_t app;
static int led[SAMPLES + 1];  /* the LED state after each sample */
static int led_now = -1;
static unsigned led_calls;
static uint32_t status_at[SAMPLES + 1];
static uint32_t n_solutions;
static char serial[65536];
static size_t serial_len;

static void cap_led(void *ctx, int on)
{
    (void)ctx;
    led_now = on;
    led_calls++;
}

static void cap_solution(void *ctx, const oa_solution_t *sol, const struct oa_gps_obs *gps)
{
    (void)ctx;
    (void)gps;
    if (n_solutions <= SAMPLES) {
        led[n_solutions] = led_now;
        status_at[n_solutions] = sol->status;
    }
    n_solutions++;
}

static void cap_serial(void *ctx, const uint8_t *data, size_t len)
{
    (void)ctx;
    if (serial_len + len < sizeof serial) {
        memcpy(serial + serial_len, data, len);
        serial_len += len;
        serial[serial_len] = '\0';
    }
}

/* 26 s: GPS epochs (10 m/s north) for seconds 0..11, none 12..19 (coasting), then again. */
static void test_led_shows_the_state(void **state)
{
    (void)state;
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.hal.set_led = cap_led;
    cfg.hal.on_solution = cap_solution;
    cfg.hal.serial_write = cap_serial;
#if OA_WITH_DR
    cfg.dr_output = 2;
#else
    cfg.dr_output = 2; /* built without the dead reckoner (the board's options): refused */
    assert_int_equal(oa_app_init(&app, &cfg), OA_ERR_INVAL);
    cfg.dr_output = 0;
#endif
    assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
    oa_app_start(&app);
    for (uint32_t i = 0; i < SAMPLES; i++) {
        uint32_t s = i / 10u;
        if (i % 10u == 5u && (s < 12u || s >= 20u)) {
            app_feed_garmin_epoch(&app, 36000u + s, 0.0, 10.0, 0.0, 40.0);
        }
        oa_app_isr_adc(&app, 2048, i);
        while (oa_app_poll(&app) != 0u) {
        }
    }
    assert_int_equal(n_solutions, SAMPLES);
    assert_int_equal(led[0], 0); /* the first solution says off: no GPS epoch yet */
    unsigned aided = 0, coasting = 0, toggles_coasting = 0, wrong = 0;
    for (uint32_t i = 1; i < SAMPLES; i++) {
        uint32_t st = status_at[i];
        if ((st & OA_STATUS_GPS_VALID) != 0u) {
            aided++;
            wrong += led[i] != 1;
        } else if ((st & OA_STATUS_COASTING) != 0u && app.solution.epochs > 0u && i > 120u && i < 200u) {
            coasting++;
            toggles_coasting += led[i] != led[i - 1];
            wrong += led[i] != (int)((i / 5u) % 2u == 0u);
        }
    }
    assert_true(aided > 100u);
    assert_true(coasting >= 40u);
    assert_int_equal(wrong, 0);
    assert_true(toggles_coasting >= 8u); /* 1 Hz: a change every 5 samples */
    assert_int_equal(led[SAMPLES - 1], 1); /* aided again at the end */
    /* called only on changes: far fewer calls than samples */
    assert_true(led_calls < 40u);
#if OA_WITH_DR
    /* dr_output 2: the position was reckoned, nothing of it printed */
    assert_true(app.dr.have_fix);
    assert_true(app.dr.fixes > 10u);
#endif
    assert_null(strstr(serial, "$INGGA"));
    assert_null(strstr(serial, "$INGST"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_led_shows_the_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
