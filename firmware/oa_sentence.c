/*
 * oa_sentence.c - the $POAX output sentence (and the $IN* sentences for gpsd), formatted with
 * integers only.
 *
 * Each number goes Q32 -> integer and fraction digits (oa_q32_to_decimal_split: one rounding,
 * exact, two 32x32 -> 64 products and no division) -> clamp to the field's width -> digits
 * written straight into the caller's buffer, the NMEA checksum accumulated as they are
 * written (no second pass). The width limits below are what makes OA_SENTENCE_MAX_LEN a
 * bound and not a hope: every encoder checks the caller's capacity once, against that bound,
 * and no field or character needs a check of its own. test_oa_sentence.c writes every field
 * at its widest and checks the length, and compares every encoder byte for byte with the
 * implementation this one replaced (tests/unit/ref_sentence_v1.h) over a sweep of values.
 */
#include "oa_sentence.h"

#include "oa_fix.h"

/* Field limits: the largest magnitude each field prints, as integer part and fraction digits. */
#define SPEED_DECIMALS 3u
#define SPEED_MAX_INT 999u        /* +-999.999 m/s */
#define BIAS_DECIMALS 4u
#define BIAS_MAX_INT 99u          /* +-99.9999 m/s^2 */
#define SIGMA_DECIMALS 3u
#define SIGMA_MAX_INT 999u        /* 0 .. 999.999 m/s */
#define DISTANCE_MAX_INT 9999999u /* +-9 999 999.x m: 7 integer digits */
#define MS_PER_DAY 86400000u

/* The widest $POAX, field by field ("," after each but the last): the sum is the bound the
 * single capacity check of oa_sentence_encode rests on. */
#define POAX_WIDEST                                                                               \
    (6u /* "$POAX," */ + 9u /* hhmmss.ss */ + 1u + 8u /* -999.999 */ + 1u + 12u /* -9999999.999 */ + \
     1u + 8u /* -99.9999 */ + 1u + 7u /* 999.999 */ + 1u + 8u /* status, 8 hex digits */ + 1u +    \
     10u /* resets, a uint32_t */ + 5u /* "*hh\r\n" */)
_Static_assert(POAX_WIDEST <= OA_SENTENCE_MAX_LEN, "a $POAX at its widest must fit OA_SENTENCE_MAX_LEN");

/* Counters stop at UINT32_MAX rather than wrap back to small numbers. */
static void count_one(uint32_t *counter)
{
    if (*counter < UINT32_MAX) {
        (*counter)++;
    }
}

/* The output cursor: where the next character goes, and the XOR of every character written
 * after the '$' (the NMEA checksum, so finish needs no pass over the sentence). The helpers
 * copy both into locals and store them back once: a store through a char pointer may alias
 * the struct, which would otherwise reload them after every character. */
typedef struct {
    char *p;
    uint32_t sum;
} out_t;

static void put_char(out_t *o, char c)
{
    *o->p++ = c;
    o->sum ^= (uint8_t)c;
}

static void put_text(out_t *o, const char *text)
{
    char *p = o->p;
    uint32_t sum = o->sum;
    for (; *text != '\0'; text++) { /* string literals of this file: at most 7 characters */
        *p++ = *text;
        sum ^= (uint8_t)*text;
    }
    o->p = p;
    o->sum = sum;
}

/* v's low n decimal digits, zero-padded, into end - n .. end - 1, last digit first; returns
 * their XOR for the checksum. */
static uint32_t digits_back(char *end, uint32_t v, unsigned n)
{
    uint32_t sum = 0;
    for (; n > 0u; n--) { /* n <= 10 */
        uint32_t next = v / 10u;
        uint32_t c = (uint32_t)'0' + (v - next * 10u);
        *--end = (char)c;
        sum ^= c;
        v = next;
    }
    return sum;
}

/* [lead][-]whole[.frac]: whole in at least min_digits digits (zero-padded), frac in exactly
 * decimals digits (none, and no '.', for 0); lead '\0' for none. Every number of these
 * sentences goes through here: the cursor and the checksum stay in registers for the whole
 * number, and only its digit count is computed before the digits are written into place. */
static void put_number(out_t *o, char lead, bool neg, uint32_t whole, unsigned min_digits, uint32_t frac,
                       unsigned decimals)
{
    char *p = o->p;
    uint32_t sum = o->sum;
    if (lead != '\0') {
        *p++ = lead;
        sum ^= (uint8_t)lead;
    }
    if (neg) {
        *p++ = '-';
        sum ^= (uint8_t)'-';
    }
    unsigned n = 1;
    for (uint32_t rest = whole / 10u; rest != 0u; rest /= 10u) { /* at most 9 iterations */
        n++;
    }
    n = n > min_digits ? n : min_digits;
    p += n;
    sum ^= digits_back(p, whole, n);
    if (decimals != 0u) {
        *p++ = '.';
        sum ^= (uint8_t)'.';
        p += decimals;
        sum ^= digits_back(p, frac, decimals);
    }
    o->p = p;
    o->sum = sum;
}

/* A rounded, clamped decimal field: |value| = whole + frac / 10^decimals. */
typedef struct {
    uint32_t whole;
    uint32_t frac;
    uint8_t decimals;
    bool neg;
} field_t;

/* A field's largest fraction when it is all nines (10^decimals - 1): what to_field computes
 * only when it clamps. */
#define ALL_NINES UINT32_MAX

/* Round q to decimals into *f, its magnitude clamped to max_whole.max_frac; a non_negative
 * field clamps a negative value to 0. A clamp sets OA_STATUS_SATURATED in *status and counts. */
static void to_field(oa_sentence_t *enc, oa_q32_t q, uint8_t decimals, uint32_t max_whole, uint32_t max_frac,
                     bool non_negative, uint32_t *status, field_t *f)
{
    f->decimals = decimals;
    f->neg = oa_q32_to_decimal_split(q, decimals, &f->whole, &f->frac);
    if (f->neg && non_negative) {
        f->whole = 0;
        f->frac = 0;
        f->neg = false;
    } else if (f->whole > max_whole || (f->whole == max_whole && f->frac > max_frac)) {
        f->whole = max_whole; /* the sign stays: -hi for a signed field */
        if (max_frac == ALL_NINES) {
            max_frac = 9u;
            for (unsigned d = 1u; d < decimals; d++) { /* decimals <= 4 */
                max_frac = max_frac * 10u + 9u;
            }
        }
        f->frac = max_frac;
    } else {
        return;
    }
    *status |= OA_STATUS_SATURATED;
    count_one(&enc->clamped_fields);
}

/* ",[-]int.frac" or "[-]int.frac" (lead '\0'), the fraction exactly f->decimals digits. */
static void put_field(out_t *o, char lead, const field_t *f)
{
    put_number(o, lead, f->neg, f->whole, 1u, f->frac, f->decimals);
}

/* ",hh..": upper-case hex, at least two digits (status fits 8 bits today, 32 tomorrow). */
static const char hex_digits[] = "0123456789ABCDEF";

static void put_hex(out_t *o, char lead, uint32_t v)
{
    unsigned n = 2u;
    while (n < 8u && (v >> (4u * n)) != 0u) {
        n++;
    }
    char *p = o->p;
    uint32_t sum = o->sum ^ (uint8_t)lead;
    *p++ = lead;
    for (unsigned i = n; i > 0u; i--) {
        char c = hex_digits[(v >> (4u * (i - 1u))) & 0xFu];
        *p++ = c;
        sum ^= (uint8_t)c;
    }
    o->p = p;
    o->sum = sum;
}

/* UTC as hhmmss.ss, truncated to 0.01 s so 23:59:59.995 never prints as 24:00:00.00;
 * unknown (UINT32_MAX) or not a time of day (counted): empty. */
static void put_utc(oa_sentence_t *enc, out_t *o, uint32_t utc_ms)
{
    if (utc_ms < MS_PER_DAY) {
        uint32_t utc_s = utc_ms / 1000u;
        uint32_t utc_min = utc_s / 60u;
        /* hhmmss as one 6-digit number and the hundredths as its fraction: one call */
        put_number(o, '\0', false, (utc_min / 60u) * 10000u + (utc_min % 60u) * 100u + utc_s % 60u, 6u,
                   (utc_ms % 1000u) / 10u, 2u);
    } else if (utc_ms != UINT32_MAX) {
        count_one(&enc->bad_utc);
    }
}

/* "*hh\r\n" and the NUL after what o holds from buf's '$'; the length written. */
static size_t finish(oa_sentence_t *enc, const char *buf, out_t *o)
{
    char *p = o->p;
    uint32_t sum = o->sum;
    p[0] = '*';
    p[1] = hex_digits[(sum >> 4) & 0xFu];
    p[2] = hex_digits[sum & 0xFu];
    p[3] = '\r';
    p[4] = '\n';
    p[5] = '\0';
    count_one(&enc->sentences);
    return (size_t)(p - buf) + 5u;
}

/* The cursor at buf, past the '$' (which the checksum leaves out), then the rest of the
 * sentence's address and its first comma. */
static out_t start(char *buf, const char *address_and_comma)
{
    out_t o;
    buf[0] = '$';
    o.p = buf + 1;
    o.sum = 0;
    put_text(&o, address_and_comma);
    return o;
}

/* An angle in nano-degrees as [d]ddmm.mmmmm,H (deg_digits 2 or 3), clamped to +-limit deg. */
static void put_angle(oa_sentence_t *enc, out_t *o, int64_t ndeg, int64_t limit_deg, unsigned deg_digits, char pos,
                      char neg)
{
    const int64_t ndeg_per_deg = 1000000000;
    const int64_t limit = limit_deg * ndeg_per_deg;
    if (ndeg > limit || ndeg < -limit) {
        ndeg = ndeg > 0 ? limit : -limit;
        count_one(&enc->clamped_fields);
    }
    uint64_t mag = ndeg < 0 ? (uint64_t)0 - (uint64_t)ndeg : (uint64_t)ndeg;
    /* 32-bit divisions only (64-bit ones are library calls on the M3): 1e9 = 2^9 x 1953125
     * and mag <= 180e9, so floor(mag / 1e9) = floor((mag >> 9) / 1953125) with mag >> 9 < 2^29 */
    uint32_t deg = (uint32_t)(mag >> 9) / 1953125u;
    uint32_t frac = (uint32_t)(mag - (uint64_t)deg * (uint64_t)ndeg_per_deg); /* < 1e9 */
    /* minutes x 1e5, rounded: (frac x 60e5 + 5e8) / 1e9 = (frac x 3 + 250) / 500, < 2^32 */
    uint32_t min_e5 = (frac * 3u + 250u) / 500u;
    if (min_e5 >= 6000000u) { /* 59.999995' rounds up to the next degree */
        min_e5 -= 6000000u;
        deg++;
    }
    /* [d]ddmm as one number (deg <= 180: <= 18059), the minutes' 5 decimals as its fraction */
    put_number(o, '\0', false, deg * 100u + min_e5 / 100000u, deg_digits + 2u, min_e5 % 100000u, 5u);
    put_char(o, ',');
    if (ndeg < 0) {
        put_char(o, neg);
    } else {
        put_char(o, pos);
    }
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
    out_t o = start(buf, "INGGA,");
    put_utc(enc, &o, dr->utc_ms);
    put_char(&o, ',');
    put_angle(enc, &o, dr->lat_ndeg, 90, 2u, 'N', 'S');
    put_char(&o, ',');
    put_angle(enc, &o, dr->lon_ndeg, 180, 3u, 'E', 'W');
    put_text(&o, ",6,");
    put_number(&o, '\0', false, dr->satellites > 99u ? 99u : dr->satellites, 2u, 0u, 0u);
    put_text(&o, ",,");
    if (dr->have_alt) {
        field_t alt;
        to_field(enc, dr->alt_m, 1u, 9999u, 9u, false, &status, &alt); /* +-9999.9 m */
        put_field(&o, '\0', &alt);
    }
    put_text(&o, ",M,,M,,");
    return finish(enc, buf, &o);
}

size_t oa_sentence_encode_dr_gst(oa_sentence_t *enc, const oa_sentence_dr_t *dr, char *buf, size_t cap)
{
    if (enc == NULL || !dr_args_ok(enc, dr, buf, cap)) {
        return 0;
    }
    uint32_t status = 0;
    field_t sigma;
    to_field(enc, dr->sigma_m, 1u, 99999u, 9u, true, &status, &sigma); /* 0..99999.9 m */
    out_t o = start(buf, "INGST,");
    put_utc(enc, &o, dr->utc_ms);
    put_text(&o, ",,");
    for (unsigned i = 0; i < 5u; i++) {
        if (i == 2u) {
            put_text(&o, "0.0"); /* orientation of the (circular) error ellipse */
        } else {
            put_field(&o, '\0', &sigma);
        }
        put_char(&o, ',');
    }
    return finish(enc, buf, &o);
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

/* |speed| x num / den, in units of 0.01, clamped to 0..9999.99 and counted. The product and
 * its rounded quotient stay on the 128-bit helpers: that first rounding is part of what these
 * sentences have always printed, and they go out at 1 Hz, outside the sample step. */
static void put_speed(oa_sentence_t *enc, out_t *o, oa_q32_t speed_mps, int64_t num, int64_t den)
{
    uint32_t fl = 0, status = 0;
    oa_q32_t v = oa_q32_div_int(oa_q32_mul_int(oa_q32_abs(speed_mps), num, &fl), den, &fl);
    field_t f;
    if (fl != 0u) {
        f = (field_t){.whole = 9999u, .frac = 99u, .decimals = 2u, .neg = false};
        count_one(&enc->clamped_fields);
    } else {
        to_field(enc, v, 2u, 9999u, 99u, true, &status, &f);
    }
    put_field(o, '\0', &f);
}

static void put_course(oa_sentence_t *enc, out_t *o, const oa_sentence_nav_t *nav)
{
    uint32_t status = 0;
    if (nav->have_course) {
        field_t f;
        to_field(enc, nav->course_deg, 1u, 360u, 0u, true, &status, &f); /* 0..360.0 */
        put_field(o, '\0', &f);
    }
}

size_t oa_sentence_encode_rmc(oa_sentence_t *enc, const oa_sentence_nav_t *nav, char *buf, size_t cap)
{
    if (enc == NULL || !nav_args_ok(enc, nav, buf, cap)) {
        return 0;
    }
    char mode = nav_mode(nav);
    out_t o = start(buf, "INRMC,");
    put_utc(enc, &o, nav->utc_ms);
    put_text(&o, mode == 'N' ? ",V," : ",A,");
    if (nav->have_pos) {
        put_angle(enc, &o, nav->lat_ndeg, 90, 2u, 'N', 'S');
        put_char(&o, ',');
        put_angle(enc, &o, nav->lon_ndeg, 180, 3u, 'E', 'W');
    } else {
        put_text(&o, ",,,");
    }
    put_char(&o, ',');
    put_speed(enc, &o, nav->speed_mps, 900, 463); /* knots: x 3600 / 1852 */
    put_char(&o, ',');
    put_course(enc, &o, nav);
    put_char(&o, ',');
    if (nav->date_ddmmyy <= 311299u) {
        put_number(&o, '\0', false, nav->date_ddmmyy, 6u, 0u, 0u);
    }
    put_text(&o, ",,,");
    put_char(&o, mode);
    return finish(enc, buf, &o);
}

size_t oa_sentence_encode_vtg(oa_sentence_t *enc, const oa_sentence_nav_t *nav, char *buf, size_t cap)
{
    if (enc == NULL || !nav_args_ok(enc, nav, buf, cap)) {
        return 0;
    }
    out_t o = start(buf, "INVTG,");
    put_course(enc, &o, nav);
    put_text(&o, ",T,,M,");
    put_speed(enc, &o, nav->speed_mps, 900, 463);
    put_text(&o, ",N,");
    put_speed(enc, &o, nav->speed_mps, 18, 5); /* km/h: x 3.6 */
    put_text(&o, ",K,");
    put_char(&o, nav_mode(nav));
    return finish(enc, buf, &o);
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
    out_t o = start(buf, "POAX,");
    put_utc(enc, &o, sol->utc_ms);

    /* speed, distance, bias, speed sigma: one loop, so the arguments are set up once. Bias
     * and its sigma mean nothing before the first GPS epoch: empty, not 0. */
    const oa_q32_t values[4] = {sol->speed_mps, sol->distance_m, sol->bias_mps2, sol->speed_sigma_mps};
    const uint8_t decimals[4] = {SPEED_DECIMALS, enc->cfg.distance_decimals, BIAS_DECIMALS, SIGMA_DECIMALS};
    const uint32_t max_whole[4] = {SPEED_MAX_INT, DISTANCE_MAX_INT, BIAS_MAX_INT, SIGMA_MAX_INT};
    unsigned fields = sol->epochs == 0u ? 2u : 4u;
    for (unsigned i = 0; i < fields; i++) {
        field_t f;
        to_field(enc, values[i], decimals[i], max_whole[i], ALL_NINES, i == 3u, &status, &f);
        put_field(&o, ',', &f);
    }
    if (fields == 2u) {
        put_text(&o, ",,");
    }
    put_hex(&o, ',', status);
    put_number(&o, ',', false, sol->resets, 1u, 0u, 0u);
    return finish(enc, buf, &o);
}
