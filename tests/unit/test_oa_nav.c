/* Unit tests for oa_nav: configuration, names, integration, the delay buffer and its
 * rejections, each strategy on exact synthetic input, status flags, sigmas, saturation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "oa_nav.h"

#if !OA_WITH_LS_STRATEGIES /* the board's options: the LS-strategy cases are not registered */
#pragma GCC diagnostic ignored "-Wunused-function"
#endif

#define RATE 10
#define LATENCY 20
#define MAX_TICKS 4000
#define Q32 4294967296.0

static double q32d(oa_q32_t v)
{
    return (double)v / Q32;
}

static oa_q32_t mm(int64_t millis)
{
    uint32_t flags = 0;
    return oa_q32_from_decimal(millis, 3, &flags);
}

/* A vehicle: true speed per tick, GPS at 1 Hz with the receiver's 2 s latency. */
typedef struct {
    oa_q32_t true_speed[MAX_TICKS + 1];
    uint32_t tick;
    oa_q32_t gps_offset; /* added to the next GPS speeds (a faulty or jumping receiver) */
} sim_t;

static oa_nav_t nav;
static sim_t sim;

static void start(oa_strategy_t strategy, oa_q32_t initial_speed, uint8_t window_s, uint8_t bias_rate_state)
{
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    cfg.strategy = strategy;
    cfg.window_s = window_s;
    cfg.bias_rate_state = bias_rate_state;
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_OK);
    memset(&sim, 0, sizeof(sim));
    sim.true_speed[0] = initial_speed;
}

/* Run `samples` samples of true acceleration `accel` with bias `bias`; GPS when `gps`. */
static void run(unsigned samples, oa_q32_t accel, oa_q32_t bias, int gps)
{
    uint32_t flags = 0;
    for (unsigned i = 0; i < samples; i++) {
        assert_true(sim.tick < MAX_TICKS);
        oa_nav_sample(&nav, oa_q32_add(accel, bias, &flags));
        sim.true_speed[sim.tick + 1] = oa_q32_add(sim.true_speed[sim.tick], oa_q32_div_int(accel, RATE, &flags), &flags);
        sim.tick++;
        if (gps && sim.tick % RATE == 0 && sim.tick >= LATENCY) {
            uint32_t obs = sim.tick - LATENCY;
            assert_int_equal(oa_nav_gps(&nav, sim.true_speed[obs] + sim.gps_offset, obs), OA_OK);
        }
    }
}

static oa_solution_t solution(void)
{
    oa_solution_t sol;
    oa_nav_solution(&nav, &sol);
    return sol;
}

static void test_default_config(void **state)
{
    (void)state;
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    assert_int_equal(cfg.strategy, OA_STRATEGY_WINDOW);
    assert_int_equal(cfg.window_s, 3);
    assert_int_equal(cfg.limit_mps, OA_Q32_ONE);
    assert_int_equal(cfg.nudge_gain, mm(150));
    assert_int_equal(cfg.sample_rate_hz, OA_SAMPLE_RATE_HZ);
    assert_int_equal(cfg.bias_rate_state, 0);
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_OK);
    oa_solution_t sol = solution();
    assert_int_equal(sol.tick, 0);
    assert_int_equal(sol.speed_mps, 0);
    assert_int_equal(sol.utc_ms, UINT32_MAX);
    assert_true(sol.status & OA_STATUS_BIAS_UNCONVERGED);
    assert_true(sol.status & OA_STATUS_COASTING);
}

static void test_init_rejects_bad_config(void **state)
{
    (void)state;
    oa_nav_config_t good, bad;
    oa_nav_default_config(&good);
    bad = good;
    bad.strategy = (oa_strategy_t)OA_STRATEGY_ALL_COUNT;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
    bad = good;
    bad.window_s = 0;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
    bad = good;
    bad.window_s = OA_LS_WINDOW_MAX_S + 1;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
    bad = good;
    bad.sample_rate_hz = 0;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
    bad = good;
    bad.limit_mps = 0;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
    bad = good;
    bad.nudge_gain = -1;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
    bad = good;
    bad.bias_rate_state = 2;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
#if OA_WITH_RLS /* built out (the board): its settings are not read, the strategy is refused */
    bad = good;
    bad.rls_lambda = OA_Q32_ONE * 2;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
#else
    bad = good;
    bad.strategy = OA_STRATEGY_RLS;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
#endif
#if OA_LS_WINDOW_MAX_S * 100 > OA_LS_SPAN_MAX_TICKS /* not on the board: 10 s at 100 Hz fits */
    bad = good;
    bad.sample_rate_hz = 100; /* 60 s at 100 Hz spans 6000 ticks: past the LS bound */
    bad.window_s = OA_LS_WINDOW_MAX_S;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
#endif
    bad = good;
    bad.window_s = OA_LS_WINDOW_MAX_S;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_OK);
}

static void test_strategy_names(void **state)
{
    (void)state;
    const char *names[OA_STRATEGY_ALL_COUNT] = {"window", "open-loop", "limit", "limit-nudge",
                                                "limit-relearn", "rls", "vehicle"};
    for (int i = 0; i < OA_STRATEGY_ALL_COUNT; i++) {
        assert_string_equal(oa_nav_strategy_name((oa_strategy_t)i), names[i]);
        oa_strategy_t s = OA_STRATEGY_RLS;
        assert_int_equal(oa_nav_strategy_from_name(names[i], &s), OA_OK);
        assert_int_equal(s, i);
    }
    oa_strategy_t s = OA_STRATEGY_LIMIT;
    assert_int_equal(oa_nav_strategy_from_name("kalman", &s), OA_ERR_INVAL);
    assert_int_equal(oa_nav_strategy_from_name("Window", &s), OA_ERR_INVAL);
    assert_int_equal(oa_nav_strategy_from_name(NULL, &s), OA_ERR_INVAL);
    assert_int_equal(s, OA_STRATEGY_LIMIT);
    assert_string_equal(oa_nav_strategy_name((oa_strategy_t)42), "?");
}

static void test_integration_rectangle_and_trapezoid(void **state)
{
    (void)state;
    start(OA_STRATEGY_WINDOW, 0, 3, 0);
    run(100, OA_Q32_ONE, 0, 0); /* 1 m/s^2 for 10 s, no GPS, bias 0 */
    oa_solution_t sol = solution();
    assert_int_equal(sol.tick, 100);
    assert_true(fabs(q32d(sol.speed_mps) - 10.0) < 1e-7);
    /* trapezoid on a linear speed is exact: a t^2 / 2 */
    assert_true(fabs(q32d(sol.distance_m) - 50.0) < 1e-6);
    assert_int_equal(sol.accel_mps2, OA_Q32_ONE);
    assert_true(sol.status & OA_STATUS_COASTING);
    assert_false(sol.status & OA_STATUS_GPS_VALID);
    assert_int_equal(sol.epochs, 0);
}

static void test_gps_rejections_change_nothing(void **state)
{
    (void)state;
    start(OA_STRATEGY_WINDOW, OA_Q32_FROM_INT(3), 3, 0);
    run(100, 0, 0, 0);
    oa_solution_t before = solution();
    assert_int_equal(oa_nav_gps(&nav, OA_Q32_FROM_INT(9), 101), OA_ERR_RANGE); /* future */
    assert_int_equal(oa_nav_counters(&nav)->rejected_future, 1);
    assert_int_equal(oa_nav_gps(&nav, OA_Q32_FROM_INT(9), 100 - OA_DELAY_BUFFER_SAMPLES), OA_ERR_RANGE);
    assert_int_equal(oa_nav_counters(&nav)->rejected_old, 1);
    oa_solution_t after = solution();
    assert_int_equal(after.speed_mps, before.speed_mps);
    assert_int_equal(after.epochs, 0);
    assert_true(after.status & OA_STATUS_GPS_REJECTED);
    /* the oldest tick still held is accepted */
    assert_int_equal(oa_nav_gps(&nav, OA_Q32_FROM_INT(3), 100 - OA_DELAY_BUFFER_SAMPLES + 1), OA_OK);
    assert_false(solution().status & OA_STATUS_GPS_REJECTED);
    assert_int_equal(oa_nav_gps(&nav, OA_Q32_FROM_INT(3), 100 - OA_DELAY_BUFFER_SAMPLES + 1), OA_ERR_INVAL);
    assert_int_equal(oa_nav_counters(&nav)->rejected_order, 1);
    assert_int_equal(solution().epochs, 1);
}

static void test_first_gps_seeds_speed_through_the_delay(void **state)
{
    (void)state;
    /* reversing at 5 m/s, the INS starts at 0; the first GPS (valid 2 s ago) fixes it now */
    start(OA_STRATEGY_WINDOW, OA_Q32_FROM_INT(-5), 3, 0);
    run(LATENCY, 0, 0, 1);
    oa_solution_t sol = solution();
    assert_int_equal(sol.epochs, 1);
    assert_int_equal(sol.speed_mps, OA_Q32_FROM_INT(-5));
    assert_int_equal(sol.resets, 0);
    /* distance since the observation is re-integrated at the corrected speed: -5 m/s * 2 s */
    assert_true(fabs(q32d(sol.distance_m) + 10.0) < 1e-7);
    assert_true(sol.status & OA_STATUS_GPS_VALID);
}

static void test_window_learns_bias(void **state)
{
    (void)state;
    start(OA_STRATEGY_WINDOW, OA_Q32_FROM_INT(-5), 3, 0);
    const oa_q32_t bias = mm(300), accel = mm(500);
    run(60, accel, bias, 1); /* epochs at obs ticks 0..40: first window solved at obs 30 */
    oa_solution_t sol = solution();
    assert_false(sol.status & OA_STATUS_BIAS_UNCONVERGED);
    assert_true(fabs(q32d(sol.bias_mps2) - 0.3) < 1e-9);
    assert_true(fabs(q32d(sol.speed_mps) - q32d(sim.true_speed[sim.tick])) < 1e-7);
    assert_int_equal(sol.bias_rate_mps3, 0);
    assert_true(sol.speed_sigma_mps > 0);
    assert_true(sol.status & OA_STATUS_GPS_VALID);
    assert_false(sol.status & OA_STATUS_COASTING);
    /* corrected acceleration = measured - bias */
    assert_true(fabs(q32d(sol.accel_mps2) - 0.5) < 1e-9);
    /* no GPS for 3 s: coasting, sigmas grow */
    oa_q32_t sigma_v = sol.speed_sigma_mps, sigma_d = sol.distance_sigma_m;
    run(30, accel, bias, 0);
    sol = solution();
    assert_true(sol.status & OA_STATUS_COASTING);
    assert_false(sol.status & OA_STATUS_GPS_VALID);
    assert_true(sol.speed_sigma_mps > sigma_v);
    assert_true(sol.distance_sigma_m > sigma_d);
}

static void test_open_loop_mean_of_first_two(void **state)
{
    (void)state;
    start(OA_STRATEGY_OPEN_LOOP, OA_Q32_FROM_INT(10), 3, 0);
    run(30, 0, mm(400), 1);  /* window 1 covers samples 0..29 */
    run(60, 0, mm(600), 1);  /* window 2 covers samples 30..59 */
    oa_solution_t sol = solution();
    assert_true(fabs(q32d(sol.bias_mps2) - 0.5) < 1e-9);
    assert_false(sol.status & OA_STATUS_BIAS_UNCONVERGED);
    /* from now on GPS is ignored: a 5 m/s jump of the receiver changes nothing */
    oa_q32_t speed = sol.speed_mps;
    sim.gps_offset = OA_Q32_FROM_INT(5);
    run(50, 0, mm(500), 1);
    sol = solution();
    assert_true(fabs(q32d(sol.speed_mps) - q32d(speed)) < 1e-7);
    assert_int_equal(sol.resets, 0);
    assert_true(sol.epochs > 10);
}

static void learn_then(oa_strategy_t strategy, oa_q32_t bias)
{
    start(strategy, OA_Q32_FROM_INT(20), 3, 0);
    run(100, 0, bias, 1); /* both learning windows done by obs tick 60 */
    assert_true(fabs(q32d(solution().bias_mps2) - q32d(bias)) < 1e-9);
}

static void test_limit_resets_only_beyond_the_limit(void **state)
{
    (void)state;
    learn_then(OA_STRATEGY_LIMIT, mm(300));
    sim.gps_offset = mm(900); /* inside 1 m/s: no reset */
    run(30, 0, mm(300), 1);
    assert_int_equal(solution().resets, 0);
    sim.gps_offset = OA_Q32_FROM_INT(2); /* a 2 m/s jump: one reset, speed follows GPS */
    run(10, 0, mm(300), 1);
    oa_solution_t sol = solution();
    assert_int_equal(sol.resets, 1);
    assert_true(sol.status & OA_STATUS_RESET);
    assert_true(fabs(q32d(sol.speed_mps) - (20.0 + 2.0)) < 1e-7);
    assert_true(fabs(q32d(sol.bias_mps2) - 0.3) < 1e-9); /* bias fixed */
    run(10, 0, mm(300), 1); /* agrees again: no reset, the flag clears */
    assert_false(solution().status & OA_STATUS_RESET);
}

static void test_limit_nudge_moves_bias(void **state)
{
    (void)state;
    learn_then(OA_STRATEGY_LIMIT_NUDGE, mm(300));
    sim.gps_offset = OA_Q32_FROM_INT(2);
    run(10, 0, mm(300), 1);
    oa_solution_t sol = solution();
    assert_int_equal(sol.resets, 1);
    /* bias += k (V_ins - V_gps) = 0.3 + 0.15 * (20 - 22) */
    assert_true(fabs(q32d(sol.bias_mps2) - (0.3 + 0.15 * -2.0)) < 1e-8);
}

static void test_limit_relearn_reestimates(void **state)
{
    (void)state;
    learn_then(OA_STRATEGY_LIMIT_RELEARN, mm(300));
    /* a tilt step: +2.54 m/s^2; breaches re-run the LS until it has the new bias */
    run(300, 0, mm(2840), 1);
    oa_solution_t sol = solution();
    assert_true(sol.resets >= 1);
    assert_true(fabs(q32d(sol.bias_mps2) - 2.84) < 1e-6);
    assert_true(fabs(q32d(sol.speed_mps) - 20.0) < 1e-3);
}

#if OA_WITH_RLS /* built out on the STM32 board (test_oa_rls checks the refusal) */
static void test_rls_converges(void **state)
{
    (void)state;
    start(OA_STRATEGY_RLS, OA_Q32_FROM_INT(-2), 3, 0);
    run(15, 0, mm(-230), 1);
    assert_true(solution().status & OA_STATUS_BIAS_UNCONVERGED); /* one epoch: no bias yet */
    run(1200, mm(100), mm(-230), 1);
    oa_solution_t sol = solution();
    assert_true(fabs(q32d(sol.bias_mps2) + 0.23) < 1e-6);
    assert_true(fabs(q32d(sol.speed_mps) - q32d(sim.true_speed[sim.tick])) < 1e-5);
    assert_false(sol.status & OA_STATUS_BIAS_UNCONVERGED);
    assert_false(sol.status & OA_STATUS_COV_REINIT);
    assert_true(sol.speed_sigma_mps > 0 && sol.speed_sigma_mps < mm(50));
}
#endif

static void test_three_state_window_learns_rate(void **state)
{
    (void)state;
    start(OA_STRATEGY_WINDOW, OA_Q32_FROM_INT(15), 10, 1);
    uint32_t flags = 0;
    /* bias 0.2 + 0.01 t m/s^2: one sample at a time */
    for (unsigned i = 0; i < 400; i++) {
        oa_q32_t bias = mm(200) + oa_q32_div_int(mm(10) * (int64_t)i, RATE, &flags);
        run(1, 0, bias, 1);
    }
    oa_solution_t sol = solution();
    assert_true(fabs(q32d(sol.bias_rate_mps3) - 0.01) < 1e-4);
    assert_true(fabs(q32d(sol.speed_mps) - 15.0) < 1e-3);
}

static void test_saturation_is_flagged_until_cleared(void **state)
{
    (void)state;
    start(OA_STRATEGY_WINDOW, 0, 3, 0);
    run(12, OA_Q32_MAX, 0, 0); /* 10 samples of MAX/10 fill the speed; the rest saturate */
    oa_solution_t sol = solution();
    assert_int_equal(sol.speed_mps, OA_Q32_MAX);
    assert_true(sol.status & OA_STATUS_SATURATED);
    oa_nav_clear_flags(&nav);
    assert_false(solution().status & OA_STATUS_SATURATED);
    run(1, OA_Q32_MAX, 0, 0); /* and it comes back as soon as it happens again */
    assert_true(solution().status & OA_STATUS_SATURATED);
}

static void test_edges_of_q_ranges(void **state)
{
    (void)state;
    /* +-200 m/s with a -20 / +20 m/s^2 bias: learned exactly, nothing saturates */
    for (int sign = -1; sign <= 1; sign += 2) {
        start(OA_STRATEGY_WINDOW, sign * OA_Q32_FROM_INT(200), 3, 0);
        run(200, 0, -sign * OA_Q32_FROM_INT(20), 1);
        oa_solution_t sol = solution();
        assert_true(fabs(q32d(sol.bias_mps2) + sign * 20.0) < 1e-9);
        assert_true(fabs(q32d(sol.speed_mps) - sign * 200.0) < 1e-7);
        assert_false(sol.status & OA_STATUS_SATURATED);
    }
}

/* The innovation gate: a 20 m/s spike is rejected and counted, the solution is as if it
 * never came; a lasting step is taken after gate_max_rejects; a bad gate config refused. */
static void gate_start(uint8_t sigmas)
{
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    cfg.gate_sigmas = sigmas;
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_OK);
    memset(&sim, 0, sizeof(sim));
    sim.true_speed[0] = mm(15000);
}

static oa_err_t gps_at(oa_q32_t offset)
{
    uint32_t obs = sim.tick - LATENCY;
    return oa_nav_gps(&nav, sim.true_speed[obs] + offset, obs);
}

static void samples_only(unsigned n, oa_q32_t bias)
{
    for (unsigned i = 0; i < n; i++) {
        oa_nav_sample(&nav, bias);
        sim.true_speed[sim.tick + 1] = sim.true_speed[sim.tick];
        sim.tick++;
    }
}

static void test_gate_rejects_spike(void **state)
{
    (void)state;
    gate_start(5);
    run(300, 0, mm(-200), 1);
    oa_solution_t before = solution();
    samples_only(RATE, mm(-200));
    assert_int_equal(gps_at(mm(20000)), OA_ERR_RANGE);
    assert_int_equal(oa_nav_counters(&nav)->rejected_gate, 1);
    assert_true(solution().status & OA_STATUS_GPS_REJECTED);
    /* the next good epoch is taken; the spike left no trace in the speed */
    samples_only(RATE, mm(-200));
    assert_int_equal(gps_at(0), OA_OK);
    oa_solution_t after = solution();
    assert_true(fabs(q32d(after.speed_mps) - 15.0) < 0.01);
    assert_int_equal(after.epochs, before.epochs + 1);
    assert_int_equal(oa_nav_counters(&nav)->gate_overrides, 0);
}

static void test_gate_off_takes_spike(void **state)
{
    (void)state;
    gate_start(0);
    run(300, 0, mm(-200), 1);
    samples_only(RATE, mm(-200));
    assert_int_equal(gps_at(mm(20000)), OA_OK);
    assert_int_equal(oa_nav_counters(&nav)->rejected_gate, 0);
}

static void test_gate_takes_lasting_step(void **state)
{
    (void)state;
    gate_start(5);
    run(300, 0, mm(-200), 1);
    /* the receiver is right and the INS is 5 m/s off: after gate_max_rejects it is taken */
    for (unsigned k = 0; k < nav.cfg.gate_max_rejects; k++) {
        samples_only(RATE, mm(-200));
        assert_int_equal(gps_at(mm(5000)), OA_ERR_RANGE);
    }
    samples_only(RATE, mm(-200));
    assert_int_equal(gps_at(mm(5000)), OA_OK);
    assert_int_equal(oa_nav_counters(&nav)->gate_overrides, 1);
    assert_int_equal(oa_nav_counters(&nav)->rejected_gate, nav.cfg.gate_max_rejects);
}

static void test_gate_never_takes_a_spike_by_override(void **state)
{
    (void)state;
    gate_start(5);
    run(300, 0, mm(-200), 1);
    /* the INS is off (a good speed gated), then a spike: it does not agree, so not taken */
    samples_only(RATE, mm(-200));
    assert_int_equal(gps_at(mm(5000)), OA_ERR_RANGE);
    samples_only(RATE, mm(-200));
    assert_int_equal(gps_at(mm(25000)), OA_ERR_RANGE);
    assert_int_equal(oa_nav_counters(&nav)->gate_overrides, 0);
    /* two agreeing ones again: the second is taken */
    samples_only(RATE, mm(-200));
    assert_int_equal(gps_at(mm(5000)), OA_ERR_RANGE);
    samples_only(RATE, mm(-200));
    assert_int_equal(gps_at(mm(5000)), OA_OK);
    assert_int_equal(oa_nav_counters(&nav)->gate_overrides, 1);
}

/* The sigma model: after the last correction the speed sigma is
 * sqrt(s0^2 + (sigma_b t)^2 + noise^2 k / rate^2), recomputed here from the nav's own s0,
 * sigma_b and coast ticks; off (0), the thesis' linear growth is kept. */
static void test_sigma_model_grows_as_rss(void **state)
{
    (void)state;
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    cfg.accel_noise_mps2 = mm(250);
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_OK);
    memset(&sim, 0, sizeof(sim));
    sim.true_speed[0] = mm(10000);
    run(200, 0, mm(-200), 1);
    double s0 = q32d(nav.sigma0_mps), sb = q32d(nav.bias_sigma_mps2);
    uint32_t k0 = nav.coast_ticks;
    samples_only(600, mm(-200)); /* 60 s without GPS */
    double k = (double)(k0 + 600u), t = k / RATE, noise = 0.25 / RATE;
    double expect = sqrt(s0 * s0 + (sb * t) * (sb * t) + noise * noise * k);
    assert_true(fabs(q32d(solution().speed_sigma_mps) - expect) < 1e-6);
    assert_true(q32d(solution().speed_sigma_mps) > s0);
    oa_nav_config_t bad = cfg;
    bad.accel_noise_mps2 = -1;
    assert_int_equal(oa_nav_init(&nav, &bad), OA_ERR_INVAL);
}

/* Zero-velocity updates: at rest with a quiet sensor the speed is held at 0 through an
 * outage (without, the bias error integrates); a vibrating or moving vehicle is not held. */
static void zupt_start(uint8_t on)
{
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    cfg.zupt = on;
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_OK);
    memset(&sim, 0, sizeof(sim));
}

static void test_zupt_holds_rest(void **state)
{
    (void)state;
    double end_speed[2];
    for (uint8_t on = 0; on < 2; on++) {
        zupt_start(on);
        run(100, 0, mm(-200), 1);                /* at rest, bias learnt */
        samples_only(200, mm(-250));             /* the bias moved by 0.05, GPS out */
        end_speed[on] = q32d(solution().speed_mps);
    }
    assert_true(fabs(end_speed[0] + 1.0) < 0.02); /* -0.05 m/s^2 for 20 s */
    assert_true(end_speed[1] == 0.0);
    assert_true(oa_nav_counters(&nav)->zupt_updates > 0);
    assert_true(q32d(solution().speed_sigma_mps) <= 0.02 + 1e-9);
}

static void test_zupt_not_when_moving_or_vibrating(void **state)
{
    (void)state;
    zupt_start(1);
    sim.true_speed[0] = mm(10000);
    run(100, 0, mm(-200), 1);                    /* 10 m/s, quiet: GPS says moving */
    assert_int_equal(oa_nav_counters(&nav)->zupt_updates, 0);
    zupt_start(1);
    uint32_t flags = 0;
    for (unsigned i = 0; i < 100; i++) {          /* at rest, but +-0.2 m/s^2 vibration */
        oa_nav_sample(&nav, oa_q32_add(mm(-200), (i % 2u) ? mm(200) : mm(-200), &flags));
    }
    assert_int_equal(oa_nav_counters(&nav)->zupt_updates, 0);
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    cfg.zupt = 2;
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_ERR_INVAL);
    oa_nav_default_config(&cfg);
    cfg.zupt_speed_mps = 0;
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_ERR_INVAL);
}

static void test_gate_bad_config(void **state)
{
    (void)state;
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    assert_int_equal(cfg.gate_sigmas, 0);
    cfg.gate_sigmas = 21;
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_ERR_INVAL);
    oa_nav_default_config(&cfg);
    cfg.gate_floor_mps = 0;
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_ERR_INVAL);
    oa_nav_default_config(&cfg);
    cfg.gate_max_rejects = 0;
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_ERR_INVAL);
}

/* window_slide: the window strategy solves at every epoch over the last window instead of once
 * per window, so a bias that changes is followed epoch by epoch (the same 10 s, 3-state model
 * as above, counted by the LS solves) and the answer on a steady input is the same. */
static void test_sliding_window_solves_every_epoch(void **state)
{
    (void)state;
    uint32_t solves[2];
    double rate_err[2];
    for (int slide = 0; slide < 2; slide++) {
        oa_nav_config_t cfg;
        oa_nav_default_config(&cfg);
        cfg.strategy = OA_STRATEGY_WINDOW;
        cfg.window_s = 10;
        cfg.bias_rate_state = 1;
        cfg.window_slide = (uint8_t)slide;
        assert_int_equal(oa_nav_init(&nav, &cfg), OA_OK);
        memset(&sim, 0, sizeof(sim));
        sim.true_speed[0] = OA_Q32_FROM_INT(15);
        uint32_t flags = 0;
        for (unsigned i = 0; i < 400; i++) {
            oa_q32_t bias = mm(200) + oa_q32_div_int(mm(10) * (int64_t)i, RATE, &flags);
            run(1, 0, bias, 1);
        }
        solves[slide] = nav.ls.solves;
        rate_err[slide] = fabs(q32d(solution().bias_rate_mps3) - 0.01);
    }
    /* 38 epochs after the first (obs ticks 10..380): once per 10 of them, or at each */
    assert_true(solves[0] <= 4u);
    assert_true(solves[1] >= 28u);
    assert_true(rate_err[0] < 1e-4 && rate_err[1] < 1e-4);
}

/* The getters the app and the tools read the navigator through (issue 17: no field access):
 * each against the solution or the history it stands for. */
static void test_getters(void **state)
{
    (void)state;
    start(OA_STRATEGY_WINDOW, mm(5000), 3, 0);
    assert_int_equal(oa_nav_tick(&nav), 0);
    assert_false(oa_nav_gps_lost(&nav)); /* no GPS yet: nothing to coast from */
    assert_int_equal(oa_nav_grade_accel(&nav), 0);
    run(100, mm(200), mm(300), 1);
    oa_solution_t sol = solution();
    assert_int_equal(oa_nav_tick(&nav), 100);
    assert_int_equal(oa_nav_counters(&nav)->epochs, sol.epochs);
    assert_int_equal(oa_nav_counters(&nav)->resets, sol.resets);
    assert_int_equal(oa_nav_distance_at(&nav, 100), sol.distance_m);
    assert_false(oa_nav_gps_lost(&nav));
    /* the distance at a past tick is the history's, which the solution had at that tick */
    start(OA_STRATEGY_WINDOW, mm(5000), 3, 0);
    run(95, mm(200), mm(300), 0);
    oa_q32_t d95 = solution().distance_m;
    run(1, mm(200), mm(300), 0);
    assert_int_equal(oa_nav_distance_at(&nav, 95), d95);
    /* two GPS epochs without a speed: lost; the grade term reads back */
    start(OA_STRATEGY_WINDOW, mm(5000), 3, 0);
    run(40, 0, 0, 1);
    run(2 * RATE, 0, 0, 0);
    assert_false(oa_nav_gps_lost(&nav)); /* exactly two epochs: still the last one's */
    run(1, 0, 0, 0);
    assert_true(oa_nav_gps_lost(&nav));
    assert_true((solution().status & OA_STATUS_COASTING) != 0u);
    oa_nav_grade(&nav, mm(150), oa_nav_tick(&nav));
    assert_int_equal(oa_nav_grade_accel(&nav), mm(150));
}

#if !OA_WITH_LS_STRATEGIES
/* Built without the thesis' LS strategies (the board): each is refused at init, the default
 * is the vehicle filter, and that default initialises. */
static void test_ls_strategies_built_out(void **state)
{
    (void)state;
    oa_nav_config_t cfg;
    oa_nav_default_config(&cfg);
    assert_int_equal(cfg.strategy, OA_WITH_VKF ? OA_STRATEGY_VEHICLE : OA_STRATEGY_RLS);
    assert_int_equal(oa_nav_init(&nav, &cfg), OA_OK);
    const oa_strategy_t ls[] = {OA_STRATEGY_WINDOW, OA_STRATEGY_OPEN_LOOP, OA_STRATEGY_LIMIT,
                                OA_STRATEGY_LIMIT_NUDGE, OA_STRATEGY_LIMIT_RELEARN};
    for (unsigned i = 0; i < sizeof ls / sizeof ls[0]; i++) {
        cfg.strategy = ls[i];
        assert_int_equal(oa_nav_init(&nav, &cfg), OA_ERR_INVAL);
    }
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
#if !OA_WITH_LS_STRATEGIES
        cmocka_unit_test(test_ls_strategies_built_out),
#endif
        cmocka_unit_test(test_default_config),
#endif
        cmocka_unit_test(test_init_rejects_bad_config),
        cmocka_unit_test(test_strategy_names),
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_integration_rectangle_and_trapezoid),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_gps_rejections_change_nothing),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_first_gps_seeds_speed_through_the_delay),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_window_learns_bias),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_open_loop_mean_of_first_two),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_limit_resets_only_beyond_the_limit),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_limit_nudge_moves_bias),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_limit_relearn_reestimates),
#endif
#if OA_WITH_RLS
        cmocka_unit_test(test_rls_converges),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_three_state_window_learns_rate),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_sliding_window_solves_every_epoch),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_saturation_is_flagged_until_cleared),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_edges_of_q_ranges),
#endif
        cmocka_unit_test(test_gate_rejects_spike),
        cmocka_unit_test(test_gate_off_takes_spike),
        cmocka_unit_test(test_gate_takes_lasting_step),
        cmocka_unit_test(test_gate_never_takes_a_spike_by_override),
        cmocka_unit_test(test_gate_bad_config),
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_sigma_model_grows_as_rss),
#endif
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_zupt_holds_rest),
#endif
        cmocka_unit_test(test_zupt_not_when_moving_or_vibrating),
#if OA_WITH_LS_STRATEGIES /* the thesis' LS strategies: built out on the board */
        cmocka_unit_test(test_getters),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
