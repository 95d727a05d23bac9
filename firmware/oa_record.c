/*
 * oa_record.c - raw-record encoder. Digits are written by hand: firmware/ has no printf.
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
static size_t put_prefix(const oa_record_t *rec, char *out, uint32_t tick, char type)
{
    size_t n = put_u64(out, (uint64_t)tick * rec->sample_period_us);
    out[n++] = ' ';
    out[n++] = type;
    out[n++] = ' ';
    return n;
}

/* Copy a finished line from scratch to the caller, whole or not at all. */
static oa_err_t emit(oa_record_t *rec, const char *line, size_t n, char *buf, size_t cap, size_t *len)
{
    if (n > cap) {
        rec->rejected_no_room++;
        *len = 0;
        return OA_ERR_FULL;
    }
    memcpy(buf, line, n);
    *len = n;
    rec->lines_written++;
    return OA_OK;
}

oa_err_t oa_record_header(oa_record_t *rec, char *buf, size_t cap, size_t *len)
{
    return emit(rec, header, sizeof header - 1u, buf, cap, len);
}

oa_err_t oa_record_adc(oa_record_t *rec, uint32_t index, uint16_t code, char *buf, size_t cap, size_t *len)
{
    char line[64];
    size_t n = put_prefix(rec, line, index, 'A');
    n += put_u64(line + n, index);
    line[n++] = ' ';
    n += put_u64(line + n, code);
    line[n++] = '\n';
    return emit(rec, line, n, buf, cap, len);
}

oa_err_t oa_record_nmea(oa_record_t *rec, uint32_t rx_tick, const char *line, size_t line_len, char *buf,
                        size_t cap, size_t *len)
{
    char out[OA_RECORD_LINE_MAX];
    *len = 0;
    if (line == NULL || line_len == 0u || line_len > OA_NMEA_LINE_MAX) {
        rec->rejected_bad_line++;
        return OA_ERR_SYNTAX;
    }
    for (size_t i = 0; i < line_len; i++) {
        /* a control byte would end or corrupt the record; such input is the raw U form's job */
        if ((uint8_t)line[i] < 0x20u || (uint8_t)line[i] > 0x7eu) {
            rec->rejected_bad_line++;
            return OA_ERR_SYNTAX;
        }
    }
    size_t n = put_prefix(rec, out, rx_tick, 'N');
    memcpy(out + n, line, line_len);
    n += line_len;
    out[n++] = '\n';
    return emit(rec, out, n, buf, cap, len);
}

oa_err_t oa_record_pps(oa_record_t *rec, uint32_t tick, char *buf, size_t cap, size_t *len)
{
    char line[32];
    size_t n = put_prefix(rec, line, tick, 'P');
    line[n - 1u] = '\n'; /* no fields: the prefix's trailing space ends the line */
    return emit(rec, line, n, buf, cap, len);
}

oa_err_t oa_record_uart(oa_record_t *rec, uint32_t rx_tick, const uint8_t *bytes, size_t n, char *buf, size_t cap,
                        size_t *len)
{
    static const char hex[] = "0123456789abcdef";
    char prefix[32];
    *len = 0;
    if (bytes == NULL || n == 0u || n > OA_RECORD_UART_MAX) {
        rec->rejected_bad_line++;
        return OA_ERR_SYNTAX;
    }
    size_t p = put_prefix(rec, prefix, rx_tick, 'U');
    size_t total = p + 2u * n + 1u;
    if (total > cap) {
        rec->rejected_no_room++;
        return OA_ERR_FULL;
    }
    memcpy(buf, prefix, p);
    for (size_t i = 0; i < n; i++) {
        buf[p + 2u * i] = hex[bytes[i] >> 4];
        buf[p + 2u * i + 1u] = hex[bytes[i] & 0x0fu];
    }
    buf[total - 1u] = '\n';
    *len = total;
    rec->lines_written++;
    return OA_OK;
}
