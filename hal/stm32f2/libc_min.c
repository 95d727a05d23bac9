/*
 * libc_min.c - the few C library functions the image calls, written for size.
 *
 * Why: newlib-nano's memcpy/memset/memcmp/strlen are unrolled for speed (~550 B together)
 * and libgcc's __udivmoddi4 (the body of every 64-bit `/` and `%`, __aeabi_uldivmod and
 * __aeabi_ldivmod) is 702 B; the image only ever copies a few dozen bytes at a time and
 * divides 64-bit values mostly by small constants. The linker takes these definitions from
 * this object before it searches libc.a / libgcc.a, so the library members are not pulled in
 * (libgcc's __aeabi_uldivmod / __aeabi_ldivmod wrappers stay and call the __udivmoddi4 here;
 * they catch a zero divisor themselves, before calling it).
 *
 * Every loop is bounded by its length argument or by 64 steps. Built only into the STM32
 * images (hal/stm32f2/CMakeLists.txt), with -fno-tree-loop-distribute-patterns so the loops
 * below are not turned back into calls of themselves.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* libgcc's internal helper (no header declares it). */
uint64_t __udivmoddi4(uint64_t n, uint64_t d, uint64_t *rem);

void *memcpy(void *restrict dst, const void *restrict src, size_t n)
{
    uint8_t *d = dst;
    const uint8_t *s = src;
    for (size_t i = 0; i < n; i++) {
        d[i] = s[i];
    }
    return dst;
}

void *memset(void *dst, int c, size_t n)
{
    uint8_t *d = dst;
    for (size_t i = 0; i < n; i++) {
        d[i] = (uint8_t)c;
    }
    return dst;
}

int memcmp(const void *a, const void *b, size_t n)
{
    const uint8_t *x = a;
    const uint8_t *y = b;
    for (size_t i = 0; i < n; i++) {
        if (x[i] != y[i]) {
            return (int)x[i] - (int)y[i];
        }
    }
    return 0;
}

size_t strlen(const char *s)
{
    size_t n = 0;
    while (s[n] != '\0') {
        n++;
    }
    return n;
}

/* n / d and n % d (into *rem unless NULL). The cases, cheapest first: both fit 32 bits (the
 * M3's UDIV); a divisor below 2^16 (four UDIV steps of 16-bit digits: the remainder stays below
 * 2^16, so each partial dividend fits 32 bits); otherwise restoring division from the
 * divisor aligned under the dividend's top bit, at most 64 steps. d == 0 never reaches here
 * through the __aeabi_ wrappers; called directly it returns UINT64_MAX and *rem = n. */
uint64_t __udivmoddi4(uint64_t n, uint64_t d, uint64_t *rem)
{
    uint64_t q = 0;
    if (d == 0u) {
        q = UINT64_MAX;
    } else if ((n >> 32) == 0u && (d >> 32) == 0u) {
        uint32_t q32 = (uint32_t)n / (uint32_t)d;
        n = (uint32_t)n - q32 * (uint32_t)d;
        q = q32;
    } else if ((d >> 16) == 0u) {
        uint32_t d32 = (uint32_t)d;
        uint32_t r = 0;
        for (unsigned shift = 64u; shift != 0u;) {
            shift -= 16u;
            uint32_t cur = (r << 16) | (uint32_t)((n >> shift) & 0xFFFFu);
            uint32_t digit = cur / d32;
            r = cur - digit * d32;
            q = (q << 16) | digit;
        }
        n = r;
    } else if (n >= d) {
        unsigned steps = (unsigned)(__builtin_clzll(d) - __builtin_clzll(n)); /* 0..47 here */
        d <<= steps;
        for (unsigned i = 0; i <= steps; i++) {
            q <<= 1;
            if (n >= d) {
                n -= d;
                q |= 1u;
            }
            d >>= 1;
        }
    }
    if (rem != NULL) {
        *rem = n;
    }
    return q;
}
