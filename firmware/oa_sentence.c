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

    /* UTC: truncated to 0.01 s, so 23:59:59.995 never prints as 24:00:00.00. */
    put_char(&w, ',');
    if (sol->utc_ms < MS_PER_DAY) {
        uint32_t utc_s = sol->utc_ms / 1000u;
        put_uint(&w, utc_s / 3600u, 2u);
        put_uint(&w, (utc_s / 60u) % 60u, 2u);
        put_uint(&w, utc_s % 60u, 2u);
        put_char(&w, '.');
        put_uint(&w, (sol->utc_ms % 1000u) / 10u, 2u);
    } else if (sol->utc_ms != UINT32_MAX) {
        count_one(&enc->bad_utc); /* not a time of day: left empty, as unknown */
    }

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

    uint8_t sum = oa_sentence_checksum(buf + 1, w.len - 1u);
    static const char hex[] = "0123456789ABCDEF";
    put_char(&w, '*');
    put_char(&w, hex[sum >> 4]);
    put_char(&w, hex[sum & 0xFu]);
    put_char(&w, '\r');
    put_char(&w, '\n');
    buf[w.len] = '\0';
    count_one(&enc->sentences);
    return w.len;
}
