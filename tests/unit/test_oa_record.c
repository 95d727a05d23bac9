/* Unit tests for oa_record: exact lines of the log format, whole-or-nothing writes, rejections. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "oa_record.h"

static void init10(oa_record_t *rec)
{
    oa_record_config_t cfg;
    oa_record_default_config(&cfg);
    assert_int_equal(cfg.sample_rate_hz, OA_SAMPLE_RATE_HZ);
    cfg.sample_rate_hz = 10;
    assert_int_equal(oa_record_init(rec, &cfg), OA_OK);
}

static void test_config_range(void **state)
{
    (void)state;
    oa_record_t rec;
    oa_record_config_t cfg = {0};
    assert_int_equal(oa_record_init(&rec, &cfg), OA_ERR_INVAL);
    cfg.sample_rate_hz = 1000001u;
    assert_int_equal(oa_record_init(&rec, &cfg), OA_ERR_INVAL);
    cfg.sample_rate_hz = 1000000u;
    assert_int_equal(oa_record_init(&rec, &cfg), OA_OK);
    assert_int_equal(rec.sample_period_us, 1);
}

static void test_header_and_adc_lines(void **state)
{
    (void)state;
    oa_record_t rec;
    char buf[OA_RECORD_LINE_MAX];
    size_t len = 0;
    init10(&rec);
    assert_int_equal(oa_record_header(&rec, buf, sizeof buf, &len), OA_OK);
    assert_int_equal(len, strlen("#oneaxis-log 1\n"));
    assert_memory_equal(buf, "#oneaxis-log 1\n", len);
    assert_int_equal(oa_record_adc(&rec, 0, 2048, buf, sizeof buf, &len), OA_OK);
    assert_int_equal(len, strlen("0 A 0 2048\n"));
    assert_memory_equal(buf, "0 A 0 2048\n", len);
    /* the largest index and code: the time stamp needs more than 32 bits */
    assert_int_equal(oa_record_adc(&rec, UINT32_MAX, UINT16_MAX, buf, sizeof buf, &len), OA_OK);
    const char *want = "429496729500000 A 4294967295 65535\n";
    assert_int_equal(len, strlen(want));
    assert_memory_equal(buf, want, len);
    assert_int_equal(rec.lines_written, 3);
}

static void test_nmea_line(void **state)
{
    (void)state;
    oa_record_t rec;
    char buf[OA_RECORD_LINE_MAX];
    size_t len = 0;
    const char *gga = "$GPGGA,032000,2259.8008,N,12013.1000,E,1,08,1.1,39.7,M,18.3,M,,*70";
    init10(&rec);
    assert_int_equal(oa_record_nmea(&rec, 20, gga, strlen(gga), buf, sizeof buf, &len), OA_OK);
    assert_int_equal(len, strlen("2000000 N ") + strlen(gga) + 1);
    assert_memory_equal(buf, "2000000 N ", 10);
    assert_memory_equal(buf + 10, gga, strlen(gga));
    assert_int_equal(buf[len - 1], '\n');
}

/* A PPS edge: "<t_us> P" stamped with the samples taken before it, nothing after the type. */
static void test_pps_line(void **state)
{
    (void)state;
    oa_record_t rec;
    char buf[OA_RECORD_LINE_MAX];
    size_t len = 0;
    init10(&rec);
    assert_int_equal(oa_record_pps(&rec, 20, buf, sizeof buf, &len), OA_OK);
    assert_int_equal(len, strlen("2000000 P\n"));
    assert_memory_equal(buf, "2000000 P\n", len);
    assert_int_equal(oa_record_pps(&rec, 20, buf, 5, &len), OA_ERR_FULL);
    assert_int_equal(len, 0);
}

static void test_whole_line_or_nothing(void **state)
{
    (void)state;
    oa_record_t rec;
    char buf[16];
    size_t len = 99;
    init10(&rec);
    memset(buf, 'x', sizeof buf);
    /* "12345600000 A 123456 4095\n" is 26 bytes: does not fit in 16 */
    assert_int_equal(oa_record_adc(&rec, 123456, 4095, buf, sizeof buf, &len), OA_ERR_FULL);
    assert_int_equal(len, 0);
    assert_int_equal(rec.rejected_no_room, 1);
    for (size_t i = 0; i < sizeof buf; i++) {
        assert_int_equal(buf[i], 'x');
    }
    assert_int_equal(rec.lines_written, 0);
}

static void test_bad_nmea_rejected_and_counted(void **state)
{
    (void)state;
    oa_record_t rec;
    char buf[OA_RECORD_LINE_MAX];
    char longline[OA_NMEA_LINE_MAX + 2];
    size_t len = 0;
    init10(&rec);
    assert_int_equal(oa_record_nmea(&rec, 1, "", 0, buf, sizeof buf, &len), OA_ERR_SYNTAX);
    assert_int_equal(oa_record_nmea(&rec, 1, "$GP\nGGA", 7, buf, sizeof buf, &len), OA_ERR_SYNTAX);
    assert_int_equal(oa_record_nmea(&rec, 1, "$GP\x80", 4, buf, sizeof buf, &len), OA_ERR_SYNTAX);
    memset(longline, 'A', sizeof longline);
    assert_int_equal(oa_record_nmea(&rec, 1, longline, OA_NMEA_LINE_MAX + 1u, buf, sizeof buf, &len),
                     OA_ERR_SYNTAX);
    assert_int_equal(rec.rejected_bad_line, 4);
    assert_int_equal(rec.lines_written, 0);
    /* the longest accepted line fits OA_RECORD_LINE_MAX with the largest time stamp */
    assert_int_equal(oa_record_nmea(&rec, UINT32_MAX, longline, OA_NMEA_LINE_MAX, buf, sizeof buf, &len), OA_OK);
    assert_true(len <= OA_RECORD_LINE_MAX);
}

/* U records: any bytes (CR CR LF, NUL, 8-bit), hex, whole or nothing, 1..OA_RECORD_UART_MAX. */
static void test_uart_line(void **state)
{
    (void)state;
    oa_record_t rec;
    char buf[OA_RECORD_UART_LINE_MAX];
    size_t len = 0;
    init10(&rec);
    static const uint8_t crcrlf[] = {'*', '7', '0', '\r', '\r', '\n', 0x00, 0xff};
    assert_int_equal(oa_record_uart(&rec, 3, crcrlf, sizeof crcrlf, buf, sizeof buf, &len), OA_OK);
    const char *want = "300000 U 2a37300d0d0a00ff\n";
    assert_int_equal(len, strlen(want));
    assert_memory_equal(buf, want, len);
    uint8_t big[OA_RECORD_UART_MAX + 1u];
    memset(big, 0xab, sizeof big);
    assert_int_equal(oa_record_uart(&rec, 1, big, 0, buf, sizeof buf, &len), OA_ERR_SYNTAX);
    assert_int_equal(oa_record_uart(&rec, 1, big, sizeof big, buf, sizeof buf, &len), OA_ERR_SYNTAX);
    assert_int_equal(rec.rejected_bad_line, 2);
    /* the longest, at the largest stamp, fits OA_RECORD_UART_LINE_MAX; one byte less of room: nothing */
    assert_int_equal(oa_record_uart(&rec, UINT32_MAX, big, OA_RECORD_UART_MAX, buf, sizeof buf, &len), OA_OK);
    assert_true(len <= OA_RECORD_UART_LINE_MAX);
    size_t whole = len;
    memset(buf, 'x', sizeof buf);
    assert_int_equal(oa_record_uart(&rec, UINT32_MAX, big, OA_RECORD_UART_MAX, buf, whole - 1u, &len), OA_ERR_FULL);
    assert_int_equal(len, 0);
    assert_int_equal(buf[0], 'x');
    assert_int_equal(rec.rejected_no_room, 1);
    assert_int_equal(rec.lines_written, 2);
}

/* The explicit-time lines the host's writers use (tools/oneaxis/lib_log): exact text, the hex
 * spellings, the format's limits (N up to 160 characters, U 1..256 bytes), whole or nothing. */
static void test_explicit_time_lines(void **state)
{
    (void)state;
    char buf[OA_RECORD_UART_LINE_MAX + 8];
    size_t n = oa_record_line_adc(18446744073709551615ull, 7, 4095, buf, sizeof buf);
    assert_int_equal(n, strlen("18446744073709551615 A 7 4095\n"));
    assert_memory_equal(buf, "18446744073709551615 A 7 4095\n", n);
    const uint8_t gyro[OA_RECORD_GYRO_BYTES] = {0xff, 0x9c, 0x00, 0x63};
    n = oa_record_line_gyro(100000, 1, gyro, OA_RECORD_HEX_UPPER, buf, sizeof buf);
    assert_memory_equal(buf, "100000 G 1 FF9C0063\n", n);
    n = oa_record_line_gyro(100000, 1, gyro, OA_RECORD_HEX_LOWER, buf, sizeof buf);
    assert_memory_equal(buf, "100000 G 1 ff9c0063\n", n);
    const uint8_t raw[3] = {0x00, 0x0d, 0xab};
    n = oa_record_line_uart(5, raw, 3, OA_RECORD_HEX_UPPER, buf, sizeof buf);
    assert_memory_equal(buf, "5 U 000DAB\n", n);
    assert_int_equal(n, strlen("5 U 000DAB\n"));
    assert_int_equal(oa_record_line_uart(5, raw, 0, OA_RECORD_HEX_LOWER, buf, sizeof buf), 0);
    uint8_t big[OA_RECORD_UART_MAX + 1];
    memset(big, 0x41, sizeof big);
    assert_int_equal(oa_record_line_uart(5, big, OA_RECORD_UART_MAX, OA_RECORD_HEX_LOWER, buf, sizeof buf),
                     4u + 2u * OA_RECORD_UART_MAX + 1u);
    assert_int_equal(oa_record_line_uart(5, big, OA_RECORD_UART_MAX + 1u, OA_RECORD_HEX_LOWER, buf, sizeof buf), 0);
    n = oa_record_line_pps(2000000, buf, sizeof buf);
    assert_memory_equal(buf, "2000000 P\n", n);
    assert_int_equal(n, 10);
    n = oa_record_line_prefix(42, 'T', buf, sizeof buf);
    assert_memory_equal(buf, "42 T ", n);
    assert_int_equal(n, 5);

    /* N: the format's 160 characters (longer than the board's own lines), printable only */
    char s[OA_RECORD_NMEA_MAX + 2];
    memset(s, 'x', sizeof s);
    s[0] = '$';
    assert_int_equal(oa_record_line_nmea(9, s, OA_RECORD_NMEA_MAX, buf, sizeof buf), 4u + OA_RECORD_NMEA_MAX + 1u);
    assert_int_equal(buf[4u + OA_RECORD_NMEA_MAX], '\n');
    assert_int_equal(oa_record_line_nmea(9, s, OA_RECORD_NMEA_MAX + 1u, buf, sizeof buf), 0);
    s[3] = '\r';
    assert_int_equal(oa_record_line_nmea(9, s, 10, buf, sizeof buf), 0);
    assert_int_equal(oa_record_line_nmea(9, s, 0, buf, sizeof buf), 0);
    assert_int_equal(oa_record_line_nmea(9, "$A", 2, NULL, 64), 0);

    /* whole or nothing: one byte short writes nothing */
    memset(buf, '#', sizeof buf);
    assert_int_equal(oa_record_line_nmea(9, "$AB", 3, buf, 7), 0); /* "9 N $AB\n" is 8 */
    assert_int_equal(buf[0], '#');
    assert_int_equal(oa_record_line_nmea(9, "$AB", 3, buf, 8), 8);
    assert_int_equal(oa_record_line_adc(0, 0, 0, buf, 5), 0);
    assert_int_equal(oa_record_line_adc(0, 0, 0, buf, 8), 8);
    assert_int_equal(oa_record_line_pps(0, buf, 3), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_explicit_time_lines),
        cmocka_unit_test(test_config_range),
        cmocka_unit_test(test_header_and_adc_lines),
        cmocka_unit_test(test_nmea_line),
        cmocka_unit_test(test_pps_line),
        cmocka_unit_test(test_whole_line_or_nothing),
        cmocka_unit_test(test_bad_nmea_rejected_and_counted),
        cmocka_unit_test(test_uart_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
