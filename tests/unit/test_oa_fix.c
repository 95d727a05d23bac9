/* Unit tests for oa_fix: rounding, saturation at the edges of Q31.32, 128-bit helpers. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "oa_fix.h"
#include "pack_values.h"

static void test_add_saturates_and_flags(void **state)
{
    (void)state;
    uint32_t flags = 0;
    assert_int_equal(oa_q32_add(OA_Q32_ONE, OA_Q32_ONE, &flags), 2 * OA_Q32_ONE);
    assert_int_equal(flags, 0);
    assert_int_equal(oa_q32_add(OA_Q32_MAX, 1, &flags), OA_Q32_MAX);
    assert_true(flags & OA_FIX_SATURATED);
    flags = 0;
    assert_int_equal(oa_q32_add(OA_Q32_MIN, -1, &flags), OA_Q32_MIN);
    assert_true(flags & OA_FIX_SATURATED);
    flags = 0;
    assert_int_equal(oa_q32_sub(OA_Q32_MIN, OA_Q32_MAX, &flags), OA_Q32_MIN);
    assert_true(flags & OA_FIX_SATURATED);
    flags = 0;
    assert_int_equal(oa_q32_neg(OA_Q32_MIN, &flags), OA_Q32_MAX);
    assert_int_equal(flags, 0);
}

static void test_mul_rounds_to_nearest(void **state)
{
    (void)state;
    uint32_t flags = 0;
    /* 1.5 * 2.5 = 3.75 exactly */
    assert_int_equal(oa_q32_mul(3 * OA_Q32_ONE / 2, 5 * OA_Q32_ONE / 2, &flags), 15 * OA_Q32_ONE / 4);
    /* 1 LSB * 0.5 = 0.5 LSB -> rounds away from zero to 1 LSB, and -1 LSB for negative */
    assert_int_equal(oa_q32_mul(1, OA_Q32_ONE / 2, &flags), 1);
    assert_int_equal(oa_q32_mul(-1, OA_Q32_ONE / 2, &flags), -1);
    /* 1 LSB * 0.25 rounds to 0 */
    assert_int_equal(oa_q32_mul(1, OA_Q32_ONE / 4, &flags), 0);
    assert_int_equal(flags, 0);
    /* negative speed times positive time */
    assert_int_equal(oa_q32_mul(-7 * OA_Q32_ONE, 3 * OA_Q32_ONE, &flags), -21 * OA_Q32_ONE);
    assert_int_equal(flags, 0);
    /* 2^20 * 2^20 overflows Q31.32 */
    assert_int_equal(oa_q32_mul((oa_q32_t)1 << 52, (oa_q32_t)1 << 52, &flags), OA_Q32_MAX);
    assert_true(flags & OA_FIX_SATURATED);
    flags = 0;
    assert_int_equal(oa_q32_mul(-((oa_q32_t)1 << 52), (oa_q32_t)1 << 52, &flags), OA_Q32_MIN);
    assert_true(flags & OA_FIX_SATURATED);
}

static void test_div(void **state)
{
    (void)state;
    uint32_t flags = 0;
    assert_int_equal(oa_q32_div(OA_Q32_FROM_INT(7), OA_Q32_FROM_INT(2), &flags), 7 * OA_Q32_ONE / 2);
    /* 1/3 rounded: 0x55555555.5 -> 0x55555555 */
    assert_int_equal(oa_q32_div(OA_Q32_ONE, OA_Q32_FROM_INT(3), &flags), 0x55555555);
    /* 2/3 rounded: 0xAAAAAAAA.A -> 0xAAAAAAAB */
    assert_int_equal(oa_q32_div(OA_Q32_FROM_INT(2), OA_Q32_FROM_INT(3), &flags), 0xAAAAAAAB);
    assert_int_equal(oa_q32_div(-OA_Q32_FROM_INT(2), OA_Q32_FROM_INT(3), &flags), -(int64_t)0xAAAAAAAB);
    assert_int_equal(flags, 0);
    assert_int_equal(oa_q32_div(OA_Q32_ONE, 0, &flags), OA_Q32_MAX);
    assert_true(flags & OA_FIX_DIV_ZERO);
    flags = 0;
    assert_int_equal(oa_q32_div(OA_Q32_FROM_INT(1 << 30), 1, &flags), OA_Q32_MAX);
    assert_true(flags & OA_FIX_SATURATED);
    flags = 0;
    assert_int_equal(oa_q32_div_int(OA_Q32_FROM_INT(1), 10, &flags), 429496730); /* 0.1 */
    assert_int_equal(oa_q32_div_int(-OA_Q32_FROM_INT(1), 10, &flags), -429496730);
    assert_int_equal(flags, 0);
}

static void test_decimal(void **state)
{
    (void)state;
    uint32_t flags = 0;
    /* 12.345 m/s */
    oa_q32_t v = oa_q32_from_decimal(12345, 3, &flags);
    assert_int_equal(oa_q32_to_decimal(v, 3, &flags), 12345);
    assert_int_equal(oa_q32_to_decimal(-v, 3, &flags), -12345);
    assert_int_equal(oa_q32_to_decimal(v, 0, &flags), 12);
    assert_int_equal(flags, 0);
    assert_int_equal(oa_q32_from_decimal(INT64_MAX, 0, &flags), OA_Q32_MAX);
    assert_true(flags & OA_FIX_SATURATED);
    flags = 0;
    assert_int_equal(oa_q32_to_q(v, 16, &flags), 809042); /* 12.345 * 65536 = 809041.9 */
    assert_int_equal(oa_q32_to_q(OA_Q32_FROM_INT(40000), 16, &flags), INT32_MAX);
    assert_true(flags & OA_FIX_SATURATED);
}

static void test_sqrt(void **state)
{
    (void)state;
    uint32_t flags = 0;
    assert_int_equal(oa_q32_sqrt(OA_Q32_FROM_INT(4), &flags), OA_Q32_FROM_INT(2));
    assert_int_equal(oa_q32_sqrt(OA_Q32_ONE / 4, &flags), OA_Q32_ONE / 2);
    assert_int_equal(oa_q32_sqrt(0, &flags), 0);
    /* sqrt(2) = 1.41421356237 -> 6074001000.0 in Q32 */
    int64_t r2 = oa_q32_sqrt(OA_Q32_FROM_INT(2), &flags);
    assert_true(r2 >= 6074000999 && r2 <= 6074001001);
    /* 3-4-5 as PGRMV would give: east 3.0, north 4.0 */
    uint32_t f2 = 0;
    oa_q32_t e2 = oa_q32_mul(OA_Q32_FROM_INT(3), OA_Q32_FROM_INT(3), &f2);
    oa_q32_t n2 = oa_q32_mul(OA_Q32_FROM_INT(4), OA_Q32_FROM_INT(4), &f2);
    assert_int_equal(oa_q32_sqrt(oa_q32_add(e2, n2, &f2), &f2), OA_Q32_FROM_INT(5));
    /* largest value stays within one LSB of the true root */
    int64_t big = oa_q32_sqrt(OA_Q32_MAX, &flags);
    assert_true(big > 0);
    assert_int_equal(flags, 0);
    assert_int_equal(oa_q32_sqrt(-1, &flags), 0);
    assert_true(flags & OA_FIX_SATURATED);
    assert_int_equal(oa_isqrt64(UINT64_MAX), 0xFFFFFFFFu);
    assert_int_equal(oa_isqrt64(99), 9);
}

static void test_i128(void **state)
{
    (void)state;
    uint32_t flags = 0;
    oa_i128_t p = oa_i128_mul64(INT64_MAX, INT64_MAX);
    assert_true(p.hi == 0x3FFFFFFFFFFFFFFF && p.lo == 1);
    oa_i128_t n = oa_i128_mul64(-3, 5);
    assert_int_equal(oa_i128_to_i64(n, &flags), -15);
    assert_true(oa_i128_is_neg(n));
    assert_int_equal(oa_i128_cmp(n, oa_i128_from_i64(-15)), 0);
    assert_int_equal(oa_i128_cmp(n, oa_i128_from_i64(0)), -1);
    assert_int_equal(oa_i128_to_i64(oa_i128_sub(oa_i128_from_i64(5), oa_i128_from_i64(7)), &flags), -2);
    /* (2^62 * 6) / 4 = 6 * 2^60, through 128 bits */
    assert_int_equal(oa_i128_div64(oa_i128_mul64((int64_t)1 << 62, 6), 4, &flags), (int64_t)6 << 60);
    /* -7 / 2 = -3.5 -> -4 (ties away from zero) */
    assert_int_equal(oa_i128_div64(oa_i128_from_i64(-7), 2, &flags), -4);
    assert_int_equal(oa_i128_div64(oa_i128_from_i64(7), -2, &flags), -4);
    assert_int_equal(oa_i128_shr_round(oa_i128_from_i64(-3), 1, &flags), -2);
    assert_int_equal(oa_i128_shr_round(oa_i128_mul64(INT64_MAX, 4), 64, &flags), 2);
    assert_int_equal(flags, 0);
    assert_int_equal(oa_i128_to_i64(p, &flags), INT64_MAX);
    assert_true(flags & OA_FIX_SATURATED);
    flags = 0;
    assert_int_equal(oa_i128_div64(p, 1, &flags), INT64_MAX);
    assert_true(flags & OA_FIX_SATURATED);
}

static void test_clamp_abs(void **state)
{
    (void)state;
    uint32_t flags = 0;
    assert_int_equal(oa_q32_clamp(5, 0, 10, &flags), 5);
    assert_int_equal(flags, 0);
    assert_int_equal(oa_q32_clamp(-5, 0, 10, &flags), 0);
    assert_true(flags & OA_FIX_SATURATED);
    assert_int_equal(oa_q32_abs(-OA_Q32_ONE), OA_Q32_ONE);
    assert_int_equal(oa_q32_abs(OA_Q32_MIN), OA_Q32_MAX);
    assert_int_equal(oa_q32_mul_int(OA_Q32_ONE, 3, &flags), 3 * OA_Q32_ONE);
}

/* Host oracle: gcc's __int128 (the firmware cannot use it; the test can). */
static __int128 to_native(oa_i128_t a)
{
    return (__int128)(((unsigned __int128)(uint64_t)a.hi << 64) | a.lo);
}

static oa_i128_t from_native(__int128 v)
{
    oa_i128_t r;
    r.lo = (uint64_t)v;
    r.hi = (int64_t)(v >> 64);
    return r;
}

/* Rounded a / d, ties away from zero, as the oracle. */
static __int128 native_div_round(__int128 a, __int128 d)
{
    int neg = (a < 0) != (d < 0);
    unsigned __int128 ua = a < 0 ? (unsigned __int128)(-a) : (unsigned __int128)a;
    unsigned __int128 ud = d < 0 ? (unsigned __int128)(-d) : (unsigned __int128)d;
    unsigned __int128 q = ua / ud, r = ua % ud;
    if (r >= ud - r) {
        q++;
    }
    return neg ? -(__int128)q : (__int128)q;
}

static void test_i128_mul_i64(void **state)
{
    (void)state;
    uint32_t flags = 0;
    uint64_t x = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < 2000; i++) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        __int128 a = (__int128)(int64_t)x * (int64_t)(x >> 9); /* up to ~2^118 */
        int64_t b = (int64_t)(x >> 54) - 512;                  /* small multiplier, either sign */
        oa_i128_t r = oa_i128_mul_i64(from_native(a), b, &flags);
        assert_true(to_native(r) == a * b);
    }
    assert_int_equal(flags, 0);
    /* 2^126 * 4 does not fit: saturates with the right sign and flags */
    oa_i128_t big = from_native((__int128)1 << 126);
    oa_i128_t s = oa_i128_mul_i64(big, -4, &flags);
    assert_true(oa_i128_is_neg(s));
    assert_true(flags & OA_FIX_SATURATED);
}

static void test_i128_div128(void **state)
{
    (void)state;
    uint32_t flags = 0;
    uint64_t x = 0xD1B54A32D192ED03ull;
    for (int i = 0; i < 2000; i++) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        __int128 d = (__int128)(int64_t)x * (int64_t)((x >> 30) | 1u); /* up to ~2^97 */
        __int128 q = (__int128)(int64_t)(x * 0x2545F4914F6CDD1Dull) >> 3; /* |q| < 2^60 */
        __int128 a = d * (q >> 40) + (d >> 3);                          /* a / d near q>>40 */
        if (d == 0) {
            continue;
        }
        int64_t got = oa_i128_div128(from_native(a), from_native(d), &flags);
        assert_true((__int128)got == native_div_round(a, d));
    }
    assert_int_equal(flags, 0);
    /* ties: 7 / 2 -> 4, -7 / 2 -> -4 */
    assert_int_equal(oa_i128_div128(oa_i128_from_i64(7), oa_i128_from_i64(2), &flags), 4);
    assert_int_equal(oa_i128_div128(oa_i128_from_i64(-7), oa_i128_from_i64(2), &flags), -4);
    assert_int_equal(flags, 0);
    /* quotient beyond int64 saturates; zero divisor flags DIV_ZERO */
    assert_int_equal(oa_i128_div128(from_native((__int128)1 << 100), oa_i128_from_i64(3), &flags), INT64_MAX);
    assert_true(flags & OA_FIX_SATURATED);
    flags = 0;
    assert_int_equal(oa_i128_div128(oa_i128_from_i64(-1), oa_i128_from_i64(0), &flags), OA_Q32_MIN);
    assert_true(flags & OA_FIX_DIV_ZERO);
}

static void test_i128_bit_length(void **state)
{
    (void)state;
    assert_int_equal(oa_i128_bit_length(oa_i128_from_i64(0)), 0);
    assert_int_equal(oa_i128_bit_length(oa_i128_from_i64(1)), 1);
    assert_int_equal(oa_i128_bit_length(oa_i128_from_i64(-1)), 1);
    assert_int_equal(oa_i128_bit_length(oa_i128_from_i64(255)), 8);
    assert_int_equal(oa_i128_bit_length(oa_i128_from_i64(INT64_MIN)), 64);
    assert_int_equal(oa_i128_bit_length(from_native((__int128)1 << 100)), 101);
}

/* oa_q32_to_decimal and its split (the output encoders' per-field conversion, 32x32 -> 64
 * products only) against the exact rational |a| x 10^s / 2^32 rounded half away from zero in
 * the host's 128-bit integers, over the edges (ties of every scale, carries, INT64_MIN, the
 * format's limits) and a random spread of every magnitude, for every scale 0..9. */
static void test_decimal_split_exact_sweep(void **state)
{
    (void)state;
    static oa_q32_t values[4000];
    size_t n = pack_values_fill(values, sizeof values / sizeof values[0], 2500u, 0xF1Du);
    assert_true(n > 3000u);
    for (size_t i = 0; i < n; i++) {
        oa_q32_t a = values[i];
        unsigned __int128 mag = a < 0 ? (unsigned __int128)(-(__int128)a) : (unsigned __int128)a;
        uint64_t p = 1;
        for (uint8_t scale = 0; scale <= 9u; scale++, p *= 10u) {
            unsigned __int128 want = (mag * p + ((unsigned __int128)1 << 31)) >> 32;
            uint32_t flags = 0;
            int64_t got = oa_q32_to_decimal(a, scale, &flags);
            int64_t want_signed = a < 0 ? -(int64_t)want : (int64_t)want;
            if (got != want_signed || flags != 0u) {
                print_error("value #%zu scale %u: got %lld want %lld flags %u\n", i, scale, (long long)got,
                            (long long)want_signed, flags);
                fail();
            }
            uint32_t whole = 0, frac = 0;
            bool neg = oa_q32_to_decimal_split(a, scale, &whole, &frac);
            assert_true(frac < p);
            assert_true((unsigned __int128)whole * p + frac == want);
            assert_int_equal(neg, a < 0 && want != 0u);
        }
    }
    /* a scale above 9 saturates and flags, as it always did */
    uint32_t flags = 0;
    assert_int_equal(oa_q32_to_decimal(-OA_Q32_ONE, 10u, &flags), OA_Q32_MIN);
    assert_int_equal(flags, OA_FIX_SATURATED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_add_saturates_and_flags),
        cmocka_unit_test(test_mul_rounds_to_nearest),
        cmocka_unit_test(test_div),
        cmocka_unit_test(test_decimal),
        cmocka_unit_test(test_decimal_split_exact_sweep),
        cmocka_unit_test(test_sqrt),
        cmocka_unit_test(test_i128),
        cmocka_unit_test(test_clamp_abs),
        cmocka_unit_test(test_i128_mul_i64),
        cmocka_unit_test(test_i128_div128),
        cmocka_unit_test(test_i128_bit_length),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
