/*
 * cmd_score.c - `oneaxis score`: the real-drive scorecard (docs/real-drives.md, issue 13).
 *
 * For each drive (every real drive of the shared data with a reference speed, imported here
 * into temporary logs, or the LOGs given) GPS is withheld over outage sets, one replay of the
 * core per outage through the replay's own --outage machinery (lib_replay), with the replay
 * options given (none: the core's defaults). Each outage is compared with the log's R
 * records (lib_fom's reference look-up) and with two yardsticks computed here from the
 * same log: the hindsight floor (the best constant bias, knowing the reference) and a plain
 * 2-state least-squares fit to the 30 s of GPS speeds before the outage, held through it.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "lib_args.h"
#include "lib_opts.h"
#include "lib_py.h"
#include "lib_replay.h"
#include "oa_replay_log.h"

/* score's own options, then the core's (oa_core_opts: one table for replay, score and run);
 * score parses them with oa_run_parse_option, the help comes from the table */
#define S OA_IN_SCORE
const oa_optdef_t oa_opts_score[] = {
    {"--json", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "the scorecard as JSON", 0, S, NULL},
    {"--markdown", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "the scorecard as Markdown", 0, S, NULL},
    {"--out", OA_OPTK_TEXT, "DIR", "", 0, 0, 0, NULL, NULL, "also write each drive's figures into DIR", 0, S, NULL},
    {"--data", OA_OPTK_TEXT, "DIR", "", 0, 0, 0, NULL, NULL,
     "the shared data folder (default: ONEAXIS_DATA or /work/shared/data)", 0, S, NULL},
    {NULL, OA_OPTK_FLAG, NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, oa_core_opts},
    {"--help", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "this help", 0, S, NULL},
    {NULL, OA_OPTK_FLAG, NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, NULL},
};
#undef S

int oa_cmd_score(int argc, char **argv);
int oa_cmd_import(int argc, char **argv);

static const char usage[] =
    "oneaxis score [--json | --markdown] [--out DIR] [--data DIR] [LOG...] [core options but --outage, --gyro]";

#define MAX_OUTAGES 256
#define LEARN_S 25.0          /* no outage starts earlier: the core's GPS-aided learning time (a one-minute
                                 * drive still gets its last 30 s as an outage) */
#define STRETCH_MIN_S 15.0    /* a natural stretch lasts at least this */
#define STRAIGHT_DPS 2.0      /* |GPS course rate| at most this is straight */
#define MOVING_MPS 3.0        /* GPS speed at least this is moving (and the course meaningful) */
#define PERIOD_S 30.0         /* the fixed-length outages start every 30 s */
#define BASELINE_S 30.0       /* the plain-LS baseline's window before the outage */

static const char *const set_names[] = {"natural", "10s", "20s", "30s"};
#define N_SETS 4

/* ---- what score reads from a log itself (besides replaying it) ---- */
typedef struct {
    double t_s, v;
} tv_t;

typedef struct {
    double t_s, speed_mps, course_deg;
} rmc_t;

typedef struct {
    const char *name;
    char *data;
    size_t len;
    double latency_s;                /* the log's M gps_latency_ms (the core's 2 s if none) */
    double *a_t, *a_mps2;            /* the samples, decoded through the core's accelerometer model */
    size_t n_a;
    tv_t *gps;                       /* PGRMV speed (3-D norm) at its time of validity */
    size_t n_gps;
    rmc_t *rmc;                      /* RMC speed and course at receive time */
    size_t n_rmc;
    size_t n_ref, n_gyro;
} drive_t;

static void *grow(void *p, size_t n, size_t elem)
{
    /* doubling at powers of two: amortised O(1) appends */
    if (n == 0 || (n & (n - 1)) == 0) {
        p = realloc(p, (n == 0 ? 1 : 2 * n) * elem);
        if (p == NULL) {
            fprintf(stderr, "oneaxis score: out of memory\n");
            exit(1);
        }
    }
    return p;
}

static int load_drive(drive_t *d, const char *path, const char *name, double asf)
{
    memset(d, 0, sizeof *d);
    d->name = name;
    d->latency_s = 2.0;
    if (oa_read_all(path, &d->data, &d->len, "score") != 0) {
        return -1;
    }
    /* the replay's own reader, lenient as the replay of the scores is not: what it skips here
     * the replay reports */
    oa_replay_log_t log;
    if (oa_replay_log_open_mem(&log, path, d->data, d->len, 1) != 0) {
        fprintf(stderr, "oneaxis score: %s\n", log.error);
        return -1;
    }
    oa_replay_rec_t rec;
    int rc;
    while ((rc = oa_replay_log_next(&log, &rec)) == 1) {
        const double t = (double)rec.t_us / 1e6;
        if (rec.type == OA_REC_ADC) {
            d->a_t = grow(d->a_t, d->n_a, sizeof *d->a_t);
            d->a_mps2 = grow(d->a_mps2, d->n_a, sizeof *d->a_mps2);
            d->a_t[d->n_a] = t;
            d->a_mps2[d->n_a] = ((double)rec.code * 5.0 / 4096.0 - 2.5) * asf;
            d->n_a++;
        } else if (rec.type == OA_REC_REF) {
            d->n_ref++;
        } else if (rec.type == OA_REC_GYRO) {
            d->n_gyro++;
        } else if (rec.type == OA_REC_META && rec.text_len == 14 && memcmp(rec.text, "gps_latency_ms", 14) == 0) {
            char *end;
            long ms = strtol(rec.value, &end, 10);
            if (end != rec.value) {
                d->latency_s = (double)ms / 1000.0;
            }
        } else if (rec.type == OA_REC_NMEA && strncmp(rec.text, "$PGRMV,", 7) == 0) {
            /* rec.text runs to the end of the line, NUL-terminated there */
            double e, nn, u = 0.0; /* an empty up field (no vertical velocity): the horizontal speed */
            if (sscanf(rec.text + 7, "%lf,%lf,%lf", &e, &nn, &u) >= 2) {
                d->gps = grow(d->gps, d->n_gps, sizeof *d->gps);
                d->gps[d->n_gps++] = (tv_t){t - d->latency_s, sqrt(e * e + nn * nn + u * u)};
            }
        } else if (rec.type == OA_REC_NMEA && rec.text_len > 7 && strncmp(rec.text + 3, "RMC,", 4) == 0) {
            /* $xxRMC,time,A,lat,N,lon,E,knots,course */
            const char *p = rec.text;
            for (int k = 0; k < 7 && p; k++) {
                p = strchr(p, ',');
                p = p ? p + 1 : NULL;
            }
            double kn, course;
            if (p && strstr(rec.text, ",A,") && sscanf(p, "%lf,%lf", &kn, &course) == 2) {
                d->rmc = grow(d->rmc, d->n_rmc, sizeof *d->rmc);
                d->rmc[d->n_rmc++] = (rmc_t){t, kn * 0.514444, course};
            }
        }
    }
    if (rc < 0) {
        fprintf(stderr, "oneaxis score: %s\n", log.error);
        oa_replay_log_close(&log);
        return -1;
    }
    oa_replay_log_close(&log);
    if (d->n_ref == 0) {
        fprintf(stderr, "oneaxis score: %s: no R records (score compares with the log's reference speed)\n", path);
        return -1;
    }
    if (d->n_a < 10 * (size_t)(LEARN_S + STRETCH_MIN_S)) {
        fprintf(stderr, "oneaxis score: %s: %zu samples, fewer than the %.0f s an outage needs after %.0f s of GPS\n",
                path, d->n_a, STRETCH_MIN_S, LEARN_S);
        return -1;
    }
    return 0;
}

static void free_drive(drive_t *d)
{
    free(d->data), free(d->a_t), free(d->a_mps2), free(d->gps), free(d->rmc);
}

/* ---- the outage sets ---- */
typedef struct {
    int set;
    double from_s, to_s;
} outage_t;

/* Natural stretches: maximal runs of GPS epochs (RMC, 1 Hz, at most 1.5 s apart) where the
 * car moves (>= 3 m/s) and goes straight (|course rate| <= 2 deg/s, the course difference of
 * the epochs either side over their time apart), trimmed to start after the learning time,
 * kept if at least 15 s long. */
static size_t natural_stretches(const drive_t *d, outage_t *out, size_t cap)
{
    size_t n = 0;
    double run_from = -1, run_to = -1;
    for (size_t i = 0; i <= d->n_rmc; i++) {
        int ok = 0;
        if (i > 0 && i + 1 < d->n_rmc) {
            double dc = fmod(d->rmc[i + 1].course_deg - d->rmc[i - 1].course_deg + 540.0, 360.0) - 180.0;
            double dt = d->rmc[i + 1].t_s - d->rmc[i - 1].t_s;
            ok = dt > 0 && dt <= 3.0 && fabs(dc / dt) <= STRAIGHT_DPS && d->rmc[i - 1].speed_mps >= MOVING_MPS &&
                 d->rmc[i].speed_mps >= MOVING_MPS && d->rmc[i + 1].speed_mps >= MOVING_MPS;
        }
        if (ok && run_from >= 0 && d->rmc[i].t_s - run_to <= 1.5) {
            run_to = d->rmc[i].t_s;
            continue;
        }
        if (run_from >= 0) {
            double from = run_from < LEARN_S ? LEARN_S : run_from;
            if (run_to - from >= STRETCH_MIN_S && n < cap) {
                out[n++] = (outage_t){0, from, run_to};
            }
        }
        run_from = ok ? d->rmc[i].t_s : -1;
        run_to = run_from;
    }
    return n;
}

/* Outages of len_s started every 30 s, counted back from the log's end so the last one ends
 * with it (on a one-minute drive that is the "last 20 s without GPS"); none before the
 * learning time. Chronological. */
static size_t periodic(const drive_t *d, int set, double len_s, outage_t *out, size_t cap)
{
    double end = d->a_t[d->n_a - 1];
    size_t n = 0;
    for (double to = end; to - len_s >= LEARN_S && n < cap; to -= PERIOD_S) {
        out[n++] = (outage_t){set, to - len_s, to};
    }
    for (size_t i = 0; i < n / 2; i++) {
        outage_t t = out[i];
        out[i] = out[n - 1 - i];
        out[n - 1 - i] = t;
    }
    return n;
}

/* ---- the yardsticks ---- */
/* Samples in [from, to): index range. */
static void sample_range(const drive_t *d, double from, double to, size_t *k0, size_t *k1)
{
    size_t k = 0;
    while (k < d->n_a && d->a_t[k] < from) {
        k++;
    }
    *k0 = k;
    while (k < d->n_a && d->a_t[k] < to) {
        k++;
    }
    *k1 = k;
}

/* The hindsight floor: v(t) = v_ref(t0) + sum (a - b) dt from the outage's first sample, with
 * the one constant b that minimises the maximum |v - v_ref| (a convex function of b: golden
 * section). What a perfect bias estimate with a constant-bias model could do. */
static double floor_err(const drive_t *d, const oa_fom_t *fom, size_t k0, size_t k1, double dt)
{
    if (k1 <= k0 + 1) {
        return NAN;
    }
    double v0 = oa_fom_ref_speed_at(fom, (uint64_t)llround(d->a_t[k0] * 1e6));
    size_t n = k1 - k0;
    double *c = malloc(n * sizeof *c), *tau = malloc(n * sizeof *tau), s = 0;
    if (c == NULL || tau == NULL || isnan(v0)) {
        free(c), free(tau);
        return NAN;
    }
    size_t m = 0;
    for (size_t k = k0; k < k1; k++) {
        if (k > k0) {
            s += d->a_mps2[k] * dt;
        }
        double r = oa_fom_ref_speed_at(fom, (uint64_t)llround(d->a_t[k] * 1e6));
        if (!isnan(r)) {
            c[m] = v0 + s - r;
            tau[m++] = (double)(k - k0) * dt;
        }
    }
    double lo = -20.0, hi = 20.0, best = NAN;
    const double g = 0.6180339887498949;
    for (int it = 0; it < 120; it++) {
        double b1 = hi - g * (hi - lo), b2 = lo + g * (hi - lo), e1 = 0, e2 = 0;
        for (size_t i = 0; i < m; i++) {
            e1 = fmax(e1, fabs(c[i] - b1 * tau[i]));
            e2 = fmax(e2, fabs(c[i] - b2 * tau[i]));
        }
        if (e1 < e2) {
            hi = b2;
        } else {
            lo = b1;
        }
        best = fmin(e1, e2);
    }
    free(c), free(tau);
    return m > 0 ? best : NAN;
}

/* The plain-LS baseline: speed = V0 + integral(a - b) over the 30 s before the outage (or from
 * the log's start), [V0, b] fitted to the GPS speeds valid in it (received before the
 * outage), then held through it.
 * Its maximum error against the reference in the outage. */
static double baseline_err(const drive_t *d, const oa_fom_t *fom, double from, size_t k1, double dt)
{
    const double ts = from - BASELINE_S;
    size_t kb, ke;
    sample_range(d, ts, from, &kb, &ke);
    /* integral of a from the window's first sample to sample k, as a running sum */
    double s11 = 0, s12 = 0, s22 = 0, r1 = 0, r2 = 0;
    size_t k = kb, used = 0;
    double integ = 0;
    for (size_t i = 0; i < d->n_gps; i++) {
        const tv_t *g = &d->gps[i];
        if (g->t_s < ts || g->t_s + d->latency_s >= from) {
            continue;
        }
        while (k < d->n_a && d->a_t[k] <= g->t_s) {
            integ += k > kb ? d->a_mps2[k] * dt : 0.0;
            k++;
        }
        double x = -(g->t_s - ts), y = g->v - integ; /* y = V0 + x b */
        s11 += 1, s12 += x, s22 += x * x, r1 += y, r2 += x * y;
        used++;
    }
    double det = s11 * s22 - s12 * s12;
    if (used < 3 || fabs(det) < 1e-9) {
        return NAN;
    }
    double v0 = (s22 * r1 - s12 * r2) / det, b = (s11 * r2 - s12 * r1) / det;
    double worst = 0;
    integ = 0;
    for (k = kb; k < k1; k++) {
        integ += k > kb ? d->a_mps2[k] * dt : 0.0;
        if (d->a_t[k] < from) {
            continue;
        }
        double r = oa_fom_ref_speed_at(fom, (uint64_t)llround(d->a_t[k] * 1e6));
        if (!isnan(r)) {
            worst = fmax(worst, fabs(v0 + integ - b * (d->a_t[k] - ts) - r));
        }
    }
    return worst;
}

/* ---- one scored outage ---- */
typedef struct {
    outage_t o;
    double v_err_max_mps, pos_err_max_m, floor_mps, baseline_mps, min_speed_mps;
    double err_over_sigma_max; /* max |error| / the core's sigma in the outage */
    size_t n, in1, in2;        /* compared samples, within 1 and 2 sigma */
} scored_t;

typedef struct {
    const char *name;
    int gyro;
    double log_s;
    scored_t s[MAX_OUTAGES];
    size_t n;
    oa_fom_t full;            /* the replay without an outage (for the plot) */
    int have_full;
    oa_fom_t natural[MAX_OUTAGES]; /* the natural stretches' replays (for the plot) */
    size_t n_natural;
} entry_t;

static int score_outage(const drive_t *d, const oa_run_opts_t *base, int gyro, const outage_t *o, scored_t *sc,
                        oa_fom_t *keep)
{
    oa_run_opts_t opt = *base;
    opt.gyro = gyro;
    opt.n_outages = 1;
    opt.outages[0].from_us = (uint64_t)llround(o->from_s * 1e6);
    opt.outages[0].to_us = (uint64_t)llround(o->to_s * 1e6);
    oa_run_result_t res;
    oa_fom_t fom;
    char err[400];
    static unsigned replays_done;
    oa_progress("score", "%s, outage at %.0f s, %u replays done", d->name, o->from_s, replays_done++);
    int rc = oa_run_replay_mem(d->name, d->data, d->len, &opt, &res, &fom, err, sizeof err);
    if (rc != OA_RUN_OK) {
        oa_progress_done();
        fprintf(stderr, "oneaxis score: %s\n", err);
        oa_fom_free(&fom);
        return rc;
    }
    memset(sc, 0, sizeof *sc);
    sc->o = *o;
    sc->v_err_max_mps = res.fom.have_outage ? res.fom.outage_v_err_max_mps : NAN;
    sc->pos_err_max_m = res.fom.have_outage ? res.fom.outage_pos_err_max_m : NAN;
    sc->min_speed_mps = INFINITY;
    for (size_t i = 0; i < fom.n_samples; i++) {
        const oa_fom_sample_t *s = &fom.samples[i];
        double t = (double)s->t_us / 1e6, r;
        if (t < o->from_s || t >= o->to_s || isnan(r = oa_fom_ref_speed_at(&fom, s->t_us))) {
            continue;
        }
        double e = fabs(s->speed_mps - r);
        sc->n++;
        sc->in1 += e <= s->speed_sigma_mps;
        sc->in2 += e <= 2.0 * s->speed_sigma_mps;
        sc->err_over_sigma_max = fmax(sc->err_over_sigma_max, s->speed_sigma_mps > 0 ? e / s->speed_sigma_mps : INFINITY);
        sc->min_speed_mps = fmin(sc->min_speed_mps, s->speed_mps);
    }
    size_t k0, k1;
    sample_range(d, o->from_s, o->to_s, &k0, &k1);
    const double dt = 1.0 / fom.sample_rate_hz;
    sc->floor_mps = floor_err(d, &fom, k0, k1, dt);
    sc->baseline_mps = baseline_err(d, &fom, o->from_s, k1, dt);
    if (keep != NULL) {
        *keep = fom;
    } else {
        oa_fom_free(&fom);
    }
    return OA_RUN_OK;
}

/* ---- summaries ---- */
static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The q-quantile (0..1) of the finite values, linear between order statistics; NAN if none. */
static double quantile(const double *v, size_t n, double q)
{
    double *s = malloc((n ? n : 1) * sizeof *s);
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (isfinite(v[i])) {
            s[m++] = v[i];
        }
    }
    double r = NAN;
    if (m > 0) {
        qsort(s, m, sizeof *s, cmp_double);
        double x = q * (double)(m - 1);
        size_t i = (size_t)x;
        r = i + 1 < m ? s[i] + (x - (double)i) * (s[i + 1] - s[i]) : s[i];
    }
    free(s);
    return r;
}

typedef struct {
    size_t n;
    double worst, median, p90, pos_worst, pos_median, pos_p90;
    double floor_median, floor_worst, baseline_median, baseline_worst, min_speed, in1, in2, err_sigma_max;
} summary_t;

static void summarise(const entry_t *e, int set, summary_t *m)
{
    double v[MAX_OUTAGES], p[MAX_OUTAGES], fl[MAX_OUTAGES], bl[MAX_OUTAGES];
    size_t n = 0, cmp = 0, in1 = 0, in2 = 0;
    memset(m, 0, sizeof *m);
    m->min_speed = INFINITY;
    for (size_t i = 0; i < e->n; i++) {
        const scored_t *s = &e->s[i];
        if (s->o.set != set) {
            continue;
        }
        v[n] = s->v_err_max_mps, p[n] = s->pos_err_max_m, fl[n] = s->floor_mps, bl[n] = s->baseline_mps;
        n++;
        cmp += s->n, in1 += s->in1, in2 += s->in2;
        m->min_speed = fmin(m->min_speed, s->min_speed_mps);
        m->err_sigma_max = fmax(m->err_sigma_max, s->err_over_sigma_max);
    }
    m->n = n;
    m->worst = quantile(v, n, 1.0), m->median = quantile(v, n, 0.5), m->p90 = quantile(v, n, 0.9);
    m->pos_worst = quantile(p, n, 1.0), m->pos_median = quantile(p, n, 0.5), m->pos_p90 = quantile(p, n, 0.9);
    m->floor_median = quantile(fl, n, 0.5), m->floor_worst = quantile(fl, n, 1.0);
    m->baseline_median = quantile(bl, n, 0.5), m->baseline_worst = quantile(bl, n, 1.0);
    m->in1 = cmp ? (double)in1 / (double)cmp : NAN;
    m->in2 = cmp ? (double)in2 / (double)cmp : NAN;
}

/* A JSON number, or null for what is not finite (no outage in the set, a zero sigma). */
static void jnum(const char *key, double v, int decimals, int comma)
{
    if (isfinite(v)) {
        printf("\"%s\": %.*f%s", key, decimals, v, comma ? ", " : "");
    } else {
        printf("\"%s\": null%s", key, comma ? ", " : "");
    }
}

static void print_json(entry_t *const *es, size_t ne, double wall_s)
{
    printf("{\"drives\": [");
    for (size_t i = 0; i < ne; i++) {
        const entry_t *e = es[i];
        printf("%s{\"name\": \"%s\", \"gyro\": %s, ", i ? ", " : "", e->name, e->gyro ? "true" : "false");
        jnum("log_s", e->log_s, 1, 1);
        printf("\"outages\": [");
        for (size_t k = 0; k < e->n; k++) {
            const scored_t *s = &e->s[k];
            printf("%s{\"set\": \"%s\", ", k ? ", " : "", set_names[s->o.set]);
            jnum("from_s", s->o.from_s, 1, 1), jnum("to_s", s->o.to_s, 1, 1);
            jnum("v_err_max_mps", s->v_err_max_mps, 3, 1), jnum("pos_err_max_m", s->pos_err_max_m, 2, 1);
            jnum("floor_v_err_max_mps", s->floor_mps, 3, 1), jnum("baseline_v_err_max_mps", s->baseline_mps, 3, 1);
            jnum("min_speed_mps", s->min_speed_mps, 3, 1);
            jnum("within_1sigma", s->n ? (double)s->in1 / (double)s->n : NAN, 3, 1);
            jnum("within_2sigma", s->n ? (double)s->in2 / (double)s->n : NAN, 3, 1);
            jnum("err_over_sigma_max", s->err_over_sigma_max, 2, 1);
            printf("\"samples\": %zu}", s->n);
        }
        printf("], \"summary\": {");
        for (int set = 0; set < N_SETS; set++) {
            summary_t m;
            summarise(e, set, &m);
            printf("%s\"%s\": {\"outages\": %zu, ", set ? ", " : "", set_names[set], m.n);
            jnum("worst_mps", m.worst, 3, 1), jnum("median_mps", m.median, 3, 1), jnum("p90_mps", m.p90, 3, 1);
            jnum("pos_worst_m", m.pos_worst, 2, 1), jnum("pos_median_m", m.pos_median, 2, 1);
            jnum("pos_p90_m", m.pos_p90, 2, 1);
            jnum("floor_median_mps", m.floor_median, 3, 1), jnum("floor_worst_mps", m.floor_worst, 3, 1);
            jnum("baseline_median_mps", m.baseline_median, 3, 1), jnum("baseline_worst_mps", m.baseline_worst, 3, 1);
            jnum("min_speed_mps", m.min_speed, 3, 1), jnum("within_1sigma", m.in1, 3, 1);
            jnum("within_2sigma", m.in2, 3, 1), jnum("err_over_sigma_max", m.err_sigma_max, 2, 0);
            printf("}");
        }
        printf("}}");
    }
    printf("], \"wall_s\": %.3f}\n", wall_s);
}

static void print_tables(entry_t *const *es, size_t ne, int md, const char *options)
{
    for (size_t i = 0; i < ne; i++) {
        const entry_t *e = es[i];
        printf(md ? "\n### %s, %s (%.0f s; replay options: %s)\n\n" : "\nscore %s, %s (%.0f s of log; replay options: %s)\n",
               e->name, e->gyro ? "with its gyro (--gyro)" : "without the gyro", e->log_s, options);
        const char *hdr[] = {"set", "n", "speed err worst", "median", "p90", "dist err worst", "median", "p90",
                             "floor median", "LS median", "min speed", "in 1σ", "in 2σ"};
        const int w[] = {8, 3, 15, 7, 7, 14, 7, 7, 12, 9, 9, 6, 6};
        for (int k = 0; k < 13; k++) {
            if (md) {
                printf("| %s ", hdr[k]);
            } else {
                printf("%*s ", w[k], hdr[k]);
            }
        }
        printf(md ? "|\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n" : "\n");
        for (int set = 0; set < N_SETS; set++) {
            summary_t m;
            summarise(e, set, &m);
            const double v[] = {m.worst, m.median, m.p90, m.pos_worst, m.pos_median, m.pos_p90, m.floor_median,
                                m.baseline_median, m.min_speed, m.in1, m.in2};
            const int dec[] = {2, 2, 2, 1, 1, 1, 2, 2, 2, 2, 2};
            printf(md ? "| %s | %zu " : "%8s %3zu ", set_names[set], m.n);
            for (int k = 0; k < 11; k++) {
                /* a set without outages (a short drive) has no figures: "-" */
                if (md) {
                    printf(isfinite(v[k]) ? "| %.*f " : "| - ", dec[k], v[k]);
                } else if (isfinite(v[k])) {
                    printf("%*.*f ", w[k + 2], dec[k], v[k]);
                } else {
                    printf("%*s ", w[k + 2], "-");
                }
            }
            printf(md ? "|\n" : "\n");
        }
        /* the natural stretches one by one: where each is and what it cost */
        printf(md ? "\nnatural stretches (log time, s): " : "  natural stretches: ");
        int any = 0;
        for (size_t k = 0; k < e->n; k++) {
            const scored_t *s = &e->s[k];
            if (s->o.set == 0) {
                printf("%s%.0f-%.0f %.2f (floor %.2f, LS %.2f)", any++ ? ", " : "", s->o.from_s, s->o.to_s,
                       s->v_err_max_mps, s->floor_mps, s->baseline_mps);
            }
        }
        printf("%s\n", any ? "" : "none");
    }
}

/* ---- targets (issue 13 item 4): printed benchmarks, not asserts ---- */
static const entry_t *find_entry(entry_t *const *es, size_t ne, const char *prefix, int gyro)
{
    for (size_t i = 0; i < ne; i++) {
        if (strncmp(es[i]->name, prefix, strlen(prefix)) == 0 && es[i]->gyro == gyro) {
            return es[i];
        }
    }
    return NULL;
}

/* One target line; a missed one also says by how much (miss = how far value is on the wrong
 * side of the goal) and why (what stops it, as measured: docs/real-drives.md). */
static void target(const char *name, double value, const char *goal, int met, const char *detail, double miss,
                   const char *why)
{
    printf("target name=%s value=%.3f goal=%s met=%s", name, value, goal, met ? "yes" : "no");
    if (!met) {
        printf(" by=%.3f why=\"%s\"", miss, why);
    }
    printf("%s%s\n", detail[0] ? " " : "", detail);
}

/* Why the gyro targets on the real drives are missed (measured, docs/real-drives.md). */
static const char why_rtklib_gyro[] =
    "this gyro's bias wanders 0.2 deg/s within minutes and its pitch axis sees 2.5 % of the yaw rate "
    "(no yaw gyro to remove it): with the true grade before each stretch a causal bias still misses by "
    "2.5-8 m/s, only a bias chosen in hindsight reaches 0.5-2.8";
static const char why_comma_gyro[] =
    "this receiver gives no vertical velocity, so the grade is the GGA altitude rate (1 m/s noise): "
    "bias and pitch separate only through the minute's speed";
static const char why_generic[] = "see docs/real-drives.md";

static void print_targets(entry_t *const *es, size_t ne)
{
    summary_t m;
    char goal[64], detail[160];
    const entry_t *e;
    if ((e = find_entry(es, ne, "rtklib-car", 1)) != NULL) {
        summarise(e, 0, &m);
        snprintf(detail, sizeof detail, "outages=%zu floor_median=%.3f", m.n, m.floor_median);
        target("rtklib_car_natural_gyro_worst", m.worst, "<=3.0", m.worst <= 3.0, detail, m.worst - 3.0, why_rtklib_gyro);
        target("rtklib_car_natural_gyro_median", m.median, "<=2.0", m.median <= 2.0, detail, m.median - 2.0,
               why_rtklib_gyro);
    }
    if ((e = find_entry(es, ne, "rtklib-car", 0)) != NULL) {
        summarise(e, 0, &m);
        snprintf(detail, sizeof detail, "outages=%zu floor_median=%.3f", m.n, m.floor_median);
        target("rtklib_car_natural_nogyro_median", m.median, "<=6.0", m.median <= 6.0, detail, m.median - 6.0,
               why_generic);
        snprintf(goal, sizeof goal, "<%.3f(plain-LS_baseline_median)", m.baseline_median);
        target("rtklib_car_natural_nogyro_median_vs_baseline", m.median, goal, m.median < m.baseline_median, detail,
               m.median - m.baseline_median, why_generic);
    }
    if ((e = find_entry(es, ne, "comma2k19", 1)) != NULL) {
        const scored_t *last = NULL;
        for (size_t k = 0; k < e->n; k++) {
            last = e->s[k].o.set == 2 ? &e->s[k] : last; /* the 20 s set ends with the log */
        }
        if (last != NULL) {
            snprintf(detail, sizeof detail, "outage=%.1f-%.1f floor=%.3f", last->o.from_s, last->o.to_s, last->floor_mps);
            target("comma2k19_last20_gyro", last->v_err_max_mps, "<=1.0", last->v_err_max_mps <= 1.0, detail,
                   last->v_err_max_mps - 1.0, why_comma_gyro);
        }
    }
    for (size_t i = 0; i < ne; i++) {
        size_t n = 0, in2 = 0;
        for (size_t k = 0; k < es[i]->n; k++) {
            n += es[i]->s[k].n, in2 += es[i]->s[k].in2;
        }
        char name[96];
        snprintf(name, sizeof name, "%s_%s_within_2sigma", es[i]->name, es[i]->gyro ? "gyro" : "nogyro");
        for (char *p = name; *p; p++) {
            *p = *p == '-' ? '_' : *p;
        }
        double f = n ? (double)in2 / (double)n : NAN;
        snprintf(detail, sizeof detail, "samples=%zu (all outage sets)", n);
        target(name, f, ">=0.90", f >= 0.90, detail, 0.90 - f, why_generic);
    }
}

/* ---- plots ---- */
static int write_plot_csv(const entry_t *e, const char *dir, char *path, size_t cap)
{
    snprintf(path, cap, "%s/%s%s.csv", dir, e->name, e->gyro ? "-gyro" : "");
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "oneaxis score: cannot write '%s': %s\n", path, strerror(errno));
        return -1;
    }
    /* every sample of the replay with GPS throughout; the natural stretches' replays beside it */
    fprintf(f, "t_s,ref_speed_mps,gps_speed_mps,speed_mps,outage_speed_mps,outage_sigma_mps\n");
    const oa_fom_t *full = &e->full;
    for (size_t i = 0; i < full->n_samples; i++) {
        const oa_fom_sample_t *s = &full->samples[i];
        double t = (double)s->t_us / 1e6, ov = NAN, os = NAN;
        for (size_t k = 0, j = 0; k < e->n; k++) {
            if (e->s[k].o.set != 0) {
                continue;
            }
            if (t >= e->s[k].o.from_s && t < e->s[k].o.to_s && i < e->natural[j].n_samples) {
                ov = e->natural[j].samples[i].speed_mps;
                os = e->natural[j].samples[i].speed_sigma_mps;
            }
            j++;
        }
        fprintf(f, "%.2f,%.4f,", t, oa_fom_ref_speed_at(full, s->t_us));
        fprintf(f, isnan(s->gps_speed_mps) ? "," : "%.4f,", s->gps_speed_mps);
        fprintf(f, "%.4f,", s->speed_mps);
        fprintf(f, isnan(ov) ? "," : "%.4f,", ov);
        fprintf(f, isnan(os) ? "\n" : "%.4f\n", os);
    }
    snprintf(path + strlen(path) - 4, cap - strlen(path) + 4, "-outages.csv");
    FILE *g = fopen(path, "w");
    if (g == NULL) {
        fclose(f);
        fprintf(stderr, "oneaxis score: cannot write '%s': %s\n", path, strerror(errno));
        return -1;
    }
    fprintf(g, "set,from_s,to_s,v_err_max_mps\n");
    for (size_t k = 0; k < e->n; k++) {
        fprintf(g, "%s,%.2f,%.2f,%.4f\n", set_names[e->s[k].o.set], e->s[k].o.from_s, e->s[k].o.to_s,
                e->s[k].v_err_max_mps);
    }
    int bad = fclose(f) != 0;
    bad |= fclose(g) != 0;
    snprintf(path, cap, "%s/%s%s.csv", dir, e->name, e->gyro ? "-gyro" : "");
    return bad ? -1 : 0;
}

static int plot(entry_t *const *es, size_t ne, const char *dir)
{
    char src[2048], script[2100], csvs[16][1200];
    if (oa_source_dir(src, sizeof src) != 0) {
        fprintf(stderr, "oneaxis score: cannot tell the source tree for tools/plot_score.py; set ONEAXIS_SOURCE_DIR\n");
        return -1;
    }
    snprintf(script, sizeof script, "%s/tools/plot_score.py", src);
    char *args[24];
    int k = 0;
    args[k++] = (char *)oa_python;
    args[k++] = script;
    args[k++] = "-o";
    args[k++] = (char *)dir;
    for (size_t i = 0; i < ne && i < 16; i++) {
        if (write_plot_csv(es[i], dir, csvs[i], sizeof csvs[i]) != 0) {
            return -1;
        }
        args[k++] = csvs[i];
    }
    args[k] = NULL;
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        dup2(STDERR_FILENO, STDOUT_FILENO); /* the scorecard owns stdout (--json) */
        execv(args[0], args);
        fprintf(stderr, "oneaxis score: cannot run %s: %s\n", args[0], strerror(errno));
        _exit(127);
    }
    int st;
    if (pid < 0 || waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        fprintf(stderr, "oneaxis score: %s %s failed\n", oa_python, script);
        return -1;
    }
    return 0;
}

/* ---- the shared data's real drives, imported into temporary logs ---- */
static int temp_log(char *path, size_t cap)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(path, cap, "%s/oneaxis-score-XXXXXX", tmp != NULL ? tmp : "/tmp");
    int fd = mkstemp(path);
    if (fd < 0) {
        fprintf(stderr, "oneaxis score: cannot make a temporary file in %s: %s\n", tmp ? tmp : "/tmp", strerror(errno));
        return -1;
    }
    close(fd);
    return 0;
}

/* rtklib-car with the command docs/log-format.md documents (and replay.import_rtklib_car tests) */
static int import_rtklib(const char *data, const char *out)
{
    char gnss[1024], imu[1024];
    snprintf(gnss, sizeof gnss, "%s/rtklib-car/gnss.csv", data);
    snprintf(imu, sizeof imu, "%s/rtklib-car/imu.csv", data);
    char *args[] = {"import", "nmea-csv", "--gnss-csv", gnss, "--gps-latency-ms", "400", "--date", "080725",
                    "--accel", imu, "--accel-col", "ax_g", "--accel-sign", "-1", "--units", "g",
                    "--gyro", imu, "--gyro-col", "gy_dps", "--gyro-units", "dps",
                    "--ref", gnss, "--ref-col", "vn_mps,ve_mps,vu_mps", "--time-offset", "-18", "-o", (char *)out, NULL};
    return oa_cmd_import((int)(sizeof args / sizeof args[0]) - 1, args);
}

static int import_comma(const char *data, const char *out)
{
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/comma2k19-rav4", data);
    char *args[] = {"import", "comma2k19", dir, "-o", (char *)out, NULL};
    return oa_cmd_import(5, args);
}

static int score_drive(const char *path, const char *name, const oa_run_opts_t *o, entry_t **es, size_t *ne,
                       int want_plot)
{
    drive_t d;
    if (load_drive(&d, path, name, o->have_asf ? o->asf : 3.92) != 0) {
        free_drive(&d);
        return 1;
    }
    outage_t outs[MAX_OUTAGES];
    size_t n = natural_stretches(&d, outs, MAX_OUTAGES);
    for (int set = 1; set < N_SETS; set++) {
        n += periodic(&d, set, 10.0 * set, outs + n, MAX_OUTAGES - n);
    }
    for (int gyro = 0; gyro <= (d.n_gyro > 0); gyro++) {
        entry_t *e = calloc(1, sizeof *e);
        if (e == NULL) {
            fprintf(stderr, "oneaxis score: out of memory\n");
            exit(1);
        }
        e->name = name;
        e->gyro = gyro;
        e->log_s = d.a_t[d.n_a - 1];
        for (size_t k = 0; k < n; k++) {
            int keep = want_plot && outs[k].set == 0;
            if (score_outage(&d, o, gyro, &outs[k], &e->s[e->n], keep ? &e->natural[e->n_natural] : NULL) != OA_RUN_OK) {
                free_drive(&d);
                free(e);
                return 1;
            }
            e->n_natural += keep;
            e->n++;
        }
        if (want_plot) {
            oa_run_opts_t full = *o;
            full.gyro = gyro;
            oa_run_result_t res;
            char err[400];
            if (oa_run_replay_mem(name, d.data, d.len, &full, &res, &e->full, err, sizeof err) != OA_RUN_OK) {
                fprintf(stderr, "oneaxis score: %s\n", err);
                free_drive(&d);
                return 1;
            }
            e->have_full = 1;
        }
        es[(*ne)++] = e;
    }
    free_drive(&d);
    return 0;
}

int oa_cmd_score(int argc, char **argv)
{
    oa_run_opts_t o;
    oa_run_default_opts(&o);
    const char *out_dir = NULL, *data = oa_shared_data(), *logs[16];
    size_t n_logs = 0;
    int json = 0, md = 0, used;
    char options[512] = "";
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int from = i;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            oa_opts_help(stdout, usage, oa_opts_score, OA_IN_SCORE);
            return 0;
        } else if (strcmp(a, "--json") == 0) {
            json = 1;
        } else if (strcmp(a, "--markdown") == 0) {
            md = 1;
        } else if (strcmp(a, "--out") == 0 || strcmp(a, "--data") == 0) {
            const char *v = oa_arg_value(argc, argv, &i, "score", usage);
            if (v == NULL) {
                return 2;
            }
            *(strcmp(a, "--out") == 0 ? &out_dir : &data) = v;
        } else if (strcmp(a, "--outage") == 0 || strcmp(a, "--gyro") == 0) {
            return oa_arg_fail("score", usage, "%s: score sets the outages itself and scores a drive with G records "
                               "both with and without --gyro", a);
        } else if ((used = oa_run_parse_option(argc, argv, &i, &o, "score", usage)) != 0) {
            if (used < 0) {
                return 2;
            }
            for (int k = from; k <= i; k++) {
                snprintf(options + strlen(options), sizeof options - strlen(options), "%s%s", options[0] ? " " : "",
                         argv[k]);
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            return oa_arg_fail("score", usage, "unknown option '%s'", a);
        } else if (n_logs < sizeof logs / sizeof logs[0]) {
            logs[n_logs++] = a;
        } else {
            return oa_arg_fail("score", usage, "at most %zu LOGs", sizeof logs / sizeof logs[0]);
        }
    }
    if (json && md) {
        return oa_arg_fail("score", usage, "--json or --markdown, not both");
    }
    for (size_t k = 0, n_std = 0; k < n_logs; k++) {
        if ((n_std += oa_is_std(logs[k])) > 1) {
            return oa_arg_fail("score", usage, "only one LOG can be '-' (standard input)");
        }
    }
    if (oa_is_std(out_dir)) {
        return oa_arg_fail("score", usage, "--out wants a folder for the plots and CSVs, not '-'");
    }
    if (out_dir != NULL && mkdir(out_dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "oneaxis score: cannot make --out '%s': %s\n", out_dir, strerror(errno));
        return 1;
    }
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    entry_t *es[40];
    size_t ne = 0;
    int rc = 0;
    o.progress = 0;
    oa_progress("score", "starting");
    if (n_logs == 0) {
        /* every real drive of the shared data with a reference speed */
        static const struct {
            const char *name;
            int (*import)(const char *data, const char *out);
        } drives[] = {{"comma2k19-rav4", import_comma}, {"rtklib-car", import_rtklib}};
        for (size_t k = 0; k < sizeof drives / sizeof drives[0] && rc == 0; k++) {
            char tmp[1024];
            if (temp_log(tmp, sizeof tmp) != 0) {
                return 1;
            }
            if (drives[k].import(data, tmp) != 0) {
                fprintf(stderr, "oneaxis score: cannot import %s/%s (--data DIR or ONEAXIS_SHARED_DATA)\n", data,
                        drives[k].name);
                rc = 1;
            } else {
                rc = score_drive(tmp, drives[k].name, &o, es, &ne, out_dir != NULL);
            }
            remove(tmp);
        }
    }
    for (size_t k = 0; k < n_logs && rc == 0; k++) {
        /* the drive's name: the file name without folder and .log */
        const char *base = strrchr(logs[k], '/') ? strrchr(logs[k], '/') + 1 : logs[k];
        char *name = strdup(base);
        char *dot = strrchr(name, '.');
        if (dot != NULL && strcmp(dot, ".log") == 0) {
            *dot = '\0';
        }
        rc = score_drive(logs[k], name, &o, es, &ne, out_dir != NULL);
    }
    oa_progress_done();
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double wall_s = (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) / 1e9;
    if (rc == 0) {
        if (json) {
            print_json(es, ne, wall_s);
        } else {
            print_tables(es, ne, md, options[0] ? options : "none, the core's defaults");
            printf(md ? "\n```\n" : "\n");
            print_targets(es, ne);
            printf(md ? "```\n\n" : "");
            size_t replays = 0;
            for (size_t i = 0; i < ne; i++) {
                replays += es[i]->n;
            }
            printf("%s%zu replays of %zu drive entries in %.1f s wall\n", md ? "" : "score: ", replays, ne, wall_s);
        }
        if (out_dir != NULL && plot(es, ne, out_dir) != 0) {
            rc = 1;
        }
    }
    for (size_t i = 0; i < ne; i++) {
        for (size_t k = 0; k < es[i]->n_natural; k++) {
            oa_fom_free(&es[i]->natural[k]);
        }
        if (es[i]->have_full) {
            oa_fom_free(&es[i]->full);
        }
        free(es[i]);
    }
    return rc;
}
