/*
 * lib_log.c - the host's log writer (lib_log.h).
 */
#include "lib_log.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>

/* What the reader takes in a T or R field (OA_REPLAY_VALUE_MAX): a value beyond it would make
 * a log its own writer cannot read back. */
#define LOG_VALUE_MAX 1e9

static size_t terminated(char *line, size_t n)
{
    if (n != 0u) {
        line[n] = '\0';
    }
    return n;
}

size_t oa_log_header(char *line, const char *comment)
{
    int n = comment != NULL ? snprintf(line, OA_LOG_LINE_MAX, "#oneaxis-log 1\n# %s\n", comment)
                            : snprintf(line, OA_LOG_LINE_MAX, "#oneaxis-log 1\n");
    return n > 0 && (size_t)n < OA_LOG_LINE_MAX ? (size_t)n : 0u;
}

size_t oa_log_adc(char *line, uint64_t t_us, uint32_t index, unsigned code)
{
    if (code > UINT16_MAX) {
        return 0;
    }
    return terminated(line, oa_record_line_adc(t_us, index, (uint16_t)code, line, OA_LOG_LINE_MAX - 1u));
}

size_t oa_log_gyro(char *line, uint64_t t_us, uint32_t index, const uint8_t bytes[OA_RECORD_GYRO_BYTES],
                   oa_record_hex_t hex)
{
    return terminated(line, oa_record_line_gyro(t_us, index, bytes, hex, line, OA_LOG_LINE_MAX - 1u));
}

size_t oa_log_nmea(char *line, uint64_t t_us, const char *sentence)
{
    return terminated(line, oa_record_line_nmea(t_us, sentence, strlen(sentence), line, OA_LOG_LINE_MAX - 1u));
}

size_t oa_log_uart(char *line, uint64_t t_us, const uint8_t *bytes, size_t n, oa_record_hex_t hex)
{
    return terminated(line, oa_record_line_uart(t_us, bytes, n, hex, line, OA_LOG_LINE_MAX - 1u));
}

size_t oa_log_pps(char *line, uint64_t t_us)
{
    return terminated(line, oa_record_line_pps(t_us, line, OA_LOG_LINE_MAX - 1u));
}

static int value_ok(double v)
{
    return isfinite(v) && fabs(v) <= LOG_VALUE_MAX;
}

/* The prefix from oa_record, then printf's fields and the LF. */
static size_t fields(char *line, uint64_t t_us, char type, const char *fmt, va_list ap)
{
    size_t p = oa_record_line_prefix(t_us, type, line, OA_LOG_LINE_MAX);
    if (p == 0u) {
        return 0;
    }
    int n = vsnprintf(line + p, OA_LOG_LINE_MAX - p, fmt, ap);
    if (n < 0 || p + (size_t)n + 2u > OA_LOG_LINE_MAX) {
        return 0; /* cut: never half a record */
    }
    p += (size_t)n;
    line[p++] = '\n';
    line[p] = '\0';
    return p;
}

static size_t fields_of(char *line, uint64_t t_us, char type, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static size_t fields_of(char *line, uint64_t t_us, char type, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    size_t n = fields(line, t_us, type, fmt, ap);
    va_end(ap);
    return n;
}

size_t oa_log_truth(char *line, uint64_t t_us, double speed_mps, double distance_m, double bias_mps2)
{
    if (!value_ok(speed_mps) || !value_ok(distance_m) || !value_ok(bias_mps2)) {
        return 0;
    }
    return fields_of(line, t_us, 'T', "%.4f %.4f %.4f", speed_mps, distance_m, bias_mps2);
}

size_t oa_log_ref(char *line, uint64_t t_us, double speed_mps)
{
    if (!value_ok(speed_mps)) {
        return 0;
    }
    return fields_of(line, t_us, 'R', "%.4f", speed_mps);
}

size_t oa_log_meta(char *line, uint64_t t_us, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    size_t n = fields(line, t_us, 'M', fmt, ap);
    va_end(ap);
    return n;
}

size_t oa_log_verbatim(char *line, uint64_t t_us, char type, const char *body, size_t body_len)
{
    if (body_len == 0u) {
        /* a record without fields (P): "<t_us> P", no trailing space */
        size_t p = oa_record_line_prefix(t_us, type, line, OA_LOG_LINE_MAX);
        if (p == 0u) {
            return 0;
        }
        line[p - 1u] = '\n';
        line[p] = '\0';
        return p;
    }
    return fields_of(line, t_us, type, "%.*s", (int)body_len, body);
}

int oa_log_put(FILE *out, const char *line, size_t len, const char *who)
{
    if (len == 0u) {
        fprintf(stderr, "%s: internal error: a record outside the log format (docs/log-format.md) was refused\n",
                who);
        return -1;
    }
    return fwrite(line, 1, len, out) == len ? 0 : -1;
}
