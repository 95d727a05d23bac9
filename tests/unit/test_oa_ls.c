/* Unit tests for oa_ls: exact recovery of [V0, b] and [V0, b, bdot], singular windows,
 * ordering, span, saturation and the edges of the Q ranges. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "oa_ls.h"

#define RATE 10

static oa_ls_t ls; /* ~1.5 KB: static, not on the cmocka stack */

static void init_ls(uint8_t states)
{
    oa_ls_config_t cfg;
    oa_ls_default_config(&cfg);
    cfg.states = states;
    assert_int_equal(oa_ls_init(&ls, &cfg), OA_OK);
}

/* Feed epochs of a vehicle at constant true speed v0 with bias b and bias-rate term c:
 * A(k) = b k + c k^2 (so bdot = 2 rate c), GPS = v0 at each tick. */
static void feed_exact(uint32_t tick0, unsigned epochs, unsigned step, oa_q32_t v0, oa_q32_t b, oa_q32_t c)
{
    for (unsigned j = 0; j < epochs; j++) {
        int64_t k = (int64_t)j * step;
        oa_q32_t a_sum = b * k + c * k * k;
        assert_int_equal(oa_ls_add(&ls, tick0 + (uint32_t)k, v0, a_sum), OA_OK);
    }
}

static void test_default_config_and_init(void **state)
{
    (void)state;
    oa_ls_config_t cfg;
    oa_ls_default_config(&cfg);
    assert_int_equal(cfg.states, 2);
    assert_int_equal(cfg.sample_rate_hz, OA_SAMPLE_RATE_HZ);
    assert_int_equal(cfg.max_iterations, OA_LS_MAX_ITERATIONS);
    assert_int_equal(cfg.epsilon, OA_LS_EPSILON_Q32);
    assert_int_equal(oa_ls_init(&ls, &cfg), OA_OK);
    assert_int_equal(oa_ls_count(&ls), 0);
    oa_ls_config_t bad = cfg;
    bad.states = 4;
    assert_int_equal(oa_ls_init(&ls, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.sample_rate_hz = 0;
    assert_int_equal(oa_ls_init(&ls, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.max_iterations = 0;
    assert_int_equal(oa_ls_init(&ls, &bad), OA_ERR_INVAL);
    bad = cfg;
    bad.epsilon = -1;
    assert_int_equal(oa_ls_init(&ls, &bad), OA_ERR_INVAL);
}

static void test_one_epoch_is_singular_and_changes_nothing(void **state)
{
    (void)state;
    init_ls(2);
    feed_exact(100, 1, 10, OA_Q32_FROM_INT(5), 0, 0);
    oa_ls_result_t res;
    memset(&res, 0xA5, sizeof(res));
    oa_ls_result_t before = res;
    assert_int_equal(oa_ls_solve(&ls, 3, &res), OA_ERR_SINGULAR);
    assert_memory_equal(&res, &before, sizeof(res));
    assert_int_equal(ls.singular, 1);
    assert_int_equal(ls.solves, 0);
    /* the 3-state model needs three epochs */
    init_ls(3);
    feed_exact(0, 2, 10, OA_Q32_FROM_INT(5), 0, 0);
    assert_int_equal(oa_ls_solve(&ls, 4, &res), OA_ERR_SINGULAR);
    assert_memory_equal(&res, &before, sizeof(res));
    assert_int_equal(ls.singular, 1);
}

static void test_constant_speed_no_bias(void **state)
{
    (void)state;
    init_ls(2);
    const oa_q32_t v0 = OA_Q32_FROM_INT(12);
    feed_exact(40, 4, 10, v0, 0, 0);
    oa_ls_result_t res;
    assert_int_equal(oa_ls_solve(&ls, 4, &res), OA_OK);
    assert_int_equal(res.speed_mps, v0);
    assert_int_equal(res.bias_mps2, 0);
    assert_int_equal(res.bias_rate_mps3, 0);
    assert_int_equal(res.ref_tick, 40);
    assert_int_equal(res.epochs, 4);
    assert_true(res.converged);
    assert_true(res.iterations <= 2);
    assert_int_equal(res.residual_var, 0);
}

static void test_negative_speed_with_bias_exact(void **state)
{
    (void)state;
    init_ls(2);
    uint32_t flags = 0;
    const oa_q32_t v0 = oa_q32_from_decimal(-7250, 3, &flags); /* reversing at 7.25 m/s */
    const oa_q32_t b = oa_q32_from_decimal(2540, 3, &flags);   /* 15 degree tilt */
    feed_exact(1000, 4, 10, v0, b, 0);
    oa_ls_result_t res;
    assert_int_equal(oa_ls_solve(&ls, 4, &res), OA_OK);
    /* exact integer arithmetic: the model's own numbers come back bit for bit */
    assert_int_equal(res.speed_mps, v0);
    assert_int_equal(res.bias_mps2, b);
    assert_true(res.converged);
    /* the speed at the last epoch: true speed v0 (the measured sum is all bias) */
    assert_int_equal(oa_ls_speed_at(&res, RATE, 1030, b * 30, &flags), v0);
    assert_int_equal(flags, 0);
    assert_int_equal(ls.solves, 1);
}

static void test_three_state_exact(void **state)
{
    (void)state;
    init_ls(3);
    uint32_t flags = 0;
    const oa_q32_t v0 = oa_q32_from_decimal(15500, 3, &flags);
    const oa_q32_t b = oa_q32_from_decimal(-230, 3, &flags);
    const oa_q32_t c = 4321; /* Q32 LSBs per tick^2: bdot = 2 rate c */
    feed_exact(50, 6, 10, v0, b, c);
    oa_ls_result_t res;
    assert_int_equal(oa_ls_solve(&ls, 6, &res), OA_OK);
    assert_int_equal(res.speed_mps, v0);
    assert_int_equal(res.bias_mps2, b);
    assert_int_equal(res.bias_rate_mps3, 2 * RATE * c);
    assert_true(res.converged);
    /* V(t) = v0 + (A - b k - bdot k^2/(2 rate))/rate = v0 for this input */
    assert_int_equal(oa_ls_speed_at(&res, RATE, 100, b * 50 + c * 2500, &flags), v0);
}

static void test_edges_of_q_ranges(void **state)
{
    (void)state;
    /* +-200 m/s with +-20 m/s^2 over the longest window (61 epochs, 600 ticks) */
    const oa_q32_t speeds[2] = {OA_Q32_FROM_INT(200), OA_Q32_FROM_INT(-200)};
    const oa_q32_t biases[2] = {OA_Q32_FROM_INT(-20), OA_Q32_FROM_INT(20)};
    for (int i = 0; i < 2; i++) {
        init_ls(2);
        feed_exact(4000000000u, OA_LS_EPOCHS_MAX, 10, speeds[i], biases[i], 0);
        oa_ls_result_t res;
        assert_int_equal(oa_ls_solve(&ls, OA_LS_EPOCHS_MAX, &res), OA_OK);
        assert_int_equal(res.speed_mps, speeds[i]);
        assert_int_equal(res.bias_mps2, biases[i]);
        assert_int_equal(res.epochs, OA_LS_EPOCHS_MAX);
        assert_int_equal(ls.fix_flags, 0);
        init_ls(3);
        feed_exact(7, OA_LS_EPOCHS_MAX, 10, speeds[i], biases[i], 999);
        assert_int_equal(oa_ls_solve(&ls, OA_LS_EPOCHS_MAX, &res), OA_OK);
        assert_int_equal(res.speed_mps, speeds[i]);
        assert_int_equal(res.bias_mps2, biases[i]);
        assert_int_equal(res.bias_rate_mps3, 2 * RATE * 999);
        /* N of the first step passes 2^126 / adj here: the scaled steps still converge */
        assert_true(res.converged);
#if OA_LS_EPOCHS_MAX >= 61 /* the host's 60 s ring; the board's 11 epochs solve in fewer steps */
        assert_true(res.iterations > 2);
#endif
    }
}

static void test_saturation_is_refused(void **state)
{
    (void)state;
    init_ls(2);
    /* rate * z overflows Q31.32: the solve refuses and flags, result untouched */
    assert_int_equal(oa_ls_add(&ls, 0, OA_Q32_MAX / 2, 0), OA_OK);
    assert_int_equal(oa_ls_add(&ls, 10, OA_Q32_MAX / 2, 0), OA_OK);
    oa_ls_result_t res;
    memset(&res, 0x5A, sizeof(res));
    oa_ls_result_t before = res;
    assert_int_equal(oa_ls_solve(&ls, 2, &res), OA_ERR_RANGE);
    assert_memory_equal(&res, &before, sizeof(res));
    assert_true(ls.fix_flags & OA_FIX_SATURATED);
}

static void test_order_ring_and_span(void **state)
{
    (void)state;
    init_ls(2);
    assert_int_equal(oa_ls_add(&ls, 10, 0, 0), OA_OK);
    assert_int_equal(oa_ls_add(&ls, 10, 0, 0), OA_ERR_INVAL);
    assert_int_equal(oa_ls_add(&ls, 9, 0, 0), OA_ERR_INVAL);
    assert_int_equal(ls.rejected_order, 2);
    assert_int_equal(oa_ls_count(&ls), 1);
    /* the ring keeps the newest OA_LS_EPOCHS_MAX and the solve uses the newest */
    init_ls(2);
    const oa_q32_t v_old = OA_Q32_FROM_INT(3), v_new = OA_Q32_FROM_INT(8);
    feed_exact(0, OA_LS_EPOCHS_MAX, 10, v_old, 0, 0);
    feed_exact(10000, 5, 10, v_new, 0, 0);
    assert_int_equal(oa_ls_count(&ls), OA_LS_EPOCHS_MAX);
    oa_ls_result_t res;
    assert_int_equal(oa_ls_solve(&ls, 5, &res), OA_OK);
    assert_int_equal(res.speed_mps, v_new);
    /* asked for more: the span bound leaves out the epochs more than 1023 ticks older */
    assert_int_equal(oa_ls_solve(&ls, OA_LS_EPOCHS_MAX, &res), OA_OK);
    assert_int_equal(res.epochs, 5);
    /* two epochs further apart than the span: only one is usable -> singular */
    init_ls(2);
    assert_int_equal(oa_ls_add(&ls, 0, 0, 0), OA_OK);
    assert_int_equal(oa_ls_add(&ls, OA_LS_SPAN_MAX_TICKS + 1u, 0, 0), OA_OK);
    assert_int_equal(oa_ls_solve(&ls, 2, &res), OA_ERR_SINGULAR);
    oa_ls_clear(&ls);
    assert_int_equal(oa_ls_count(&ls), 0);
}

/* Noisy data: the fixed solve equals an independent double LS, and the residual variance
 * is the double one (n - 2 degrees of freedom). */
static void test_noisy_matches_double_ls(void **state)
{
    (void)state;
    init_ls(2);
    uint32_t flags = 0;
    const int n = 11;
    double t[11], y[11];
    uint64_t x = 12345;
    for (int j = 0; j < n; j++) {
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        int64_t noise_mm = (int64_t)(x >> 58) - 32; /* -32..31 mm/s */
        int64_t k = 10 * j;
        oa_q32_t z = oa_q32_from_decimal(20000 + noise_mm, 3, &flags);
        oa_q32_t a_sum = oa_q32_from_decimal(310 * k, 3, &flags); /* 0.31 m/s^2 bias */
        assert_int_equal(oa_ls_add(&ls, (uint32_t)k, z, a_sum), OA_OK);
        t[j] = (double)k / RATE;
        y[j] = (double)z / 4294967296.0 - (double)a_sum / 4294967296.0 / RATE;
    }
    /* y = V0 - b t */
    double st = 0, stt = 0, sy = 0, sty = 0;
    for (int j = 0; j < n; j++) {
        st += t[j];
        stt += t[j] * t[j];
        sy += y[j];
        sty += t[j] * y[j];
    }
    double det = n * stt - st * st;
    double v0 = (stt * sy - st * sty) / det;
    double b = -(n * sty - st * sy) / det;
    double rss = 0;
    for (int j = 0; j < n; j++) {
        double r = y[j] - (v0 - b * t[j]);
        rss += r * r;
    }
    oa_ls_result_t res;
    assert_int_equal(oa_ls_solve(&ls, (uint8_t)n, &res), OA_OK);
    assert_true(fabs((double)res.speed_mps / 4294967296.0 - v0) < 1e-9);
    assert_true(fabs((double)res.bias_mps2 / 4294967296.0 - b) < 1e-9);
    assert_true(fabs((double)res.residual_var / 4294967296.0 - rss / (n - 2)) < 1e-8);
    assert_true(fabs((double)res.speed_var_gain / 4294967296.0 - stt / det) < 1e-8);
    assert_true(fabs((double)res.bias_var_gain / 4294967296.0 - n / det) < 1e-8);
    assert_true(res.converged);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_config_and_init),
        cmocka_unit_test(test_one_epoch_is_singular_and_changes_nothing),
        cmocka_unit_test(test_constant_speed_no_bias),
        cmocka_unit_test(test_negative_speed_with_bias_exact),
        cmocka_unit_test(test_three_state_exact),
        cmocka_unit_test(test_edges_of_q_ranges),
        cmocka_unit_test(test_saturation_is_refused),
        cmocka_unit_test(test_order_ring_and_span),
        cmocka_unit_test(test_noisy_matches_double_ls),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
