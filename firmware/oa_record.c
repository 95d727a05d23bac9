/*
 * oa_record.c - raw-record encoder. Digits are written by hand: firmware/ has no printf.
 * The oa_record_line_* functions are the format; the tick-clock functions stamp and count.
 */
#include "oa_record.h"

#include <string.h>

static const char header[] = "#oneaxis-log 1\n";

void oa_record_default_config(oa_record_config_t *cfg)
{
    cfg->sample_rate_hz = OA_SAMPLE_RATE_HZ;
}

oa_err_t oa_record_init(oa_record_t *rec, const oa_record_config_t *cfg)
{
    if (cfg->sample_rate_hz == 0u || cfg->sample_rate_hz > 1000000u) {
        return OA_ERR_INVAL;
    }
    memset(rec, 0, sizeof *rec);
    rec->sample_period_us = 1000000u / cfg->sample_rate_hz;
    return OA_OK;
}


/* ---- the format ----
 * Each line's body is written once, in an always-inline function that both its explicit-time
 * oa_record_line_* and the core's tick-clock function expand: the image (which links only the
 * tick-clock ones) gets the same code as when the recorder was all it had, no wrapper call,
 * and the host's copies cost the image nothing (gc-sections drops them). */
#define RECORD_INLINE static inline __attribute__((always_inline))

/* Decimal digits of v into out (at least 20 bytes); returns the count. */
static size_t put_u64(char *out, uint64_t v)
{
    char tmp[20];
    size_t n = 0;
    do {
        tmp[n++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u && n < sizeof tmp);
    for (size_t i = 0; i < n; i++) {
        out[i] = tmp[n - 1u - i];
    }
    return n;
}

/* "<t_us> X " into out (at least 23 bytes); returns the count. */
static size_t put_prefix(char *out, uint64_t t_us, char type)
{
    size_t n = put_u64(out, t_us);
    out[n++] = ' ';
    out[n++] = type;
    out[n++] = ' ';
    return n;
}

/* Two hex digits a byte, in the spelling asked for. */
static void put_hex(char *out, const uint8_t *bytes, size_t n, oa_record_hex_t hex)
{
    static const char digits[] = "0123456789abcdef0123456789ABCDEF";
    const char *d = digits + (hex == OA_RECORD_HEX_UPPER ? 16u : 0u);
    for (size_t i = 0; i < n; i++) {
        out[2u * i] = d[bytes[i] >> 4];
        out[2u * i + 1u] = d[bytes[i] & 0x0fu];
    }
}

/* A line finished in scratch to the caller, whole or not at all. */
static size_t copy_out(const char *line, size_t n, char *buf, size_t cap)
{
    if (buf == NULL || n > cap) {
        return 0;
    }
    memcpy(buf, line, n);
    return n;
}

/* Prefix, then body bytes straight into buf (no scratch: a U line is up to 537 bytes), LF.
 * buf is not NULL (the public functions check it; the image's flash is kept by not testing
 * it twice). */
RECORD_INLINE size_t prefixed(uint64_t t_us, char type, size_t body_len, char *buf, size_t cap, size_t *body_at)
{
    char prefix[24];
    size_t p = put_prefix(prefix, t_us, type);
    size_t total = p + body_len + 1u;
    if (total > cap) {
        return 0;
    }
    memcpy(buf, prefix, p);
    buf[total - 1u] = '\n';
    *body_at = p;
    return total;
}

/* 1..max characters, each printable ASCII: a control byte would end or corrupt the record (such
 * input is the raw U form's job). */
RECORD_INLINE int nmea_ok(const char *line, size_t len, size_t max)
{
    if (line == NULL || len == 0u || len > max) {
        return 0;
    }
    for (size_t i = 0; i < len; i++) {
        if ((uint8_t)line[i] < 0x20u || (uint8_t)line[i] > 0x7eu) {
            return 0;
        }
    }
    return 1;
}

RECORD_INLINE size_t adc_line(uint64_t t_us, uint32_t index, uint16_t code, char *buf, size_t cap)
{
    char line[64];
    size_t n = put_prefix(line, t_us, 'A');
    n += put_u64(line + n, index);
    line[n++] = ' ';
    n += put_u64(line + n, code);
    line[n++] = '\n';
    return copy_out(line, n, buf, cap);
}

/* the line checked by the caller (against its own limit) */
RECORD_INLINE size_t nmea_line(uint64_t t_us, const char *line, size_t line_len, char *buf, size_t cap)
{
    size_t at = 0;
    size_t total = prefixed(t_us, 'N', line_len, buf, cap, &at);
    if (total != 0u) {
        memcpy(buf + at, line, line_len);
    }
    return total;
}

/* 1..OA_RECORD_UART_MAX bytes checked by the caller */
RECORD_INLINE size_t uart_line(uint64_t t_us, const uint8_t *bytes, size_t n, oa_record_hex_t hex, char *buf,
                               size_t cap)
{
    size_t at = 0;
    size_t total = prefixed(t_us, 'U', 2u * n, buf, cap, &at);
    if (total != 0u) {
        put_hex(buf + at, bytes, n, hex);
    }
    return total;
}

size_t oa_record_line_gyro(uint64_t t_us, uint32_t index, const uint8_t bytes[OA_RECORD_GYRO_BYTES],
                           oa_record_hex_t hex, char *buf, size_t cap)
{
    char line[64];
    size_t n = put_prefix(line, t_us, 'G');
    n += put_u64(line + n, index);
    line[n++] = ' ';
    put_hex(line + n, bytes, OA_RECORD_GYRO_BYTES, hex);
    n += (size_t)2u * OA_RECORD_GYRO_BYTES;
    line[n++] = '\n';
    return copy_out(line, n, buf, cap);
}

RECORD_INLINE size_t pps_line(uint64_t t_us, char *buf, size_t cap)
{
    char line[32];
    size_t n = put_prefix(line, t_us, 'P');
    line[n - 1u] = '\n'; /* no fields: the prefix's trailing space ends the line */
    return copy_out(line, n, buf, cap);
}

size_t oa_record_line_adc(uint64_t t_us, uint32_t index, uint16_t code, char *buf, size_t cap)
{
    return adc_line(t_us, index, code, buf, cap);
}

size_t oa_record_line_nmea(uint64_t t_us, const char *line, size_t line_len, char *buf, size_t cap)
{
    return buf != NULL && nmea_ok(line, line_len, OA_RECORD_NMEA_MAX) ? nmea_line(t_us, line, line_len, buf, cap) : 0u;
}

size_t oa_record_line_uart(uint64_t t_us, const uint8_t *bytes, size_t n, oa_record_hex_t hex, char *buf,
                           size_t cap)
{
    if (buf == NULL || bytes == NULL || n == 0u || n > OA_RECORD_UART_MAX) {
        return 0;
    }
    return uart_line(t_us, bytes, n, hex, buf, cap);
}

size_t oa_record_line_pps(uint64_t t_us, char *buf, size_t cap)
{
    return pps_line(t_us, buf, cap);
}

size_t oa_record_line_prefix(uint64_t t_us, char type, char *buf, size_t cap)
{
    char line[24];
    const size_t n = put_prefix(line, t_us, type);
    return copy_out(line, n, buf, cap);
}

/* ---- the core's recorder: the tick clock and the counters ---- */

RECORD_INLINE uint64_t stamp(const oa_record_t *rec, uint32_t tick)
{
    return (uint64_t)tick * rec->sample_period_us;
}

/* A line written (n bytes) or refused for room (0), counted either way. */
RECORD_INLINE oa_err_t counted(oa_record_t *rec, size_t n, size_t *len)
{
    *len = n;
    if (n == 0u) {
        rec->rejected_no_room++;
        return OA_ERR_FULL;
    }
    rec->lines_written++;
    return OA_OK;
}

oa_err_t oa_record_header(oa_record_t *rec, char *buf, size_t cap, size_t *len)
{
    return counted(rec, copy_out(header, sizeof header - 1u, buf, cap), len);
}

oa_err_t oa_record_adc(oa_record_t *rec, uint32_t index, uint16_t code, char *buf, size_t cap, size_t *len)
{
    return counted(rec, adc_line(stamp(rec, index), index, code, buf, cap), len);
}

oa_err_t oa_record_nmea(oa_record_t *rec, uint32_t rx_tick, const char *line, size_t line_len, char *buf,
                        size_t cap, size_t *len)
{
    *len = 0;
    if (!nmea_ok(line, line_len, OA_NMEA_LINE_MAX)) {
        rec->rejected_bad_line++;
        return OA_ERR_SYNTAX;
    }
    return counted(rec, nmea_line(stamp(rec, rx_tick), line, line_len, buf, cap), len);
}

oa_err_t oa_record_pps(oa_record_t *rec, uint32_t tick, char *buf, size_t cap, size_t *len)
{
    return counted(rec, pps_line(stamp(rec, tick), buf, cap), len);
}

oa_err_t oa_record_uart(oa_record_t *rec, uint32_t rx_tick, const uint8_t *bytes, size_t n, char *buf, size_t cap,
                        size_t *len)
{
    *len = 0;
    if (bytes == NULL || n == 0u || n > OA_RECORD_UART_MAX) {
        rec->rejected_bad_line++;
        return OA_ERR_SYNTAX;
    }
    return counted(rec, uart_line(stamp(rec, rx_tick), bytes, n, OA_RECORD_HEX_LOWER, buf, cap), len);
}
