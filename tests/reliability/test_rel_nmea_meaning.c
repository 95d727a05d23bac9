/* Issue 14 item 4: what an NMEA sentence means, not only whether it parses.
 *
 * Before the fix: GGA quality 6-9 (dead reckoning, manual, simulator; gpsd: no fix for 9) and
 * RMC 'A' with mode N counted as a valid fix; 310299 and 290223 were dates; second 60 was
 * accepted at any minute (and 23:59:60 -> 00:00:00 was a time jump); a last line ended by a
 * CR alone was dropped uncounted; $PGRMV,100000,... parsed and saturated to 46 340.95 m/s.
 * Each test here failed before its fix. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "oa_align.h"
#include "oa_line.h"
#include "oa_nmea.h"
#include "align_feed.h"

/* "$body*hh" into line; its length. */
static size_t sentence(char *line, size_t cap, const char *body)
{
    uint8_t sum = 0;
    for (const char *p = body; *p != '\0'; p++) {
        sum ^= (uint8_t)*p;
    }
    return (size_t)snprintf(line, cap, "$%s*%02X", body, sum);
}

/* Parse one body: OA_OK or the reject reason. */
static oa_nmea_reject_t parse(const char *body, oa_nmea_sentence_t *s)
{
    char line[128];
    size_t n = sentence(line, sizeof line, body);
    if (oa_nmea_parse(&parser, line, n, s) == OA_OK) {
        return OA_NMEA_REJ_NONE;
    }
    return oa_nmea_last_reject(&parser, NULL);
}

/* Second k from 12:00:00 with a GGA of quality q: the epoch of second k - 1 it closes. */
static int gga_second(uint32_t k, int q, oa_gps_obs_t *obs)
{
    char body[100];
    snprintf(body, sizeof body, "GPGGA,12%02u%02u.00,2259.8473,N,12013.1988,E,%d,09,1.1,38.7,M,18.3,M,,",
             (unsigned)(k / 60u), (unsigned)(k % 60u), q);
    return feed(body, k * 10u, obs);
}

static void test_gga_quality_6_to_9_is_no_fix(void **state)
{
    (void)state;
    oa_gps_obs_t obs;
    setup_align();
    for (int q = 0; q <= 9; q++) {
        (void)gga_second(2u * (uint32_t)q, q, &obs);
        assert_int_equal(gga_second(2u * (uint32_t)q + 1u, 1, &obs), 1); /* closes the quality-q second */
        assert_int_equal(obs.fix_valid, q >= 1 && q <= 5);
    }
    assert_int_equal(oa_align_counters(&align)->fix_not_gnss, 4); /* 6, 7, 8, 9; 0 is an ordinary no-fix */
}

static void test_rmc_mode_not_gnss_is_no_fix(void **state)
{
    (void)state;
    setup_align();
    oa_gps_obs_t obs;
    const char modes[] = "ADEFMNPRSV";
    for (unsigned i = 0; i < sizeof modes - 1u; i++) {
        char body[120];
        snprintf(body, sizeof body, "GPRMC,1200%02u.00,A,2259.8473,N,12013.1988,E,038.9,63.0,170626,,,%c", 2u * i,
                 modes[i]);
        (void)feed(body, 20u * i, &obs);
        snprintf(body, sizeof body, "GPRMC,1200%02u.00,A,2259.8473,N,12013.1988,E,038.9,63.0,170626,,,A",
                 2u * i + 1u);
        assert_int_equal(feed(body, 20u * i + 10u, &obs), 1);
        int gnss = strchr("EMNSV", modes[i]) == NULL;
        assert_int_equal(obs.fix_valid, gnss);
    }
    assert_int_equal(oa_align_counters(&align)->fix_not_gnss, 5);
    /* NMEA 4.1: mode A but navigational status V (not valid) is no fix either; S is a fix */
    const char stat[] = "SV";
    for (unsigned i = 0; i < 2u; i++) {
        char body[120];
        snprintf(body, sizeof body, "GPRMC,1201%02u.00,A,2259.8473,N,12013.1988,E,038.9,63.0,170626,,,A,%c", 2u * i,
                 stat[i]);
        (void)feed(body, 400u + 20u * i, &obs);
        snprintf(body, sizeof body, "GPRMC,1201%02u.00,A,2259.8473,N,12013.1988,E,038.9,63.0,170626,,,A",
                 2u * i + 1u);
        assert_int_equal(feed(body, 400u + 20u * i + 10u, &obs), 1);
        assert_int_equal(obs.fix_valid, stat[i] == 'S');
    }
    assert_int_equal(oa_align_counters(&align)->fix_not_gnss, 6);
}

static void test_impossible_dates_refused(void **state)
{
    (void)state;
    setup_align();
    oa_nmea_sentence_t s;
    static const char *const bad[] = {"310299", "290223", "310426", "300226", "310626", "000000", "320126", "001326",
                                      "290299", "290201"};
    static const char *const good[] = {"290224", "290200", "290296", "311226", "300426", "280223", "010100"};
    char body[120];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(body, sizeof body, "GPRMC,120000.00,A,2259.8473,N,12013.1988,E,038.9,63.0,%s,,,A", bad[i]);
        assert_int_equal(parse(body, &s), OA_NMEA_REJ_OUT_OF_RANGE);
    }
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        snprintf(body, sizeof body, "GPRMC,120000.00,A,2259.8473,N,12013.1988,E,038.9,63.0,%s,,,A", good[i]);
        assert_int_equal(parse(body, &s), OA_NMEA_REJ_NONE);
    }
    assert_int_equal(parse("GPRMC,120000.00,A,2259.8473,N,12013.1988,E,038.9,63.0,290224,,,A", &s), 0);
    assert_int_equal(s.u.rmc.date.year, 2024);
    assert_int_equal(s.u.rmc.date.month, 2);
    assert_int_equal(s.u.rmc.date.day, 29);
}

static void test_leap_second_only_at_23_59_60(void **state)
{
    (void)state;
    setup_align();
    oa_nmea_sentence_t s;
    static const char *const bad[] = {"123460.00", "235860", "225960.50", "000060", "235961"};
    char body[120];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(body, sizeof body, "GPGGA,%s,2259.8473,N,12013.1988,E,1,09,1.1,38.7,M,18.3,M,,", bad[i]);
        assert_int_equal(parse(body, &s), OA_NMEA_REJ_OUT_OF_RANGE);
    }
    assert_int_equal(parse("GPGGA,235960.25,2259.8473,N,12013.1988,E,1,09,1.1,38.7,M,18.3,M,,", &s), 0);
    assert_int_equal(s.u.gga.time.ms, 86400250u);

    /* 23:59:58, :59, :60, 00:00:00, :01 a second apart on the sample clock: four epochs, one
     * midnight, no step (before: 00:00:00 was "0 s on" from 86 400 and held as a jump) */
    setup_align();
    oa_gps_obs_t obs;
    static const char *const times[] = {"235958", "235959", "235960", "000000", "000001", "000002"};
    int closed = 0;
    for (uint32_t i = 0; i < 6u; i++) {
        snprintf(body, sizeof body, "GPRMC,%s.00,A,2259.8473,N,12013.1988,E,038.9,63.0,311216,,,A", times[i]);
        int r = feed(body, 10u * i, &obs);
        closed += r == 1;
        if (r == 1) {
            assert_int_equal(obs.fix_valid, 1);
            assert_true(obs.have & OA_OBS_HAVE_SPEED); /* the acceleration limit took the speed */
        }
    }
    const oa_align_counters_t *ac = oa_align_counters(&align);
    assert_int_equal(closed, 5);
    assert_int_equal(ac->time_jumps, 0);
    assert_int_equal(ac->time_backwards, 0);
    assert_int_equal(ac->epochs_time_refused, 0);
    assert_int_equal(ac->accel_over_max, 0);
    assert_int_equal(ac->midnights, 1);
}

static void test_speed_fields_out_of_range(void **state)
{
    (void)state;
    setup_align();
    oa_nmea_sentence_t s;
    uint8_t field = 0;
    assert_int_equal(parse("PGRMV,100000,100000,0", &s), OA_NMEA_REJ_OUT_OF_RANGE);
    (void)oa_nmea_last_reject(&parser, &field);
    assert_int_equal(field, 1);
    assert_int_equal(parse("PGRMV,1.0,-1000.0,0", &s), OA_NMEA_REJ_OUT_OF_RANGE);
    assert_int_equal(parse("PGRMV,1.0,2.0,1000", &s), OA_NMEA_REJ_OUT_OF_RANGE);
    assert_int_equal(parse("PGRMV,999.99,-999.99,-999.99", &s), 0);
    uint32_t flags = 0;
    oa_q32_t v = oa_nmea_pgrmv_speed_q32(&s.u.pgrmv, &flags);
    assert_int_equal(flags, 0); /* no saturation left to hide behind */
    assert_true(v > OA_Q32_FROM_INT(1414) && v < OA_Q32_FROM_INT(1415));
    assert_int_equal(parse("PGRMV,0999.9,-00012.5,0", &s), 0); /* leading zeros are not digits of the bound */
    assert_int_equal(parse("GPRMC,120000.00,A,2259.8473,N,12013.1988,E,10000.0,63.0,170626,,,A", &s),
                     OA_NMEA_REJ_OUT_OF_RANGE);
    assert_int_equal(parse("GPRMC,120000.00,A,2259.8473,N,12013.1988,E,9999.99,63.0,170626,,,A", &s), 0);
    assert_int_equal(parse("GPVTG,63.0,T,,M,10000,N,,K,A", &s), OA_NMEA_REJ_OUT_OF_RANGE);
    assert_int_equal(parse("GPVTG,63.0,T,,M,,N,10000.0,K,A", &s), OA_NMEA_REJ_OUT_OF_RANGE);
    assert_int_equal(parse("GPVTG,63.0,T,,M,9999.9,N,9999.9,K,A", &s), 0);
    assert_int_equal(parse("GPVTG,63.0,,10000,", &s), OA_NMEA_REJ_OUT_OF_RANGE); /* NMEA 1.5 form */
    assert_int_equal(oa_nmea_counters(&parser)->rejected[OA_NMEA_REJ_OUT_OF_RANGE], 7);
}

/* Feed bytes; the number of sentences. */
static unsigned feed_bytes(oa_line_t *r, const char *bytes)
{
    unsigned n = 0;
    for (const char *p = bytes; *p != '\0'; p++) {
        n += oa_line_feed(r, (uint8_t)*p) == OA_LINE_SENTENCE;
    }
    return n;
}

static void test_last_line_without_lf_counted(void **state)
{
    (void)state;
    char buf[OA_NMEA_LINE_MAX + 1];
    oa_line_config_t cfg;
    oa_line_default_config(&cfg);
    cfg.buffer = buf;
    cfg.buffer_size = sizeof buf;
    oa_line_t r;
    char a[100], b[100], text[300];
    sentence(a, sizeof a, "GPGGA,120000.00,2259.8473,N,12013.1988,E,1,09,1.1,38.7,M,18.3,M,,");
    sentence(b, sizeof b, "GPGGA,120001.00,2259.8473,N,12013.1988,E,1,09,1.1,38.7,M,18.3,M,,");

    /* a CR-only last line */
    assert_int_equal(oa_line_init(&r, &cfg), OA_OK);
    snprintf(text, sizeof text, "%s\r\n%s\r", a, b);
    assert_int_equal(feed_bytes(&r, text), 1);
    assert_int_equal(oa_line_end(&r), OA_LINE_REJECTED);
    assert_int_equal(oa_line_last_reject(&r), OA_LINE_REJ_BARE_CR);
    assert_int_equal(oa_line_counters(&r)->rejected[OA_LINE_REJ_BARE_CR], 1);
    assert_int_equal(oa_line_end(&r), OA_LINE_MORE); /* counted once */

    /* no line end at all, and a file that ends cleanly */
    assert_int_equal(oa_line_init(&r, &cfg), OA_OK);
    snprintf(text, sizeof text, "%s\r\n%s", a, b);
    assert_int_equal(feed_bytes(&r, text), 1);
    assert_int_equal(oa_line_end(&r), OA_LINE_REJECTED);
    assert_int_equal(oa_line_last_reject(&r), OA_LINE_REJ_TRUNCATED);
    assert_int_equal(oa_line_init(&r, &cfg), OA_OK);
    snprintf(text, sizeof text, "%s\r\n%s\r\n", a, b);
    assert_int_equal(feed_bytes(&r, text), 2);
    assert_int_equal(oa_line_end(&r), OA_LINE_MORE);
    const oa_line_counters_t *c = oa_line_counters(&r);
    for (int k = 1; k < OA_LINE_REJ_COUNT; k++) {
        assert_int_equal(c->rejected[k], 0);
    }
    /* the reader takes a new input after its end */
    assert_int_equal(feed_bytes(&r, a), 0);
    assert_int_equal(feed_bytes(&r, "\n"), 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gga_quality_6_to_9_is_no_fix),  cmocka_unit_test(test_rmc_mode_not_gnss_is_no_fix),
        cmocka_unit_test(test_impossible_dates_refused),      cmocka_unit_test(test_leap_second_only_at_23_59_60),
        cmocka_unit_test(test_speed_fields_out_of_range),     cmocka_unit_test(test_last_line_without_lf_counted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
