/* oa_nmea rejections the owner's table leaves out, each with the reason and the 1-based field
 * the parser must name, plus the RMC magnetic variation without its direction and the unit
 * conversions' absent inputs. Every sentence differs from a valid one in one field only. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "oa_nmea.h"

static oa_nmea_t parser;

static void setup_parser(void)
{
    oa_nmea_config_t cfg;
    oa_nmea_default_config(&cfg);
    assert_int_equal(oa_nmea_init(&parser, &cfg), OA_OK);
}

static void expect_reject(const char *s, oa_nmea_reject_t reason, uint8_t field)
{
    oa_nmea_sentence_t out;
    assert_int_not_equal(oa_nmea_parse(&parser, s, strlen(s), &out), OA_OK);
    uint8_t got_field = 0;
    assert_string_equal(oa_nmea_reject_name(oa_nmea_last_reject(&parser, &got_field)), oa_nmea_reject_name(reason));
    assert_int_equal(got_field, field);
}

static void test_more_rejections(void **state)
{
    (void)state;
    setup_parser();
    /* GGA quality with a fraction (field 6: the first after the address is 1), and above 9 */
    expect_reject("$GPGGA,123519,4807.038,N,01131.000,E,1.5,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_FIELD_SYNTAX, 6);
    expect_reject("$GPGGA,123519,4807.038,N,01131.000,E,12,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_OUT_OF_RANGE, 6);
    /* a bare sign is not a number (altitude, field 9) */
    expect_reject("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,-,M,46.9,M,,*00", OA_NMEA_REJ_FIELD_SYNTAX, 9);
    /* RMC: a four-digit time, a status letter outside A/V, a five-digit date */
    expect_reject("$GPRMC,1135,A,3238.9145,N,11709.5893,W,000.0,360.0,130998,011.3,E*00", OA_NMEA_REJ_FIELD_SYNTAX, 1);
    expect_reject("$GPRMC,113519,X,3238.9145,N,11709.5893,W,000.0,360.0,130998,011.3,E*00", OA_NMEA_REJ_FIELD_SYNTAX, 2);
    expect_reject("$GPRMC,113519,A,3238.9145,N,11709.5893,W,000.0,360.0,13099,011.3,E*00", OA_NMEA_REJ_FIELD_SYNTAX, 9);
    expect_reject("$GPRMC,113519,A,3238.9145,N,11709.5893,W,000.0,360.0,1309.8,011.3,E*00", OA_NMEA_REJ_FIELD_SYNTAX, 9);
    /* VTG tagged form cut short, and a wrong unit tag */
    expect_reject("$GPVTG,054.7,T,034.4,M,005.5*00", OA_NMEA_REJ_TOO_FEW_FIELDS, 5);
    expect_reject("$GPVTG,054.7,T,034.4,M,005.5,X,010.2,K*00", OA_NMEA_REJ_FIELD_SYNTAX, 6);
    /* GSA fix mode 4, a PRN with a fraction */
    expect_reject("$GPGSA,A,4,04,05,,09,12,,,24,,,,,2.5,1.3,2.1*00", OA_NMEA_REJ_OUT_OF_RANGE, 2);
    expect_reject("$GPGSA,A,3,04.5,05,,09,12,,,24,,,,,2.5,1.3,2.1*00", OA_NMEA_REJ_FIELD_SYNTAX, 3);
    /* PGRME with a unit other than M */
    expect_reject("$PGRME,15.0,F,45.0,M,25.0,M*00", OA_NMEA_REJ_FIELD_SYNTAX, 2);
    /* an address with 6 characters is a vendor id, one with a lower-case letter is bad */
    expect_reject("$GPGGAX,1*00", OA_NMEA_REJ_UNSUPPORTED, 0);
    expect_reject("$GPgGA,1*00", OA_NMEA_REJ_BAD_ADDRESS, 0);
    expect_reject("G", OA_NMEA_REJ_BAD_ADDRESS, 0);
    /* the range edges of time, date and angles, each named by its field */
    expect_reject("$GPGGA,243519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_OUT_OF_RANGE, 1);
    expect_reject("$GPGGA,126019,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_OUT_OF_RANGE, 1);
    expect_reject("$GPGGA,123561,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_OUT_OF_RANGE, 1);
    expect_reject("$GPGGA,123519,4860.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_OUT_OF_RANGE, 2);
    expect_reject("$GPGGA,123519,9100.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_OUT_OF_RANGE, 2);
    expect_reject("$GPGGA,123519,9000.001,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_OUT_OF_RANGE, 2);
    expect_reject("$GPGGA,123519,4807.038,N,18100.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_OUT_OF_RANGE, 4);
    expect_reject("$GPGGA,123519,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_FIELD_SYNTAX, 3);
    expect_reject("$GPGGA,123519,-4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00", OA_NMEA_REJ_FIELD_SYNTAX, 2);
    expect_reject("$GPRMC,113519,A,3238.9145,N,11709.5893,W,000.0,360.0,320998,011.3,E*00", OA_NMEA_REJ_OUT_OF_RANGE, 9);
    expect_reject("$GPRMC,113519,A,3238.9145,N,11709.5893,W,000.0,360.0,001398,011.3,E*00", OA_NMEA_REJ_OUT_OF_RANGE, 9);
    expect_reject("$GPRMC,113519,A,3238.9145,N,11709.5893,W,000.0,360.0,131398,011.3,E*00", OA_NMEA_REJ_OUT_OF_RANGE, 9);
    {
        /* more than 3 decimals of seconds: truncated to ms, a leading + accepted */
        oa_nmea_sentence_t out;
        const char *ok = "$GPGGA,123519.12345,4807.038,N,01131.000,E,1,08,0.9,+545.4,M,46.9,M,,*00";
        assert_int_equal(oa_nmea_parse(&parser, ok, strlen(ok), &out), OA_OK);
        assert_int_equal(out.u.gga.time.ms, ((12 * 60 + 35) * 60 + 19) * 1000 + 123);
    }
}

static void test_rmc_magvar_without_direction_has_no_sign(void **state)
{
    (void)state;
    setup_parser();
    oa_nmea_sentence_t out;
    const char *s = "$GPRMC,113519,A,3238.9145,N,11709.5893,W,000.0,360.0,130998,011.3,*00";
    assert_int_equal(oa_nmea_parse(&parser, s, strlen(s), &out), OA_OK);
    assert_false(out.u.rmc.magvar_deg.present);
    const char *w = "$GPRMC,113519,A,3238.9145,N,11709.5893,W,000.0,360.0,130998,011.3,W*00";
    assert_int_equal(oa_nmea_parse(&parser, w, strlen(w), &out), OA_OK);
    assert_true(out.u.rmc.magvar_deg.present);
    assert_true(out.u.rmc.magvar_deg.value < 0);
    /* a variation that is not a number is tolerated (counted), the fix is kept */
    const char *bad = "$GPRMC,113519,A,3238.9145,N,11709.5893,W,000.0,360.0,130998,1x,E*00";
    assert_int_equal(oa_nmea_parse(&parser, bad, strlen(bad), &out), OA_OK);
    assert_false(out.u.rmc.magvar_deg.present && out.u.rmc.magvar_deg.value != 0);
}

static void test_absent_speeds_convert_to_zero(void **state)
{
    (void)state;
    oa_nmea_dec_t absent;
    memset(&absent, 0, sizeof absent);
    uint32_t flags = 0;
    assert_true(oa_nmea_knots_to_mps_q32(absent, &flags) == 0);
    assert_true(oa_nmea_kmh_to_mps_q32(absent, &flags) == 0);
    assert_true(oa_nmea_dec_q32(absent, &flags) == 0);
    assert_int_equal(flags, 0);
}

/* The coordinate conversion's two roundings (issue 16 rewrite: up to 9 fraction digits in 32
 * bits, more in 64), each at an exact half nano-degree, which rounds up; and the edges. */
static int64_t gga_lat_ndeg(const char *lat)
{
    char s[128];
    snprintf(s, sizeof s, "$GPGGA,123519,%s,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", lat);
    oa_nmea_sentence_t out;
    assert_int_equal(oa_nmea_parse(&parser, s, strlen(s), &out), OA_OK);
    assert_true(out.u.gga.lat.present);
    return out.u.gga.lat.ndeg;
}

static void test_angle_halves_round_up(void **state)
{
    (void)state;
    setup_parser();
    /* 3e-8 minute = 0.5 ndeg (9 fraction digits), 3.00e-8 in 10 digits: 0.5 again */
    assert_int_equal(gga_lat_ndeg("0.000000030"), 1);
    assert_int_equal(gga_lat_ndeg("0.0000000300"), 1);
    assert_int_equal(gga_lat_ndeg("0.000000029"), 0);  /* 0.483 */
    assert_int_equal(gga_lat_ndeg("0.0000000299"), 0); /* 0.498 */
    /* 1.5 ndeg = 9e-8 minute: up to 2 */
    assert_int_equal(gga_lat_ndeg("0.000000090"), 2);
    /* 48 deg 07.038 min, 59.999999999 min (9 digits) and 89 deg 59.9999999999999 min (15) */
    assert_int_equal(gga_lat_ndeg("4807.038"), INT64_C(48117300000));
    assert_int_equal(gga_lat_ndeg("4859.999999999"), INT64_C(48999999999) + 1); /* 999 999 999.98 */
    assert_int_equal(gga_lat_ndeg("8959.9999999999"), INT64_C(90000000000));
    assert_int_equal(gga_lat_ndeg("9000.0000"), INT64_C(90000000000));
    expect_reject("$GPGGA,123519,9000.0001,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", OA_NMEA_REJ_OUT_OF_RANGE, 2);
    expect_reject("$GPGGA,123519,4860.0,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", OA_NMEA_REJ_OUT_OF_RANGE, 2);
    expect_reject("$GPGGA,123519,9100,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", OA_NMEA_REJ_OUT_OF_RANGE, 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_more_rejections),
        cmocka_unit_test(test_angle_halves_round_up),
        cmocka_unit_test(test_rmc_magvar_without_direction_has_no_sign),
        cmocka_unit_test(test_absent_speeds_convert_to_zero),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
