/*
 * oa_app_stand_in.c - see oa_app_stand_in.h.
 */
#include "oa_app_stand_in.h"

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
    return oa_accel_init(&app->accel, &acfg);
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

static void stand_in_line_byte(oa_app_t *app, uint8_t byte)
{
    if (byte == '\r') {
        return;
    }
    if (byte != '\n') {
        app->line_len++;
        app->line_xor ^= byte;
        return;
    }
    if (app->line_len > OA_NMEA_LINE_MAX) {
        app->line_overlong++;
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
    stand_in_sentence(app, buf, n);
    app->lines++;
    app->line_len = 0u;
    app->line_xor = 0u;
}

static void stand_in_sample(oa_app_t *app, uint16_t code)
{
    oa_q32_t accel = oa_accel_mps2(&app->accel, code, &app->flags);
    oa_q32_t dv = oa_q32_div_int(accel, OA_SAMPLE_RATE_HZ, &app->flags);
    app->speed_mps = oa_q32_add(app->speed_mps, dv, &app->flags);
    oa_q32_t dd = oa_q32_div_int(app->speed_mps, OA_SAMPLE_RATE_HZ, &app->flags);
    app->distance_m = oa_q32_add(app->distance_m, dd, &app->flags);
    app->samples++;
    char buf[96];
    size_t n = 0;
    memcpy(buf, "$OASIS,", 7);
    n = 7;
    n += stand_in_put_u32(&buf[n], app->samples);
    buf[n++] = ',';
    n += stand_in_put_u32(&buf[n], code);
    buf[n++] = ',';
    n += stand_in_put_hex(&buf[n], (uint64_t)accel, 16u);
    buf[n++] = ',';
    n += stand_in_put_hex(&buf[n], (uint64_t)app->speed_mps, 16u);
    buf[n++] = ',';
    n += stand_in_put_hex(&buf[n], (uint64_t)app->distance_m, 16u);
    buf[n++] = ',';
    n += stand_in_put_u32(&buf[n], app->flags);
    stand_in_sentence(app, buf, n);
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
