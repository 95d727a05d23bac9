/* Unit tests for oa_checksum: the checksum of known sentences (from NMEA 0183 examples and the
 * Garmin manual), and the sentence finisher every writer ends a sentence with: "*HH" upper-case,
 * CR LF on request, a NUL, and nothing written when it does not fit or is not a sentence. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "oa_checksum.h"

static void test_known_checksums(void **state)
{
    (void)state;
    /* $GPGGA,...*47: the widely quoted example sentence */
    const char *gga = "GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,";
    assert_int_equal(oa_checksum_nmea(gga, strlen(gga)), 0x47);
    assert_int_equal(oa_checksum_nmea("PGRMO,,2", 8), 0x75);
    assert_int_equal(oa_checksum_nmea(NULL, 4), 0);
    assert_int_equal(oa_checksum_nmea("A", 0), 0);
}

static void test_finish_appends_checksum(void **state)
{
    (void)state;
    char buf[96];
    strcpy(buf, "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
    size_t len = strlen(buf);
    assert_int_equal(oa_checksum_finish(buf, len, sizeof buf, false), len + 3u);
    assert_string_equal(buf + len, "*47");

    strcpy(buf, "$PGRMO,,2");
    assert_int_equal(oa_checksum_finish(buf, 9, sizeof buf, true), 14u);
    assert_string_equal(buf, "$PGRMO,,2*75\r\n");

    /* a checksum with a letter: upper-case, as receivers send it (Python's XOR: 3B) */
    strcpy(buf, "$PGRMO,PGRME,1");
    assert_int_equal(oa_checksum_finish(buf, 14, sizeof buf, false), 17u);
    assert_string_equal(buf, "$PGRMO,PGRME,1*3B");
    strcpy(buf, "$PGRMV,-0.0,0.0,0.1");
    assert_int_equal(oa_checksum_finish(buf, strlen("$PGRMV,-0.0,0.0,0.1"), sizeof buf, false), 22u);
    assert_string_equal(buf, "$PGRMV,-0.0,0.0,0.1*70"); /* docs/log-format.md's example line */
}

static void test_finish_refuses_what_does_not_fit(void **state)
{
    (void)state;
    char buf[16];
    memset(buf, 'x', sizeof buf);
    memcpy(buf, "$ABCDEFGHIJK", 12);
    /* 12 + 3 = 15 characters and the NUL: exactly 16 fits, 15 does not */
    assert_int_equal(oa_checksum_finish(buf, 12, 15, false), 0u);
    assert_int_equal(buf[12], 'x');
    assert_int_equal(oa_checksum_finish(buf, 12, 16, false), 15u);
    assert_int_equal(buf[15], '\0');
    memcpy(buf, "$ABCDEFGHIJK", 12);
    assert_int_equal(oa_checksum_finish(buf, 12, 16, true), 0u); /* CR LF make it 17 with the NUL */
    assert_int_equal(oa_checksum_finish(NULL, 1, 16, false), 0u);
    assert_int_equal(oa_checksum_finish(buf, 0, 16, false), 0u);
    buf[0] = 'G';
    assert_int_equal(oa_checksum_finish(buf, 5, 16, false), 0u); /* not a sentence: no '$' */
    strcpy(buf, "$");
    assert_int_equal(oa_checksum_finish(buf, 1, 16, false), 4u);
    assert_string_equal(buf, "$*00");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_checksums),
        cmocka_unit_test(test_finish_appends_checksum),
        cmocka_unit_test(test_finish_refuses_what_does_not_fit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
