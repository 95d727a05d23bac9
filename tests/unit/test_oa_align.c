/* Unit tests for oa_align: epochs close on a new UTC second or a PPS, speed source
 * priority PGRMV > RMC > VTG, latency in ticks, midnight without a jump, time going
 * backwards counted and ignored. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "oa_align.h"

static oa_nmea_t parser;
static oa_align_t align;

static int setup(void **state)
{
    (void)state;
    oa_nmea_config_t ncfg;
    oa_nmea_default_config(&ncfg);
    oa_align_config_t acfg;
    oa_align_default_config(&acfg);
    assert_int_equal(acfg.latency_ms, OA_GPS_LATENCY_MS);
    assert_int_equal(acfg.sample_rate_hz, OA_SAMPLE_RATE_HZ);
    if (oa_nmea_init(&parser, &ncfg) != OA_OK || oa_align_init(&align, &acfg) != OA_OK) {
        return -1;
    }
    return 0;
}

static int feed(const char *line, uint32_t tick, oa_gps_obs_t *obs)
{
    oa_nmea_sentence_t s;
    assert_int_equal(oa_nmea_parse(&parser, line, strlen(line), &s), OA_OK);
    return oa_align_sentence(&align, &s, tick, obs);
}

#define RMC_58 "$GPRMC,113258,A,3238.9148,N,10822.4466,W,005.3,247.1,181022,009.3,E*6B"
#define GGA_58 "$GPGGA,113258,3238.9148,N,10822.4466,W,2,08,1.1,1577.4,M,-24.6,M,,*4D"
#define PGRMV_A "$PGRMV,-2.5,-1.1,0.3*58"
#define RMC_59 "$GPRMC,113259,A,3238.9145,N,10822.4482,W,005.0,246.3,181022,009.3,E*6D"

static void test_epoch_closes_on_next_second(void **state)
{
    setup(state);
    oa_gps_obs_t obs;
    memset(&obs, 0, sizeof obs);
    assert_int_equal(feed(RMC_58, 100, &obs), 0);
    assert_int_equal(feed(GGA_58, 100, &obs), 0);
    assert_int_equal(feed("$GPGSA,A,3,02,05,11,12,18,20,25,29,,,,,1.4,1.1,0.9*3D", 101, &obs), 0);
    assert_int_equal(feed(PGRMV_A, 102, &obs), 0);
    assert_int_equal(feed(RMC_59, 110, &obs), 1);
    assert_int_equal(obs.epoch, 0);
    assert_int_equal(obs.utc_ms, ((11 * 60 + 32) * 60 + 58) * 1000);
    assert_int_equal(obs.receive_tick, 100);
    /* 2000 ms at 10 Hz = 20 ticks */
    assert_int_equal(obs.obs_tick, 80);
    assert_true(obs.have & OA_OBS_SPEED_PGRMV);
    uint32_t flags = 0;
    oa_nmea_pgrmv_t v;
    oa_nmea_sentence_t s;
    assert_int_equal(oa_nmea_parse(&parser, PGRMV_A, strlen(PGRMV_A), &s), OA_OK);
    v = s.u.pgrmv;
    assert_int_equal(obs.speed_mps, oa_nmea_pgrmv_speed_q32(&v, &flags));
    assert_int_equal(obs.vel_up_mps, oa_nmea_dec_q32(v.up_mps, &flags));
    assert_true(obs.have & OA_OBS_HAVE_POS);
    assert_int_equal(obs.lat_ndeg, 32648580000LL); /* 32 + 38.9148/60 deg, exactly */
    assert_true(obs.have & OA_OBS_HAVE_ALT);
    assert_int_equal(obs.fix_valid, 1);
    assert_int_equal(oa_align_counters(&align)->epochs, 1);
    /* flush hands out the open second */
    assert_int_equal(oa_align_flush(&align, &obs), 1);
    assert_int_equal(obs.epoch, 1);
    assert_int_equal(obs.receive_tick, 110);
    assert_true(obs.have & OA_OBS_SPEED_RMC);
    assert_int_equal(oa_align_flush(&align, &obs), 0);
}

static void test_speed_fallbacks(void **state)
{
    setup(state);
    oa_gps_obs_t obs;
    /* VTG only */
    assert_int_equal(feed(GGA_58, 0, &obs), 0);
    assert_int_equal(feed("$GPVTG,054.7,T,034.4,M,005.5,N,010.2,K*48", 0, &obs), 0);
    assert_int_equal(oa_align_flush(&align, &obs), 1);
    assert_true(obs.have & OA_OBS_HAVE_SPEED);
    assert_false(obs.have & (OA_OBS_SPEED_PGRMV | OA_OBS_SPEED_RMC));
    uint32_t flags = 0;
    oa_nmea_dec_t kn = {55, 1, true};
    assert_int_equal(obs.speed_mps, oa_nmea_knots_to_mps_q32(kn, &flags));
    assert_int_equal(obs.course_deg, oa_q32_from_decimal(547, 1, &flags));
    /* a later VTG does not replace an RMC speed; a PGRMV does */
    assert_int_equal(feed(RMC_59, 10, &obs), 0);
    assert_int_equal(feed("$GPVTG,054.7,T,034.4,M,009.9,N,010.2,K*48", 10, &obs), 0);
    assert_int_equal(oa_align_flush(&align, &obs), 1);
    assert_true(obs.have & OA_OBS_SPEED_RMC);
    kn.value = 50;
    assert_int_equal(obs.speed_mps, oa_nmea_knots_to_mps_q32(kn, &flags));
}

static void test_invalid_fix(void **state)
{
    setup(state);
    oa_gps_obs_t obs;
    assert_int_equal(feed("$GPRMC,113258,V,,,,,,,181022,,,N*00", 0, &obs), 0);
    assert_int_equal(feed("$GPGGA,113258,,,,,0,00,,,M,,M,,*00", 0, &obs), 0);
    assert_int_equal(oa_align_flush(&align, &obs), 1);
    assert_int_equal(obs.fix_valid, 0);
    assert_true(obs.have & OA_OBS_HAVE_FIX);
    assert_false(obs.have & (OA_OBS_HAVE_SPEED | OA_OBS_HAVE_POS));
}

static void test_midnight_and_backwards(void **state)
{
    setup(state);
    oa_gps_obs_t obs;
    assert_int_equal(feed("$GPRMC,235959,A,3238.9145,N,10822.4482,W,005.0,246.3,181022,,,A*00", 0, &obs), 0);
    assert_int_equal(feed("$GPRMC,000000,A,3238.9145,N,10822.4482,W,005.0,246.3,191022,,,A*00", 10, &obs), 1);
    assert_int_equal(obs.utc_ms, 86399000);
    assert_int_equal(obs.epoch, 0);
    assert_int_equal(oa_align_counters(&align)->midnights, 1);
    assert_int_equal(feed("$GPRMC,000001,A,3238.9145,N,10822.4482,W,005.0,246.3,191022,,,A*00", 20, &obs), 1);
    assert_int_equal(obs.utc_ms, 0);
    assert_int_equal(obs.epoch, 1);
    /* a stale sentence from 5 s ago: counted, held (not taken), the open epoch and the time
     * line unchanged (tests/reliability/test_rel_gps_time.c: what a held second does next) */
    oa_align_t before = align;
    int r = feed("$GPRMC,235956,A,3238.9145,N,10822.4482,W,009.0,246.3,181022,,,A*00", 21, &obs);
    assert_int_equal(r, OA_ERR_RANGE);
    assert_int_equal(oa_align_counters(&align)->time_backwards, 1);
    assert_int_equal(oa_align_counters(&align)->epochs_time_refused, 1);
    before.counters.time_backwards++;
    before.counters.epochs_time_refused++;
    assert_memory_equal(&align.cur, &before.cur, sizeof align.cur);
    assert_memory_equal(&align.counters, &before.counters, sizeof align.counters);
    assert_int_equal(align.last_second, before.last_second);
    assert_int_equal(feed("$GPRMC,000002,A,3238.9145,N,10822.4482,W,005.0,246.3,191022,,,A*00", 30, &obs), 1);
    assert_int_equal(obs.epoch, 2);
    assert_int_equal(obs.utc_ms, 1000);
}

static void test_pps_and_orphans(void **state)
{
    setup(state);
    oa_gps_obs_t obs;
    assert_int_equal(feed(PGRMV_A, 0, &obs), OA_ERR_EMPTY); /* nothing open yet */
    assert_int_equal(oa_align_counters(&align)->orphans, 1);
    assert_int_equal(feed(RMC_58, 5, &obs), 0);
    assert_int_equal(oa_align_pps(&align, 9, &obs), 1);
    assert_int_equal(obs.receive_tick, 5);
    assert_int_equal(obs.obs_tick, 0); /* 5 - 20 floors at 0 */
    assert_int_equal(oa_align_pps(&align, 19, &obs), 0);
    /* a late sentence of the second the PPS closed is ignored and counted */
    assert_int_equal(feed(GGA_58, 20, &obs), 0);
    assert_int_equal(oa_align_counters(&align)->late_after_pps, 1);
    assert_int_equal(oa_align_counters(&align)->pps, 2);
}

static void test_latency_rounding(void **state)
{
    (void)state;
    oa_align_config_t cfg;
    oa_align_default_config(&cfg);
    cfg.latency_ms = 1250;
    cfg.sample_rate_hz = 10;
    oa_align_t a;
    assert_int_equal(oa_align_init(&a, &cfg), OA_OK);
    assert_int_equal(a.latency_ticks, 13); /* 12.5 ticks rounds to 13 */
    cfg.latency_ms = 1249;
    assert_int_equal(oa_align_init(&a, &cfg), OA_OK);
    assert_int_equal(a.latency_ticks, 12);
    cfg.sample_rate_hz = 0;
    assert_int_equal(oa_align_init(&a, &cfg), OA_ERR_INVAL);
}

/* close_on_velocity: the PGRMV closes its epoch at once (a second sooner), sentences of that
 * second after it are ignored and counted, a PGRMV without E/N does not close, and the next
 * second opens as usual. */
static void test_close_on_velocity(void **state)
{
    setup(state);
    oa_align_config_t acfg;
    oa_align_default_config(&acfg);
    acfg.close_on_velocity = 1;
    assert_int_equal(oa_align_init(&align, &acfg), OA_OK);
    oa_gps_obs_t obs;
    memset(&obs, 0, sizeof obs);
    assert_int_equal(feed(GGA_58, 100, &obs), 0);
    assert_int_equal(feed(PGRMV_A, 101, &obs), 1);
    assert_int_equal(obs.receive_tick, 100);
    assert_int_equal(obs.obs_tick, 80);
    assert_true(obs.have & OA_OBS_SPEED_PGRMV);
    assert_true(obs.have & OA_OBS_HAVE_POS);
    /* the rest of second 58 arrives after the close: ignored, counted, nothing lost before */
    assert_int_equal(feed(RMC_58, 102, &obs), 0);
    assert_int_equal(feed("$GPGSA,A,3,02,05,11,12,18,20,25,29,,,,,1.4,1.1,0.9*3D", 102, &obs), 0);
    assert_int_equal(oa_align_counters(&align)->late_after_close, 2);
    assert_int_equal(oa_align_counters(&align)->orphans, 0);
    assert_int_equal(oa_align_counters(&align)->epochs, 1);
    /* second 59: a PGRMV with only the up component does not close it */
    assert_int_equal(feed(RMC_59, 110, &obs), 0);
    assert_int_equal(feed("$PGRMV,,,0.3*5F", 111, &obs), 0);
    assert_int_equal(oa_align_counters(&align)->epochs, 1);
    assert_int_equal(oa_align_flush(&align, &obs), 1);
    assert_true(obs.have & OA_OBS_SPEED_RMC);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_epoch_closes_on_next_second),
        cmocka_unit_test(test_speed_fallbacks),
        cmocka_unit_test(test_invalid_fix),
        cmocka_unit_test(test_midnight_and_backwards),
        cmocka_unit_test(test_pps_and_orphans),
        cmocka_unit_test(test_latency_rounding),
        cmocka_unit_test(test_close_on_velocity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
