/*
 * oa_fix.h - fixed-point arithmetic for the oneaxis core.
 *
 * One working format, Q31.32 in an int64_t (`oa_q32_t`), carries every physical state of
 * the estimator: speed (m/s), distance (m), acceleration and bias (m/s^2), bias rate
 * (m/s^3), volts, seconds. Range +-2^31, resolution 2^-32 (2.3e-10). Why one wide format
 * and not a Q16.16 per quantity: the open-loop strategy dead-reckons on one bias for an
 * hour, and a bias error e grows a distance error e*t^2/2, so 0.1 m over 3600 s needs the
 * bias to 1.5e-8 m/s^2; Q16 (1.5e-5) cannot hold that. Outputs narrow to the wire formats
 * of docs/output.md. docs/fixed-point.md tabulates each quantity.
 *
 * Every operation rounds to nearest (ties away from zero) and saturates; a saturation
 * ORs OA_FIX_SATURATED into the caller's flag word, so nothing overflows silently and
 * nothing is undefined behaviour. Products and quotients that need more than 64 bits go
 * through the portable 128-bit helpers below (the Cortex-M targets have no __int128).
 */
#ifndef OA_FIX_H
#define OA_FIX_H

#include <stdbool.h>
#include <stdint.h>

typedef int64_t oa_q32_t;

#define OA_Q32_FRAC 32
#define OA_Q32_ONE ((oa_q32_t)1 << OA_Q32_FRAC)
#define OA_Q32_MAX INT64_MAX
#define OA_Q32_MIN (-INT64_MAX) /* symmetric: negation never overflows */

/* An integer (or integer expression) as Q32. Compile-time use only with small values. */
#define OA_Q32_FROM_INT(i) ((oa_q32_t)(i) * OA_Q32_ONE)

/* Flag bits a saturating operation can raise in the caller's flag word. */
enum {
    OA_FIX_SATURATED = 1u << 0, /* a result was clamped to the format's range */
    OA_FIX_DIV_ZERO = 1u << 1   /* a division by zero was asked for (result saturated) */
};

/* A signed 128-bit integer as two 64-bit halves (two's complement). */
typedef struct {
    uint64_t lo;
    int64_t hi;
} oa_i128_t;

/* Saturating a + b. */
oa_q32_t oa_q32_add(oa_q32_t a, oa_q32_t b, uint32_t *flags);

/* Saturating a - b. */
oa_q32_t oa_q32_sub(oa_q32_t a, oa_q32_t b, uint32_t *flags);

/* Saturating -a (only INT64_MIN can saturate, and the core never makes it). */
oa_q32_t oa_q32_neg(oa_q32_t a, uint32_t *flags);

/* a * b in Q32, rounded to nearest, saturated. */
oa_q32_t oa_q32_mul(oa_q32_t a, oa_q32_t b, uint32_t *flags);

/* a / b in Q32, rounded to nearest, saturated; b == 0 raises OA_FIX_DIV_ZERO. */
oa_q32_t oa_q32_div(oa_q32_t a, oa_q32_t b, uint32_t *flags);

/* Saturating a * k for an integer k (no rounding needed). */
oa_q32_t oa_q32_mul_int(oa_q32_t a, int64_t k, uint32_t *flags);

/* a / k for an integer k != 0, rounded to nearest (k == 0 saturates and flags). */
oa_q32_t oa_q32_div_int(oa_q32_t a, int64_t k, uint32_t *flags);

/* Absolute value, saturating. */
oa_q32_t oa_q32_abs(oa_q32_t a);

/* Clamp a into [lo, hi]; raises OA_FIX_SATURATED when it had to clamp. */
oa_q32_t oa_q32_clamp(oa_q32_t a, oa_q32_t lo, oa_q32_t hi, uint32_t *flags);

/* Q32 from a decimal fixed-point value {value, scale}: value / 10^scale (scale 0..18),
 * rounded to nearest (ties away from zero), saturated. */
oa_q32_t oa_q32_from_decimal_any(int64_t value, uint8_t scale, uint32_t *flags);

/* The same, for any call: a compile-time constant of at most 31 bits with scale 0..9 (the
 * default configurations convert about 25 at start-up, each a 128-bit multiply and divide
 * otherwise) folds to its Q32 literal in the compiler, with the same rounding (its product
 * fits 63 bits, so 64-bit arithmetic is exact); everything else calls
 * oa_q32_from_decimal_any. Unoptimised builds always call it. */
#define OA_Q32_DEC_CONST_LIMIT ((int64_t)1 << 31)
__attribute__((always_inline)) static inline oa_q32_t oa_q32_from_decimal(int64_t value, uint8_t scale,
                                                                          uint32_t *flags)
{
    if (__builtin_constant_p(value) && __builtin_constant_p(scale) && value > -OA_Q32_DEC_CONST_LIMIT &&
        value < OA_Q32_DEC_CONST_LIMIT && scale <= 9u) {
        int64_t p = 1;
        for (uint8_t i = 0; i < scale; i++) {
            p *= 10;
        }
        int64_t mag = value < 0 ? -value : value;
        int64_t q = (mag * OA_Q32_ONE + p / 2) / p;
        return value < 0 ? -q : q;
    }
    return oa_q32_from_decimal_any(value, scale, flags);
}

/* Round a Q32 to a decimal fixed-point integer value * 10^scale (scale 0..9), to nearest with
 * ties away from zero. Exact; |result| < 2^61 for every input, so only a scale above 9
 * saturates (and flags). */
int64_t oa_q32_to_decimal(oa_q32_t a, uint8_t scale, uint32_t *flags);

/* 10^0 .. 10^9 (40 bytes, one table for the decimal conversions here and the NMEA parsers). */
extern const uint32_t oa_pow10_u32[10];

/* The same rounding split for printing: |a| rounded to 10^-scale (scale 0..9; above: 9) is
 * *int_part + *frac_part / 10^scale with *frac_part < 10^scale; returns true when a is negative
 * and the rounded value is not zero (the sign a printer writes). Two 32x32 -> 64 products, no
 * division: what the output encoders call per field. */
bool oa_q32_to_decimal_split(oa_q32_t a, uint8_t scale, uint32_t *int_part, uint32_t *frac_part);

/* Narrow Q32 to a Q(31-f).f int32 (f <= 32), rounded and saturated: wire formats. */
int32_t oa_q32_to_q(oa_q32_t a, unsigned frac_bits, uint32_t *flags);

/* Integer square root of a Q32 (a >= 0; negative saturates to 0 and flags). */
oa_q32_t oa_q32_sqrt(oa_q32_t a, uint32_t *flags);

/* Integer square root of an unsigned 64-bit value, floor. Bounded: 32 iterations. */
uint32_t oa_isqrt64(uint64_t v);

/* --- 128-bit helpers (exact unless noted) --- */

/* Widen a 64-bit integer. */
oa_i128_t oa_i128_from_i64(int64_t v);

/* Exact a * b. */
oa_i128_t oa_i128_mul64(int64_t a, int64_t b);

/* a + b (wraps only beyond +-2^127, which the core never approaches). */
oa_i128_t oa_i128_add(oa_i128_t a, oa_i128_t b);

/* a - b. */
oa_i128_t oa_i128_sub(oa_i128_t a, oa_i128_t b);

/* -a. */
oa_i128_t oa_i128_neg(oa_i128_t a);

/* true when a < 0. */
bool oa_i128_is_neg(oa_i128_t a);

/* -1, 0 or 1 as a <, ==, > b. */
int oa_i128_cmp(oa_i128_t a, oa_i128_t b);

/* a >> shift (shift 0..127), rounded to nearest, saturated to int64. */
int64_t oa_i128_shr_round(oa_i128_t a, unsigned shift, uint32_t *flags);

/* a / d rounded to nearest, saturated to int64; d == 0 flags OA_FIX_DIV_ZERO. Bounded:
 * one 128-step shift-subtract loop, so it costs a few hundred cycles on Cortex-M3. */
int64_t oa_i128_div64(oa_i128_t a, int64_t d, uint32_t *flags);

/* Saturate a to int64. */
int64_t oa_i128_to_i64(oa_i128_t a, uint32_t *flags);

/* a * b, 128 x 64 -> 128 bits; a result beyond +-2^127 saturates and flags (the LS solver
 * keeps its products below 2^120 by construction, so this is a guard, not a mode). */
oa_i128_t oa_i128_mul_i64(oa_i128_t a, int64_t b, uint32_t *flags);

/* a / d for a 128-bit divisor, rounded to nearest (ties away from zero), saturated to
 * int64; d == 0 flags OA_FIX_DIV_ZERO. Bounded: a shift-subtract loop of at most 64 steps
 * (one per quotient bit; a quotient that cannot fit saturates before it). */
int64_t oa_i128_div128(oa_i128_t a, oa_i128_t d, uint32_t *flags);

/* Bits needed for |a| (0 for a == 0, 128 for -2^127): picks the shifts that keep products in range. */
unsigned oa_i128_bit_length(oa_i128_t a);

#endif /* OA_FIX_H */
