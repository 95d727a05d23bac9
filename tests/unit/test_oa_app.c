/* Unit tests for oa_app: the whole data path from ISR entry points to HAL callbacks. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "app_feed.h"
#include "oa_app.h"

#if !OA_WITH_LS_STRATEGIES /* the board's options: the LS-strategy cases are not registered */
#pragma GCC diagnostic ignored "-Wunused-function"
#endif

typedef struct {
    char serial[65536];
    size_t serial_len;
    char gps[512];
    size_t gps_len;
    uint32_t frames;
    uint32_t frames_by_offset[8];
    int can_fail;
    uint32_t solutions;
    uint32_t solutions_with_gps;
    oa_solution_t last;
} capture_t;

static void cap_serial(void *ctx, const uint8_t *data, size_t len)
{
    capture_t *c = ctx;
    if (c->serial_len + len < sizeof c->serial) {
        memcpy(&c->serial[c->serial_len], data, len);
        c->serial_len += len;
        c->serial[c->serial_len] = '\0';
    }
}

static void cap_gps(void *ctx, const uint8_t *data, size_t len)
{
    capture_t *c = ctx;
    if (c->gps_len + len < sizeof c->gps) {
        memcpy(&c->gps[c->gps_len], data, len);
        c->gps_len += len;
        c->gps[c->gps_len] = '\0';
    }
}

static int cap_can(void *ctx, const oa_can_frame_t *frame)
{
    capture_t *c = ctx;
    if (c->can_fail) {
        return OA_ERR_IO;
    }
    c->frames++;
    if (!frame->extended && frame->id >= 0x300u && frame->id < 0x308u) {
        c->frames_by_offset[frame->id - 0x300u]++;
    }
    return OA_OK;
}

static void cap_solution(void *ctx, const oa_solution_t *sol, const struct oa_gps_obs *gps)
{
    capture_t *c = ctx;
    c->solutions++;
    c->solutions_with_gps += gps != NULL ? 1u : 0u;
    c->last = *sol;
}

static capture_t cap;
static oa_app_t app;

static void init_app(oa_strategy_t strategy)
{
    memset(&cap, 0, sizeof cap);
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    oa_app_vehicle_config(&cfg, strategy == OA_STRATEGY_VEHICLE ? OA_VEHICLE_CAR : OA_VEHICLE_THESIS);
    cfg.hal.ctx = &cap;
    cfg.hal.serial_write = cap_serial;
    cfg.hal.gps_write = cap_gps;
    cfg.hal.can_send = cap_can;
    cfg.hal.on_solution = cap_solution;
    cfg.nav.strategy = strategy;
    assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
}

static void feed_sample(uint16_t code, uint32_t index)
{
    oa_app_isr_adc(&app, code, index);
    while (oa_app_poll(&app) != 0u) {
    }
}

/* One GPS second of the Garmin pair GGA + PGRMV, speed split 3:4 east/north. */
static void feed_epoch(uint32_t second, int speed_cmps)
{
    char body[100];
    uint32_t hh = (second / 3600u) % 24u, mm = (second / 60u) % 60u, ss = second % 60u;
    snprintf(body, sizeof body, "GPGGA,%02u%02u%02u,2259.000,N,12013.000,E,1,08,0.9,12.0,M,18.0,M,,",
             (unsigned)hh, (unsigned)mm, (unsigned)ss);
    app_feed_sentence(&app, body);
    int east = speed_cmps * 3 / 5, north = speed_cmps * 4 / 5;
    snprintf(body, sizeof body, "PGRMV,%d.%02d,%d.%02d,0.00", east / 100, east % 100, north / 100, north % 100);
    app_feed_sentence(&app, body);
}

static void test_start_sends_setup_and_ready(void **state)
{
    (void)state;
    init_app(OA_STRATEGY_WINDOW);
    oa_app_start(&app);
    assert_non_null(strstr(cap.gps, "$PGRMO,PGRMV,1*"));
    assert_non_null(strstr(cap.gps, "$PGRMO,GPGGA,1*"));
    assert_non_null(strstr(cap.serial, "$POAXR,READY,1*"));
}

/* Constant 10 m/s with a constant accelerometer offset: the window LS must learn the bias
 * the code stands for, and speed must follow GPS. */
static void test_constant_speed_learns_bias(void **state)
{
    (void)state;
    init_app(OA_STRATEGY_WINDOW);
    oa_accel_t acc;
    oa_accel_config_t acfg;
    oa_accel_default_config(&acfg);
    assert_int_equal(oa_accel_init(&acc, &acfg), OA_OK);
    const uint16_t code = 2152; /* about +0.5 m/s^2 */
    uint32_t flags = 0;
    oa_q32_t bias = oa_accel_mps2(&acc, code, &flags);

    uint32_t index = 0;
    for (uint32_t s = 0; s < 30; s++) {
        feed_epoch(43200u + s, 1000);
        for (int k = 0; k < 10; k++) {
            feed_sample(code, index++);
        }
    }
    const oa_app_counters_t *ctr = oa_app_counters(&app);
    assert_int_equal(ctr->samples, 300);
    assert_true(ctr->epochs >= 28);
    assert_int_equal(ctr->lines_rejected, 0);
    assert_int_equal(ctr->sentences_rejected, 0);
    const oa_solution_t *sol = oa_app_solution(&app);
    oa_q32_t bias_err = oa_q32_abs(sol->bias_mps2 - bias);
    oa_q32_t speed_err = oa_q32_abs(sol->speed_mps - OA_Q32_FROM_INT(10));
    assert_true(bias_err < OA_Q32_ONE / 1000);  /* 1 mm/s^2 */
    assert_true(speed_err < OA_Q32_ONE / 100);  /* 1 cm/s */
    assert_true(sol->status & OA_STATUS_GPS_VALID);
    assert_int_equal(cap.solutions, 300);
    assert_true(cap.solutions_with_gps >= 25);
    /* time of day follows the last fix, counted from the tick its velocity was valid at
     * (receive tick - 2 s latency): 12:00:29 plus the 2 s and a bit */
    assert_true(sol->utc_ms >= 43231000u && sol->utc_ms < 43233000u);
    /* CAN: motion and distance every sample, estimator/aiding/diag once a second */
    assert_int_equal(cap.frames_by_offset[0], 300);
    assert_int_equal(cap.frames_by_offset[1], 300);
    assert_int_equal(cap.frames_by_offset[2], 30);
    assert_int_equal(cap.frames_by_offset[4], 30);
    /* serial: one $POAX sentence per sample at the default 10 Hz */
    uint32_t sentences = 0;
    for (const char *p = cap.serial; (p = strstr(p, "$POAX,")) != NULL; p++) {
        sentences++;
    }
    assert_int_equal(sentences, 300);
}

static void test_bad_input_is_counted_and_nothing_lost(void **state)
{
    (void)state;
    init_app(OA_WITH_RLS ? OA_STRATEGY_RLS : OA_STRATEGY_WINDOW); /* RLS: built out on the board */
    uint32_t index = 0;
    feed_epoch(100, 500);
    feed_sample(2048, index++);
    app_feed_text(&app, "$GPGGA,garbage*00\r\n");            /* bad checksum */
    app_feed_text(&app, "\x01\x02\xff$GPVTG,,T,,M,1.0,N,1.8,K*4C\r\n"); /* noise then a line */
    app_feed_sentence(&app, "GPGSV,3,1,12,01,02,003,04");      /* a type the core does not use */
    feed_sample(2048, index++);
    const oa_app_counters_t *ctr = oa_app_counters(&app);
    assert_true(ctr->lines_rejected >= 1);
    assert_int_equal(ctr->sentences_ignored, 1);
    /* a gap of 3 samples: time stays continuous (the sampler fills it), counted */
    index += 3;
    feed_sample(2048, index++);
    assert_int_equal(ctr->samples, 6);
    /* a duplicate is dropped */
    feed_sample(2048, index - 1);
    assert_int_equal(ctr->samples, 6);
    /* the byte ring overflows: counted, and the bytes that fitted are still there */
    for (uint32_t i = 0; i < OA_UART_RING_SIZE + 10u; i++) {
        oa_app_isr_uart_rx(&app, 'x');
    }
    while (oa_app_poll(&app) != 0u) {
    }
    assert_int_equal(ctr->uart_overruns, 10);
    oa_app_isr_uart_overrun(&app);
    (void)oa_app_poll(&app);
    assert_int_equal(ctr->uart_overruns, 11);
    /* the sample ring overflows */
    for (uint32_t i = 0; i < OA_ADC_RING_SIZE + 2u; i++) {
        oa_app_isr_adc(&app, 2048, index++);
    }
    while (oa_app_poll(&app) != 0u) {
    }
    assert_int_equal(ctr->adc_overruns, 2);
}

static void test_can_failure_counted(void **state)
{
    (void)state;
    init_app(OA_STRATEGY_WINDOW);
    cap.can_fail = 1;
    feed_sample(2048, 0);
    assert_true(oa_app_counters(&app)->can_send_failures >= 2);
    cap.can_fail = 0;
    feed_sample(2048, 1);
    assert_int_equal(cap.frames_by_offset[0], 1);
}

static void test_pps_closes_epoch(void **state)
{
    (void)state;
    init_app(OA_STRATEGY_WINDOW);
    feed_epoch(200, 800);
    assert_int_equal(oa_app_counters(&app)->epochs, 0);
    oa_app_isr_pps(&app);
    (void)oa_app_poll(&app);
    assert_int_equal(oa_app_counters(&app)->pps_marks, 1);
    assert_int_equal(oa_app_counters(&app)->epochs, 1);
}

static void test_invalid_config(void **state)
{
    (void)state;
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.nav.window_s = 0;
    assert_int_equal(oa_app_init(&app, &cfg), OA_ERR_INVAL);
    oa_app_default_config(&cfg);
    cfg.line.max_len = OA_NMEA_LINE_MAX + 1;
    assert_int_equal(oa_app_init(&app, &cfg), OA_ERR_INVAL);
    /* every module's configuration is checked by its own init, and the app hands the first
     * refusal back: one bad field each */
    for (int which = 0; which < 16; which++) {
        oa_app_default_config(&cfg);
        switch (which) {
        case 0: cfg.gyro.nrad_per_lsb = 0; break;
        case 1: cfg.latency_est = 3; break;
        case 2: cfg.asf_est = 3; break;
#if OA_WITH_LATENCY_EST
        case 3: cfg.latency.epochs = 1; break;
#else
        case 3: cfg.latency_est = 1; break; /* built out (the board's options): refused */
#endif
#if OA_WITH_DR
        case 4: cfg.dr.fix_sigma_m = 0; break;
#else
        case 4: cfg.dr_output = 1; break; /* built out (the board's options): refused */
#endif
#if OA_WITH_ASF_EST
        case 5: cfg.asf.gate_sigmas = 0; break;
#else
        case 5: cfg.asf_est = 1; break; /* built out (the board's options): refused */
#endif
        case 6: cfg.line.max_len = 5; break;
        case 7: cfg.nmea.max_digits = 0; break;
        case 8: cfg.align.latency_ms = 60001; break;
        case 9: cfg.accel.adc_bits = 7; break;
#if OA_WITH_RLS
        case 10: cfg.nav.rls_jump_sigmas = 21; break;
#else
        case 10: cfg.nav.strategy = OA_STRATEGY_RLS; break; /* built out (the board): refused */
#endif
        case 11: cfg.grade.smoothing_shift = 7; break;
        case 12: cfg.sentence.rate_hz = 0; break;
        case 13: cfg.can.j1939_priority = 8; break;
#if OA_WITH_RLS
        case 14: cfg.nav.rls_accel_noise_mps2 = -1; break;
#else
        case 14: cfg.nav.gate_sigmas = 21; break;
#endif
        default: cfg.nav.sample_rate_hz = 0; break;
        }
        assert_int_equal(oa_app_init(&app, &cfg), OA_ERR_INVAL);
    }
}

/* The delay history must reach back to each GPS speed until its epoch is applied (latency +
 * one epoch; with the latency estimator its widest lag + two epochs): the last setting that
 * fits is taken, the first beyond is refused, naming the field. */
static void test_delay_history_checked(void **state)
{
    (void)state;
    static oa_app_t app;
    oa_app_config_t cfg;
    const uint32_t epoch = OA_SAMPLE_RATE_HZ / OA_GPS_RATE_HZ;
    const uint32_t fits_ticks = OA_DELAY_BUFFER_SAMPLES - 1u - epoch; /* latency + epoch < buffer */
    oa_app_default_config(&cfg);
    cfg.align.latency_ms = fits_ticks * 1000u / OA_SAMPLE_RATE_HZ;
    assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
    assert_null(app.init_refused);
    cfg.align.latency_ms = (fits_ticks + 1u) * 1000u / OA_SAMPLE_RATE_HZ;
    assert_int_equal(oa_app_init(&app, &cfg), OA_ERR_INVAL);
    assert_non_null(app.init_refused);
    assert_non_null(strstr(app.init_refused, "align.latency_ms"));
#if OA_WITH_LATENCY_EST
    if (OA_DELAY_BUFFER_SAMPLES - 1u - 2u * epoch < OA_LATENCY_LAGS_MAX - 1u) {
        oa_app_default_config(&cfg);
        cfg.latency_est = 1;
        cfg.latency.max_lag_ticks = (uint8_t)(OA_DELAY_BUFFER_SAMPLES - 1u - 2u * epoch);
        assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
        cfg.latency.max_lag_ticks++;
        assert_int_equal(oa_app_init(&app, &cfg), OA_ERR_INVAL);
        assert_non_null(strstr(app.init_refused, "latency.max_lag_ticks"));
    }
#endif
}

/* Gyro pitch compensation: 1 deg/s for 10 s is a 10 deg pitch; the navigator takes
 * g sin(10 deg) out of the samples (small-angle sine: within 1e-4 m/s^2); a bad record is
 * counted and the rate held; off, the records are drained and nothing is taken out. */
static void gyro_rec(uint8_t rec[4], int16_t raw)
{
    uint16_t u = (uint16_t)raw;
    rec[0] = (uint8_t)(u >> 8);
    rec[1] = (uint8_t)(u & 0xffu);
    rec[2] = 0;
    rec[3] = (uint8_t)(rec[0] ^ rec[1] ^ rec[2]);
}

static void test_gyro_pitch(void **state)
{
    (void)state;
    for (int on = 0; on < 2; on++) {
        memset(&cap, 0, sizeof cap);
        oa_app_config_t cfg;
        oa_app_default_config(&cfg);
        oa_app_vehicle_config(&cfg, OA_VEHICLE_THESIS); /* the thesis' gyro path: pitch from the start */
        cfg.hal.ctx = &cap;
        cfg.hal.on_solution = cap_solution;
        cfg.gyro_pitch = (uint8_t)on;
        assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
        for (uint32_t i = 0; i < 100; i++) {
            uint8_t rec[4];
            gyro_rec(rec, 100); /* 1.00 deg/s */
            if (i == 50) {
                rec[3] ^= 0xffu; /* a corrupted record: rate held */
            }
            oa_app_isr_gyro(&app, rec, i);
            feed_sample(2048, i);
        }
        double pitch = (double)app.pitch_rad / 4294967296.0;
        double grade = (double)oa_nav_grade_accel(&app.nav) / 4294967296.0;
        if (on) {
            assert_true(fabs(pitch - 10.0 * 3.14159265358979323846 / 180.0) < 1e-6);
            assert_true(fabs(grade - 9.80665 * sin(pitch)) < 1e-4);
            assert_int_equal(app.gyro.counters.bad_check, 1);
            assert_int_equal(app.counters.gyro_missing, 1);
        } else {
            assert_int_equal(app.pitch_rad, 0);
            assert_int_equal(oa_nav_grade_accel(&app.nav), 0);
            assert_int_equal(oa_ring_overruns(&app.gyro_ring), 0);
        }
    }
}

/* The deadband: rates within it integrate as zero (and are counted), a rate outside it
 * integrates in full, so a tilt step passes while the noise on a level road does not. */
static void test_gyro_deadband(void **state)
{
    (void)state;
    memset(&cap, 0, sizeof cap);
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    oa_app_vehicle_config(&cfg, OA_VEHICLE_THESIS); /* the thesis' gyro path: pitch from the start */
    cfg.hal.ctx = &cap;
    cfg.hal.on_solution = cap_solution;
    cfg.gyro_pitch = 1;
    cfg.gyro_deadband_rad_s = (oa_q32_t)(0.075 * 3.14159265358979323846 / 180.0 * 4294967296.0);
    assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
    for (uint32_t i = 0; i < 100; i++) {
        uint8_t rec[4];
        /* +-0.07 deg/s alternating inside the band, then 10 records of 15 deg/s */
        gyro_rec(rec, i < 90 ? (int16_t)((i % 2u) ? 7 : -7) : (int16_t)1500);
        oa_app_isr_gyro(&app, rec, i);
        feed_sample(2048, i);
    }
    double pitch = (double)app.pitch_rad / 4294967296.0;
    assert_true(fabs(pitch - 15.0 * 3.14159265358979323846 / 180.0) < 1e-6);
    assert_int_equal(app.counters.gyro_deadband, 90);
    assert_int_equal(app.counters.gyro_missing, 0);
}

/* Dead-reckoned position out: 20 s of GGA + PGRMV at 10 m/s (course 36.87 deg from the 3:4
 * east/north split), then 10 s without GPS. While GPS is valid nothing but $POAX; coasting,
 * one $INGGA (quality 6, the fix's 8 satellites and 12.0 m) and one $INGST a second, the
 * position advancing along the course (also in the first seconds, before an epoch was used:
 * that is coasting too). */
#if OA_WITH_DR /* built out on the STM32 board (test_oa_app_led checks the refusal) */
static void test_dead_reckoned_position_out(void **state)
{
    (void)state;
    memset(&cap, 0, sizeof cap);
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.hal.ctx = &cap;
    cfg.hal.serial_write = cap_serial;
    cfg.hal.on_solution = cap_solution;
    cfg.dr_output = 1;
    assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
    uint32_t index = 0;
    size_t steady_from = 0;
    for (uint32_t s = 0; s < 30; s++) {
        if (s < 20) {
            feed_epoch(43200u + s, 1000);
        }
        for (int k = 0; k < 10; k++) {
            feed_sample(2048, index++);
        }
        if (s == 7) {
            steady_from = cap.serial_len; /* start-up coasting (first epochs) is over */
        }
        if (s == 19) {
            assert_null(strstr(cap.serial + steady_from, "$INGGA")); /* GPS used: nothing */
        }
    }
    const char *first = strstr(cap.serial + steady_from, "$INGGA,");
    assert_non_null(first);
    unsigned gga = 0, gst = 0;
    double last_north_min = 0;
    for (const char *p = first; (p = strstr(p, "$IN")) != NULL; p++) {
        if (strncmp(p, "$INGGA,", 7) == 0) {
            gga++;
            /* $INGGA,hhmmss.ss,2259.xxxxx,N,12013.xxxxx,E,6,08,,12.0,M,,M,,*hh */
            assert_memory_equal(p + 16, ",2259.", 6);
            assert_memory_equal(p + 29, ",12013.", 7);
            assert_memory_equal(p + 43, ",6,08,,12.0,M,,M,,*", 19);
            double north_min = atof(p + 19); /* the minutes of 22 deg 59.xxxxx */
            assert_true(north_min > last_north_min); /* moving north-east */
            last_north_min = north_min;
        } else if (strncmp(p, "$INGST,", 7) == 0) {
            gst++;
        }
    }
    /* coasting from about 2 epochs after the last one until the end: several seconds */
    assert_true(gga >= 5u && gga <= 10u);
    assert_int_equal(gga, gst);
    assert_true(app.counters.dr_sentences >= gga + gst); /* and those of the start-up */
    /* 8 m/s north for 2 s or more past the fix at 59.000 min: beyond 59.008 */
    assert_true(last_north_min > 59.008);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_start_sends_setup_and_ready),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_constant_speed_learns_bias),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_bad_input_is_counted_and_nothing_lost),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_can_failure_counted),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_pps_closes_epoch),
#endif
        cmocka_unit_test(test_invalid_config),
        cmocka_unit_test(test_delay_history_checked),
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_gyro_pitch),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_gyro_deadband),
#endif
#if OA_WITH_DR
        cmocka_unit_test(test_dead_reckoned_position_out),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
