/* The vehicle filter through the whole app (oa_app_vehicle_config OA_VEHICLE_CAR: strategy
 * vehicle, the GPS grade, the grade decaying through an outage): a drive with a hill, a sensor
 * bias and scale error, and a 90 s GPS outage, fed as ADC codes and Garmin sentences. The same
 * input gives bit-identical solutions, $POAX bytes and CAN frames on a second app instance and
 * on the first one re-initialised after another drive; a different input does not. Every
 * solution has speed >= 0 and |bias| <= the filter's bound, and the filter did the work. */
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
#include "q32_test.h"

#define RATE 10
#define DRIVE_S 600u
#define OUTAGE_FROM_S 300u
#define OUTAGE_TO_S 390u

typedef struct {
    uint64_t hash;          /* FNV-1a over every solution, serial byte and CAN frame, in order */
    uint32_t solutions, serial_bytes, frames;
    double speed_min_mps, bias_abs_max_mps2;
} trace_t;

static void fnv(trace_t *t, const void *data, size_t len)
{
    const uint8_t *p = data;
    for (size_t i = 0; i < len; i++) {
        t->hash = (t->hash ^ p[i]) * 1099511628211ull;
    }
}

static void on_serial(void *ctx, const uint8_t *data, size_t len)
{
    trace_t *t = ctx;
    fnv(t, data, len);
    t->serial_bytes += (uint32_t)len;
}

static int on_can(void *ctx, const oa_can_frame_t *f)
{
    trace_t *t = ctx;
    fnv(t, &f->id, sizeof f->id);
    fnv(t, &f->dlc, 1);
    fnv(t, f->data, f->dlc);
    t->frames++;
    return OA_OK;
}

static void on_solution(void *ctx, const oa_solution_t *sol, const struct oa_gps_obs *gps)
{
    (void)gps;
    trace_t *t = ctx;
    const int64_t fields[] = {sol->tick, sol->speed_mps, sol->distance_m, sol->accel_mps2, sol->bias_mps2,
                              sol->speed_sigma_mps, sol->distance_sigma_m, sol->status, sol->epochs};
    fnv(t, fields, sizeof fields);
    t->solutions++;
    t->speed_min_mps = fmin(t->speed_min_mps, q32d(sol->speed_mps));
    t->bias_abs_max_mps2 = fmax(t->bias_abs_max_mps2, fabs(q32d(sol->bias_mps2)));
}

/* True acceleration of the drive: up to 25 m/s, a 4 % hill from 150 s to 250 s, braking to a
 * stop and a restart inside the outage, a stop at the end. */
static double drive_accel_mps2(uint32_t tick)
{
    const double t = (double)tick / RATE;
    if (t < 25.0) {
        return 1.0;
    }
    if (t >= 330.0 && t < 355.0) {
        return -1.0;
    }
    if (t >= 360.0 && t < 380.0) {
        return 1.25;
    }
    if (t >= 560.0 && t < 585.0) {
        return -1.0;
    }
    return 0.0;
}

static double drive_grade_rad(uint32_t tick)
{
    const double t = (double)tick / RATE;
    return t >= 150.0 && t < 250.0 ? atan(0.04) : 0.0;
}

static oa_app_t app_a, app_b;

static void init_car(oa_app_t *app, trace_t *t)
{
    memset(t, 0, sizeof *t);
    t->hash = 14695981039346656037ull;
    t->speed_min_mps = INFINITY;
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    oa_app_vehicle_config(&cfg, OA_VEHICLE_CAR);
    cfg.hal.ctx = t;
    cfg.hal.serial_write = on_serial;
    cfg.hal.can_send = on_can;
    cfg.hal.on_solution = on_solution;
    assert_int_equal(oa_app_init(app, &cfg), OA_OK);
    oa_app_start(app);
}

/* The drive through app: the sensor reads (1 + k) a + b + g sin(grade), quantised to the
 * 12-bit code of the 3.92 m/s^2/V part around 2.5 V. */
static void run_drive(oa_app_t *app, double bias_mps2, double scale_err)
{
    double speed = 0, altitude = 100.0;
    for (uint32_t tick = 0; tick < DRIVE_S * RATE; tick++) {
        const double a = drive_accel_mps2(tick), grade = drive_grade_rad(tick);
        const double f = (1.0 + scale_err) * a + bias_mps2 + 9.80665 * sin(grade);
        const long code = lround((f / 3.92 + 2.5) * 4096.0 / 5.0);
        oa_app_isr_adc(app, (uint16_t)code, tick);
        while (oa_app_poll(app) != 0u) {
        }
        speed += a / RATE;
        altitude += speed * sin(grade) / RATE;
        const uint32_t s = (tick + 1u) / RATE;
        if ((tick + 1u) % RATE == 0u && (s < OUTAGE_FROM_S || s >= OUTAGE_TO_S)) {
            app_feed_garmin_epoch(app, 36000u + s, speed * cos(grade) * 0.6, speed * cos(grade) * 0.8,
                                  speed * sin(grade), altitude);
        }
    }
}

static void test_vehicle_app_is_deterministic_and_bounded(void **state)
{
    (void)state;
    trace_t first, second, again, other;
    init_car(&app_a, &first);
    assert_int_equal(app_a.nav.cfg.strategy, OA_STRATEGY_VEHICLE);
    assert_int_equal(app_a.grade.cfg.source, OA_GRADE_AUTO);
    run_drive(&app_a, -0.6, 0.05);
    const uint32_t vkf_updates = app_a.nav.vkf.updates;
    init_car(&app_b, &second);
    run_drive(&app_b, -0.6, 0.05);
    /* the first instance after a different drive, re-initialised */
    init_car(&app_a, &other);
    run_drive(&app_a, 0.4, -0.03);
    init_car(&app_a, &again);
    run_drive(&app_a, -0.6, 0.05);
    printf("vkf-app solutions=%u serial_bytes=%u frames=%u vkf_updates=%u hash=%016llx other_hash=%016llx "
           "speed_min_mps=%.4f bias_abs_max_mps2=%.4f bias_mps2=%.4f scale=%.4f\n",
           first.solutions, first.serial_bytes, first.frames, vkf_updates, (unsigned long long)first.hash,
           (unsigned long long)other.hash, first.speed_min_mps, first.bias_abs_max_mps2,
           q32d(app_a.nav.vkf.bias_mps2), q32d(app_a.nav.vkf.scale_err));
    assert_int_equal(first.solutions, DRIVE_S * RATE);
    assert_true(first.serial_bytes > 100000u && first.frames > 10000u);
    assert_memory_equal(&first, &second, sizeof first);
    assert_memory_equal(&first, &again, sizeof first);
    assert_true(other.hash != first.hash);
    /* the filter ran: one update per GPS second outside the outage (the first 2 s of fixes are
     * still in the receiver's latency at the end), and it learnt the sensor */
    assert_true(vkf_updates >= DRIVE_S - (OUTAGE_TO_S - OUTAGE_FROM_S) - 4u);
    assert_true(fabs(q32d(app_a.nav.vkf.bias_mps2) + 0.6) < 0.1);
    /* the bounds, over every solution of all four runs */
    const double bias_max = OA_VKF_BIAS_MAX_MMPS2 / 1000.0;
    const trace_t *all[] = {&first, &second, &other, &again};
    for (size_t i = 0; i < 4; i++) {
        assert_true(all[i]->speed_min_mps >= 0.0);
        assert_true(all[i]->bias_abs_max_mps2 <= bias_max);
    }
}

/* A sensor far outside the bound (a 6 m/s^2 offset, as a tipped-over mount): the output bias is
 * held at the bound and the speed never goes below 0, identically twice. */
static void test_vehicle_app_bias_beyond_bound(void **state)
{
    (void)state;
    trace_t first, second;
    init_car(&app_a, &first);
    run_drive(&app_a, 6.0, 0.0);
    init_car(&app_b, &second);
    run_drive(&app_b, 6.0, 0.0);
    printf("vkf-app-beyond clamps=%u bias_abs_max_mps2=%.5f speed_min_mps=%.4f\n", app_a.nav.vkf.clamps,
           first.bias_abs_max_mps2, first.speed_min_mps);
    assert_memory_equal(&first, &second, sizeof first);
    assert_true(app_a.nav.vkf.clamps > 100u);
    assert_true(first.bias_abs_max_mps2 == OA_VKF_BIAS_MAX_MMPS2 / 1000.0);
    assert_true(first.speed_min_mps >= 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vehicle_app_is_deterministic_and_bounded),
        cmocka_unit_test(test_vehicle_app_bias_beyond_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
