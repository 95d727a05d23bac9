/*
 * test_lib_sim.c - the drive simulator (tools/oneaxis/lib_sim.h) through its public functions:
 * determinism for a seed, a cut log (skip_s) that is the whole log's tail, the sentences of one
 * fix worked out by hand, the PRNG's moments, and every scenario's log measured another way by
 * tests/tools/sim_reference.py (pynmea2 for every sentence, numpy for the physics: speed
 * integrates to distance, the accelerometer record is dv/dt + g sin(grade) + bias within the
 * noise, GPS velocity and position against truth, 10 Hz samples and 1 Hz epochs).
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

#include "lib_sim.h"
#include "oa_checksum.h"

#ifndef ONEAXIS_PYTHON
#error "ONEAXIS_PYTHON: the interpreter with numpy and pynmea2 (tests/tools/CMakeLists.txt)"
#endif
#ifndef SIM_REFERENCE
#error "SIM_REFERENCE: tests/tools/sim_reference.py"
#endif

static char *sim_text(const oa_sim_options_t *o, size_t *len)
{
    char *buf = NULL;
    FILE *m = open_memstream(&buf, len);
    assert_non_null(m);
    assert_int_equal(oa_sim_write(o, m), 0);
    assert_int_equal(fclose(m), 0);
    return buf;
}

/* The records of one type, as lines, in order (a copy, NUL-separated in one buffer). */
typedef struct {
    char **line;
    size_t n;
    char *store;
} lines_t;

static lines_t of_type(const char *text, size_t len, char type)
{
    lines_t l = {calloc(len / 4 + 1, sizeof(char *)), 0, malloc(len + 1)};
    assert_non_null(l.line);
    assert_non_null(l.store);
    memcpy(l.store, text, len);
    l.store[len] = '\0';
    for (char *p = strtok(l.store, "\n"); p != NULL; p = strtok(NULL, "\n")) {
        const char *sp = strchr(p, ' ');
        if (p[0] != '#' && sp != NULL && sp[1] == type && (sp[2] == ' ' || sp[2] == '\0')) {
            l.line[l.n++] = p;
        }
    }
    return l;
}

static void lines_free(lines_t *l)
{
    free(l->line);
    free(l->store);
}

static void determinism(void **state)
{
    (void)state;
    oa_sim_options_t o;
    assert_int_equal(oa_sim_default_options(&o, "car-highway"), 0);
    o.seconds = 120;
    size_t l1, l2, l3;
    char *a = sim_text(&o, &l1), *b = sim_text(&o, &l2);
    assert_int_equal(l1, l2);
    assert_memory_equal(a, b, l1); /* the same seed: the same bytes */
    o.seed = 2;
    char *c = sim_text(&o, &l3);
    assert_true(l3 != l1 || memcmp(a, c, l1) != 0);
    /* the drive is the scenario's: another seed, the same truth speed and distance, other
     * sensor codes and sentences */
    lines_t ta = of_type(a, l1, 'T'), tc = of_type(c, l3, 'T');
    assert_int_equal(ta.n, 1200);
    assert_int_equal(tc.n, ta.n);
    for (size_t i = 0; i < ta.n; i++) {
        double s1, d1, s2, d2;
        assert_int_equal(sscanf(strchr(ta.line[i], 'T') + 1, "%lf %lf", &s1, &d1), 2);
        assert_int_equal(sscanf(strchr(tc.line[i], 'T') + 1, "%lf %lf", &s2, &d2), 2);
        assert_true(s1 == s2 && d1 == d2);
    }
    lines_t aa = of_type(a, l1, 'A'), ac = of_type(c, l3, 'A');
    size_t differ = 0;
    for (size_t i = 0; i < aa.n; i++) {
        differ += strcmp(aa.line[i], ac.line[i]) != 0;
    }
    assert_true(differ > aa.n / 2);
    /* the gyro's records are added, nothing else changes */
    o.seed = 1;
    o.write_gyro = 1;
    size_t lg;
    char *g = sim_text(&o, &lg);
    lines_t ga = of_type(g, lg, 'A'), gg = of_type(g, lg, 'G'), gn = of_type(g, lg, 'N'), an = of_type(a, l1, 'N');
    assert_int_equal(gg.n, 1200);
    assert_int_equal(ga.n, aa.n);
    for (size_t i = 0; i < aa.n; i++) {
        assert_string_equal(ga.line[i], aa.line[i]);
    }
    assert_int_equal(gn.n, an.n);
    for (size_t i = 0; i < an.n; i++) {
        assert_string_equal(gn.line[i], an.line[i]);
    }
    lines_t *all[] = {&ta, &tc, &aa, &ac, &ga, &gg, &gn, &an};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
        lines_free(all[i]);
    }
    free(a);
    free(b);
    free(c);
    free(g);
    /* a name that is not a scenario, a length that is none */
    assert_int_equal(oa_sim_default_options(&o, "car-moon"), -1);
    assert_int_equal(oa_sim_default_options(&o, "car-level"), 0);
    o.seconds = 0;
    FILE *devnull = fopen("/dev/null", "w");
    assert_int_equal(oa_sim_write(&o, devnull), -1);
    fclose(devnull);
}

/* A log cut skip_s into the drive is the whole log's tail: the same codes, sentences and truth
 * speeds at stamps skip_s earlier, the truth distance from the cut. */
static void cut_log(void **state)
{
    (void)state;
    oa_sim_options_t o;
    assert_int_equal(oa_sim_default_options(&o, "car-level"), 0);
    size_t lw, lc;
    char *whole = sim_text(&o, &lw);
    o.skip_s = 20.0;
    o.seconds = 66.0;
    char *cut = sim_text(&o, &lc);
    lines_t wa = of_type(whole, lw, 'A'), ca = of_type(cut, lc, 'A');
    assert_int_equal(wa.n, 860);
    assert_int_equal(ca.n, 660);
    for (size_t i = 0; i < ca.n; i++) {
        unsigned long long t1, t2;
        unsigned i1, i2, c1, c2;
        assert_int_equal(sscanf(wa.line[i + 200], "%llu A %u %u", &t1, &i1, &c1), 3);
        assert_int_equal(sscanf(ca.line[i], "%llu A %u %u", &t2, &i2, &c2), 3);
        assert_true(t2 == t1 - 20000000ull && i2 == i1 - 200 && c2 == c1);
    }
    lines_t wn = of_type(whole, lw, 'N'), cn = of_type(cut, lc, 'N');
    size_t first = 0;
    while (strtoull(wn.line[first], NULL, 10) < 20000000ull) {
        first++;
    }
    assert_int_equal(cn.n, wn.n - first);
    for (size_t i = 0; i < cn.n; i++) {
        char *s1, *s2;
        unsigned long long t1 = strtoull(wn.line[first + i], &s1, 10), t2 = strtoull(cn.line[i], &s2, 10);
        assert_true(t2 == t1 - 20000000ull);
        assert_string_equal(s1, s2);
    }
    lines_t wt = of_type(whole, lw, 'T'), ct = of_type(cut, lc, 'T');
    double s0, d0, b0;
    assert_int_equal(sscanf(strchr(wt.line[200], 'T') + 1, "%lf %lf %lf", &s0, &d0, &b0), 3);
    for (size_t i = 0; i < ct.n; i++) {
        double s1, d1, s2, d2;
        assert_int_equal(sscanf(strchr(wt.line[i + 200], 'T') + 1, "%lf %lf", &s1, &d1), 2);
        assert_int_equal(sscanf(strchr(ct.line[i], 'T') + 1, "%lf %lf", &s2, &d2), 2);
        assert_true(s1 == s2);
        assert_true(fabs((d1 - d0) - d2) <= 1.5e-4); /* both printed to 0.1 mm */
    }
    assert_true(d0 > 10.0); /* the cut is into the drive, not at rest */
    lines_t *all[] = {&wa, &ca, &wn, &cn, &wt, &ct};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
        lines_free(all[i]);
    }
    free(whole);
    free(cut);
}

static unsigned xor_of(const char *s, size_t n)
{
    unsigned x = 0;
    for (size_t i = 0; i < n; i++) {
        x ^= (unsigned char)s[i];
    }
    return x;
}

/* One fix, its sentences worked out by hand: 22.996667 N = 22 deg 59.8000', 120.218333 E =
 * 120 deg 13.1000'; velocity 3 east 4 north (5 m/s = 9.7192 kn, course atan2(3, 4) = 36.87 deg). */
static void fix_sentences(void **state)
{
    (void)state;
    oa_sim_fix_t fix = {12000.0 + 61.0, 1, 22.996667, 120.218333, 40.0, 8, 3.0, 4.0, -0.5, "140502"};
    char s[3][OA_SIM_SENTENCE_MAX];
    assert_int_equal(oa_sim_fix_sentences(&fix, s), 3);
    const char *want[3] = {"$GPGGA,032101,2259.8000,N,12013.1000,E,1,08,1.1,40.0,M,18.3,M,,",
                           "$GPRMC,032101,A,2259.8000,N,12013.1000,E,009.7,036.9,140502,003.1,W", "$PGRMV,3.0,4.0,-0.5"};
    for (int k = 0; k < 3; k++) {
        size_t n = strlen(want[k]);
        char tail[8];
        snprintf(tail, sizeof tail, "*%02X", xor_of(want[k] + 1, n - 1));
        assert_memory_equal(s[k], want[k], n);
        assert_string_equal(s[k] + n, tail);
        assert_int_equal(oa_checksum_nmea(want[k] + 1, n - 1), xor_of(want[k] + 1, n - 1));
    }
    /* no fix: GGA and RMC with empty fields, no PGRMV */
    fix.valid = 0;
    assert_int_equal(oa_sim_fix_sentences(&fix, s), 2);
    const char *nofix[2] = {"$GPGGA,032101,,,,,0,00,,,M,,M,,*", "$GPRMC,032101,V,,,,,,,140502,003.1,W*"};
    for (int k = 0; k < 2; k++) {
        assert_int_equal(strncmp(s[k], nofix[k], strlen(nofix[k])), 0);
        assert_int_equal(strlen(s[k]), strlen(nofix[k]) + 2);
    }
    /* minutes that round to 60 carry into the degrees; south and west */
    fix.valid = 1;
    fix.lat_deg = -(10.0 + 59.999999 / 60.0);
    fix.lon_deg = -(5.0 + 30.0 / 60.0);
    oa_sim_fix_sentences(&fix, s);
    assert_non_null(strstr(s[0], ",1100.0000,S,00530.0000,W,"));
    /* the offsets of a GPS 25 at 38400 baud: GGA, then RMC and PGRMV a few ms later */
    assert_true(oa_sim_fix_offsets_us[0] == 0 && oa_sim_fix_offsets_us[0] < oa_sim_fix_offsets_us[1] &&
                oa_sim_fix_offsets_us[1] < oa_sim_fix_offsets_us[2] && oa_sim_fix_offsets_us[2] < 100000u);
    /* oa_checksum_finish (the one finisher the simulator uses) appends the checksum of what is
     * between '$' and the end */
    char line[OA_SIM_SENTENCE_MAX] = "$GPXYZ,1,2";
    assert_int_equal(oa_checksum_finish(line, strlen(line), sizeof line, false), 13);
    char want_line[32];
    snprintf(want_line, sizeof want_line, "$GPXYZ,1,2*%02X", xor_of("GPXYZ,1,2", 9));
    assert_string_equal(line, want_line);
}

static void rng(void **state)
{
    (void)state;
    oa_sim_rng_t a, b;
    oa_sim_rng_seed(&a, 42);
    oa_sim_rng_seed(&b, 42);
    for (int i = 0; i < 1000; i++) {
        assert_true(oa_sim_rng_next(&a) == oa_sim_rng_next(&b));
    }
    oa_sim_rng_seed(&b, 43);
    assert_true(oa_sim_rng_next(&a) != oa_sim_rng_next(&b));
    /* N(0, 1): mean and variance of 200 000 draws within 5 standard errors */
    oa_sim_rng_seed(&a, 7);
    const int n = 200000;
    double sum = 0, sq = 0, q4 = 0;
    int within1 = 0;
    for (int i = 0; i < n; i++) {
        double x = oa_sim_rng_gauss(&a);
        sum += x;
        sq += x * x;
        q4 += x * x * x * x;
        within1 += fabs(x) <= 1.0;
    }
    double mean = sum / n, var = sq / n - mean * mean, kurt = q4 / n;
    print_message("gauss: mean %+.4f var %.4f E[x^4] %.3f within 1: %.4f\n", mean, var, kurt, (double)within1 / n);
    assert_true(fabs(mean) < 5.0 / sqrt(n));
    assert_true(fabs(var - 1.0) < 5.0 * sqrt(2.0 / n));
    assert_true(fabs(kurt - 3.0) < 5.0 * sqrt(96.0 / n));
    /* P(|x| <= 1) = erf(1 / sqrt 2) */
    double p = erf(1.0 / sqrt(2.0));
    assert_true(fabs((double)within1 / n - p) < 5.0 * sqrt(p * (1 - p) / n));
}

/* ---- every scenario measured by sim_reference.py ---- */

typedef struct {
    char key[40];
    double v;
} kv_t;

static int measure(const oa_sim_options_t *o, kv_t *kv, int cap)
{
    char path[] = "/tmp/test_lib_sim.XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_int_equal(oa_sim_write(o, f), 0);
    assert_int_equal(fclose(f), 0);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "'%s' '%s' '%s'", ONEAXIS_PYTHON, SIM_REFERENCE, path);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    int n = 0;
    while (n < cap && fscanf(p, "%39s %lf", kv[n].key, &kv[n].v) == 2) {
        n++;
    }
    assert_int_equal(pclose(p), 0);
    unlink(path);
    return n;
}

static double get(const kv_t *kv, int n, const char *key)
{
    for (int i = 0; i < n; i++) {
        if (strcmp(kv[i].key, key) == 0) {
            return kv[i].v;
        }
    }
    fail_msg("sim_reference.py printed no '%s'", key);
    return NAN;
}

/* vib_mps2: the scenario's vibration budget at the sensor beside its white noise (the car's
 * engine order and broadband, about 0.1 m/s^2; the ultralight's two-stroke through the
 * airframe, about 0.5) */
static void check_scenario(const oa_sim_options_t *o, int with_grade, double vib_mps2)
{
    kv_t kv[64];
    int n = measure(o, kv, 64);
    print_message("%s, %.0f s, seed %llu, outages %d, latency %.1f s, accel noise %.2f:\n", o->scenario, o->seconds,
                  (unsigned long long)o->seed, o->n_outages, o->gps_latency_s, o->accel_noise_mps2);
    for (int i = 0; i < n; i++) {
        print_message("  %-20s %.6g\n", kv[i].key, kv[i].v);
    }
    /* the fix of second k is received at k + latency - 0.05 s, within the log's last sample */
    const double epochs = floor(o->seconds - 0.1 - (o->gps_latency_s - 0.05) + 1e-9) + 1.0;
    /* every sentence a valid NMEA sentence (pynmea2, checksum checked), pynmea2 awake */
    assert_true(get(kv, n, "pynmea2_catches_bad") == 1.0);
    assert_true(get(kv, n, "nmea_bad") == 0.0);
    /* 10 Hz samples, 1 Hz epochs received latency after their fix, RMC/PGRMV just after */
    assert_true(get(kv, n, "a_count") == o->seconds * 10.0);
    assert_true(get(kv, n, "a_bad_stamp") == 0.0);
    assert_true(get(kv, n, "gga") == epochs);
    assert_true(get(kv, n, "rmc") == get(kv, n, "gga"));
    assert_true(get(kv, n, "epoch_bad_stamp") == 0.0);
    assert_true(get(kv, n, "utc_bad_step") == 0.0);
    assert_true(fabs(get(kv, n, "first_gga_s") - (o->gps_latency_s - 0.05)) < 1e-6);
    assert_true(get(kv, n, "first_utc_s") == fmod(floor(o->start_utc_s), 86400.0));
    /* outages: no fix and no PGRMV inside, a fix outside */
    double nofix = 0;
    for (int k = 0; k < o->n_outages; k++) {
        nofix += o->outages[k].to_s - o->outages[k].from_s;
    }
    assert_true(get(kv, n, "fix_in_outage") == 0.0 && get(kv, n, "rmv_in_outage") == 0.0);
    assert_true(get(kv, n, "gga_nofix") == nofix); /* one epoch a second, received at .95 s */
    assert_true(get(kv, n, "rmv") == get(kv, n, "gga") - get(kv, n, "gga_nofix"));
    /* truth: the distance is the speed integrated (trapezoids at 10 Hz against 1 kHz truth) */
    assert_true(get(kv, n, "dist_int_err_max") < 0.05 + 1e-4 * get(kv, n, "dist_total"));
    /* GPS: |velocity| is the truth speed at the fix time within the receiver's noise (3-D:
     * per axis gps_vel_noise, 1.5 x on the up axis, printed to 0.1 m/s) */
    assert_true(fabs(get(kv, n, "gps_speed_err_mean")) < 0.02);
    assert_true(get(kv, n, "gps_speed_err_sd") < 2.0 * o->gps_vel_noise_mps + 0.03);
    assert_true(get(kv, n, "rmc_vs_rmv_max") < 0.11);  /* RMC to 0.1 kn, PGRMV to 0.1 m/s per axis */
    assert_true(get(kv, n, "course_err_max") < 3.0);
    assert_true(get(kv, n, "pos_err_sd") < 3.0);       /* 2 m position noise */
    /* the accelerometer: A - bias - dv/dt = g sin(grade) + noise */
    assert_true(fabs(get(kv, n, "accel_mean")) < 0.03);
    assert_true(get(kv, n, "accel_sd") < 1.5 * hypot(vib_mps2, o->accel_noise_mps2));
    assert_true(get(kv, n, "accel_sd") > o->accel_noise_mps2 * 0.9);
    if (with_grade) {
        assert_true(get(kv, n, "grade_range") > 0.8); /* 3 deg hills: g sin 3 deg = 0.51 m/s^2 each way */
        assert_true(fabs(get(kv, n, "accel_slope") - 1.0) < 0.05);
    }
    if (o->start_utc_s + o->seconds > 86400.0) {
        assert_true(get(kv, n, "dates") == 2.0 && get(kv, n, "last_date") == 150502.0);
    } else {
        assert_true(get(kv, n, "dates") == 1.0 && get(kv, n, "last_date") == 140502.0);
    }
}

static void scenarios_measured(void **state)
{
    (void)state;
    int count = 0;
    for (const char *const *s = oa_sim_scenarios; *s != NULL; s++, count++) {
        oa_sim_options_t o;
        assert_int_equal(oa_sim_default_options(&o, *s), 0);
        assert_string_equal(o.scenario, *s);
        if (strcmp(*s, "car-tilt") == 0) {
            continue; /* 15 deg mount tilt: the record is a cos(tilt), checked in replay.simulate_physics */
        }
        check_scenario(&o, strcmp(*s, "car-hilly") == 0, strcmp(*s, "ultralight") == 0 ? 0.5 : 0.1);
    }
    assert_int_equal(count, 5);
}

static void options_measured(void **state)
{
    (void)state;
    oa_sim_options_t o;
    assert_int_equal(oa_sim_default_options(&o, "car-hilly"), 0);
    /* outages, another latency, a noisier part, another seed, a drive across midnight */
    o.seconds = 200;
    o.seed = 9;
    o.outages[0] = (oa_sim_interval_t){50.0, 80.0};
    o.outages[1] = (oa_sim_interval_t){120.0, 125.0};
    o.n_outages = 2;
    o.gps_latency_s = 1.0;
    o.accel_noise_mps2 = 0.5;
    o.start_utc_s = 86400.0 - 100.0;
    check_scenario(&o, 1, 0.1);
}

/* A receiver with a long latency (the log format allows up to 60 s): every second still has
 * its fix, received latency later (the simulator once held at most 8 fixes in flight and
 * stopped making fixes for good when a ninth was due). */
static void long_latency(void **state)
{
    (void)state;
    oa_sim_options_t o;
    assert_int_equal(oa_sim_default_options(&o, "car-level"), 0);
    o.gps_latency_s = 9.0;
    check_scenario(&o, 0, 0.1);
    o.gps_latency_s = 60.5; /* beyond what the log can say (M gps_latency_ms 0..60000) */
    FILE *devnull = fopen("/dev/null", "w");
    assert_int_equal(oa_sim_write(&o, devnull), -1);
    o.gps_latency_s = -0.1;
    assert_int_equal(oa_sim_write(&o, devnull), -1);
    fclose(devnull);
}

/* The PPS edges and the gyro records, decoded here: a P record at each whole second the receiver
 * has a fix (none in an outage), just before that second's sample; a G record before each sample,
 * int16 big-endian 0.01 deg/s, status 0, the XOR of the three bytes. On the level road with no
 * noise and a drift of 0.5 deg/s every record reads 50. */
static void pps_and_gyro(void **state)
{
    (void)state;
    oa_sim_options_t o;
    assert_int_equal(oa_sim_default_options(&o, "car-level"), 0);
    o.write_pps = 1;
    o.write_gyro = 1;
    o.gyro_noise_dps = 0.0;
    o.gyro_bias_dps = 0.5;
    o.outages[0] = (oa_sim_interval_t){30.0, 40.0};
    o.n_outages = 1;
    size_t len;
    char *text = sim_text(&o, &len);
    lines_t p = of_type(text, len, 'P'), g = of_type(text, len, 'G'), a = of_type(text, len, 'A');
    assert_int_equal(p.n, 86 - 10);
    for (size_t i = 0; i < p.n; i++) {
        unsigned long long t = strtoull(p.line[i], NULL, 10);
        assert_true(t % 1000000ull == 0 && !(t >= 30000000ull && t < 40000000ull));
        /* the next record is the A record of that stamp (a G record first when there is one) */
        char *next = p.line[i] + strlen(p.line[i]) + 1;
        assert_true(strtoull(next, NULL, 10) == t);
    }
    assert_int_equal(g.n, a.n);
    for (size_t i = 0; i < g.n; i++) {
        unsigned long long t, ta;
        unsigned idx, idx_a, code, b[4];
        assert_int_equal(sscanf(g.line[i], "%llu G %u %2x%2x%2x%2x", &t, &idx, &b[0], &b[1], &b[2], &b[3]), 6);
        assert_int_equal(sscanf(a.line[i], "%llu A %u %u", &ta, &idx_a, &code), 3);
        assert_true(t == ta && idx == idx_a);
        assert_int_equal(b[3], b[0] ^ b[1] ^ b[2]);
        assert_int_equal(b[2], 0);
        int16_t rate = (int16_t)(uint16_t)((b[0] << 8) | b[1]);
        assert_int_equal(rate, 50);
    }
    lines_free(&p);
    lines_free(&g);
    lines_free(&a);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(determinism),        cmocka_unit_test(cut_log), cmocka_unit_test(fix_sentences),
        cmocka_unit_test(rng),                cmocka_unit_test(scenarios_measured),
        cmocka_unit_test(options_measured),   cmocka_unit_test(long_latency),
        cmocka_unit_test(pps_and_gyro),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
