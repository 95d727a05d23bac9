/*
 * oa_replay_log.c - the log reader. Lines are cut in place (the line feed becomes a NUL),
 * so text fields point into the buffer and strtod can run on them.
 */
#include "oa_replay_log.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char header_prefix[] = "#oneaxis-log ";

static void set_error(oa_replay_log_t *log, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void set_error(oa_replay_log_t *log, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(log->error, sizeof log->error, "%s:%u: %s", log->path, (unsigned)log->line, msg);
}

/* Decimal unsigned integer; advances *p; -1 when there is no digit or it overflows max. */
static int parse_u64(const char **p, uint64_t max, uint64_t *out)
{
    const char *s = *p;
    uint64_t v = 0;
    if (*s < '0' || *s > '9') {
        return -1;
    }
    while (*s >= '0' && *s <= '9') {
        uint64_t d = (uint64_t)(*s - '0');
        if (v > (max - d) / 10u) {
            return -1;
        }
        v = v * 10u + d;
        s++;
    }
    *p = s;
    *out = v;
    return 0;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

/* Hex bytes up to the end of the string; -1 on an odd count, a bad digit or too many. */
static int parse_hex(const char *s, uint8_t *out, size_t cap, size_t *n)
{
    size_t count = 0;
    while (*s != '\0') {
        int hi = hexval(s[0]);
        int lo = hi < 0 ? -1 : hexval(s[1]);
        if (hi < 0 || lo < 0 || count >= cap) {
            return -1;
        }
        out[count++] = (uint8_t)(hi * 16 + lo);
        s += 2;
    }
    *n = count;
    return 0;
}

/* A finite decimal number followed by a space or the end; advances *p. */
static int parse_double(const char **p, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(*p, &end);
    if (end == *p || errno != 0 || (*end != ' ' && *end != '\0') || v != v) {
        return -1;
    }
    *p = end;
    *out = v;
    return 0;
}

static int check_header(oa_replay_log_t *log)
{
    char *nl = memchr(log->buf, '\n', log->len);
    size_t n = nl ? (size_t)(nl - log->buf) : log->len;
    log->line = 1;
    if (n < sizeof header_prefix - 1 || memcmp(log->buf, header_prefix, sizeof header_prefix - 1) != 0) {
        set_error(log, "not a oneaxis log: the first line must be '#oneaxis-log %d'", OA_REPLAY_LOG_VERSION);
        return -1;
    }
    const char *v = log->buf + sizeof header_prefix - 1;
    uint64_t version = 0;
    if (parse_u64(&v, 1000000u, &version) != 0) {
        set_error(log, "bad version in the header line");
        return -1;
    }
    if (version != OA_REPLAY_LOG_VERSION) {
        set_error(log, "log format version %u, this reader knows version %d", (unsigned)version,
                  OA_REPLAY_LOG_VERSION);
        return -1;
    }
    log->pos = nl ? n + 1 : log->len;
    return 0;
}

/* A log that fails its header check is not open: nothing for the caller to close. */
static int open_checked(oa_replay_log_t *log)
{
    if (check_header(log) != 0) {
        free(log->buf);
        log->buf = NULL;
        return -1;
    }
    return 0;
}

int oa_replay_log_open_mem(oa_replay_log_t *log, const char *name, const char *data, size_t len, int lenient)
{
    memset(log, 0, sizeof *log);
    log->path = name;
    log->lenient = lenient;
    log->buf = malloc(len + 1);
    if (log->buf == NULL) {
        snprintf(log->error, sizeof log->error, "%s: out of memory", name);
        return -1;
    }
    memcpy(log->buf, data, len);
    log->buf[len] = '\0';
    log->len = len;
    return open_checked(log);
}

int oa_replay_log_open(oa_replay_log_t *log, const char *path, int lenient)
{
    memset(log, 0, sizeof *log);
    log->path = path;
    log->lenient = lenient;
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        snprintf(log->error, sizeof log->error, "%s: %s", path, strerror(errno));
        return -1;
    }
    size_t cap = 1u << 20, len = 0;
    char *buf = malloc(cap + 1);
    while (buf != NULL) {
        size_t got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0) {
            break;
        }
        if (len == cap) {
            char *bigger = realloc(buf, cap * 2 + 1);
            if (bigger == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = bigger;
            cap *= 2;
        }
    }
    int read_error = ferror(f);
    (void)fclose(f); /* read-only: nothing to lose, ferror above said how the read went */
    if (buf == NULL || read_error) {
        free(buf);
        snprintf(log->error, sizeof log->error, "%s: %s", path, buf == NULL ? "out of memory" : "read error");
        return -1;
    }
    buf[len] = '\0';
    log->buf = buf;
    log->len = len;
    return open_checked(log);
}

/* Parse one record line (NUL-terminated, no '#'). 0, or -1 with the reject counter chosen. */
static int parse_record(oa_replay_log_t *log, char *s, oa_replay_rec_t *rec, uint32_t **counter)
{
    const char *p = s;
    uint64_t t = 0, v = 0;
    *counter = &log->rejects.malformed;
    memset(rec, 0, offsetof(oa_replay_rec_t, bytes));
    rec->nbytes = 0;
    rec->line = log->line;
    if (parse_u64(&p, UINT64_MAX / 2u, &t) != 0 || *p != ' ' || p[1] == '\0') {
        set_error(log, "malformed record: expected '<time_us> <type> ...'");
        return -1;
    }
    p++;
    char type = *p++;
    if (*p != ' ' && *p != '\0') {
        set_error(log, "malformed record: the type must be one letter");
        return -1;
    }
    if (*p == ' ') {
        p++;
    }
    rec->t_us = t;
    switch (type) {
    case 'A':
        if (parse_u64(&p, UINT32_MAX, &v) != 0 || *p++ != ' ') {
            set_error(log, "malformed A record: expected '<time_us> A <index> <code>'");
            return -1;
        }
        rec->index = (uint32_t)v;
        if (parse_u64(&p, 65535u, &v) != 0 || *p != '\0') {
            set_error(log, "malformed A record: the code must be an integer 0..65535 ending the line");
            return -1;
        }
        rec->code = (uint16_t)v;
        break;
    case 'P':
        if (*p != '\0') {
            set_error(log, "malformed P record: expected '<time_us> P' and nothing after it");
            return -1;
        }
        break;
    case 'G':
        if (parse_u64(&p, UINT32_MAX, &v) != 0 || *p++ != ' ' ||
            parse_hex(p, rec->bytes, OA_REPLAY_GYRO_BYTES, &rec->nbytes) != 0 ||
            rec->nbytes != OA_REPLAY_GYRO_BYTES) {
            set_error(log, "malformed G record: expected '<time_us> G <index> <%d hex digits>'",
                      2 * OA_REPLAY_GYRO_BYTES);
            return -1;
        }
        rec->index = (uint32_t)v;
        break;
    case 'N': {
        size_t n = strlen(p);
        if (n == 0 || n > OA_REPLAY_NMEA_MAX) {
            set_error(log, "malformed N record: a sentence of 1..%d characters is expected", OA_REPLAY_NMEA_MAX);
            return -1;
        }
        for (size_t i = 0; i < n; i++) {
            if ((unsigned char)p[i] < 0x20u || (unsigned char)p[i] > 0x7eu) {
                set_error(log, "malformed N record: byte 0x%02x at column %u is not printable ASCII (use a U record)",
                          (unsigned char)p[i], (unsigned)(i + 1));
                return -1;
            }
        }
        rec->text = p;
        rec->text_len = n;
        break;
    }
    case 'U':
        if (parse_hex(p, rec->bytes, OA_REPLAY_UART_MAX, &rec->nbytes) != 0 || rec->nbytes == 0) {
            set_error(log, "malformed U record: expected 1..%d bytes as hex digit pairs", OA_REPLAY_UART_MAX);
            return -1;
        }
        break;
    case 'T':
        if (parse_double(&p, &rec->speed_mps) != 0 || *p++ != ' ' || parse_double(&p, &rec->distance_m) != 0 ||
            *p++ != ' ' || parse_double(&p, &rec->bias_mps2) != 0 || *p != '\0') {
            set_error(log, "malformed T record: expected '<time_us> T <speed_mps> <distance_m> <bias_mps2>'");
            return -1;
        }
        break;
    case 'R':
        if (parse_double(&p, &rec->speed_mps) != 0 || *p != '\0') {
            set_error(log, "malformed R record: expected '<time_us> R <speed_mps>'");
            return -1;
        }
        break;
    case 'M': {
        const char *sp = strchr(p, ' ');
        if (*p == '\0' || sp == p) {
            set_error(log, "malformed M record: expected '<time_us> M <key> [value]'");
            return -1;
        }
        rec->text = p;
        rec->text_len = sp ? (size_t)(sp - p) : strlen(p);
        rec->value = sp ? sp + 1 : p + rec->text_len;
        rec->value_len = strlen(rec->value);
        if (rec->text_len == 6 && memcmp(p, "source", 6) == 0 && strncmp(rec->value, "oneaxis-run", 11) == 0) {
            log->live_record = 1;
        }
        break;
    }
    default:
        *counter = &log->rejects.unknown_type;
        set_error(log, "unknown record type '%c' (version %d defines A G N U T R M)", type, OA_REPLAY_LOG_VERSION);
        return -1;
    }
    rec->type = (oa_rec_type_t)type;
    if (t < log->last_t_us) {
        *counter = &log->rejects.time_backwards;
        set_error(log, "time goes backwards: %llu us after %llu us", (unsigned long long)t,
                  (unsigned long long)log->last_t_us);
        return -1;
    }
    return 0;
}

int oa_replay_log_next(oa_replay_log_t *log, oa_replay_rec_t *rec)
{
    while (log->pos < log->len) {
        char *s = log->buf + log->pos;
        char *nl = memchr(s, '\n', log->len - log->pos);
        log->line++;
        if (nl == NULL) {
            log->pos = log->len;
            log->rejects.truncated++;
            set_error(log, "truncated last line (no line feed): the log was cut off");
            /* a live record is cut wherever the power went: what came before it is whole */
            if (!log->lenient && !log->live_record) {
                return -1;
            }
            continue;
        }
        *nl = '\0';
        if (nl > s && nl[-1] == '\r') {
            nl[-1] = '\0';
        }
        log->pos = (size_t)(nl - log->buf) + 1u;
        if (*s == '#' || *s == '\0') {
            continue;
        }
        uint32_t *counter;
        if (parse_record(log, s, rec, &counter) != 0) {
            (*counter)++;
            if (!log->lenient) {
                return -1;
            }
            continue;
        }
        log->last_t_us = rec->t_us;
        log->records++;
        return 1;
    }
    return 0;
}

uint32_t oa_replay_log_rejected(const oa_replay_log_t *log)
{
    return log->rejects.malformed + log->rejects.unknown_type + log->rejects.time_backwards + log->rejects.truncated;
}

void oa_replay_log_close(oa_replay_log_t *log)
{
    free(log->buf);
    log->buf = NULL;
}
