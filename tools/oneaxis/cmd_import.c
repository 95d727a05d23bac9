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
#include "lib_npy.h"
#include "lib_sim.h"

int oa_cmd_import(int argc, char **argv);

static const char usage[] =
    "oneaxis import comma2k19 DIR [--gps-latency-ms N] -o OUT\n"
    "       oneaxis import nmea-csv --nmea FILE --accel CSV [--units volts|mps2] [--time relative|utc] "
    "[--receive-delay S] -o OUT";

#define ASF 3.92
#define RATE_HZ 10

static unsigned accel_code(double mps2)
{
    double code = floor((mps2 / ASF + 2.5) / 5.0 * 4096.0 + 0.5);
    return code < 0 ? 0u : code > 4095 ? 4095u : (unsigned)code;
}

static unsigned volts_code(double v)
{
    double code = floor(v / 5.0 * 4096.0 + 0.5);
    return code < 0 ? 0u : code > 4095 ? 4095u : (unsigned)code;
}

/* ---- a time-ordered list of output lines, merged at the end ---- */
typedef struct {
    uint64_t t_us;
    uint32_t seq; /* input order, to keep ties stable */
    char *text;   /* the record after the time stamp */
} line_t;

typedef struct {
    line_t *v;
    size_t n, cap;
} lines_t;

static void add_line(lines_t *l, uint64_t t_us, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void add_line(lines_t *l, uint64_t t_us, const char *fmt, ...)
{
    char buf[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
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
    l->v[l->n].text = strdup(buf);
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
        fprintf(stderr, "oneaxis import: cannot write '%s'\n", outpath);
        return 1;
    }
    fprintf(out, "#oneaxis-log 1\n# %s\n", header_comment);
    for (size_t i = 0; i < l->n; i++) {
        fprintf(out, "%llu %s\n", (unsigned long long)l->v[i].t_us, l->v[i].text);
        free(l->v[i].text);
    }
    free(l->v);
    int bad = ferror(out);
    if (out != stdout) {
        bad |= fclose(out) != 0;
    }
    if (bad) {
        fprintf(stderr, "oneaxis import: write error on '%s'\n", outpath);
        return 1;
    }
    return 0;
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

static int import_comma(const char *dir, double latency_ms, const char *outpath)
{
    char pl[1024];
    snprintf(pl, sizeof pl, "%s/processed_log", dir);
    oa_npy_t at, av, gt, gv, ct, cv;
    if (load_stream(pl, "IMU/accelerometer", &at, &av) != 0) {
        return 1;
    }
    if (load_stream(pl, "GNSS/live_gnss_ublox", &gt, &gv) != 0) {
        return 1;
    }
    if (load_stream(pl, "CAN/speed", &ct, &cv) != 0) {
        return 1;
    }
    if (av.cols < 1 || gv.cols < 6 || at.rows < 20 || gt.rows < 20) {
        fprintf(stderr, "oneaxis import: %s: unexpected array shapes\n", pl);
        return 1;
    }
    lines_t l = {0};
    double t0 = at.data[0] < gt.data[0] ? at.data[0] : gt.data[0];
    add_line(&l, 0, "M source comma2k19 %s", dir);
    add_line(&l, 0, "M sample_rate_hz %d", RATE_HZ);
    add_line(&l, 0, "M gps_latency_ms %.0f", latency_ms);
    add_line(&l, 0, "M accel adc_bits=12 vref_v=5 zero_g_v=2.5 asf=3.92 (forward axis, 104 Hz averaged to 10 Hz)");
    add_line(&l, 0, "M reference CAN speed (processed_log/CAN/speed)");
    /* accelerometer: the mean of each 0.1 s bin, stamped at the bin's end (when the board's
     * averaging ADC would deliver it) */
    size_t j = 0;
    uint32_t index = 0;
    double t_end = at.data[at.rows - 1] - t0;
    /* bin edges by multiplication, not by summing 0.1: no drift over a long log */
    for (uint32_t k = 0; (k + 1) * 0.1 <= t_end + 1e-9; k++) {
        double bin = k * 0.1;
        double sum = 0;
        int n = 0;
        while (j < at.rows && at.data[j] - t0 < bin + 0.1 - 1e-9) {
            if (at.data[j] - t0 >= bin - 1e-9) {
                sum += av.data[j * av.cols + 0];
                n++;
            }
            j++;
        }
        if (n == 0) {
            continue; /* a gap in the IMU stream stays a gap: the core sees a missing index */
        }
        add_line(&l, (uint64_t)llround((bin + 0.1) * 1e6), "A %u %u", (unsigned)index, accel_code(sum / n));
        index = (uint32_t)llround((bin + 0.1) * RATE_HZ);
    }
    /* GNSS: one fix per UTC second (u-blox at 10 Hz; keep the one on the second) */
    long long last_sec = -1;
    unsigned epochs = 0;
    for (size_t i = 0; i < gt.rows; i++) {
        const double *g = &gv.data[i * gv.cols];
        double utc_ms = g[3];
        long long sec = (long long)llround(utc_ms / 1000.0);
        if (fabs(utc_ms - (double)sec * 1000.0) > 50.0 || sec == last_sec) {
            continue;
        }
        last_sec = sec;
        time_t tt = (time_t)sec;
        struct tm tm;
        gmtime_r(&tt, &tm);
        char lat[24], lon[24], s[160];
        fmt_latlon(lat, sizeof lat, g[0], 0);
        fmt_latlon(lon, sizeof lon, g[1], 1);
        double speed = g[2], bearing = g[5] * 3.14159265358979323846 / 180.0;
        uint64_t t_us = (uint64_t)llround((gt.data[i] - t0) * 1e6);
        snprintf(s, sizeof s, "$GPGGA,%02d%02d%02d.00,%s,%s,1,10,0.9,%.1f,M,-32.0,M,,", tm.tm_hour, tm.tm_min,
                 tm.tm_sec, lat, lon, g[4]);
        oa_sim_nmea_finish(s, sizeof s);
        add_line(&l, t_us, "N %s", s);
        snprintf(s, sizeof s, "$GPRMC,%02d%02d%02d.00,A,%s,%s,%.2f,%.1f,%02d%02d%02d,,,A", tm.tm_hour, tm.tm_min,
                 tm.tm_sec, lat, lon, speed / 0.514444, fmod(g[5] + 360.0, 360.0), tm.tm_mday, tm.tm_mon + 1,
                 tm.tm_year % 100);
        oa_sim_nmea_finish(s, sizeof s);
        add_line(&l, t_us + 2000u, "N %s", s);
        /* Garmin-style east/north/up velocity from speed and bearing (no vertical: 0.0) */
        snprintf(s, sizeof s, "$PGRMV,%.2f,%.2f,0.00", speed * sin(bearing), speed * cos(bearing));
        oa_sim_nmea_finish(s, sizeof s);
        add_line(&l, t_us + 4000u, "N %s", s);
        epochs++;
    }
    for (size_t i = 0; i < ct.rows; i++) {
        double t = ct.data[i] - t0;
        if (t >= 0) {
            add_line(&l, (uint64_t)llround(t * 1e6), "R %.4f", cv.data[i * cv.cols]);
        }
    }
    fprintf(stderr, "oneaxis import: %u samples (10 Hz from %zu IMU rows), %u GPS epochs, %zu CAN speeds\n", index,
            at.rows, epochs, ct.rows);
    oa_npy_free(&at), oa_npy_free(&av), oa_npy_free(&gt), oa_npy_free(&gv), oa_npy_free(&ct), oa_npy_free(&cv);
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
    int hh, mm;
    double ss;
    if (sscanf(f, "%2d%2d%lf", &hh, &mm, &ss) != 3 || hh > 23 || mm > 59 || ss >= 61.0) {
        return -1;
    }
    *utc_s = hh * 3600.0 + mm * 60.0 + ss;
    return 0;
}

static int import_nmea_csv(const char *nmea, const char *csv, int volts, int utc_time, double delay_s,
                           const char *outpath)
{
    FILE *fn = fopen(nmea, "r");
    if (fn == NULL) {
        fprintf(stderr, "oneaxis import: %s: %s\nusage: %s\n", nmea, strerror(errno), usage);
        return 1;
    }
    FILE *fc = fopen(csv, "r");
    if (fc == NULL) {
        fprintf(stderr, "oneaxis import: %s: %s\nusage: %s\n", csv, strerror(errno), usage);
        fclose(fn);
        return 1;
    }
    /* accelerometer rows */
    double *ct = NULL, *cv = NULL;
    size_t n = 0, cap = 0, lineno = 0;
    char buf[512];
    unsigned skipped_csv = 0;
    while (fgets(buf, sizeof buf, fc)) {
        double t, v;
        lineno++;
        if (sscanf(buf, "%lf%*[,; \t]%lf", &t, &v) != 2 || !isfinite(t) || !isfinite(v)) {
            if (lineno > 1 || (buf[0] >= '0' && buf[0] <= '9')) {
                skipped_csv++; /* a header line is expected; anything else is counted */
            }
            continue;
        }
        if (n > 0 && t <= ct[n - 1]) {
            fprintf(stderr, "oneaxis import: %s:%zu: time %.6f does not increase\n", csv, lineno, t);
            fclose(fn), fclose(fc);
            return 1;
        }
        if (n == cap) {
            cap = cap ? cap * 2 : 4096;
            ct = realloc(ct, cap * sizeof *ct);
            cv = realloc(cv, cap * sizeof *cv);
            if (ct == NULL || cv == NULL) {
                fprintf(stderr, "oneaxis import: out of memory\n");
                exit(1);
            }
        }
        ct[n] = t;
        cv[n] = v;
        n++;
    }
    fclose(fc);
    if (n < 2) {
        fprintf(stderr, "oneaxis import: %s: fewer than two 'time,value' rows\n", csv);
        fclose(fn);
        return 1;
    }
    lines_t l = {0};
    /* NMEA: each line at its epoch's UTC plus the receive delay, 1 ms apart within it */
    double utc0 = NAN, epoch_utc = NAN, prev_utc = NAN, day = 0;
    unsigned within = 0, skipped_nmea = 0, kept = 0, raw_lines = 0;
    lineno = 0;
    while (fgets(buf, sizeof buf, fn)) {
        lineno++;
        buf[strcspn(buf, "\r\n")] = '\0';
        if (buf[0] != '$') {
            if (buf[0] != '\0' && buf[0] != '#') {
                skipped_nmea++;
            }
            continue;
        }
        int printable = 1;
        for (const char *p = buf; *p; p++) {
            printable &= (unsigned char)*p >= 0x20 && (unsigned char)*p <= 0x7e;
        }
        double u;
        if (nmea_utc(buf, &u) == 0) {
            if (!isnan(prev_utc) && u + day < prev_utc - 43200.0) {
                day += 86400.0; /* midnight */
            }
            u += day;
            if (isnan(utc0)) {
                utc0 = u;
            }
            if (u != epoch_utc) {
                within = 0;
            }
            epoch_utc = prev_utc = u;
        }
        if (isnan(epoch_utc)) {
            skipped_nmea++; /* before the first time-stamped sentence */
            continue;
        }
        double t_csv = utc_time ? epoch_utc : epoch_utc - utc0;
        double t = t_csv - ct[0] + delay_s + 0.001 * within++;
        if (t < 0) {
            skipped_nmea++;
            continue;
        }
        if (printable) {
            add_line(&l, (uint64_t)llround(t * 1e6), "N %s", buf);
        } else {
            /* binary noise in a line: kept as the raw bytes it was (U record), so the core's
             * line reader meets it as the board's would */
            char hex[2 * 110 + 1];
            size_t n = strlen(buf), k = 0;
            for (size_t b = 0; b < n && b < 108; b++) {
                k += (size_t)snprintf(hex + k, sizeof hex - k, "%02x", (unsigned char)buf[b]);
            }
            snprintf(hex + k, sizeof hex - k, "0d0a");
            add_line(&l, (uint64_t)llround(t * 1e6), "U %s", hex);
            raw_lines++;
        }
        kept++;
    }
    fclose(fn);
    /* accelerometer: the mean of each 0.1 s bin, or the interpolated value if a bin is empty */
    size_t j = 0;
    uint32_t index = 0;
    for (; ct[0] + (index + 1) * 0.1 <= ct[n - 1] + 1e-9; index++) {
        double bin = ct[0] + index * 0.1;
        double sum = 0;
        int cnt = 0;
        while (j < n && ct[j] < bin + 0.1 - 1e-9) {
            if (ct[j] >= bin - 1e-9) {
                sum += cv[j];
                cnt++;
            }
            j++;
        }
        double v;
        if (cnt > 0) {
            v = sum / cnt;
        } else {
            double mid = bin + 0.05;
            size_t k = j > 0 ? j - 1 : 0;
            size_t k2 = k + 1 < n ? k + 1 : k;
            v = ct[k2] == ct[k] ? cv[k] : cv[k] + (cv[k2] - cv[k]) * (mid - ct[k]) / (ct[k2] - ct[k]);
        }
        add_line(&l, (uint64_t)llround((bin - ct[0] + 0.1) * 1e6), "A %u %u", (unsigned)index,
                 volts ? volts_code(v) : accel_code(v));
    }
    char hdr[256];
    snprintf(hdr, sizeof hdr, "imported by oneaxis import nmea-csv: %u NMEA lines, %u samples", kept, index);
    fprintf(stderr,
            "oneaxis import: %u NMEA lines (%u of them as raw U bytes: not printable; %u skipped), %u samples from "
            "%zu CSV rows (%u skipped)\n",
            kept, raw_lines, skipped_nmea, index, n, skipped_csv);
    free(ct);
    free(cv);
    if (kept == 0) {
        fprintf(stderr, "oneaxis import: %s: no time-stamped NMEA sentence (GGA, RMC or GLL)\n", nmea);
        return 1;
    }
    return write_lines(&l, hdr, outpath);
}

int oa_cmd_import(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        if (argc < 2) {
            return oa_arg_fail("import", usage, "which importer: comma2k19 or nmea-csv");
        }
        printf("usage: %s\n", usage);
        return 0;
    }
    const char *kind = argv[1], *out = NULL, *dir = NULL, *nmea = NULL, *csv = NULL, *v;
    double latency_ms = 150.0, delay_s = 2.0;
    int volts = 0, utc_time = 0;
    if (strcmp(kind, "comma2k19") != 0 && strcmp(kind, "nmea-csv") != 0) {
        return oa_arg_fail("import", usage, "unknown importer '%s' (comma2k19 or nmea-csv)", kind);
    }
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-o") == 0 || strcmp(a, "--nmea") == 0 || strcmp(a, "--accel") == 0 ||
            strcmp(a, "--units") == 0 || strcmp(a, "--time") == 0 || strcmp(a, "--receive-delay") == 0 ||
            strcmp(a, "--gps-latency-ms") == 0) {
            if ((v = oa_arg_value(argc, argv, &i, "import", usage)) == NULL) {
                return 2;
            }
            if (strcmp(a, "-o") == 0) {
                out = v;
            } else if (strcmp(a, "--nmea") == 0) {
                nmea = v;
            } else if (strcmp(a, "--accel") == 0) {
                csv = v;
            } else if (strcmp(a, "--units") == 0) {
                if (strcmp(v, "volts") != 0 && strcmp(v, "mps2") != 0) {
                    return oa_arg_fail("import", usage, "--units is volts or mps2, not '%s'", v);
                }
                volts = strcmp(v, "volts") == 0;
            } else if (strcmp(a, "--time") == 0) {
                if (strcmp(v, "utc") != 0 && strcmp(v, "relative") != 0) {
                    return oa_arg_fail("import", usage, "--time is relative or utc, not '%s'", v);
                }
                utc_time = strcmp(v, "utc") == 0;
            } else if (strcmp(a, "--receive-delay") == 0) {
                if (oa_arg_double(v, &delay_s) != 0 || delay_s < 0 || delay_s > 10) {
                    return oa_arg_fail("import", usage, "--receive-delay wants seconds 0..10, not '%s'", v);
                }
            } else if (oa_arg_double(v, &latency_ms) != 0 || latency_ms < 0 || latency_ms > 10000) {
                return oa_arg_fail("import", usage, "--gps-latency-ms wants 0..10000, not '%s'", v);
            }
        } else if (a[0] == '-') {
            return oa_arg_fail("import", usage, "unknown option '%s'", a);
        } else if (dir == NULL) {
            dir = a;
        } else {
            return oa_arg_fail("import", usage, "unexpected argument '%s'", a);
        }
    }
    if (out == NULL) {
        return oa_arg_fail("import", usage, "-o OUT is required");
    }
    if (strcmp(kind, "comma2k19") == 0) {
        if (dir == NULL) {
            return oa_arg_fail("import", usage, "comma2k19 needs the segment folder");
        }
        return import_comma(dir, latency_ms, out);
    }
    if (nmea == NULL || csv == NULL) {
        return oa_arg_fail("import", usage, "nmea-csv needs --nmea FILE and --accel CSV");
    }
    return import_nmea_csv(nmea, csv, volts, utc_time, delay_s, out);
}
