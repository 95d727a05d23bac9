/*
 * pack_values.h - the Q32 values the output-packing sweeps feed to both the encoders and their
 * pre-rewrite references (ref_sentence_v1.h, ref_can_v1.h): the edges first (0, +-1 LSB, the
 * format's limits, INT64_MIN, every rounding tie of 0..9 decimals and the LSBs either side of
 * it, carries like 9.9995 -> 10.000, each field's clamp limits), then a deterministic
 * pseudo-random spread over every magnitude (a random 64-bit word shifted right by a random
 * 0..63 bits, either sign), so both the common small values and the huge ones are covered.
 */
#ifndef PACK_VALUES_H
#define PACK_VALUES_H

#include <stddef.h>
#include <stdint.h>

#include "oa_fix.h"

/* splitmix64: a full-period, well-mixed sequence from any seed (the sweep must be the same on
 * every run: a failure names its index and reproduces). */
static inline uint64_t pack_values_next(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

/* The decimal value (k / 10^d) as the nearest Q32 is hard to hit exactly; the tie between
 * two d-decimal outputs, (2k + 1) / (2 x 10^d), is what a rounding error would show at. */
static inline oa_q32_t pack_values_tie(int64_t k, unsigned d)
{
    int64_t p2 = 2;
    for (unsigned i = 0; i < d; i++) {
        p2 *= 10;
    }
    /* (2k + 1) x 2^32 / p2, truncated (the host test's 128-bit arithmetic: k reaches 10^11) */
    return (oa_q32_t)(((__int128)(2 * k + 1) * OA_Q32_ONE) / p2);
}

/* Fill out[0..cap) and return the count: n_random random values after the edges. */
static inline size_t pack_values_fill(oa_q32_t *out, size_t cap, size_t n_random, uint64_t seed)
{
    size_t n = 0;
#define PV_ADD(v)                                                                                  \
    do {                                                                                           \
        if (n < cap) {                                                                             \
            out[n++] = (oa_q32_t)(v);                                                              \
        }                                                                                          \
    } while (0)
    static const int64_t wholes[] = {0, 1, 9, 10, 99, 100, 360, 999, 1000, 9999, 10000, 99999, 100000, 131070,
                                     9999999, 10000000};
    PV_ADD(0);
    PV_ADD(1);
    PV_ADD(-1);
    PV_ADD(OA_Q32_ONE / 2);
    PV_ADD(-(OA_Q32_ONE / 2));
    PV_ADD(OA_Q32_MAX);
    PV_ADD(OA_Q32_MIN);
    PV_ADD(INT64_MIN);
    PV_ADD(OA_Q32_MAX - 1);
    PV_ADD((int64_t)INT32_MAX * OA_Q32_ONE);
    for (size_t w = 0; w < sizeof wholes / sizeof wholes[0]; w++) {
        for (int s = -1; s <= 1; s += 2) {
            int64_t base = s * wholes[w] * OA_Q32_ONE;
            for (int64_t e = -2; e <= 2; e++) {
                PV_ADD(base + e);
            }
            /* just below the next whole: 9.9995 at 3 decimals carries into the integer part */
            for (unsigned d = 0; d <= 4u; d++) {
                int64_t k = wholes[w];
                int64_t p = 1;
                for (unsigned i = 0; i < d; i++) {
                    p *= 10;
                }
                oa_q32_t tie = pack_values_tie(k * p + p - 1, d);
                for (int64_t e = -1; e <= 1; e++) {
                    PV_ADD(s * (tie + e));
                }
            }
        }
    }
    /* ties at every decimal count 0..9, small k */
    for (unsigned d = 0; d <= 9u; d++) {
        for (int64_t k = 0; k < 12; k++) {
            oa_q32_t tie = pack_values_tie(k, d);
            for (int64_t e = -1; e <= 1; e++) {
                PV_ADD(tie + e);
                PV_ADD(-(tie + e));
            }
        }
    }
    uint64_t state = seed;
    for (size_t i = 0; i < n_random; i++) {
        uint64_t r = pack_values_next(&state);
        unsigned shift = (unsigned)(pack_values_next(&state) % 64u);
        int64_t v = (int64_t)((r >> 1) >> (shift > 62u ? 62u : shift));
        PV_ADD((r & 1u) != 0u ? -v : v);
    }
#undef PV_ADD
    return n;
}

#endif /* PACK_VALUES_H */
