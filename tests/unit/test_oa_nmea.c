/* Unit tests for oa_nmea: field values of each sentence type (expected values derived in
 * the test from the sentence text, independently of the parser's integer path), absent
 * fields, talkers, and every malformed-field case with its own counter. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "oa_nmea.h"

static oa_nmea_t parser;

static int setup(void **state)
{
    (void)state;
    oa_nmea_config_t cfg;
    oa_nmea_default_config(&cfg);
    assert_int_equal(cfg.max_digits, OA_NMEA_FIELD_DIGITS_MAX);
    return oa_nmea_init(&parser, &cfg) == OA_OK ? 0 : -1;
}

static oa_err_t parse(const char *s, oa_nmea_sentence_t *out)
{
    return oa_nmea_parse(&parser, s, strlen(s), out);
}

/* ddmm.mmmm text -> nano-degrees, computed in long double from the text. */
static int64_t ndeg_of(const char *ddmm, int deg_digits)
{
    char d[8] = {0};
    memcpy(d, ddmm, (size_t)deg_digits);
    long double minutes = strtold(ddmm + deg_digits, NULL);
    return (int64_t)((strtold(d, NULL) + minutes / 60.0L) * 1e9L + 0.5L);
}

static double q32_to_double(oa_q32_t q)
{
    return (double)q / 4294967296.0;
}

static void test_gga(void **state)
{
    (void)state;
    oa_nmea_sentence_t s;
    assert_int_equal(parse("$GPGGA,113258.25,3238.9148,N,10822.4466,W,2,08,1.1,1577.4,M,-24.6,M,,*4D", &s), OA_OK);
    assert_int_equal(s.type, OA_NMEA_GGA);
    assert_string_equal(s.talker, "GP");
    const oa_nmea_gga_t *g = &s.u.gga;
    assert_true(g->time.present);
    assert_int_equal(g->time.ms, ((11 * 60 + 32) * 60 + 58) * 1000 + 250);
    assert_true(g->lat.present && g->lon.present);
    assert_int_equal(g->lat.ndeg, ndeg_of("3238.9148", 2));
    assert_int_equal(g->lon.ndeg, -ndeg_of("10822.4466", 3));
    assert_int_equal(g->quality, 2);
    assert_int_equal(g->satellites, 8);
    assert_true(g->hdop.present);
    assert_int_equal(g->hdop.value, 11);
    assert_int_equal(g->hdop.scale, 1);
    assert_int_equal(g->alt_m.value, 15774);
    assert_int_equal(g->geoid_sep_m.value, -246);
    uint32_t flags = 0;
    assert_true(__builtin_fabs(q32_to_double(oa_nmea_dec_q32(g->alt_m, &flags)) - 1577.4) < 1e-9);
    assert_int_equal(flags, 0);
}

static void test_full_precision_latlon(void **state)
{
    (void)state;
    oa_nmea_sentence_t s;
    /* 6-decimal minutes (u-blox high precision): 1e-6 min = 16.7 ndeg, kept */
    assert_int_equal(parse("$GNGGA,204132.00,4205.733476,N,08802.041110,W,4,12,0.6,200.1,M,-33.0,M,1.0,0000*00", &s), OA_OK);
    assert_string_equal(s.talker, "GN");
    assert_int_equal(s.u.gga.lat.ndeg, ndeg_of("4205.733476", 2));
    assert_int_equal(s.u.gga.lon.ndeg, -ndeg_of("08802.041110", 3));
}

static void test_rmc_speed_exact(void **state)
{
    (void)state;
    oa_nmea_sentence_t s;
    assert_int_equal(parse("$GPRMC,113259,A,3238.9145,N,10822.4482,W,005.3,246.3,181022,009.3,W*6D", &s), OA_OK);
    const oa_nmea_rmc_t *r = &s.u.rmc;
    assert_int_equal(r->status, 'A');
    assert_int_equal(r->speed_kn.value, 53);
    assert_int_equal(r->speed_kn.scale, 1);
    assert_int_equal(r->date.year, 2022);
    assert_int_equal(r->date.month, 10);
    assert_int_equal(r->date.day, 18);
    assert_int_equal(r->magvar_deg.value, -93); /* west negative */
    uint32_t flags = 0;
    oa_q32_t mps = oa_nmea_knots_to_mps_q32(r->speed_kn, &flags);
    /* 5.3 kn = 53 * 1852 / 36000 m/s, rounded to nearest Q32, in 128-bit host arithmetic */
    __int128 num = (__int128)53 * 1852 * ((__int128)1 << 32);
    __int128 den = 36000;
    int64_t expect = (int64_t)((num + den / 2) / den);
    assert_int_equal(mps, expect);
    assert_int_equal(flags, 0);
}

static void test_vtg_both_forms(void **state)
{
    (void)state;
    oa_nmea_sentence_t s;
    assert_int_equal(parse("$GPVTG,054.7,T,034.4,M,005.5,N,010.2,K*48", &s), OA_OK);
    assert_int_equal(s.u.vtg.course_true_deg.value, 547);
    assert_int_equal(s.u.vtg.speed_kn.value, 55);
    assert_int_equal(s.u.vtg.speed_kmh.value, 102);
    assert_int_equal(parse("$GPVTG,054.7,034.4,005.5,010.2*00", &s), OA_OK); /* NMEA 1.5 */
    assert_int_equal(s.u.vtg.course_mag_deg.value, 344);
    assert_int_equal(s.u.vtg.speed_kmh.value, 102);
    uint32_t flags = 0;
    assert_true(__builtin_fabs(q32_to_double(oa_nmea_kmh_to_mps_q32(s.u.vtg.speed_kmh, &flags)) - 10.2 / 3.6) < 1e-9);
}

static void test_gsa_pgrme(void **state)
{
    (void)state;
    oa_nmea_sentence_t s;
    assert_int_equal(parse("$GPGSA,A,3,02,05,11,12,18,20,25,29,,,,,1.4,1.1,0.9*3D", &s), OA_OK);
    assert_int_equal(s.u.gsa.selection, 'A');
    assert_int_equal(s.u.gsa.fix_mode, 3);
    assert_int_equal(s.u.gsa.satellites, 8);
    assert_int_equal(s.u.gsa.pdop.value, 14);
    assert_int_equal(s.u.gsa.vdop.value, 9);
    assert_int_equal(parse("$PGRME,7.6,M,41.7,M,42.4,M*2F", &s), OA_OK);
    assert_int_equal(s.type, OA_NMEA_PGRME);
    assert_int_equal(s.u.pgrme.hpe_m.value, 76);
    assert_int_equal(s.u.pgrme.epe_m.value, 424);
}

static void test_pgrmv_speed(void **state)
{
    (void)state;
    oa_nmea_sentence_t s;
    assert_int_equal(parse("$PGRMV,-2.5,-1.1,0.3*58", &s), OA_OK);
    assert_int_equal(s.type, OA_NMEA_PGRMV);
    assert_string_equal(s.talker, "P");
    uint32_t flags = 0;
    double got = q32_to_double(oa_nmea_pgrmv_speed_q32(&s.u.pgrmv, &flags));
    assert_true(__builtin_fabs(got - __builtin_sqrt(2.5 * 2.5 + 1.1 * 1.1)) < 1e-9);
    assert_int_equal(flags, 0);
    assert_true(__builtin_fabs(q32_to_double(oa_nmea_dec_q32(s.u.pgrmv.up_mps, &flags)) - 0.3) < 1e-9);
}

static void test_empty_is_absent(void **state)
{
    (void)state;
    oa_nmea_sentence_t s;
    assert_int_equal(parse("$GPRMC,212607.891,V,,,,,,,181207,,,N*00", &s), OA_OK);
    assert_true(s.u.rmc.time.present);
    assert_int_equal(s.u.rmc.status, 'V');
    assert_false(s.u.rmc.lat.present);
    assert_false(s.u.rmc.lon.present);
    assert_false(s.u.rmc.speed_kn.present);
    assert_false(s.u.rmc.course_deg.present);
    assert_true(s.u.rmc.date.present);
    assert_int_equal(parse("$GPGGA,,,,,,0,,,,M,,M,,*66", &s), OA_OK);
    assert_false(s.u.gga.time.present);
    assert_int_equal(s.u.gga.quality, 0);
    assert_int_equal(s.u.gga.satellites, -1);
    assert_false(s.u.gga.alt_m.present);
}

static void test_talker_agnostic(void **state)
{
    (void)state;
    static const char *const talkers[] = {"GP", "GN", "GL", "GA", "BD", "GB", "QZ"};
    for (size_t i = 0; i < sizeof talkers / sizeof talkers[0]; i++) {
        char line[96];
        snprintf(line, sizeof line, "$%sRMC,113259,A,3238.9145,N,10822.4482,W,005.0,246.3,181022,,,A*00", talkers[i]);
        oa_nmea_sentence_t s;
        assert_int_equal(parse(line, &s), OA_OK);
        assert_int_equal(s.type, OA_NMEA_RMC);
        assert_string_equal(s.talker, talkers[i]);
    }
}

/* The sentence fails with reason; only that counter moves; the output is all zero. */
static void check_reject(const char *line, oa_err_t err, oa_nmea_reject_t reason)
{
    oa_nmea_counters_t before = *oa_nmea_counters(&parser);
    oa_nmea_sentence_t s, zero;
    memset(&s, 0x5a, sizeof s);
    memset(&zero, 0, sizeof zero);
    assert_int_equal(parse(line, &s), err);
    assert_memory_equal(&s, &zero, sizeof s);
    assert_int_equal(oa_nmea_last_reject(&parser, NULL), reason);
    const oa_nmea_counters_t *after = oa_nmea_counters(&parser);
    for (int r = 0; r < OA_NMEA_REJ_COUNT; r++) {
        assert_int_equal(after->rejected[r], before.rejected[r] + (r == (int)reason ? 1u : 0u));
    }
    assert_memory_equal(after->parsed, before.parsed, sizeof before.parsed);
}

static void test_thirty_digits(void **state)
{
    (void)state;
    check_reject("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,123456789012345678901234567890,M,46.9,M,,*00",
                 OA_ERR_SYNTAX, OA_NMEA_REJ_TOO_MANY_DIGITS);
    uint8_t field = 0;
    oa_nmea_last_reject(&parser, &field);
    assert_int_equal(field, 9); /* the altitude */
}

static void test_twenty_leading_zeros(void **state)
{
    (void)state;
    check_reject("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,00000000000000000000545.4,M,46.9,M,,*00",
                 OA_ERR_SYNTAX, OA_NMEA_REJ_TOO_MANY_DIGITS);
    /* a few leading zeros are fine and read right */
    oa_nmea_sentence_t s;
    assert_int_equal(parse("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,000545.4,M,46.9,M,,*00", &s), OA_OK);
    assert_int_equal(s.u.gga.alt_m.value, 5454);
}

static void test_truncated_sentence(void **state)
{
    (void)state;
    check_reject("$GPGGA,123519,4807.038,N*00", OA_ERR_SYNTAX, OA_NMEA_REJ_TOO_FEW_FIELDS);
    check_reject("$GPRMC,113259,A,3238.9145*00", OA_ERR_SYNTAX, OA_NMEA_REJ_TOO_FEW_FIELDS);
}

static void test_bad_fields(void **state)
{
    (void)state;
    check_reject("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0NaN,545.4,M,46.9,M,,*00", OA_ERR_SYNTAX,
                 OA_NMEA_REJ_FIELD_SYNTAX);
    check_reject("$GPGGA,123519,4860.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_ERR_SYNTAX,
                 OA_NMEA_REJ_OUT_OF_RANGE); /* 60 minutes */
    check_reject("$GPGGA,253519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_ERR_SYNTAX,
                 OA_NMEA_REJ_OUT_OF_RANGE); /* hour 25 */
    check_reject("$GPGGA,123519,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_ERR_SYNTAX,
                 OA_NMEA_REJ_FIELD_SYNTAX); /* hemisphere */
    check_reject("$GPGGA,123519,4807.038,,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_ERR_SYNTAX,
                 OA_NMEA_REJ_FIELD_SYNTAX); /* coordinate without hemisphere */
    check_reject("$GPRMC,113259,A,3238.9145,N,10822.4482,W,-5.0,246.3,181022,,,A*00", OA_ERR_SYNTAX,
                 OA_NMEA_REJ_FIELD_SYNTAX); /* negative speed */
    check_reject("$GPRMC,113259,A,3238.9145,N,10822.4482,W,5.0.1,246.3,181022,,,A*00", OA_ERR_SYNTAX,
                 OA_NMEA_REJ_FIELD_SYNTAX); /* two dots */
    check_reject("$GPRMC,113259,A,3238.9145,N,10822.4482,W,5.0,246.3,321022,,,A*00", OA_ERR_SYNTAX,
                 OA_NMEA_REJ_OUT_OF_RANGE); /* day 32 */
    check_reject("$gpgga,1*00", OA_ERR_SYNTAX, OA_NMEA_REJ_BAD_ADDRESS);
    check_reject("$,1*00", OA_ERR_SYNTAX, OA_NMEA_REJ_BAD_ADDRESS);
}

static void test_unsupported_counted(void **state)
{
    (void)state;
    check_reject("$GPGSV,3,1,11,02,60,319,36*74", OA_ERR_UNSUPPORTED, OA_NMEA_REJ_UNSUPPORTED);
    check_reject("$PSRF140,0,1*00", OA_ERR_UNSUPPORTED, OA_NMEA_REJ_UNSUPPORTED);
}

static void test_lenient_unused_fields(void **state)
{
    (void)state;
    uint32_t before = oa_nmea_counters(&parser)->lenient_fields;
    oa_nmea_sentence_t s;
    /* motorola-t805 writes magnetic variation "0" with "N" in the E/W field */
    assert_int_equal(parse("$GPRMC,212607.891,A,3238.9145,N,10822.4482,W,5.0,246.3,181207,0,N*5C", &s), OA_OK);
    assert_int_equal(s.u.rmc.speed_kn.value, 50);
    assert_false(s.u.rmc.magvar_deg.present);
    assert_int_equal(oa_nmea_counters(&parser)->lenient_fields, before + 1u);
}

static void test_names(void **state)
{
    (void)state;
    assert_string_equal(oa_nmea_type_name(OA_NMEA_PGRMV), "PGRMV");
    assert_string_equal(oa_nmea_reject_name(OA_NMEA_REJ_TOO_MANY_DIGITS), "too_many_digits");
    oa_nmea_config_t cfg = {16};
    oa_nmea_t p;
    assert_int_equal(oa_nmea_init(&p, &cfg), OA_ERR_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gga),
        cmocka_unit_test(test_full_precision_latlon),
        cmocka_unit_test(test_rmc_speed_exact),
        cmocka_unit_test(test_vtg_both_forms),
        cmocka_unit_test(test_gsa_pgrme),
        cmocka_unit_test(test_pgrmv_speed),
        cmocka_unit_test(test_empty_is_absent),
        cmocka_unit_test(test_talker_agnostic),
        cmocka_unit_test(test_thirty_digits),
        cmocka_unit_test(test_twenty_leading_zeros),
        cmocka_unit_test(test_truncated_sentence),
        cmocka_unit_test(test_bad_fields),
        cmocka_unit_test(test_unsupported_counted),
        cmocka_unit_test(test_lenient_unused_fields),
        cmocka_unit_test(test_names),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
