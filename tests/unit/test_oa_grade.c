/* Unit tests for oa_grade: configuration, names, sin(grade) from PGRMV up and from the GGA
 * altitude rate, smoothing, held and rejected epochs, 3-D speed; and oa_nav_grade: a bias
 * learnt on a hill is the sensor's, not gravity's. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "oa_grade.h"
#include "oa_nav.h"

#if !OA_WITH_LS_STRATEGIES /* the board's options: the LS-strategy cases are not registered */
#pragma GCC diagnostic ignored "-Wunused-function"
#endif

#define Q32 4294967296.0
#define G 9.80665
#define PI 3.14159265358979323846

static double q32d(oa_q32_t v)
{
    return (double)v / Q32;
}

static oa_q32_t q32(double v)
{
    return (oa_q32_t)llround(v * Q32);
}

static oa_grade_t grade;

static void start(oa_grade_source_t source, uint8_t shift)
{
    oa_grade_config_t cfg;
    oa_grade_default_config(&cfg);
    cfg.source = source;
    cfg.smoothing_shift = shift;
    assert_int_equal(oa_grade_init(&grade, &cfg), OA_OK);
}

static oa_gps_obs_t obs_up(double speed, double up)
{
    oa_gps_obs_t o;
    memset(&o, 0, sizeof o);
    o.speed_mps = q32(speed);
    o.vel_up_mps = q32(up);
    o.have = OA_OBS_HAVE_SPEED | OA_OBS_HAVE_VEL_UP;
    o.fix_valid = 1;
    return o;
}

static oa_gps_obs_t obs_alt(double speed, double alt, uint32_t utc_ms)
{
    oa_gps_obs_t o;
    memset(&o, 0, sizeof o);
    o.speed_mps = q32(speed);
    o.alt_m = q32(alt);
    o.utc_ms = utc_ms;
    o.have = OA_OBS_HAVE_SPEED | OA_OBS_HAVE_ALT;
    o.fix_valid = 1;
    return o;
}

static void test_config(void **state)
{
    (void)state;
    oa_grade_config_t cfg;
    oa_grade_default_config(&cfg);
    assert_int_equal(cfg.source, OA_GRADE_OFF);
    assert_int_equal(oa_grade_init(&grade, &cfg), OA_OK);
    oa_grade_config_t bad = cfg;
    bad.smoothing_shift = 7;
    assert_int_equal(oa_grade_init(&grade, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.min_speed_mps = 0;
    assert_int_equal(oa_grade_init(&grade, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.max_sin = OA_Q32_ONE + 1;
    assert_int_equal(oa_grade_init(&grade, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.source = (oa_grade_source_t)9;
    assert_int_equal(oa_grade_init(&grade, &bad), OA_ERR_INVAL);
}

static void test_names(void **state)
{
    (void)state;
    const char *names[] = {"off", "auto", "up", "alt"};
    for (unsigned i = 0; i < 4; i++) {
        oa_grade_source_t s = OA_GRADE_OFF;
        assert_int_equal(oa_grade_source_from_name(names[i], &s), OA_OK);
        assert_int_equal((unsigned)s, i);
        assert_string_equal(oa_grade_source_name(s), names[i]);
    }
    oa_grade_source_t s = OA_GRADE_AUTO;
    assert_int_equal(oa_grade_source_from_name("hill", &s), OA_ERR_INVAL);
    assert_int_equal(s, OA_GRADE_AUTO);
    assert_int_equal(oa_grade_source_from_name(NULL, &s), OA_ERR_INVAL);
    assert_string_equal(oa_grade_source_name((oa_grade_source_t)7), "?");
}

static void test_off_does_nothing(void **state)
{
    (void)state;
    start(OA_GRADE_OFF, 2);
    oa_gps_obs_t o = obs_up(20.0, 1.0);
    assert_int_equal(oa_grade_epoch(&grade, &o), OA_ERR_EMPTY);
    assert_int_equal(oa_grade_sin(&grade), 0);
    uint32_t flags = 0;
    assert_int_equal(oa_grade_speed_3d(&grade, &o, &flags), o.speed_mps); /* horizontal, as the thesis */
}

static void test_vel_up_grade(void **state)
{
    (void)state;
    start(OA_GRADE_VEL_UP, 0);
    const double deg = 3.0, v = 20.0, th = deg * PI / 180.0;
    oa_gps_obs_t o = obs_up(v * cos(th), v * sin(th));
    assert_int_equal(oa_grade_epoch(&grade, &o), OA_OK);
    assert_true(fabs(q32d(oa_grade_sin(&grade)) - sin(th)) < 1e-7);
    uint32_t flags = 0;
    assert_true(fabs(q32d(oa_grade_accel_mps2(&grade, &flags)) - G * sin(th)) < 1e-6);
    assert_true(fabs(q32d(oa_grade_speed_3d(&grade, &o, &flags)) - v) < 1e-6);
    assert_int_equal(flags, 0);
    assert_int_equal(oa_grade_counters(&grade)->updates, 1);
}

static void test_smoothing_converges(void **state)
{
    (void)state;
    start(OA_GRADE_AUTO, 2);
    oa_gps_obs_t flat = obs_up(15.0, 0.0);
    assert_int_equal(oa_grade_epoch(&grade, &flat), OA_OK);
    oa_gps_obs_t hill = obs_up(15.0, 0.75);
    const double target = 0.75 / sqrt(15.0 * 15.0 + 0.75 * 0.75);
    assert_int_equal(oa_grade_epoch(&grade, &hill), OA_OK);
    /* one step of gain 1/4 */
    assert_true(fabs(q32d(oa_grade_sin(&grade)) - target / 4.0) < 1e-7);
    for (int i = 0; i < 60; i++) {
        (void)oa_grade_epoch(&grade, &hill);
    }
    assert_true(fabs(q32d(oa_grade_sin(&grade)) - target) < 1e-6);
}

static void test_slow_and_steep_held(void **state)
{
    (void)state;
    start(OA_GRADE_VEL_UP, 0);
    oa_gps_obs_t o = obs_up(10.0, 0.5);
    assert_int_equal(oa_grade_epoch(&grade, &o), OA_OK);
    oa_q32_t before = oa_grade_sin(&grade);
    oa_gps_obs_t slow = obs_up(0.5, 0.4);
    assert_int_equal(oa_grade_epoch(&grade, &slow), OA_ERR_EMPTY);
    oa_gps_obs_t steep = obs_up(10.0, 6.0);
    assert_int_equal(oa_grade_epoch(&grade, &steep), OA_ERR_RANGE);
    oa_gps_obs_t no_up = obs_up(10.0, 0.0);
    no_up.have = OA_OBS_HAVE_SPEED;
    assert_int_equal(oa_grade_epoch(&grade, &no_up), OA_ERR_EMPTY);
    assert_int_equal(oa_grade_sin(&grade), before);
    const oa_grade_counters_t *c = oa_grade_counters(&grade);
    assert_int_equal(c->held_slow, 1);
    assert_int_equal(c->rejected_steep, 1);
    assert_int_equal(c->no_vertical, 1);
}

static void test_altitude_rate(void **state)
{
    (void)state;
    start(OA_GRADE_ALTITUDE, 0);
    oa_gps_obs_t a = obs_alt(14.0, 30.0, 1000);
    assert_int_equal(oa_grade_epoch(&grade, &a), OA_ERR_EMPTY); /* no pair yet */
    oa_gps_obs_t b = obs_alt(14.0, 30.7, 2000);
    assert_int_equal(oa_grade_epoch(&grade, &b), OA_OK);
    assert_true(fabs(q32d(oa_grade_sin(&grade)) - 0.7 / sqrt(14.0 * 14.0 + 0.49)) < 1e-6);
    /* a gap longer than max_alt_gap_ms gives no rate, but starts a new pair */
    oa_gps_obs_t c = obs_alt(14.0, 40.0, 9000);
    assert_int_equal(oa_grade_epoch(&grade, &c), OA_ERR_EMPTY);
    /* through midnight: 86399.5 s -> 0.5 s is a 1 s step */
    oa_gps_obs_t d = obs_alt(14.0, 40.0, 86399500u);
    (void)oa_grade_epoch(&grade, &d);
    oa_gps_obs_t e = obs_alt(14.0, 39.3, 500u);
    assert_int_equal(oa_grade_epoch(&grade, &e), OA_OK);
    assert_true(q32d(oa_grade_sin(&grade)) < -0.049);
    /* the up source alone ignores altitude; alt ignores PGRMV up */
    oa_gps_obs_t up = obs_up(14.0, 0.7);
    assert_int_equal(oa_grade_epoch(&grade, &up), OA_ERR_EMPTY);
}

/* A car at a constant 15 m/s up a 4 degree hill with a sensor bias of -0.2 m/s^2: the
 * window LS, told the grade, learns -0.2; not told, it learns the sum. */
static double learnt_bias(int tell_grade)
{
    const double th = 4.0 * PI / 180.0, bias = -0.2, v = 15.0;
    static oa_nav_t nav;
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_OK);
    oa_q32_t meas = q32(G * sin(th) + bias);
    uint32_t flags = 0;
    start(OA_GRADE_VEL_UP, 2);
    for (uint32_t tick = 0; tick < 400; tick++) {
        oa_nav_sample(&nav, meas);
        if (nav.tick % 10u == 0u && nav.tick >= 20u) {
            oa_gps_obs_t o = obs_up(v * cos(th), v * sin(th));
            uint32_t obs_tick = nav.tick - 20u;
            if (tell_grade && oa_grade_epoch(&grade, &o) == OA_OK) {
                oa_nav_grade(&nav, oa_grade_accel_mps2(&grade, &flags), obs_tick);
            }
            assert_int_equal(oa_nav_gps(&nav, oa_grade_speed_3d(&grade, &o, &flags), obs_tick), OA_OK);
        }
    }
    oa_solution_t sol;
    oa_nav_solution(&nav, &sol);
    assert_true(fabs(q32d(sol.speed_mps) - v) < 0.01);
    return q32d(sol.bias_mps2);
}

static void test_nav_learns_sensor_not_hill(void **state)
{
    (void)state;
    double with = learnt_bias(1), without = learnt_bias(0);
    assert_true(fabs(with - (-0.2)) < 1e-3);
    assert_true(fabs(without - (-0.2 + G * sin(4.0 * PI / 180.0))) < 1e-3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config),
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_off_does_nothing),
        cmocka_unit_test(test_vel_up_grade),
        cmocka_unit_test(test_smoothing_converges),
        cmocka_unit_test(test_slow_and_steep_held),
        cmocka_unit_test(test_altitude_rate),
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_nav_learns_sensor_not_hill),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
