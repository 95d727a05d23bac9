/* Issue 14 item 2: a plausibility limit on GPS speed.
 *
 * oa_align refuses an RMC, VTG or PGRMV speed above speed_max_mps (speed_over_max) and an
 * epoch whose speed changed from the last one taken by more than accel_max_mps2 per second
 * (accel_over_max), unless the epoch refused just before agrees with it (accel_resyncs).
 * Before the fix $PGRMV,100000,100000,0 became a 46 340.95 m/s observation (saturated) and
 * the solution followed it (test_app_pgrmv_huge: speed and bias within reason now). */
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


static const oa_align_counters_t *ac(void)
{
    return oa_align_counters(&align);
}

/* Second k of a drive from 12:00:00 (tick 10 k): a GGA with a fix, then `rest` (a ';'
 * separated list of untimed or timed bodies, "" for none). Returns the epoch it closed. */
static int second(uint32_t k, const char *rest, oa_gps_obs_t *obs)
{
    char body[100];
    int closed = 0;
    snprintf(body, sizeof body, "GPGGA,12%02u%02u,2259.8473,N,12013.1988,E,1,09,1.1,38.7,M,18.3,M,,",
             (unsigned)(k / 60u), (unsigned)(k % 60u));
    closed += feed(body, k * 10u, obs) == 1;
    char list[200];
    snprintf(list, sizeof list, "%s", rest);
    for (char *p = strtok(list, ";"); p != NULL; p = strtok(NULL, ";")) {
        closed += feed(p, k * 10u, obs) == 1;
    }
    return closed;
}

static void rmc(char *out, size_t cap, uint32_t k, const char *knots)
{
    snprintf(out, cap, "GPRMC,12%02u%02u,A,2259.8473,N,12013.1988,E,%s,063.0,140502,003.1,W", (unsigned)(k / 60u),
             (unsigned)(k % 60u), knots);
}

/* The repro: the huge PGRMV is refused (speed_over_max), the epoch uses its RMC. */
static void test_pgrmv_huge_refused(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    char r[100], list[200];
    /* the issue's $PGRMV,100000,100000,0 no longer parses (issue 14 item 4: a field of 1000 m/s
     * and more is out_of_range, where its E^2 + N^2 saturated the conversion before) */
    oa_nmea_sentence_t s;
    static const char huge[] = "$PGRMV,100000,100000,0*42";
    assert_int_equal(oa_nmea_parse(&parser, huge, sizeof huge - 1u, &s), OA_ERR_SYNTAX);
    assert_int_equal(oa_nmea_last_reject(&parser, NULL), OA_NMEA_REJ_OUT_OF_RANGE);
    /* a vector the parser takes but no car drives, 1414 m/s: the aligner's limit refuses it */
    rmc(r, sizeof r, 0, "038.9"); /* 20.01 m/s */
    snprintf(list, sizeof list, "%s;PGRMV,999.9,999.9,0", r);
    (void)second(0, list, &obs);
    assert_int_equal(second(1, "", &obs), 1);
    assert_int_equal(ac()->speed_over_max, 1);
    assert_true(obs.have & OA_OBS_SPEED_RMC);
    assert_false(obs.have & (OA_OBS_SPEED_PGRMV | OA_OBS_HAVE_VEL_EN | OA_OBS_HAVE_VEL_UP | OA_OBS_SPEED_REFUSED));
    assert_true(obs.speed_mps > OA_Q32_FROM_INT(20) && obs.speed_mps < OA_Q32_FROM_INT(21));
}

/* Each source on its own: over the maximum refused (no speed left: SPEED_REFUSED), at the
 * maximum taken. 194.4 kn = 100.0 m/s; 360 km/h = 100 m/s. */
static void test_each_source_limited(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    char r[100];
    const struct {
        const char *body; /* "RMC:" + knots: an RMC of that second */
        int taken;
    } cases[] = {
        {"RMC:300.0", 0},                /* 154 m/s */
        {"RMC:194.3", 1},                /* 99.96 m/s */
        {"GPVTG,063.0,T,,M,,N,400.0,K", 0}, /* 111 m/s */
        {"GPVTG,063.0,T,,M,,N,360.0,K", 1}, /* 100 m/s exactly */
        {"GPVTG,063.0,T,,M,199.0,N,,K", 0}, /* 102 m/s in knots */
        {"PGRMV,100.001,0.0,0.0", 0},
        {"PGRMV,60.0,80.0,0.0", 1},      /* 100 m/s horizontal */
        {"PGRMV,100.0,10.0,1.0", 0},     /* 100.5 m/s: the whole vector refused, its up too */
    };
    uint32_t k = 0, refused = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++, k += 20u) {
        const char *body = cases[i].body;
        if (strncmp(body, "RMC:", 4) == 0) {
            rmc(r, sizeof r, k, body + 4);
            body = r;
        }
        /* far apart in time so the acceleration limit never decides here */
        (void)second(k, body, &obs);
        assert_int_equal(second(k + 1u, "", &obs), 1);
        refused += cases[i].taken ? 0u : 1u;
        assert_int_equal(ac()->speed_over_max, refused);
        if (cases[i].taken) {
            assert_true(obs.have & OA_OBS_HAVE_SPEED);
            assert_false(obs.have & OA_OBS_SPEED_REFUSED);
        } else {
            assert_false(obs.have & (OA_OBS_HAVE_SPEED | OA_OBS_HAVE_VEL_UP | OA_OBS_HAVE_VEL_EN));
            assert_true(obs.have & OA_OBS_SPEED_REFUSED);
        }
    }
}

static void pgrmv_second(uint32_t k, int east_dmps, oa_gps_obs_t *obs, int *closed)
{
    char body[60];
    snprintf(body, sizeof body, "PGRMV,%d.%d,0.0,0.0", east_dmps / 10, east_dmps % 10);
    *closed = second(k, body, obs);
}

/* A 20 m/s spike in one second (the `spike` fault): refused, the next epoch (2 s from the
 * last one taken) is taken; a real 10 m/s^2 stop is taken all the way. */
static void test_accel_spike_refused(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    int closed;
    const int speeds_dmps[] = {300, 305, 310, 510, 320, 330, 230, 130, 30, 0};
    const int refused[] = {0, 0, 0, 1, 0, 0, 0, 0, 0, 0};
    for (uint32_t k = 0; k < 10u; k++) {
        pgrmv_second(k, speeds_dmps[k], &obs, &closed);
        if (k > 0u) {
            assert_int_equal(closed, 1);
            assert_int_equal(!!(obs.have & OA_OBS_SPEED_REFUSED), refused[k - 1u]);
            assert_int_equal(!!(obs.have & OA_OBS_HAVE_SPEED), !refused[k - 1u]);
            assert_int_equal(obs.fix_valid, 1); /* the fix stays: position and time are still good */
        }
    }
    assert_int_equal(ac()->accel_over_max, 1);
    assert_int_equal(ac()->accel_resyncs, 0);
}

/* A bad first reference (90 m/s at start): the next epoch is refused, the one after agrees
 * with it and is taken (accel_resyncs): one epoch lost, not the drive. */
static void test_bad_reference_recovers(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    int closed;
    const int speeds_dmps[] = {900, 200, 210, 220, 230, 0};
    for (uint32_t k = 0; k < 6u; k++) {
        pgrmv_second(k, speeds_dmps[k], &obs, &closed);
        if (k == 2u) {
            assert_true(obs.have & OA_OBS_SPEED_REFUSED); /* 20 m/s after 90 m/s */
        } else if (k > 2u) {
            assert_true(obs.have & OA_OBS_HAVE_SPEED);
        }
    }
    assert_int_equal(ac()->accel_over_max, 1);
    assert_int_equal(ac()->accel_resyncs, 1);
}

/* Epochs without a fix do not move the reference. */
static void test_no_fix_keeps_reference(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    int closed;
    pgrmv_second(0, 200, &obs, &closed);
    (void)feed("GPGGA,120001,2259.8473,N,12013.1988,E,0,00,,,M,,M,,", 10, &obs);
    (void)feed("PGRMV,90.0,0.0,0.0", 10, &obs);
    pgrmv_second(2, 210, &obs, &closed); /* closes the no-fix second: not tested */
    assert_int_equal(obs.fix_valid, 0);
    pgrmv_second(3, 220, &obs, &closed);
    assert_true(obs.have & OA_OBS_HAVE_SPEED); /* 21 m/s 2 s after 20 m/s */
    assert_int_equal(ac()->accel_over_max, 0);
}

/* speed_max_mps 1..1000 m/s and accel_max_mps2 1..1000 m/s^2 at init (also through the app);
 * the defaults from oa_config.h. A lower maximum (an ultralight at 60 m/s) applies. */
static void test_limits_config(void **state)
{
    (void)state;
    oa_align_config_t cfg;
    oa_align_t a;
    oa_align_default_config(&cfg);
    assert_int_equal(cfg.speed_max_mps, OA_Q32_FROM_INT(OA_GPS_SPEED_MAX_MMPS) / 1000);
    assert_int_equal(cfg.accel_max_mps2, OA_Q32_FROM_INT(OA_GPS_ACCEL_MAX_MMPS2) / 1000);
    oa_align_config_t bad = cfg;
    bad.speed_max_mps = OA_Q32_ONE - 1;
    assert_int_equal(oa_align_init(&a, &bad), OA_ERR_INVAL);
    bad.speed_max_mps = OA_Q32_FROM_INT(1000) + 1;
    assert_int_equal(oa_align_init(&a, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.accel_max_mps2 = 0;
    assert_int_equal(oa_align_init(&a, &bad), OA_ERR_INVAL);
    bad.accel_max_mps2 = OA_Q32_FROM_INT(1001);
    assert_int_equal(oa_align_init(&a, &bad), OA_ERR_INVAL);
    static oa_app_t app;
    oa_app_config_t app_cfg;
    oa_app_default_config(&app_cfg);
    app_cfg.align.speed_max_mps = 0;
    assert_int_equal(oa_app_init(&app, &app_cfg), OA_ERR_INVAL);
    oa_app_default_config(&app_cfg);
    app_cfg.align.accel_max_mps2 = 0;
    assert_int_equal(oa_app_init(&app, &app_cfg), OA_ERR_INVAL);

    oa_nmea_config_t ncfg;
    oa_nmea_default_config(&ncfg);
    assert_int_equal(oa_nmea_init(&parser, &ncfg), OA_OK);
    cfg.speed_max_mps = OA_Q32_FROM_INT(60);
    assert_int_equal(oa_align_init(&align, &cfg), OA_OK);
    oa_gps_obs_t obs;
    (void)second(0, "PGRMV,61.0,0.0,0.0", &obs);
    assert_int_equal(second(1, "", &obs), 1);
    assert_true(obs.have & OA_OBS_SPEED_REFUSED);
    assert_int_equal(ac()->speed_over_max, 1);
}

/* Through the app: 20 s at 20 m/s, then the huge PGRMV. Counted by the core's aligner
 * (speed_over_max; the replay's core.gps_speed_refused), not as epochs_no_fix; GPS_REJECTED
 * on the next solution; the speed and bias stay sane. */
static uint32_t app_status;
static oa_solution_t last_sol;
static void on_solution(void *ctx, const oa_solution_t *sol, const struct oa_gps_obs *gps)
{
    (void)ctx;
    (void)gps;
    app_status |= sol->status;
    last_sol = *sol;
}

static void app_second(oa_app_t *app, uint32_t k, const char *pgrmv, uint32_t *index)
{
    char body[100];
    snprintf(body, sizeof body, "GPGGA,12%02u%02u,2259.8473,N,12013.1988,E,1,09,1.1,38.7,M,18.3,M,,",
             (unsigned)(k / 60u), (unsigned)(k % 60u));
    app_feed_sentence(app, body);
    app_feed_sentence(app, pgrmv);
    for (uint32_t i = 0; i < 10u; i++) {
        oa_app_isr_adc(app, 2048, (*index)++);
        while (oa_app_poll(app) != 0u) {
        }
    }
}

static void test_app_pgrmv_huge(void **state)
{
    (void)state;
    static oa_app_t app;
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.hal.on_solution = on_solution;
    assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
    uint32_t index = 0;
    for (uint32_t k = 0; k < 20u; k++) {
        app_second(&app, k, "PGRMV,20.0,0.0,0.0", &index);
    }
    app_status = 0;
    app_second(&app, 20, "PGRMV,999.9,999.9,0", &index); /* 100000 is the parser's since item 4 */
    app_second(&app, 21, "PGRMV,20.0,0.0,0.0", &index); /* closes second 20 */
    assert_true(app_status & OA_STATUS_GPS_REJECTED);
    assert_int_equal(oa_align_counters(&app.align)->speed_over_max, 1);
    assert_int_equal(oa_app_counters(&app)->epochs_no_fix, 0);
    for (uint32_t k = 22; k < 40u; k++) {
        app_second(&app, k, "PGRMV,20.0,0.0,0.0", &index);
        assert_true(oa_q32_abs(last_sol.speed_mps - OA_Q32_FROM_INT(20)) < OA_Q32_FROM_INT(2));
        assert_true(oa_q32_abs(last_sol.bias_mps2) < OA_Q32_FROM_INT(1));
    }
    /* a spike under the maximum but 30 m/s^2: the acceleration limit */
    app_second(&app, 40, "PGRMV,50.0,0.0,0.0", &index);
    app_second(&app, 41, "PGRMV,20.0,0.0,0.0", &index);
    assert_int_equal(oa_align_counters(&app.align)->accel_over_max, 1);
    assert_int_equal(oa_app_counters(&app)->epochs_no_fix, 0);
    assert_true(oa_q32_abs(last_sol.speed_mps - OA_Q32_FROM_INT(20)) < OA_Q32_FROM_INT(2));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pgrmv_huge_refused),
        cmocka_unit_test(test_each_source_limited),
        cmocka_unit_test(test_accel_spike_refused),
        cmocka_unit_test(test_bad_reference_recovers),
        cmocka_unit_test(test_no_fix_keeps_reference),
        cmocka_unit_test(test_limits_config),
        cmocka_unit_test(test_app_pgrmv_huge),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
