/*
 * ref_sentence_v1.h - the reference for the packing tests: firmware/oa_sentence.c as it was before issue 16's
 * rewrite (digits staged per number, Q32 -> decimal through the 128-bit helpers, a separate
 * checksum pass), public functions renamed v1_* and made static. The tests compare the
 * new encoders byte for byte against it; it is test code, never linked into the firmware.
 */
#ifndef REF_SENTENCE_V1_H
#define REF_SENTENCE_V1_H

#include "oa_checksum.h"
#include "oa_fix.h"
#include "oa_sentence.h"

/* oa_q32_to_decimal as it was: the signed 128-bit product, rounded on the words. */
static int64_t v1_q32_to_decimal(oa_q32_t a, uint8_t scale, uint32_t *flags)
{
    int64_t p = 1;
    for (uint8_t i = 0; i < scale && i < 18u; i++) {
        p *= 10;
    }
    return oa_i128_shr_round(oa_i128_mul64(a, p), OA_Q32_FRAC, flags);
}
/* Field limits, in units of the field's last decimal. */
#define SPEED_DECIMALS 3u
#define SPEED_LIMIT 999999    /* +-999.999 m/s */
#define BIAS_DECIMALS 4u
#define BIAS_LIMIT 999999     /* +-99.9999 m/s^2 */
#define SIGMA_DECIMALS 3u
#define SIGMA_LIMIT 999999    /* 0 .. 999.999 m/s */
#define DISTANCE_INT_LIMIT 9999999 /* +-9 999 999.x m: 7 integer digits */
#if SPEED_LIMIT != BIAS_LIMIT || SPEED_LIMIT != SIGMA_LIMIT
#error "v1_sentence_encode's field loop takes one limit for speed, bias and sigma"
#endif
#define MS_PER_DAY 86400000u

/* Counters stop at UINT32_MAX rather than wrap back to small numbers. */
static void v1_count_one(uint32_t *counter)
{
    if (*counter < UINT32_MAX) {
        (*counter)++;
    }
}

/* The formatters write through a bare cursor and return it advanced: every encoder checks
 * cap >= OA_SENTENCE_BUF_SIZE once, and every field is clamped to its width, so no sentence
 * can pass OA_SENTENCE_MAX_LEN ($INGGA at its widest is 69, $INGST 63;
 * test_oa_sentence.c writes every field at its widest) and no character needs a bounds
 * check of its own. */

/* Unsigned decimal, at least min_digits (<= 10) digits, zero-padded. Every number of these
 * sentences fits 32 bits, where the M3 divides in hardware (no 64-bit library division). */
static char *v1_put_uint(char *p, uint32_t v, unsigned min_digits)
{
    char digits[10];
    unsigned n = 0;
    do {
        digits[n] = (char)('0' + (char)(v % 10u));
        v /= 10u;
        n++;
    } while (v != 0u); /* at most 10 digits */
    while (n < min_digits && n < sizeof digits) {
        digits[n] = '0';
        n++;
    }
    while (n > 0u) {
        n--;
        *p++ = digits[n];
    }
    return p;
}

static uint32_t v1_pow10_u32(unsigned decimals)
{
    uint32_t p = 1u;
    for (unsigned i = 0; i < decimals && i < 9u; i++) {
        p *= 10u;
    }
    return p;
}

/* A decimal integer value/10^decimals as "[-]int.frac" (decimals 1..4; the callers' clamps
 * keep the integer part below 10^7 and so inside 32 bits). */
static char *v1_put_fixed(char *p, int64_t value, unsigned decimals)
{
    uint64_t mag = value < 0 ? (uint64_t)0 - (uint64_t)value : (uint64_t)value;
    uint32_t scale = v1_pow10_u32(decimals);
    if (value < 0) {
        *p++ = '-';
    }
    uint32_t whole = (uint32_t)(mag / scale); /* one division: the remainder from it */
    p = v1_put_uint(p, whole, 1u);
    *p++ = '.';
    return v1_put_uint(p, (uint32_t)(mag - (uint64_t)whole * scale), decimals);
}

/* Round q to decimals and clamp to [lo, hi] (in units of the last decimal). */
static int64_t v1_to_field(oa_sentence_t *enc, oa_q32_t q, uint8_t decimals, int64_t lo, int64_t hi,
                        uint32_t *status)
{
    uint32_t fix_flags = 0;
    int64_t v = v1_q32_to_decimal(q, decimals, &fix_flags);
    if (fix_flags != 0u || v > hi || v < lo) {
        if (fix_flags != 0u) {
            v = q < 0 ? lo : hi;
        } else {
            v = v > hi ? hi : lo;
        }
        *status |= OA_STATUS_SATURATED;
        v1_count_one(&enc->clamped_fields);
    }
    return v;
}

/* Upper-case hex, at least two digits (status fits 8 bits today, 32 tomorrow). */
static const char v1_hex_digits[] = "0123456789ABCDEF";

static char *v1_put_hex(char *p, uint32_t v)
{
    unsigned digits = 8u;
    while (digits > 2u && ((v >> (4u * (digits - 1u))) & 0xFu) == 0u) {
        digits--;
    }
    for (unsigned i = digits; i > 0u; i--) {
        *p++ = v1_hex_digits[(v >> (4u * (i - 1u))) & 0xFu];
    }
    return p;
}

/* UTC as hhmmss.ss, truncated to 0.01 s so 23:59:59.995 never prints as 24:00:00.00;
 * unknown (UINT32_MAX) or not a time of day (counted): empty. */
static char *v1_put_utc(oa_sentence_t *enc, char *p, uint32_t utc_ms)
{
    if (utc_ms < MS_PER_DAY) {
        uint32_t utc_s = utc_ms / 1000u;
        p = v1_put_uint(p, utc_s / 3600u, 2u);
        p = v1_put_uint(p, (utc_s / 60u) % 60u, 2u);
        p = v1_put_uint(p, utc_s % 60u, 2u);
        *p++ = '.';
        p = v1_put_uint(p, (utc_ms % 1000u) / 10u, 2u);
    } else if (utc_ms != UINT32_MAX) {
        v1_count_one(&enc->bad_utc);
    }
    return p;
}

/* "*hh\r\n" and the NUL after what buf holds from its '$' up to p; the length written. */
static size_t v1_finish(oa_sentence_t *enc, char *buf, char *p)
{
    size_t len = (size_t)(p - buf);
    uint8_t sum = oa_checksum_nmea(buf + 1, len - 1u);
    p[0] = '*';
    p[1] = v1_hex_digits[sum >> 4];
    p[2] = v1_hex_digits[sum & 0xFu];
    p[3] = '\r';
    p[4] = '\n';
    p[5] = '\0';
    v1_count_one(&enc->sentences);
    return len + 5u;
}

static char *v1_put_text(char *p, const char *text)
{
    for (; *text != '\0'; text++) {
        *p++ = *text;
    }
    return p;
}

/* An angle in nano-degrees as [d]ddmm.mmmmm,H (deg_digits 2 or 3), clamped to +-limit deg. */
static char *v1_put_angle(oa_sentence_t *enc, char *p, int64_t ndeg, int64_t limit_deg, unsigned deg_digits,
                       char pos, char neg)
{
    const int64_t ndeg_per_deg = 1000000000;
    const int64_t limit = limit_deg * ndeg_per_deg;
    if (ndeg > limit || ndeg < -limit) {
        ndeg = ndeg > 0 ? limit : -limit;
        v1_count_one(&enc->clamped_fields);
    }
    uint64_t mag = ndeg < 0 ? (uint64_t)0 - (uint64_t)ndeg : (uint64_t)ndeg;
    uint32_t deg = (uint32_t)(mag / (uint64_t)ndeg_per_deg);
    /* minutes x 1e5, rounded: frac x 60e5 / 1e9 (frac < 1e9, so the product < 6e15) */
    uint64_t frac = mag % (uint64_t)ndeg_per_deg;
    uint32_t min_e5 = (uint32_t)((frac * 6000000u + 500000000u) / 1000000000u);
    if (min_e5 >= 6000000u) { /* 59.999995' rounds up to the next degree */
        min_e5 -= 6000000u;
        deg++;
    }
    p = v1_put_uint(p, deg, deg_digits);
    p = v1_put_uint(p, min_e5 / 100000u, 2u);
    *p++ = '.';
    p = v1_put_uint(p, min_e5 % 100000u, 5u);
    *p++ = ',';
    /* not a ternary: it would promote both chars to int and narrow back (clang-tidy) */
    if (ndeg < 0) {
        *p++ = neg;
    } else {
        *p++ = pos;
    }
    return p;
}

static bool v1_dr_args_ok(oa_sentence_t *enc, const oa_sentence_dr_t *dr, const char *buf, size_t cap)
{
    if (dr == NULL || buf == NULL || cap < OA_SENTENCE_BUF_SIZE) {
        v1_count_one(&enc->rejected_calls);
        return false;
    }
    return true;
}

static size_t v1_sentence_encode_dr_gga(oa_sentence_t *enc, const oa_sentence_dr_t *dr, char *buf, size_t cap)
{
    if (enc == NULL || !v1_dr_args_ok(enc, dr, buf, cap)) {
        return 0;
    }
    uint32_t status = 0;
    char *p = v1_put_text(buf, "$INGGA,");
    p = v1_put_utc(enc, p, dr->utc_ms);
    *p++ = ',';
    p = v1_put_angle(enc, p, dr->lat_ndeg, 90, 2u, 'N', 'S');
    *p++ = ',';
    p = v1_put_angle(enc, p, dr->lon_ndeg, 180, 3u, 'E', 'W');
    p = v1_put_text(p, ",6,");
    p = v1_put_uint(p, dr->satellites > 99u ? 99u : dr->satellites, 2u);
    p = v1_put_text(p, ",,");
    if (dr->have_alt) {
        p = v1_put_fixed(p, v1_to_field(enc, dr->alt_m, 1u, -99999, 99999, &status), 1u);
    }
    p = v1_put_text(p, ",M,,M,,");
    return v1_finish(enc, buf, p);
}

static size_t v1_sentence_encode_dr_gst(oa_sentence_t *enc, const oa_sentence_dr_t *dr, char *buf, size_t cap)
{
    if (enc == NULL || !v1_dr_args_ok(enc, dr, buf, cap)) {
        return 0;
    }
    uint32_t status = 0;
    int64_t sigma = v1_to_field(enc, dr->sigma_m, 1u, 0, 999999, &status);
    char *p = v1_put_text(buf, "$INGST,");
    p = v1_put_utc(enc, p, dr->utc_ms);
    p = v1_put_text(p, ",,");
    for (unsigned i = 0; i < 5u; i++) {
        if (i == 2u) {
            p = v1_put_text(p, "0.0"); /* orientation of the (circular) error ellipse */
        } else {
            p = v1_put_fixed(p, sigma, 1u);
        }
        *p++ = ',';
    }
    return v1_finish(enc, buf, p);
}

static bool v1_nav_args_ok(oa_sentence_t *enc, const oa_sentence_nav_t *nav, const char *buf, size_t cap)
{
    if (nav == NULL || buf == NULL || cap < OA_SENTENCE_BUF_SIZE) {
        v1_count_one(&enc->rejected_calls);
        return false;
    }
    return true;
}

/* The mode a sentence can claim: no position is no solution, whatever the caller said. */
static char v1_nav_mode(const oa_sentence_nav_t *nav)
{
    if (!nav->have_pos || (nav->mode != 'A' && nav->mode != 'E')) {
        return 'N';
    }
    return nav->mode;
}

/* |speed| x num / den, in units of 0.01, clamped to 0..999999 (9999.99) and counted. */
static char *v1_put_speed(oa_sentence_t *enc, char *p, oa_q32_t speed_mps, int64_t num, int64_t den)
{
    uint32_t fl = 0, status = 0;
    oa_q32_t v = oa_q32_div_int(oa_q32_mul_int(oa_q32_abs(speed_mps), num, &fl), den, &fl);
    int64_t f = fl != 0u ? 999999 : v1_to_field(enc, v, 2u, 0, 999999, &status);
    if (fl != 0u) {
        v1_count_one(&enc->clamped_fields);
    }
    return v1_put_fixed(p, f, 2u);
}

static char *v1_put_course(oa_sentence_t *enc, char *p, const oa_sentence_nav_t *nav)
{
    uint32_t status = 0;
    if (nav->have_course) {
        p = v1_put_fixed(p, v1_to_field(enc, nav->course_deg, 1u, 0, 3600, &status), 1u);
    }
    return p;
}

static size_t v1_sentence_encode_rmc(oa_sentence_t *enc, const oa_sentence_nav_t *nav, char *buf, size_t cap)
{
    if (enc == NULL || !v1_nav_args_ok(enc, nav, buf, cap)) {
        return 0;
    }
    char mode = v1_nav_mode(nav);
    char *p = v1_put_text(buf, "$INRMC,");
    p = v1_put_utc(enc, p, nav->utc_ms);
    p = v1_put_text(p, mode == 'N' ? ",V," : ",A,");
    if (nav->have_pos) {
        p = v1_put_angle(enc, p, nav->lat_ndeg, 90, 2u, 'N', 'S');
        *p++ = ',';
        p = v1_put_angle(enc, p, nav->lon_ndeg, 180, 3u, 'E', 'W');
    } else {
        p = v1_put_text(p, ",,,");
    }
    *p++ = ',';
    p = v1_put_speed(enc, p, nav->speed_mps, 900, 463); /* knots: x 3600 / 1852 */
    *p++ = ',';
    p = v1_put_course(enc, p, nav);
    *p++ = ',';
    if (nav->date_ddmmyy <= 311299u) {
        p = v1_put_uint(p, nav->date_ddmmyy, 6u);
    }
    p = v1_put_text(p, ",,,");
    *p++ = mode;
    return v1_finish(enc, buf, p);
}

static size_t v1_sentence_encode_vtg(oa_sentence_t *enc, const oa_sentence_nav_t *nav, char *buf, size_t cap)
{
    if (enc == NULL || !v1_nav_args_ok(enc, nav, buf, cap)) {
        return 0;
    }
    char *p = v1_put_text(buf, "$INVTG,");
    p = v1_put_course(enc, p, nav);
    p = v1_put_text(p, ",T,,M,");
    p = v1_put_speed(enc, p, nav->speed_mps, 900, 463);
    p = v1_put_text(p, ",N,");
    p = v1_put_speed(enc, p, nav->speed_mps, 18, 5); /* km/h: x 3.6 */
    p = v1_put_text(p, ",K,");
    *p++ = v1_nav_mode(nav);
    return v1_finish(enc, buf, p);
}




static size_t v1_sentence_encode(oa_sentence_t *enc, const oa_solution_t *sol, char *buf, size_t cap)
{
    if (enc == NULL) {
        return 0;
    }
    if (sol == NULL || buf == NULL || cap < OA_SENTENCE_BUF_SIZE) {
        v1_count_one(&enc->rejected_calls);
        return 0;
    }
    uint32_t status = sol->status;
    char *p = v1_put_text(buf, "$POAX,");
    p = v1_put_utc(enc, p, sol->utc_ms);

    /* speed, distance, bias, speed sigma: one loop, so the 64-bit arguments are set up once.
     * Bias and its sigma mean nothing before the first GPS epoch: empty, not 0. */
    const oa_q32_t values[4] = {sol->speed_mps, sol->distance_m, sol->bias_mps2, sol->speed_sigma_mps};
    const uint8_t decimals[4] = {SPEED_DECIMALS, enc->cfg.distance_decimals, BIAS_DECIMALS, SIGMA_DECIMALS};
    int64_t distance_unit = (int64_t)v1_pow10_u32(enc->cfg.distance_decimals);
    for (unsigned i = 0; i < 4u; i++) {
        *p++ = ',';
        if (i >= 2u && sol->epochs == 0u) {
            continue;
        }
        /* SPEED_LIMIT, BIAS_LIMIT and SIGMA_LIMIT are the same 6 digits */
        int64_t hi = i == 1u ? DISTANCE_INT_LIMIT * distance_unit + (distance_unit - 1) : SPEED_LIMIT;
        int64_t lo = i == 3u ? 0 : -hi;
        p = v1_put_fixed(p, v1_to_field(enc, values[i], decimals[i], lo, hi, &status), decimals[i]);
    }

    *p++ = ',';
    p = v1_put_hex(p, status);
    *p++ = ',';
    p = v1_put_uint(p, sol->resets, 1u);
    return v1_finish(enc, buf, p);
}

#endif /* REF_SENTENCE_V1_H */
