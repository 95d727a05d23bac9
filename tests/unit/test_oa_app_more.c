/* oa_app paths the owner's tests leave out: the raw-record output (record_raw), a sentence
 * that passes its checksum but not the parser (counted, INPUT_FAULT on the next solution),
 * the J1939 frame, and a board without a serial output. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "oa_app.h"

static char serial[8192];
static size_t serial_len;
static unsigned can_std, can_ext;
static uint32_t last_status;
static oa_app_t app;

static void cap_serial(void *ctx, const uint8_t *data, size_t len)
{
    (void)ctx;
    if (serial_len + len < sizeof serial) {
        memcpy(serial + serial_len, data, len);
        serial_len += len;
        serial[serial_len] = '\0';
    }
}

static int cap_can(void *ctx, const oa_can_frame_t *frame)
{
    (void)ctx;
    if (frame->extended) {
        can_ext++;
    } else {
        can_std++;
    }
    return OA_OK;
}

static void cap_solution(void *ctx, const oa_solution_t *sol, const struct oa_gps_obs *gps)
{
    (void)ctx;
    (void)gps;
    last_status = sol->status;
}

static void setup_app(int record_raw, int j1939, int serial_on)
{
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.hal.serial_write = serial_on ? cap_serial : NULL;
    cfg.hal.can_send = cap_can;
    cfg.hal.on_solution = cap_solution;
    cfg.record_raw = (uint8_t)record_raw;
    cfg.can.j1939 = j1939 != 0;
    serial_len = 0;
    serial[0] = '\0';
    can_std = can_ext = 0;
    assert_int_equal(oa_app_init(&app, &cfg), OA_OK);
    oa_app_start(&app);
}

static void send_line(const char *body)
{
    unsigned char sum = 0;
    for (const char *p = body; *p; p++) {
        sum ^= (unsigned char)*p;
    }
    char line[128];
    int n = snprintf(line, sizeof line, "$%s*%02X\r\n", body, sum);
    for (int i = 0; i < n; i++) {
        oa_app_isr_uart_rx(&app, (uint8_t)line[i]);
    }
}

static void sample(uint32_t index)
{
    oa_app_isr_adc(&app, 2048, index);
    while (oa_app_poll(&app) != 0u) {
    }
}

static void test_record_raw_streams_inputs(void **state)
{
    (void)state;
    setup_app(1, 0, 1);
    assert_non_null(strstr(serial, "#oneaxis-log 1"));
    sample(0);
    assert_non_null(strstr(serial, "0 A 0 2048\n"));
    send_line("GPGGA,032000,2259.8008,N,12013.1000,E,1,08,1.1,39.7,M,18.3,M,,");
    sample(1);
    assert_non_null(strstr(serial, " N $GPGGA,032000,"));
    assert_int_equal(oa_app_counters(&app)->record_failures, 0);
}

static void test_checked_but_unparsable_sentence_is_counted(void **state)
{
    (void)state;
    setup_app(0, 0, 1);
    sample(0);
    sample(1);
    assert_false(last_status & OA_STATUS_INPUT_FAULT);
    send_line("GPRMC,xx2000,A,2259.8008,N,12013.1000,E,000.1,274.9,140502,003.1,W");
    sample(2);
    assert_int_equal(oa_app_counters(&app)->sentences_rejected, 1);
    assert_true(last_status & OA_STATUS_INPUT_FAULT);
    sample(3); /* nothing new: the flag goes again */
    assert_false(last_status & OA_STATUS_INPUT_FAULT);
}

static void test_j1939_frame_and_no_serial(void **state)
{
    (void)state;
    setup_app(0, 1, 0);
    for (uint32_t i = 0; i < 10; i++) {
        sample(i);
    }
    assert_int_equal(serial_len, 0);
    assert_int_equal(can_ext, 10); /* one VDS frame per sample */
    assert_int_equal(can_std, 10 * 2 + 3); /* motion + distance per sample, 3 at 1 Hz */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_record_raw_streams_inputs),
        cmocka_unit_test(test_checked_but_unparsable_sentence_is_counted),
        cmocka_unit_test(test_j1939_frame_and_no_serial),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
