/* Unit tests for oa_gyro: the 4-byte record (int16 big-endian 0.01 deg/s, status, XOR),
 * sign, scale, zero offset, and rejected records that leave the rate untouched. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <cmocka.h>

#include "oa_gyro.h"

#define Q32 4294967296.0
#define PI 3.14159265358979323846

static void make(uint8_t rec[4], int16_t raw, uint8_t status)
{
    uint16_t u = (uint16_t)raw;
    rec[0] = (uint8_t)(u >> 8);
    rec[1] = (uint8_t)(u & 0xffu);
    rec[2] = status;
    rec[3] = (uint8_t)(rec[0] ^ rec[1] ^ rec[2]);
}

static oa_gyro_t gyro;

static void start(int16_t zero)
{
    oa_gyro_config_t cfg;
    oa_gyro_default_config(&cfg);
    cfg.zero_lsb = zero;
    assert_int_equal(oa_gyro_init(&gyro, &cfg), OA_OK);
}

static void test_scale_and_sign(void **state)
{
    (void)state;
    start(0);
    const int16_t raws[] = {0, 1, -1, 150, -2500, 32767, -32768};
    for (size_t i = 0; i < sizeof raws / sizeof raws[0]; i++) {
        uint8_t rec[4];
        uint32_t flags = 0;
        oa_q32_t rate = 0;
        make(rec, raws[i], 0);
        assert_int_equal(oa_gyro_decode(&gyro, rec, &rate, &flags), OA_OK);
        double want = raws[i] * 0.01 * PI / 180.0;
        assert_true(fabs((double)rate / Q32 - want) < 1e-6 * (1.0 + fabs(want)));
        assert_int_equal(flags, 0);
    }
    assert_int_equal(oa_gyro_counters(&gyro)->records, 7);
}

static void test_zero_offset(void **state)
{
    (void)state;
    start(25);
    uint8_t rec[4];
    uint32_t flags = 0;
    oa_q32_t rate = 1;
    make(rec, 25, 0);
    assert_int_equal(oa_gyro_decode(&gyro, rec, &rate, &flags), OA_OK);
    assert_int_equal(rate, 0);
}

static void test_rejects(void **state)
{
    (void)state;
    start(0);
    uint8_t rec[4];
    uint32_t flags = 0;
    oa_q32_t rate = 12345;
    make(rec, 100, 0);
    rec[3] ^= 0x01u;
    assert_int_equal(oa_gyro_decode(&gyro, rec, &rate, &flags), OA_ERR_CHECKSUM);
    make(rec, 100, 0x80u);
    assert_int_equal(oa_gyro_decode(&gyro, rec, &rate, &flags), OA_ERR_IO);
    assert_int_equal(rate, 12345);
    const oa_gyro_counters_t *c = oa_gyro_counters(&gyro);
    assert_int_equal(c->bad_check, 1);
    assert_int_equal(c->bad_status, 1);
    assert_int_equal(c->records, 0);
    oa_gyro_config_t bad;
    oa_gyro_default_config(&bad);
    bad.nrad_per_lsb = 0;
    assert_int_equal(oa_gyro_init(&gyro, &bad), OA_ERR_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scale_and_sign),
        cmocka_unit_test(test_zero_offset),
        cmocka_unit_test(test_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
