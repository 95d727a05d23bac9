/* Unit tests for oa_vkf, the vehicle filter [speed, bias, scale error]: every configuration
 * field refused out of range, the first observation seeds the speed, ordering, convergence to a
 * known bias and scale error, the physical bounds (clamps), k not estimated, P a covariance over ten hours and
 * through outages of minutes, a saturation that re-initialises P, and the sigma getters against
 * P; the pitch states (a gyro): the gyro bias and the pitch learnt, 30 s coasts within 3 sigma, the
 * gate on the grade, their settings checked. Synthetic input follows the filter's own model (oa_vkf.h): a = (u - b)(1 - k), so the
 * samples are u = b + a / (1 - k) and the truth is exactly representable by the filter. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "oa_vkf.h"
#include "q32_test.h"

#define RATE 10
#define Q48 281474976710656.0 /* 2^OA_VKF_COV_FRAC */

static double covd(int64_t p)
{
    return (double)p / Q48;
}

static void init_default(oa_vkf_t *vkf)
{
    oa_vkf_config_t cfg;
    oa_vkf_default_config(&cfg);
    assert_int_equal(oa_vkf_init(vkf, &cfg), OA_OK);
}

/* P a covariance: positive diagonal, every 2x2 minor positive (exact, 128 bits), and the
 * 3x3 determinant positive (long double, relative to the diagonal's product). */
static void assert_cov_positive(const oa_vkf_t *v)
{
    assert_true(oa_vkf_cov(v, 0, 0) > 0 && oa_vkf_cov(v, 1, 1) > 0 && oa_vkf_cov(v, 2, 2) > 0);
    assert_true((__int128)oa_vkf_cov(v, 0, 1) * oa_vkf_cov(v, 0, 1) < (__int128)oa_vkf_cov(v, 0, 0) * oa_vkf_cov(v, 1, 1));
    assert_true((__int128)oa_vkf_cov(v, 0, 2) * oa_vkf_cov(v, 0, 2) < (__int128)oa_vkf_cov(v, 0, 0) * oa_vkf_cov(v, 2, 2));
    assert_true((__int128)oa_vkf_cov(v, 1, 2) * oa_vkf_cov(v, 1, 2) < (__int128)oa_vkf_cov(v, 1, 1) * oa_vkf_cov(v, 2, 2));
    long double a = oa_vkf_cov(v, 0, 0), b = oa_vkf_cov(v, 1, 1), c = oa_vkf_cov(v, 2, 2), d = oa_vkf_cov(v, 0, 1), e = oa_vkf_cov(v, 0, 2), f = oa_vkf_cov(v, 1, 2);
    /* correlations, so the determinant is scale free: det(C) = 1 + 2 r01 r02 r12 - r01^2 - r02^2 - r12^2 */
    long double r01 = d / sqrtl(a * b), r02 = e / sqrtl(a * c), r12 = f / sqrtl(b * c);
    long double det = 1 + 2 * r01 * r02 * r12 - r01 * r01 - r02 * r02 - r12 * r12;
    assert_true(det > 0);
}

/* A synthetic drive at RATE Hz: accelerate, cruise, brake, stand, so that both the bias (the
 * cruises and stops) and k (the accelerations) are observable. */
typedef struct {
    double bias_mps2, scale_err; /* the truth, in the filter's convention */
    double speed_mps;            /* true speed */
    oa_q32_t accel_sum;          /* sum of the samples handed to the filter */
    uint32_t tick;
    uint64_t rng;
    double gps_noise_mps;        /* uniform noise of +-sqrt(3) sigma on the GPS speed */
} drive_t;

static double drive_accel_mps2(uint32_t tick)
{
    uint32_t phase = (tick / RATE) % 80u; /* an 80 s cycle */
    if (phase < 10u) {
        return 2.0; /* 0 -> 20 m/s */
    }
    if (phase < 30u) {
        return 0.0;
    }
    if (phase < 40u) {
        return -1.0; /* 20 -> 10 */
    }
    if (phase < 50u) {
        return 0.5; /* 10 -> 15 */
    }
    if (phase < 65u) {
        return -1.0; /* 15 -> 0 */
    }
    return 0.0; /* standing */
}

static double drive_uniform(drive_t *d)
{
    d->rng ^= d->rng << 13;
    d->rng ^= d->rng >> 7;
    d->rng ^= d->rng << 17;
    return (double)(d->rng >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

/* One second of samples; then the GPS speed at the new tick. */
static oa_q32_t drive_second(drive_t *d)
{
    for (int i = 0; i < RATE; i++) {
        double a = drive_accel_mps2(d->tick);
        d->accel_sum += q32_of(d->bias_mps2 + a / (1.0 - d->scale_err));
        d->speed_mps += a / RATE;
        d->tick++;
    }
    return q32_of(d->speed_mps + d->gps_noise_mps * sqrt(3.0) * drive_uniform(d));
}

static void test_default_config_and_every_bad_field(void **state)
{
    (void)state;
    oa_vkf_config_t cfg;
    oa_vkf_default_config(&cfg);
    uint32_t flags = 0;
    assert_int_equal(cfg.sample_rate_hz, OA_SAMPLE_RATE_HZ);
    assert_int_equal(cfg.gps_sigma_mps, oa_q32_from_decimal(OA_VKF_GPS_SIGMA_MMPS, 3, &flags));
    assert_int_equal(cfg.bias_max_mps2, oa_q32_from_decimal(OA_VKF_BIAS_MAX_MMPS2, 3, &flags));
    assert_int_equal(cfg.scale_max, oa_q32_from_decimal(OA_VKF_SCALE_MAX_PPM, 6, &flags));
    assert_int_equal(flags, 0);
    oa_vkf_t vkf;
    assert_int_equal(oa_vkf_init(&vkf, &cfg), OA_OK);
    assert_false(vkf.started);
    assert_int_equal(vkf.updates, 0);
    const oa_q32_t over8 = OA_Q32_FROM_INT(8) + 1, over1 = OA_Q32_ONE + 1;
    /* each field just outside its range, one at a time */
    for (int which = 0; which < 23; which++) {
        oa_vkf_config_t bad = cfg;
        switch (which) {
        case 0: bad.sample_rate_hz = 0; break;
        case 1: bad.sample_rate_hz = 101; break;
        case 2: bad.gps_sigma_mps = 0; break;
        case 3: bad.gps_sigma_mps = over8; break;
        case 4: bad.gps_sigma_mps = 1; break; /* 2.3e-10 m/s: its square is below the covariance LSB */
        case 5: bad.init_speed_sigma_mps = 0; break;
        case 6: bad.init_speed_sigma_mps = over8; break;
        case 7: bad.init_bias_sigma_mps2 = 0; break;
        case 8: bad.init_bias_sigma_mps2 = over8; break;
        case 9: bad.init_scale_sigma = -1; break;
        case 10: bad.init_scale_sigma = over1; break;
        case 11: bad.accel_noise_mps2 = -1; break;
        case 12: bad.accel_noise_mps2 = over8; break;
        case 13: bad.bias_walk_mps2 = -1; break;
        case 14: bad.bias_walk_mps2 = over1; break;
        case 15: bad.scale_walk = -1; break;
        case 16: bad.scale_walk = over1; break;
        case 17: bad.bias_max_mps2 = 0; break;
        case 18: bad.bias_max_mps2 = over8; break;
        case 19: bad.scale_max = -1; break;
        case 20: bad.scale_max = OA_Q32_ONE / 2 + 1; break;
        case 21: bad.jump_sigmas = 21; break;
        default: bad.gps_sigma_mps = -OA_Q32_ONE; break;
        }
        vkf.updates = 12345u;
        assert_int_equal(oa_vkf_init(&vkf, &bad), OA_ERR_INVAL);
        if (which != 4) { /* a range refusal leaves the filter as it was (the format check of case 4 comes after the reset) */
            assert_int_equal(vkf.updates, 12345u);
        }
    }
    /* the edges themselves are accepted */
    oa_vkf_config_t edge = cfg;
    edge.sample_rate_hz = 100;
    edge.gps_sigma_mps = OA_Q32_FROM_INT(8);
    edge.init_speed_sigma_mps = OA_Q32_FROM_INT(8);
    edge.init_bias_sigma_mps2 = OA_Q32_FROM_INT(8);
    edge.init_scale_sigma = OA_Q32_ONE;
    edge.accel_noise_mps2 = OA_Q32_FROM_INT(8);
    edge.bias_walk_mps2 = OA_Q32_ONE;
    edge.scale_walk = OA_Q32_ONE;
    edge.bias_max_mps2 = OA_Q32_FROM_INT(8);
    edge.scale_max = OA_Q32_ONE / 2;
    edge.jump_sigmas = 20;
    assert_int_equal(oa_vkf_init(&vkf, &edge), OA_OK);
    edge.sample_rate_hz = 1;
    edge.init_scale_sigma = 0;
    edge.accel_noise_mps2 = 0;
    edge.bias_walk_mps2 = 0;
    edge.scale_walk = 0;
    edge.scale_max = 0;
    assert_int_equal(oa_vkf_init(&vkf, &edge), OA_OK);
}

static void test_first_update_seeds_speed_then_order(void **state)
{
    (void)state;
    oa_vkf_t vkf;
    init_default(&vkf);
    const oa_q32_t z_mps = q32_of(13.25);
    assert_int_equal(oa_vkf_update(&vkf, 40, OA_Q32_FROM_INT(-7), z_mps), OA_OK);
    assert_true(vkf.started);
    assert_int_equal(vkf.speed_mps, z_mps);
    assert_int_equal(vkf.bias_mps2, 0);
    assert_int_equal(vkf.scale_err, 0);
    assert_int_equal(vkf.tick, 40);
    assert_int_equal(vkf.accel_sum, OA_Q32_FROM_INT(-7));
    assert_int_equal(vkf.updates, 1);
    /* the initial sigmas come back from P (oa_config.h's values) */
    uint32_t flags = 0;
    assert_true(llabs(oa_vkf_speed_sigma(&vkf) - oa_q32_from_decimal(OA_VKF_INIT_SPEED_SIGMA_MMPS, 3, &flags)) <= 2);
    assert_true(llabs(oa_vkf_bias_sigma(&vkf) - oa_q32_from_decimal(OA_VKF_INIT_BIAS_SIGMA_MMPS2, 3, &flags)) <= 2);
    assert_true(llabs(oa_vkf_scale_sigma(&vkf) - oa_q32_from_decimal(OA_VKF_INIT_SCALE_SIGMA_PPM, 6, &flags)) <= 2);
    /* the same tick and an earlier one: refused, counted, nothing else changes */
    oa_vkf_t before = vkf;
    assert_int_equal(oa_vkf_update(&vkf, 40, 0, q32_of(99.0)), OA_ERR_INVAL);
    assert_int_equal(oa_vkf_update(&vkf, 39, 0, q32_of(99.0)), OA_ERR_INVAL);
    assert_int_equal(vkf.rejected_order, 2);
    before.rejected_order = 2;
    assert_memory_equal(&vkf, &before, sizeof vkf);
    /* the next tick is taken: 1 s standing at 13.25 m/s with no acceleration */
    assert_int_equal(oa_vkf_update(&vkf, 50, OA_Q32_FROM_INT(-7), z_mps), OA_OK);
    assert_int_equal(vkf.updates, 2);
    assert_int_equal(vkf.tick, 50);
    assert_true(llabs(vkf.speed_mps - z_mps) <= 2);
    assert_cov_positive(&vkf);
    /* a non-increasing tick after that is still refused */
    assert_int_equal(oa_vkf_update(&vkf, 50, 0, z_mps), OA_ERR_INVAL);
    assert_int_equal(vkf.rejected_order, 3);
    assert_int_equal(vkf.updates, 2);
}

/* Run a drive of `seconds`; returns the largest bias and k errors over the last `tail_s`. */
static void run_drive(oa_vkf_t *vkf, drive_t *d, uint32_t seconds, uint32_t tail_s, double *bias_err_mps2,
                      double *scale_err, double *speed_err_mps)
{
    *bias_err_mps2 = *scale_err = *speed_err_mps = 0;
    for (uint32_t s = 0; s < seconds; s++) {
        oa_q32_t z = s == 0 ? q32_of(d->speed_mps) : drive_second(d);
        assert_int_equal(oa_vkf_update(vkf, d->tick, d->accel_sum, z), OA_OK);
        if (s + tail_s >= seconds) {
            *bias_err_mps2 = fmax(*bias_err_mps2, fabs(q32d(vkf->bias_mps2) - d->bias_mps2));
            *scale_err = fmax(*scale_err, fabs(q32d(vkf->scale_err) - d->scale_err));
            *speed_err_mps = fmax(*speed_err_mps, fabs(q32d(vkf->speed_mps) - d->speed_mps));
        }
    }
}

static void test_converges_to_known_bias_and_scale(void **state)
{
    (void)state;
    /* the real drive's fit (docs/estimation.md) and its mirror */
    const double cases[][2] = {{-1.12, 0.07}, {0.8, -0.12}, {0.0, 0.0}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        for (int noisy = 0; noisy < 2; noisy++) {
            oa_vkf_t vkf;
            init_default(&vkf);
            drive_t d = {.bias_mps2 = cases[c][0], .scale_err = cases[c][1], .rng = 0x9E3779B97F4A7C15ull,
                         .gps_noise_mps = noisy ? 0.2 : 0.0};
            double eb, ek, ev;
            run_drive(&vkf, &d, 2400, 400, &eb, &ek, &ev);
            printf("vkf-converge bias_mps2=%.2f scale=%.2f gps_noise_mps=%.1f worst_2000_to_2400s bias_err_mps2=%.3e "
                   "scale_err=%.3e speed_err_mps=%.3e bias_sigma_mps2=%.3e scale_sigma=%.3e\n",
                   d.bias_mps2, d.scale_err, d.gps_noise_mps, eb, ek, ev, q32d(oa_vkf_bias_sigma(&vkf)),
                   q32d(oa_vkf_scale_sigma(&vkf)));
            if (noisy) { /* within the filter's own 1 sigma (0.03 m/s^2, 0.018) */
                assert_true(eb < 0.03);
                assert_true(ek < 0.02);
                assert_true(ev < 0.5);
            } else {
                /* exact data: the error decays (time constant ~6 min for k), 2e-5 / 2e-4 by 2000 s */
                assert_true(eb < 1e-4);
                assert_true(ek < 1e-3);
                assert_true(ev < 1e-3);
            }
            /* the sigmas shrank from their initial 1 m/s^2 and 0.05 */
            assert_true(q32d(oa_vkf_bias_sigma(&vkf)) < 0.05);
            assert_true(q32d(oa_vkf_scale_sigma(&vkf)) < 0.02);
            assert_int_equal(vkf.clamps, 0);
            assert_int_equal(vkf.reinits, 0);
            assert_int_equal(vkf.fix_flags, 0);
        }
    }
}

static void test_bounds_clamp_and_count(void **state)
{
    (void)state;
    oa_vkf_config_t cfg;
    oa_vkf_default_config(&cfg);
    cfg.bias_max_mps2 = q32_of(0.25);
    cfg.scale_max = q32_of(0.05);
    for (int which = 0; which < 2; which++) {
        oa_vkf_t vkf;
        assert_int_equal(oa_vkf_init(&vkf, &cfg), OA_OK);
        /* the truth beyond one bound, inside the other */
        drive_t d = {.bias_mps2 = which == 0 ? -0.9 : 0.1, .scale_err = which == 0 ? 0.02 : 0.2, .rng = 1};
        double eb, ek, ev;
        run_drive(&vkf, &d, 600, 100, &eb, &ek, &ev);
        printf("vkf-clamp which=%s clamps=%u updates=%u bias_mps2=%.6f scale=%.6f\n", which == 0 ? "bias" : "scale",
               vkf.clamps, vkf.updates, q32d(vkf.bias_mps2), q32d(vkf.scale_err));
        assert_true(vkf.clamps > 0u);
        assert_true(vkf.clamps < vkf.updates);
        if (which == 0) {
            assert_int_equal(vkf.bias_mps2, -cfg.bias_max_mps2); /* held at the bound, exactly */
        } else {
            assert_int_equal(vkf.scale_err, cfg.scale_max);
        }
        assert_true(vkf.bias_mps2 >= -cfg.bias_max_mps2 && vkf.bias_mps2 <= cfg.bias_max_mps2);
        assert_true(vkf.scale_err >= -cfg.scale_max && vkf.scale_err <= cfg.scale_max);
        /* a clamp is the bound doing its job: no overflow flag, no re-initialisation */
        assert_int_equal(vkf.fix_flags, 0);
        assert_int_equal(vkf.reinits, 0);
        assert_cov_positive(&vkf);
    }
}

/* k not estimated (init_scale_sigma 0, oa_vkf.h): the filter is the 2-state [V, b] one, so k
 * stays 0 and so does P's k row and column (no k random walk, no k variance learnt from the
 * speed), the scale sigma is 0 and the [V, b] block is a covariance; on a drive whose truth has
 * k the bias still settles. */
static void test_scale_off_is_two_state(void **state)
{
    (void)state;
    oa_vkf_config_t cfg;
    oa_vkf_default_config(&cfg);
    cfg.init_scale_sigma = 0; /* scale_walk keeps its default: it must not matter */
    for (int with_k = 0; with_k < 2; with_k++) {
        oa_vkf_t vkf;
        assert_int_equal(oa_vkf_init(&vkf, &cfg), OA_OK);
        drive_t d = {.bias_mps2 = 0.3, .scale_err = with_k ? 0.05 : 0.0, .rng = 1, .gps_noise_mps = 0.2};
        assert_int_equal(oa_vkf_update(&vkf, d.tick, d.accel_sum, q32_of(d.speed_mps)), OA_OK);
        for (uint32_t s = 1; s < 900u; s++) {
            oa_q32_t z = drive_second(&d);
            assert_int_equal(oa_vkf_update(&vkf, d.tick, d.accel_sum, z), OA_OK);
            assert_int_equal(vkf.scale_err, 0);
            assert_int_equal(oa_vkf_cov(&vkf, 2, 2), 0);
            assert_int_equal(oa_vkf_cov(&vkf, 0, 2), 0);
            assert_int_equal(oa_vkf_cov(&vkf, 1, 2), 0);
            assert_int_equal(oa_vkf_scale_sigma(&vkf), 0);
            assert_true(oa_vkf_cov(&vkf, 0, 0) > 0 && oa_vkf_cov(&vkf, 1, 1) > 0);
            assert_true((__int128)oa_vkf_cov(&vkf, 0, 1) * oa_vkf_cov(&vkf, 0, 1) < (__int128)oa_vkf_cov(&vkf, 0, 0) * oa_vkf_cov(&vkf, 1, 1));
        }
        assert_int_equal(vkf.reinits, 0);
        assert_int_equal(vkf.clamps, 0);
        assert_true(fabs(q32d(vkf.bias_mps2) - 0.3) < 0.05);
    }
}

/* Ten hours at 1 Hz with GPS noise, and every 40 minutes an outage of 1, 3, 5 or 10 minutes:
 * P is a covariance after every update, never re-initialised, and the filter still knows the
 * bias and k at the end. */
static void test_cov_positive_over_ten_hours_and_outages(void **state)
{
    (void)state;
    oa_vkf_t vkf;
    init_default(&vkf);
    drive_t d = {.bias_mps2 = -1.12, .scale_err = 0.07, .rng = 88172645463325252ull, .gps_noise_mps = 0.2};
    const uint32_t outage_s[] = {60, 180, 300, 600};
    uint32_t outages = 0;
    double p00_after_outage_max = 0, corr_max = 0;
    assert_int_equal(oa_vkf_update(&vkf, d.tick, d.accel_sum, q32_of(d.speed_mps)), OA_OK);
    for (uint32_t s = 1; s < 36000u; s++) {
        oa_q32_t z = drive_second(&d);
        uint32_t in_cycle = s % 2400u;
        uint32_t len = outage_s[(s / 2400u) % 4u];
        bool out = s >= 2400u && in_cycle < len;
        if (out) {
            continue;
        }
        assert_int_equal(oa_vkf_update(&vkf, d.tick, d.accel_sum, z), OA_OK);
        assert_cov_positive(&vkf);
        assert_false(vkf.cov_reinit);
        long double r01 = (long double)oa_vkf_cov(&vkf, 0, 1) / sqrtl((long double)oa_vkf_cov(&vkf, 0, 0) * oa_vkf_cov(&vkf, 1, 1));
        corr_max = fmax(corr_max, fabs((double)r01));
        if (s >= 2400u && in_cycle == len) {
            outages++;
            p00_after_outage_max = fmax(p00_after_outage_max, covd(oa_vkf_cov(&vkf, 0, 0)));
            /* the first fix after the outage brings the speed back within 3 GPS sigmas */
            assert_true(fabs(q32d(vkf.speed_mps) - d.speed_mps) < 0.6);
        }
    }
    printf("vkf-10h updates=%u outages=%u reinits=%u clamps=%u p00_after_outage_max=%.3e |r01|max=%.6f "
           "bias_err_mps2=%.3e scale_err=%.3e speed_sigma_mps=%.3e bias_sigma_mps2=%.3e scale_sigma=%.3e\n",
           vkf.updates, outages, vkf.reinits, vkf.clamps, p00_after_outage_max, corr_max,
           fabs(q32d(vkf.bias_mps2) - d.bias_mps2), fabs(q32d(vkf.scale_err) - d.scale_err),
           q32d(oa_vkf_speed_sigma(&vkf)), q32d(oa_vkf_bias_sigma(&vkf)), q32d(oa_vkf_scale_sigma(&vkf)));
    assert_int_equal(outages, 14);
    assert_int_equal(vkf.reinits, 0);
    assert_int_equal(vkf.fix_flags, 0);
    assert_true(fabs(q32d(vkf.bias_mps2) - d.bias_mps2) < 0.03);
    assert_true(fabs(q32d(vkf.scale_err) - d.scale_err) < 0.02);
}

/* Three minutes without GPS right after the first fix: the speed variance passes the format's
 * 32768 (m/s)^2 (the initial bias sigma of 1 m/s^2 times 200 s, squared), so P is
 * re-initialised, counted and flagged; the next update is clean. */
static void test_saturation_reinitialises(void **state)
{
    (void)state;
    oa_vkf_t vkf;
    init_default(&vkf);
    oa_vkf_t fresh = vkf;
    assert_int_equal(oa_vkf_update(&vkf, 0, 0, OA_Q32_FROM_INT(10)), OA_OK);
    assert_int_equal(oa_vkf_update(&vkf, 200u * RATE, 0, OA_Q32_FROM_INT(10)), OA_OK);
    assert_true(vkf.cov_reinit);
    assert_int_equal(vkf.reinits, 1);
    assert_true((vkf.fix_flags & OA_FIX_SATURATED) != 0u);
    /* P is the initial one again */
    assert_int_equal(oa_vkf_cov(&vkf, 0, 0), oa_vkf_cov(&fresh, 0, 0));
    assert_int_equal(oa_vkf_cov(&vkf, 1, 1), oa_vkf_cov(&fresh, 1, 1));
    assert_int_equal(oa_vkf_cov(&vkf, 2, 2), oa_vkf_cov(&fresh, 2, 2));
    assert_int_equal(oa_vkf_cov(&vkf, 0, 1), 0);
    assert_int_equal(oa_vkf_cov(&vkf, 0, 2), 0);
    assert_int_equal(oa_vkf_cov(&vkf, 1, 2), 0);
    assert_cov_positive(&vkf);
    /* the speed still went to the GPS (a gain of ~1), the bias to its bound at most */
    assert_true(fabs(q32d(vkf.speed_mps) - 10.0) < 1e-3);
    assert_true(llabs(vkf.bias_mps2) <= vkf.cfg.bias_max_mps2);
    assert_int_equal(oa_vkf_update(&vkf, 201u * RATE, 0, OA_Q32_FROM_INT(10)), OA_OK);
    assert_false(vkf.cov_reinit); /* one-shot, per update */
    assert_int_equal(vkf.reinits, 1);
    assert_true((vkf.fix_flags & OA_FIX_SATURATED) != 0u); /* sticky */
    /* a 170 s gap stays inside the format: no re-initialisation */
    oa_vkf_t ok;
    init_default(&ok);
    assert_int_equal(oa_vkf_update(&ok, 0, 0, OA_Q32_FROM_INT(10)), OA_OK);
    assert_int_equal(oa_vkf_update(&ok, 170u * RATE, 0, OA_Q32_FROM_INT(10)), OA_OK);
    assert_int_equal(ok.reinits, 0);
    assert_int_equal(ok.fix_flags, 0);
}

/* isqrt is a floor: sigma^2 <= P < (sigma + 1 LSB)^2 in the getter's resolution; below 2^47
 * (0.5 (m/s)^2) that resolution is 1 Q32 LSB, above it 2^8 LSB. */
static void assert_sigma_of(int64_t p, oa_q32_t sigma)
{
    const unsigned __int128 want = (unsigned __int128)(uint64_t)p << 16; /* sigma in Q32 squared */
    const int64_t lsb = p < ((int64_t)1 << 47) ? 1 : 256;
    assert_true((unsigned __int128)sigma * (uint64_t)sigma <= want);
    assert_true((unsigned __int128)(sigma + lsb) * (uint64_t)(sigma + lsb) > want);
    assert_true(fabs(q32d(sigma) - sqrt(covd(p))) <= 1e-7 * (1 + sqrt(covd(p))));
}

static void test_sigma_getters_match_p(void **state)
{
    (void)state;
    oa_vkf_t vkf;
    init_default(&vkf);
    drive_t d = {.bias_mps2 = 0.4, .scale_err = -0.05, .rng = 5, .gps_noise_mps = 0.2};
    assert_int_equal(oa_vkf_update(&vkf, 0, 0, 0), OA_OK);
    for (uint32_t s = 1; s < 900u; s++) {
        oa_q32_t z = drive_second(&d);
        if (s % 300u < 120u && s > 300u) {
            continue; /* two-minute outages: large P00 */
        }
        assert_int_equal(oa_vkf_update(&vkf, d.tick, d.accel_sum, z), OA_OK);
        assert_sigma_of(oa_vkf_cov(&vkf, 0, 0), oa_vkf_speed_sigma(&vkf));
        assert_sigma_of(oa_vkf_cov(&vkf, 1, 1), oa_vkf_bias_sigma(&vkf));
        assert_sigma_of(oa_vkf_cov(&vkf, 2, 2), oa_vkf_scale_sigma(&vkf));
    }
    /* the getters on hand-set P (the stored upper triangle, row by row: P00 p[0], P11 p[5],
     * P22 p[9] with the pitch states, p[3] and p[5] without): zero and negative give 0, the
     * largest gives 181 m/s */
#define P_DIAG(i) ((i) * OA_VKF_STORED - (i) * ((i) - 1) / 2)
    vkf.p[0] = 0;
    assert_int_equal(oa_vkf_speed_sigma(&vkf), 0);
    vkf.p[0] = -5;
    assert_int_equal(oa_vkf_speed_sigma(&vkf), 0);
    vkf.p[P_DIAG(1)] = INT64_MAX;
    assert_sigma_of(oa_vkf_cov(&vkf, 1, 1), oa_vkf_bias_sigma(&vkf));
    assert_true(fabs(q32d(oa_vkf_bias_sigma(&vkf)) - 181.02) < 0.01);
    vkf.p[P_DIAG(2)] = ((int64_t)1 << 47) - 1;
    assert_sigma_of(oa_vkf_cov(&vkf, 2, 2), oa_vkf_scale_sigma(&vkf));
    vkf.p[P_DIAG(2)] = (int64_t)1 << 47;
    assert_sigma_of(oa_vkf_cov(&vkf, 2, 2), oa_vkf_scale_sigma(&vkf));
}

/* The pitch states (pitch_on), driven the way oa_app drives them: each sample, the nominal pitch
 * carried by the bias-corrected gyro leaves the accelerometer as g sin(pitch); each epoch the raw
 * gyro angle, the GPS speed and the GPS grade go in, and the nominal pitch restarts from the
 * filter's. The road climbs and falls (a 0.05 rad hill every 100 s), the gyro reads the true
 * pitch rate plus a bias of W_TRUE; the filter must learn b, the gyro bias and the pitch, and
 * keep the speed within 3 sigma through 30 s outages. */
#define W_TRUE 0.002 /* rad/s, 0.11 deg/s: a MEMS gyro's bias */
#define PI_D 3.14159265358979323846
#if OA_WITH_VKF_PITCH
static double road_pitch_rad(double t_s)
{
    return 0.05 * sin(2.0 * PI_D * t_s / 100.0);
}

static void test_pitch_states_learn_gyro_bias_and_coast(void **state)
{
    (void)state;
    oa_vkf_config_t cfg;
    oa_vkf_default_config(&cfg);
    cfg.pitch_on = 1;
    oa_vkf_t vkf;
    assert_int_equal(oa_vkf_init(&vkf, &cfg), OA_OK);
    const double g = OA_GRAVITY_UMPS2 / 1e6, b_true = -0.4;
    double v = 15.0, angle_raw = 0.0, pitch_nom = 0.0, a_sum = 0.0;
    uint32_t tick = 0;
    double worst_sigmas = 0.0, worst_err = 0.0;
    assert_int_equal(oa_vkf_grade(&vkf, 0, q32_of(15.0), false), OA_ERR_INVAL); /* no update yet */
    assert_int_equal(oa_vkf_update(&vkf, tick, 0, q32_of(v)), OA_OK);
    for (uint32_t s = 1; s <= 900u; s++) {
        const bool outage = s % 300u >= 270u; /* 30 s without GPS every 5 min */
        for (int i = 0; i < RATE; i++) {
            const double t = (double)tick / RATE;
            const double accel = 0.3 * sin(2.0 * PI_D * t / 37.0); /* speeding up and slowing */
            const double th = road_pitch_rad(t);
            const double rate = (road_pitch_rad(t + 1.0 / RATE) - th) * RATE + W_TRUE;
            a_sum += accel + b_true + g * sin(th) - g * sin(pitch_nom);
            v += accel / RATE;
            angle_raw += rate / RATE;
            pitch_nom += (rate - q32d(vkf.gyro_bias_rad_s)) / RATE;
            tick++;
        }
        if (outage) {
            /* the coast: the speed the filter predicts against the truth, in its own sigma */
            const double pred = q32d(vkf.speed_mps) + (a_sum - q32d(vkf.accel_sum) -
                                                        q32d(vkf.bias_mps2) * (tick - vkf.tick)) / RATE;
            uint32_t fl = 0;
            const double sigma = q32d(oa_vkf_coast_sigma(&vkf, tick - vkf.tick, q32_of(pred - q32d(vkf.speed_mps)), 0, 0, &fl));
            worst_sigmas = fmax(worst_sigmas, fabs(pred - v) / sigma);
            worst_err = fmax(worst_err, fabs(pred - v));
            continue;
        }
        oa_vkf_set_gyro_angle(&vkf, q32_of(angle_raw));
        assert_int_equal(oa_vkf_update(&vkf, tick, q32_of(a_sum), q32_of(v)), OA_OK);
        assert_int_equal(oa_vkf_grade(&vkf, q32_of(sin(road_pitch_rad((double)tick / RATE))), q32_of(v), false), OA_OK);
        pitch_nom = q32d(vkf.pitch_rad);
    }
    const double w_sigma = sqrt(covd(oa_vkf_cov(&vkf, OA_VKF_W, OA_VKF_W)));
    print_message("pitch states: b %.4f (true %.2f), gyro bias %.6f +- %.6f rad/s (true %.3f), pitch err %.5f rad, "
                  "coast err max %.3f m/s = %.2f sigma, %u grades\n",
                  q32d(vkf.bias_mps2), b_true, q32d(vkf.gyro_bias_rad_s), w_sigma, W_TRUE,
                  q32d(vkf.pitch_rad) - road_pitch_rad((double)tick / RATE), worst_err, worst_sigmas, vkf.grade_updates);
    assert_true(fabs(q32d(vkf.bias_mps2) - b_true) < 0.02);
    assert_true(fabs(q32d(vkf.gyro_bias_rad_s) - W_TRUE) < 3.0 * w_sigma + 1e-4);
    assert_true(fabs(q32d(vkf.pitch_rad) - road_pitch_rad((double)tick / RATE)) < 0.005);
    assert_true(worst_sigmas < 3.0);
    assert_true(worst_err < 1.0);
    assert_int_equal(vkf.reinits, 0);
    assert_int_equal(vkf.grade_gated, 0);
    /* a grade 20 sigma off is refused by the gate and counted, the state untouched */
    const oa_q32_t th_before = vkf.pitch_rad;
    assert_int_equal(oa_vkf_grade(&vkf, q32_of(0.25), q32_of(v), false), OA_ERR_RANGE);
    assert_int_equal(vkf.grade_gated, 1);
    assert_int_equal(vkf.pitch_rad, th_before);
}

/* The pitch settings are checked only with pitch_on, each one refused out of range; the grade
 * measurement needs pitch_on. */
static void test_pitch_config_checked(void **state)
{
    (void)state;
    oa_vkf_config_t cfg;
    oa_vkf_t vkf;
    oa_vkf_default_config(&cfg);
    assert_int_equal(cfg.pitch_on, 0);
    cfg.init_pitch_sigma_rad = 0; /* ignored while pitch_on is 0 */
    assert_int_equal(oa_vkf_init(&vkf, &cfg), OA_OK);
    assert_int_equal(oa_vkf_update(&vkf, 0, 0, 0), OA_OK);
    assert_int_equal(oa_vkf_grade(&vkf, 0, q32_of(10.0), false), OA_ERR_INVAL);
    oa_vkf_config_t bad[9];
    for (int i = 0; i < 9; i++) {
        oa_vkf_default_config(&bad[i]);
        bad[i].pitch_on = 1;
    }
    bad[0].init_pitch_sigma_rad = 0;
    bad[1].init_gyro_bias_sigma_rad_s = -1;
    bad[2].pitch_walk_rad = OA_Q32_ONE + 1;
    bad[3].gyro_bias_walk_rad_s = -1;
    bad[4].gyro_bias_max_rad_s = 0;
    bad[5].grade_up_sigma_mps = 0;
    bad[6].grade_alt_sigma_mps = OA_Q32_FROM_INT(9);
    bad[7].grade_gate_sigmas = 0;
    bad[8].pitch_on = 2;
    for (int i = 0; i < 9; i++) {
        assert_int_equal(oa_vkf_init(&vkf, &bad[i]), OA_ERR_INVAL);
    }
    oa_vkf_default_config(&cfg);
    cfg.pitch_on = 1;
    assert_int_equal(oa_vkf_init(&vkf, &cfg), OA_OK);
    assert_true(oa_vkf_pitch_sigma(&vkf) > 0);
}
#else
/* Built without the pitch states (OA_WITH_VKF_PITCH 0, the STM32 board's options; the
 * host-board preset runs this): pitch_on is refused, the 3-state filter still runs. */
static void test_pitch_built_out_is_refused(void **state)
{
    (void)state;
    oa_vkf_config_t cfg;
    oa_vkf_t vkf;
    oa_vkf_default_config(&cfg);
    assert_int_equal(cfg.pitch_on, 0);
    assert_int_equal(oa_vkf_init(&vkf, &cfg), OA_OK);
    assert_int_equal(OA_VKF_STORED, 3);
    cfg.pitch_on = 1;
    assert_int_equal(oa_vkf_init(&vkf, &cfg), OA_ERR_INVAL);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_config_and_every_bad_field),
        cmocka_unit_test(test_first_update_seeds_speed_then_order),
        cmocka_unit_test(test_converges_to_known_bias_and_scale),
        cmocka_unit_test(test_bounds_clamp_and_count),
        cmocka_unit_test(test_scale_off_is_two_state),
        cmocka_unit_test(test_cov_positive_over_ten_hours_and_outages),
        cmocka_unit_test(test_saturation_reinitialises),
        cmocka_unit_test(test_sigma_getters_match_p),
#if OA_WITH_VKF_PITCH
        cmocka_unit_test(test_pitch_states_learn_gyro_bias_and_coast),
        cmocka_unit_test(test_pitch_config_checked),
#else
        cmocka_unit_test(test_pitch_built_out_is_refused),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
