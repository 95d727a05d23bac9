/*
 * oa_replay_log.c - the log reader. Each line is copied into the log's line buffer and
 * NUL-terminated there, so text fields point into it (until the next record) and strtod can
 * run on them.
 */
#include "oa_replay_log.h"

#include <errno.h>
#include <float.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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
    /* v * 10 + d <= max, tested without a division a digit (a replay reads ~4 of these a record) */
    const uint64_t max_tens = max / 10u, max_units = max % 10u;
    if (*s < '0' || *s > '9') {
        return -1;
    }
    while (*s >= '0' && *s <= '9') {
        uint64_t d = (uint64_t)(*s - '0');
        if (v > max_tens || (v == max_tens && d > max_units)) {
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

/* Powers of ten that are exact doubles (10^22 is the last below 2^53 * 2^22). */
static const double pow10_exact[16] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

/* The fast exact path of parse_double: "[+-]digits[.digits]" with at most 15 digits in all,
 * ended by a space or the end. The digits make an integer m < 10^15 < 2^53 and 10^k (k <= 15)
 * is exact, so m / 10^k is one correctly rounded IEEE division of two exact values: the double
 * nearest the decimal, which is what glibc's strtod (correctly rounded) returns, -0 included.
 * 1 and *out set, or 0 when the text is anything else (an exponent, more digits, no digit, a
 * stray byte): the caller's strtod path then decides, so what is accepted or refused and every
 * value stored are strtod's. This path exists for cost: the simulator's T records are ~12
 * strtod calls' worth of a replay's reading (issue 16: strtod 80 M of 116 M instructions). */
static int parse_decimal_fast(const char **p, double *out)
{
    const char *s = *p;
    int neg = 0;
    if (*s == '-' || *s == '+') {
        neg = *s == '-';
        s++;
    }
    uint64_t m = 0;
    unsigned digits = 0, frac = 0;
    while (*s >= '0' && *s <= '9') {
        m = m * 10u + (uint64_t)(*s++ - '0');
        digits++;
    }
    if (*s == '.') {
        s++;
        while (*s >= '0' && *s <= '9') {
            m = m * 10u + (uint64_t)(*s++ - '0');
            digits++;
            frac++;
        }
    }
    if (digits == 0 || digits > 15 || (*s != ' ' && *s != '\0')) {
        return 0; /* past 15 digits m may have wrapped (unsigned: defined) and is not used */
    }
    double v = (double)m / pow10_exact[frac];
    *out = neg ? -v : v;
    *p = s;
    return 1;
}

/* A decimal number of at most OA_REPLAY_VALUE_MAX in magnitude followed by a space or the
 * end; advances *p. Not inf or nan (strtod's words), not after white space: a T inf would
 * make every figure inf and the replay's JSON invalid. */
static int parse_double(const char **p, double *out)
{
    char *end;
    const char c = **p;
    double fast;
#if FLT_EVAL_METHOD == 0 /* the division in double, not in a wider type rounded twice */
    if (parse_decimal_fast(p, &fast)) {
        if (fast > OA_REPLAY_VALUE_MAX || fast < -OA_REPLAY_VALUE_MAX) {
            return -1;
        }
        *out = fast;
        return 0;
    }
#else
    (void)fast;
#endif
    if (!((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.')) {
        return -1;
    }
    /* decimal only: strtod also reads hex (0x10 = 16) */
    for (const char *q = *p; *q != ' ' && *q != '\0'; q++) {
        if (!((*q >= '0' && *q <= '9') || *q == '-' || *q == '+' || *q == '.' || *q == 'e' || *q == 'E')) {
            return -1;
        }
    }
    errno = 0;
    double v = strtod(*p, &end);
    if (end == *p || errno != 0 || (*end != ' ' && *end != '\0') || v != v || v > OA_REPLAY_VALUE_MAX ||
        v < -OA_REPLAY_VALUE_MAX) {
        return -1;
    }
    *p = end;
    *out = v;
    return 0;
}

/* ---- reading: a fixed read buffer, one line at a time ---- */

/* More bytes into buf: 1, 0 at the end, -1 on a read error (log->error). */
static int refill(oa_replay_log_t *log)
{
    if (log->at_end) {
        return 0;
    }
    if (log->file == NULL) { /* a log in memory is all in buf already */
        log->at_end = 1;
        return 0;
    }
    FILE *f = log->file;
    size_t got = fread(log->buf, 1, OA_REPLAY_CHUNK, f);
    log->buf_len = got;
    log->buf_pos = 0;
    if (got == 0) {
        log->at_end = 1;
        if (ferror(f)) {
            set_error(log, "read error: %s", errno != 0 ? strerror(errno) : "fread failed");
            return -1;
        }
        return 0;
    }
    return 1;
}

enum {
    LINE_END = 0,       /* nothing more */
    LINE_OK = 1,        /* a whole line (its LF read) */
    LINE_NO_LF = 2,     /* the last line, without its LF */
    LINE_TOO_LONG = 3,  /* longer than the limit: the rest is not read */
    LINE_ERROR = -1     /* a read error (log->error) */
};

/* The next line into log->text (NUL-terminated, *len bytes of it kept, the LF not stored).
 * At most `keep` bytes are kept; a comment ('#') may run to `comment_limit`, any other line to
 * `limit` before LINE_TOO_LONG, which stops reading there: a line of binary data (NULs,
 * /dev/zero) costs at most that much reading and never any memory. *full is the line's length
 * as far as it was read. */
static int read_line(oa_replay_log_t *log, size_t keep, size_t limit, size_t comment_limit, size_t *len,
                     size_t *full)
{
    size_t n = 0, total = 0;
    int any = 0;
    for (;;) {
        if (log->buf_pos == log->buf_len) {
            int r = refill(log);
            if (r < 0) {
                return LINE_ERROR;
            }
            if (r == 0) {
                log->text[n] = '\0';
                *len = n;
                *full = total;
                return any ? LINE_NO_LF : LINE_END;
            }
        }
        any = 1;
        const char *s = log->buf + log->buf_pos;
        size_t avail = log->buf_len - log->buf_pos;
        const char *nl = memchr(s, '\n', avail);
        size_t take = nl != NULL ? (size_t)(nl - s) : avail;
        size_t room = keep - n;
        memcpy(log->text + n, s, take < room ? take : room);
        n += take < room ? take : room;
        total += take;
        log->buf_pos += take + (nl != NULL ? 1u : 0u);
        log->done += take + (nl != NULL ? 1u : 0u);
        const size_t cap = (n > 0 && log->text[0] == '#') ? comment_limit : limit;
        if (nl != NULL && total <= cap) {
            log->text[n] = '\0';
            *len = n;
            *full = total;
            return LINE_OK;
        }
        if (total > cap) {
            log->text[n] = '\0';
            *len = n;
            *full = total;
            return LINE_TOO_LONG;
        }
    }
}

/* The first line: "#oneaxis-log <version>" and nothing after it. A file that is not a log is
 * refused from its first bytes (a 2 GB sparse file is not read past its first buffer). */
static int check_header(oa_replay_log_t *log)
{
    size_t n = 0, full = 0;
    log->line = 1;
    int r = read_line(log, 64, 64, 64, &n, &full);
    if (r == LINE_ERROR) {
        return -1;
    }
    char *h = log->text;
    if (r == LINE_OK && n > 0 && h[n - 1] == '\r') {
        h[--n] = '\0';
    }
    if (r == LINE_END || n < sizeof header_prefix - 1 || memcmp(h, header_prefix, sizeof header_prefix - 1) != 0 ||
        memchr(h, '\0', n) != NULL) {
        set_error(log, "not a oneaxis log: the first line must be '#oneaxis-log %d'", OA_REPLAY_LOG_VERSION);
        return -1;
    }
    const char *v = h + sizeof header_prefix - 1;
    uint64_t version = 0;
    if ((v[0] == '0' && v[1] >= '0' && v[1] <= '9') || parse_u64(&v, 1000000u, &version) != 0) {
        /* the header is exactly "#oneaxis-log 1": no leading zeros */
        set_error(log, "bad version in the header line");
        return -1;
    }
    if (*v == '\r') {
        /* "#oneaxis-log 1\r0 M ...": the lines end in CR only, and the whole log is one line */
        set_error(log, "the header line has a CR inside it: lines end in LF (CR LF is tolerated), not CR alone");
        return -1;
    }
    if (r == LINE_TOO_LONG || v != h + n) {
        set_error(log, "bad header line: the first line must be '#oneaxis-log %d' and nothing after it",
                  OA_REPLAY_LOG_VERSION);
        return -1;
    }
    if (version != OA_REPLAY_LOG_VERSION) {
        set_error(log, "log format version %u, this reader knows version %d", (unsigned)version,
                  OA_REPLAY_LOG_VERSION);
        return -1;
    }
    if (r == LINE_NO_LF) {
        /* the header cut off: the log has nothing, and says so */
        log->rejects.truncated++;
        set_error(log, "truncated last line (no line feed): the log was cut off");
        return log->lenient ? 0 : -1;
    }
    return 0;
}

/* A log that fails its header check is not open: nothing for the caller to close. */
static int open_checked(oa_replay_log_t *log)
{
    if (check_header(log) != 0) {
        oa_replay_log_close(log);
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
    log->buf_len = len;
    log->size = len;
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
    log->file = f;
    struct stat st; /* the size, for progress only */
    if (stat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
        log->size = (uint64_t)st.st_size;
    }
    log->buf = malloc(OA_REPLAY_CHUNK);
    if (log->buf == NULL) {
        snprintf(log->error, sizeof log->error, "%s: out of memory", path);
        oa_replay_log_close(log);
        return -1;
    }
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
            set_error(log, "malformed T record: expected '<time_us> T <speed_mps> <distance_m> <bias_mps2>' (decimal numbers within +-%g)", OA_REPLAY_VALUE_MAX);
            return -1;
        }
        break;
    case 'R':
        if (parse_double(&p, &rec->speed_mps) != 0 || *p != '\0') {
            set_error(log, "malformed R record: expected '<time_us> R <speed_mps>' (a decimal number within +-%g)", OA_REPLAY_VALUE_MAX);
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

/* A byte a text record cannot hold: NUL, CR (a CR before the LF is stripped already) or
 * another control byte. Its 1-based column, or 0. */
static size_t control_byte(const char *s, size_t n)
{
    /* eight bytes at a time while none of them can be one (the usual case: every line of a
     * valid log is scanned), then byte by byte for the column: a byte below 0x20 sets its
     * high bit in w - 0x20.. (where its own high bit is clear), a 0x7f is a zero of w ^ 0x7f.. */
    const uint64_t ones = 0x0101010101010101ull, highs = 0x8080808080808080ull;
    size_t i = 0;
    for (; i + 8u <= n; i += 8u) {
        uint64_t w;
        memcpy(&w, s + i, sizeof w);
        const uint64_t del = w ^ (0x7fu * ones);
        if ((((w - 0x20u * ones) & ~w) | ((del - ones) & ~del)) & highs) {
            break;
        }
    }
    for (; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c < 0x20u || c == 0x7fu) {
            return i + 1;
        }
    }
    return 0;
}

/* The type letter of a record line "<digits> <type> ...", or 0. */
static char record_type(const char *s)
{
    while (*s >= '0' && *s <= '9') {
        s++;
    }
    if (s[0] != ' ') {
        return '\0';
    }
    return s[1];
}

int oa_replay_log_next(oa_replay_log_t *log, oa_replay_rec_t *rec)
{
    for (;;) {
        size_t n = 0, full = 0;
        log->line++;
        /* strict mode stops at the first too-long record, lenient skips it up to SKIP_MAX */
        int r = read_line(log, OA_REPLAY_LINE_MAX, log->lenient ? OA_REPLAY_SKIP_MAX : OA_REPLAY_LINE_MAX,
                          OA_REPLAY_SKIP_MAX, &n, &full);
        if (r == LINE_END) {
            log->line--;
            return 0;
        }
        if (r == LINE_ERROR) {
            return -1;
        }
        char *s = log->text;
        if (r == LINE_TOO_LONG && (full > OA_REPLAY_SKIP_MAX || (n > 0 && s[0] == '#'))) {
            /* not a text log from here on: nothing after it can be trusted to be records */
            set_error(log, "a line longer than %u bytes without a line feed: not a oneaxis log from here on "
                      "(binary data?)", (unsigned)OA_REPLAY_SKIP_MAX);
            return -1;
        }
        if (r == LINE_NO_LF) {
            log->rejects.truncated++;
            set_error(log, "truncated last line (no line feed): the log was cut off");
            /* a live record is cut wherever the power went: what came before it is whole */
            if (!log->lenient && !log->live_record) {
                return -1;
            }
            continue;
        }
        if (r == LINE_OK && n > 0 && s[n - 1] == '\r') {
            s[--n] = '\0';
        }
        if (n > 0 && s[0] == '#') {
            if (!log->keep_comments) {
                continue;
            }
            if (full > OA_REPLAY_LINE_MAX) {
                /* kept, a comment must be whole: cut, the rewritten log would say something else */
                set_error(log, "a comment line longer than %d bytes: a tool that keeps comments cannot keep it",
                          OA_REPLAY_LINE_MAX);
                return -1;
            }
            memset(rec, 0, offsetof(oa_replay_rec_t, bytes));
            rec->nbytes = 0;
            rec->type = OA_REC_COMMENT;
            rec->line = log->line;
            rec->t_us = log->last_t_us;
            rec->text = rec->record = s;
            rec->text_len = rec->record_len = n;
            return 1;
        }
        if (n == 0) {
            continue; /* a blank line */
        }
        uint32_t *counter = &log->rejects.malformed;
        size_t col = control_byte(s, n);
        int bad = 1;
        if (col != 0) {
            unsigned char c = (unsigned char)s[col - 1];
            set_error(log, "malformed record: byte 0x%02x at column %u is not printable text%s", c, (unsigned)col,
                      c == '\0'                  ? " (a NUL: binary data in the log)"
                      : c == '\r'                ? " (a CR inside the line: lines end in LF, not CR alone)"
                      : record_type(s) == 'N' ? " (an N record is printable ASCII: use a U record)"
                                              : "");
        } else if (r == LINE_TOO_LONG || full > OA_REPLAY_LINE_MAX) {
            set_error(log, "malformed record: longer than %d bytes", OA_REPLAY_LINE_MAX);
        } else {
            bad = parse_record(log, s, rec, &counter) != 0;
        }
        if (bad) {
            (*counter)++;
            if (!log->lenient) {
                return -1;
            }
            continue;
        }
        log->last_t_us = rec->t_us;
        log->records++;
        rec->record = s;
        rec->record_len = n;
        return 1;
    }
}

uint32_t oa_replay_log_rejected(const oa_replay_log_t *log)
{
    return log->rejects.malformed + log->rejects.unknown_type + log->rejects.time_backwards + log->rejects.truncated;
}

void oa_replay_log_close(oa_replay_log_t *log)
{
    if (log->file != NULL) {
        (void)fclose(log->file); /* read-only: nothing to lose */
        log->file = NULL;
    }
    free(log->buf);
    log->buf = NULL;
}
