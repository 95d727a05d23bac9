/* Unit tests for oa_garmin: the set-up sentences are the ones Garmin's specification gives,
 * each passes the firmware's own line reader (checksum verified), and a short buffer gets
 * whole sentences only plus the size it needs. (tests/conformance checks them with pynmea2.) */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "oa_garmin.h"
#include "oa_line.h"

static void test_default_setup(void **state)
{
    (void)state;
    oa_garmin_config_t cfg;
    oa_garmin_default_config(&cfg);
    char buf[128];
    size_t len = 0;
    assert_int_equal(oa_garmin_setup(&cfg, buf, sizeof buf, &len), OA_OK);
    assert_int_equal(strlen(buf), len);

    /* through the line reader: each line accepted, so each checksum is right */
    char lbuf[OA_NMEA_LINE_MAX + 1];
    oa_line_config_t lcfg;
    oa_line_default_config(&lcfg);
    lcfg.buffer = lbuf;
    lcfg.buffer_size = sizeof lbuf;
    oa_line_t reader;
    assert_int_equal(oa_line_init(&reader, &lcfg), OA_OK);
    const char *expect[] = {"PGRMO,,2", "PGRMO,GPGGA,1", "PGRMO,PGRMV,1", "PGRMC1,1"};
    size_t n = 0;
    for (size_t i = 0; i < len; i++) {
        if (oa_line_feed(&reader, (uint8_t)buf[i]) == OA_LINE_SENTENCE) {
            const char *s = oa_line_sentence(&reader, NULL);
            assert_true(n < 4);
            assert_int_equal(s[0], '$');
            assert_memory_equal(s + 1, expect[n], strlen(expect[n]));
            assert_int_equal(s[1 + strlen(expect[n])], '*');
            n++;
        }
    }
    assert_int_equal(n, 4);
    assert_int_equal(oa_line_counters(&reader)->sentences, 4);
}

static void test_known_checksum(void **state)
{
    (void)state;
    char buf[32];
    size_t len = 0;
    assert_int_equal(oa_garmin_sentence("PGRMO,,2", buf, sizeof buf, &len), OA_OK);
    /* XOR of "PGRMO,,2" computed here byte by byte */
    uint8_t sum = 0;
    for (const char *c = "PGRMO,,2"; *c != '\0'; c++) {
        sum ^= (uint8_t)*c;
    }
    char expect[32];
    static const char hex[] = "0123456789ABCDEF";
    memcpy(expect, "$PGRMO,,2*", 10);
    expect[10] = hex[sum >> 4];
    expect[11] = hex[sum & 15u];
    memcpy(expect + 12, "\r\n", 3);
    assert_string_equal(buf, expect);
    assert_int_equal(len, 14);
}

static void test_short_buffer(void **state)
{
    (void)state;
    oa_garmin_config_t cfg;
    oa_garmin_default_config(&cfg);
    char big[128];
    size_t need = 0;
    assert_int_equal(oa_garmin_setup(&cfg, big, sizeof big, &need), OA_OK);
    char small[20];
    size_t len = 0;
    assert_int_equal(oa_garmin_setup(&cfg, small, sizeof small, &len), OA_ERR_FULL);
    assert_int_equal(len, need);
    assert_string_equal(small, "$PGRMO,,2*75\r\n"); /* the whole first sentence only */
    assert_memory_equal(small, big, strlen(small));
}

static void test_period(void **state)
{
    (void)state;
    oa_garmin_config_t cfg;
    oa_garmin_default_config(&cfg);
    cfg.disable_all_first = false;
    cfg.enable_gga = false;
    cfg.enable_pgrmv = false;
    cfg.output_period_s = 900;
    char buf[64];
    size_t len = 0;
    assert_int_equal(oa_garmin_setup(&cfg, buf, sizeof buf, &len), OA_OK);
    assert_memory_equal(buf, "$PGRMC1,900*", 12);
    cfg.output_period_s = 901;
    assert_int_equal(oa_garmin_setup(&cfg, buf, sizeof buf, &len), OA_ERR_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_setup),
        cmocka_unit_test(test_known_checksum),
        cmocka_unit_test(test_short_buffer),
        cmocka_unit_test(test_period),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
