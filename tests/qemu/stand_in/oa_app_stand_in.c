/*
 * oa_app_stand_in.c - see oa_app_stand_in.h.
 */
#include "oa_app_stand_in.h"

#include <stdbool.h>
#include <stddef.h>
#include <string.h>

void oa_app_default_config(oa_app_config_t *cfg)
{
    memset(cfg, 0, sizeof(*cfg));
}

oa_err_t oa_app_init(oa_app_t *app, const oa_app_config_t *cfg)
{
    if (app == NULL || cfg == NULL) {
        return OA_ERR_INVAL;
    }
    memset(app, 0, sizeof(*app));
    app->hal = cfg->hal;
    oa_accel_config_t acfg;
    oa_accel_default_config(&acfg);
    oa_err_t err = oa_accel_init(&app->accel, &acfg);
    oa_nav_config_t ncfg;
    oa_nav_default_config(&ncfg);
    if (err == OA_OK) {
        err = oa_nav_init(&app->nav, &ncfg);
    }
    oa_sentence_config_t scfg;
    oa_sentence_default_config(&scfg);
    scfg.rate_hz = 1u;
    if (err == OA_OK) {
        err = oa_sentence_init(&app->sentence, &scfg);
    }
    return err;
}

static void stand_in_write(oa_app_t *app, const char *text, size_t len)
{
    if (app->hal.serial_write != NULL) {
        app->hal.serial_write(app->hal.ctx, (const uint8_t *)text, len);
    }
}

static size_t stand_in_put_u32(char *out, uint32_t value)
{
    char digits[10];
    size_t n = 0;
    do {
        digits[n++] = (char)('0' + value % 10u);
        value /= 10u;
    } while (value != 0u && n < sizeof(digits));
    for (size_t i = 0; i < n; i++) {
        out[i] = digits[n - 1u - i];
    }
    return n;
}

static size_t stand_in_put_hex(char *out, uint64_t value, unsigned nibbles)
{
    static const char hex[] = "0123456789ABCDEF";
    for (unsigned i = 0; i < nibbles; i++) {
        out[i] = hex[(value >> (4u * (nibbles - 1u - i))) & 15u];
    }
    return nibbles;
}

/* "$body*hh\r\n" from a body that starts after '$'. */
static void stand_in_sentence(oa_app_t *app, char *buf, size_t len)
{
    uint8_t xor_sum = 0u;
    for (size_t i = 1; i < len; i++) {
        xor_sum ^= (uint8_t)buf[i];
    }
    buf[len++] = '*';
    len += stand_in_put_hex(&buf[len], xor_sum, 2u);
    buf[len++] = '\r';
    buf[len++] = '\n';
    stand_in_write(app, buf, len);
}

void oa_app_start(oa_app_t *app)
{
    char buf[32];
    memcpy(buf, "$OARDY,stand-in", 15);
    stand_in_sentence(app, buf, 15);
}

void oa_app_isr_adc(oa_app_t *app, uint16_t code, uint32_t index)
{
    uint32_t head = app->adc_head;
    if (head - app->adc_tail >= OA_ADC_RING_SIZE) {
        app->adc_overruns++;
        return;
    }
    app->adc_code[head % OA_ADC_RING_SIZE] = code;
    app->adc_index[head % OA_ADC_RING_SIZE] = index;
    app->adc_head = head + 1u;
}

void oa_app_isr_uart_rx(oa_app_t *app, uint8_t byte)
{
    uint32_t head = app->uart_head;
    if (head - app->uart_tail >= OA_UART_RING_SIZE) {
        app->uart_overruns++;
        return;
    }
    app->uart_ring[head % OA_UART_RING_SIZE] = byte;
    app->uart_head = head + 1u;
}

void oa_app_isr_pps(oa_app_t *app)
{
    (void)app;
}

static int stand_in_hex_digit(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

/* One decimal field "[-]d+[.d+]" ending at ',' or '*' -> Q32; advances *pos. */
static oa_err_t stand_in_decimal(const char *text, uint32_t len, uint32_t *pos, oa_q32_t *out, uint32_t *flags)
{
    int64_t value = 0;
    uint8_t scale = 0;
    bool neg = false;
    bool dot = false;
    uint32_t digits = 0;
    if (*pos < len && text[*pos] == '-') {
        neg = true;
        (*pos)++;
    }
    for (; *pos < len && text[*pos] != ',' && text[*pos] != '*'; (*pos)++) {
        char c = text[*pos];
        if (c == '.' && !dot) {
            dot = true;
        } else if (c >= '0' && c <= '9' && digits < 15u) {
            value = value * 10 + (c - '0');
            digits++;
            scale = (uint8_t)(scale + (dot ? 1u : 0u));
        } else {
            return OA_ERR_SYNTAX;
        }
    }
    if (digits == 0u) {
        return OA_ERR_SYNTAX;
    }
    *out = oa_q32_from_decimal(neg ? -value : value, scale, flags);
    return OA_OK;
}

/* "$PGRMV,east,north,up*hh": checksum, then the horizontal speed sqrt(e^2 + n^2). */
static oa_err_t stand_in_pgrmv(oa_app_t *app, const char *text, uint32_t len, oa_q32_t *speed)
{
    if (len < 13u || memcmp(text, "$PGRMV,", 7) != 0 || text[len - 3u] != '*') {
        return OA_ERR_UNSUPPORTED;
    }
    uint8_t xor_sum = 0u;
    for (uint32_t i = 1u; i < len - 3u; i++) {
        xor_sum ^= (uint8_t)text[i];
    }
    int hi = stand_in_hex_digit(text[len - 2u]);
    int lo = stand_in_hex_digit(text[len - 1u]);
    if (hi < 0 || lo < 0 || (uint8_t)(hi * 16 + lo) != xor_sum) {
        return OA_ERR_CHECKSUM;
    }
    uint32_t pos = 7u;
    oa_q32_t east = 0;
    oa_q32_t north = 0;
    if (stand_in_decimal(text, len, &pos, &east, &app->flags) != OA_OK || text[pos] != ',') {
        return OA_ERR_SYNTAX;
    }
    pos++;
    if (stand_in_decimal(text, len, &pos, &north, &app->flags) != OA_OK) {
        return OA_ERR_SYNTAX;
    }
    oa_q32_t sq = oa_q32_add(oa_q32_mul(east, east, &app->flags), oa_q32_mul(north, north, &app->flags), &app->flags);
    *speed = oa_q32_sqrt(sq, &app->flags);
    return OA_OK;
}

static void stand_in_line_byte(oa_app_t *app, uint8_t byte)
{
    if (byte == '\r') {
        return;
    }
    if (byte != '\n') {
        if (app->line_len < OA_NMEA_LINE_MAX) {
            app->line[app->line_len] = (char)byte;
        }
        app->line_len++;
        app->line_xor ^= byte;
        return;
    }
    int gps_err = OA_OK;
    if (app->line_len > OA_NMEA_LINE_MAX) {
        app->line_overlong++;
        gps_err = OA_ERR_RANGE;
    } else {
        oa_q32_t speed = 0;
        gps_err = stand_in_pgrmv(app, app->line, app->line_len, &speed);
        if (gps_err == OA_OK) {
            uint32_t latency = (uint32_t)OA_GPS_LATENCY_MS * OA_SAMPLE_RATE_HZ / 1000u;
            uint32_t obs_tick = app->samples > latency ? app->samples - latency : 0u;
            gps_err = oa_nav_gps(&app->nav, speed, obs_tick);
        }
        if (gps_err == OA_OK) {
            app->gps_used++;
        } else if (gps_err != OA_ERR_UNSUPPORTED) {
            app->gps_rejected++;
        }
    }
    char buf[48];
    size_t n = 0;
    memcpy(buf, "$OASIL,", 7);
    n = 7;
    n += stand_in_put_u32(&buf[n], app->samples);
    buf[n++] = ',';
    n += stand_in_put_u32(&buf[n], app->line_len);
    buf[n++] = ',';
    n += stand_in_put_hex(&buf[n], app->line_xor, 2u);
    buf[n++] = ',';
    n += stand_in_put_u32(&buf[n], (uint32_t)-gps_err);
    stand_in_sentence(app, buf, n);
    app->lines++;
    app->line_len = 0u;
    app->line_xor = 0u;
}

static void stand_in_sample(oa_app_t *app, uint16_t code)
{
    oa_q32_t accel = oa_accel_mps2(&app->accel, code, &app->flags);
    oa_nav_sample(&app->nav, accel);
    oa_solution_t sol;
    oa_nav_solution(&app->nav, &sol);
    app->samples++;
    char buf[128];
    size_t n = 0;
    memcpy(buf, "$OASIS,", 7);
    n = 7;
    n += stand_in_put_u32(&buf[n], sol.tick);
    buf[n++] = ',';
    n += stand_in_put_u32(&buf[n], code);
    const oa_q32_t values[] = {sol.speed_mps, sol.distance_m, sol.bias_mps2, sol.speed_sigma_mps};
    for (size_t i = 0; i < sizeof(values) / sizeof(values[0]); i++) {
        buf[n++] = ',';
        n += stand_in_put_hex(&buf[n], (uint64_t)values[i], 16u);
    }
    buf[n++] = ',';
    n += stand_in_put_u32(&buf[n], sol.status | (app->flags != 0u ? OA_STATUS_SATURATED : 0u));
    stand_in_sentence(app, buf, n);
    if (oa_sentence_due(&app->sentence, sol.tick)) {
        char poax[OA_SENTENCE_BUF_SIZE];
        size_t len = oa_sentence_encode(&app->sentence, &sol, poax, sizeof(poax));
        stand_in_write(app, poax, len);
        oa_nav_clear_flags(&app->nav);
    }
}

int oa_app_poll(oa_app_t *app)
{
    int work = 0;
    for (uint32_t budget = 0; budget < OA_UART_RING_SIZE && app->uart_tail != app->uart_head; budget++) {
        uint8_t byte = app->uart_ring[app->uart_tail % OA_UART_RING_SIZE];
        app->uart_tail = app->uart_tail + 1u;
        stand_in_line_byte(app, byte);
        work++;
    }
    if (app->adc_tail != app->adc_head) {
        uint16_t code = app->adc_code[app->adc_tail % OA_ADC_RING_SIZE];
        app->adc_tail = app->adc_tail + 1u;
        stand_in_sample(app, code);
        work++;
    }
    return work;
}
