/* Issue 14 item 1: one bad UTC time must cost one epoch, not the drive.
 *
 * oa_align takes a new second only when it moves on from the last one by no more than the
 * sample clock says (plus utc_slack_s); a step back or an unseen jump ahead is held, counted,
 * and taken only when the next second moves on from it. Before the fix a sentence up to 12 h
 * ahead became the time line and every real epoch after it was "time_backwards" for hours
 * (test_glitch_ahead_costs_nothing, test_lone_gga_at_15h: 0 good epochs after the glitch).
 * Through oa_app the held second is counted (epochs_time_refused; the replay's
 * core.gps_time_refused) and flagged (GPS_REJECTED). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "oa_align.h"
#include "oa_app.h"
#include "../unit/app_feed.h"
#include "align_feed.h"


#define RATE_HZ 10u

static void hhmmss(char *out, size_t cap, uint32_t second_of_day)
{
    snprintf(out, cap, "%02u%02u%02u", (unsigned)(second_of_day / 3600u), (unsigned)(second_of_day / 60u % 60u),
             (unsigned)(second_of_day % 60u));
}

/* A receiver second: GGA, RMC (20 kn), PGRMV (east speed_dmps/10 m/s), first line at tick.
 * Returns how many epochs it closed (the one before), and the last closed in *obs. */
static int second_at(uint32_t second_of_day, uint32_t tick, int speed_dmps, oa_gps_obs_t *obs)
{
    char t[8], body[100];
    int closed = 0;
    hhmmss(t, sizeof t, second_of_day);
    snprintf(body, sizeof body, "GPGGA,%s,2259.8473,N,12013.1988,E,1,09,1.1,38.7,M,18.3,M,,", t);
    closed += feed(body, tick, obs) == 1;
    snprintf(body, sizeof body, "GPRMC,%s,A,2259.8473,N,12013.1988,E,020.0,063.0,140502,003.1,W", t);
    closed += feed(body, tick, obs) == 1;
    snprintf(body, sizeof body, "PGRMV,%d.%d,0.0,0.0", speed_dmps / 10, speed_dmps % 10);
    closed += feed(body, tick, obs) == 1;
    return closed;
}

static const oa_align_counters_t *ac(void)
{
    return oa_align_counters(&align);
}

/* An RMC 1 h ahead between two good seconds, and a PGRMV after it: nothing of it is taken,
 * the good epoch before it keeps its own speed, and every good second after it is an epoch. */
static void test_glitch_ahead_costs_nothing(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    const uint32_t t0 = 3u * 3600u + 20u * 60u; /* 03:20:00, car-highway's start */
    for (uint32_t k = 0; k < 5u; k++) {
        (void)second_at(t0 + k, k * RATE_HZ, 200, &obs);
    }
    /* the glitch arrives after second t0+4's PGRMV, followed by its own PGRMV */
    assert_int_equal(feed("GPRMC,042004,A,2259.8473,N,12013.1988,E,020.0,063.0,140502,003.1,W", 45, &obs),
                     OA_ERR_RANGE);
    assert_int_equal(feed("PGRMV,99.0,0.0,0.0", 45, &obs), 0);
    assert_int_equal(ac()->time_jumps, 1);
    assert_int_equal(ac()->epochs_time_refused, 1);
    assert_int_equal(ac()->after_time_refused, 1);
    uint32_t epochs_before = ac()->epochs;
    for (uint32_t k = 5; k < 400u; k++) {
        assert_int_equal(second_at(t0 + k, k * RATE_HZ, 200, &obs), 1);
        assert_int_equal(obs.utc_ms, (t0 + k - 1u) * 1000u);
        /* the PGRMV after the glitch did not reach the open epoch */
        assert_int_equal(obs.speed_mps, OA_Q32_FROM_INT(20));
    }
    assert_int_equal(ac()->epochs, epochs_before + 395u);
    assert_int_equal(ac()->epochs_time_refused, 1);
    assert_int_equal(ac()->time_resyncs, 0);
}

/* The second repro: a lone $GPGGA,000000,,,,,0,00,,,M,,M,,*66 (a receiver's empty
 * start-up line) at 15 h: 9 h "ahead" through midnight. Held; no midnight counted. */
static void test_lone_gga_at_15h(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    const uint32_t t0 = 15u * 3600u;
    for (uint32_t k = 0; k < 100u; k++) {
        (void)second_at(t0 + k, k * RATE_HZ, 200, &obs);
    }
    oa_nmea_sentence_t s;
    const char *lone = "$GPGGA,000000,,,,,0,00,,,M,,M,,*66";
    assert_int_equal(oa_nmea_parse(&parser, lone, strlen(lone), &s), OA_OK);
    assert_int_equal(oa_align_sentence(&align, &s, 1000, &obs), OA_ERR_RANGE);
    for (uint32_t k = 100; k < 400u; k++) {
        assert_int_equal(second_at(t0 + k, k * RATE_HZ, 200, &obs), 1);
        assert_int_equal(obs.utc_ms, (t0 + k - 1u) * 1000u);
        assert_int_equal(obs.fix_valid, 1);
    }
    assert_int_equal(ac()->midnights, 0);
    assert_int_equal(ac()->epochs_time_refused, 1);
    assert_int_equal(ac()->time_jumps, 1);
}

/* A real jump ahead (the receiver's clock corrected by 1 h, no time passing on the sample
 * clock): held once, then the next second confirms it and is the time line: one epoch lost. */
static void test_jump_ahead_confirmed(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    const uint32_t t0 = 12u * 3600u;
    for (uint32_t k = 0; k < 10u; k++) {
        (void)second_at(t0 + k, k * RATE_HZ, 200, &obs);
    }
    assert_int_equal(second_at(t0 + 3610u, 100, 200, &obs), 0); /* held: GGA, RMC, its PGRMV */
    assert_int_equal(ac()->time_jumps, 2);                        /* GGA and RMC of the second */
    assert_int_equal(ac()->epochs_time_refused, 1);
    assert_int_equal(ac()->after_time_refused, 1);
    assert_int_equal(second_at(t0 + 3611u, 110, 200, &obs), 1);   /* confirms: closes t0+9 */
    assert_int_equal(obs.utc_ms, (t0 + 9u) * 1000u);
    assert_int_equal(ac()->time_resyncs, 1);
    assert_int_equal(second_at(t0 + 3612u, 120, 200, &obs), 1);
    assert_int_equal(obs.utc_ms, (t0 + 3611u) * 1000u);
    assert_int_equal(obs.speed_mps, OA_Q32_FROM_INT(20));
    assert_int_equal(ac()->epochs_time_refused, 1);
}

/* A step back for good (time-back): the first second back is held, the next one confirms. */
static void test_step_back_recovers(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    const uint32_t t0 = 10u * 3600u;
    for (uint32_t k = 0; k < 60u; k++) {
        (void)second_at(t0 + k, k * RATE_HZ, 200, &obs);
    }
    /* from tick 600 on every UTC is 3600 s earlier */
    assert_int_equal(second_at(t0 + 60u - 3600u, 600, 200, &obs), 0);
    assert_int_equal(ac()->time_backwards, 2);
    for (uint32_t k = 61; k < 120u; k++) {
        assert_int_equal(second_at(t0 + k - 3600u, k * RATE_HZ, 200, &obs), 1);
    }
    assert_int_equal(obs.utc_ms, (t0 + 118u - 3600u) * 1000u);
    assert_int_equal(ac()->time_resyncs, 1);
    assert_int_equal(ac()->epochs_time_refused, 1);
    assert_int_equal(ac()->midnights, 0);
}

/* 23:59:59 -> 00:00:00 is time moving on: no hold, one midnight, epochs keep rising; a step
 * back across midnight (00:00:04 -> 23:59:58) is held, not a midnight. */
static void test_midnight_rollover(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    const uint32_t t0 = 86400u - 5u;
    for (uint32_t k = 0; k < 10u; k++) {
        (void)second_at((t0 + k) % 86400u, k * RATE_HZ, 200, &obs);
    }
    assert_int_equal(ac()->midnights, 1);
    assert_int_equal(ac()->epochs_time_refused, 0);
    assert_int_equal(ac()->epochs, 9);
    assert_int_equal(obs.utc_ms, 3000u);
    assert_int_equal(second_at(86398u, 100, 200, &obs), 0);
    assert_int_equal(ac()->epochs_time_refused, 1);
    assert_int_equal(ac()->midnights, 1);
}

/* A GPS outage of 300 s that the sample clock saw: the second after it is taken at once. A
 * 300 s step with no samples between is held. */
static void test_outage_taken_unseen_jump_held(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    const uint32_t t0 = 8u * 3600u;
    (void)second_at(t0, 0, 200, &obs);
    (void)second_at(t0 + 1u, 10, 200, &obs);
    assert_int_equal(second_at(t0 + 301u, 3010, 200, &obs), 1);
    assert_int_equal(ac()->epochs_time_refused, 0);
    /* 2 s more than the 10 ticks say: within the slack */
    assert_int_equal(second_at(t0 + 304u, 3020, 200, &obs), 1);
    assert_int_equal(ac()->epochs_time_refused, 0);
    assert_int_equal(second_at(t0 + 604u, 3030, 200, &obs), 0);
    assert_int_equal(ac()->epochs_time_refused, 1);
}

/* utc_slack_s is range-checked at init: 1..3600; the defaults come from oa_config.h. */
static void test_slack_config(void **state)
{
    (void)state;
    oa_align_config_t cfg;
    oa_align_t a;
    oa_align_default_config(&cfg);
    assert_int_equal(cfg.utc_slack_s, OA_GPS_UTC_SLACK_S);
    cfg.utc_slack_s = 0;
    assert_int_equal(oa_align_init(&a, &cfg), OA_ERR_INVAL);
    cfg.utc_slack_s = 3601;
    assert_int_equal(oa_align_init(&a, &cfg), OA_ERR_INVAL);
    cfg.utc_slack_s = 3600;
    assert_int_equal(oa_align_init(&a, &cfg), OA_OK);
    oa_app_config_t app_cfg;
    static oa_app_t app;
    oa_app_default_config(&app_cfg);
    app_cfg.align.utc_slack_s = 0;
    assert_int_equal(oa_app_init(&app, &app_cfg), OA_ERR_INVAL);
}

/* Through the app: the held second is counted in the core (its aligner's epochs_time_refused,
 * which the replay's summary and JSON print as gps_time_refused) and raises GPS_REJECTED on
 * the next solution; the epochs after it are applied. */
static uint32_t app_status;
static void on_solution(void *ctx, const oa_solution_t *sol, const struct oa_gps_obs *gps)
{
    (void)ctx;
    (void)gps;
    app_status |= sol->status;
}

static void app_second(oa_app_t *app, uint32_t second_of_day, uint32_t *index)
{
    char t[8], body[100];
    hhmmss(t, sizeof t, second_of_day);
    snprintf(body, sizeof body, "GPGGA,%s,2259.8473,N,12013.1988,E,1,09,1.1,38.7,M,18.3,M,,", t);
    app_feed_sentence(app, body);
    snprintf(body, sizeof body, "GPRMC,%s,A,2259.8473,N,12013.1988,E,000.0,063.0,140502,003.1,W", t);
    app_feed_sentence(app, body);
    app_feed_sentence(app, "PGRMV,0.0,0.0,0.0");
    for (uint32_t i = 0; i < RATE_HZ; i++) {
        oa_app_isr_adc(app, 2048, (*index)++);
        while (oa_app_poll(app) != 0u) {
        }
    }
}

static void test_app_counts_and_flags(void **state)
{
    (void)state;
    static oa_app_t app;
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.hal.on_solution = on_solution;
    assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
    uint32_t index = 0;
    const uint32_t t0 = 15u * 3600u;
    for (uint32_t k = 0; k < 20u; k++) {
        app_second(&app, t0 + k, &index);
    }
    app_status = 0;
    app_feed_sentence(&app, "GPGGA,000000,,,,,0,00,,,M,,M,,");
    oa_app_isr_adc(&app, 2048, index++);
    while (oa_app_poll(&app) != 0u) {
    }
    assert_true(app_status & OA_STATUS_GPS_REJECTED);
    assert_int_equal(oa_align_counters(&app.align)->epochs_time_refused, 1);
    uint32_t epochs = oa_app_counters(&app)->epochs;
    app_status = 0;
    for (uint32_t k = 20; k < 40u; k++) {
        app_second(&app, t0 + k, &index);
    }
    assert_int_equal(oa_app_counters(&app)->epochs, epochs + 20u);
    assert_int_equal(oa_app_counters(&app)->epochs_no_fix, 0);
    assert_int_equal(oa_align_counters(&app.align)->epochs_time_refused, 1);
    assert_true(app_status & OA_STATUS_GPS_VALID);
    assert_false(app_status & OA_STATUS_GPS_REJECTED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_glitch_ahead_costs_nothing),
        cmocka_unit_test(test_lone_gga_at_15h),
        cmocka_unit_test(test_jump_ahead_confirmed),
        cmocka_unit_test(test_step_back_recovers),
        cmocka_unit_test(test_midnight_rollover),
        cmocka_unit_test(test_outage_taken_unseen_jump_held),
        cmocka_unit_test(test_slack_config),
        cmocka_unit_test(test_app_counts_and_flags),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
