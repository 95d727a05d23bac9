/*
 * oa_sentence.c - the $POAX output sentence, formatted with integers only.
 *
 * Each number goes Q32 -> decimal integer (oa_q32_to_decimal: one rounding, exact) ->
 * clamp to the field's width -> digits. The width limits below are what makes
 * OA_SENTENCE_MAX_LEN a bound and not a hope; test_oa_sentence.c writes every field at
 * its widest and checks the length.
 */
#include "oa_sentence.h"

#include "oa_fix.h"

/* Field limits, in units of the field's last decimal. */
#define SPEED_DECIMALS 3u
#define SPEED_LIMIT 999999    /* +-999.999 m/s */
#define BIAS_DECIMALS 4u
#define BIAS_LIMIT 999999     /* +-99.9999 m/s^2 */
#define SIGMA_DECIMALS 3u
#define SIGMA_LIMIT 999999    /* 0 .. 999.999 m/s */
#define DISTANCE_INT_LIMIT 9999999 /* +-9 999 999.x m: 7 integer digits */
#define MS_PER_DAY 86400000u

/* A bounded writer into the caller's buffer. */
typedef struct {
    char *buf;
    size_t cap;
    size_t len;
} writer_t;

/* Counters stop at UINT32_MAX rather than wrap back to small numbers. */
static void count_one(uint32_t *counter)
{
    if (*counter < UINT32_MAX) {
        (*counter)++;
    }
}

static void put_char(writer_t *w, char c)
{
    if (w->len + 1u < w->cap) { /* always keep room for the NUL */
        w->buf[w->len] = c;
        w->len++;
    }
}

/* Unsigned decimal, at least min_digits digits (zero-padded). At most 20 digits. */
static void put_uint(writer_t *w, uint64_t v, unsigned min_digits)
{
    char digits[20];
    unsigned n = 0;
    /* 64-bit division is a library call on Cortex-M; every field of the sentence fits
     * 32 bits, where the hardware divides (M3) or the compiler multiplies by 1/10 */
    while (v > UINT32_MAX && n < sizeof digits) {
        digits[n] = (char)('0' + (char)(v % 10u));
        v /= 10u;
        n++;
    }
    uint32_t v32 = (uint32_t)v;
    do {
        digits[n] = (char)('0' + (char)(v32 % 10u));
        v32 /= 10u;
        n++;
    } while (v32 != 0u && n < sizeof digits);
    while (n < min_digits && n < sizeof digits) {
        digits[n] = '0';
        n++;
    }
    while (n > 0u) {
        n--;
        put_char(w, digits[n]);
    }
}

static uint64_t pow10_u64(unsigned decimals)
{
    uint64_t p = 1u;
    for (unsigned i = 0; i < decimals && i < 9u; i++) {
        p *= 10u;
    }
    return p;
}

/* A decimal integer value/10^decimals as "[-]int.frac". */
static void put_fixed(writer_t *w, int64_t value, unsigned decimals)
{
    uint64_t mag = value < 0 ? (uint64_t)0 - (uint64_t)value : (uint64_t)value;
    uint64_t scale = pow10_u64(decimals);
    if (value < 0) {
        put_char(w, '-');
    }
    put_uint(w, mag / scale, 1u);
    if (decimals > 0u) {
        put_char(w, '.');
        put_uint(w, mag % scale, decimals);
    }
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
static void put_hex(writer_t *w, uint32_t v)
{
    static const char hex[] = "0123456789ABCDEF";
    unsigned digits = 8u;
    while (digits > 2u && ((v >> (4u * (digits - 1u))) & 0xFu) == 0u) {
        digits--;
    }
    for (unsigned i = digits; i > 0u; i--) {
        put_char(w, hex[(v >> (4u * (i - 1u))) & 0xFu]);
    }
}

/* UTC as hhmmss.ss, truncated to 0.01 s so 23:59:59.995 never prints as 24:00:00.00;
 * unknown (UINT32_MAX) or not a time of day (counted): empty. */
static void put_utc(oa_sentence_t *enc, writer_t *w, uint32_t utc_ms)
{
    if (utc_ms < MS_PER_DAY) {
        uint32_t utc_s = utc_ms / 1000u;
        put_uint(w, utc_s / 3600u, 2u);
        put_uint(w, (utc_s / 60u) % 60u, 2u);
        put_uint(w, utc_s % 60u, 2u);
        put_char(w, '.');
        put_uint(w, (utc_ms % 1000u) / 10u, 2u);
    } else if (utc_ms != UINT32_MAX) {
        count_one(&enc->bad_utc);
    }
}

/* "*hh\r\n" over what the writer holds after its '$'; the length written. */
static size_t finish(oa_sentence_t *enc, writer_t *w)
{
    static const char hex[] = "0123456789ABCDEF";
    uint8_t sum = oa_sentence_checksum(w->buf + 1, w->len - 1u);
    put_char(w, '*');
    put_char(w, hex[sum >> 4]);
    put_char(w, hex[sum & 0xFu]);
    put_char(w, '\r');
    put_char(w, '\n');
    w->buf[w->len] = '\0';
    count_one(&enc->sentences);
    return w->len;
}

static void put_text(writer_t *w, const char *text)
{
    for (; *text != '\0'; text++) {
        put_char(w, *text);
    }
}

/* An angle in nano-degrees as [d]ddmm.mmmmm,H (deg_digits 2 or 3), clamped to +-limit deg. */
static void put_angle(oa_sentence_t *enc, writer_t *w, int64_t ndeg, int64_t limit_deg, unsigned deg_digits,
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
    put_uint(w, deg, deg_digits);
    put_uint(w, min_e5 / 100000u, 2u);
    put_char(w, '.');
    put_uint(w, min_e5 % 100000u, 5u);
    put_char(w, ',');
    /* not a ternary: it would promote both chars to int and narrow back (clang-tidy) */
    if (ndeg < 0) {
        put_char(w, neg);
    } else {
        put_char(w, pos);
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
    writer_t w = {buf, cap, 0};
    uint32_t status = 0;
    put_text(&w, "$INGGA,");
    put_utc(enc, &w, dr->utc_ms);
    put_char(&w, ',');
    put_angle(enc, &w, dr->lat_ndeg, 90, 2u, 'N', 'S');
    put_char(&w, ',');
    put_angle(enc, &w, dr->lon_ndeg, 180, 3u, 'E', 'W');
    put_text(&w, ",6,");
    put_uint(&w, dr->satellites > 99u ? 99u : dr->satellites, 2u);
    put_text(&w, ",,");
    if (dr->have_alt) {
        put_fixed(&w, to_field(enc, dr->alt_m, 1u, -99999, 99999, &status), 1u);
    }
    put_text(&w, ",M,,M,,");
    return finish(enc, &w);
}

size_t oa_sentence_encode_dr_gst(oa_sentence_t *enc, const oa_sentence_dr_t *dr, char *buf, size_t cap)
{
    if (enc == NULL || !dr_args_ok(enc, dr, buf, cap)) {
        return 0;
    }
    writer_t w = {buf, cap, 0};
    uint32_t status = 0;
    int64_t sigma = to_field(enc, dr->sigma_m, 1u, 0, 999999, &status);
    put_text(&w, "$INGST,");
    put_utc(enc, &w, dr->utc_ms);
    put_text(&w, ",,");
    for (unsigned i = 0; i < 5u; i++) {
        if (i == 2u) {
            put_text(&w, "0.0"); /* orientation of the (circular) error ellipse */
        } else {
            put_fixed(&w, sigma, 1u);
        }
        put_char(&w, ',');
    }
    return finish(enc, &w);
}

void oa_sentence_default_config(oa_sentence_config_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    cfg->rate_hz = OA_SENTENCE_RATE_HZ;
    cfg->distance_decimals = OA_SENTENCE_DISTANCE_DECIMALS;
}

oa_err_t oa_sentence_init(oa_sentence_t *enc, const oa_sentence_config_t *cfg)
{
    if (enc == NULL || cfg == NULL) {
        return OA_ERR_INVAL;
    }
    if (cfg->rate_hz < 1u || cfg->rate_hz > OA_SAMPLE_RATE_HZ || cfg->distance_decimals < 1u ||
        cfg->distance_decimals > 3u) {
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
    uint64_t phase = ((uint64_t)tick * enc->cfg.rate_hz) % OA_SAMPLE_RATE_HZ;
    return phase < enc->cfg.rate_hz;
}

uint8_t oa_sentence_checksum(const char *data, size_t len)
{
    uint8_t sum = 0;
    if (data == NULL) {
        return 0;
    }
    for (size_t i = 0; i < len; i++) {
        sum ^= (uint8_t)data[i];
    }
    return sum;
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
    writer_t w = {buf, cap, 0};
    uint32_t status = sol->status;
    static const char head[] = "$POAX";
    for (size_t i = 0; i + 1u < sizeof head; i++) {
        put_char(&w, head[i]);
    }

    put_char(&w, ',');
    put_utc(enc, &w, sol->utc_ms);

    put_char(&w, ',');
    put_fixed(&w, to_field(enc, sol->speed_mps, SPEED_DECIMALS, -SPEED_LIMIT, SPEED_LIMIT, &status),
              SPEED_DECIMALS);

    uint8_t distance_decimals = enc->cfg.distance_decimals;
    int64_t distance_unit = (int64_t)pow10_u64(distance_decimals);
    int64_t distance_limit = DISTANCE_INT_LIMIT * distance_unit + (distance_unit - 1);
    put_char(&w, ',');
    put_fixed(&w, to_field(enc, sol->distance_m, distance_decimals, -distance_limit, distance_limit, &status),
              distance_decimals);

    /* Bias and its sigma mean nothing before the first GPS epoch: empty, not 0. */
    put_char(&w, ',');
    int64_t sigma = 0;
    if (sol->epochs != 0u) {
        put_fixed(&w, to_field(enc, sol->bias_mps2, BIAS_DECIMALS, -BIAS_LIMIT, BIAS_LIMIT, &status),
                  BIAS_DECIMALS);
        sigma = to_field(enc, sol->speed_sigma_mps, SIGMA_DECIMALS, 0, SIGMA_LIMIT, &status);
    }
    put_char(&w, ',');
    if (sol->epochs != 0u) {
        put_fixed(&w, sigma, SIGMA_DECIMALS);
    }

    put_char(&w, ',');
    put_hex(&w, status);
    put_char(&w, ',');
    put_uint(&w, sol->resets, 1u);
    return finish(enc, &w);
}
