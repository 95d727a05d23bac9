/* Unit tests for oa_asf: a drive whose samples carry a known scale error and bias (measured
 * = (true + b) / (1 + k)) and whose GPS speeds are the true speed valid 2 s before now; the
 * filter recovers k, holds it through cruise (low excitation) and through a bias step,
 * refuses bad epochs and configs with their counters, and saturates with a flag. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "oa_asf.h"

#define RATE 10
#define LAG 20
#define Q32 4294967296.0
#define TICKS 6000

static oa_asf_t asf;

static oa_q32_t q32(double v)
{
    return (oa_q32_t)llround(v * Q32);
}

static double dbl(oa_q32_t v)
{
    return (double)v / Q32;
}

/* true acceleration: incommensurate sines, a car speeding up and slowing down */
static double excited(uint32_t tick)
{
    double t = tick / (double)RATE;
    return 0.8 * sin(0.21 * t) + 0.5 * sin(0.53 * t + 1.0) + 0.3 * sin(0.07 * t);
}

static double cruise(uint32_t tick)
{
    (void)tick;
    return 0.0;
}

/* Run the drive: per tick the measured sample, per second the GPS speed of LAG ticks ago. */
static void drive(double (*accel)(uint32_t), double k, double bias_before, double bias_after, uint32_t step_tick,
                  uint32_t ticks)
{
    static double speed[TICKS + 1];
    speed[0] = 20.0;
    for (uint32_t tick = 0; tick < ticks; tick++) {
        double bias = tick < step_tick ? bias_before : bias_after;
        oa_asf_sample(&asf, q32((accel(tick) + bias) / (1.0 + k)));
        speed[tick + 1] = speed[tick] + accel(tick) / RATE;
        uint32_t now = tick + 1;
        if (now % RATE == 0 && now > LAG) {
            (void)oa_asf_epoch(&asf, now - LAG, q32(speed[now - LAG]));
        }
    }
}

static void start(void)
{
    oa_asf_config_t cfg;
    oa_asf_default_config(&cfg);
    cfg.sample_rate_hz = RATE;
    assert_int_equal(oa_asf_init(&asf, &cfg), OA_OK);
}

static void test_recovers_known_k(void **state)
{
    (void)state;
    const double ks[] = {-0.05, 0.0, 0.03, 0.05};
    for (size_t i = 0; i < sizeof ks / sizeof ks[0]; i++) {
        start();
        drive(excited, ks[i], 0.2, 0.2, UINT32_MAX, TICKS);
        oa_q32_t k = 0, sigma = 0;
        assert_true(oa_asf_estimate(&asf, &k, &sigma));
        assert_true(fabs(dbl(k) - ks[i]) < 0.002);
        assert_true(fabs(dbl(asf.bias_mps2) - 0.2) < 0.01);
        assert_true(dbl(sigma) > 0.0 && dbl(sigma) < 0.05);
        assert_true(asf.updates > 100u);
        assert_int_equal(asf.flags, 0u);
        /* corrected samples are the true acceleration plus the zero reading b / (1 + k) */
        uint32_t fl = 0;
        const double m_true[] = {0.0, 1.5, -2.0};
        for (size_t j = 0; j < 3; j++) {
            double measured = (m_true[j] + 0.2) / (1.0 + ks[i]);
            double corrected = dbl(oa_asf_correct(&asf, q32(measured), &fl));
            assert_true(fabs(corrected - (m_true[j] + 0.2 / (1.0 + ks[i]))) < 0.005);
        }
        assert_int_equal(fl, 0u);
    }
}

static void test_not_reportable_before_enough_updates(void **state)
{
    (void)state;
    start();
    drive(excited, 0.05, 0.2, 0.2, UINT32_MAX, 100);
    oa_q32_t k = 1, sigma = 0;
    assert_true(asf.updates < asf.cfg.min_updates);
    assert_false(oa_asf_estimate(&asf, &k, &sigma));
    assert_true(sigma > 0);
    uint32_t fl = 0;
    assert_int_equal(oa_asf_correct(&asf, q32(1.25), &fl), q32(1.25)); /* untouched until reportable */
    assert_false(oa_asf_estimate(&asf, NULL, NULL)); /* either pointer may be NULL */
}

static void test_low_excitation_holds_k(void **state)
{
    (void)state;
    start();
    drive(cruise, 0.05, -0.3, -0.3, UINT32_MAX, TICKS);
    oa_q32_t k = 0, sigma = 0;
    /* at a steady speed k is not observable: every epoch only updated the bias */
    assert_int_equal(asf.updates, 0u);
    assert_int_equal(asf.low_excitation, TICKS / RATE - LAG / RATE - 1u);
    assert_false(oa_asf_estimate(&asf, &k, &sigma));
    assert_int_equal(k, 0);
    /* the measured samples are (0 + b)/(1 + k): that is the bias the filter sees, k held at 0 */
    assert_true(fabs(dbl(asf.bias_mps2) - (-0.3 / 1.05)) < 0.005);
    /* forgetting never grows P_kk beyond its prior */
    assert_true(asf.p_kk <= oa_q32_mul(asf.cfg.init_sigma_k, asf.cfg.init_sigma_k, &asf.flags));
    uint32_t fl = 0;
    assert_int_equal(oa_asf_correct(&asf, q32(-0.3), &fl), q32(-0.3));
}

static void test_bias_jump_is_not_scale_error(void **state)
{
    (void)state;
    start();
    /* a 15 degree tilt step (g sin 15 = 2.54 m/s^2) halfway, no scale error */
    drive(excited, 0.0, 0.2, 0.2 + 2.54, TICKS / 2, TICKS);
    oa_q32_t k = 0;
    assert_true(oa_asf_estimate(&asf, &k, NULL));
    assert_true(asf.bias_jumps >= 1u);
    assert_true(fabs(dbl(k)) < 0.005);
    assert_true(fabs(dbl(asf.bias_mps2) - 2.74) < 0.02);
}

static void test_epoch_refusals(void **state)
{
    (void)state;
    start();
    for (int i = 0; i < 40; i++) {
        oa_asf_sample(&asf, q32(0.5));
    }
    assert_int_equal(oa_asf_epoch(&asf, 41, q32(1.0)), OA_ERR_RANGE); /* after now */
    assert_int_equal(asf.rejected, 1u);
    assert_int_equal(oa_asf_epoch(&asf, 20, q32(1.0)), OA_ERR_EMPTY); /* starts a pair */
    assert_int_equal(oa_asf_epoch(&asf, 20, q32(1.0)), OA_ERR_INVAL); /* not after the previous */
    assert_int_equal(asf.rejected, 2u);
    assert_int_equal(oa_asf_epoch(&asf, 30, q32(1.5)), OA_OK);
    assert_int_equal(asf.prev_tick, 30u);
    /* farther apart than max_gap_ticks: counted, starts a new pair */
    for (int i = 0; i < 60; i++) {
        oa_asf_sample(&asf, q32(0.5));
    }
    assert_int_equal(oa_asf_epoch(&asf, 30u + asf.cfg.max_gap_ticks + 1u, q32(2.0)), OA_ERR_RANGE);
    assert_int_equal(asf.gaps, 1u);
    assert_int_equal(asf.prev_tick, 30u + asf.cfg.max_gap_ticks + 1u);
    /* no longer in the history: counted, no pair */
    for (int i = 0; i < OA_ASF_HISTORY_TICKS + 10; i++) {
        oa_asf_sample(&asf, q32(0.5));
    }
    assert_int_equal(oa_asf_epoch(&asf, asf.tick - OA_ASF_HISTORY_TICKS, q32(2.0)), OA_ERR_RANGE);
    assert_int_equal(asf.gaps, 2u);
    assert_false(asf.have_prev);
    assert_int_equal(oa_asf_epoch(&asf, asf.tick - 5u, q32(2.0)), OA_ERR_EMPTY);
    assert_int_equal(asf.rejected, 2u);
}

static void test_config_checked(void **state)
{
    (void)state;
    oa_asf_config_t good, cfg;
    oa_asf_default_config(&good);
    assert_int_equal(good.sample_rate_hz, OA_SAMPLE_RATE_HZ);
    assert_int_equal(oa_asf_init(&asf, &good), OA_OK);
    assert_int_equal(asf.scale_err, 0);
    assert_int_equal(asf.p_kk, oa_q32_mul(good.init_sigma_k, good.init_sigma_k, &asf.flags));
    for (int field = 0; field < 13; field++) {
        cfg = good;
        switch (field) {
        case 0: cfg.sample_rate_hz = 0; break;
        case 1: cfg.sample_rate_hz = 101; break;
        case 2: cfg.gate_sigmas = 0; break;
        case 3: cfg.gate_sigmas = 21; break;
        case 4: cfg.max_gap_ticks = 0; break;
        case 5: cfg.memory_epochs = 1; break;
        case 6: cfg.resid_sigma_mps = 0; break;
        case 7: cfg.init_sigma_k = -1; break;
        case 8: cfg.init_sigma_bias_mps2 = OA_Q32_FROM_INT(40000); break;
        case 9: cfg.bias_walk_mps2 = -1; break;
        case 10: cfg.excitation_min_mps2 = -1; break;
        case 11: cfg.report_sigma_max = 0; break;
        default: cfg.resid_sigma_mps = OA_Q32_FROM_INT(40000); break;
        }
        assert_int_equal(oa_asf_init(&asf, &cfg), OA_ERR_INVAL);
    }
}

static void test_saturation_edges(void **state)
{
    (void)state;
    start();
    /* a rail-to-rail sum saturates and says so */
    oa_asf_sample(&asf, OA_Q32_MAX);
    oa_asf_sample(&asf, OA_Q32_MAX);
    assert_int_equal(asf.accel_sum, OA_Q32_MAX);
    assert_true((asf.flags & OA_FIX_SATURATED) != 0u);
    /* the tick holds at its end, flagged, and nothing else changes */
    start();
    asf.tick = UINT32_MAX;
    oa_asf_sample(&asf, q32(1.0));
    assert_int_equal(asf.tick, UINT32_MAX);
    assert_int_equal(asf.accel_sum, 0);
    assert_true((asf.flags & OA_FIX_SATURATED) != 0u);
    /* absurd speeds: the innovation saturates, is gated as a jump, k stays finite and flagged */
    start();
    for (int i = 0; i < 30; i++) {
        oa_asf_sample(&asf, q32(1.0));
    }
    assert_int_equal(oa_asf_epoch(&asf, 10, OA_Q32_MIN), OA_ERR_EMPTY);
    assert_int_equal(oa_asf_epoch(&asf, 20, OA_Q32_MAX), OA_OK);
    assert_true((asf.flags & OA_FIX_SATURATED) != 0u);
    assert_int_equal(asf.bias_jumps, 1u);
    assert_int_equal(asf.scale_err, 0);
    assert_true(asf.p_kk > 0 && asf.p_bb > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_recovers_known_k),
        cmocka_unit_test(test_not_reportable_before_enough_updates),
        cmocka_unit_test(test_low_excitation_holds_k),
        cmocka_unit_test(test_bias_jump_is_not_scale_error),
        cmocka_unit_test(test_epoch_refusals),
        cmocka_unit_test(test_config_checked),
        cmocka_unit_test(test_saturation_edges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
