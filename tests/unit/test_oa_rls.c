/* Unit tests for oa_rls: configuration, first epoch, ordering, a 10-hour run that must keep
 * P symmetric positive definite at every one of its 36 000 epochs, forced re-initialisation,
 * and the edges of the Q ranges. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "oa_nav.h"
#include "oa_rls.h"

#define RATE 10
#define Q32 4294967296.0

#if OA_WITH_RLS
static double q32d(oa_q32_t v)
{
    return (double)v / Q32;
}

static void init_rls(oa_rls_t *rls)
{
    oa_rls_config_t cfg;
    oa_rls_default_config(&cfg);
    assert_int_equal(oa_rls_init(rls, &cfg), OA_OK);
}

static void test_default_config_and_init(void **state)
{
    (void)state;
    oa_rls_config_t cfg;
    oa_rls_default_config(&cfg);
    uint32_t flags = 0;
    assert_int_equal(cfg.sample_rate_hz, OA_SAMPLE_RATE_HZ);
    assert_int_equal(cfg.lambda, oa_q32_from_decimal(OA_RLS_LAMBDA_PPM, 6, &flags));
    assert_int_equal(cfg.gps_sigma_mps, oa_q32_from_decimal(OA_RLS_GPS_SIGMA_MMPS, 3, &flags));
    oa_rls_t rls;
    assert_int_equal(oa_rls_init(&rls, &cfg), OA_OK);
    assert_false(rls.started);
    assert_true(oa_rls_cov_valid(&rls));
    oa_rls_config_t bad = cfg;
    bad.lambda = OA_Q32_ONE + 1;
    assert_int_equal(oa_rls_init(&rls, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.lambda = OA_Q32_ONE / 2;
    assert_int_equal(oa_rls_init(&rls, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.gps_sigma_mps = 0;
    assert_int_equal(oa_rls_init(&rls, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.gps_sigma_mps = 1; /* 2.3e-10 m/s: its square is below the covariance LSB */
    assert_int_equal(oa_rls_init(&rls, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.init_bias_sigma_mps2 = OA_Q32_FROM_INT(9);
    assert_int_equal(oa_rls_init(&rls, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.sample_rate_hz = 0;
    assert_int_equal(oa_rls_init(&rls, &bad), OA_ERR_INVAL);
}

static void test_first_epoch_and_order(void **state)
{
    (void)state;
    oa_rls_t rls;
    init_rls(&rls);
    const oa_q32_t z = OA_Q32_FROM_INT(-4); /* reversing */
    assert_int_equal(oa_rls_update(&rls, 20, OA_Q32_FROM_INT(7), z), OA_OK);
    assert_true(rls.started);
    assert_int_equal(rls.speed_mps, z);
    assert_int_equal(rls.bias_mps2, 0);
    uint32_t flags = 0;
    /* the initial sigmas come back from P */
    oa_q32_t s0 = oa_q32_from_decimal(OA_RLS_INIT_SPEED_SIGMA_MMPS, 3, &flags);
    assert_true(llabs(oa_rls_speed_sigma(&rls) - s0) <= 2);
    oa_q32_t b0 = oa_q32_from_decimal(OA_RLS_INIT_BIAS_SIGMA_MMPS2, 3, &flags);
    assert_true(llabs(oa_rls_bias_sigma(&rls) - b0) <= 2);
    assert_int_equal(oa_rls_update(&rls, 20, 0, z), OA_ERR_INVAL);
    assert_int_equal(oa_rls_update(&rls, 19, 0, z), OA_ERR_INVAL);
    assert_int_equal(rls.rejected_order, 2);
    assert_int_equal(rls.updates, 1);
}

/* 36 000 epochs (10 h at 1 Hz) of a constant bias and a varying speed with GPS noise. P
 * must stay SPD at every epoch with no repair and no re-init, and the bias must converge. */
static void ten_hours(int64_t lambda_ppm)
{
    oa_rls_t rls;
    oa_rls_config_t cfg;
    uint32_t flags = 0;
    oa_rls_default_config(&cfg);
    cfg.lambda = oa_q32_from_decimal(lambda_ppm, 6, &flags);
    assert_int_equal(oa_rls_init(&rls, &cfg), OA_OK);
    const oa_q32_t bias = oa_q32_from_decimal(-180, 3, &flags); /* thesis level run, -0.18 */
    oa_q32_t accel_sum = 0;
    oa_q32_t true_speed = 0;
    uint64_t x = 88172645463325252ull;
    double worst_bias_err_last_hour = 0;
    oa_q32_t p11_min = INT64_MAX;
    for (uint32_t epoch = 0; epoch < 36000u; epoch++) {
        /* one second of true acceleration, piecewise constant, plus the bias */
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        oa_q32_t true_accel = ((oa_q32_t)((epoch / 60u) % 5u) - 2) * OA_Q32_ONE / 4; /* -0.5..0.5 */
        if ((true_speed > OA_Q32_FROM_INT(40) && true_accel > 0) || (true_speed < OA_Q32_FROM_INT(-5) && true_accel < 0)) {
            true_accel = 0;
        }
        accel_sum += RATE * (true_accel + bias);
        true_speed += true_accel;
        int64_t noise_mm = (int64_t)(x >> 58) - 32;
        oa_q32_t z = true_speed + oa_q32_from_decimal(noise_mm, 3, &flags);
        assert_int_equal(oa_rls_update(&rls, 20u + epoch * RATE, accel_sum, z), OA_OK);
        assert_true(oa_rls_cov_valid(&rls));
        assert_false(rls.cov_reinit);
        if (rls.p11 < p11_min) {
            p11_min = rls.p11;
        }
        if (epoch >= 32400u) {
            double e = fabs(q32d(rls.bias_mps2) - q32d(bias));
            worst_bias_err_last_hour = e > worst_bias_err_last_hour ? e : worst_bias_err_last_hour;
        }
    }
    assert_int_equal(rls.reinits, 0);
    assert_int_equal(rls.det_repairs, 0);
    assert_int_equal(rls.updates, 36000);
    assert_int_equal(rls.fix_flags, 0);
    /* even the default short memory keeps the bias within 0.05 m/s^2 of the truth */
    assert_true(worst_bias_err_last_hour < 0.05);
    printf("rls-10h lambda=0.%06lld epochs=36000 reinits=%u det_repairs=%u p11_min=%.3e worst_bias_err_last_hour=%.3e "
           "speed_sigma=%.3e bias_sigma=%.3e\n",
           (long long)lambda_ppm, rls.reinits, rls.det_repairs, (double)p11_min / 72057594037927936.0, worst_bias_err_last_hour,
           q32d(oa_rls_speed_sigma(&rls)), q32d(oa_rls_bias_sigma(&rls)));
}

static void test_ten_hours_stays_positive_definite(void **state)
{
    (void)state;
    ten_hours(OA_RLS_LAMBDA_PPM);
    ten_hours(999000); /* long memory: the smallest P11, the hardest case for the format */
}

static void test_long_gap_reinitialises(void **state)
{
    (void)state;
    oa_rls_t rls;
    init_rls(&rls);
    assert_int_equal(oa_rls_update(&rls, 0, 0, 0), OA_OK);
    /* 3 hours without GPS: dt^2 P11 passes the 128 (m/s)^2 range, P is re-initialised */
    assert_int_equal(oa_rls_update(&rls, 3u * 3600u * RATE, 0, 0), OA_OK);
    assert_true(rls.cov_reinit);
    assert_int_equal(rls.reinits, 1);
    assert_true(oa_rls_cov_valid(&rls));
    assert_true(rls.fix_flags & OA_FIX_SATURATED);
    /* the next ordinary epoch is clean again */
    assert_int_equal(oa_rls_update(&rls, 3u * 3600u * RATE + RATE, 0, 0), OA_OK);
    assert_false(rls.cov_reinit);
}

static void test_cov_valid_detects_indefinite(void **state)
{
    (void)state;
    oa_rls_t rls;
    init_rls(&rls);
    rls.p01 = rls.p00; /* P00 = P11 = P01: det = 0 */
    assert_false(oa_rls_cov_valid(&rls));
    rls.p01 = 0;
    rls.p11 = 0;
    assert_false(oa_rls_cov_valid(&rls));
    /* an update repairs it (floor and P01 shrink) or re-initialises: either way SPD after */
    rls.p11 = 1;
    rls.p01 = rls.p00;
    assert_int_equal(oa_rls_update(&rls, 0, 0, 0), OA_OK);
    /* P00 = 1, P01 = 0.5, P11 = 1 LSB: after one second F P F^T has P00 ~ 0 against a
     * correlation of 0.5, which no floor makes definite */
    rls.p00 = (int64_t)1 << OA_RLS_COV_FRAC;
    rls.p01 = (int64_t)1 << (OA_RLS_COV_FRAC - 1);
    rls.p11 = 1;
    assert_int_equal(oa_rls_update(&rls, 10, 0, 0), OA_OK);
    assert_true(oa_rls_cov_valid(&rls));
    assert_true(rls.det_repairs + rls.reinits >= 1u);
}

static void test_edges_of_q_ranges(void **state)
{
    (void)state;
    /* +-200 m/s and +-20 m/s^2: the filter learns the bias without saturating */
    for (int sign = -1; sign <= 1; sign += 2) {
        oa_rls_t rls;
        init_rls(&rls);
        const oa_q32_t speed = sign * OA_Q32_FROM_INT(200);
        const oa_q32_t bias = -sign * OA_Q32_FROM_INT(20);
        oa_q32_t accel_sum = 0;
        for (uint32_t epoch = 0; epoch < 300u; epoch++) {
            assert_int_equal(oa_rls_update(&rls, epoch * RATE, accel_sum, speed), OA_OK);
            accel_sum += RATE * bias;
        }
        assert_int_equal(rls.fix_flags, 0);
        assert_true(fabs(q32d(rls.bias_mps2) - q32d(bias)) < 1e-6);
        assert_true(fabs(q32d(rls.speed_mps) - q32d(speed)) < 1e-6);
    }
}

/* Process noise (lambda 1): the filter is a Kalman filter. Checked epoch by epoch against the
 * same filter in double (F P F^T + Q with Q = dk q_v + q_b [dt^3/3, -dt^2/2; -dt^2/2, dt],
 * Joseph update), on an input with a bias step; and with noise the steady speed sigma stays
 * above the plain RLS's (the speed random-walks between epochs). Negative noise is refused. */
static void test_process_noise_is_a_kalman_filter(void **state)
{
    (void)state;
    oa_rls_config_t cfg;
    oa_rls_default_config(&cfg);
    cfg.lambda = OA_Q32_ONE;
    cfg.accel_noise_mps2 = (oa_q32_t)(0.085 * Q32);
    cfg.bias_walk_mps2 = (oa_q32_t)(0.003 * Q32);
    oa_rls_t rls, plain;
    assert_int_equal(oa_rls_init(&rls, &cfg), OA_OK);
    oa_rls_config_t pcfg = cfg;
    pcfg.accel_noise_mps2 = 0;
    pcfg.bias_walk_mps2 = 0;
    assert_int_equal(oa_rls_init(&plain, &pcfg), OA_OK);
    const double r = q32d(cfg.gps_sigma_mps) * q32d(cfg.gps_sigma_mps);
    const double qv = (0.085 / RATE) * (0.085 / RATE), qb = 0.003 * 0.003;
    double v = 0, b = 0, p00 = 0, p01 = 0, p11 = 0;
    oa_q32_t accel_sum = 0;
    for (uint32_t e = 0; e < 600; e++) {
        uint32_t tick = e * RATE;
        double truth_bias = e < 300 ? -0.2 : 0.3;
        double z = 10.0 + 0.01 * (double)(e % 7);
        if (e > 0) {
            for (int i = 0; i < RATE; i++) {
                accel_sum += (oa_q32_t)(truth_bias * Q32);
            }
        }
        assert_int_equal(oa_rls_update(&rls, tick, accel_sum, (oa_q32_t)(z * Q32)), OA_OK);
        assert_int_equal(oa_rls_update(&plain, tick, accel_sum, (oa_q32_t)(z * Q32)), OA_OK);
        if (e == 0) {
            v = z;
            p00 = q32d(cfg.init_speed_sigma_mps) * q32d(cfg.init_speed_sigma_mps);
            p11 = q32d(cfg.init_bias_sigma_mps2) * q32d(cfg.init_bias_sigma_mps2);
            continue;
        }
        const double dt = 1.0, dk = RATE;
        v += (truth_bias * RATE - b * dk) / RATE;
        double n00 = p00 - 2 * dt * p01 + dt * dt * p11 + dk * qv + qb * dt * dt * dt / 3;
        double n01 = p01 - dt * p11 - qb * dt * dt / 2;
        double n11 = p11 + qb * dt;
        double sres = n00 + r, k0 = n00 / sres, k1 = n01 / sres, inn = z - v;
        v += k0 * inn;
        b += k1 * inn;
        p00 = (1 - k0) * (1 - k0) * n00 + k0 * k0 * r;
        p01 = (1 - k0) * (n01 - k1 * n00) + k0 * k1 * r;
        p11 = n11 - 2 * k1 * n01 + k1 * k1 * sres;
        assert_true(fabs(q32d(rls.speed_mps) - v) < 1e-6);
        assert_true(fabs(q32d(rls.bias_mps2) - b) < 1e-7);
        assert_true(fabs(q32d(oa_rls_speed_sigma(&rls)) - sqrt(p00)) < 1e-6);
        assert_true(fabs(q32d(oa_rls_bias_sigma(&rls)) - sqrt(p11)) < 1e-6);
        assert_true(oa_rls_cov_valid(&rls));
    }
    assert_int_equal(rls.reinits, 0);
    assert_true(oa_rls_speed_sigma(&rls) > oa_rls_speed_sigma(&plain));
    oa_rls_config_t bad = cfg;
    bad.accel_noise_mps2 = -1;
    assert_int_equal(oa_rls_init(&rls, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.bias_walk_mps2 = OA_Q32_FROM_INT(9);
    assert_int_equal(oa_rls_init(&rls, &bad), OA_ERR_INVAL);
}

/* Bias-jump detection: a Kalman filter (lambda 1, small process noise) settled on a bias of
 * -0.2 m/s^2 meets a 15-degree tilt step (+2.54 m/s^2). With jump_sigmas 3 the jump is found
 * within OA_RLS_JUMP_EPOCHS + 1 epochs and the bias is within 0.05 m/s^2 ten epochs later; without it
 * the same filter is still more than 0.5 m/s^2 off. A single outlier does not count as a jump.
 * jump_sigmas above 20 is refused. */
static void test_bias_jump_detection(void **state)
{
    (void)state;
    double bias_after[2] = {0, 0};
    for (int on = 0; on < 2; on++) {
        oa_rls_config_t cfg;
        oa_rls_default_config(&cfg);
        cfg.lambda = OA_Q32_ONE;
        cfg.accel_noise_mps2 = (oa_q32_t)(0.02 * Q32);
        cfg.bias_walk_mps2 = (oa_q32_t)(0.0005 * Q32);
        cfg.jump_sigmas = on ? 3u : 0u;
        oa_rls_t rls;
        assert_int_equal(oa_rls_init(&rls, &cfg), OA_OK);
        oa_q32_t accel_sum = 0;
        uint32_t jump_epoch = 0;
        for (uint32_t e = 0; e < 130; e++) {
            /* constant 20 m/s: the accelerometer reads only its bias */
            double bias = e <= 100 ? -0.2 : 2.3366;
            if (e > 0) {
                accel_sum += (oa_q32_t)(bias * RATE * Q32);
            }
            double z = 20.0 + (e == 50 ? 1.5 : 0.0); /* one outlier at epoch 50 */
            assert_int_equal(oa_rls_update(&rls, e * RATE, accel_sum, (oa_q32_t)(z * Q32)), OA_OK);
            if (e == 60) {
                assert_int_equal(rls.jumps, 0); /* the outlier alone was not a jump */
            }
            if (rls.jumps == 1u && jump_epoch == 0u) {
                jump_epoch = e;
            }
            if (e == 101 + OA_RLS_JUMP_EPOCHS + 10) {
                bias_after[on] = q32d(rls.bias_mps2);
            }
        }
        if (on) {
            assert_int_equal(rls.jumps, 1);
            assert_true(jump_epoch >= 101u && jump_epoch <= 101u + OA_RLS_JUMP_EPOCHS);
        } else {
            assert_int_equal(rls.jumps, 0);
        }
    }
    assert_true(fabs(bias_after[1] - 2.3366) < 0.05);
    assert_true(fabs(bias_after[0] - 2.3366) > 0.5);
    oa_rls_config_t bad;
    oa_rls_default_config(&bad);
    bad.jump_sigmas = 21;
    oa_rls_t rls;
    assert_int_equal(oa_rls_init(&rls, &bad), OA_ERR_INVAL);
    /* each range edge of the configuration, one at a time */
    const oa_q32_t nine = OA_Q32_FROM_INT(9);
    for (int which = 0; which < 12; which++) {
        oa_rls_default_config(&bad);
        switch (which) {
        case 0: bad.sample_rate_hz = 101; break;
        case 1: bad.gps_sigma_mps = nine; break;
        case 2: bad.init_speed_sigma_mps = 0; break;
        case 3: bad.init_speed_sigma_mps = nine; break;
        case 4: bad.init_bias_sigma_mps2 = 0; break;
        case 5: bad.accel_noise_mps2 = -1; break;
        case 6: bad.accel_noise_mps2 = nine; break;
        case 7: bad.bias_walk_mps2 = -1; break;
        case 8: bad.bias_walk_mps2 = nine; break;
        case 9: bad.lambda = OA_Q32_ONE / 2; break;
        case 10: bad.gps_sigma_mps = -1; break;
        default: bad.jump_sigmas = 255; break;
        }
        assert_int_equal(oa_rls_init(&rls, &bad), OA_ERR_INVAL);
    }
    oa_rls_default_config(&bad);
    bad.jump_sigmas = 20;
    bad.accel_noise_mps2 = OA_Q32_FROM_INT(8);
    bad.bias_walk_mps2 = OA_Q32_FROM_INT(8);
    assert_int_equal(oa_rls_init(&rls, &bad), OA_OK); /* the edges themselves are fine */
}

#else
/* Built without RLS (OA_WITH_RLS 0, the STM32 board's options; the host-board preset runs
 * this): the navigator refuses the strategy, and takes the others. */
static void test_built_out_strategy_refused(void **state)
{
    (void)state;
    oa_nav_config_t cfg;
    static oa_nav_t nav;
    oa_nav_default_config(&cfg);
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_OK);
    cfg.strategy = OA_STRATEGY_RLS;
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_ERR_INVAL);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
#if OA_WITH_RLS
        cmocka_unit_test(test_default_config_and_init),
        cmocka_unit_test(test_first_epoch_and_order),
        cmocka_unit_test(test_ten_hours_stays_positive_definite),
        cmocka_unit_test(test_long_gap_reinitialises),
        cmocka_unit_test(test_cov_valid_detects_indefinite),
        cmocka_unit_test(test_edges_of_q_ranges),
        cmocka_unit_test(test_process_noise_is_a_kalman_filter),
        cmocka_unit_test(test_bias_jump_detection),
#else
        cmocka_unit_test(test_built_out_strategy_refused),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
