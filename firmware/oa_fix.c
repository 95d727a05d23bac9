/*
 * oa_fix.c - saturating Q31.32 arithmetic and portable 128-bit helpers.
 *
 * No __int128 (absent on 32-bit ARM), no libc, no float. Each loop below is bounded by a
 * constant (64 or 128 steps).
 */
#include "oa_fix.h"

/* ---- private helpers ---- */

static oa_q32_t sat_flag(bool negative, uint32_t *flags)
{
    if (flags != 0) {
        *flags |= OA_FIX_SATURATED;
    }
    return negative ? OA_Q32_MIN : OA_Q32_MAX;
}

/* Unsigned 64x64 -> 128 from 32-bit limbs (what UMULL gives on Cortex-M3). */
static void umul64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
{
    uint64_t a_lo = a & 0xFFFFFFFFu, a_hi = a >> 32;
    uint64_t b_lo = b & 0xFFFFFFFFu, b_hi = b >> 32;
    uint64_t p0 = a_lo * b_lo;
    uint64_t p1 = a_lo * b_hi;
    uint64_t p2 = a_hi * b_lo;
    uint64_t p3 = a_hi * b_hi;
    uint64_t mid = (p0 >> 32) + (p1 & 0xFFFFFFFFu) + (p2 & 0xFFFFFFFFu);
    *lo = (p0 & 0xFFFFFFFFu) | (mid << 32);
    *hi = p3 + (p1 >> 32) + (p2 >> 32) + (mid >> 32);
}

static uint64_t uabs64(int64_t v)
{
    return v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
}

/* |a| of a 128-bit value as unsigned halves. */
static void uabs128(oa_i128_t a, uint64_t *hi, uint64_t *lo)
{
    if (oa_i128_is_neg(a)) {
        a = oa_i128_neg(a);
    }
    *hi = (uint64_t)a.hi;
    *lo = a.lo;
}

/* Signed int64 from a magnitude and a sign, saturating. */
static int64_t from_mag(bool negative, uint64_t hi, uint64_t mag, uint32_t *flags)
{
    if (hi != 0 || mag > (uint64_t)INT64_MAX) {
        return sat_flag(negative, flags);
    }
    return negative ? -(int64_t)mag : (int64_t)mag;
}

/* ---- Q32 operations ---- */

oa_q32_t oa_q32_add(oa_q32_t a, oa_q32_t b, uint32_t *flags)
{
    /* the wrapped sum, and the overflow test on its sign bits (a and b alike, the sum not),
     * instead of two compares against 64-bit limits; the format is symmetric, so a sum of
     * exactly INT64_MIN saturates too */
    uint64_t r = (uint64_t)a + (uint64_t)b;
    if ((((uint64_t)a ^ r) & ((uint64_t)b ^ r)) >> 63 != 0u) {
        return sat_flag(b < 0, flags);
    }
    if (r == (uint64_t)INT64_MIN) {
        return sat_flag(true, flags);
    }
    return (oa_q32_t)r;
}

oa_q32_t oa_q32_neg(oa_q32_t a, uint32_t *flags)
{
    if (a < OA_Q32_MIN) {
        return sat_flag(false, flags);
    }
    return -a;
}

oa_q32_t oa_q32_sub(oa_q32_t a, oa_q32_t b, uint32_t *flags)
{
    return oa_q32_add(a, oa_q32_neg(b, flags), flags);
}

oa_q32_t oa_q32_mul(oa_q32_t a, oa_q32_t b, uint32_t *flags)
{
    return oa_i128_shr_round(oa_i128_mul64(a, b), OA_Q32_FRAC, flags);
}

oa_q32_t oa_q32_div(oa_q32_t a, oa_q32_t b, uint32_t *flags)
{
    oa_i128_t num;
    num.hi = a >> 32; /* a << 32 as 128 bits */
    num.lo = (uint64_t)a << 32;
    return oa_i128_div64(num, b, flags);
}

oa_q32_t oa_q32_mul_int(oa_q32_t a, int64_t k, uint32_t *flags)
{
    return oa_i128_to_i64(oa_i128_mul64(a, k), flags);
}

oa_q32_t oa_q32_div_int(oa_q32_t a, int64_t k, uint32_t *flags)
{
    const uint64_t mk = uabs64(k);
    if (mk == 0u || mk > 0xFFFFu) {
        return oa_i128_div128(oa_i128_from_i64(a), oa_i128_from_i64(k), flags); /* as oa_i128_div64 */
    }
    /* The common divisor is small (the sample rate, 2 rate, a count of ticks): |a| / k as a
     * 32-bit word and two 16-bit digits, three 32/32 divisions (UDIV on the M3), where the
     * general path costs the 128-bit long division. Exact: each remainder is below k < 2^16, so
     * every partial dividend fits 32 bits; the same quotient, remainder and rounding as
     * oa_i128_div64, so the same result bit for bit. */
    const uint32_t d = (uint32_t)mk;
    const uint64_t m = uabs64(a);
    const uint32_t hi = (uint32_t)(m >> 32);
    const uint32_t q_hi = hi / d;
    uint32_t r = hi - q_hi * d;
    uint32_t cur = (r << 16) | ((uint32_t)m >> 16);
    const uint32_t q_mid = cur / d;
    r = cur - q_mid * d;
    cur = (r << 16) | ((uint32_t)m & 0xFFFFu);
    const uint32_t q_lo = cur / d;
    r = cur - q_lo * d;
    uint64_t q = ((uint64_t)q_hi << 32) | ((uint64_t)q_mid << 16) | q_lo;
    if (r >= d - r) { /* to nearest, ties away from zero; q < 2^63 here, so no carry out */
        q++;
    }
    return from_mag((a < 0) != (k < 0), 0, q, flags);
}

oa_q32_t oa_q32_abs(oa_q32_t a)
{
    return a < 0 ? -a : a; /* a >= OA_Q32_MIN by construction of every operation */
}

oa_q32_t oa_q32_clamp(oa_q32_t a, oa_q32_t lo, oa_q32_t hi, uint32_t *flags)
{
    if (a < lo || a > hi) {
        if (flags != 0) {
            *flags |= OA_FIX_SATURATED;
        }
        return a < lo ? lo : hi;
    }
    return a;
}

static int64_t pow10_i64(uint8_t scale)
{
    int64_t p = 1;
    for (uint8_t i = 0; i < scale && i < 18u; i++) {
        p *= 10;
    }
    return p;
}

oa_q32_t oa_q32_from_decimal_any(int64_t value, uint8_t scale, uint32_t *flags)
{
    if (scale > 18u) {
        return sat_flag(value < 0, flags);
    }
    oa_i128_t num = oa_i128_mul64(value, OA_Q32_ONE);
    return oa_i128_div64(num, pow10_i64(scale), flags);
}

const uint32_t oa_pow10_u32[10] = {1u, 10u, 100u, 1000u, 10000u, 100000u, 1000000u, 10000000u,
                                   100000000u, 1000000000u};

bool oa_q32_to_decimal_split(oa_q32_t a, uint8_t scale, uint32_t *int_part, uint32_t *frac_part)
{
    /* |a| = I + F / 2^32, so |a| x 10^s rounded = I x 10^s + floor((F x 10^s + 2^31) / 2^32):
     * the fraction's product fits 64 bits (F < 2^32, 10^s < 2^30) and the integer part is
     * never multiplied here, so |a| up to 2^31 (INT64_MIN's magnitude too) stays exact. */
    uint32_t p = oa_pow10_u32[scale > 9u ? 9u : scale];
    uint64_t mag = uabs64(a);
    uint32_t whole = (uint32_t)(mag >> 32);
    uint32_t frac = (uint32_t)(((uint64_t)(uint32_t)mag * p + 0x80000000u) >> 32);
    if (frac >= p) { /* the fraction rounded up to a whole unit: 9.9995 at 3 decimals is 10.000 */
        frac = 0;
        whole++; /* <= 2^31: no wrap */
    }
    *int_part = whole;
    *frac_part = frac;
    return a < 0 && (whole | frac) != 0u;
}

int64_t oa_q32_to_decimal(oa_q32_t a, uint8_t scale, uint32_t *flags)
{
    if (scale > 9u) {
        return sat_flag(a < 0, flags);
    }
    /* as in the split, but the fraction's carry needs no test here: I x 10^s plus the rounded
     * fraction product is the whole value (<= 2^31 x 10^9 + 10^9 < 2^61, never saturates) */
    uint32_t p = oa_pow10_u32[scale];
    uint64_t mag = uabs64(a);
    uint64_t v = (uint64_t)(uint32_t)(mag >> 32) * p + (((uint64_t)(uint32_t)mag * p + 0x80000000u) >> 32);
    return a < 0 ? -(int64_t)v : (int64_t)v;
}

int32_t oa_q32_to_q(oa_q32_t a, unsigned frac_bits, uint32_t *flags)
{
    if (frac_bits > OA_Q32_FRAC) {
        frac_bits = OA_Q32_FRAC;
    }
    int64_t v = oa_i128_shr_round(oa_i128_from_i64(a), OA_Q32_FRAC - frac_bits, flags);
    if (v > INT32_MAX || v < -INT32_MAX) {
        if (flags != 0) {
            *flags |= OA_FIX_SATURATED;
        }
        return v > 0 ? INT32_MAX : -INT32_MAX;
    }
    return (int32_t)v;
}

/* floor(sqrt(v)), and v - root^2 in *rem. Bounded: 32 iterations. */
static uint32_t isqrt_rem(uint64_t v, uint64_t *rem)
{
    uint64_t root = 0;
    uint64_t bit = (uint64_t)1 << 62;
    while (bit > v) {
        bit >>= 2;
    }
    while (bit != 0) { /* at most 32 iterations; v - root^2 stays in v */
        if (v >= root + bit) {
            v -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    *rem = v;
    return (uint32_t)root;
}

uint32_t oa_isqrt64(uint64_t v)
{
    uint64_t rem;
    return isqrt_rem(v, &rem);
}

/* The square root as it has always been computed (the outputs depend on its last bit): two
 * Newton steps. oa_q32_sqrt below gives the same number and calls this only where the
 * cheaper way cannot tell the last bit. */
static oa_q32_t sqrt_newton(oa_q32_t a, uint32_t *flags)
{
    if (a < 0) {
        if (flags != 0) {
            *flags |= OA_FIX_SATURATED;
        }
        return 0;
    }
    /* result = sqrt(a * 2^32). Below 1.0 the radicand fits 64 bits and isqrt64 is exact;
     * above, isqrt64(a) << 16 is within 2^-16 relative and two Newton steps on the
     * 128-bit radicand bring it to the last bit. */
    if (a < OA_Q32_ONE) {
        return (oa_q32_t)oa_isqrt64((uint64_t)a << 32);
    }
    oa_i128_t radicand;
    radicand.hi = a >> 32;
    radicand.lo = (uint64_t)a << 32;
    int64_t r = (int64_t)((uint64_t)oa_isqrt64((uint64_t)a) << 16);
    for (unsigned i = 0; i < 2u; i++) {
        int64_t q = oa_i128_div64(radicand, r, flags);
        r = (int64_t)(((uint64_t)r + (uint64_t)q + 1u) >> 1);
    }
    return r;
}

/* sqrt_newton's number for every a, at a fraction of its cost (issue 16: two 128-bit divisions
 * were 4 218 of the 5 273 instructions of an epoch's alignment). Below 1.0 it is
 * floor(sqrt(a * 2^32)) = f. Above, its first step from isqrt64(a) << 16 (below the root by less
 * than 2^16) overshoots by less than 2^15 / isqrt64(a) <= 1/2, so with the roundings it lands at
 * r1 = f + d, d in 0..2; the second, r2 = (r1 + round(N / r1) + 1) / 2 with N = a * 2^32, is
 * f + 1 exactly when 2N >= (2(f + 1 - d) - 1) * r1, that is 2 * (N - f^2) >= f + d - 2d^2, and f
 * otherwise (never f + 2 or f - 1). So 2 * rem >= f gives f + 1 and 2 * rem < f - 64 gives f for
 * any d up to 5; only in between (64 values in about 2f: one in 10^10 at road speeds) does d
 * matter, and sqrt_newton itself answers. test_oa_fix compares the two on random values and on
 * values built next to each threshold. */
oa_q32_t oa_q32_sqrt(oa_q32_t a, uint32_t *flags)
{
    if (a < 0) {
        return sqrt_newton(a, flags); /* flagged, 0 */
    }
    uint64_t rem = 0;
    /* floor(sqrt(a * 2^32)): isqrt64(a) and its remainder, then the 16 root bits of the zero low
     * word digit by digit (a root bit set when (rem << 2) >= (root << 2 | 1)); rem <= 2 * root
     * throughout, root < 2^48 and rem < 2^49 at the end: 64 bits suffice */
    uint64_t f = isqrt_rem((uint64_t)a, &rem);
    for (unsigned k = 0; k < 16u; k++) {
        const uint64_t trial = (f << 2) | 1u;
        rem <<= 2;
        f <<= 1;
        if (rem >= trial) {
            rem -= trial;
            f |= 1u;
        }
    }
    if (a < OA_Q32_ONE) {
        return (oa_q32_t)f;
    }
    if (2u * rem >= f) {
        return (oa_q32_t)(f + 1u);
    }
    if (2u * rem + 64u < f) {
        return (oa_q32_t)f;
    }
    return sqrt_newton(a, flags);
}

/* ---- 128-bit ---- */

oa_i128_t oa_i128_from_i64(int64_t v)
{
    oa_i128_t r;
    r.lo = (uint64_t)v;
    r.hi = v < 0 ? -1 : 0;
    return r;
}

bool oa_i128_is_neg(oa_i128_t a)
{
    return a.hi < 0;
}

oa_i128_t oa_i128_add(oa_i128_t a, oa_i128_t b)
{
    oa_i128_t r;
    r.lo = a.lo + b.lo;
    uint64_t carry = r.lo < a.lo ? 1u : 0u;
    r.hi = (int64_t)((uint64_t)a.hi + (uint64_t)b.hi + carry);
    return r;
}

oa_i128_t oa_i128_neg(oa_i128_t a)
{
    oa_i128_t r;
    r.lo = ~a.lo + 1u;
    r.hi = (int64_t)(~(uint64_t)a.hi + (a.lo == 0u ? 1u : 0u)); /* the low word carries iff it was 0 */
    return r;
}

oa_i128_t oa_i128_sub(oa_i128_t a, oa_i128_t b)
{
    /* a - b with a borrow: the same bits as a + (-b) modulo 2^128, in half the code */
    oa_i128_t r;
    r.lo = a.lo - b.lo;
    uint64_t borrow = a.lo < b.lo ? 1u : 0u;
    r.hi = (int64_t)((uint64_t)a.hi - (uint64_t)b.hi - borrow);
    return r;
}

int oa_i128_cmp(oa_i128_t a, oa_i128_t b)
{
    if (a.hi != b.hi) {
        return a.hi < b.hi ? -1 : 1;
    }
    if (a.lo != b.lo) {
        return a.lo < b.lo ? -1 : 1;
    }
    return 0;
}

oa_i128_t oa_i128_mul64(int64_t a, int64_t b)
{
    uint64_t hi, lo;
    umul64(uabs64(a), uabs64(b), &hi, &lo);
    oa_i128_t r;
    r.lo = lo;
    r.hi = (int64_t)hi;
    if ((a < 0) != (b < 0)) {
        r = oa_i128_neg(r);
    }
    return r;
}

int64_t oa_i128_to_i64(oa_i128_t a, uint32_t *flags)
{
    bool neg = oa_i128_is_neg(a);
    uint64_t hi, lo;
    uabs128(a, &hi, &lo);
    return from_mag(neg, hi, lo, flags);
}

/* ---- exact long division on 32-bit words ----
 *
 * Why not shift-subtract: one quotient bit per step on 128-bit values costs about 100
 * instructions a bit on the M3 (oa_i128_div128 measured 6 782 a call), and the M3 has a
 * 32/32 UDIV that gives 16 quotient bits at a time. Knuth's algorithm D (TAOCP 4.3.1) on
 * 32-bit words, with its 64/32 trial division done as two 32/16 UDIV steps (Hacker's Delight
 * 9-3, divlu): every step is exact integer arithmetic, so quotient and remainder are the
 * same integers the shift-subtract loop produced, and so is every rounded result. */

/* (u1 * 2^32 + u0) / v for v with bit 31 set and u1 < v: the 32-bit quotient, and the
 * remainder into *r. */
static uint32_t divlu_norm(uint32_t u1, uint32_t u0, uint32_t v, uint32_t *r)
{
    const uint32_t b = 65536u;
    const uint32_t vn1 = v >> 16, vn0 = v & 0xFFFFu;
    const uint32_t un1 = u0 >> 16, un0 = u0 & 0xFFFFu;
    /* each digit's estimate from the top 16 bits of v is at most 2 too large (v is
     * normalised); the tests bring it down, at most two rounds each */
    uint32_t q1 = u1 / vn1;
    uint32_t rhat = u1 - q1 * vn1;
    while (q1 >= b || q1 * vn0 > b * rhat + un1) {
        q1--;
        rhat += vn1;
        if (rhat >= b) {
            break;
        }
    }
    const uint32_t un21 = u1 * b + un1 - q1 * v; /* modulo 2^32: the true value is below v */
    uint32_t q0 = un21 / vn1;
    rhat = un21 - q0 * vn1;
    while (q0 >= b || q0 * vn0 > b * rhat + un0) {
        q0--;
        rhat += vn1;
        if (rhat >= b) {
            break;
        }
    }
    *r = un21 * b + un0 - q0 * v;
    return q1 * b + q0;
}

/* out[0 .. len] = w[0 .. len-1] << s for s in 0..31: one word more (len >= 1). Inlined: no
 * frame under the solver's deepest chain (the board's stack budget). */
__attribute__((always_inline)) static inline void words_shl(const uint32_t *w, unsigned len, unsigned s, uint32_t *out)
{
    uint32_t carry = 0u;
    for (unsigned i = 0; i < len; i++) {
        out[i] = (w[i] << s) | carry;
        carry = s == 0u ? 0u : w[i] >> (32u - s);
    }
    out[len] = carry;
}

/* u / v for unsigned 128-bit u and v != 0 as words, least significant first: the low 64 bits
 * of the quotient (the callers have checked it fits), and u % v into r[4] (r may be u). Bounded: at most 4
 * quotient words of at most 4 word steps each. */
static uint64_t words_divmod(const uint32_t u[4], const uint32_t v[4], uint32_t r[4])
{
    unsigned m = 4u, n = 4u; /* significant words of u and v */
    while (m > 0u && u[m - 1u] == 0u) {
        m--;
    }
    while (n > 1u && v[n - 1u] == 0u) {
        n--;
    }
    if (m < n) { /* u < v */
        for (unsigned i = 0; i < 4u; i++) {
            r[i] = u[i];
        }
        return 0u;
    }
    /* normalise: shift both left until v's top word has bit 31 set (un gets one more word) */
    const unsigned s = (unsigned)__builtin_clz(v[n - 1u]);
    uint32_t vn[5], un[5];
    words_shl(v, n, s, vn);
    words_shl(u, m, s, un);
    r[0] = r[1] = r[2] = r[3] = 0u; /* u is not read after this: r may be u */
    uint64_t q = 0u; /* the quotient words above the low two are 0 (callers checked), so they shift out */
    for (unsigned j = m - n + 1u; j > 0u; j--) {
        const unsigned jj = j - 1u;
        /* estimate the quotient word from the top two words over v's top word; it is at
         * most 2 too large, and the test on the next word catches almost every excess */
        uint32_t qhat;
        uint64_t rhat;
        if (un[jj + n] >= vn[n - 1u]) { /* only equality is possible: the estimate is b - 1 */
            qhat = UINT32_MAX;
            rhat = (uint64_t)un[jj + n - 1u] + vn[n - 1u];
        } else {
            uint32_t r32;
            qhat = divlu_norm(un[jj + n], un[jj + n - 1u], vn[n - 1u], &r32);
            rhat = r32;
        }
        /* (a one-word divisor's estimate is exact: nothing to test) */
        while (n > 1u && (rhat >> 32) == 0u &&
               (uint64_t)qhat * vn[n - 2u] > ((rhat << 32) | un[jj + n - 2u])) {
            qhat--;
            rhat += vn[n - 1u];
        }
        /* un[jj .. jj+n] -= qhat * vn */
        uint32_t carry = 0u, borrow = 0u;
        for (unsigned i = 0; i < n; i++) {
            const uint64_t p = (uint64_t)qhat * vn[i] + carry;
            carry = (uint32_t)(p >> 32);
            const uint64_t t = (uint64_t)un[i + jj] - (uint32_t)p - borrow;
            un[i + jj] = (uint32_t)t;
            borrow = (uint32_t)(t >> 63); /* it wrapped: 1 borrowed */
        }
        const uint64_t t = (uint64_t)un[jj + n] - carry - borrow;
        un[jj + n] = (uint32_t)t;
        if ((t >> 63) != 0u) { /* qhat was still one too large (rare): add v back */
            qhat--;
            uint32_t c = 0u;
            for (unsigned i = 0; i < n; i++) {
                const uint64_t sum = (uint64_t)un[i + jj] + vn[i] + c;
                un[i + jj] = (uint32_t)sum;
                c = (uint32_t)(sum >> 32);
            }
            un[jj + n] += c;
        }
        q = (q << 32) | qhat;
    }
    /* the remainder is un[0 .. n-1] shifted back */
    for (unsigned i = 0; i < n; i++) {
        r[i] = s == 0u ? un[i] : (un[i] >> s) | (un[i + 1u] << (32u - s));
    }
    return q;
}

int64_t oa_i128_div64(oa_i128_t a, int64_t d, uint32_t *flags)
{
    /* the same rule as a 128-bit divisor (rounded to nearest, ties away from zero, saturated
     * and flagged, d == 0 flagged), through the one long division: no second copy of it in
     * the image (the board's flash budget); the small divisors of oa_q32_div_int never get here */
    return oa_i128_div128(a, oa_i128_from_i64(d), flags);
}

/* Unsigned 128-bit values as four 32-bit words, least significant first, for the long
 * division below. */
static bool words_ge(const uint32_t a[4], const uint32_t b[4])
{
    for (unsigned i = 4u; i > 0u; i--) {
        if (a[i - 1u] != b[i - 1u]) {
            return a[i - 1u] > b[i - 1u];
        }
    }
    return true;
}

/* |a| as words (one copy of the negation for both operands). */
__attribute__((noinline)) static void words_abs(oa_i128_t a, uint32_t w[4])
{
    uint64_t hi, lo;
    uabs128(a, &hi, &lo);
    w[0] = (uint32_t)lo;
    w[1] = (uint32_t)(lo >> 32);
    w[2] = (uint32_t)hi;
    w[3] = (uint32_t)(hi >> 32);
}

/* out = w >> n for n in 0..127 (out may not alias w). */
static void words_shr(const uint32_t w[4], unsigned n, uint32_t out[4])
{
    const unsigned ws = n / 32u, bs = n % 32u;
    for (unsigned k = 0; k < 4u; k++) {
        uint32_t v = k + ws < 4u ? w[k + ws] >> bs : 0u;
        if (bs != 0u && k + ws + 1u < 4u) {
            v |= w[k + ws + 1u] << (32u - bs);
        }
        out[k] = v;
    }
}

/* Bits needed for w: 0 for 0, else 1 + the index of the top set bit. */
static unsigned words_bits(const uint32_t w[4])
{
    for (unsigned i = 4u; i > 0u; i--) {
        if (w[i - 1u] != 0u) {
            return 32u * i - (unsigned)__builtin_clz(w[i - 1u]);
        }
    }
    return 0u;
}

/* a -= b (a >= b). */
static void words_sub(uint32_t a[4], const uint32_t b[4])
{
    uint32_t borrow = 0;
    for (unsigned i = 0; i < 4u; i++) {
        uint64_t t = (uint64_t)a[i] - b[i] - borrow;
        a[i] = (uint32_t)t;
        borrow = (uint32_t)(t >> 32) & 1u; /* all ones above bit 31 when it wrapped */
    }
}

int64_t oa_i128_shr_round(oa_i128_t a, unsigned shift, uint32_t *flags)
{
    bool neg = oa_i128_is_neg(a);
    if (shift > 127u) {
        return 0;
    }
    uint32_t w[4];
    words_abs(a, w);
    /* to nearest, ties away from zero: floor((m + 2^(s-1)) / 2^s) = floor(m / 2^s) + bit s-1
     * of m; the shift on words (a variable 128-bit shift on 64-bit halves is ~3x the code) */
    uint32_t round_bit = shift == 0u ? 0u : (w[(shift - 1u) / 32u] >> ((shift - 1u) % 32u)) & 1u;
    uint32_t r[4];
    words_shr(w, shift, r);
    uint64_t lo = ((uint64_t)r[1] << 32) | r[0];
    uint64_t hi = ((uint64_t)r[3] << 32) | r[2];
    lo += round_bit;
    hi += lo < round_bit ? 1u : 0u;
    return from_mag(neg, hi, lo, flags);
}

oa_i128_t oa_i128_mul_i64(oa_i128_t a, int64_t b, uint32_t *flags)
{
    bool neg = oa_i128_is_neg(a) != (b < 0);
    uint64_t a_hi, a_lo;
    uabs128(a, &a_hi, &a_lo);
    uint64_t mb = uabs64(b);
    uint64_t lo_hi, lo_lo, hi_hi, hi_lo;
    umul64(a_lo, mb, &lo_hi, &lo_lo);
    umul64(a_hi, mb, &hi_hi, &hi_lo);
    uint64_t r_hi = lo_hi + hi_lo;
    oa_i128_t r;
    /* the magnitude must stay below 2^127: no carry out, nothing in hi_hi */
    if (hi_hi != 0u || r_hi < lo_hi || (r_hi >> 63) != 0u) {
        if (flags != 0) {
            *flags |= OA_FIX_SATURATED;
        }
        r.hi = neg ? INT64_MIN : INT64_MAX;
        r.lo = neg ? 0u : UINT64_MAX;
        return r;
    }
    r.hi = (int64_t)r_hi;
    r.lo = lo_lo;
    return neg ? oa_i128_neg(r) : r;
}

int64_t oa_i128_div128(oa_i128_t a, oa_i128_t d, uint32_t *flags)
{
    bool neg_a = oa_i128_is_neg(a);
    if (d.hi == 0 && d.lo == 0u) {
        if (flags != 0) {
            *flags |= OA_FIX_DIV_ZERO | OA_FIX_SATURATED;
        }
        return neg_a ? OA_Q32_MIN : OA_Q32_MAX;
    }
    bool neg = neg_a != oa_i128_is_neg(d);
    /* the magnitudes as four 32-bit words, least significant first */
    uint32_t num[4], div[4]; /* num becomes the remainder, div the rounding threshold d - rem */
    words_abs(a, num);
    words_abs(d, div);
    /* the quotient is below 2^s (s = bits(num) - bits(d) + 1): s > 64 cannot fit int64 */
    const unsigned num_bits = words_bits(num);
    const unsigned div_bits = words_bits(div);
    const unsigned s = num_bits >= div_bits ? num_bits - div_bits + 1u : 0u;
    if (s > 64u) {
        return sat_flag(neg, flags);
    }
    uint64_t q = words_divmod(num, div, num);
    /* round: 2*rem >= d  <=>  rem >= d - rem (in place: d is not needed after) */
    words_sub(div, num);
    uint64_t q_hi = 0; /* 1 when rounding carries q past 2^64 - 1 (then it saturates) */
    if (words_ge(num, div)) {
        q_hi = q == UINT64_MAX ? 1u : 0u; /* q + 1 carries out */
        q++;
    }
    return from_mag(neg, q_hi, q, flags);
}

unsigned oa_i128_bit_length(oa_i128_t a)
{
    uint32_t w[4];
    words_abs(a, w);
    return words_bits(w); /* CLZ on the top word, not a 64-step shift loop */
}
