/*
 * cmd_import.c - `oneaxis import`: logger output into the replay log format
 * (docs/log-format.md, "Importers").
 *
 *   oneaxis import comma2k19 DIR -o OUT        the comma2k19 segment folder (numpy arrays)
 *   oneaxis import nmea-csv --nmea FILE --accel CSV -o OUT   raw NMEA + accelerometer CSV
 *
 * Both turn the acceleration into 12-bit ADC codes through the board's accelerometer model
 * (the oa_accel defaults: 5 V full scale, 2.5 V at 0 g, 3.92 m/s^2 per volt), so the replay
 * sees exactly what the board's ADC would have delivered.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "lib_args.h"
#include "lib_log.h"
#include "lib_npy.h"
#include "lib_sim.h"
#include "oa_checksum.h"
#include "oa_line.h"
#include "oa_input.h"
#include "oa_replay_log.h"

int oa_cmd_import(int argc, char **argv);

static const char usage[] =
    "oneaxis import comma2k19 DIR [--gps-latency-ms N] -o OUT\n"
    "       oneaxis import nmea-csv (--nmea FILE | --gnss-csv CSV) --accel CSV [OPTIONS] -o OUT\n"
    "       (oneaxis import --help: one line per option)";

#define RATE_HZ 10
/* An NMEA time more than this from the last one taken waits for the next to confirm it (the
 * core's rule, oa_align): a receiver steps 1 s, and may skip one. */
#define IMPORT_UTC_STEP_S 2.5

/* The longest log one import writes: 2 days (a day of driving fits; 1.7 M samples: 245 MB
 * peak with a gyro while the lines are sorted). A longer recording is split and imported in
 * parts. */
#define IMPORT_MAX_SPAN_S 172800.0
/* nmea-csv: accelerometer (and gyro) rows at most this far apart are interpolated into the
 * samples between them (loggers down to 0.2 Hz); a longer gap is left out, as comma2k19's. */
#define IMPORT_MAX_GAP_S 5.0
/* nmea-csv: a CSV time (after --time-offset) beyond +-10^10 s (317 years: Unix seconds fit,
 * milliseconds do not) is an error; a double still resolves 2 us there. */
#define IMPORT_MAX_TIME_S 1e10
#define G_MPS2 9.80665
#define PI 3.14159265358979323846

/* The analog accelerometer behind the ADC: volts = a / asf + zero; code = volts / vref * 2^bits.
 * The board's part (the oa_accel defaults) unless the nmea-csv options say otherwise. */
typedef struct {
    double asf_mps2_per_v, zero_v, vref_v;
    int adc_bits;
} sensor_t;

static const sensor_t board_sensor = {3.92, 2.5, 5.0, 12};

/* The code of an output voltage, clamped to the ADC's range (*clamped counts the rails). */
static unsigned volts_code(const sensor_t *m, double v, unsigned *clamped)
{
    double full = (double)(1u << m->adc_bits);
    double code = floor(v / m->vref_v * full + 0.5);
    if (code < 0 || code > full - 1) {
        (*clamped)++;
        return code < 0 ? 0u : (unsigned)(full - 1);
    }
    return (unsigned)code;
}

static unsigned accel_code(const sensor_t *m, double mps2, unsigned *clamped)
{
    return volts_code(m, mps2 / m->asf_mps2_per_v + m->zero_v, clamped);
}

/* ---- a time-ordered list of output lines, merged at the end ---- */
typedef struct {
    uint64_t t_us;
    uint32_t seq; /* input order, to keep ties stable */
    char *text;   /* the whole record line, LF included: lib_log's */
} line_t;

typedef struct {
    line_t *v;
    size_t n, cap;
} lines_t;

/* One record line from the log writer (lib_log.h), len bytes, stamped t_us. A line the writer
 * refused (len 0: a field outside the format) is a bug here, and is said, not left out. */
static void add_rec(lines_t *l, uint64_t t_us, const char *line, size_t len)
{
    if (len == 0) {
        fprintf(stderr, "oneaxis import: internal error: a record outside the log format (docs/log-format.md) at "
                        "%llu us\n", (unsigned long long)t_us);
        exit(1);
    }
    if (l->n == l->cap) {
        l->cap = l->cap ? l->cap * 2 : 4096;
        l->v = realloc(l->v, l->cap * sizeof *l->v);
        if (l->v == NULL) {
            fprintf(stderr, "oneaxis import: out of memory\n");
            exit(1);
        }
    }
    l->v[l->n].t_us = t_us;
    l->v[l->n].seq = (uint32_t)l->n;
    l->v[l->n].text = strdup(line);
    if (l->v[l->n].text == NULL) {
        fprintf(stderr, "oneaxis import: out of memory\n");
        exit(1);
    }
    l->n++;
}

static int cmp_line(const void *a, const void *b)
{
    const line_t *x = a, *y = b;
    if (x->t_us != y->t_us) {
        return x->t_us < y->t_us ? -1 : 1;
    }
    return x->seq < y->seq ? -1 : x->seq > y->seq;
}

static int write_lines(lines_t *l, const char *header_comment, const char *outpath)
{
    qsort(l->v, l->n, sizeof *l->v, cmp_line);
    FILE *out = strcmp(outpath, "-") == 0 ? stdout : fopen(outpath, "w");
    if (out == NULL) {
        fprintf(stderr, "oneaxis import: cannot write '%s': %s\n", outpath, strerror(errno));
        for (size_t i = 0; i < l->n; i++) {
            free(l->v[i].text);
        }
        free(l->v);
        return 1;
    }
    char head[OA_LOG_LINE_MAX];
    int bad = oa_log_put(out, head, oa_log_header(head, header_comment), "oneaxis import") != 0;
    for (size_t i = 0; i < l->n; i++) {
        fputs(l->v[i].text, out);
        free(l->v[i].text);
    }
    free(l->v);
    bad |= ferror(out);
    if (out != stdout) {
        bad |= fclose(out) != 0;
    }
    if (bad) {
        fprintf(stderr, "oneaxis import: write error on '%s'\n", outpath);
        return 1;
    }
    return 0;
}

/* The gyro record of drivers/oa_gyro: int16 big-endian pitch rate in 0.01 deg/s, status 0
 * (ok), the XOR of the three bytes; a rate beyond +-327 deg/s is clamped (counted). */
static void add_gyro(lines_t *l, uint64_t t_us, uint32_t index, double rate_dps, unsigned *clamped)
{
    /* clamped before the rounding: lround of 1e300 is undefined (the same codes as
     * lround-then-clamp for every rate lround can take) */
    double x = rate_dps * 100.0;
    long raw;
    if (x >= 32767.5 || x <= -32768.5) {
        (*clamped)++;
        raw = x > 0 ? 32767 : -32768;
    } else {
        raw = lround(x);
    }
    unsigned u = (unsigned)(raw & 0xffff);
    const uint8_t rec[OA_RECORD_GYRO_BYTES] = {(uint8_t)(u >> 8), (uint8_t)(u & 0xffu), 0u,
                                               (uint8_t)((u >> 8) ^ (u & 0xffu))};
    char line[OA_LOG_LINE_MAX];
    add_rec(l, t_us, line, oa_log_gyro(line, t_us, index, rec, OA_RECORD_HEX_UPPER));
}

/* ---- comma2k19 ---- */
static int load_stream(const char *dir, const char *stream, oa_npy_t *t, oa_npy_t *v)
{
    char path[1024], err[1200];
    FILE *probe = fopen(dir, "r");
    if (probe == NULL) {
        fprintf(stderr, "oneaxis import: %s: %s (the comma2k19 segment folder has processed_log/)\nusage: %s\n", dir,
                strerror(errno), usage);
        return -1;
    }
    fclose(probe);
    snprintf(path, sizeof path, "%s/%s/t", dir, stream);
    if (oa_npy_load(path, t, err, sizeof err) != 0) {
        fprintf(stderr, "oneaxis import: %s\n", err);
        return -1;
    }
    snprintf(path, sizeof path, "%s/%s/value", dir, stream);
    if (oa_npy_load(path, v, err, sizeof err) != 0) {
        fprintf(stderr, "oneaxis import: %s\n", err);
        oa_npy_free(t);
        return -1;
    }
    if (v->rows != t->rows) {
        fprintf(stderr, "oneaxis import: %s/%s: %zu times but %zu values\n", dir, stream, t->rows, v->rows);
        oa_npy_free(t);
        oa_npy_free(v);
        return -1;
    }
    return 0;
}

static void fmt_latlon(char *buf, size_t cap, double deg, int lon)
{
    double a = fabs(deg);
    int d = (int)a;
    double m = (a - d) * 60.0;
    if (m >= 59.999995) {
        d++;
        m = 0.0;
    }
    snprintf(buf, cap, lon ? "%03d%08.5f,%c" : "%02d%08.5f,%c", d, m, lon ? (deg < 0 ? 'W' : 'E') : (deg < 0 ? 'S' : 'N'));
}

/* A comma2k19 time array: one column, every time finite and later than the one before (the
 * 0.1 s bins walk through it once). 0, or -1 after naming the file, the row and the reason. */
static int check_times(const char *pl, const char *stream, const oa_npy_t *t, int increasing)
{
    if (t->cols != 1) {
        fprintf(stderr, "oneaxis import: %s/%s/t: %zu columns: the times are one column\n", pl, stream, t->cols);
        return -1;
    }
    for (size_t i = 0; i < t->rows && increasing; i++) {
        if (!isfinite(t->data[i])) {
            fprintf(stderr, "oneaxis import: %s/%s/t: row %zu: time %f is not a number\n", pl, stream, i, t->data[i]);
            return -1;
        }
        if (i > 0 && t->data[i] <= t->data[i - 1]) {
            fprintf(stderr, "oneaxis import: %s/%s/t: row %zu: time %.6f does not increase (row %zu: %.6f)\n", pl,
                    stream, i, t->data[i], i - 1, t->data[i - 1]);
            return -1;
        }
    }
    return 0;
}

/* A GNSS row the sentences can carry: finite, on the globe, a ground speed and a height a
 * u-blox reports (its limits: 500 m/s, 50 km), a bearing in +-360 deg, a UTC from 1970 to 9999. */
static int gnss_row_ok(const double *g)
{
    for (int k = 0; k < 6; k++) {
        if (!isfinite(g[k])) {
            return 0;
        }
    }
    return fabs(g[0]) <= 90.0 && fabs(g[1]) <= 180.0 && g[2] >= 0.0 && g[2] <= 500.0 && g[4] >= -1000.0 &&
           g[4] <= 50000.0 && fabs(g[5]) <= 360.0 && g[3] >= 0.0 && g[3] < 253402300800000.0;
}

static int comma_body(const char *dir, const char *pl, double latency_ms, const char *outpath, oa_npy_t *pat,
                      oa_npy_t *pav, oa_npy_t *pgt, oa_npy_t *pgv, oa_npy_t *pct, oa_npy_t *pcv, oa_npy_t *pyt,
                      oa_npy_t *pyv);

static int import_comma(const char *dir, double latency_ms, const char *outpath)
{
    char pl[1024];
    snprintf(pl, sizeof pl, "%s/processed_log", dir);
    /* zeroed, so that every return frees all of them (oa_npy_free of an empty one is a no-op) */
    oa_npy_t at = {0}, av = {0}, gt = {0}, gv = {0}, ct = {0}, cv = {0}, yt = {0}, yv = {0};
    int rc = comma_body(dir, pl, latency_ms, outpath, &at, &av, &gt, &gv, &ct, &cv, &yt, &yv);
    oa_npy_free(&at), oa_npy_free(&av), oa_npy_free(&gt), oa_npy_free(&gv), oa_npy_free(&ct), oa_npy_free(&cv);
    oa_npy_free(&yt), oa_npy_free(&yv);
    return rc;
}

static int comma_body(const char *dir, const char *pl, double latency_ms, const char *outpath, oa_npy_t *pat,
                      oa_npy_t *pav, oa_npy_t *pgt, oa_npy_t *pgv, oa_npy_t *pct, oa_npy_t *pcv, oa_npy_t *pyt,
                      oa_npy_t *pyv)
{
    if (load_stream(pl, "IMU/accelerometer", pat, pav) != 0 || load_stream(pl, "GNSS/live_gnss_ublox", pgt, pgv) != 0 ||
        load_stream(pl, "CAN/speed", pct, pcv) != 0) {
        return 1;
    }
    const oa_npy_t at = *pat, av = *pav, gt = *pgt, gv = *pgv, ct = *pct, cv = *pcv;
    if (av.cols < 1 || gv.cols < 6 || at.rows < 20 || gt.rows < 20) {
        fprintf(stderr, "oneaxis import: %s: unexpected array shapes (accelerometer %zu x %zu, want 20+ rows; "
                "GNSS %zu x %zu, want 20+ rows of 6)\n", pl, at.rows, av.cols, gt.rows, gv.cols);
        return 1;
    }
    /* the IMU's gyro, sampled with the accelerometer: its pitch rate (about the device's
     * right axis, positive nose up) becomes the G record of each sample (docs/log-format.md).
     * A segment without IMU/gyro has no G records; one that has a bad gyro is an error */
    char gyro_t[1100];
    snprintf(gyro_t, sizeof gyro_t, "%s/IMU/gyro/t", pl);
    FILE *probe = fopen(gyro_t, "rb");
    int have_gyro = probe != NULL;
    if (probe != NULL) {
        fclose(probe);
        if (load_stream(pl, "IMU/gyro", pyt, pyv) != 0) {
            return 1;
        }
        if (pyt->rows != at.rows || pyv->cols < 2) {
            fprintf(stderr, "oneaxis import: %s/IMU/gyro: %zu rows of %zu, want the accelerometer's %zu rows of 3\n", pl,
                    pyt->rows, pyv->cols, at.rows);
            return 1;
        }
    }
    const oa_npy_t yv = *pyv;
    /* the IMU times are the samples' clock: bad ones are an error (a NaN or a step back would
     * put rows into the wrong bins); GNSS and CAN rows stand alone and are skipped, counted */
    if (check_times(pl, "IMU/accelerometer", &at, 1) != 0 || check_times(pl, "GNSS/live_gnss_ublox", &gt, 0) != 0 ||
        check_times(pl, "CAN/speed", &ct, 0) != 0) {
        return 1;
    }
    /* time zero: the first IMU or GNSS time (a GNSS start that is not a time, or days before
     * the IMU's, is not this drive's: its rows are skipped below) */
    double t0 = at.data[0];
    if (isfinite(gt.data[0]) && gt.data[0] < t0 && t0 - gt.data[0] <= IMPORT_MAX_SPAN_S) {
        t0 = gt.data[0];
    }
    for (size_t i = 0; i < at.rows; i++) {
        if (at.data[i] - t0 > IMPORT_MAX_SPAN_S) {
            fprintf(stderr, "oneaxis import: %s/IMU/accelerometer/t: row %zu: time %.6f is %.0f s after the log's "
                    "start: one import covers at most %.0f s (2 days); split the recording and import each part\n",
                    pl, i, at.data[i], at.data[i] - t0, IMPORT_MAX_SPAN_S);
            return 1;
        }
    }
    lines_t l = {0};
    char line[OA_LOG_LINE_MAX]; /* one record from the log writer, copied by add_rec */
    add_rec(&l, 0, line, oa_log_meta(line, 0, "source comma2k19 %s", dir));
    add_rec(&l, 0, line, oa_log_meta(line, 0, "sample_rate_hz %d", RATE_HZ));
    add_rec(&l, 0, line, oa_log_meta(line, 0, "gps_latency_ms %.0f", latency_ms));
    add_rec(&l, 0, line, oa_log_meta(line, 0, "accel adc_bits=12 vref_v=5 zero_g_v=2.5 asf=3.92 (forward axis, 104 Hz averaged to 10 Hz)"));
    add_rec(&l, 0, line, oa_log_meta(line, 0, "reference CAN speed (processed_log/CAN/speed)"));
    /* accelerometer: the mean of each 0.1 s bin, stamped at the bin's end (when the board's
     * averaging ADC would deliver it) */
    size_t j = 0;
    uint32_t index = 0;
    unsigned clamped = 0; /* codes at the ADC's rails, gyro rates beyond the record's range */
    unsigned imu_bad = 0, gyro_bad = 0, gnss_bad = 0, can_bad = 0; /* rows not finite or outside the log */
    double t_end = at.data[at.rows - 1] - t0;
    /* bin edges by multiplication, not by summing 0.1: no drift over a long log. The span
     * (at most IMPORT_MAX_SPAN_S) bounds k; an empty stretch is jumped over, so the work
     * follows the rows, not the seconds */
    for (uint64_t k = 0; (k + 1) * 0.1 <= t_end + 1e-9; k++) {
        double bin = k * 0.1;
        double sum = 0, sum_pitch = 0;
        int n = 0, n_pitch = 0;
        while (j < at.rows && at.data[j] - t0 < bin + 0.1 - 1e-9) {
            if (at.data[j] - t0 >= bin - 1e-9) {
                /* a NaN or inf would make the bin's code undefined: the row is left out */
                if (isfinite(av.data[j * av.cols + 0])) {
                    sum += av.data[j * av.cols + 0];
                    n++;
                } else {
                    imu_bad++;
                }
                if (have_gyro && isfinite(yv.data[j * yv.cols + 1])) {
                    sum_pitch += yv.data[j * yv.cols + 1];
                    n_pitch++;
                } else if (have_gyro) {
                    gyro_bad++;
                }
            }
            j++;
        }
        if (n == 0) {
            /* a gap in the IMU stream stays a gap: the core sees a missing index. Go on two
             * bins before the next row's (never past it, whatever the rounding) */
            if (j < at.rows) {
                uint64_t next = (uint64_t)floor((at.data[j] - t0 + 1e-9) / 0.1);
                if (next > k + 2) {
                    k = next - 2;
                }
            }
            continue;
        }
        if (have_gyro && n_pitch > 0) {
            add_gyro(&l, (uint64_t)llround((bin + 0.1) * 1e6), index, sum_pitch / n_pitch * 180.0 / PI, &clamped);
        }
        const uint64_t t_bin_us = (uint64_t)llround((bin + 0.1) * 1e6);
        add_rec(&l, t_bin_us, line, oa_log_adc(line, t_bin_us, index, accel_code(&board_sensor, sum / n, &clamped)));
        index = (uint32_t)llround((bin + 0.1) * RATE_HZ);
    }
    /* GNSS: one fix per UTC second (u-blox at 10 Hz; keep the one on the second). A row the
     * sentences cannot carry (a NaN, inf, a speed or UTC out of range) or a time outside the
     * log is skipped and counted: it would be "nan" in a sentence or a stamp of 2^64 us */
    long long last_sec = -1;
    unsigned epochs = 0;
    for (size_t i = 0; i < gt.rows; i++) {
        const double *g = &gv.data[i * gv.cols];
        double dt = gt.data[i] - t0;
        struct tm tm;
        if (!(dt >= 0.0 && dt <= IMPORT_MAX_SPAN_S) || !gnss_row_ok(g)) {
            gnss_bad++;
            continue;
        }
        double utc_ms = g[3];
        long long sec = (long long)llround(utc_ms / 1000.0);
        if (fabs(utc_ms - (double)sec * 1000.0) > 50.0 || sec == last_sec) {
            continue;
        }
        time_t tt = (time_t)sec;
        if (gmtime_r(&tt, &tm) == NULL) {
            gnss_bad++;
            continue;
        }
        last_sec = sec;
        char lat[24], lon[24], s[160];
        fmt_latlon(lat, sizeof lat, g[0], 0);
        fmt_latlon(lon, sizeof lon, g[1], 1);
        double speed = g[2], bearing = g[5] * PI / 180.0;
        uint64_t t_us = (uint64_t)llround(dt * 1e6);
        snprintf(s, sizeof s, "$GPGGA,%02d%02d%02d.00,%s,%s,1,10,0.9,%.1f,M,-32.0,M,,", tm.tm_hour, tm.tm_min,
                 tm.tm_sec, lat, lon, g[4]);
        (void)oa_checksum_finish(s, strlen(s), sizeof s, false);
        add_rec(&l, t_us, line, oa_log_nmea(line, t_us, s));
        snprintf(s, sizeof s, "$GPRMC,%02d%02d%02d.00,A,%s,%s,%.2f,%.1f,%02d%02d%02d,,,A", tm.tm_hour, tm.tm_min,
                 tm.tm_sec, lat, lon, speed / 0.514444, fmod(g[5] + 360.0, 360.0), tm.tm_mday, tm.tm_mon + 1,
                 tm.tm_year % 100);
        (void)oa_checksum_finish(s, strlen(s), sizeof s, false);
        add_rec(&l, t_us + 2000u, line, oa_log_nmea(line, t_us + 2000u, s));
        /* Garmin-style east/north velocity from speed and bearing; the up field stays empty: the
         * u-blox stream has no vertical velocity, and a 0.00 would claim a level road (the
         * core's grade then falls back to the GGA altitude rate) */
        snprintf(s, sizeof s, "$PGRMV,%.2f,%.2f,", speed * sin(bearing), speed * cos(bearing));
        (void)oa_checksum_finish(s, strlen(s), sizeof s, false);
        add_rec(&l, t_us + 4000u, line, oa_log_nmea(line, t_us + 4000u, s));
        epochs++;
    }
    /* CAN speed: a reference, so a NaN, a speed beyond 500 m/s or a time outside the log is
     * skipped and counted (an "R nan" record would stop the replay) */
    unsigned cans = 0;
    for (size_t i = 0; i < ct.rows; i++) {
        double t = ct.data[i] - t0, v = cv.data[i * cv.cols];
        if (t >= 0 && t <= IMPORT_MAX_SPAN_S && isfinite(v) && fabs(v) <= 500.0) {
            const uint64_t t_ref_us = (uint64_t)llround(t * 1e6);
            add_rec(&l, t_ref_us, line, oa_log_ref(line, t_ref_us, v));
            cans++;
        } else {
            can_bad++;
        }
    }
    fprintf(stderr, "oneaxis import: %u samples (10 Hz from %zu IMU rows), %u GPS epochs, %u CAN speeds, %u values "
            "clamped; skipped: %u IMU rows, %u gyro rows (not finite), %u GNSS rows, %u CAN rows (not finite, out "
            "of range or outside the log's time)\n", index, at.rows, epochs, cans, clamped, imu_bad, gyro_bad,
            gnss_bad, can_bad);
    return write_lines(&l, "imported by oneaxis import comma2k19", outpath);
}

/* ---- raw NMEA + accelerometer CSV ---- */
static int nmea_utc(const char *line, double *utc_s)
{
    /* sentences whose first field is the UTC time of day */
    if (strlen(line) < 7 || line[0] != '$') {
        return -1;
    }
    const char *id = line + 3;
    if (strncmp(id, "GGA,", 4) != 0 && strncmp(id, "RMC,", 4) != 0 && strncmp(id, "GLL,", 4) != 0) {
        return -1;
    }
    const char *f = line + 7;
    if (strncmp(id, "GLL,", 4) == 0) { /* GLL: lat,N,lon,E,time */
        for (int k = 0; k < 4 && f; k++) {
            f = strchr(f, ',');
            f = f ? f + 1 : NULL;
        }
        if (f == NULL) {
            return -1;
        }
    }
    /* hhmmss[.s...] and nothing else: sscanf alone took "-10000" as hour -1 and "1200nan"
     * as a NaN second (a checksum does not make a field well-formed) */
    const char *p = f;
    for (int k = 0; k < 6; k++, p++) {
        if (*p < '0' || *p > '9') {
            return -1;
        }
    }
    if (*p == '.') {
        do {
            p++;
        } while (*p >= '0' && *p <= '9');
    }
    if (*p != ',' && *p != '*' && *p != '\0') {
        return -1;
    }
    int hh, mm;
    double ss;
    if (sscanf(f, "%2d%2d%lf", &hh, &mm, &ss) != 3 || hh > 23 || mm > 59 || ss >= 61.0) {
        return -1;
    }
    *utc_s = hh * 3600.0 + mm * 60.0 + ss;
    return 0;
}

static int sensor_is_board(const sensor_t *m)
{
    return m->asf_mps2_per_v == board_sensor.asf_mps2_per_v && m->zero_v == board_sensor.zero_v &&
           m->adc_bits == board_sensor.adc_bits;
}

/* ---- CSV columns (nmea-csv) ---- */
#define CSV_MAX_COLS 6
#define CSV_LINE_MAX 4096

/* The rows of one CSV: its time column (plus --time-offset) and the selected columns, in
 * the order the column spec names them. */
typedef struct {
    const char *path;
    double *t;
    double *v; /* n rows of ncols */
    size_t n, cap;
    int ncols;
    unsigned skipped;          /* rows without a number in a selected column */
    size_t first_skipped_line;
} csv_t;

/* Fields separated by comma, semicolon, space or tab (runs count as one). */
static int split_fields(char *line, char **f, int max)
{
    int n = 0;
    char *save = NULL;
    for (char *tok = strtok_r(line, ",; \t\r\n", &save); tok != NULL && n < max; tok = strtok_r(NULL, ",; \t\r\n", &save)) {
        f[n++] = tok;
    }
    return n;
}

static int parse_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    return end != s && *end == '\0' && errno == 0 && isfinite(*out) ? 0 : -1;
}

/* A column by header name or 1-based number; -1 after naming the file and the reason. */
static int csv_column(const char *path, const char *spec, char **names, int nnames)
{
    char *end;
    long k = strtol(spec, &end, 10);
    if (end != spec && *end == '\0') {
        if (k < 1 || k > 64) {
            fprintf(stderr, "oneaxis import: %s: column %ld: columns are numbered from 1\n", path, k);
            return -1;
        }
        return (int)(k - 1);
    }
    for (int i = 0; i < nnames; i++) {
        if (strcmp(names[i], spec) == 0) {
            return i;
        }
    }
    if (nnames == 0) {
        fprintf(stderr, "oneaxis import: %s: no header line to find column '%s' in (give its number)\n", path, spec);
    } else {
        fprintf(stderr, "oneaxis import: %s: no column '%s' in the header (", path, spec);
        for (int i = 0; i < nnames; i++) {
            fprintf(stderr, "%s%s", i ? ", " : "", names[i]);
        }
        fprintf(stderr, ")\n");
    }
    return -1;
}

/* Read time_spec and the comma-separated col_specs of path. A first line with a
 * non-number where a number is wanted is the header; later such rows are counted. A time
 * that does not increase is an error naming the line. 0, or -1 after the message. */
static int csv_load(csv_t *c, const char *path, const char *time_spec, const char *col_specs, double offset_s)
{
    memset(c, 0, sizeof *c);
    c->path = path;
    FILE *f = oa_open(path, "r");
    if (f == NULL) {
        fprintf(stderr, "oneaxis import: %s: %s\nusage: %s\n", path, strerror(errno), usage);
        return -1;
    }
    char specs[256], *spec[CSV_MAX_COLS], line[CSV_LINE_MAX], header[CSV_LINE_MAX], *names[64], *fld[64];
    snprintf(specs, sizeof specs, "%s", col_specs);
    int nspec = 0;
    char *save = NULL;
    for (char *tok = strtok_r(specs, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save)) {
        if (nspec == CSV_MAX_COLS) {
            fprintf(stderr, "oneaxis import: %s: at most %d columns in '%s'\n", path, CSV_MAX_COLS, col_specs);
            oa_close(f);
            return -1;
        }
        spec[nspec++] = tok;
    }
    c->ncols = nspec;
    int nnames = 0, col[CSV_MAX_COLS], tcol = -1, resolved = 0;
    size_t lineno = 0, first_line = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (strchr(line, '\n') == NULL && !feof(f)) {
            fprintf(stderr, "oneaxis import: %s:%zu: line longer than %d characters\n", path, lineno, CSV_LINE_MAX - 1);
            goto fail;
        }
        char copy[CSV_LINE_MAX];
        memcpy(copy, line, sizeof copy);
        int nf = split_fields(copy, fld, 64);
        if (nf == 0) {
            continue;
        }
        if (!resolved) {
            double x;
            int numeric = 1;
            for (int i = 0; i < nf; i++) {
                numeric &= parse_number(fld[i], &x) == 0;
            }
            if (!numeric && lineno == 1) {
                memcpy(header, line, sizeof header);
                nnames = split_fields(header, names, 64);
            }
            if ((tcol = csv_column(path, time_spec, names, nnames)) < 0) {
                goto fail;
            }
            for (int k = 0; k < nspec; k++) {
                if ((col[k] = csv_column(path, spec[k], names, nnames)) < 0) {
                    goto fail;
                }
            }
            resolved = 1;
            if (!numeric && lineno == 1) {
                continue;
            }
        }
        double t, v[CSV_MAX_COLS];
        int ok = tcol < nf && parse_number(fld[tcol], &t) == 0;
        for (int k = 0; k < nspec && ok; k++) {
            ok = col[k] < nf && parse_number(fld[col[k]], &v[k]) == 0;
        }
        if (!ok) {
            if (c->skipped++ == 0) {
                c->first_skipped_line = lineno;
            }
            continue;
        }
        t += offset_s;
        if (fabs(t) > IMPORT_MAX_TIME_S) {
            /* 0.1 s bins and whole seconds need the resolution of a double below 10^10 s */
            fprintf(stderr, "oneaxis import: %s:%zu: time %g beyond +-1e10 s: the times are seconds (in ms or us? "
                    "divide them; --time-offset to move them)\n", path, lineno, t - offset_s);
            goto fail;
        }
        if (c->n > 0 && t <= c->t[c->n - 1]) {
            fprintf(stderr, "oneaxis import: %s:%zu: time %.6f does not increase\n", path, lineno, t - offset_s);
            goto fail;
        }
        if (c->n == 0) {
            first_line = lineno;
        } else if (t - c->t[0] > IMPORT_MAX_SPAN_S) {
            /* two rows 10^7 s apart asked for 10^8 samples (3.6 GB) before */
            fprintf(stderr, "oneaxis import: %s:%zu: time %.6f is %.0f s after the first row's (line %zu): one import "
                    "covers at most %.0f s (2 days); split the CSV and import each part\n", path, lineno,
                    t - offset_s, t - c->t[0], first_line, IMPORT_MAX_SPAN_S);
            goto fail;
        }
        if (c->n == c->cap) {
            c->cap = c->cap ? c->cap * 2 : 4096;
            c->t = realloc(c->t, c->cap * sizeof *c->t);
            c->v = realloc(c->v, c->cap * (size_t)nspec * sizeof *c->v);
            if (c->t == NULL || c->v == NULL) {
                fprintf(stderr, "oneaxis import: out of memory\n");
                exit(1);
            }
        }
        c->t[c->n] = t;
        memcpy(&c->v[c->n * (size_t)nspec], v, (size_t)nspec * sizeof *v);
        c->n++;
    }
    if (ferror(f)) {
        fprintf(stderr, "oneaxis import: %s: read error: %s\n", path, strerror(errno));
        goto fail;
    }
    oa_close(f);
    if (c->n < 2) {
        fprintf(stderr, "oneaxis import: %s: fewer than two rows with a time and %s\n", path, col_specs);
        free(c->t), free(c->v);
        return -1;
    }
    return 0;
fail:
    oa_close(f);
    free(c->t), free(c->v);
    return -1;
}

static void csv_free(csv_t *c)
{
    free(c->t);
    free(c->v);
}

/* Column k of csv c over the sample interval [from, to): the mean of its rows there, or
 * (none there: a logger slower than 10 Hz) the series interpolated at the middle, counted in
 * *interpolated; NAN outside the series' time span and inside a gap of more than
 * IMPORT_MAX_GAP_S. *j walks forward through the rows. */
static double bin_value(const csv_t *c, int k, size_t *j, double from, double to, unsigned *interpolated)
{
    double sum = 0;
    int cnt = 0;
    while (*j < c->n && c->t[*j] < to - 1e-9) {
        if (c->t[*j] >= from - 1e-9) {
            sum += c->v[*j * (size_t)c->ncols + (size_t)k];
            cnt++;
        }
        (*j)++;
    }
    if (cnt > 0) {
        return sum / cnt;
    }
    double mid = 0.5 * (from + to);
    if (mid < c->t[0] || mid > c->t[c->n - 1]) {
        return NAN;
    }
    size_t a = *j > 0 ? *j - 1 : 0, b = a + 1 < c->n ? a + 1 : a;
    if (c->t[b] - c->t[a] > IMPORT_MAX_GAP_S) {
        return NAN; /* a gap, not a slow logger: nothing to interpolate */
    }
    const double va = c->v[a * (size_t)c->ncols + (size_t)k], vb = c->v[b * (size_t)c->ncols + (size_t)k];
    (*interpolated)++;
    return c->t[b] == c->t[a] ? va : va + (vb - va) * (mid - c->t[a]) / (c->t[b] - c->t[a]);
}

/* What nmea-csv was asked for (docs/log-format.md). */
typedef struct {
    const char *nmea, *gnss_csv, *accel_csv, *gyro_csv, *ref_csv, *out;
    const char *time_col, *accel_col, *gyro_col, *ref_cols, *gnss_cols, *date_ddmmyy;
    double accel_scale;   /* sign x units to m/s^2 (1 for volts: they are the sensor's output) */
    int volts;
    double gyro_scale;    /* sign x units to deg/s */
    double ref_scale;     /* units to m/s */
    double time_offset_s; /* added to every CSV time (GPST -> UTC: -18) */
    int utc_time;         /* the accelerometer CSV's time is UTC seconds of day (else from the first fix) */
    int have_delay, have_latency, have_noise;
    double delay_s, latency_ms;
    uint64_t noise_seed;
    sensor_t sensor;
} nmea_csv_opts_t;

/* Whether the core's line reader (oa_line, the board's defaults: checksum required, at most
 * OA_NMEA_LINE_MAX characters) accepts line as a sentence; its text in *sentence. Only such
 * a sentence gives the import its time: a bad-checksum $GPGGA,235959 shifted every later
 * line by a day before. */
static int core_accepts(const char *line, size_t len, const char **sentence)
{
    static char buf[OA_NMEA_LINE_MAX + 1];
    oa_line_t reader;
    const oa_input_t chain = {&reader, buf, sizeof buf, NULL, NULL}; /* the front of the core's chain */
    if (oa_input_init(&chain, NULL, NULL, NULL, 0) != OA_OK) {
        return 0;
    }
    for (size_t i = 0; i < len; i++) {
        (void)oa_line_feed(&reader, (uint8_t)line[i]);
    }
    if (oa_line_feed(&reader, (uint8_t)'\n') != OA_LINE_SENTENCE) {
        return 0;
    }
    *sentence = oa_line_sentence(&reader, NULL);
    return 1;
}

/* One line of f up to its LF, or up to a CR that a '$' follows (CR-only line ends, one
 * line gluing the next on after a CR: the next sentence starts there), however long: at
 * most cap - 1 bytes kept in buf (NULs included), *len the bytes kept, the return value the
 * line's whole length (SIZE_MAX at the end of the file). */
static size_t read_line(FILE *f, char *buf, size_t cap, size_t *len)
{
    size_t n = 0;
    int ch = EOF;
    while ((ch = getc(f)) != EOF && ch != '\n') {
        if (ch == '\r') {
            int next = getc(f);
            if (next != EOF) {
                (void)ungetc(next, f);
            }
            if (next == '$') {
                break;
            }
        }
        if (n < cap - 1) {
            buf[n] = (char)ch;
        }
        n++;
    }
    if (ch == EOF && n == 0) {
        return SIZE_MAX;
    }
    *len = n < cap - 1 ? n : cap - 1;
    buf[*len] = '\0';
    return n;
}

/* What add_nmea_file counted (the import's summary line). */
typedef struct {
    unsigned kept, skipped, raw_lines;
    unsigned not_accepted; /* kept, but the core's line reader refuses them: no time from them */
    unsigned too_long;     /* longer than an N record holds: skipped */
    unsigned cut_at_cr;    /* text after a CR inside the line, dropped with it */
    unsigned too_late;     /* stamped more than IMPORT_MAX_SPAN_S into the log: skipped */
    unsigned overrun;      /* the 1000th and later line of one epoch: stamped a second or more after it */
    unsigned time_held;    /* times that jumped and were not confirmed by the next: not taken */
} nmea_counts_t;

/* Raw NMEA lines: each at its epoch's UTC plus the receive delay, 1 ms apart within it. */
static int add_nmea_file(lines_t *l, const nmea_csv_opts_t *o, double t0, nmea_counts_t *c)
{
    FILE *fn = oa_open(o->nmea, "r");
    if (fn == NULL) {
        fprintf(stderr, "oneaxis import: %s: %s\nusage: %s\n", o->nmea, strerror(errno), usage);
        return -1;
    }
    char buf[512];
    char line[OA_LOG_LINE_MAX]; /* one record from the log writer, copied by add_rec */
    size_t len, whole;
    double utc0 = NAN, epoch_utc = NAN, prev_utc = NAN, day = 0;
    double pending_utc = NAN, pending_day = 0; /* a jumped time waiting for the next to confirm it */
    size_t pending_from = 0;                   /* ... and the first line it and those after it wrote */
    int confirmed = 0;
    double confirmed_utc = NAN;
    unsigned within = 0;
    while ((whole = read_line(fn, buf, sizeof buf, &len)) != SIZE_MAX) {
        /* the line ends at its first CR (CR LF endings); text after a CR is counted */
        char *cr = memchr(buf, '\r', len);
        if (cr != NULL) {
            size_t at = (size_t)(cr - buf), k = at;
            while (k < len && buf[k] == '\r') {
                k++;
            }
            if (k < len || whole > len) {
                c->cut_at_cr++;
            }
            len = whole = at;
            buf[len] = '\0';
        }
        if (buf[0] != '$') {
            if (len != 0 && buf[0] != '#') {
                c->skipped++;
            }
            continue;
        }
        if (whole > OA_REPLAY_NMEA_MAX) {
            c->too_long++; /* no N record holds it (and the core's reader would refuse it) */
            continue;
        }
        int printable = 1;
        for (size_t k = 0; k < len; k++) {
            printable &= (unsigned char)buf[k] >= 0x20 && (unsigned char)buf[k] <= 0x7e;
        }
        const char *sentence = NULL;
        int accepted = printable && core_accepts(buf, len, &sentence);
        if (printable && !accepted) {
            c->not_accepted++;
        }
        double u;
        if (accepted && nmea_utc(sentence, &u) == 0) {
            /* the core's rule (issue 14 item 1): a time that jumps from the last one (more than
             * IMPORT_UTC_STEP_S either way, a midnight included) is taken only once the next time
             * confirms it, and then the lines since it move to it; a lone glitch stays in the
             * epoch it came in, and costs that line's time, not the rest of the import */
            const double cand_day = (!isnan(prev_utc) && u + day < prev_utc - 43200.0) ? day + 86400.0 : day;
            const double cu = u + cand_day;
            int take = isnan(prev_utc) || fabs(cu - prev_utc) <= IMPORT_UTC_STEP_S;
            if (!take && !isnan(pending_utc) && fabs(cu - pending_utc) <= IMPORT_UTC_STEP_S &&
                cand_day == pending_day) {
                take = 1; /* the jump confirmed: a receiver that skipped seconds, or a midnight */
            }
            confirmed = take && !isnan(pending_utc) && !isnan(prev_utc) && fabs(cu - prev_utc) > IMPORT_UTC_STEP_S;
            if (!isnan(pending_utc) && !confirmed && (take || fabs(cu - pending_utc) > IMPORT_UTC_STEP_S)) {
                c->time_held++; /* the last jump was a glitch: its lines stay where they came */
            }
            if (!take) {
                if (isnan(pending_utc) || fabs(cu - pending_utc) > IMPORT_UTC_STEP_S) {
                    pending_from = l->n;
                }
                pending_utc = cu;
                pending_day = cand_day;
                u = NAN;
            } else {
                confirmed_utc = pending_utc;
                pending_utc = NAN;
                day = cand_day;
                u = cu;
            }
        } else {
            u = NAN;
        }
        if (!isnan(u)) {
            if (isnan(utc0)) {
                utc0 = u;
            }
            if (confirmed) {
                /* the lines since the jump belong to its time: stamped as that epoch's first */
                const double t_new = (o->utc_time ? confirmed_utc : confirmed_utc - utc0) - t0 + o->delay_s;
                within = 0;
                size_t kept_to = pending_from;
                for (size_t k = pending_from; k < l->n; k++) {
                    double tk = t_new + 0.001 * within;
                    if (tk < 0 || tk > IMPORT_MAX_SPAN_S) {
                        /* moved before the log or past its 2 days: skipped as such a line is */
                        *(tk < 0 ? &c->skipped : &c->too_late) += 1;
                        c->kept--;
                        free(l->v[k].text);
                        continue;
                    }
                    within++;
                    l->v[k].t_us = (uint64_t)llround(tk * 1e6);
                    l->v[kept_to++] = l->v[k];
                }
                l->n = kept_to;
                epoch_utc = confirmed_utc;
                confirmed = 0;
            }
            if (u != epoch_utc) {
                within = 0;
            }
            epoch_utc = prev_utc = u;
        }
        if (isnan(epoch_utc)) {
            c->skipped++; /* before the first time-stamped sentence */
            continue;
        }
        double t_csv = o->utc_time ? epoch_utc : epoch_utc - utc0;
        /* 1 ms apart keeps the file's order while an epoch has fewer than 1000 lines; more
         * (a long stretch without a time) run into the next second: counted, not hidden */
        c->overrun += within >= 1000u;
        double t = t_csv - t0 + o->delay_s + 0.001 * within++;
        if (t < 0) {
            c->skipped++;
            continue;
        }
        if (t > IMPORT_MAX_SPAN_S) {
            c->too_late++; /* days of midnights (or a file of many days): beyond what one import covers */
            continue;
        }
        const uint64_t t_line_us = (uint64_t)llround(t * 1e6);
        if (printable) {
            add_rec(l, t_line_us, line, oa_log_nmea(line, t_line_us, buf));
        } else {
            /* binary noise in a line: kept as the raw bytes it was (U record: the whole line, a
             * NUL too, and CR LF), so the core's line reader meets it as the board's would */
            uint8_t raw[OA_REPLAY_NMEA_MAX + 2];
            memcpy(raw, buf, len); /* len <= OA_REPLAY_NMEA_MAX: longer lines were dropped above */
            raw[len] = '\r';
            raw[len + 1] = '\n';
            add_rec(l, t_line_us, line, oa_log_uart(line, t_line_us, raw, len + 2, OA_RECORD_HEX_LOWER));
            c->raw_lines++;
        }
        c->kept++;
    }
    if (!isnan(pending_utc)) {
        c->time_held++; /* a jump at the end that nothing confirmed */
    }
    int read_error = ferror(fn);
    oa_close(fn);
    if (read_error) {
        fprintf(stderr, "oneaxis import: %s: read error: %s\n", o->nmea, strerror(errno));
        return -1;
    }
    if (c->kept == 0) {
        fprintf(stderr, "oneaxis import: %s: no time-stamped NMEA sentence (GGA, RMC or GLL) the core's line "
                "reader accepts\n", o->nmea);
        return -1;
    }
    return 0;
}

/* A receiver's 1 Hz output synthesised from a navigation solution CSV (e.g. RTKLIB's, 4 Hz):
 * the solution interpolated to each whole UTC second, as the simulated Garmin's GGA, RMC and
 * PGRMV (lib_sim), stamped at that second + the latency. With --gps-noise, white noise of a
 * consumer receiver is added (velocity 0.1 m/s per horizontal axis, 0.15 up, as the
 * simulator's receiver at 3x; position 2 m, height 3 m). */
static int add_gnss_csv(lines_t *l, const nmea_csv_opts_t *o, double t0, unsigned *epochs, unsigned *gaps,
                        unsigned *before, unsigned *bad_rows, size_t *first_bad_line)
{
    csv_t g;
    if (csv_load(&g, o->gnss_csv, o->time_col, o->gnss_cols, o->time_offset_s) != 0) {
        return -1;
    }
    if (g.ncols != 6) {
        fprintf(stderr, "oneaxis import: %s: --gnss-cols names 6 columns (lat, lon, height, vn, ve, vu), not '%s'\n",
                o->gnss_csv, o->gnss_cols);
        csv_free(&g);
        return -1;
    }
    oa_sim_rng_t rng;
    oa_sim_rng_seed(&rng, o->noise_seed);
    size_t i = 0;
    /* whole seconds counted by an integer (csv_load bounds the span and the times): the
     * same seconds as summing 1.0, which stalls where 1.0 is below a double's resolution */
    const double first_sec = ceil(g.t[0]);
    for (long long k = 0; first_sec + (double)k <= g.t[g.n - 1]; k++) {
        const double sec = first_sec + (double)k;
        while (i + 2 < g.n && g.t[i + 1] <= sec) {
            i++;
        }
        double dt = g.t[i + 1] - g.t[i];
        if (sec < g.t[i] || sec > g.t[i + 1] || dt > 1.0) {
            (*gaps)++; /* no solution within a second of it: the receiver had no fix */
            continue;
        }
        double w = (sec - g.t[i]) / dt, x[6];
        for (int k = 0; k < 6; k++) {
            x[k] = g.v[i * 6 + (size_t)k] + w * (g.v[(i + 1) * 6 + (size_t)k] - g.v[i * 6 + (size_t)k]);
        }
        if (fabs(x[0]) > 90.0 || fabs(x[1]) > 180.0) {
            fprintf(stderr, "oneaxis import: %s: at time %.3f latitude %.6f / longitude %.6f out of range (--gnss-cols)\n",
                    o->gnss_csv, sec - o->time_offset_s, x[0], x[1]);
            csv_free(&g);
            return -1;
        }
        /* what a receiver reports (a u-blox's limits: 50 km, 500 m/s): a height of 1e300 was a
         * 300-digit GGA field, a velocity of 1e300 an RMC speed of "inf" */
        if (!(x[2] >= -1000.0 && x[2] <= 50000.0) || !(fabs(x[3]) <= 500.0) || !(fabs(x[4]) <= 500.0) ||
            !(fabs(x[5]) <= 500.0)) {
            fprintf(stderr, "oneaxis import: %s: at time %.3f height %g m / velocity %g, %g, %g m/s out of range "
                    "(-1000..50000 m, +-500 m/s; --gnss-cols)\n", o->gnss_csv, sec - o->time_offset_s, x[2], x[3], x[4],
                    x[5]);
            csv_free(&g);
            return -1;
        }
        if (o->have_noise) {
            x[0] += 2.0 * oa_sim_rng_gauss(&rng) / 111132.0;
            x[1] += 2.0 * oa_sim_rng_gauss(&rng) / (111320.0 * cos(x[0] * PI / 180.0));
            x[2] += 3.0 * oa_sim_rng_gauss(&rng);
            x[3] += 0.1 * oa_sim_rng_gauss(&rng);
            x[4] += 0.1 * oa_sim_rng_gauss(&rng);
            x[5] += 0.15 * oa_sim_rng_gauss(&rng);
        }
        double t_log = sec - t0 + o->latency_ms / 1000.0;
        if (t_log < 0) {
            (*before)++; /* valid before the accelerometer starts: not part of the log */
            continue;
        }
        double utc = fmod(fmod(sec, 86400.0) + 86400.0, 86400.0);
        oa_sim_fix_t fix = {utc, 1, x[0], x[1], x[2], 10, x[4], x[3], x[5], o->date_ddmmyy};
        char s[3][OA_SIM_SENTENCE_MAX];
        int n = oa_sim_fix_sentences(&fix, s);
        char line[OA_LOG_LINE_MAX];
        for (int k = 0; k < n; k++) {
            const uint64_t t_k_us = (uint64_t)llround(t_log * 1e6) + oa_sim_fix_offsets_us[k];
            add_rec(l, t_k_us, line, oa_log_nmea(line, t_k_us, s[k]));
        }
        (*epochs)++;
    }
    *bad_rows = g.skipped; /* rows without a number in a selected column: left out, counted */
    *first_bad_line = g.first_skipped_line;
    csv_free(&g);
    return 0;
}

static int import_nmea_csv(const nmea_csv_opts_t *o)
{
    /* every input readable before any is parsed, GPS first: the first missing one is named */
    const char *inputs[] = {o->nmea ? o->nmea : o->gnss_csv, o->accel_csv, o->gyro_csv, o->ref_csv};
    int n_std = 0;
    for (size_t k = 0; k < sizeof inputs / sizeof inputs[0]; k++) {
        n_std += oa_is_std(inputs[k]);
    }
    if (n_std > 1) {
        return oa_arg_fail("import", usage, "only one input can be '-' (standard input)");
    }
    for (size_t k = 0; k < sizeof inputs / sizeof inputs[0]; k++) {
        if (oa_is_std(inputs[k])) {
            continue; /* standard input: read once, where it is parsed */
        }
        FILE *probe = inputs[k] ? fopen(inputs[k], "r") : NULL;
        if (inputs[k] != NULL && probe == NULL) {
            fprintf(stderr, "oneaxis import: %s: %s\nusage: %s\n", inputs[k], strerror(errno), usage);
            return 1;
        }
        if (probe != NULL) {
            fclose(probe);
        }
    }
    csv_t acc, gyr, ref;
    if (csv_load(&acc, o->accel_csv, o->time_col, o->accel_col, o->time_offset_s) != 0) {
        return 1;
    }
    if (o->gyro_csv && csv_load(&gyr, o->gyro_csv, o->time_col, o->gyro_col, o->time_offset_s) != 0) {
        csv_free(&acc);
        return 1;
    }
    if (o->ref_csv && csv_load(&ref, o->ref_csv, o->time_col, o->ref_cols, o->time_offset_s) != 0) {
        csv_free(&acc);
        if (o->gyro_csv) {
            csv_free(&gyr);
        }
        return 1;
    }
    const double t0 = acc.t[0]; /* log time 0: the first accelerometer row */
    lines_t l = {0};
    char line[OA_LOG_LINE_MAX]; /* one record from the log writer, copied by add_rec */
    add_rec(&l, 0, line, oa_log_meta(line, 0, "source nmea-csv %s + %s", o->nmea ? o->nmea : o->gnss_csv, o->accel_csv));
    add_rec(&l, 0, line, oa_log_meta(line, 0, "sample_rate_hz %d", RATE_HZ));
    if (o->have_latency) {
        add_rec(&l, 0, line, oa_log_meta(line, 0, "gps_latency_ms %.0f", o->latency_ms));
    }
    add_rec(&l, 0, line, oa_log_meta(line, 0, "accel adc_bits=%d vref_v=%g zero_g_v=%g asf=%.4f (%s, column %s, 0.1 s bin means)",
             o->sensor.adc_bits, o->sensor.vref_v, o->sensor.zero_v, o->sensor.asf_mps2_per_v, o->accel_csv,
             o->accel_col));
    nmea_counts_t nc = {0};
    unsigned kept = 0, gaps = 0, gnss_before = 0, gnss_bad = 0;
    size_t gnss_first_bad = 0;
    int rc = o->nmea ? add_nmea_file(&l, o, t0, &nc)
                     : add_gnss_csv(&l, o, t0, &kept, &gaps, &gnss_before, &gnss_bad, &gnss_first_bad);
    if (o->nmea) {
        kept = nc.kept;
    }
    /* accelerometer (and gyro) per 0.1 s sample interval, stamped at its end: when an
     * averaging ADC would deliver the sample, and the gyro rate averaged over the interval
     * that ends at it (what the pitch is integrated over before that sample). Rows more than
     * IMPORT_MAX_GAP_S apart are not interpolated: the gap is left out (missing indices, as
     * comma2k19's), jumped over and counted */
    size_t ja = 0, jg = 0;
    uint32_t index = 0;
    unsigned interp = 0, gyro_interp = 0, clamped = 0, gyro_clamped = 0, gyro_records = 0;
    unsigned accel_gaps = 0, gap_samples = 0;
    int in_gap = 0;
    for (; rc == 0 && t0 + (index + 1) * 0.1 <= acc.t[acc.n - 1] + 1e-9; index++) {
        double from = t0 + index * 0.1, to = from + 0.1;
        uint64_t t_us = (uint64_t)llround((to - t0) * 1e6);
        double a = bin_value(&acc, 0, &ja, from, to, &interp);
        if (isnan(a)) {
            accel_gaps += !in_gap;
            in_gap = 1;
            gap_samples++;
            /* on two samples before the next row's (never past it, whatever the rounding) */
            uint32_t next = ja < acc.n ? (uint32_t)floor((acc.t[ja] - t0 + 1e-9) / 0.1) : 0;
            if (next > index + 2) {
                gap_samples += next - 2 - index;
                index = next - 2;
            }
            continue;
        }
        in_gap = 0;
        if (o->gyro_csv) {
            double rate = bin_value(&gyr, 0, &jg, from, to, &gyro_interp);
            if (!isnan(rate)) {
                add_gyro(&l, t_us, index, rate * o->gyro_scale, &gyro_clamped);
                gyro_records++;
            }
        }
        double v = a * o->accel_scale;
        add_rec(&l, t_us, line,
                oa_log_adc(line, t_us, index, o->volts ? volts_code(&o->sensor, v, &clamped) : accel_code(&o->sensor, v, &clamped)));
    }
    unsigned refs = 0, ref_before = 0, ref_bad = 0;
    for (size_t i = 0; rc == 0 && o->ref_csv && i < ref.n; i++) {
        double sq = 0;
        for (int k = 0; k < ref.ncols; k++) {
            double x = ref.v[i * (size_t)ref.ncols + (size_t)k];
            sq += x * x;
        }
        if (ref.t[i] < t0) {
            ref_before++;
            continue;
        }
        double speed = sqrt(sq) * o->ref_scale;
        if (!(speed <= 500.0)) {
            ref_bad++; /* not a vehicle's speed (or inf): an "R inf" would stop the replay */
            continue;
        }
        const uint64_t t_ref_us = (uint64_t)llround((ref.t[i] - t0) * 1e6);
        add_rec(&l, t_ref_us, line, oa_log_ref(line, t_ref_us, speed));
        refs++;
    }
    if (rc == 0) {
        fprintf(stderr, "oneaxis import: %u %s (", kept, o->nmea ? "NMEA lines" : "GPS epochs synthesised");
        if (o->nmea) {
            fprintf(stderr, "%u as raw U bytes: not printable; %u failed the line check: kept, no time taken from "
                    "them; %u skipped; %u longer than %d characters skipped; %u cut at a CR; %u after the log's 2 days "
                    "skipped; %u stamped 1 s or more after their epoch; %u times held: a jump the next time did not "
                    "confirm)", nc.raw_lines, nc.not_accepted, nc.skipped, nc.too_long, OA_REPLAY_NMEA_MAX, nc.cut_at_cr,
                    nc.too_late, nc.overrun, nc.time_held);
        } else {
            fprintf(stderr, "%u seconds without a solution, %u before the log", gaps, gnss_before);
            if (gnss_bad > 0) {
                fprintf(stderr, "; %u rows skipped: no number in a selected column, the first at %s:%zu", gnss_bad,
                        o->gnss_csv, gnss_first_bad);
            }
            fputc(')', stderr);
        }
        fprintf(stderr, ", %u samples from %zu accelerometer rows (%u skipped, %u interpolated, %u clamped at the ADC "
                "rails; %u gap%s over %.0f s left out (%u samples))", index - gap_samples, acc.n, acc.skipped, interp,
                clamped, accel_gaps, accel_gaps == 1 ? "" : "s", IMPORT_MAX_GAP_S, gap_samples);
        if (o->gyro_csv) {
            fprintf(stderr, ", %u gyro records (%u skipped rows, %u interpolated, %u clamped)", gyro_records,
                    gyr.skipped, gyro_interp, gyro_clamped);
        }
        if (o->ref_csv) {
            fprintf(stderr, ", %u reference speeds (%u skipped rows, %u before the log, %u over 500 m/s)", refs,
                    ref.skipped, ref_before, ref_bad);
        }
        fprintf(stderr, "\n");
        if (acc.skipped > 0) {
            fprintf(stderr, "oneaxis import: %s:%zu: first of %u rows skipped (not a number in a selected column)\n",
                    o->accel_csv, acc.first_skipped_line, acc.skipped);
        }
        if (clamped > 0) {
            fprintf(stderr, "oneaxis import: warning: %u samples beyond the sensor model's range (--sensor-asf, --sensor-zero-v)\n",
                    clamped);
        }
        if (!sensor_is_board(&o->sensor) && !o->volts) {
            fprintf(stderr, "oneaxis import: note: the core assumes the board's part (12 bits, 2.5 V, 3.92 m/s^2/V); "
                    "replay with --asf %.2f for another scale\n", o->sensor.asf_mps2_per_v);
        }
    }
    csv_free(&acc);
    if (o->gyro_csv) {
        csv_free(&gyr);
    }
    if (o->ref_csv) {
        csv_free(&ref);
    }
    if (rc != 0) {
        for (size_t i = 0; i < l.n; i++) {
            free(l.v[i].text);
        }
        free(l.v);
        return 1;
    }
    char hdr[256];
    snprintf(hdr, sizeof hdr, "imported by oneaxis import nmea-csv: %u %s, %u samples", kept,
             o->nmea ? "NMEA lines" : "GPS epochs", index - gap_samples);
    return write_lines(&l, hdr, o->out);
}

/* The field of an option whose value is taken as it is (a file, a column spec), or NULL. */
static const char **path_option(nmea_csv_opts_t *o, const char *a)
{
    const struct {
        const char *name;
        const char **field;
    } t[] = {{"-o", &o->out}, {"--nmea", &o->nmea}, {"--gnss-csv", &o->gnss_csv}, {"--gnss-cols", &o->gnss_cols},
             {"--accel", &o->accel_csv}, {"--accel-col", &o->accel_col}, {"--gyro", &o->gyro_csv},
             {"--gyro-col", &o->gyro_col}, {"--ref", &o->ref_csv}, {"--ref-col", &o->ref_cols},
             {"--time-col", &o->time_col}};
    for (size_t k = 0; k < sizeof t / sizeof t[0]; k++) {
        if (strcmp(a, t[k].name) == 0) {
            return t[k].field;
        }
    }
    return NULL;
}

/* "1" or "-1" */
static int parse_sign(const char *v, double *sign)
{
    if (strcmp(v, "1") == 0 || strcmp(v, "+1") == 0) {
        *sign = 1.0;
        return 0;
    }
    if (strcmp(v, "-1") == 0) {
        *sign = -1.0;
        return 0;
    }
    return -1;
}

/* A unit name and its factor; -1 if name is none of them. */
static int parse_unit(const char *v, const char *const *names, const double *factors, double *out)
{
    for (int k = 0; names[k] != NULL; k++) {
        if (strcmp(v, names[k]) == 0) {
            *out = factors[k];
            return 0;
        }
    }
    return -1;
}

const oa_opt_t oa_opts_import[] = {
    {"-o", "OUT", "the log to write ('-': standard output)", NULL},
    {"--nmea", "FILE", "the receiver's NMEA", NULL},
    {"--gnss-csv", "CSV", "GNSS solutions as CSV instead of NMEA", NULL},
    {"--gnss-cols", "LAT,LON,H,VN,VE,VU", "the --gnss-csv columns", NULL},
    {"--gps-noise", "SEED", "add receiver-like noise to --gnss-csv", NULL},
    {"--date", "DDMMYY", "the RMC date for --gnss-csv", NULL},
    {"--accel", "CSV", "the accelerometer CSV", NULL},
    {"--accel-col", "C", "its column", NULL},
    {"--accel-sign", "1|-1", "its sign", NULL},
    {"--units", "g|mps2|volts", "its units", NULL},
    {"--sensor-asf", "ASF", "the sensor's scale factor, m/s^2 per volt", NULL},
    {"--sensor-zero-v", "V", "its zero-g output, volts", NULL},
    {"--adc-bits", "N", "the ADC's bits, 8..16", NULL},
    {"--gyro", "CSV", "a gyro CSV", NULL},
    {"--gyro-col", "C", "its column", NULL},
    {"--gyro-sign", "1|-1", "its sign", NULL},
    {"--gyro-units", "dps|rads", "its units", NULL},
    {"--ref", "CSV", "a reference speed CSV", NULL},
    {"--ref-col", "C[,C...]", "its column(s)", NULL},
    {"--ref-units", "mps|kmh", "its units", NULL},
    {"--time-col", "C", "the time column of the CSVs", NULL},
    {"--time-offset", "S", "added to the CSVs' times", NULL},
    {"--time", "relative|utc", "what the CSV times are", NULL},
    {"--receive-delay", "S", "the NMEA's delay after its fix, 0..10", NULL},
    {"--gps-latency-ms", "N", "the receiver's latency, 0..10000", NULL},
    {"--help", NULL, "this help", NULL},
    {NULL, NULL, NULL, NULL},
};

int oa_cmd_import(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        if (argc < 2) {
            return oa_arg_fail("import", usage, "which importer: comma2k19 or nmea-csv");
        }
        oa_args_help(stdout, usage, oa_opts_import);
        return 0;
    }
    static const char *const value_opts[] = {
        "-o", "--nmea", "--gnss-csv", "--gnss-cols", "--gps-noise", "--date", "--accel", "--accel-col",
        "--accel-sign", "--units", "--sensor-asf", "--sensor-zero-v", "--adc-bits", "--gyro", "--gyro-col",
        "--gyro-sign", "--gyro-units", "--ref", "--ref-col", "--ref-units", "--time-col", "--time-offset", "--time",
        "--receive-delay", "--gps-latency-ms", NULL};
    static const char *const accel_units[] = {"mps2", "g", "volts", NULL};
    static const double accel_factors[] = {1.0, G_MPS2, 1.0};
    static const char *const gyro_units[] = {"dps", "rads", NULL};
    static const double gyro_factors[] = {1.0, 180.0 / PI};
    static const char *const speed_units[] = {"mps", "kmh", NULL};
    static const double speed_factors[] = {1.0, 1.0 / 3.6};
    const char *kind = argv[1], *dir = NULL, *v;
    nmea_csv_opts_t o = {0};
    o.time_col = "1";
    o.accel_col = o.gyro_col = o.ref_cols = "2";
    o.gnss_cols = "lat_deg,lon_deg,height_m,vn_mps,ve_mps,vu_mps";
    o.date_ddmmyy = "010100";
    o.sensor = board_sensor;
    o.latency_ms = 150.0; /* comma2k19's u-blox (docs/log-format.md); nmea-csv: see below */
    o.delay_s = 2.0;
    double accel_sign = 1.0, accel_unit = 1.0, gyro_sign = 1.0, gyro_unit = 1.0;
    o.ref_scale = 1.0;
    int have_time = 0;
    if (strcmp(kind, "comma2k19") != 0 && strcmp(kind, "nmea-csv") != 0) {
        return oa_arg_fail("import", usage, "unknown importer '%s' (comma2k19 or nmea-csv)", kind);
    }
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        int takes_value = 0;
        for (int k = 0; value_opts[k] != NULL; k++) {
            takes_value |= strcmp(a, value_opts[k]) == 0;
        }
        if (!takes_value) {
            if (a[0] == '-') {
                return oa_arg_fail("import", usage, "unknown option '%s'", a);
            }
            if (dir != NULL) {
                return oa_arg_fail("import", usage, "unexpected argument '%s'", a);
            }
            dir = a;
            continue;
        }
        if ((v = oa_arg_value(argc, argv, &i, "import", usage)) == NULL) {
            return 2;
        }
        if (strcmp(a, "--gps-noise") == 0) {
            if (oa_arg_u64(v, &o.noise_seed) != 0) {
                return oa_arg_fail("import", usage, "--gps-noise wants a seed (an unsigned integer), not '%s'", v);
            }
            o.have_noise = 1;
        } else if (strcmp(a, "--date") == 0) {
            /* a calendar date (years 80..99 are 19yy, 00..79 20yy, as oa_nmea reads them):
             * 310299 would be written into every RMC, and a parser that checks dates refuses them all */
            static const int mdays[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
            int dd, mm, yy, digits = strlen(v) == 6;
            for (int k = 0; k < 6 && digits; k++) {
                digits = v[k] >= '0' && v[k] <= '9';
            }
            if (!digits || sscanf(v, "%2d%2d%2d", &dd, &mm, &yy) != 3 || dd < 1 || mm < 1 || mm > 12 ||
                dd > mdays[mm - 1]) {
                return oa_arg_fail("import", usage, "--date wants DDMMYY (the RMC date), not '%s'", v);
            }
            int year = yy < 80 ? 2000 + yy : 1900 + yy;
            if (mm == 2 && dd == 29 && !(year % 4 == 0 && (year % 100 != 0 || year % 400 == 0))) {
                return oa_arg_fail("import", usage, "--date %s: 29 February %d is not a date", v, year);
            }
            o.date_ddmmyy = v;
        } else if (path_option(&o, a) != NULL) {
            *path_option(&o, a) = v;
        } else if (strcmp(a, "--accel-sign") == 0 || strcmp(a, "--gyro-sign") == 0) {
            if (parse_sign(v, strcmp(a, "--accel-sign") == 0 ? &accel_sign : &gyro_sign) != 0) {
                return oa_arg_fail("import", usage, "%s is 1 or -1, not '%s'", a, v);
            }
        } else if (strcmp(a, "--units") == 0) {
            if (parse_unit(v, accel_units, accel_factors, &accel_unit) != 0) {
                return oa_arg_fail("import", usage, "--units is g, mps2 or volts, not '%s'", v);
            }
            o.volts = strcmp(v, "volts") == 0;
        } else if (strcmp(a, "--gyro-units") == 0) {
            if (parse_unit(v, gyro_units, gyro_factors, &gyro_unit) != 0) {
                return oa_arg_fail("import", usage, "--gyro-units is dps or rads, not '%s'", v);
            }
        } else if (strcmp(a, "--ref-units") == 0) {
            if (parse_unit(v, speed_units, speed_factors, &o.ref_scale) != 0) {
                return oa_arg_fail("import", usage, "--ref-units is mps or kmh, not '%s'", v);
            }
        } else if (strcmp(a, "--sensor-asf") == 0) {
            if (oa_arg_double(v, &o.sensor.asf_mps2_per_v) != 0 || o.sensor.asf_mps2_per_v < 0.1 ||
                o.sensor.asf_mps2_per_v > 100.0) {
                return oa_arg_fail("import", usage, "--sensor-asf wants m/s^2 per volt 0.1..100, not '%s'", v);
            }
        } else if (strcmp(a, "--sensor-zero-v") == 0) {
            if (oa_arg_double(v, &o.sensor.zero_v) != 0 || o.sensor.zero_v <= 0.0 || o.sensor.zero_v >= o.sensor.vref_v) {
                return oa_arg_fail("import", usage, "--sensor-zero-v wants volts inside (0, 5), not '%s'", v);
            }
        } else if (strcmp(a, "--adc-bits") == 0) {
            double bits;
            if (oa_arg_double(v, &bits) != 0 || bits != floor(bits) || bits < 8 || bits > 16) {
                return oa_arg_fail("import", usage, "--adc-bits wants 8..16 (the core's oa_accel range), not '%s'", v);
            }
            o.sensor.adc_bits = (int)bits;
        } else if (strcmp(a, "--time-offset") == 0) {
            if (oa_arg_double(v, &o.time_offset_s) != 0 || fabs(o.time_offset_s) > 86400.0 * 7) {
                return oa_arg_fail("import", usage, "--time-offset wants seconds, not '%s'", v);
            }
        } else if (strcmp(a, "--time") == 0) {
            if (strcmp(v, "utc") != 0 && strcmp(v, "relative") != 0) {
                return oa_arg_fail("import", usage, "--time is relative or utc, not '%s'", v);
            }
            o.utc_time = strcmp(v, "utc") == 0;
            have_time = 1;
        } else if (strcmp(a, "--receive-delay") == 0) {
            if (oa_arg_double(v, &o.delay_s) != 0 || o.delay_s < 0 || o.delay_s > 10) {
                return oa_arg_fail("import", usage, "--receive-delay wants seconds 0..10, not '%s'", v);
            }
            o.have_delay = 1;
        } else if (oa_arg_double(v, &o.latency_ms) != 0 || o.latency_ms < 0 || o.latency_ms > 10000) {
            return oa_arg_fail("import", usage, "--gps-latency-ms wants 0..10000, not '%s'", v);
        } else {
            o.have_latency = 1;
        }
    }
    if (o.out == NULL) {
        return oa_arg_fail("import", usage, "-o OUT is required");
    }
    if (strcmp(kind, "comma2k19") == 0) {
        if (dir == NULL) {
            return oa_arg_fail("import", usage, "comma2k19 needs the segment folder");
        }
        return import_comma(dir, o.latency_ms, o.out);
    }
    if (dir != NULL) {
        return oa_arg_fail("import", usage, "unexpected argument '%s' (nmea-csv takes options only)", dir);
    }
    if ((o.nmea == NULL) == (o.gnss_csv == NULL) || o.accel_csv == NULL) {
        return oa_arg_fail("import", usage, "nmea-csv needs --accel CSV and one of --nmea FILE or --gnss-csv CSV");
    }
    if (o.volts && accel_sign < 0) {
        return oa_arg_fail("import", usage, "--accel-sign -1 with --units volts: volts are the sensor's own output");
    }
    if (o.gnss_csv != NULL && (have_time || o.have_delay)) {
        return oa_arg_fail("import", usage, "--time and --receive-delay are for --nmea: with --gnss-csv the "
                           "solution's times are the CSVs' and each fix is sent at its time + --gps-latency-ms");
    }
    if (o.nmea != NULL && (o.have_noise || strcmp(o.gnss_cols, "lat_deg,lon_deg,height_m,vn_mps,ve_mps,vu_mps") != 0)) {
        return oa_arg_fail("import", usage, "--gps-noise and --gnss-cols are for --gnss-csv");
    }
    if (o.gnss_csv != NULL) {
        /* the receiver's velocity latency: the board's Garmin unless told (the core's default) */
        if (!o.have_latency) {
            o.latency_ms = 2000.0;
        }
        o.have_latency = 1;
    } else if (o.have_latency && !o.have_delay) {
        /* a raw NMEA file has no receive times: the lines arrive the latency after their UTC */
        o.delay_s = o.latency_ms / 1000.0;
    }
    o.accel_scale = o.volts ? 1.0 : accel_sign * accel_unit;
    o.gyro_scale = gyro_sign * gyro_unit;
    return import_nmea_csv(&o);
}
