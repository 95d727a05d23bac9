/*
 * lib_fault.c - fault injection on a oneaxis log. The log is read whole (a one-hour drive is
 * a few MB), each fault is one pass that builds a new record list, and the result is an
 * ordinary version-1 log: faults the receiver makes stay NMEA (N records, re-checksummed),
 * faults the UART makes become raw bytes (U records), faults the ADC makes change A records.
 * The log is read by the one reader (hal/replay/oa_replay_log, strict, comments kept) and every
 * new line is made by the one writer (lib_log / oa_record); untouched records and comments
 * pass through as read.
 */
#define _POSIX_C_SOURCE 200809L /* open_memstream, strdup */

#include "lib_fault.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lib_log.h"
#include "oa_checksum.h"
#include "oa_replay_log.h"

#define FAULT_UART_BYTES_PER_S 480.0 /* 4800 baud, 8N1: what --seconds means for an overrun */
#define FAULT_SPIKE_MPS 20.0
#define FAULT_KNOTS_PER_MPS (3600.0 / 1852.0)
#define FAULT_RESET_NOFIX_S 10.0     /* receiver-reset: seconds of sentences without a fix */
#define FAULT_CORRUPT_RATE 0.01
#define FAULT_DROP_LF_RATE 0.1
#define FAULT_U_MAX 256              /* bytes in one U record (docs/log-format.md) */

typedef struct {
    uint64_t t_us;
    char type;   /* record type letter, or 0 for a comment / header line kept verbatim */
    char *line;  /* the whole line without its LF: as read, or as lib_log wrote it */
    char *body;  /* into line: the fields after "<t_us> <type> " (the whole line for type 0) */
} fault_rec_t;

struct oa_fault_log {
    fault_rec_t *recs;
    size_t n, cap;
    unsigned adc_bits;
};

static const char *const kind_names[OA_FAULT_KIND_COUNT] = {
    "outage", "fix-lost", "corrupt", "drop-lf", "overrun", "adc-gap", "adc-dup",
    "adc-rail", "spike", "time-back", "midnight", "receiver-reset"};

const char *oa_fault_kind_name(oa_fault_kind_t kind)
{
    return (unsigned)kind < OA_FAULT_KIND_COUNT ? kind_names[kind] : NULL;
}

int oa_fault_parse(const char *spec, oa_fault_t *out)
{
    char name[32];
    const char *colon = strchr(spec, ':');
    size_t len = colon != NULL ? (size_t)(colon - spec) : strlen(spec);
    if (len == 0 || len >= sizeof name) {
        return -1;
    }
    memcpy(name, spec, len);
    name[len] = '\0';
    out->at_s = -1.0;
    out->seconds = -1.0;
    int found = -1;
    for (int k = 0; k < OA_FAULT_KIND_COUNT; k++) {
        if (strcmp(name, kind_names[k]) == 0) {
            found = k;
        }
    }
    if (found < 0) {
        return -1;
    }
    out->kind = (oa_fault_kind_t)found;
    if (colon != NULL) {
        char *end;
        out->at_s = strtod(colon + 1, &end);
        if (end == colon + 1 || !isfinite(out->at_s) || out->at_s < 0.0) {
            return -1;
        }
        if (*end == ':') {
            const char *s = end + 1;
            out->seconds = strtod(s, &end);
            if (end == s || !isfinite(out->seconds) || out->seconds <= 0.0) {
                return -1;
            }
        }
        if (*end != '\0') {
            return -1;
        }
    }
    return 0;
}

void oa_fault_resolve(oa_fault_t *f, double log_s)
{
    static const double default_seconds[OA_FAULT_KIND_COUNT] = {
        30.0, 30.0, 0.0, 30.0, 0.2, 2.0, 2.0, 5.0, 1.0, 10.0, 0.0, 5.0};
    if (f->at_s < 0.0) {
        f->at_s = f->kind == OA_FAULT_CORRUPT ? 0.0 : f->kind == OA_FAULT_MIDNIGHT ? log_s / 2.0 : 60.0;
    }
    if (f->seconds < 0.0) {
        f->seconds = f->kind == OA_FAULT_CORRUPT ? log_s + 1.0 : default_seconds[f->kind];
    }
}

/* ---- the record list ---- */

/* Keep a line (len bytes, no LF) of this type and time; its body is what follows the
 * "<t_us> <type> " prefix (nothing for a record without fields, the line for a comment). */
static int push(oa_fault_log_t *log, uint64_t t_us, char type, const char *line, size_t len)
{
    if (log->n == log->cap) {
        size_t cap = log->cap ? log->cap * 2 : 4096;
        fault_rec_t *r = realloc(log->recs, cap * sizeof *r);
        if (r == NULL) {
            return -1;
        }
        log->recs = r;
        log->cap = cap;
    }
    char *copy = malloc(len + 1);
    if (copy == NULL) {
        return -1;
    }
    memcpy(copy, line, len);
    copy[len] = '\0';
    size_t body = 0;
    if (type != 0) {
        const char *sp = memchr(copy, ' ', len);             /* after the time stamp */
        body = sp != NULL ? (size_t)(sp - copy) + 2u : len; /* past the type letter */
        body = body < len ? body + 1u : len;                 /* past its space, if fields follow */
    }
    log->recs[log->n].t_us = t_us;
    log->recs[log->n].type = type;
    log->recs[log->n].line = copy;
    log->recs[log->n].body = copy + body;
    log->n++;
    return 0;
}

/* Keep a line lib_log wrote (len bytes with its LF; 0: refused, an internal error). */
static int push_new(oa_fault_log_t *log, uint64_t t_us, char type, const char *line, size_t len)
{
    if (len == 0) {
        fprintf(stderr, "oneaxis fault: internal error: a record outside the log format (docs/log-format.md) at "
                        "%llu us\n", (unsigned long long)t_us);
        return -1;
    }
    return push(log, t_us, type, line, len - 1u);
}

void oa_fault_log_free(oa_fault_log_t *log)
{
    if (log == NULL) {
        return;
    }
    for (size_t i = 0; i < log->n; i++) {
        free(log->recs[i].line);
    }
    free(log->recs);
    free(log);
}

oa_fault_log_t *oa_fault_log_parse(const char *text, size_t len, const char *name)
{
    oa_fault_log_t *log = calloc(1, sizeof *log);
    if (log == NULL) {
        return NULL;
    }
    log->adc_bits = 12;
    oa_replay_log_t in;
    if (oa_replay_log_open_mem(&in, name, text, len, 0) != 0) {
        fprintf(stderr, "%s\n", in.error);
        oa_fault_log_free(log);
        return NULL;
    }
    in.keep_comments = 1;
    char head[OA_LOG_LINE_MAX];
    size_t hl = oa_log_header(head, NULL);
    int rc = push_new(log, 0, 0, head, hl);
    oa_replay_rec_t rec;
    while (rc == 0 && (rc = oa_replay_log_next(&in, &rec)) == 1) {
        if (rec.type == OA_REC_META && rec.text_len == 5 && memcmp(rec.text, "accel", 5) == 0 &&
            strncmp(rec.value, "adc_bits=", 9) == 0) {
            unsigned bits = (unsigned)strtoul(rec.value + 9, NULL, 10);
            if (bits >= 8 && bits <= 16) {
                log->adc_bits = bits;
            }
        }
        const char type = rec.type == OA_REC_COMMENT ? 0 : (char)rec.type;
        rc = push(log, rec.t_us, type, rec.record, rec.record_len) == 0 ? 0 : -2;
    }
    if (rc == -1) {
        fprintf(stderr, "%s\n", in.error); /* the reader's: file, line and reason */
    } else if (rc == -2) {
        fprintf(stderr, "%s: out of memory\n", name);
    }
    oa_replay_log_close(&in);
    if (rc != 0) {
        oa_fault_log_free(log);
        return NULL;
    }
    return log;
}

oa_fault_log_t *oa_fault_log_read(FILE *in, const char *name)
{
    size_t cap = 1 << 20, len = 0;
    char *buf = malloc(cap);
    if (buf == NULL) {
        return NULL;
    }
    size_t got;
    while ((got = fread(buf + len, 1, cap - len, in)) > 0) {
        len += got;
        if (len == cap) {
            char *bigger = realloc(buf, cap * 2);
            if (bigger == NULL) {
                free(buf);
                return NULL;
            }
            buf = bigger;
            cap *= 2;
        }
    }
    if (ferror(in)) {
        fprintf(stderr, "%s: read error\n", name);
        free(buf);
        return NULL;
    }
    oa_fault_log_t *log = oa_fault_log_parse(buf, len, name);
    free(buf);
    return log;
}

double oa_fault_log_seconds(const oa_fault_log_t *log)
{
    return log->n ? (double)log->recs[log->n - 1].t_us / 1e6 : 0.0;
}

static void write_rec(FILE *out, const fault_rec_t *r)
{
    fputs(r->line, out);
    fputc('\n', out);
}

int oa_fault_log_write(const oa_fault_log_t *log, FILE *out, oa_fault_stats_t *stats)
{
    for (size_t i = 0; i < log->n; i++) {
        write_rec(out, &log->recs[i]);
    }
    if (stats != NULL) {
        stats->records_out = log->n;
    }
    return ferror(out) ? -1 : 0;
}

char *oa_fault_log_text(const oa_fault_log_t *log, size_t *len)
{
    char *buf = NULL;
    size_t size = 0;
    FILE *mem = open_memstream(&buf, &size);
    if (mem == NULL) {
        return NULL;
    }
    for (size_t i = 0; i < log->n; i++) {
        write_rec(mem, &log->recs[i]);
    }
    if (fclose(mem) != 0) {
        free(buf);
        return NULL;
    }
    *len = size;
    return buf;
}

/* ---- NMEA helpers ---- */

static uint64_t rng_next(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull); /* splitmix64 */
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double rng_unit(uint64_t *state)
{
    return (double)(rng_next(state) >> 11) / 9007199254740992.0;
}

/* Sentence type after the talker ("GGA" for "$GPGGA,..."), matched on 3 letters. */
static int sentence_is(const char *s, const char *type3)
{
    if (s[0] != '$') {
        return 0;
    }
    if (strncmp(s + 1, "PGRMV", 5) == 0) {
        return strcmp(type3, "RMV") == 0;
    }
    /* a standard sentence: two talker letters, then the type; 'P' starts a proprietary address
     * (Garmin's $PGRMC is its configuration, not an RMC) */
    return s[1] != 'P' && strlen(s) > 6 && strncmp(s + 3, type3, 3) == 0 && s[6] == ',';
}

/* Split "$....*hh" into at most max fields (the '$' part is field 0); returns the count. */
static int split_fields(const char *s, char fields[][32], int max)
{
    const char *star = strchr(s, '*');
    size_t end = star != NULL ? (size_t)(star - s) : strlen(s);
    int n = 0;
    size_t start = 1;
    for (size_t i = 1; i <= end && n < max; i++) {
        if (i == end || s[i] == ',') {
            size_t l = i - start < 31 ? i - start : 31;
            memcpy(fields[n], s + start, l);
            fields[n][l] = '\0';
            n++;
            start = i + 1;
        }
    }
    return n;
}

/* "$" + fields joined by commas + "*hh" with a fresh checksum; points *body at the new text. */
static void join_fields(char **body, char fields[][32], int n)
{
    char out[200];
    size_t len = 0;
    out[len++] = '$';
    for (int i = 0; i < n; i++) {
        size_t l = strlen(fields[i]);
        if (len + l + 5 >= sizeof out) {
            break;
        }
        if (i > 0) {
            out[len++] = ',';
        }
        memcpy(out + len, fields[i], l);
        len += l;
    }
    (void)oa_checksum_finish(out, len, sizeof out, false); /* room for it was kept above */
    char *copy = strdup(out);
    if (copy != NULL) {
        *body = copy; /* the caller frees the original with the old list */
    }
}

#define MAX_FIELDS 24

/* GGA quality 0, RMC status V. Returns 1 if the sentence changed. */
static int make_no_fix(char **body)
{
    char f[MAX_FIELDS][32];
    int n = split_fields(*body, f, MAX_FIELDS);
    if (sentence_is(*body, "GGA") && n > 6) {
        strcpy(f[6], "0");
    } else if (sentence_is(*body, "RMC") && n > 2) {
        strcpy(f[2], "V");
    } else {
        return 0;
    }
    join_fields(body, f, n);
    return 1;
}

/* +20 m/s horizontal: PGRMV east/north scaled, RMC knots raised. Returns 1 if changed. */
static int make_spike(char **body)
{
    char f[MAX_FIELDS][32];
    int n = split_fields(*body, f, MAX_FIELDS);
    if (sentence_is(*body, "RMV") && n > 3) {
        double e = atof(f[1]), no = atof(f[2]);
        double h = sqrt(e * e + no * no);
        if (h > 0.1) {
            e *= (h + FAULT_SPIKE_MPS) / h;
            no *= (h + FAULT_SPIKE_MPS) / h;
        } else {
            no += FAULT_SPIKE_MPS;
        }
        snprintf(f[1], sizeof f[1], "%.1f", e);
        snprintf(f[2], sizeof f[2], "%.1f", no);
    } else if (sentence_is(*body, "RMC") && n > 7) {
        snprintf(f[7], sizeof f[7], "%05.1f", atof(f[7]) + FAULT_SPIKE_MPS * FAULT_KNOTS_PER_MPS);
    } else {
        return 0;
    }
    join_fields(body, f, n);
    return 1;
}

/* UTC second of day of a GGA or RMC sentence, or -1. */
static long sentence_utc_s(const char *body)
{
    if (!sentence_is(body, "GGA") && !sentence_is(body, "RMC")) {
        return -1;
    }
    char f[3][32];
    if (split_fields(body, f, 3) < 2 || strlen(f[1]) < 6) {
        return -1;
    }
    const char *u = f[1];
    for (int i = 0; i < 6; i++) {
        if (u[i] < '0' || u[i] > '9') {
            return -1;
        }
    }
    return ((u[0] - '0') * 10 + (u[1] - '0')) * 3600L + ((u[2] - '0') * 10 + (u[3] - '0')) * 60L +
           (u[4] - '0') * 10 + (u[5] - '0');
}

static void date_plus_days(char *ddmmyy, int days)
{
    static const int mdays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (strlen(ddmmyy) != 6) {
        return;
    }
    int d = (ddmmyy[0] - '0') * 10 + (ddmmyy[1] - '0');
    int m = (ddmmyy[2] - '0') * 10 + (ddmmyy[3] - '0');
    int y = (ddmmyy[4] - '0') * 10 + (ddmmyy[5] - '0');
    if (m < 1 || m > 12) {
        return;
    }
    for (; days > 0; days--) {
        int ml = mdays[m - 1] + (m == 2 && y % 4 == 0);
        if (++d > ml) {
            d = 1;
            if (++m > 12) {
                m = 1;
                y = (y + 1) % 100;
            }
        }
    }
    for (; days < 0; days++) {
        if (--d < 1) {
            if (--m < 1) {
                m = 12;
                y = (y + 99) % 100;
            }
            d = mdays[m - 1] + (m == 2 && y % 4 == 0);
        }
    }
    char out[16];
    snprintf(out, sizeof out, "%02d%02d%02d", d % 100, m % 100, y % 100);
    memcpy(ddmmyy, out, 7);
}

/* UTC of a GGA/RMC moved by delta_s (the RMC date follows across midnight). */
static int shift_utc(char **body, long delta_s)
{
    long u = sentence_utc_s(*body);
    if (u < 0) {
        return 0;
    }
    char f[MAX_FIELDS][32];
    int n = split_fields(*body, f, MAX_FIELDS);
    long v = u + delta_s;
    int days = 0;
    while (v >= 86400) {
        v -= 86400;
        days++;
    }
    while (v < 0) {
        v += 86400;
        days--;
    }
    char frac[8];
    snprintf(frac, sizeof frac, "%.7s", f[1] + 6); /* keep any ".ss" */
    snprintf(f[1], sizeof f[1], "%02ld%02ld%02ld%s", v / 3600 % 100, v / 60 % 60, v % 60, frac);
    if (days != 0 && sentence_is(*body, "RMC") && n > 9) {
        date_plus_days(f[9], days);
    }
    join_fields(body, f, n);
    return 1;
}

/* A NMEA record's bytes on the wire (line + CR LF). */
static size_t wire_bytes(const fault_rec_t *r, unsigned char *out, size_t cap)
{
    size_t len = 0;
    if (r->type == 'N') {
        for (const char *p = r->body; *p && len + 2 < cap; p++) {
            out[len++] = (unsigned char)*p;
        }
        out[len++] = '\r';
        out[len++] = '\n';
    } else if (r->type == 'U') {
        for (const char *p = r->body; p[0] && p[1] && len < cap; p += 2) {
            char hex[3] = {p[0], p[1], 0};
            out[len++] = (unsigned char)strtoul(hex, NULL, 16);
        }
    }
    return len;
}

static int push_u(oa_fault_log_t *log, uint64_t t_us, const unsigned char *bytes, size_t len)
{
    while (len > 0) {
        size_t chunk = len < FAULT_U_MAX ? len : FAULT_U_MAX;
        char line[OA_LOG_LINE_MAX];
        if (push_new(log, t_us, 'U', line, oa_log_uart(line, t_us, bytes, chunk, OA_RECORD_HEX_UPPER)) != 0) {
            return -1;
        }
        bytes += chunk;
        len -= chunk;
    }
    return 0;
}

/* ---- the faults ---- */

static int in_window(uint64_t t_us, double from_s, double seconds)
{
    double t = (double)t_us / 1e6;
    return t >= from_s && t < from_s + seconds;
}

/* The stamp of the first GGA/RMC record at or after at_s (the epoch a one-epoch fault hits). */
static double first_epoch_at(const oa_fault_log_t *log, double at_s, long *utc_s)
{
    for (size_t i = 0; i < log->n; i++) {
        const fault_rec_t *r = &log->recs[i];
        if (r->type == 'N' && (double)r->t_us / 1e6 >= at_s && sentence_utc_s(r->body) >= 0) {
            if (utc_s != NULL) {
                *utc_s = sentence_utc_s(r->body);
            }
            return (double)r->t_us / 1e6;
        }
    }
    return -1.0;
}

void oa_fault_apply(oa_fault_log_t *log, const oa_fault_t *fault_in, uint64_t seed, oa_fault_stats_t *stats)
{
    oa_fault_t f = *fault_in;
    oa_fault_resolve(&f, oa_fault_log_seconds(log));
    uint64_t rng = seed ^ ((uint64_t)f.kind << 56);
    oa_fault_log_t next = {0};
    next.adc_bits = log->adc_bits;
    const uint16_t rail = (uint16_t)((1u << log->adc_bits) - 1u);
    long midnight_delta = 0;
    double epoch_s = -1.0;
    if (f.kind == OA_FAULT_MIDNIGHT) {
        long u = -1;
        epoch_s = first_epoch_at(log, f.at_s, &u);
        midnight_delta = u > 0 ? 86400 - u : 0;
    } else if (f.kind == OA_FAULT_SPIKE) {
        epoch_s = first_epoch_at(log, f.at_s, NULL);
    }
    uint64_t overrun_left = (uint64_t)llround(f.seconds * FAULT_UART_BYTES_PER_S);
    int overrun_started = 0;
    int outage_noted = 0;

    for (size_t i = 0; i < log->n; i++) {
        fault_rec_t r = log->recs[i];
        const int uart = r.type == 'N' || r.type == 'U';
        /* the outage interval goes into the log as metadata, for the replay's outage figures */
        if (!outage_noted && r.type != 0 &&
            (f.kind == OA_FAULT_OUTAGE || f.kind == OA_FAULT_FIX_LOST || f.kind == OA_FAULT_RECEIVER_RESET)) {
            double to = f.at_s + f.seconds + (f.kind == OA_FAULT_RECEIVER_RESET ? FAULT_RESET_NOFIX_S : 0.0);
            char meta[OA_LOG_LINE_MAX];
            push_new(&next, r.t_us, 'M', meta,
                     oa_log_meta(meta, r.t_us, "outage %llu %llu", (unsigned long long)llround(f.at_s * 1e6),
                                 (unsigned long long)llround(to * 1e6)));
            outage_noted = 1;
        }
        int keep = 1;
        switch (f.kind) {
        case OA_FAULT_OUTAGE:
            keep = !(uart && in_window(r.t_us, f.at_s, f.seconds));
            stats->nmea_dropped += !keep;
            break;
        case OA_FAULT_RECEIVER_RESET:
            if (uart && in_window(r.t_us, f.at_s, f.seconds)) {
                keep = 0;
                stats->nmea_dropped++;
            } else if (r.type == 'N' && in_window(r.t_us, f.at_s + f.seconds, FAULT_RESET_NOFIX_S)) {
                stats->nmea_rewritten += (uint64_t)make_no_fix(&r.body);
            }
            break;
        case OA_FAULT_FIX_LOST:
            if (r.type == 'N' && in_window(r.t_us, f.at_s, f.seconds)) {
                stats->nmea_rewritten += (uint64_t)make_no_fix(&r.body);
            }
            break;
        case OA_FAULT_SPIKE:
            if (r.type == 'N' && epoch_s >= 0.0 && in_window(r.t_us, epoch_s, 1.0)) {
                stats->nmea_rewritten += (uint64_t)make_spike(&r.body);
            }
            break;
        case OA_FAULT_TIME_BACK:
            if (r.type == 'N' && (double)r.t_us / 1e6 >= f.at_s) {
                stats->nmea_rewritten += (uint64_t)shift_utc(&r.body, -lround(f.seconds));
            }
            break;
        case OA_FAULT_MIDNIGHT:
            if (r.type == 'N' && midnight_delta != 0) {
                stats->nmea_rewritten += (uint64_t)shift_utc(&r.body, midnight_delta);
            }
            break;
        case OA_FAULT_CORRUPT:
        case OA_FAULT_DROP_LF:
        case OA_FAULT_OVERRUN:
            /* an overrun's --seconds is the burst length in bytes at 4800 baud, not a window */
            if (uart && (f.kind == OA_FAULT_OVERRUN ? (double)r.t_us / 1e6 >= f.at_s && overrun_left > 0
                                                    : in_window(r.t_us, f.at_s, f.seconds))) {
                unsigned char bytes[FAULT_U_MAX + 4];
                unsigned char kept[FAULT_U_MAX + 4];
                size_t n = wire_bytes(&r, bytes, sizeof bytes), k = 0;
                int lose_lf = f.kind == OA_FAULT_DROP_LF && rng_unit(&rng) < FAULT_DROP_LF_RATE;
                for (size_t b = 0; b < n; b++) {
                    unsigned char c = bytes[b];
                    if (f.kind == OA_FAULT_CORRUPT && rng_unit(&rng) < FAULT_CORRUPT_RATE) {
                        c ^= (unsigned char)(1u + rng_next(&rng) % 255u);
                        stats->uart_bytes_hit++;
                    } else if (lose_lf && (c == '\r' || c == '\n')) {
                        stats->uart_bytes_hit++;
                        continue;
                    } else if (f.kind == OA_FAULT_OVERRUN && overrun_left > 0 && (overrun_started || b >= 7)) {
                        /* the burst starts a few bytes into its first line: a torn line, not a
                         * clean gap between lines */
                        overrun_started = 1;
                        overrun_left--;
                        stats->uart_bytes_hit++;
                        continue;
                    }
                    kept[k++] = c;
                }
                if (k != n || f.kind == OA_FAULT_CORRUPT) {
                    keep = 0;
                    if (k == n && r.type == 'N' && memcmp(bytes, kept, n) == 0) {
                        keep = 1; /* untouched: stays a readable N record */
                    } else if (push_u(&next, r.t_us, kept, k) != 0) {
                        return;
                    }
                }
            }
            break;
        case OA_FAULT_ADC_GAP:
            keep = !(r.type == 'A' && in_window(r.t_us, f.at_s, f.seconds));
            stats->adc_dropped += !keep;
            break;
        case OA_FAULT_ADC_DUP:
            if (r.type == 'A' && in_window(r.t_us, f.at_s, f.seconds)) {
                push(&next, r.t_us, r.type, r.line, strlen(r.line));
                stats->adc_duplicated++;
            }
            break;
        case OA_FAULT_ADC_RAIL:
            if (r.type == 'A' && in_window(r.t_us, f.at_s, f.seconds)) {
                char line[OA_LOG_LINE_MAX];
                uint32_t index = (uint32_t)strtoul(r.body, NULL, 10); /* the reader took it as 0..2^32-1 */
                if (push_new(&next, r.t_us, 'A', line, oa_log_adc(line, r.t_us, index, rail)) != 0) {
                    return;
                }
                stats->adc_railed++;
                keep = 0;
            }
            break;
        case OA_FAULT_KIND_COUNT:
            break;
        }
        if (keep) {
            char line[OA_LOG_LINE_MAX];
            /* untouched: the line as read; a rewritten sentence: a new N line from the writer */
            int rc = r.body == log->recs[i].body ? push(&next, r.t_us, r.type, r.line, strlen(r.line))
                                                 : push_new(&next, r.t_us, 'N', line, oa_log_nmea(line, r.t_us, r.body));
            if (rc != 0) {
                return;
            }
        }
        if (r.body != log->recs[i].body) {
            free(r.body); /* rewritten: the new text was copied by push */
        }
    }
    for (size_t i = 0; i < log->n; i++) {
        free(log->recs[i].line);
    }
    free(log->recs);
    *log = next;
}

int oa_fault_filter(int (*write)(void *ctx, FILE *f), void *ctx, const oa_fault_t *faults, int n_faults,
                    uint64_t seed, FILE *out)
{
    char *buf = NULL;
    size_t size = 0;
    FILE *mem = open_memstream(&buf, &size);
    if (mem == NULL) {
        return -1;
    }
    int rc = write(ctx, mem);
    if (fclose(mem) != 0 || rc != 0) {
        free(buf);
        return -1;
    }
    oa_fault_log_t *log = oa_fault_log_parse(buf, size, "(simulated)");
    free(buf);
    if (log == NULL) {
        return -1;
    }
    oa_fault_stats_t stats;
    memset(&stats, 0, sizeof stats);
    for (int k = 0; k < n_faults; k++) {
        oa_fault_apply(log, &faults[k], seed + (uint64_t)k, &stats);
    }
    rc = oa_fault_log_write(log, out, &stats);
    oa_fault_log_free(log);
    return rc;
}
