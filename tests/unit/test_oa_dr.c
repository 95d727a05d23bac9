/* Unit tests for oa_dr: the sine against libm over a full turn, a displacement along a
 * course on the local sphere, the sigma growth, and nothing before a fix or course. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "oa_dr.h"

#define Q32 4294967296.0
#define PI 3.14159265358979323846

static oa_q32_t q32(double v)
{
    return (oa_q32_t)llround(v * Q32);
}

static void test_sine(void **state)
{
    (void)state;
    double worst = 0;
    for (int d10 = -7200; d10 <= 7200; d10 += 7) {
        uint32_t flags = 0;
        double deg = d10 / 10.0;
        double got = (double)oa_dr_sin_deg(q32(deg), &flags) / Q32;
        worst = fmax(worst, fabs(got - sin(deg * PI / 180.0)));
        assert_int_equal(flags & OA_FIX_SATURATED, 0);
    }
    assert_true(worst < 4e-6);
}

static void test_displacement(void **state)
{
    (void)state;
    oa_dr_config_t cfg;
    oa_dr_default_config(&cfg);
    oa_dr_t dr;
    assert_int_equal(oa_dr_init(&dr, &cfg), OA_OK);
    assert_int_equal(oa_dr_update(&dr, q32(10), 0), OA_ERR_EMPTY);
    oa_gps_obs_t o;
    memset(&o, 0, sizeof o);
    o.fix_valid = 1;
    o.have = OA_OBS_HAVE_POS | OA_OBS_HAVE_COURSE | OA_OBS_HAVE_SPEED;
    o.lat_ndeg = 22996667000LL;
    o.lon_ndeg = 120218333000LL;
    o.course_deg = q32(63.0);
    o.speed_mps = q32(20.0);
    assert_int_equal(oa_dr_fix(&dr, &o, q32(1000.0), q32(1.0)), OA_OK);
    assert_int_equal(oa_dr_update(&dr, q32(2200.0), q32(4.0)), OA_OK);
    double n = 1200.0 * cos(63.0 * PI / 180.0), e = 1200.0 * sin(63.0 * PI / 180.0);
    double lat = 22.996667 + n / 111132.0, lon = 120.218333 + e / (111320.0 * cos(22.996667 * PI / 180.0));
    double dn = (dr.lat_ndeg * 1e-9 - lat) * 111132.0, de = (dr.lon_ndeg * 1e-9 - lon) * 111320.0 * cos(lat * PI / 180.0);
    assert_true(sqrt(dn * dn + de * de) < 0.05); /* 5 cm over 1.2 km */
    /* sigma: fix 3 m, along 4 - 1 = 3 m, across 1200 m x 1 deg */
    double cross = 1200.0 * PI / 180.0, want = sqrt(9.0 + 9.0 + cross * cross);
    assert_true(fabs((double)dr.sigma_m / Q32 - want) < 1e-3);
    /* slow: the course is kept from before */
    o.speed_mps = q32(0.5);
    o.course_deg = q32(200.0);
    assert_int_equal(oa_dr_fix(&dr, &o, q32(2200.0), q32(4.0)), OA_OK);
    assert_true(fabs((double)dr.course_deg / Q32 - 63.0) < 1e-9);
    o.fix_valid = 0;
    assert_int_equal(oa_dr_fix(&dr, &o, q32(2300.0), q32(4.0)), OA_ERR_EMPTY);
    cfg.fix_sigma_m = 0;
    assert_int_equal(oa_dr_init(&dr, &cfg), OA_ERR_INVAL);
}

/* The course from a PGRMV velocity: against atan2 all round the compass and over speeds from
 * 1 cm/s to 300 m/s; the zero vector; a fix with only east/north (the Garmin GGA + PGRMV
 * set-up) takes its course from them. */
static void test_course_from_velocity(void **state)
{
    (void)state;
    double worst = 0;
    const double speeds[] = {0.01, 0.5, 2.0, 27.5, 300.0};
    for (size_t k = 0; k < sizeof speeds / sizeof speeds[0]; k++) {
        for (int d10 = 0; d10 < 3600; d10 += 3) {
            double deg = d10 / 10.0 + 0.05;
            double e = speeds[k] * sin(deg * PI / 180.0), n = speeds[k] * cos(deg * PI / 180.0);
            double got = (double)oa_dr_course_deg(q32(e), q32(n)) / Q32;
            double want = fmod(atan2((double)q32(e), (double)q32(n)) * 180.0 / PI + 360.0, 360.0);
            double err = fabs(got - want);
            err = fmin(err, 360.0 - err);
            worst = fmax(worst, err);
            assert_true(got >= 0.0 && got < 360.0);
        }
    }
    assert_true(worst < 2e-6); /* 3.5 cm across per km */
    assert_int_equal(oa_dr_course_deg(0, 0), 0);
    assert_true(fabs((double)oa_dr_course_deg(0, q32(-5.0)) / Q32 - 180.0) < 1e-6);
    assert_true(fabs((double)oa_dr_course_deg(q32(-5.0), 0) / Q32 - 270.0) < 1e-6);

    oa_dr_config_t cfg;
    oa_dr_default_config(&cfg);
    oa_dr_t dr;
    assert_int_equal(oa_dr_init(&dr, &cfg), OA_OK);
    oa_gps_obs_t o;
    memset(&o, 0, sizeof o);
    o.fix_valid = 1;
    o.have = OA_OBS_HAVE_POS | OA_OBS_HAVE_VEL_EN | OA_OBS_HAVE_SPEED;
    o.vel_east_mps = q32(-3.0);
    o.vel_north_mps = q32(4.0);
    o.speed_mps = q32(5.0);
    assert_int_equal(oa_dr_fix(&dr, &o, 0, q32(1.0)), OA_OK);
    assert_true(dr.have_course);
    assert_true(fabs((double)dr.course_deg / Q32 - (360.0 - 36.86989764584402)) < 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sine),
        cmocka_unit_test(test_displacement),
        cmocka_unit_test(test_course_from_velocity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
