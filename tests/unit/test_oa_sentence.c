/* Unit tests of oa_sentence: the $POAX serial output sentence. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "oa_checksum.h"
#include "oa_fix.h"
#include "oa_sentence.h"
#include "pack_values.h"
#include "ref_sentence_v1.h"

static oa_q32_t dec(int64_t value, uint8_t scale)
{
    uint32_t flags = 0;
    return oa_q32_from_decimal(value, scale, &flags);
}

static oa_sentence_t make_encoder(uint8_t distance_decimals)
{
    oa_sentence_config_t cfg;
    oa_sentence_default_config(&cfg);
    cfg.distance_decimals = distance_decimals;
    oa_sentence_t enc;
    assert_int_equal(oa_sentence_init(&enc, &cfg), OA_OK);
    return enc;
}

static oa_solution_t base_solution(void)
{
    oa_solution_t sol;
    memset(&sol, 0, sizeof sol);
    sol.utc_ms = 45296789u; /* 12:34:56.789 */
    sol.speed_mps = dec(12345, 3);
    sol.distance_m = dec(98765, 2);
    sol.bias_mps2 = dec(-1234, 4);
    sol.speed_sigma_mps = dec(50, 3);
    sol.status = OA_STATUS_GPS_VALID | OA_STATUS_BIAS_UNCONVERGED;
    sol.resets = 2;
    sol.epochs = 7;
    return sol;
}

/* The checksum computed here from the characters between '$' and '*', as two hex digits. */
static void assert_checksum_valid(const char *s, size_t len)
{
    assert_true(len >= 6u);
    assert_int_equal(s[0], '$');
    assert_int_equal(s[len - 2u], '\r');
    assert_int_equal(s[len - 1u], '\n');
    assert_int_equal(s[len - 5u], '*');
    unsigned sum = 0;
    for (size_t i = 1; i < len - 5u; i++) {
        assert_true(s[i] != '*' && s[i] != '$');
        sum ^= (unsigned char)s[i];
    }
    char hex[3];
    snprintf(hex, sizeof hex, "%02X", sum);
    assert_memory_equal(&s[len - 4u], hex, 2);
}

/* The body between "$POAX," and "*": what the fields say. */
static void assert_body(const char *s, size_t len, const char *body)
{
    assert_true(len > 11u);
    assert_memory_equal(s, "$POAX,", 6);
    size_t body_len = len - 6u - 5u;
    assert_int_equal(body_len, strlen(body));
    assert_memory_equal(s + 6, body, body_len);
}

static size_t encode(oa_sentence_t *enc, const oa_solution_t *sol, char *buf)
{
    size_t len = oa_sentence_encode(enc, sol, buf, OA_SENTENCE_BUF_SIZE);
    assert_true(len > 0u);
    assert_int_equal(strlen(buf), len);
    assert_checksum_valid(buf, len);
    return len;
}

static void test_config_defaults_and_rejections(void **state)
{
    (void)state;
    oa_sentence_config_t cfg;
    oa_sentence_default_config(&cfg);
    assert_int_equal(cfg.rate_hz, OA_SENTENCE_RATE_HZ);
    assert_int_equal(cfg.distance_decimals, OA_SENTENCE_DISTANCE_DECIMALS);
    oa_sentence_t enc;
    const uint8_t bad_rates[] = {0, OA_SAMPLE_RATE_HZ + 1};
    for (size_t i = 0; i < sizeof bad_rates; i++) {
        oa_sentence_config_t c = cfg;
        c.rate_hz = bad_rates[i];
        assert_int_equal(oa_sentence_init(&enc, &c), OA_ERR_INVAL);
    }
    const uint8_t bad_decimals[] = {0, 4};
    for (size_t i = 0; i < sizeof bad_decimals; i++) {
        oa_sentence_config_t c = cfg;
        c.distance_decimals = bad_decimals[i];
        assert_int_equal(oa_sentence_init(&enc, &c), OA_ERR_INVAL);
    }
    assert_int_equal(oa_sentence_init(NULL, &cfg), OA_ERR_INVAL);
    assert_int_equal(oa_sentence_init(&enc, NULL), OA_ERR_INVAL);
}

static void test_typical_sentence(void **state)
{
    (void)state;
    oa_sentence_t enc = make_encoder(2);
    oa_solution_t sol = base_solution();
    char buf[OA_SENTENCE_BUF_SIZE];
    size_t len = encode(&enc, &sol, buf);
    assert_body(buf, len, "123456.78,12.345,987.65,-0.1234,0.050,05,2");
    assert_int_equal(enc.sentences, 1);
    assert_int_equal(enc.clamped_fields, 0);
}

static void test_widest_sentence_fits_nmea(void **state)
{
    (void)state;
    oa_sentence_t enc = make_encoder(3);
    oa_solution_t sol;
    memset(&sol, 0, sizeof sol);
    sol.utc_ms = 86399999u;
    sol.speed_mps = OA_Q32_MIN;
    sol.distance_m = OA_Q32_MIN;
    sol.bias_mps2 = OA_Q32_MIN;
    sol.speed_sigma_mps = OA_Q32_MAX;
    sol.status = UINT32_MAX;
    sol.resets = UINT32_MAX;
    sol.epochs = 1;
    char buf[OA_SENTENCE_BUF_SIZE];
    size_t len = encode(&enc, &sol, buf);
    assert_body(buf, len, "235959.99,-999.999,-9999999.999,-99.9999,999.999,FFFFFFFF,4294967295");
    assert_int_equal(len, OA_SENTENCE_MAX_LEN);
    assert_true(len <= 82u);
    assert_int_equal(enc.clamped_fields, 4);
}

static void test_rounding_half_away_and_no_negative_zero(void **state)
{
    (void)state;
    oa_sentence_t enc = make_encoder(1);
    oa_solution_t sol = base_solution();
    char buf[OA_SENTENCE_BUF_SIZE];
    /* 1/16 = 0.0625 is exact in Q32: at 3 decimals it is a true tie */
    sol.speed_mps = OA_Q32_ONE / 16;
    sol.distance_m = dec(-4, 2);        /* rounds to zero at 1 decimal: printed unsigned */
    sol.bias_mps2 = -(OA_Q32_ONE / 16); /* exact at 4 decimals: -0.0625 */
    sol.speed_sigma_mps = dec(12346, 4);
    size_t len = encode(&enc, &sol, buf);
    assert_body(buf, len, "123456.78,0.063,0.0,-0.0625,1.235,05,2");
    sol.speed_mps = -(OA_Q32_ONE / 16);
    sol.distance_m = dec(-6, 2);
    sol.speed_sigma_mps = dec(12344, 4);
    len = encode(&enc, &sol, buf);
    assert_body(buf, len, "123456.78,-0.063,-0.1,-0.0625,1.234,05,2");
    sol.speed_mps = -1; /* -2^-32 m/s rounds to zero, printed without a sign */
    len = encode(&enc, &sol, buf);
    assert_body(buf, len, "123456.78,0.000,-0.1,-0.0625,1.234,05,2");
    assert_int_equal(enc.clamped_fields, 0);
}

static void test_saturation_flags_and_counts(void **state)
{
    (void)state;
    oa_sentence_t enc = make_encoder(2);
    oa_solution_t sol = base_solution();
    char buf[OA_SENTENCE_BUF_SIZE];
    sol.speed_mps = dec(1000000, 3); /* 1000.000 m/s: one past the field */
    size_t len = encode(&enc, &sol, buf);
    assert_body(buf, len, "123456.78,999.999,987.65,-0.1234,0.050,0D,2");
    assert_int_equal(enc.clamped_fields, 1);
    sol.speed_mps = dec(999999, 3); /* exactly the limit: no flag */
    len = encode(&enc, &sol, buf);
    assert_body(buf, len, "123456.78,999.999,987.65,-0.1234,0.050,05,2");
    sol.speed_sigma_mps = dec(-1, 3); /* a negative sigma is impossible: clamp to 0, flag */
    sol.distance_m = dec(1000000000, 2);
    len = encode(&enc, &sol, buf);
    assert_body(buf, len, "123456.78,999.999,9999999.99,-0.1234,0.000,0D,2");
    assert_int_equal(enc.clamped_fields, 3);
}

static void test_unknown_fields_are_empty(void **state)
{
    (void)state;
    oa_sentence_t enc = make_encoder(2);
    oa_solution_t sol = base_solution();
    char buf[OA_SENTENCE_BUF_SIZE];
    sol.utc_ms = UINT32_MAX;
    sol.epochs = 0;
    size_t len = encode(&enc, &sol, buf);
    assert_body(buf, len, ",12.345,987.65,,,05,2");
    assert_int_equal(enc.bad_utc, 0);
    sol.utc_ms = 86400000u; /* not a time of day: empty and counted */
    len = encode(&enc, &sol, buf);
    assert_body(buf, len, ",12.345,987.65,,,05,2");
    assert_int_equal(enc.bad_utc, 1);
    sol.utc_ms = 0;
    len = encode(&enc, &sol, buf);
    assert_body(buf, len, "000000.00,12.345,987.65,,,05,2");
}

static void test_distance_decimals(void **state)
{
    (void)state;
    const char *want[] = {"123456.78,12.345,1234.6,-0.1234,0.050,05,2",
                          "123456.78,12.345,1234.57,-0.1234,0.050,05,2",
                          "123456.78,12.345,1234.567,-0.1234,0.050,05,2"};
    for (uint8_t d = 1; d <= 3; d++) {
        oa_sentence_t enc = make_encoder(d);
        oa_solution_t sol = base_solution();
        sol.distance_m = dec(1234567, 3);
        char buf[OA_SENTENCE_BUF_SIZE];
        size_t len = encode(&enc, &sol, buf);
        assert_body(buf, len, want[d - 1u]);
    }
}

static void test_refused_calls_are_counted(void **state)
{
    (void)state;
    oa_sentence_t enc = make_encoder(2);
    oa_solution_t sol = base_solution();
    char buf[OA_SENTENCE_BUF_SIZE];
    memset(buf, 'x', sizeof buf);
    assert_int_equal(oa_sentence_encode(&enc, &sol, buf, OA_SENTENCE_BUF_SIZE - 1u), 0);
    assert_int_equal(buf[0], 'x');
    assert_int_equal(oa_sentence_encode(&enc, NULL, buf, sizeof buf), 0);
    assert_int_equal(oa_sentence_encode(&enc, &sol, NULL, sizeof buf), 0);
    assert_int_equal(enc.rejected_calls, 3);
    assert_int_equal(enc.sentences, 0);
    assert_int_equal(oa_sentence_encode(NULL, &sol, buf, sizeof buf), 0);
    /* counters stop at their maximum instead of wrapping to 0 */
    enc.sentences = UINT32_MAX;
    enc.rejected_calls = UINT32_MAX;
    assert_true(oa_sentence_encode(&enc, &sol, buf, sizeof buf) > 0u);
    assert_int_equal(oa_sentence_encode(&enc, &sol, buf, 1), 0);
    assert_int_equal(enc.sentences, UINT32_MAX);
    assert_int_equal(enc.rejected_calls, UINT32_MAX);
}

static void test_checksum_of_a_published_sentence(void **state)
{
    (void)state;
    /* the NMEA 0183 example GGA sentence, checksum 47 */
    const char *gga = "GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,";
    assert_int_equal(oa_checksum_nmea(gga, strlen(gga)), 0x47);
    assert_int_equal(oa_checksum_nmea(NULL, 3), 0);
}

static void test_rate_schedule(void **state)
{
    (void)state;
    for (uint8_t rate = 1; rate <= OA_SAMPLE_RATE_HZ; rate++) {
        oa_sentence_config_t cfg;
        oa_sentence_default_config(&cfg);
        cfg.rate_hz = rate;
        oa_sentence_t enc;
        assert_int_equal(oa_sentence_init(&enc, &cfg), OA_OK);
        unsigned due = 0;
        for (uint32_t tick = 0; tick < 10u * OA_SAMPLE_RATE_HZ; tick++) {
            due += oa_sentence_due(&enc, tick) ? 1u : 0u;
        }
        assert_int_equal(due, 10u * rate); /* exactly rate per second over 10 s */
        assert_true(oa_sentence_due(&enc, 0));
        /* no overflow far into a run: tick near UINT32_MAX still follows the pattern */
        unsigned late = 0;
        const uint32_t late_start = (UINT32_MAX / OA_SAMPLE_RATE_HZ - 1u) * OA_SAMPLE_RATE_HZ;
        for (uint32_t tick = late_start; tick < late_start + OA_SAMPLE_RATE_HZ; tick++) {
            late += oa_sentence_due(&enc, tick) ? 1u : 0u;
        }
        assert_int_equal(late, rate);
    }
    oa_sentence_t enc = make_encoder(2);
    assert_true(oa_sentence_due(&enc, 7)); /* default 10 Hz: every sample */
    assert_false(oa_sentence_due(NULL, 0));
}

/* The dead-reckoned position sentences: fields, hemisphere letters, rounding of minutes to 5
 * decimals with the carry into the degree, the widest values inside NMEA's 82 characters,
 * clamps counted, unknown time and altitude empty, refused calls counted. */
static void test_dr_sentences(void **state)
{
    (void)state;
    oa_sentence_t enc = make_encoder(2);
    oa_sentence_dr_t dr;
    memset(&dr, 0, sizeof dr);
    dr.utc_ms = 12307000u;                /* 03:25:07.00 */
    dr.lat_ndeg = 23003025833LL;          /* 23 deg 0.18155 min */
    dr.lon_ndeg = 120220683333LL;         /* 120 deg 13.24100 min */
    dr.sigma_m = dec(123, 1);
    dr.alt_m = dec(400, 1);
    dr.have_alt = true;
    dr.satellites = 7;
    char buf[OA_SENTENCE_BUF_SIZE];
    size_t len = oa_sentence_encode_dr_gga(&enc, &dr, buf, sizeof buf);
    assert_checksum_valid(buf, len);
    assert_string_equal(buf, "$INGGA,032507.00,2300.18155,N,12013.24100,E,6,07,,40.0,M,,M,,*74\r\n");
    len = oa_sentence_encode_dr_gst(&enc, &dr, buf, sizeof buf);
    assert_checksum_valid(buf, len);
    assert_string_equal(buf, "$INGST,032507.00,,12.3,12.3,0.0,12.3,12.3,*44\r\n");
    assert_int_equal(enc.sentences, 2);

    /* south and west; 59.999996 min rounds up into the next degree */
    dr.lat_ndeg = -(33LL * 1000000000LL + 999999940LL);
    dr.lon_ndeg = -(70LL * 1000000000LL + 999999995LL);
    dr.have_alt = false;
    dr.utc_ms = UINT32_MAX;
    len = oa_sentence_encode_dr_gga(&enc, &dr, buf, sizeof buf);
    assert_checksum_valid(buf, len);
    assert_memory_equal(buf, "$INGGA,,3400.00000,S,07100.00000,W,6,07,,,M,,M,,*", 49);

    /* the widest: 89 deg 59.99999, 179 deg 59.99999, -9999.9 m, 99 satellites, a huge sigma */
    dr.utc_ms = 86399999u;
    dr.lat_ndeg = -89999999000LL;
    dr.lon_ndeg = -179999999000LL;
    dr.alt_m = dec(-99999, 1);
    dr.have_alt = true;
    dr.satellites = 200;
    dr.sigma_m = OA_Q32_FROM_INT(1000000);
    uint32_t clamped = enc.clamped_fields;
    len = oa_sentence_encode_dr_gga(&enc, &dr, buf, sizeof buf);
    assert_checksum_valid(buf, len);
    assert_true(len <= 82u);
    assert_memory_equal(buf, "$INGGA,235959.99,8959.99994,S,17959.99994,W,6,99,,-9999.9,M,,M,,*", 65);
    assert_int_equal(enc.clamped_fields, clamped);
    len = oa_sentence_encode_dr_gst(&enc, &dr, buf, sizeof buf);
    assert_checksum_valid(buf, len);
    assert_true(len <= 82u);
    assert_memory_equal(buf, "$INGST,235959.99,,99999.9,99999.9,0.0,99999.9,99999.9,*", 55);
    assert_int_equal(enc.clamped_fields, clamped + 1u);
    /* beyond the poles and the antimeridian: clamped and counted */
    dr.lat_ndeg = 91000000000LL;
    dr.lon_ndeg = 181000000000LL;
    dr.sigma_m = dec(10, 1);
    len = oa_sentence_encode_dr_gga(&enc, &dr, buf, sizeof buf);
    assert_memory_equal(buf, "$INGGA,235959.99,9000.00000,N,18000.00000,E,", 44);
    assert_int_equal(enc.clamped_fields, clamped + 3u);
    /* refused */
    uint32_t refused = enc.rejected_calls;
    assert_int_equal(oa_sentence_encode_dr_gga(&enc, NULL, buf, sizeof buf), 0);
    assert_int_equal(oa_sentence_encode_dr_gst(&enc, &dr, buf, 10), 0);
    assert_int_equal(oa_sentence_encode_dr_gga(NULL, &dr, buf, sizeof buf), 0);
    assert_int_equal(enc.rejected_calls, refused + 2u);
}

/* The corrected solution for gpsd: $INRMC / $INVTG fields, knots and km/h, the mode letter,
 * no position = status V / mode N, widest values inside 82 characters, clamps counted. */
static void test_nav_sentences(void **state)
{
    (void)state;
    oa_sentence_t enc = make_encoder(2);
    oa_sentence_nav_t nav;
    memset(&nav, 0, sizeof nav);
    nav.utc_ms = 12307000u;
    nav.date_ddmmyy = 140502u;
    nav.have_pos = true;
    nav.lat_ndeg = 23003025833LL;
    nav.lon_ndeg = 120220683333LL;
    nav.speed_mps = OA_Q32_FROM_INT(10); /* 19.438 kn, 36 km/h */
    nav.have_course = true;
    nav.course_deg = dec(2749, 1);
    nav.mode = 'A';
    char buf[OA_SENTENCE_BUF_SIZE];
    size_t len = oa_sentence_encode_rmc(&enc, &nav, buf, sizeof buf);
    assert_checksum_valid(buf, len);
    assert_memory_equal(buf, "$INRMC,032507.00,A,2300.18155,N,12013.24100,E,19.44,274.9,140502,,,A*", strlen("$INRMC,032507.00,A,2300.18155,N,12013.24100,E,19.44,274.9,140502,,,A*"));
    len = oa_sentence_encode_vtg(&enc, &nav, buf, sizeof buf);
    assert_checksum_valid(buf, len);
    assert_memory_equal(buf, "$INVTG,274.9,T,,M,19.44,N,36.00,K,A*", strlen("$INVTG,274.9,T,,M,19.44,N,36.00,K,A*"));
    /* coasting: dead reckoning; a reversing car's speed is sent as its magnitude */
    nav.mode = 'E';
    nav.speed_mps = -OA_Q32_FROM_INT(10);
    len = oa_sentence_encode_rmc(&enc, &nav, buf, sizeof buf);
    assert_memory_equal(buf, "$INRMC,032507.00,A,2300.18155,N,12013.24100,E,19.44,274.9,140502,,,E*", strlen("$INRMC,032507.00,A,2300.18155,N,12013.24100,E,19.44,274.9,140502,,,E*"));
    /* no position yet, no time, no date, no course: status V, mode N, empty fields */
    memset(&nav, 0, sizeof nav);
    nav.utc_ms = UINT32_MAX;
    nav.date_ddmmyy = UINT32_MAX;
    nav.mode = 'A';
    len = oa_sentence_encode_rmc(&enc, &nav, buf, sizeof buf);
    assert_checksum_valid(buf, len);
    assert_memory_equal(buf, "$INRMC,,V,,,,,0.00,,,,,N*", strlen("$INRMC,,V,,,,,0.00,,,,,N*"));
    len = oa_sentence_encode_vtg(&enc, &nav, buf, sizeof buf);
    assert_memory_equal(buf, "$INVTG,,T,,M,0.00,N,0.00,K,N*", strlen("$INVTG,,T,,M,0.00,N,0.00,K,N*"));
    /* the widest: clamped speed (counted), 359.9 deg, south-west, 23:59:59.99 */
    uint32_t clamped = enc.clamped_fields;
    nav.utc_ms = 86399999u;
    nav.date_ddmmyy = 311299u;
    nav.have_pos = true;
    nav.lat_ndeg = -89999999000LL;
    nav.lon_ndeg = -179999999000LL;
    nav.speed_mps = OA_Q32_FROM_INT(1000000);
    nav.have_course = true;
    nav.course_deg = dec(3599, 1);
    nav.mode = 'E';
    len = oa_sentence_encode_rmc(&enc, &nav, buf, sizeof buf);
    assert_checksum_valid(buf, len);
    assert_true(len <= 82u);
    assert_memory_equal(buf, "$INRMC,235959.99,A,8959.99994,S,17959.99994,W,9999.99,359.9,311299,,,E*", strlen("$INRMC,235959.99,A,8959.99994,S,17959.99994,W,9999.99,359.9,311299,,,E*"));
    assert_int_equal(enc.clamped_fields, clamped + 1u);
    len = oa_sentence_encode_vtg(&enc, &nav, buf, sizeof buf);
    assert_true(len <= 82u);
    assert_memory_equal(buf, "$INVTG,359.9,T,,M,9999.99,N,9999.99,K,E*", strlen("$INVTG,359.9,T,,M,9999.99,N,9999.99,K,E*"));
    assert_int_equal(enc.clamped_fields, clamped + 3u);
    uint32_t refused = enc.rejected_calls;
    assert_int_equal(oa_sentence_encode_rmc(&enc, NULL, buf, sizeof buf), 0);
    assert_int_equal(oa_sentence_encode_vtg(&enc, &nav, buf, 10), 0);
    assert_int_equal(enc.rejected_calls, refused + 2u);
}

/* ---- byte-identical to the encoder this one replaced (tests/unit/ref_sentence_v1.h) ---- */

#define SWEEP_CAP 3000u
#define SWEEP_RANDOM 1500u
static oa_q32_t sweep[SWEEP_CAP];

static size_t sweep_values(void)
{
    size_t n = pack_values_fill(sweep, SWEEP_CAP, SWEEP_RANDOM, 0x0A5E17u);
    assert_true(n > SWEEP_RANDOM + 500u); /* the edges are there too */
    assert_true(n < SWEEP_CAP);
    return n;
}

/* Both buffers are filled with the same pattern first and compared whole: the new encoder
 * writes what the old one wrote, the same length, and nothing else. */
static void assert_same_output(const char *what, size_t index, size_t len_new, const char *buf_new, size_t len_old,
                               const char *buf_old)
{
    if (len_new != len_old || memcmp(buf_new, buf_old, OA_SENTENCE_BUF_SIZE) != 0) {
        print_error("%s #%zu differs:\n  new %zu: %.*s  old %zu: %.*s\n", what, index, len_new, (int)len_new, buf_new,
                    len_old, (int)len_old, buf_old);
        fail();
    }
}

static void assert_same_counters(const oa_sentence_t *a, const oa_sentence_t *b)
{
    assert_int_equal(a->sentences, b->sentences);
    assert_int_equal(a->clamped_fields, b->clamped_fields);
    assert_int_equal(a->bad_utc, b->bad_utc);
    assert_int_equal(a->rejected_calls, b->rejected_calls);
}

static const uint32_t utc_cases[] = {0u, 1u, 9u, 10u, 999u, 45296789u, 86399990u, 86399999u, 86400000u, 4000000000u,
                                     UINT32_MAX};
#define N_UTC (sizeof utc_cases / sizeof utc_cases[0])

/* $POAX over every sweep value in every numeric field (alone, and mixed with others), each
 * distance decimals 1..3, before and after the first epoch, statuses of 1..8 hex digits,
 * resets up to UINT32_MAX, every kind of UTC. */
static void test_poax_matches_v1_sweep(void **state)
{
    (void)state;
    size_t n = sweep_values();
    uint64_t rnd = 0x50A7u;
    size_t compared = 0;
    for (uint8_t decimals = 1; decimals <= 3u; decimals++) {
        oa_sentence_t enc_new = make_encoder(decimals);
        oa_sentence_t enc_old = make_encoder(decimals);
        for (size_t i = 0; i < n; i++) {
            for (unsigned mix = 0; mix < 2u; mix++) {
                oa_solution_t sol;
                memset(&sol, 0, sizeof sol);
                sol.speed_mps = sweep[i];
                sol.distance_m = mix == 0u ? sweep[i] : sweep[(i * 7u + 1u) % n];
                sol.bias_mps2 = mix == 0u ? sweep[i] : sweep[(i * 13u + 2u) % n];
                sol.speed_sigma_mps = mix == 0u ? sweep[i] : sweep[(i * 31u + 3u) % n];
                sol.utc_ms = utc_cases[(i + mix) % N_UTC];
                uint64_t r = pack_values_next(&rnd);
                sol.status = (uint32_t)r >> (unsigned)((r >> 32) % 32u);
                sol.resets = (i % 5u) == 0u ? UINT32_MAX : (uint32_t)(r >> 40) >> (unsigned)(i % 24u);
                sol.epochs = (i % 3u) == 0u ? 0u : (uint32_t)i;
                char buf_new[OA_SENTENCE_BUF_SIZE], buf_old[OA_SENTENCE_BUF_SIZE];
                memset(buf_new, 0x5A, sizeof buf_new);
                memset(buf_old, 0x5A, sizeof buf_old);
                size_t len_new = oa_sentence_encode(&enc_new, &sol, buf_new, sizeof buf_new);
                size_t len_old = v1_sentence_encode(&enc_old, &sol, buf_old, sizeof buf_old);
                assert_true(len_new > 0u && len_new <= OA_SENTENCE_MAX_LEN);
                assert_same_output("$POAX", i, len_new, buf_new, len_old, buf_old);
                assert_checksum_valid(buf_new, len_new);
                compared++;
            }
        }
        assert_same_counters(&enc_new, &enc_old);
        assert_true(enc_new.clamped_fields > 1000u); /* the limits were crossed, not only approached */
    }
    assert_int_equal(compared, 3u * 2u * n);
}

/* Angles in nano-degrees: the poles, the antimeridian and beyond, the 59.999995' carry, and a
 * random spread over +-200 degrees. */
static int64_t sweep_ndeg(size_t i, uint64_t *rnd)
{
    static const int64_t edges[] = {0, 1, -1, 999999999, 1000000000, 59999999, 89999999000LL, 89999999999LL,
                                    90000000000LL, 90000000001LL, 179999999999LL, 180000000000LL,
                                    180000000001LL, 33999999940LL, 70999999995LL, 70999999991LL, INT64_MAX,
                                    INT64_MIN + 1};
    size_t n_edges = sizeof edges / sizeof edges[0];
    if (i < 2u * n_edges) {
        return (i % 2u) == 0u ? edges[i / 2u] : -edges[i / 2u];
    }
    uint64_t r = pack_values_next(rnd);
    int64_t v = (int64_t)(r % 400000000001ULL) - 200000000000LL;
    return v;
}

static void test_dr_sentences_match_v1_sweep(void **state)
{
    (void)state;
    size_t n = sweep_values();
    uint64_t rnd = 0xD3u;
    oa_sentence_t enc_new = make_encoder(2);
    oa_sentence_t enc_old = make_encoder(2);
    for (size_t i = 0; i < n; i++) {
        oa_sentence_dr_t dr;
        memset(&dr, 0, sizeof dr);
        dr.utc_ms = utc_cases[i % N_UTC];
        dr.lat_ndeg = sweep_ndeg(i, &rnd);
        dr.lon_ndeg = sweep_ndeg(n - 1u - i, &rnd);
        dr.sigma_m = sweep[i];
        dr.alt_m = sweep[(i * 7u + 5u) % n];
        dr.have_alt = (i % 4u) != 0u;
        dr.satellites = (uint8_t)(i % 256u);
        char buf_new[OA_SENTENCE_BUF_SIZE], buf_old[OA_SENTENCE_BUF_SIZE];
        memset(buf_new, 0x5A, sizeof buf_new);
        memset(buf_old, 0x5A, sizeof buf_old);
        size_t len_new = oa_sentence_encode_dr_gga(&enc_new, &dr, buf_new, sizeof buf_new);
        size_t len_old = v1_sentence_encode_dr_gga(&enc_old, &dr, buf_old, sizeof buf_old);
        assert_same_output("$INGGA", i, len_new, buf_new, len_old, buf_old);
        memset(buf_new, 0x5A, sizeof buf_new);
        memset(buf_old, 0x5A, sizeof buf_old);
        len_new = oa_sentence_encode_dr_gst(&enc_new, &dr, buf_new, sizeof buf_new);
        len_old = v1_sentence_encode_dr_gst(&enc_old, &dr, buf_old, sizeof buf_old);
        assert_same_output("$INGST", i, len_new, buf_new, len_old, buf_old);
        assert_true(len_new <= 82u);
    }
    assert_same_counters(&enc_new, &enc_old);
    assert_int_equal(enc_new.sentences, 2u * n);
}

static void test_nav_sentences_match_v1_sweep(void **state)
{
    (void)state;
    size_t n = sweep_values();
    uint64_t rnd = 0x4A7u;
    static const uint32_t dates[] = {0u, 10100u, 140502u, 311299u, 311300u, 999999u, UINT32_MAX};
    static const char modes[] = {'A', 'E', 'N', 'X', '\0'};
    oa_sentence_t enc_new = make_encoder(2);
    oa_sentence_t enc_old = make_encoder(2);
    for (size_t i = 0; i < n; i++) {
        oa_sentence_nav_t nav;
        memset(&nav, 0, sizeof nav);
        nav.utc_ms = utc_cases[(i * 3u) % N_UTC];
        nav.date_ddmmyy = dates[i % (sizeof dates / sizeof dates[0])];
        nav.have_pos = (i % 5u) != 0u;
        nav.lat_ndeg = sweep_ndeg(i, &rnd);
        nav.lon_ndeg = sweep_ndeg(i / 2u, &rnd);
        nav.speed_mps = sweep[i];
        nav.have_course = (i % 7u) != 0u;
        nav.course_deg = sweep[(i * 11u + 3u) % n];
        nav.mode = modes[i % sizeof modes];
        char buf_new[OA_SENTENCE_BUF_SIZE], buf_old[OA_SENTENCE_BUF_SIZE];
        memset(buf_new, 0x5A, sizeof buf_new);
        memset(buf_old, 0x5A, sizeof buf_old);
        size_t len_new = oa_sentence_encode_rmc(&enc_new, &nav, buf_new, sizeof buf_new);
        size_t len_old = v1_sentence_encode_rmc(&enc_old, &nav, buf_old, sizeof buf_old);
        assert_same_output("$INRMC", i, len_new, buf_new, len_old, buf_old);
        memset(buf_new, 0x5A, sizeof buf_new);
        memset(buf_old, 0x5A, sizeof buf_old);
        len_new = oa_sentence_encode_vtg(&enc_new, &nav, buf_new, sizeof buf_new);
        len_old = v1_sentence_encode_vtg(&enc_old, &nav, buf_old, sizeof buf_old);
        assert_same_output("$INVTG", i, len_new, buf_new, len_old, buf_old);
    }
    assert_same_counters(&enc_new, &enc_old);
    assert_int_equal(enc_new.sentences, 2u * n);
}

/* An independent check of the numbers themselves (not only "as before"): every $POAX speed
 * field is the exact rational |q| x 1000 / 2^32 rounded half away from zero, computed here with
 * the host's 128-bit integers and printed by snprintf. */
static void test_poax_speed_is_exact_rounding(void **state)
{
    (void)state;
    size_t n = sweep_values();
    oa_sentence_t enc = make_encoder(2);
    for (size_t i = 0; i < n; i++) {
        oa_solution_t sol = base_solution();
        sol.speed_mps = sweep[i];
        char buf[OA_SENTENCE_BUF_SIZE];
        size_t len = oa_sentence_encode(&enc, &sol, buf, sizeof buf);
        assert_true(len > 0u);
        unsigned __int128 mag = sweep[i] < 0 ? (unsigned __int128)(-(__int128)sweep[i]) : (unsigned __int128)sweep[i];
        unsigned __int128 milli = (mag * 1000u + ((unsigned __int128)1 << 31)) >> 32;
        bool neg = sweep[i] < 0 && milli != 0u;
        if (milli > 999999u) {
            milli = 999999u; /* the field's clamp */
        }
        char want[32];
        snprintf(want, sizeof want, ",%s%u.%03u,", neg ? "-" : "", (unsigned)(milli / 1000u), (unsigned)(milli % 1000u));
        const char *field = buf + strlen("$POAX,123456.78");
        if (strncmp(field, want, strlen(want)) != 0) {
            print_error("value #%zu: %s wanted %s\n", i, buf, want);
            fail();
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_defaults_and_rejections),
        cmocka_unit_test(test_typical_sentence),
        cmocka_unit_test(test_widest_sentence_fits_nmea),
        cmocka_unit_test(test_rounding_half_away_and_no_negative_zero),
        cmocka_unit_test(test_saturation_flags_and_counts),
        cmocka_unit_test(test_unknown_fields_are_empty),
        cmocka_unit_test(test_distance_decimals),
        cmocka_unit_test(test_refused_calls_are_counted),
        cmocka_unit_test(test_checksum_of_a_published_sentence),
        cmocka_unit_test(test_rate_schedule),
        cmocka_unit_test(test_dr_sentences),
        cmocka_unit_test(test_nav_sentences),
        cmocka_unit_test(test_poax_matches_v1_sweep),
        cmocka_unit_test(test_dr_sentences_match_v1_sweep),
        cmocka_unit_test(test_nav_sentences_match_v1_sweep),
        cmocka_unit_test(test_poax_speed_is_exact_rounding),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
