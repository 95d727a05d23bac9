/*
 * oa_sentence.c - the $POAX output sentence, formatted with integers only.
 *
 * Each number goes Q32 -> decimal integer (oa_q32_to_decimal: one rounding, exact) ->
 * clamp to the field's width -> digits. The width limits below are what makes
 * OA_SENTENCE_MAX_LEN a bound and not a hope; test_oa_sentence.c writes every field at
 * its widest and checks the length.
 */
#include "oa_sentence.h"

#include "oa_checksum.h"
#include "oa_fix.h"

/* Field limits, in units of the field's last decimal. */
#define SPEED_DECIMALS 3u
#define SPEED_LIMIT 999999    /* +-999.999 m/s */
#define BIAS_DECIMALS 4u
#define BIAS_LIMIT 999999     /* +-99.9999 m/s^2 */
#define SIGMA_DECIMALS 3u
#define SIGMA_LIMIT 999999    /* 0 .. 999.999 m/s */
#define DISTANCE_INT_LIMIT 9999999 /* +-9 999 999.x m: 7 integer digits */
#if SPEED_LIMIT != BIAS_LIMIT || SPEED_LIMIT != SIGMA_LIMIT
#error "oa_sentence_encode's field loop takes one limit for speed, bias and sigma"
#endif
#define MS_PER_DAY 86400000u

/* Counters stop at UINT32_MAX rather than wrap back to small numbers. */
static void count_one(uint32_t *counter)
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
static char *put_uint(char *p, uint32_t v, unsigned min_digits)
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

static uint32_t pow10_u32(unsigned decimals)
{
    uint32_t p = 1u;
    for (unsigned i = 0; i < decimals && i < 9u; i++) {
        p *= 10u;
    }
    return p;
}

/* A decimal integer value/10^decimals as "[-]int.frac" (decimals 1..4; the callers' clamps
 * keep the integer part below 10^7 and so inside 32 bits). */
static char *put_fixed(char *p, int64_t value, unsigned decimals)
{
    uint64_t mag = value < 0 ? (uint64_t)0 - (uint64_t)value : (uint64_t)value;
    uint32_t scale = pow10_u32(decimals);
    if (value < 0) {
        *p++ = '-';
    }
    uint32_t whole = (uint32_t)(mag / scale); /* one division: the remainder from it */
    p = put_uint(p, whole, 1u);
    *p++ = '.';
    return put_uint(p, (uint32_t)(mag - (uint64_t)whole * scale), decimals);
}

/* Round q to decimals and clamp to [lo, hi] (in units of the last decimal). */
static int64_t to_field(oa_sentence_t *enc, oa_q32_t q, uint8_t decimals, int64_t lo, int64_t hi,
                        uint32_t *status)
{
    uint32_t fix_flags = 0;
    int64_t v = oa_q32_to_decimal(q, decimals, &fix_flags);
    if (fix_flags != 0u || v > hi || v < lo) {
        if (fix_flags != 0u) {
            v = q < 0 ? lo : hi;
        } else {
            v = v > hi ? hi : lo;
        }
        *status |= OA_STATUS_SATURATED;
        count_one(&enc->clamped_fields);
    }
    return v;
}

/* Upper-case hex, at least two digits (status fits 8 bits today, 32 tomorrow). */
static const char hex_digits[] = "0123456789ABCDEF";

static char *put_hex(char *p, uint32_t v)
{
    unsigned digits = 8u;
    while (digits > 2u && ((v >> (4u * (digits - 1u))) & 0xFu) == 0u) {
        digits--;
    }
    for (unsigned i = digits; i > 0u; i--) {
        *p++ = hex_digits[(v >> (4u * (i - 1u))) & 0xFu];
    }
    return p;
}

/* UTC as hhmmss.ss, truncated to 0.01 s so 23:59:59.995 never prints as 24:00:00.00;
 * unknown (UINT32_MAX) or not a time of day (counted): empty. */
static char *put_utc(oa_sentence_t *enc, char *p, uint32_t utc_ms)
{
    if (utc_ms < MS_PER_DAY) {
        uint32_t utc_s = utc_ms / 1000u;
        p = put_uint(p, utc_s / 3600u, 2u);
        p = put_uint(p, (utc_s / 60u) % 60u, 2u);
        p = put_uint(p, utc_s % 60u, 2u);
        *p++ = '.';
        p = put_uint(p, (utc_ms % 1000u) / 10u, 2u);
    } else if (utc_ms != UINT32_MAX) {
        count_one(&enc->bad_utc);
    }
    return p;
}

/* "*hh\r\n" and the NUL after what buf holds from its '$' up to p; the length written. */
static size_t finish(oa_sentence_t *enc, char *buf, char *p)
{
    size_t len = (size_t)(p - buf);
    uint8_t sum = oa_checksum_nmea(buf + 1, len - 1u);
    p[0] = '*';
    p[1] = hex_digits[sum >> 4];
    p[2] = hex_digits[sum & 0xFu];
    p[3] = '\r';
    p[4] = '\n';
    p[5] = '\0';
    count_one(&enc->sentences);
    return len + 5u;
}

static char *put_text(char *p, const char *text)
{
    for (; *text != '\0'; text++) {
        *p++ = *text;
    }
    return p;
}

/* An angle in nano-degrees as [d]ddmm.mmmmm,H (deg_digits 2 or 3), clamped to +-limit deg. */
static char *put_angle(oa_sentence_t *enc, char *p, int64_t ndeg, int64_t limit_deg, unsigned deg_digits,
                       char pos, char neg)
{
    const int64_t ndeg_per_deg = 1000000000;
    const int64_t limit = limit_deg * ndeg_per_deg;
    if (ndeg > limit || ndeg < -limit) {
        ndeg = ndeg > 0 ? limit : -limit;
        count_one(&enc->clamped_fields);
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
    p = put_uint(p, deg, deg_digits);
    p = put_uint(p, min_e5 / 100000u, 2u);
    *p++ = '.';
    p = put_uint(p, min_e5 % 100000u, 5u);
    *p++ = ',';
    /* not a ternary: it would promote both chars to int and narrow back (clang-tidy) */
    if (ndeg < 0) {
        *p++ = neg;
    } else {
        *p++ = pos;
    }
    return p;
}

static bool dr_args_ok(oa_sentence_t *enc, const oa_sentence_dr_t *dr, const char *buf, size_t cap)
{
    if (dr == NULL || buf == NULL || cap < OA_SENTENCE_BUF_SIZE) {
        count_one(&enc->rejected_calls);
        return false;
    }
    return true;
}

size_t oa_sentence_encode_dr_gga(oa_sentence_t *enc, const oa_sentence_dr_t *dr, char *buf, size_t cap)
{
    if (enc == NULL || !dr_args_ok(enc, dr, buf, cap)) {
        return 0;
    }
    uint32_t status = 0;
    char *p = put_text(buf, "$INGGA,");
    p = put_utc(enc, p, dr->utc_ms);
    *p++ = ',';
    p = put_angle(enc, p, dr->lat_ndeg, 90, 2u, 'N', 'S');
    *p++ = ',';
    p = put_angle(enc, p, dr->lon_ndeg, 180, 3u, 'E', 'W');
    p = put_text(p, ",6,");
    p = put_uint(p, dr->satellites > 99u ? 99u : dr->satellites, 2u);
    p = put_text(p, ",,");
    if (dr->have_alt) {
        p = put_fixed(p, to_field(enc, dr->alt_m, 1u, -99999, 99999, &status), 1u);
    }
    p = put_text(p, ",M,,M,,");
    return finish(enc, buf, p);
}

size_t oa_sentence_encode_dr_gst(oa_sentence_t *enc, const oa_sentence_dr_t *dr, char *buf, size_t cap)
{
    if (enc == NULL || !dr_args_ok(enc, dr, buf, cap)) {
        return 0;
    }
    uint32_t status = 0;
    int64_t sigma = to_field(enc, dr->sigma_m, 1u, 0, 999999, &status);
    char *p = put_text(buf, "$INGST,");
    p = put_utc(enc, p, dr->utc_ms);
    p = put_text(p, ",,");
    for (unsigned i = 0; i < 5u; i++) {
        if (i == 2u) {
            p = put_text(p, "0.0"); /* orientation of the (circular) error ellipse */
        } else {
            p = put_fixed(p, sigma, 1u);
        }
        *p++ = ',';
    }
    return finish(enc, buf, p);
}

static bool nav_args_ok(oa_sentence_t *enc, const oa_sentence_nav_t *nav, const char *buf, size_t cap)
{
    if (nav == NULL || buf == NULL || cap < OA_SENTENCE_BUF_SIZE) {
        count_one(&enc->rejected_calls);
        return false;
    }
    return true;
}

/* The mode a sentence can claim: no position is no solution, whatever the caller said. */
static char nav_mode(const oa_sentence_nav_t *nav)
{
    if (!nav->have_pos || (nav->mode != 'A' && nav->mode != 'E')) {
        return 'N';
    }
    return nav->mode;
}

/* |speed| x num / den, in units of 0.01, clamped to 0..999999 (9999.99) and counted. */
static char *put_speed(oa_sentence_t *enc, char *p, oa_q32_t speed_mps, int64_t num, int64_t den)
{
    uint32_t fl = 0, status = 0;
    oa_q32_t v = oa_q32_div_int(oa_q32_mul_int(oa_q32_abs(speed_mps), num, &fl), den, &fl);
    int64_t f = fl != 0u ? 999999 : to_field(enc, v, 2u, 0, 999999, &status);
    if (fl != 0u) {
        count_one(&enc->clamped_fields);
    }
    return put_fixed(p, f, 2u);
}

static char *put_course(oa_sentence_t *enc, char *p, const oa_sentence_nav_t *nav)
{
    uint32_t status = 0;
    if (nav->have_course) {
        p = put_fixed(p, to_field(enc, nav->course_deg, 1u, 0, 3600, &status), 1u);
    }
    return p;
}

size_t oa_sentence_encode_rmc(oa_sentence_t *enc, const oa_sentence_nav_t *nav, char *buf, size_t cap)
{
    if (enc == NULL || !nav_args_ok(enc, nav, buf, cap)) {
        return 0;
    }
    char mode = nav_mode(nav);
    char *p = put_text(buf, "$INRMC,");
    p = put_utc(enc, p, nav->utc_ms);
    p = put_text(p, mode == 'N' ? ",V," : ",A,");
    if (nav->have_pos) {
        p = put_angle(enc, p, nav->lat_ndeg, 90, 2u, 'N', 'S');
        *p++ = ',';
        p = put_angle(enc, p, nav->lon_ndeg, 180, 3u, 'E', 'W');
    } else {
        p = put_text(p, ",,,");
    }
    *p++ = ',';
    p = put_speed(enc, p, nav->speed_mps, 900, 463); /* knots: x 3600 / 1852 */
    *p++ = ',';
    p = put_course(enc, p, nav);
    *p++ = ',';
    if (nav->date_ddmmyy <= 311299u) {
        p = put_uint(p, nav->date_ddmmyy, 6u);
    }
    p = put_text(p, ",,,");
    *p++ = mode;
    return finish(enc, buf, p);
}

size_t oa_sentence_encode_vtg(oa_sentence_t *enc, const oa_sentence_nav_t *nav, char *buf, size_t cap)
{
    if (enc == NULL || !nav_args_ok(enc, nav, buf, cap)) {
        return 0;
    }
    char *p = put_text(buf, "$INVTG,");
    p = put_course(enc, p, nav);
    p = put_text(p, ",T,,M,");
    p = put_speed(enc, p, nav->speed_mps, 900, 463);
    p = put_text(p, ",N,");
    p = put_speed(enc, p, nav->speed_mps, 18, 5); /* km/h: x 3.6 */
    p = put_text(p, ",K,");
    *p++ = nav_mode(nav);
    return finish(enc, buf, p);
}

void oa_sentence_default_config(oa_sentence_config_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    cfg->rate_hz = OA_SENTENCE_RATE_HZ;
    cfg->distance_decimals = OA_SENTENCE_DISTANCE_DECIMALS;
}

static oa_err_t check(const oa_sentence_config_t *cfg, oa_init_error_t *why)
{
    OA_CHECK_MIN(why, "oa_sentence", cfg, rate_hz, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_sentence", cfg, rate_hz, OA_SAMPLE_RATE_HZ, "OA_SAMPLE_RATE_HZ", OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_sentence", cfg, distance_decimals, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_sentence", cfg, distance_decimals, 3u, NULL, OA_INIT_VALUE_INT);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_sentence_check_config(const oa_sentence_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_sentence_init(oa_sentence_t *enc, const oa_sentence_config_t *cfg)
{
    if (enc == NULL || cfg == NULL || check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    enc->cfg = *cfg;
    enc->sentences = 0;
    enc->clamped_fields = 0;
    enc->bad_utc = 0;
    enc->rejected_calls = 0;
    return OA_OK;
}

bool oa_sentence_due(const oa_sentence_t *enc, uint32_t tick)
{
    if (enc == NULL) {
        return false;
    }
    /* A sentence whenever tick * rate / sample_rate reaches a new integer. */
    /* (tick * rate) mod R == ((tick mod R) * rate) mod R: 32-bit, no overflow (rate <= R) */
    uint32_t phase = ((tick % OA_SAMPLE_RATE_HZ) * enc->cfg.rate_hz) % OA_SAMPLE_RATE_HZ;
    return phase < enc->cfg.rate_hz;
}

size_t oa_sentence_encode(oa_sentence_t *enc, const oa_solution_t *sol, char *buf, size_t cap)
{
    if (enc == NULL) {
        return 0;
    }
    if (sol == NULL || buf == NULL || cap < OA_SENTENCE_BUF_SIZE) {
        count_one(&enc->rejected_calls);
        return 0;
    }
    uint32_t status = sol->status;
    char *p = put_text(buf, "$POAX,");
    p = put_utc(enc, p, sol->utc_ms);

    /* speed, distance, bias, speed sigma: one loop, so the 64-bit arguments are set up once.
     * Bias and its sigma mean nothing before the first GPS epoch: empty, not 0. */
    const oa_q32_t values[4] = {sol->speed_mps, sol->distance_m, sol->bias_mps2, sol->speed_sigma_mps};
    const uint8_t decimals[4] = {SPEED_DECIMALS, enc->cfg.distance_decimals, BIAS_DECIMALS, SIGMA_DECIMALS};
    int64_t distance_unit = (int64_t)pow10_u32(enc->cfg.distance_decimals);
    for (unsigned i = 0; i < 4u; i++) {
        *p++ = ',';
        if (i >= 2u && sol->epochs == 0u) {
            continue;
        }
        /* SPEED_LIMIT, BIAS_LIMIT and SIGMA_LIMIT are the same 6 digits */
        int64_t hi = i == 1u ? DISTANCE_INT_LIMIT * distance_unit + (distance_unit - 1) : SPEED_LIMIT;
        int64_t lo = i == 3u ? 0 : -hi;
        p = put_fixed(p, to_field(enc, values[i], decimals[i], lo, hi, &status), decimals[i]);
    }

    *p++ = ',';
    p = put_hex(p, status);
    *p++ = ',';
    p = put_uint(p, sol->resets, 1u);
    return finish(enc, buf, p);
}
