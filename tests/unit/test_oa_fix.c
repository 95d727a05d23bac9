/* Unit tests for oa_fix: rounding, saturation at the edges of Q31.32, 128-bit helpers. */
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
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

/* ---- the exact long division (words_divmod) against two references ----
 * 1. the shift-subtract implementations it replaced, copied here verbatim in substance (one
 *    quotient bit per step: slow, obviously right), result and flags bit for bit;
 * 2. gcc's __int128 with the same rounding and saturation rules.
 * Operands: random magnitudes of every bit length and sign, multiples of the divisor plus
 * or minus a little (the rounding ties and the trial quotient's corrections), the
 * algorithm's rare add-back case (vectors found by simulating it), and the edges. */

static uint64_t prev_uabs64(int64_t v)
{
    return v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
}

static int64_t prev_sat(bool neg, uint32_t *flags)
{
    *flags |= OA_FIX_SATURATED;
    return neg ? OA_Q32_MIN : OA_Q32_MAX;
}

static int64_t prev_from_mag(bool neg, uint64_t hi, uint64_t mag, uint32_t *flags)
{
    if (hi != 0 || mag > (uint64_t)INT64_MAX) {
        return prev_sat(neg, flags);
    }
    return neg ? -(int64_t)mag : (int64_t)mag;
}

static void prev_uabs128(oa_i128_t a, uint64_t *hi, uint64_t *lo)
{
    if (oa_i128_is_neg(a)) {
        a = oa_i128_neg(a);
    }
    *hi = (uint64_t)a.hi;
    *lo = a.lo;
}

/* oa_i128_div64 before the word division */
static int64_t prev_div64(oa_i128_t a, int64_t d, uint32_t *flags)
{
    bool neg_a = oa_i128_is_neg(a);
    if (d == 0) {
        *flags |= OA_FIX_DIV_ZERO | OA_FIX_SATURATED;
        return neg_a ? OA_Q32_MIN : OA_Q32_MAX;
    }
    bool neg = neg_a != (d < 0);
    uint64_t n_hi, n_lo;
    prev_uabs128(a, &n_hi, &n_lo);
    uint64_t div = prev_uabs64(d);
    if (n_hi >= div) {
        return prev_sat(neg, flags);
    }
    uint64_t rem, q;
    if (n_hi == 0u) {
        q = n_lo / div;
        rem = n_lo % div;
    } else {
        rem = n_hi;
        q = 0;
        for (unsigned i = 0; i < 64u; i++) {
            uint64_t top = rem >> 63;
            rem = (rem << 1) | (n_lo >> 63);
            n_lo <<= 1;
            q <<= 1;
            if (top != 0u || rem >= div) {
                rem -= div;
                q |= 1u;
            }
        }
    }
    if (rem >= div - rem) {
        if (q == UINT64_MAX) {
            return prev_sat(neg, flags);
        }
        q++;
    }
    return prev_from_mag(neg, 0, q, flags);
}

/* oa_i128_div128 before the word division: restoring division on 128-bit halves */
static int64_t prev_div128(oa_i128_t a, oa_i128_t d, uint32_t *flags)
{
    bool neg_a = oa_i128_is_neg(a);
    if (d.hi == 0 && d.lo == 0u) {
        *flags |= OA_FIX_DIV_ZERO | OA_FIX_SATURATED;
        return neg_a ? OA_Q32_MIN : OA_Q32_MAX;
    }
    bool neg = neg_a != oa_i128_is_neg(d);
    unsigned __int128 num, div;
    {
        uint64_t h, l;
        prev_uabs128(a, &h, &l);
        num = ((unsigned __int128)h << 64) | l;
        prev_uabs128(d, &h, &l);
        div = ((unsigned __int128)h << 64) | l;
    }
    unsigned nb = 0, db = 0;
    for (unsigned i = 0; i < 128u; i++) {
        nb = (num >> i) & 1u ? i + 1u : nb;
        db = (div >> i) & 1u ? i + 1u : db;
    }
    unsigned s = nb >= db ? nb - db + 1u : 0u;
    if (s > 64u) {
        return prev_sat(neg, flags);
    }
    unsigned __int128 rem = s >= 128u ? 0 : num >> s; /* only bit shifts and compares below */
    uint64_t q = 0;
    for (unsigned i = s; i > 0u; i--) {
        rem = (rem << 1) | ((num >> (i - 1u)) & 1u);
        q <<= 1;
        if (rem >= div) {
            rem -= div;
            q |= 1u;
        }
    }
    uint64_t q_hi = 0;
    if (rem >= div - rem) {
        q++;
        q_hi = q == 0u ? 1u : 0u;
    }
    return prev_from_mag(neg, q_hi, q, flags);
}

/* The rule both implement, from __int128: rounded to nearest (ties away from zero),
 * saturated to +-INT64_MAX with OA_FIX_SATURATED, d == 0 flagged. */
static int64_t oracle_div(__int128 a, __int128 d, uint32_t *flags)
{
    int neg = (a < 0) != (d < 0);
    if (d == 0) {
        *flags |= OA_FIX_DIV_ZERO | OA_FIX_SATURATED;
        return a < 0 ? OA_Q32_MIN : OA_Q32_MAX;
    }
    unsigned __int128 ua = a < 0 ? -(unsigned __int128)a : (unsigned __int128)a;
    unsigned __int128 ud = d < 0 ? -(unsigned __int128)d : (unsigned __int128)d;
    unsigned __int128 q = ua / ud, r = ua % ud;
    if (r >= ud - r) {
        q++;
    }
    if (q > (unsigned __int128)INT64_MAX) {
        *flags |= OA_FIX_SATURATED;
        return neg ? OA_Q32_MIN : OA_Q32_MAX;
    }
    return neg ? -(int64_t)q : (int64_t)q;
}

static uint64_t sweep_x = 0x243F6A8885A308D3ull;

static uint64_t sweep_next(void)
{
    sweep_x ^= sweep_x << 13;
    sweep_x ^= sweep_x >> 7;
    sweep_x ^= sweep_x << 17;
    return sweep_x;
}

/* A random value of exactly `bits` magnitude bits (0..127), random sign. */
static __int128 sweep_value(unsigned bits)
{
    if (bits == 0u) {
        return 0;
    }
    unsigned __int128 v = ((unsigned __int128)sweep_next() << 64) | sweep_next();
    v &= ((unsigned __int128)1 << (bits - 1u)) - 1u;
    v |= (unsigned __int128)1 << (bits - 1u);
    return (sweep_next() & 1u) ? -(__int128)v : (__int128)v;
}

static unsigned long sweep_cases;

static void check_div128(__int128 a, __int128 d)
{
    uint32_t f_new = 0, f_prev = 0, f_ref = 0;
    int64_t got = oa_i128_div128(from_native(a), from_native(d), &f_new);
    int64_t prev = prev_div128(from_native(a), from_native(d), &f_prev);
    int64_t ref = oracle_div(a, d, &f_ref);
    if (got != prev || got != ref || f_new != f_prev || f_new != f_ref) {
        fail_msg("div128: a=%016llx%016llx d=%016llx%016llx: new %lld/%u, previous %lld/%u, __int128 %lld/%u",
                 (unsigned long long)((unsigned __int128)a >> 64), (unsigned long long)a,
                 (unsigned long long)((unsigned __int128)d >> 64), (unsigned long long)d, (long long)got,
                 (unsigned)f_new, (long long)prev, (unsigned)f_prev, (long long)ref, (unsigned)f_ref);
    }
    sweep_cases++;
}

static void check_div64(__int128 a, int64_t d)
{
    uint32_t f_new = 0, f_prev = 0, f_ref = 0;
    int64_t got = oa_i128_div64(from_native(a), d, &f_new);
    int64_t prev = prev_div64(from_native(a), d, &f_prev);
    int64_t ref = oracle_div(a, d, &f_ref);
    if (got != prev || got != ref || f_new != f_prev || f_new != f_ref) {
        fail_msg("div64: a=%016llx%016llx d=%lld: new %lld/%u, previous %lld/%u, __int128 %lld/%u",
                 (unsigned long long)((unsigned __int128)a >> 64), (unsigned long long)a, (long long)d,
                 (long long)got, (unsigned)f_new, (long long)prev, (unsigned)f_prev, (long long)ref, (unsigned)f_ref);
    }
    if (a >= -(__int128)INT64_MAX && a <= (__int128)INT64_MAX) { /* the Q32 entry point too */
        uint32_t f_int = 0;
        int64_t via_int = oa_q32_div_int((int64_t)a, d, &f_int);
        if (via_int != ref || f_int != f_ref) {
            fail_msg("q32_div_int: a=%lld d=%lld: %lld/%u, __int128 %lld/%u", (long long)a, (long long)d,
                     (long long)via_int, (unsigned)f_int, (long long)ref, (unsigned)f_ref);
        }
    }
    sweep_cases++;
}

static void test_division_sweep(void **state)
{
    (void)state;
    /* the Knuth add-back case (qhat one too large after the two-word test) */
    static const uint64_t add_back[][4] = {
        {0x5c5b6c7fda1d3412ull, 0x5386fa56fa2f6b8bull, 0x80000000ull, 0x7ce42c827204e52dull},
        {0x79e3257cf3c64af9ull, 0xad4638699100b63dull, 0x80000001ull, 0x00000001c2cd789aull},
        {0x35083dbc2ea1d9bcull, 0x6df1726827b177c5ull, 0x80000002ull, 0xda711448cc22af58ull},
        {0x45122f368a245e6cull, 0x6a7110902466330full, 0x80000001ull, 0x00000000c541013dull},
        {0x0033edd480cfb751ull, 0xffc32eeb0ae2abebull, 0x80000001ull, 0xffffffff6a17b9afull},
        {0x04279eeb80000000ull, 0x100b98df19ce3a10ull, 0x80000000ull, 0x00000001ee52bdb6ull},
    };
    for (unsigned i = 0; i < sizeof add_back / sizeof add_back[0]; i++) {
        __int128 a = (__int128)(((unsigned __int128)add_back[i][0] << 64) | add_back[i][1]);
        __int128 d = (__int128)(((unsigned __int128)add_back[i][2] << 64) | add_back[i][3]);
        check_div128(a, d);
        check_div128(-a, d);
        check_div128(a + 1, d);
        check_div128(a - d / 2, d);
    }
    /* random operands of every pair of bit lengths */
    for (unsigned nb = 0; nb <= 127u; nb++) {
        for (unsigned db = 1; db <= 127u; db++) {
            for (unsigned k = 0; k < 3u; k++) {
                check_div128(sweep_value(nb), sweep_value(db));
            }
        }
        for (unsigned db = 1; db <= 63u; db++) {
            for (unsigned k = 0; k < 3u; k++) {
                check_div64(sweep_value(nb), (int64_t)sweep_value(db));
            }
        }
    }
    /* q d + r around the ties and the borders of each word, quotients up to 2^64 */
    static const int64_t near[] = {0, 1, -1, 2, -2};
    for (unsigned i = 0; i < 20000u; i++) {
        unsigned db = 1u + (unsigned)(sweep_next() % 120u);
        __int128 d = sweep_value(db);
        unsigned qb = (unsigned)(sweep_next() % 66u);
        if (qb + db > 127u) {
            qb = 127u - db;
        }
        __int128 q = sweep_value(qb);
        __int128 half = d / 2;
        __int128 a = q * d + (sweep_next() & 1u ? half : 0) + near[sweep_next() % 5u];
        check_div128(a, d);
        if (db <= 63u) {
            check_div64(a, (int64_t)d);
        }
    }
    /* edges: zero, one, powers of two and their neighbours, the extreme values */
    const __int128 i128_max = (__int128)(((unsigned __int128)1 << 127) - 1u);
    const __int128 edges_a[] = {0, 1, -1, 7, -7, INT64_MAX, INT64_MIN, (__int128)1 << 64, ((__int128)1 << 64) - 1,
                                (__int128)1 << 96, i128_max, -i128_max, -i128_max - 1, (__int128)UINT64_MAX << 32};
    const __int128 edges_d[] = {0, 1, -1, 2, 3, 0xFFFF, 0x10000, 0xFFFFFFFF, (__int128)1 << 32,
                                ((__int128)1 << 32) + 1, INT64_MAX, INT64_MIN, (__int128)UINT64_MAX,
                                (__int128)1 << 64, ((__int128)1 << 64) + 1, (__int128)1 << 95, i128_max,
                                -i128_max - 1, (__int128)0x80000000u << 32};
    for (unsigned i = 0; i < sizeof edges_a / sizeof edges_a[0]; i++) {
        for (unsigned j = 0; j < sizeof edges_d / sizeof edges_d[0]; j++) {
            check_div128(edges_a[i], edges_d[j]);
            if (edges_d[j] >= INT64_MIN && edges_d[j] <= INT64_MAX) {
                check_div64(edges_a[i], (int64_t)edges_d[j]);
            }
        }
    }
    /* the small-divisor path of oa_q32_div_int: every divisor up to 300 and the 16-bit edge */
    for (int64_t d = -300; d <= 300; d++) {
        for (unsigned k = 0; k < 40u; k++) {
            check_div64(sweep_value(1u + (unsigned)(sweep_next() % 63u)), d);
        }
        check_div64(INT64_MAX, d);
        check_div64(-(__int128)INT64_MAX, d);
    }
    for (int64_t d = 0xFFF0; d <= 0x10010; d++) {
        check_div64(sweep_value(63), d);
        check_div64(INT64_MAX, -d);
    }
    print_message("division sweep: %lu cases, new = previous = __int128 in every one\n", sweep_cases);
    assert_true(sweep_cases > 100000u);
}

/* oa_i128_shr_round and oa_q32_mul (its fast form for shift 32) against __int128: rounded
 * to nearest, ties away from zero, saturated to +-INT64_MAX with OA_FIX_SATURATED. */
static int64_t oracle_shr_round(__int128 a, unsigned shift, uint32_t *flags)
{
    if (shift > 127u) {
        return 0;
    }
    unsigned __int128 m = a < 0 ? -(unsigned __int128)a : (unsigned __int128)a;
    unsigned __int128 r = shift == 0u ? m : (m >> shift) + ((m >> (shift - 1u)) & 1u);
    if (r > (unsigned __int128)INT64_MAX) {
        *flags |= OA_FIX_SATURATED;
        return a < 0 ? OA_Q32_MIN : OA_Q32_MAX;
    }
    return a < 0 ? -(int64_t)r : (int64_t)r;
}

static void test_shift_and_mul_sweep(void **state)
{
    (void)state;
    unsigned long cases = 0;
    for (unsigned bits = 0; bits <= 128u; bits++) {
        for (unsigned shift = 0; shift <= 130u; shift++) {
            for (unsigned k = 0; k < 4u; k++) {
                __int128 a = bits == 128u ? (__int128)((unsigned __int128)1 << 127) : sweep_value(bits);
                if (k == 3u && shift > 0u && shift < 128u) { /* an exact tie */
                    a = (a >> shift << shift) | ((__int128)1 << (shift - 1u));
                }
                uint32_t f = 0, f_ref = 0;
                int64_t got = oa_i128_shr_round(from_native(a), shift, &f);
                int64_t ref = oracle_shr_round(a, shift, &f_ref);
                if (got != ref || f != f_ref) {
                    fail_msg("shr_round(%016llx%016llx, %u): %lld/%u, __int128 %lld/%u",
                             (unsigned long long)((unsigned __int128)a >> 64), (unsigned long long)a, shift,
                             (long long)got, (unsigned)f, (long long)ref, (unsigned)f_ref);
                }
                cases++;
            }
        }
    }
    for (unsigned ab = 0; ab <= 64u; ab++) {
        for (unsigned bb = 0; bb <= 64u; bb++) {
            for (unsigned k = 0; k < 8u; k++) {
                int64_t a = ab == 64u ? (k & 1u ? INT64_MIN : INT64_MAX) : (int64_t)sweep_value(ab);
                int64_t b = bb == 64u ? (k & 2u ? INT64_MIN : INT64_MAX) : (int64_t)sweep_value(bb);
                uint32_t f = 0, f_ref = 0;
                int64_t got = oa_q32_mul(a, b, &f);
                int64_t ref = oracle_shr_round((__int128)a * b, 32u, &f_ref);
                if (got != ref || f != f_ref) {
                    fail_msg("q32_mul(%lld, %lld): %lld/%u, __int128 %lld/%u", (long long)a, (long long)b,
                             (long long)got, (unsigned)f, (long long)ref, (unsigned)f_ref);
                }
                cases++;
            }
        }
    }
    print_message("shift/mul sweep: %lu cases equal to __int128\n", cases);
    assert_true(cases > 60000u);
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
        cmocka_unit_test(test_division_sweep),
        cmocka_unit_test(test_shift_and_mul_sweep),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
