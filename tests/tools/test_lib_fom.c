/*
 * test_lib_fom.c - the figures of merit (tools/oneaxis/lib_fom.h) through their public functions:
 * a hand-worked ten-sample series (every figure worked out on paper, in the comments), the
 * start and outage rules, and long random runs against an independent numpy computation of the
 * same definitions (tests/tools/fom_reference.py), with truth and with a reference speed, kept
 * and streamed.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "lib_fom.h"

#ifndef ONEAXIS_PYTHON
#error "ONEAXIS_PYTHON: the interpreter with numpy (tests/tools/CMakeLists.txt)"
#endif
#ifndef FOM_REFERENCE
#error "FOM_REFERENCE: tests/tools/fom_reference.py"
#endif

#define NEAR(a, b, tol) assert_true(fabs((a) - (b)) <= (tol))

static oa_fom_sample_t sample(uint32_t i, double speed, double dist, double sigma, int epochs, int bias_valid)
{
    oa_fom_sample_t s;
    memset(&s, 0, sizeof s);
    s.t_us = (uint64_t)i * 100000u;
    s.tick = i;
    s.speed_mps = speed;
    s.distance_m = dist;
    s.speed_sigma_mps = sigma;
    s.epochs = (uint32_t)epochs;
    s.bias_valid = bias_valid;
    s.gps_speed_mps = NAN;
    return s;
}

/* Ten samples at 10 Hz, truth 10 m/s and 1 m a sample; INS speed error e_i and distance error
 * p_i below, sigma 0.25 m/s, one outage over samples 3..6:
 *   e = 0.1 -0.2 0.3 0 0.5 -0.4 0.2 0.1 -0.1 0.3   sum e^2 = 0.70: RMS sqrt(0.07) = 0.264575
 *   |e| <= 0.25: 6 of 10 (0.6); |e| <= 0.5: 10 of 10
 *   p = 0 1 -2 3 0.5 -1 4 2 0 -3                    max |p - p0| = 4
 *   outage (3..6): e 0 0.5 -0.4 0.2: max 0.5, RMS sqrt(0.45 / 4) = 0.335410
 *                  p - p3: 0 -2.5 -4 1: max 4
 *   bias 0.1 * i: mean 0.45, population spread sqrt(8.25) * 0.1 = 0.287228 */
static const double hand_e[10] = {0.1, -0.2, 0.3, 0.0, 0.5, -0.4, 0.2, 0.1, -0.1, 0.3};
static const double hand_p[10] = {0, 1, -2, 3, 0.5, -1, 4, 2, 0, -3};

static void feed_hand(oa_fom_t *f, int truth_first)
{
    oa_fom_add_outage(f, 300000u, 700000u);
    for (uint32_t i = 0; i < 10; i++) {
        oa_fom_sample_t s = sample(i, 10.0 + hand_e[i], (double)i + hand_p[i], 0.25, 1, 1);
        s.bias_mps2 = 0.1 * i;
        if (truth_first) {
            oa_fom_add_truth(f, s.t_us, 10.0, (double)i, 0.0);
            oa_fom_add_sample(f, &s);
        } else {
            oa_fom_add_sample(f, &s);
            oa_fom_add_truth(f, s.t_us, 10.0, (double)i, 0.0);
        }
    }
}

static void check_hand(const oa_fom_result_t *r)
{
    assert_int_equal(r->samples, 10);
    assert_int_equal(r->have_figures, 1);
    assert_int_equal(r->have_truth, 1);
    assert_int_equal(r->have_ref, 0);
    NEAR(r->v_err_rms_mps, sqrt(0.07), 1e-12);
    NEAR(r->v_err_max_mps, 0.5, 1e-12);
    NEAR(r->pos_err_max_m, 4.0, 1e-12);
    NEAR(r->sigma1_cover, 0.6, 1e-12);
    NEAR(r->sigma2_cover, 1.0, 1e-12);
    assert_int_equal(r->have_outage, 1);
    NEAR(r->outage_v_err_max_mps, 0.5, 1e-12);
    NEAR(r->outage_v_err_rms_mps, sqrt(0.45 / 4.0), 1e-12);
    NEAR(r->outage_pos_err_max_m, 4.0, 1e-12);
    NEAR(r->bias_mean, 0.45, 1e-12);
    NEAR(r->bias_rms, 0.1 * sqrt(8.25), 1e-12);
    NEAR(r->duration_s, 0.9, 1e-12);
    NEAR(r->eval_from_s, 0.0, 1e-12);
    assert_int_equal(r->unevaluated, 0);
}

static void hand_worked(void **state)
{
    (void)state;
    for (int order = 0; order < 2; order++) { /* the truth record after its sample (the log's order) and before */
        oa_fom_t f;
        oa_fom_result_t r;
        oa_fom_init(&f, 10.0);
        feed_hand(&f, order);
        oa_fom_finish(&f, &r);
        check_hand(&r);
        assert_int_equal(f.n_samples, 10);
        assert_int_equal(f.n_truth, 10);
        oa_fom_free(&f);
    }
}

/* GPS epochs: INS speed 10 + e at the observation tick against GPS 10; distances against the
 * GPS speed integrated. Epochs observed at ticks 2, 4, 6, 8, applied two samples later:
 *   dv = e2 e4 e6 e8 = 0.3 0.5 0.2 -0.1: RSS sqrt((0.09 + 0.25 + 0.04 + 0.01) / 4) = sqrt(0.0975)
 *   INS distance since tick 2: (i + p_i) - (2 + p2) at ticks 2 4 6 8 = 0 4.5 10 8
 *   GPS distance: 10 m/s x 0.2 s a step: 0 2 4 6       dp = 0 2.5 6 2
 *   RSS sqrt((0 + 6.25 + 36 + 4) / 4) = sqrt(11.5625)
 * Five epochs given (the count), one of them observed at a tick not yet sampled (not compared). */
static void against_gps(void **state)
{
    (void)state;
    oa_fom_t f;
    oa_fom_result_t r;
    oa_fom_init(&f, 10.0);
    for (uint32_t i = 0; i < 10; i++) {
        oa_fom_sample_t s = sample(i, 10.0 + hand_e[i], (double)i + hand_p[i], 0.25, 1, 1);
        oa_fom_add_sample(&f, &s);
        if (i >= 4 && i % 2 == 0) {
            oa_fom_add_epoch(&f, i - 2, 10.0);
        }
    }
    oa_fom_add_epoch(&f, 8, 10.0); /* observed at the last sample: applied after it */
    oa_fom_add_epoch(&f, 12, 10.0); /* a tick not yet sampled: not compared */
    oa_fom_finish(&f, &r);
    assert_int_equal(r.epochs, 5);
    NEAR(r.v_rss_mps, sqrt(0.0975), 1e-12);
    NEAR(r.pos_rss_m, sqrt(11.5625), 1e-12);
    assert_int_equal(r.have_truth, 0);
    assert_int_equal(r.have_ref, 0);
    /* the CSV: one row a sample after the header, the GPS speed at the observation ticks only */
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    assert_non_null(m);
    assert_int_equal(oa_fom_write_csv(&f, m), 0);
    fclose(m);
    int rows = 0, with_gps = 0;
    for (char *line = strtok(buf, "\n"); line != NULL; line = strtok(NULL, "\n"), rows++) {
        if (rows == 0) {
            assert_int_equal(strncmp(line, "t_s,tick,speed_mps,distance_m,bias_mps2,gps_speed_mps,", 54), 0);
            continue;
        }
        /* the sixth column */
        const char *p = line;
        for (int k = 0; k < 5; k++) {
            p = strchr(p, ',') + 1;
        }
        if (*p != ',') {
            with_gps++;
            unsigned tick = (unsigned)strtoul(strchr(line, ',') + 1, NULL, 10);
            assert_true(tick == 2 || tick == 4 || tick == 6 || tick == 8);
            assert_int_equal(strncmp(p, "10.0000,", 8), 0);
        }
    }
    free(buf);
    assert_int_equal(rows, 11);
    assert_int_equal(with_gps, 4);
    oa_fom_free(&f);
}

/* An epoch observed further back than the ring of OA_FOM_RING samples has no sample to be
 * compared with (one-pass, bounded memory); one inside is compared. Speed 10 + 0.001 tick. */
static void epoch_ring(void **state)
{
    (void)state;
    oa_fom_t f;
    oa_fom_result_t r;
    oa_fom_init(&f, 10.0);
    oa_fom_stream(&f);
    const uint32_t n = OA_FOM_RING + 1000u;
    for (uint32_t i = 0; i < n; i++) {
        oa_fom_sample_t s = sample(i, 10.0 + 0.001 * i, i, 0.25, 1, 1);
        oa_fom_add_sample(&f, &s);
    }
    oa_fom_add_epoch(&f, 500u, 0.0);            /* n - 500 > OA_FOM_RING samples ago: not compared */
    oa_fom_add_epoch(&f, n - 10u, 10.0);         /* compared: error 0.001 (n - 10) */
    oa_fom_finish(&f, &r);
    assert_int_equal(r.epochs, 2);
    NEAR(r.v_rss_mps, 0.001 * (n - 10u), 1e-9);
    NEAR(r.pos_rss_m, 0.0, 1e-12);                 /* one epoch: no distance yet */
    oa_fom_free(&f);
}

/* A reference that stays away longer than OA_FOM_PENDING_MAX samples: the oldest waiting samples
 * are given up and counted (unevaluated), the rest compared when it comes. A record at 0 s and
 * one at 7000 s (10 -> 17 m/s), 70 000 samples at 10.5 + 0.0001 i m/s in between: the reference at
 * sample i (0.1 i s) is 10 + 0.0001 i, so every compared error is the offset 0.5. */
static void reference_late(void **state)
{
    (void)state;
    oa_fom_t f;
    oa_fom_result_t r;
    oa_fom_init(&f, 10.0);
    oa_fom_stream(&f);
    const uint32_t n = 70000u;
    oa_fom_add_ref(&f, 0u, 10.0);
    for (uint32_t i = 0; i < n; i++) {
        oa_fom_sample_t s = sample(i, 10.5 + 0.0001 * i, i, 1.0, 1, 1);
        oa_fom_add_sample(&f, &s);
    }
    oa_fom_add_ref(&f, (uint64_t)n * 100000u, 17.0);
    oa_fom_finish(&f, &r);
    assert_int_equal(r.have_ref, 1);
    assert_int_equal(r.unevaluated, n - OA_FOM_PENDING_MAX);
    NEAR(r.v_err_rms_mps, 0.5, 1e-9);
    NEAR(r.v_err_max_mps, 0.5, 1e-9);
    NEAR(r.sigma1_cover, 1.0, 1e-12);
    oa_fom_free(&f);
}

/* The figures start at the first sample with an epoch and a bias; the outage figures at the
 * first epoch. Samples 0-1 no epoch (not compared at all), 2-4 an epoch but no bias (outage
 * figures only), 5.. both. The outage 3..6 starts before the figures: its distance growth is
 * measured from sample 3 all the same. */
static void start_rules(void **state)
{
    (void)state;
    oa_fom_t f;
    oa_fom_result_t r;
    oa_fom_init(&f, 10.0);
    oa_fom_add_outage(&f, 300000u, 700000u);
    for (uint32_t i = 0; i < 10; i++) {
        oa_fom_sample_t s = sample(i, 10.0 + hand_e[i], (double)i + hand_p[i], 0.25, i >= 2, i >= 5);
        oa_fom_add_sample(&f, &s);
        oa_fom_add_truth(&f, s.t_us, 10.0, (double)i, 0.0);
    }
    oa_fom_finish(&f, &r);
    assert_int_equal(r.have_figures, 1);
    NEAR(r.eval_from_s, 0.5, 1e-12);
    /* whole-run figures over 5..9: e = -0.4 0.2 0.1 -0.1 0.3: sum e^2 0.31 */
    NEAR(r.v_err_rms_mps, sqrt(0.31 / 5.0), 1e-12);
    NEAR(r.v_err_max_mps, 0.4, 1e-12);
    /* p - p5 = 0 5 3 1 -2: max 5 */
    NEAR(r.pos_err_max_m, 5.0, 1e-12);
    /* |e| <= 0.25: 0.2 0.1 -0.1 -> 3 of 5 */
    NEAR(r.sigma1_cover, 0.6, 1e-12);
    /* the outage from sample 3 (before the start): the same as the hand-worked series */
    NEAR(r.outage_v_err_max_mps, 0.5, 1e-12);
    NEAR(r.outage_pos_err_max_m, 4.0, 1e-12);
    oa_fom_free(&f);

    /* eval_from later than the first bias: the figures start there */
    oa_fom_init(&f, 10.0);
    f.eval_from_us = 700000u;
    for (uint32_t i = 0; i < 10; i++) {
        oa_fom_sample_t s = sample(i, 10.0 + hand_e[i], (double)i + hand_p[i], 0.25, 1, 1);
        oa_fom_add_sample(&f, &s);
        oa_fom_add_truth(&f, s.t_us, 10.0, (double)i, 0.0);
    }
    oa_fom_finish(&f, &r);
    NEAR(r.eval_from_s, 0.7, 1e-12);
    NEAR(r.v_err_rms_mps, sqrt((0.01 + 0.01 + 0.09) / 3.0), 1e-12);
    oa_fom_free(&f);

    /* never a bias: no figures (have_figures 0), the counts still there */
    oa_fom_init(&f, 10.0);
    for (uint32_t i = 0; i < 10; i++) {
        oa_fom_sample_t s = sample(i, 10.0, (double)i, 0.25, 1, 0);
        oa_fom_add_sample(&f, &s);
    }
    oa_fom_finish(&f, &r);
    assert_int_equal(r.samples, 10);
    assert_int_equal(r.have_figures, 0);
    oa_fom_free(&f);

    /* nothing at all */
    oa_fom_init(&f, 10.0);
    oa_fom_finish(&f, &r);
    assert_int_equal(r.samples, 0);
    assert_int_equal(r.have_figures, 0);
    oa_fom_free(&f);
}

/* A reference speed between its records (CAN at its own rate): linear interpolation, and none
 * outside the records. */
static void reference_speed(void **state)
{
    (void)state;
    oa_fom_t f;
    oa_fom_result_t r;
    oa_fom_init(&f, 10.0);
    oa_fom_add_ref(&f, 50000u, 10.0);
    oa_fom_add_ref(&f, 550000u, 15.0);
    oa_fom_add_ref(&f, 1050000u, 15.0);
    NEAR(oa_fom_ref_speed_at(&f, 50000u), 10.0, 1e-12);
    NEAR(oa_fom_ref_speed_at(&f, 300000u), 12.5, 1e-12);
    NEAR(oa_fom_ref_speed_at(&f, 425000u), 13.75, 1e-12);
    NEAR(oa_fom_ref_speed_at(&f, 800000u), 15.0, 1e-12);
    assert_true(isnan(oa_fom_ref_speed_at(&f, 0u)));
    assert_true(isnan(oa_fom_ref_speed_at(&f, 1100000u)));
    oa_fom_free(&f);

    /* samples 0..9 at 12 m/s, records at 0.05 s (10 m/s) and 0.55 s (15 m/s), then 1.05 s (15):
     * sample i at 0.1 i s compared with 10 + 10 (0.1 i - 0.05) for i = 1..5, 15 after;
     * sample 0 lies before the first record: not compared.
     *   errors 12 - (10.5, 11.5, 12.5, 13.5, 14.5) = 1.5 0.5 -0.5 -1.5 -2.5, then -3 (i = 6..9)
     *   sum e^2 = 2.25 + 0.25 + 0.25 + 2.25 + 6.25 + 4 x 9 = 47.25 over 9: RMS sqrt(5.25); max 3 */
    oa_fom_init(&f, 10.0);
    for (uint32_t i = 0; i < 10; i++) {
        oa_fom_sample_t s = sample(i, 12.0, 1.2 * i, 1.0, 1, 1);
        oa_fom_add_sample(&f, &s);
        if (i == 0) {
            oa_fom_add_ref(&f, 50000u, 10.0);
        } else if (i == 5) {
            oa_fom_add_ref(&f, 550000u, 15.0);
        }
    }
    oa_fom_add_ref(&f, 1050000u, 15.0);
    oa_fom_finish(&f, &r);
    assert_int_equal(r.have_ref, 1);
    assert_int_equal(r.have_truth, 0);
    NEAR(r.v_err_rms_mps, sqrt(5.25), 1e-12);
    NEAR(r.v_err_max_mps, 3.0, 1e-12);
    /* |e| <= 1 sigma (1 m/s): 0.5 -0.5 -> 2 of 9; <= 2: 1.5 0.5 -0.5 -1.5 -> 4 of 9 */
    NEAR(r.sigma1_cover, 2.0 / 9.0, 1e-12);
    NEAR(r.sigma2_cover, 4.0 / 9.0, 1e-12);
    /* distance: the reference integrated over the compared samples 1..9 (trapezoids of the
     * values above) against the INS 1.2 m a sample, from sample 1: at sample 9 the reference
     * has 0.1 (11 + 12 + 13 + 14 + 14.75 + 15 x 3) = 10.975 m, the INS 9.6 m: |err| 1.375 */
    NEAR(r.pos_err_max_m, 1.375, 1e-9);
    oa_fom_free(&f);
}

/* ---- long runs against numpy ---- */

typedef struct {
    uint64_t s;
} lcg_t; /* the test's own generator (not the simulator's): numbers only */

static double uni(lcg_t *g)
{
    g->s = g->s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(g->s >> 11) / 9007199254740992.0;
}

static double gauss(lcg_t *g)
{
    double u1 = uni(g), u2 = uni(g);
    return sqrt(-2.0 * log(u1 + 1e-300)) * cos(6.283185307179586 * u2);
}

typedef struct {
    int use_truth;
    uint64_t eval_from_us;
    int streamed;
} run_cfg_t;

typedef struct {
    const char *key;
    double value;
} ref_kv_t;

static double ref_get(ref_kv_t *kv, int n, const char *key)
{
    for (int i = 0; i < n; i++) {
        if (strcmp(kv[i].key, key) == 0) {
            return kv[i].value;
        }
    }
    fail_msg("fom_reference.py printed no '%s'", key);
    return NAN;
}

static void check_fig(const char *what, double got, double want)
{
    double tol = 1e-9 * (1.0 + fabs(want));
    if (!(fabs(got - want) <= tol)) {
        fail_msg("%s: lib_fom %.12g, numpy %.12g", what, got, want);
    }
    print_message("  %-20s lib_fom %.9f numpy %.9f\n", what, got, want);
}

static void random_run(const run_cfg_t *cfg)
{
    char dir[] = "/tmp/test_lib_fom.XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[5][300];
    const char *names[5] = {"samples.csv", "epochs.csv", "refs.csv", "truth.csv", "setup.csv"};
    FILE *fp[5];
    for (int k = 0; k < 5; k++) {
        snprintf(path[k], sizeof path[k], "%s/%s", dir, names[k]);
        fp[k] = fopen(path[k], "w");
        assert_non_null(fp[k]);
    }
    const uint32_t n = 3000; /* 5 min at 10 Hz */
    const double rate = 10.0;
    /* outages: one across the figures' start (2-8 s), two later */
    const double out_s[3][2] = {{2.0, 8.0}, {60.0, 90.0}, {150.0, 210.0}};
    oa_fom_t f;
    oa_fom_init(&f, rate);
    if (cfg->streamed) {
        oa_fom_stream(&f);
    }
    f.eval_from_us = cfg->eval_from_us;
    fprintf(fp[4], "0,%.17g\n1,%.17g\n2,3\n", rate, (double)cfg->eval_from_us);
    for (int k = 0; k < 3; k++) {
        uint64_t a = (uint64_t)llround(out_s[k][0] * 1e6), b = (uint64_t)llround(out_s[k][1] * 1e6);
        oa_fom_add_outage(&f, a, b);
        fprintf(fp[4], "%d,%llu\n%d,%llu\n", 10 + 2 * k, (unsigned long long)a, 11 + 2 * k, (unsigned long long)b);
    }
    lcg_t g = {12345u + (uint64_t)cfg->use_truth * 7u + cfg->eval_from_us};
    double ins_d = 0.0, tr_d = 0.0, drift = 0.0, prev_v = 0.0;
    uint32_t epochs = 0;
    double truth_v[3000];
    uint64_t ref_t = 30000u; /* the reference at 4 Hz, off the sample stamps */
    for (uint32_t i = 0; i < n; i++) {
        double t = i / rate;
        double v = 20.0 + 5.0 * sin(t / 30.0);
        truth_v[i] = v;
        if (i > 0) {
            tr_d += 0.5 * (v + prev_v) / rate;
        }
        prev_v = v;
        drift += 0.01 * gauss(&g);
        double speed = v + drift + 0.1 * gauss(&g);
        ins_d += speed / rate;
        double sigma = 0.2 + 0.3 * uni(&g);
        double bias = -0.2 + 0.05 * gauss(&g);
        int bias_valid = i >= 40 && uni(&g) > 0.05;
        int in_out = 0;
        for (int k = 0; k < 3; k++) {
            in_out |= t >= out_s[k][0] && t < out_s[k][1];
        }
        /* an epoch observed 2 s ago, applied now, once a second outside the outages */
        int apply = i % 10 == 5 && i >= 25 && !in_out;
        if (apply) {
            epochs++;
        }
        oa_fom_sample_t s = sample(i, speed, ins_d, sigma, (int)epochs, bias_valid);
        s.bias_mps2 = bias;
        oa_fom_add_sample(&f, &s);
        fprintf(fp[0], "%llu,%u,%.17g,%.17g,%.17g,%.17g,%d,%u\n", (unsigned long long)s.t_us, i, speed, ins_d, sigma,
                bias, bias_valid, epochs);
        if (apply) {
            uint32_t obs = i - 20;
            double gps = truth_v[obs] + 0.05 * gauss(&g);
            oa_fom_add_epoch(&f, obs, gps);
            fprintf(fp[1], "%u,%u,%.17g\n", i, obs, gps);
        }
        if (cfg->use_truth) {
            oa_fom_add_truth(&f, s.t_us, v, tr_d, bias);
            fprintf(fp[3], "%llu,%.17g,%.17g\n", (unsigned long long)s.t_us, v, tr_d);
        } else {
            while (ref_t <= s.t_us + 50000u && ref_t < 290000000u) {
                double rv = 20.0 + 5.0 * sin((double)ref_t / 1e6 / 30.0) + 0.02 * gauss(&g);
                oa_fom_add_ref(&f, ref_t, rv);
                fprintf(fp[2], "%llu,%.17g\n", (unsigned long long)ref_t, rv);
                ref_t += 250000u;
            }
        }
    }
    for (int k = 0; k < 5; k++) {
        fclose(fp[k]);
    }
    oa_fom_result_t r;
    oa_fom_finish(&f, &r);
    if (cfg->streamed) {
        assert_int_equal(f.n_samples, 0); /* streamed: nothing kept */
    } else {
        assert_int_equal(f.n_samples, n);
    }
    oa_fom_free(&f);

    char cmd[700];
    snprintf(cmd, sizeof cmd, "'%s' '%s' '%s'", ONEAXIS_PYTHON, FOM_REFERENCE, dir);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    ref_kv_t kv[40];
    char keys[40][40];
    int nkv = 0;
    while (nkv < 40 && fscanf(p, "%39s %lf", keys[nkv], &kv[nkv].value) == 2) {
        kv[nkv].key = keys[nkv];
        nkv++;
    }
    assert_int_equal(pclose(p), 0);
    assert_true(nkv >= 15);
    print_message("%s, eval_from %.1f s, %s:\n", cfg->use_truth ? "truth" : "reference speed",
                  (double)cfg->eval_from_us / 1e6, cfg->streamed ? "streamed" : "kept");
    assert_int_equal(r.samples, (uint32_t)ref_get(kv, nkv, "samples"));
    assert_int_equal(r.epochs, (uint32_t)ref_get(kv, nkv, "epochs"));
    assert_int_equal(r.have_figures, (int)ref_get(kv, nkv, "have_figures"));
    assert_int_equal(r.have_outage, (int)ref_get(kv, nkv, "have_outage"));
    assert_int_equal(r.have_truth, cfg->use_truth);
    assert_int_equal(r.have_ref, !cfg->use_truth);
    check_fig("v_rss_mps", r.v_rss_mps, ref_get(kv, nkv, "v_rss"));
    check_fig("pos_rss_m", r.pos_rss_m, ref_get(kv, nkv, "pos_rss"));
    check_fig("bias_mean", r.bias_mean, ref_get(kv, nkv, "bias_mean"));
    check_fig("bias_rms", r.bias_rms, ref_get(kv, nkv, "bias_rms"));
    check_fig("v_err_rms_mps", r.v_err_rms_mps, ref_get(kv, nkv, "v_err_rms"));
    check_fig("v_err_max_mps", r.v_err_max_mps, ref_get(kv, nkv, "v_err_max"));
    check_fig("pos_err_max_m", r.pos_err_max_m, ref_get(kv, nkv, "pos_err_max"));
    check_fig("sigma1_cover", r.sigma1_cover, ref_get(kv, nkv, "sigma1_cover"));
    check_fig("sigma2_cover", r.sigma2_cover, ref_get(kv, nkv, "sigma2_cover"));
    check_fig("outage_v_err_max", r.outage_v_err_max_mps, ref_get(kv, nkv, "outage_v_err_max"));
    check_fig("outage_v_err_rms", r.outage_v_err_rms_mps, ref_get(kv, nkv, "outage_v_err_rms"));
    check_fig("outage_pos_err_max", r.outage_pos_err_max_m, ref_get(kv, nkv, "outage_pos_err_max"));
    /* the figures are not trivially zero */
    assert_true(r.v_err_rms_mps > 0.05 && r.outage_pos_err_max_m > 1.0 && r.v_rss_mps > 0.01);
    assert_true(r.sigma1_cover > 0.0 && r.sigma1_cover < r.sigma2_cover);
    for (int k = 0; k < 5; k++) {
        unlink(path[k]);
    }
    rmdir(dir);
}

static void numpy_truth(void **state)
{
    (void)state;
    run_cfg_t c = {1, 0, 0};
    random_run(&c);
    c.streamed = 1;
    random_run(&c);
    c.eval_from_us = 100000000u; /* from 100 s: inside no outage; the 150-210 s one counts */
    random_run(&c);
}

static void numpy_reference(void **state)
{
    (void)state;
    run_cfg_t c = {0, 0, 0};
    random_run(&c);
    c.streamed = 1;
    random_run(&c);
    c.eval_from_us = 70000000u; /* from 70 s: inside the 60-90 s outage */
    random_run(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hand_worked),  cmocka_unit_test(against_gps),   cmocka_unit_test(epoch_ring),   cmocka_unit_test(reference_late),   cmocka_unit_test(start_rules),
        cmocka_unit_test(reference_speed), cmocka_unit_test(numpy_truth), cmocka_unit_test(numpy_reference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
