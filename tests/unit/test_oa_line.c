/* Unit tests for oa_line: accepted sentences, every rejection reason with its own counter
 * (bad input changes nothing else and the reader resumes at the next '$'), and identical
 * output for a stream split at any byte boundary through the ISR ring. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "oa_line.h"
#include "oa_ring.h"

#define GOOD1 "$GPGGA,113258,3238.9148,N,10822.4466,W,2,08,1.1,1577.4,M,-24.6,M,,*4D"
#define GOOD2 "$PGRMV,-2.5,-1.1,0.3*58"

static char buf[OA_NMEA_LINE_MAX + 1];
static oa_line_t reader;
static char got[16][OA_NMEA_LINE_MAX + 1];
static int ngot;

static void setup_reader(bool allow_no_checksum)
{
    oa_line_config_t cfg;
    oa_line_default_config(&cfg);
    cfg.buffer = buf;
    cfg.buffer_size = sizeof buf;
    cfg.allow_no_checksum = allow_no_checksum;
    assert_int_equal(oa_line_init(&reader, &cfg), OA_OK);
    ngot = 0;
}

static void feed(const void *data, size_t n)
{
    const uint8_t *p = data;
    for (size_t i = 0; i < n; i++) {
        if (oa_line_feed(&reader, p[i]) == OA_LINE_SENTENCE) {
            size_t len = 0;
            const char *s = oa_line_sentence(&reader, &len);
            assert_non_null(s);
            assert_int_equal(strlen(s), len);
            if (ngot < 16) {
                memcpy(got[ngot], s, len + 1);
            }
            ngot++;
        }
    }
}

static void feed_str(const char *s)
{
    feed(s, strlen(s));
}

/* Runs GOOD1, the bad bytes, GOOD2 and checks: both good sentences come out, exactly one
 * rejection counted under reason, nothing else changed. */
static void check_bad(const void *bad, size_t n, oa_line_reject_t reason)
{
    setup_reader(false);
    feed_str(GOOD1 "\r\n");
    oa_line_counters_t before = *oa_line_counters(&reader);
    feed(bad, n);
    feed_str(GOOD2 "\r\n");
    const oa_line_counters_t *after = oa_line_counters(&reader);
    assert_int_equal(ngot, 2);
    assert_string_equal(got[0], GOOD1);
    assert_string_equal(got[1], GOOD2);
    for (int r = 0; r < OA_LINE_REJ_COUNT; r++) {
        assert_int_equal(after->rejected[r], before.rejected[r] + (r == (int)reason ? 1u : 0u));
    }
    assert_int_equal(after->sentences, before.sentences + 1u);
    assert_int_equal(after->no_checksum_accepted, 0);
    assert_int_equal(after->bytes, before.bytes + n + strlen(GOOD2) + 2u);
    assert_int_equal(oa_line_last_reject(&reader), reason);
}

static void test_init_checks(void **state)
{
    (void)state;
    oa_line_config_t cfg;
    oa_line_default_config(&cfg);
    assert_int_equal(cfg.max_len, OA_NMEA_LINE_MAX);
    assert_int_equal(cfg.allow_no_checksum, OA_NMEA_ALLOW_NO_CHECKSUM != 0);
    assert_int_equal(oa_line_init(&reader, &cfg), OA_ERR_INVAL); /* no buffer */
    cfg.buffer = buf;
    cfg.buffer_size = OA_NMEA_LINE_MAX; /* one short of max_len + NUL */
    assert_int_equal(oa_line_init(&reader, &cfg), OA_ERR_INVAL);
    cfg.buffer_size = sizeof buf;
    assert_int_equal(oa_line_init(&reader, &cfg), OA_OK);
}

static void test_accepts_lf_crlf_lowercase_hex(void **state)
{
    (void)state;
    setup_reader(false);
    feed_str(GOOD1 "\n" GOOD2 "\r\n" "$PGRMV,-2.5,-1.1,0.3*58\r\r\n");
    feed_str("$GPGSA,A,3,02,05,11,12,18,20,25,29,,,,,1.4,1.1,0.9*3d\r\n"); /* lower-case hex */
    assert_int_equal(ngot, 4);
    assert_string_equal(got[0], GOOD1);
    assert_string_equal(got[1], GOOD2);
    assert_string_equal(got[2], GOOD2);
    assert_int_equal(oa_line_counters(&reader)->sentences, 4);
    for (int r = 1; r < OA_LINE_REJ_COUNT; r++) {
        assert_int_equal(oa_line_counters(&reader)->rejected[r], 0);
    }
}

static void test_random_bytes(void **state)
{
    (void)state;
    uint8_t junk[300];
    uint32_t x = 12345;
    for (size_t i = 0; i < sizeof junk; i++) {
        do {
            x = x * 1103515245u + 12345u;
            junk[i] = (uint8_t)(x >> 16);
        } while (junk[i] == '$' || junk[i] == '!' || junk[i] == '\n' || junk[i] == '\r');
    }
    check_bad(junk, sizeof junk, OA_LINE_REJ_NO_DOLLAR);
}

static void test_nul_in_line(void **state)
{
    (void)state;
    static const uint8_t bad[] = "$GPGGA,11\0" "3258,3238.9148,N*00\r\n";
    check_bad(bad, sizeof bad - 1u, OA_LINE_REJ_NON_PRINTABLE);
}

static void test_nul_between_lines(void **state)
{
    (void)state;
    static const uint8_t bad[] = {0, 0, 0, 0};
    check_bad(bad, sizeof bad, OA_LINE_REJ_NO_DOLLAR);
}

static void test_10k_without_lf(void **state)
{
    (void)state;
    static uint8_t bad[10240];
    bad[0] = '$';
    for (size_t i = 1; i < sizeof bad; i++) {
        bad[i] = (uint8_t)('A' + i % 26u);
    }
    check_bad(bad, sizeof bad, OA_LINE_REJ_OVERLONG);
}

/* Exactly max_len passes, one byte more is overlong. */
static void test_one_byte_over_limit(void **state)
{
    (void)state;
    char line[OA_NMEA_LINE_MAX + 8];
    uint8_t sum = 0;
    size_t body = OA_NMEA_LINE_MAX - 4u; /* '$' + body + "*hh" == max_len */
    line[0] = '$';
    for (size_t i = 1; i <= body; i++) {
        line[i] = i == 1 ? 'X' : 'A';
        sum ^= (uint8_t)line[i];
    }
    snprintf(line + body + 1, 8, "*%02X\r\n", sum);
    assert_int_equal(strlen(line), OA_NMEA_LINE_MAX + 2u);
    setup_reader(false);
    feed_str(line);
    assert_int_equal(ngot, 1);
    assert_int_equal(strlen(got[0]), OA_NMEA_LINE_MAX);

    /* one more body byte (checksum unchanged by an extra pair? no: recompute) */
    char longer[OA_NMEA_LINE_MAX + 9];
    memcpy(longer, line, body + 1);
    longer[body + 1] = 'B';
    sum ^= (uint8_t)'B';
    snprintf(longer + body + 2, 8, "*%02X\r\n", sum);
    assert_int_equal(strlen(longer), OA_NMEA_LINE_MAX + 3u);
    check_bad(longer, strlen(longer), OA_LINE_REJ_OVERLONG);
}

static void test_wrong_checksum(void **state)
{
    (void)state;
    const char *bad = "$GPRMC,113259,A,3238.9145,N,10822.4482,W,005.0,246.3,181022,009.3,E*6E\r\n";
    check_bad(bad, strlen(bad), OA_LINE_REJ_BAD_CHECKSUM);
    const char *nothex = "$PGRMV,-2.5,-1.1,0.3*5G\r\n";
    check_bad(nothex, strlen(nothex), OA_LINE_REJ_BAD_CHECKSUM);
    const char *onedigit = "$PGRMV,-2.5,-1.1,0.3*5\r\n";
    check_bad(onedigit, strlen(onedigit), OA_LINE_REJ_BAD_CHECKSUM);
}

static void test_missing_checksum(void **state)
{
    (void)state;
    const char *bad = "$PGRMV,-2.5,-1.1,0.3\r\n";
    check_bad(bad, strlen(bad), OA_LINE_REJ_MISSING_CHECKSUM);
    /* accepted when configured, and counted as such */
    setup_reader(true);
    feed_str(bad);
    assert_int_equal(ngot, 1);
    assert_string_equal(got[0], "$PGRMV,-2.5,-1.1,0.3");
    assert_int_equal(oa_line_counters(&reader)->no_checksum_accepted, 1);
}

static void test_truncated_line(void **state)
{
    (void)state;
    const char *bad = "$GPRMC,113259,A,3238.91"; /* cut off: the next '$' starts over */
    check_bad(bad, strlen(bad), OA_LINE_REJ_TRUNCATED);
}

static void test_non_ascii(void **state)
{
    (void)state;
    const char *bad = "$GPGGA,113258,3238.9148\xb0,N*00\r\n";
    check_bad(bad, strlen(bad), OA_LINE_REJ_NON_PRINTABLE);
}

static void test_cr_only_line_ends(void **state)
{
    (void)state;
    /* a receiver ending lines with CR only: the line is discarded at the byte after CR */
    const char *bad = "$PGRMV,-2.5,-1.1,0.3*58\r";
    check_bad(bad, strlen(bad), OA_LINE_REJ_BARE_CR);
}

static void test_ais_lines_skipped(void **state)
{
    (void)state;
    const char *ais = "!AIVDM,1,1,,A,13aEOK?P00PD2wVMdLDRhgvL289?,0*26\r\n";
    check_bad(ais, strlen(ais), OA_LINE_REJ_AIS);
}

/* The same stream pushed through a 16-byte ISR ring in chunks of 1..16 bytes, drained
 * after each chunk, gives exactly the sentences of a straight feed. */
static void test_split_anywhere(void **state)
{
    (void)state;
    const char *stream = "xx" GOOD1 "\r\n$GPRMC,1\r" GOOD2 "\n" GOOD1 "\n" GOOD2 "\r\n";
    setup_reader(false);
    feed_str(stream);
    int ref_n = ngot;
    char ref[16][OA_NMEA_LINE_MAX + 1];
    memcpy(ref, got, sizeof ref);
    oa_line_counters_t ref_counters = *oa_line_counters(&reader);
    assert_int_equal(ref_n, 4); /* GOOD1, GOOD2, GOOD1, GOOD2; the CR-ended RMC is rejected */

    for (size_t chunk = 1; chunk <= 16; chunk++) {
        uint8_t ring_buf[16];
        oa_ring_t ring;
        oa_ring_config_t rcfg = {ring_buf, 1, 16};
        assert_int_equal(oa_ring_init(&ring, &rcfg), OA_OK);
        setup_reader(false);
        size_t n = strlen(stream);
        for (size_t pos = 0; pos < n; pos += chunk) {
            for (size_t k = pos; k < pos + chunk && k < n; k++) {
                assert_int_equal(oa_ring_push(&ring, &stream[k]), OA_OK);
            }
            uint8_t b;
            while (oa_ring_pop(&ring, &b) == OA_OK) {
                feed(&b, 1);
            }
        }
        assert_int_equal(ngot, ref_n);
        for (int i = 0; i < ref_n; i++) {
            assert_string_equal(got[i], ref[i]);
        }
        assert_memory_equal(oa_line_counters(&reader), &ref_counters, sizeof ref_counters);
    }
}

/* A UART overrun: the ISR ring (32 bytes) fills while the main loop is busy, the bytes
 * that do not fit are dropped and counted by the ring; the sentence they belonged to
 * fails its checksum and is counted by the reader; the reader resumes at the next '$'. */
static void test_uart_overrun(void **state)
{
    (void)state;
    uint8_t ring_buf[32];
    oa_ring_t ring;
    oa_ring_config_t rcfg = {ring_buf, 1, 32};
    assert_int_equal(oa_ring_init(&ring, &rcfg), OA_OK);
    setup_reader(false);
    const char *first = GOOD1 "\r\n";
    /* the ISR gets all of GOOD1 while the main loop drains nothing */
    for (const char *c = first; *c != '\0'; c++) {
        (void)oa_ring_push(&ring, c);
    }
    size_t dropped = strlen(first) - 32u;
    assert_int_equal(oa_ring_overruns(&ring), dropped);
    uint8_t b;
    while (oa_ring_pop(&ring, &b) == OA_OK) {
        feed(&b, 1);
    }
    /* the line is incomplete (its tail was lost): the next '$' discards it */
    for (const char *c = GOOD2 "\r\n"; *c != '\0'; c++) {
        assert_int_equal(oa_ring_push(&ring, c), OA_OK);
        assert_int_equal(oa_ring_pop(&ring, &b), OA_OK);
        feed(&b, 1);
    }
    assert_int_equal(ngot, 1);
    assert_string_equal(got[0], GOOD2);
    const oa_line_counters_t *c = oa_line_counters(&reader);
    assert_int_equal(c->rejected[OA_LINE_REJ_TRUNCATED], 1);
    for (int r = 1; r < OA_LINE_REJ_COUNT; r++) {
        if (r != OA_LINE_REJ_TRUNCATED) {
            assert_int_equal(c->rejected[r], 0);
        }
    }
    assert_int_equal(oa_ring_overruns(&ring), dropped); /* nothing more lost */
}

static void test_reject_names(void **state)
{
    (void)state;
    assert_string_equal(oa_line_reject_name(OA_LINE_REJ_OVERLONG), "overlong");
    assert_string_equal(oa_line_reject_name(OA_LINE_REJ_BAD_CHECKSUM), "bad_checksum");
    assert_string_equal(oa_line_reject_name(OA_LINE_REJ_COUNT), "unknown");
}

/* oa_line_feed_bytes (issue 16) against oa_line_feed on streams that hit every way out of its
 * body loop (an overlong line ending exactly at max_len and one byte past it, '$' and '*' in
 * a body, bad hex, CR alone, NUL, 8-bit bytes, AIS, junk between lines), each cut at every
 * split point: the same events in the same order, the same sentences, the same counters. */
typedef struct {
    char log[4096];
    size_t len;
} events_t;

static void log_event(events_t *e, const oa_line_t *r, oa_line_event_t ev, size_t at)
{
    int n;
    if (ev == OA_LINE_SENTENCE) {
        size_t len = 0;
        const char *text = oa_line_sentence(r, &len);
        n = snprintf(e->log + e->len, sizeof e->log - e->len, "%zu S %s\n", at, text);
    } else {
        n = snprintf(e->log + e->len, sizeof e->log - e->len, "%zu R %s\n", at,
                     oa_line_reject_name(oa_line_last_reject(r)));
    }
    e->len += (size_t)n < sizeof e->log - e->len ? (size_t)n : 0u;
}

static void test_feed_bytes_matches_feed(void **state)
{
    (void)state;
    char longest[OA_NMEA_LINE_MAX + 8];
    /* '$' + 90 'A' + "*hh": 94 bytes; then one with max_len bytes exactly, one a byte longer */
    memset(longest, 'A', sizeof longest);
    longest[0] = '$';
    static char stream[2048];
    size_t n = 0;
    const char *parts[] = {GOOD1, "\r\n", "junk\r\n", GOOD2, "\n", "$GPX*ZZ\r\n", "$GP$GPA*41\r\n",
                           "$GPA\rB\n", "!AIVDM,1*00\r\n", "$GP\x01GGA*00\r\n", "$GP\xC3GGA\n", "$GPGGA,1*3F*3F\n"};
    for (size_t i = 0; i < sizeof parts / sizeof parts[0]; i++) {
        size_t l = strlen(parts[i]);
        memcpy(stream + n, parts[i], l);
        n += l;
    }
    for (size_t extra = 0; extra < 3u; extra++) {
        size_t body = OA_NMEA_LINE_MAX - 3u - 1u + extra; /* '$' + body + "*hh" = max_len + extra */
        uint8_t sum = 0;
        memcpy(stream + n, longest, body + 1u);
        for (size_t k = 1; k <= body; k++) {
            sum ^= (uint8_t)'A';
        }
        n += body + 1u;
        n += (size_t)snprintf(stream + n, sizeof stream - n, "*%02X\r\n", sum);
    }
    stream[n++] = '\0';
    memcpy(stream + n, GOOD2 "\r\n$GPGGA,12", sizeof GOOD2 + 11u);
    n += sizeof GOOD2 + 11u;

    for (int policy = 0; policy < 2; policy++) {
        static events_t want, have;
        memset(&want, 0, sizeof want);
        setup_reader(policy != 0);
        for (size_t i = 0; i < n; i++) {
            oa_line_event_t ev = oa_line_feed(&reader, (uint8_t)stream[i]);
            if (ev != OA_LINE_MORE) {
                log_event(&want, &reader, ev, i);
            }
        }
        oa_line_counters_t want_counters = *oa_line_counters(&reader);
        assert_true(want_counters.sentences >= 3u);
        assert_int_equal(want_counters.rejected[OA_LINE_REJ_OVERLONG], 2);
        for (size_t cut = 0; cut <= n; cut++) {
            memset(&have, 0, sizeof have);
            setup_reader(policy != 0);
            size_t i = 0;
            while (i < n) {
                size_t end = i < cut ? cut : n; /* two calls' worth of input, split at cut */
                oa_line_event_t ev = OA_LINE_MORE;
                size_t used = oa_line_feed_bytes(&reader, (const uint8_t *)stream + i, end - i, &ev);
                assert_true(used >= 1u && used <= end - i);
                i += used;
                if (ev != OA_LINE_MORE) {
                    log_event(&have, &reader, ev, i - 1u);
                } else {
                    assert_int_equal(i, end);
                }
            }
            assert_string_equal(have.log, want.log);
            assert_memory_equal(oa_line_counters(&reader), &want_counters, sizeof want_counters);
        }
    }
    oa_line_event_t ev = OA_LINE_SENTENCE;
    assert_int_equal(oa_line_feed_bytes(&reader, (const uint8_t *)"", 0, &ev), 0);
    assert_int_equal(ev, OA_LINE_MORE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_checks),
        cmocka_unit_test(test_accepts_lf_crlf_lowercase_hex),
        cmocka_unit_test(test_random_bytes),
        cmocka_unit_test(test_nul_in_line),
        cmocka_unit_test(test_nul_between_lines),
        cmocka_unit_test(test_10k_without_lf),
        cmocka_unit_test(test_one_byte_over_limit),
        cmocka_unit_test(test_wrong_checksum),
        cmocka_unit_test(test_missing_checksum),
        cmocka_unit_test(test_truncated_line),
        cmocka_unit_test(test_non_ascii),
        cmocka_unit_test(test_cr_only_line_ends),
        cmocka_unit_test(test_ais_lines_skipped),
        cmocka_unit_test(test_split_anywhere),
        cmocka_unit_test(test_uart_overrun),
        cmocka_unit_test(test_reject_names),
        cmocka_unit_test(test_feed_bytes_matches_feed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
