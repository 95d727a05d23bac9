/*
 * oa_nmea.c - NMEA sentence parsers (integer only).
 */
#include "oa_nmea.h"

#include <stddef.h>
#include <string.h>

static const char *const type_names[OA_NMEA_TYPE_COUNT] = {
    "none", "GGA", "RMC", "VTG", "GSA", "PGRMV", "PGRME",
};

static const char *const reject_names[OA_NMEA_REJ_COUNT] = {
    "none", "unsupported", "bad_address", "too_few_fields", "too_many_digits",
    "field_syntax", "out_of_range",
};

/* Fields needed before a sentence counts as complete (not truncated). */
enum {
    GGA_MIN_FIELDS = 12,
    RMC_MIN_FIELDS = 9,
    VTG_MIN_FIELDS = 4,
    GSA_MIN_FIELDS = 17,
    PGRMV_MIN_FIELDS = 3,
    PGRME_MIN_FIELDS = 6,
    MAX_FIELDS = 40 /* bounds the field walk; a 96-byte line has at most 47 commas */
};

/* 10^scale, scale <= 18 (a field has at most 15 digits, so at most 10^15). */
static int64_t pow10_of(uint8_t scale)
{
    if (scale <= 9u) {
        return oa_pow10_u32[scale];
    }
    int64_t p = oa_pow10_u32[9];
    for (uint8_t i = 9; i < scale && i < 18u; i++) {
        p *= 10;
    }
    return p;
}

/* The fields of one sentence, split once: start and length of each (after the address). */
typedef struct {
    const char *start[MAX_FIELDS];
    uint8_t len[MAX_FIELDS];
    uint8_t count;
} fields_t;

typedef struct {
    uint8_t max_digits;
    oa_nmea_reject_t reject;
    uint8_t field;
    uint8_t lenient;        /* unused fields made absent */
    uint8_t int_digits_max; /* parse_dec: most significant integer digits, 0 for any */
} ctx_t;

static void count(uint32_t *counter)
{
    if (*counter != UINT32_MAX) {
        (*counter)++;
    }
}

static bool fail(ctx_t *c, oa_nmea_reject_t reason, uint8_t field)
{
    if (c->reject == OA_NMEA_REJ_NONE) {
        c->reject = reason;
        c->field = field;
    }
    return false;
}

static bool is_digit(char ch)
{
    return ch >= '0' && ch <= '9';
}

/* A decimal field: [sign] digits [. digits]; empty is absent. */
static bool parse_dec(ctx_t *c, const fields_t *f, uint8_t i, bool allow_sign, oa_nmea_dec_t *out)
{
    out->value = 0; /* field by field, not a memset call: this runs for every field */
    out->scale = 0;
    out->present = false;
    if (i >= f->count || f->len[i] == 0u) {
        return true;
    }
    const uint8_t field = (uint8_t)(i + 1u);
    const char *p = f->start[i];
    const char *const end = p + f->len[i];
    bool negative = false;
    if (p[0] == '-' || p[0] == '+') {
        if (!allow_sign) {
            return fail(c, OA_NMEA_REJ_FIELD_SYNTAX, field);
        }
        negative = p[0] == '-';
        p++;
    }
    /* the first nine digits in 32 bits (at most 999 999 999 < 2^32: every coordinate, time
     * and speed a receiver writes), the rest (up to max_digits <= 15, so below 10^15 < 2^50)
     * in 64: the M3 multiplies 32 bits in one instruction, 64 in three. Counters are
     * unsigned ints, not uint8_t: no masking per digit. */
    const unsigned max_digits = c->max_digits;
    uint32_t lo = 0;
    uint64_t wide = 0;
    unsigned digits = 0;
    unsigned dot_at = UINT8_MAX; /* digits before the '.'; UINT8_MAX: no dot (fields are < 256 bytes) */
    for (; p < end; p++) {
        const uint32_t d = (uint32_t)(uint8_t)*p - (uint32_t)'0'; /* wraps above 9 for anything else */
        if (d <= 9u) {
            if (digits >= max_digits) {
                /* stop before the accumulator could grow past 10^18 */
                return fail(c, OA_NMEA_REJ_TOO_MANY_DIGITS, field);
            }
            if (digits < 9u) {
                lo = lo * 10u + d;
            } else {
                wide = (digits == 9u ? (uint64_t)lo : wide) * 10u + d;
            }
            digits++;
        } else if (*p == '.' && dot_at == UINT8_MAX) {
            dot_at = digits;
        } else {
            return fail(c, OA_NMEA_REJ_FIELD_SYNTAX, field);
        }
    }
    if (digits == 0u) {
        return fail(c, OA_NMEA_REJ_FIELD_SYNTAX, field);
    }
    const unsigned scale = dot_at == UINT8_MAX ? 0u : digits - dot_at;
    const uint64_t value = digits <= 9u ? (uint64_t)lo : wide;
    /* more than int_digits_max integer digits (leading zeros aside) is an integer part of at
     * least 10^max, that is value >= 10^(max + scale); value < 10^15, so from 15 on never */
    if (c->int_digits_max != 0u && c->int_digits_max + scale < 15u &&
        value >= (uint64_t)pow10_of((uint8_t)(c->int_digits_max + scale))) {
        return fail(c, OA_NMEA_REJ_OUT_OF_RANGE, field);
    }
    out->value = negative ? -(int64_t)value : (int64_t)value;
    out->scale = (uint8_t)scale;
    out->present = true;
    return true;
}

/* A non-negative integer field (no fraction), bounded by max; -1 when absent. */
static bool parse_int(ctx_t *c, const fields_t *f, uint8_t i, int64_t max, int16_t *out)
{
    oa_nmea_dec_t d;
    *out = -1;
    if (!parse_dec(c, f, i, false, &d)) {
        return false;
    }
    if (!d.present) {
        return true;
    }
    if (d.scale != 0u) {
        return fail(c, OA_NMEA_REJ_FIELD_SYNTAX, (uint8_t)(i + 1u));
    }
    if (d.value > max) {
        return fail(c, OA_NMEA_REJ_OUT_OF_RANGE, (uint8_t)(i + 1u));
    }
    *out = (int16_t)d.value;
    return true;
}

/* A one-character field from an allowed set; 0 when absent. */
static bool parse_char(ctx_t *c, const fields_t *f, uint8_t i, const char *allowed, char *out)
{
    *out = 0;
    if (i >= f->count || f->len[i] == 0u) {
        return true;
    }
    const char ch = f->start[i][0]; /* never NUL: the field walk stops at one */
    if (f->len[i] == 1u) {
        for (const char *a = allowed; *a != '\0'; a++) { /* the sets are at most 10 letters */
            if (*a == ch) {
                *out = ch;
                return true;
            }
        }
    }
    return fail(c, OA_NMEA_REJ_FIELD_SYNTAX, (uint8_t)(i + 1u));
}

/* The value of n decimal digits at p (the caller has checked they are digits; n <= 9). */
static uint32_t digits_u32(const char *p, unsigned n)
{
    uint32_t v = 0;
    for (unsigned k = 0; k < n; k++) {
        v = v * 10u + (uint32_t)(p[k] - '0');
    }
    return v;
}

/* hhmmss[.s...] -> ms of day. */
static bool parse_time(ctx_t *c, const fields_t *f, uint8_t i, oa_nmea_time_t *out)
{
    oa_nmea_dec_t d;
    out->ms = 0;
    out->present = false;
    if (!parse_dec(c, f, i, false, &d)) {
        return false;
    }
    if (!d.present) {
        return true;
    }
    uint8_t int_digits = (uint8_t)(f->len[i] - (d.scale > 0u ? d.scale + 1u : 0u));
    if (int_digits != 6u) {
        return fail(c, OA_NMEA_REJ_FIELD_SYNTAX, (uint8_t)(i + 1u));
    }
    /* parse_dec accepted it unsigned: with a fraction it is "hhmmss.f..." (6 digits before
     * the dot), read off the characters; without one it is at most six characters, a value
     * below 10^6 ("12511." included, read as 01:25:11 as always). 32-bit arithmetic either
     * way: the M3's hardware divide, no 64-bit library division. */
    const char *p = f->start[i];
    uint32_t whole = d.scale > 0u ? digits_u32(p, 6u) : (uint32_t)d.value;
    uint32_t hh = whole / 10000u;
    uint32_t mm = (whole / 100u) % 100u;
    uint32_t ss = whole % 100u;
    /* a leap second is inserted at the end of a UTC day only: 23:59:60, nowhere else */
    if (hh > 23u || mm > 59u || ss > 60u || (ss == 60u && (hh != 23u || mm != 59u))) {
        return fail(c, OA_NMEA_REJ_OUT_OF_RANGE, (uint8_t)(i + 1u));
    }
    /* the first three fraction digits, zero-padded; sub-ms digits dropped: rounding could
     * carry into the next second */
    uint32_t ms = 0;
    for (unsigned k = 0; k < 3u; k++) {
        ms = ms * 10u + (k < d.scale ? (uint32_t)(p[7u + k] - '0') : 0u);
    }
    out->ms = ((hh * 60u + mm) * 60u + ss) * 1000u + ms;
    out->present = true;
    return true;
}

/* ddmmyy. */
static bool parse_date(ctx_t *c, const fields_t *f, uint8_t i, oa_nmea_date_t *out)
{
    oa_nmea_dec_t d;
    out->year = 0;
    out->month = 0;
    out->day = 0;
    out->present = false;
    if (!parse_dec(c, f, i, false, &d)) {
        return false;
    }
    if (!d.present) {
        return true;
    }
    if (d.scale != 0u || f->len[i] != 6u) {
        return fail(c, OA_NMEA_REJ_FIELD_SYNTAX, (uint8_t)(i + 1u));
    }
    /* at most six digits (a trailing '.' may be one of the six characters): below 10^6, so
     * 32-bit arithmetic, the hardware's divide on the M3 instead of a 64-bit library call */
    uint32_t v = (uint32_t)d.value;
    uint32_t day = v / 10000u;
    uint32_t month = (v / 100u) % 100u;
    uint32_t yy = v % 100u;
    /* days of each month; February's 29th in leap years, which in 1980..2079 (the years the
     * two digits map to) are exactly those divisible by 4 (2000 is one) */
    static const uint8_t month_days[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (month < 1u || month > 12u || day < 1u || day > month_days[month - 1u] ||
        (month == 2u && day == 29u && yy % 4u != 0u)) {
        return fail(c, OA_NMEA_REJ_OUT_OF_RANGE, (uint8_t)(i + 1u));
    }
    out->day = (uint8_t)day;
    out->month = (uint8_t)month;
    out->year = (uint16_t)(yy >= 80u ? 1900u + yy : 2000u + yy);
    out->present = true;
    return true;
}

/* (d)ddmm.mmmm + hemisphere -> nano-degrees. */
static bool parse_angle(ctx_t *c, const fields_t *f, uint8_t i, bool longitude, oa_nmea_angle_t *out)
{
    /* the two kinds differ only in their limit and letters: one copy of the code */
    const uint32_t max_deg = longitude ? 180u : 90u;
    const char pos = longitude ? 'E' : 'N';
    const char neg = longitude ? 'W' : 'S';
    oa_nmea_dec_t d;
    char hemi = 0;
    const char allowed[3] = {pos, neg, '\0'};
    out->ndeg = 0;
    out->present = false;
    if (!parse_dec(c, f, i, false, &d) || !parse_char(c, f, (uint8_t)(i + 1u), allowed, &hemi)) {
        return false;
    }
    if (!d.present) {
        return true; /* an orphan hemisphere letter on an empty coordinate says nothing */
    }
    if (hemi == 0) {
        return fail(c, OA_NMEA_REJ_FIELD_SYNTAX, (uint8_t)(i + 2u));
    }
    /* value = ip * 10^scale + frac, ip = (d)ddmm the integer part. 32 bits and the M3's UDIV
     * for what receivers write (up to 9 digits); a 10..15-digit field splits in 64 bits. */
    const unsigned scale = d.scale;
    const uint64_t unit = (uint64_t)pow10_of((uint8_t)scale);
    uint64_t ip, frac;
    if ((uint64_t)d.value <= UINT32_MAX && scale <= 9u) {
        ip = (uint32_t)d.value / (uint32_t)unit;
        frac = (uint32_t)d.value - (uint32_t)ip * (uint32_t)unit;
    } else {
        ip = (uint64_t)d.value / unit;
        frac = (uint64_t)d.value - ip * unit;
    }
    /* degrees above the limit (ip >= 100 * (max + 1)), minutes of 60 and more, or anything past
     * exactly 90 / 180 degrees: ip < 18 100 from here on, 32 bits */
    if (ip >= (uint64_t)100u * (max_deg + 1u)) {
        return fail(c, OA_NMEA_REJ_OUT_OF_RANGE, (uint8_t)(i + 1u));
    }
    const uint32_t deg = (uint32_t)ip / 100u;
    const uint32_t mm = (uint32_t)ip - deg * 100u;
    if (mm >= 60u || (deg == max_deg && (mm != 0u || frac != 0u))) {
        return fail(c, OA_NMEA_REJ_OUT_OF_RANGE, (uint8_t)(i + 1u));
    }
    /* the minutes in ndeg, (mm * 10^scale + frac) * 10^9 / (60 * 10^scale) rounded to nearest,
     * halves up (as oa_i128_div64 did it). Up to 9 fraction digits that is (mm * 10^9 + F) / 60
     * with F = frac * 10^(9 - scale) < 10^9, and 10^9 = 60 * 16 666 666 + 40, so
     * mm * 16 666 666 + (40 * mm + F) / 60: one 32-bit division (40 * mm + F < 2^31). More
     * fraction digits (rare): the same fraction over 60 * 10^(scale - 9), in 64 bits. */
    uint32_t frac_ndeg;
    if (scale <= 9u) {
        const uint32_t t = 40u * mm + (uint32_t)frac * oa_pow10_u32[9u - scale];
        const uint32_t q = t / 60u;
        frac_ndeg = mm * 16666666u + q + (2u * (t - q * 60u) >= 60u ? 1u : 0u);
    } else {
        const uint64_t den = 60u * (uint64_t)pow10_of((uint8_t)(scale - 9u));
        const uint64_t num = mm * unit + frac;
        const uint64_t q = num / den;
        frac_ndeg = (uint32_t)q + (2u * (num - q * den) >= den ? 1u : 0u);
    }
    const int64_t ndeg = (int64_t)((uint64_t)deg * 1000000000u) + (int64_t)frac_ndeg;
    out->ndeg = hemi == neg ? -ndeg : ndeg;
    out->present = true;
    return true;
}

/* Each sentence's fields as table rows, parsed in order by one loop (parse_rows): the
 * first field that fails ends the sentence, as a chain of && would, with a call site per
 * kind instead of one per field. */
enum {
    F_DEC,  /* unsigned decimal */
    F_SDEC, /* signed decimal */
    F_INT,  /* integer, bounded by int_max[arg] */
    F_CHAR, /* one letter of char_sets[arg] */
    F_TIME,
    F_DATE,
    F_LAT,  /* ddmm.mmmm + N/S (this field and the next) */
    F_LON   /* dddmm.mmmm + E/W */
};
enum { MAX_9, MAX_255, MAX_3, MAX_999 };
static const int16_t int_max[] = {9, 255, 3, 999};
/* Decimal rows: arg is the most integer digits (leading zeros aside) the field may have, 0 for
 * no bound. The speeds: m/s below 1 000, knots and km/h below 10 000 (5 144 and 2 778 m/s):
 * beyond any vehicle, and below where the Q32 conversions saturate (PGRMV's E^2 + N^2 above
 * 46 341 m/s), so such a field is refused, not read as a clamped number (issue 14 item 4);
 * plausibility is the aligner's speed_max_mps. */
enum { DEC_ANY = 0, DEC_MPS = 3, DEC_KN = 4, DEC_KMH = 4 };
enum { SET_AV, SET_M, SET_N, SET_K, SET_AM };
static const char *const char_sets[] = {"AV", "M", "N", "K", "AM"};
#define NO_STORE 0xFFu /* a unit letter that is checked, not kept */

typedef struct {
    uint8_t field;  /* 0-based field after the address */
    uint8_t kind;   /* F_* */
    uint8_t offset; /* offsetof the target in the sentence's struct, or NO_STORE */
    uint8_t arg;    /* MAX_* or SET_* */
} field_row_t;

#define ROW(i, kind, type, member, arg) {(i), (kind), (uint8_t)offsetof(type, member), (arg)}
#define ROWS(t) (t), (unsigned)(sizeof(t) / sizeof((t)[0]))

static const field_row_t gga_rows[] = {
    ROW(0, F_TIME, oa_nmea_gga_t, time, 0),          ROW(1, F_LAT, oa_nmea_gga_t, lat, 0),
    ROW(3, F_LON, oa_nmea_gga_t, lon, 0),            ROW(5, F_INT, oa_nmea_gga_t, quality, MAX_9),
    ROW(6, F_INT, oa_nmea_gga_t, satellites, MAX_255), ROW(7, F_DEC, oa_nmea_gga_t, hdop, 0),
    ROW(8, F_SDEC, oa_nmea_gga_t, alt_m, 0),         ROW(10, F_SDEC, oa_nmea_gga_t, geoid_sep_m, 0),
};
static const field_row_t rmc_rows[] = {
    ROW(0, F_TIME, oa_nmea_rmc_t, time, 0),          ROW(1, F_CHAR, oa_nmea_rmc_t, status, SET_AV),
    ROW(2, F_LAT, oa_nmea_rmc_t, lat, 0),            ROW(4, F_LON, oa_nmea_rmc_t, lon, 0),
    ROW(6, F_DEC, oa_nmea_rmc_t, speed_kn, DEC_KN),  ROW(7, F_DEC, oa_nmea_rmc_t, course_deg, 0),
    ROW(8, F_DATE, oa_nmea_rmc_t, date, 0),
};
/* NMEA 2.x: course,T,course,M,speed,N,speed,K[,mode] */
static const field_row_t vtg_tagged_rows[] = {
    ROW(0, F_DEC, oa_nmea_vtg_t, course_true_deg, 0), ROW(2, F_DEC, oa_nmea_vtg_t, course_mag_deg, 0),
    {3, F_CHAR, NO_STORE, SET_M},                     ROW(4, F_DEC, oa_nmea_vtg_t, speed_kn, DEC_KN),
    {5, F_CHAR, NO_STORE, SET_N},                     ROW(6, F_DEC, oa_nmea_vtg_t, speed_kmh, DEC_KMH),
    {7, F_CHAR, NO_STORE, SET_K},
};
/* NMEA 1.5: course,course,speed,speed */
static const field_row_t vtg_plain_rows[] = {
    ROW(0, F_DEC, oa_nmea_vtg_t, course_true_deg, 0), ROW(1, F_DEC, oa_nmea_vtg_t, course_mag_deg, 0),
    ROW(2, F_DEC, oa_nmea_vtg_t, speed_kn, DEC_KN),   ROW(3, F_DEC, oa_nmea_vtg_t, speed_kmh, DEC_KMH),
};
static const field_row_t gsa_head_rows[] = {
    ROW(0, F_CHAR, oa_nmea_gsa_t, selection, SET_AM), ROW(1, F_INT, oa_nmea_gsa_t, fix_mode, MAX_3),
};
static const field_row_t gsa_tail_rows[] = {
    ROW(14, F_DEC, oa_nmea_gsa_t, pdop, 0), ROW(15, F_DEC, oa_nmea_gsa_t, hdop, 0),
    ROW(16, F_DEC, oa_nmea_gsa_t, vdop, 0),
};
static const field_row_t pgrmv_rows[] = {
    ROW(0, F_SDEC, oa_nmea_pgrmv_t, east_mps, DEC_MPS), ROW(1, F_SDEC, oa_nmea_pgrmv_t, north_mps, DEC_MPS),
    ROW(2, F_SDEC, oa_nmea_pgrmv_t, up_mps, DEC_MPS),
};
static const field_row_t pgrme_rows[] = {
    ROW(0, F_DEC, oa_nmea_pgrme_t, hpe_m, 0), {1, F_CHAR, NO_STORE, SET_M},
    ROW(2, F_DEC, oa_nmea_pgrme_t, vpe_m, 0), {3, F_CHAR, NO_STORE, SET_M},
    ROW(4, F_DEC, oa_nmea_pgrme_t, epe_m, 0), {5, F_CHAR, NO_STORE, SET_M},
};
_Static_assert(sizeof(oa_nmea_gga_t) < NO_STORE && sizeof(oa_nmea_rmc_t) < NO_STORE &&
                   sizeof(oa_nmea_vtg_t) < NO_STORE && sizeof(oa_nmea_gsa_t) < NO_STORE,
               "field_row_t.offset is 8 bits and NO_STORE must not be an offset");

/* The rows into the sentence struct at base. */
static bool parse_rows(ctx_t *c, const fields_t *f, const field_row_t *rows, unsigned n, void *base)
{
    for (unsigned k = 0; k < n; k++) {
        const field_row_t *r = &rows[k];
        char unit = 0;
        void *dst = r->offset == NO_STORE ? (void *)&unit : (void *)((uint8_t *)base + r->offset);
        bool ok;
        switch (r->kind) {
        case F_DEC:
        case F_SDEC:
            c->int_digits_max = r->arg; /* this row's bound; every other field has none */
            ok = parse_dec(c, f, r->field, r->kind == F_SDEC, dst);
            c->int_digits_max = 0;
            break;
        case F_INT: ok = parse_int(c, f, r->field, int_max[r->arg], dst); break;
        case F_CHAR: ok = parse_char(c, f, r->field, char_sets[r->arg], dst); break;
        case F_TIME: ok = parse_time(c, f, r->field, dst); break;
        case F_DATE: ok = parse_date(c, f, r->field, dst); break;
        case F_LAT: ok = parse_angle(c, f, r->field, false, dst); break;
        default: ok = parse_angle(c, f, r->field, true, dst); break;
        }
        if (!ok) {
            return false;
        }
    }
    return true;
}

/* A field the observation never uses (magnetic variation, mode): a receiver quirk there
 * (motorola-t805 writes "0,N", saab-r4 drops the E/W) must not cost the sentence, so a bad
 * one is made absent and counted in lenient_fields instead. */
static void parse_unused_char(ctx_t *c, const fields_t *f, uint8_t i, const char *allowed, char *out)
{
    ctx_t probe = {c->max_digits, OA_NMEA_REJ_NONE, 0, 0, 0};
    if (!parse_char(&probe, f, i, allowed, out)) {
        *out = 0;
        c->lenient++;
    }
}

static bool parse_rmc(ctx_t *c, const fields_t *f, oa_nmea_rmc_t *r)
{
    char magvar_dir = 0;
    if (!parse_rows(c, f, ROWS(rmc_rows), r)) {
        return false;
    }
    ctx_t probe = {c->max_digits, OA_NMEA_REJ_NONE, 0, 0, 0};
    if (!parse_dec(&probe, f, 9, false, &r->magvar_deg)) {
        memset(&r->magvar_deg, 0, sizeof r->magvar_deg);
        c->lenient++;
    }
    parse_unused_char(c, f, 10, "EW", &magvar_dir);
    parse_unused_char(c, f, 11, "ADEFMNPRSV", &r->mode);
    parse_unused_char(c, f, 12, "SCUV", &r->nav_status);
    if (magvar_dir == 0) {
        r->magvar_deg.present = false; /* a variation without its direction has no sign */
        r->magvar_deg.value = 0;
    } else if (magvar_dir == 'W') {
        r->magvar_deg.value = -r->magvar_deg.value;
    }
    return true;
}

static bool parse_vtg(ctx_t *c, const fields_t *f, oa_nmea_vtg_t *v)
{
    bool tagged = f->count > 1u && f->len[1] == 1u && f->start[1][0] == 'T';
    if (!tagged) {
        v->mode = 0; /* the 1.5 form has none */
        return parse_rows(c, f, ROWS(vtg_plain_rows), v);
    }
    if (f->count < 8u) {
        return fail(c, OA_NMEA_REJ_TOO_FEW_FIELDS, f->count);
    }
    if (!parse_rows(c, f, ROWS(vtg_tagged_rows), v)) {
        return false;
    }
    parse_unused_char(c, f, 8, "ADEFMNPRSV", &v->mode);
    return true;
}

static bool parse_gsa(ctx_t *c, const fields_t *f, oa_nmea_gsa_t *g)
{
    if (!parse_rows(c, f, ROWS(gsa_head_rows), g)) {
        return false;
    }
    g->satellites = 0;
    for (uint8_t i = 2; i < 14u; i++) {
        int16_t prn;
        if (!parse_int(c, f, i, 999, &prn)) {
            return false;
        }
        if (prn >= 0) {
            g->satellites++;
        }
    }
    return parse_rows(c, f, ROWS(gsa_tail_rows), g);
}

/* The first ',', '*' or NUL of s[i..len), or len. Every byte above ',' (digits, letters,
 * '.', '-') takes one compare. */
static size_t field_end(const char *s, size_t i, size_t len)
{
    for (; i < len; i++) {
        const uint8_t ch = (uint8_t)s[i];
        if (ch <= (uint8_t)',' && (ch == (uint8_t)',' || ch == (uint8_t)'*' || ch == 0u)) {
            break;
        }
    }
    return i;
}

static bool is_address_char(char ch)
{
    return (ch >= 'A' && ch <= 'Z') || is_digit(ch);
}

/* Identify the sentence from its address field; fills out->type and out->talker. */
static bool parse_address(ctx_t *c, const char *addr, size_t n, oa_nmea_sentence_t *out)
{
    if (n >= 1u && addr[0] == 'P') {
        /* proprietary: the maker decides the rest ("$PSRFTXTVersion GSW3..."), we need two */
        out->talker[0] = 'P';
        if (n == 5u && addr[1] == 'G' && addr[2] == 'R' && addr[3] == 'M' && addr[4] == 'V') {
            out->type = OA_NMEA_PGRMV;
        } else if (n == 5u && addr[1] == 'G' && addr[2] == 'R' && addr[3] == 'M' && addr[4] == 'E') {
            out->type = OA_NMEA_PGRME;
        } else {
            return fail(c, OA_NMEA_REJ_UNSUPPORTED, 0);
        }
        return true;
    }
    if (n == 0u) {
        return fail(c, OA_NMEA_REJ_BAD_ADDRESS, 0);
    }
    for (size_t k = 0; k < n; k++) {
        if (!is_address_char(addr[k])) {
            return fail(c, OA_NMEA_REJ_BAD_ADDRESS, 0);
        }
    }
    if (n != 5u) {
        return fail(c, OA_NMEA_REJ_UNSUPPORTED, 0); /* vendor ids like $LOG108, $SNRSTAT */
    }
    out->talker[0] = addr[0];
    out->talker[1] = addr[1];
    static const struct {
        char id[4];
        oa_nmea_type_t type;
    } ids[] = {{"GGA", OA_NMEA_GGA}, {"RMC", OA_NMEA_RMC}, {"VTG", OA_NMEA_VTG}, {"GSA", OA_NMEA_GSA}};
    for (size_t k = 0; k < sizeof ids / sizeof ids[0]; k++) {
        if (addr[2] == ids[k].id[0] && addr[3] == ids[k].id[1] && addr[4] == ids[k].id[2]) {
            out->type = ids[k].type;
            return true;
        }
    }
    return fail(c, OA_NMEA_REJ_UNSUPPORTED, 0);
}

void oa_nmea_default_config(oa_nmea_config_t *cfg)
{
    cfg->max_digits = OA_NMEA_FIELD_DIGITS_MAX;
}

static oa_err_t check(const oa_nmea_config_t *cfg, oa_init_error_t *why)
{
    OA_CHECK_MIN(why, "oa_nmea", cfg, max_digits, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_nmea", cfg, max_digits, 15u, NULL, OA_INIT_VALUE_INT);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_nmea_check_config(const oa_nmea_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_nmea_init(oa_nmea_t *parser, const oa_nmea_config_t *cfg)
{
    if (parser == NULL || cfg == NULL || check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(parser, 0, sizeof *parser);
    parser->max_digits = cfg->max_digits;
    return OA_OK;
}

oa_err_t oa_nmea_parse(oa_nmea_t *parser, const char *sentence, size_t len, oa_nmea_sentence_t *out)
{
    ctx_t c = {parser->max_digits, OA_NMEA_REJ_NONE, 0, 0, 0};
    fields_t f;
    /* no memset of the ~130-byte result here: every parser writes each member of its struct
     * (absent fields included), a failure clears the whole result below */
    out->type = OA_NMEA_NONE;
    out->talker[0] = 0;
    out->talker[1] = 0;
    out->talker[2] = 0;
    f.count = 0;

    /* one pass: the address, then each field, each ending at ',' or where the data ends (the
     * first '*' or NUL, or len) */
    size_t stop = field_end(sentence, 1, len);
    bool ok;
    if (len < 2u || sentence[0] != '$') {
        ok = fail(&c, OA_NMEA_REJ_BAD_ADDRESS, 0);
    } else {
        ok = parse_address(&c, sentence + 1, stop - 1u, out);
    }
    while (ok && stop < len && sentence[stop] == ',') {
        const size_t start = stop + 1u;
        stop = field_end(sentence, start, len);
        if (f.count >= MAX_FIELDS || stop - start > 255u) {
            ok = fail(&c, OA_NMEA_REJ_FIELD_SYNTAX, f.count);
            break;
        }
        f.start[f.count] = sentence + start;
        f.len[f.count] = (uint8_t)(stop - start);
        f.count++;
    }
    if (ok) {
        static const uint8_t min_fields[OA_NMEA_TYPE_COUNT] = {
            0, GGA_MIN_FIELDS, RMC_MIN_FIELDS, VTG_MIN_FIELDS, GSA_MIN_FIELDS, PGRMV_MIN_FIELDS, PGRME_MIN_FIELDS,
        };
        if (f.count < min_fields[out->type]) {
            ok = fail(&c, OA_NMEA_REJ_TOO_FEW_FIELDS, f.count);
        }
    }
    if (ok) {
        switch (out->type) {
        case OA_NMEA_GGA: ok = parse_rows(&c, &f, ROWS(gga_rows), &out->u.gga); break;
        case OA_NMEA_RMC: ok = parse_rmc(&c, &f, &out->u.rmc); break;
        case OA_NMEA_VTG: ok = parse_vtg(&c, &f, &out->u.vtg); break;
        case OA_NMEA_GSA: ok = parse_gsa(&c, &f, &out->u.gsa); break;
        case OA_NMEA_PGRMV: ok = parse_rows(&c, &f, ROWS(pgrmv_rows), &out->u.pgrmv); break;
        case OA_NMEA_PGRME: ok = parse_rows(&c, &f, ROWS(pgrme_rows), &out->u.pgrme); break;
        default: ok = fail(&c, OA_NMEA_REJ_UNSUPPORTED, 0); break;
        }
    }
    parser->last_reject = c.reject;
    parser->last_field = c.field;
    if (!ok) {
        count(&parser->counters.rejected[c.reject]);
        memset(out, 0, sizeof *out);
        return c.reject == OA_NMEA_REJ_UNSUPPORTED ? OA_ERR_UNSUPPORTED : OA_ERR_SYNTAX;
    }
    count(&parser->counters.parsed[out->type]);
    for (uint8_t k = 0; k < c.lenient; k++) {
        count(&parser->counters.lenient_fields);
    }
    return OA_OK;
}

oa_nmea_reject_t oa_nmea_last_reject(const oa_nmea_t *parser, uint8_t *field)
{
    if (field != NULL) {
        *field = parser->last_field;
    }
    return parser->last_reject;
}

const oa_nmea_counters_t *oa_nmea_counters(const oa_nmea_t *parser)
{
    return &parser->counters;
}

const char *oa_nmea_type_name(oa_nmea_type_t type)
{
    return (unsigned)type < (unsigned)OA_NMEA_TYPE_COUNT ? type_names[type] : "unknown";
}

const char *oa_nmea_reject_name(oa_nmea_reject_t reason)
{
    return (unsigned)reason < (unsigned)OA_NMEA_REJ_COUNT ? reject_names[reason] : "unknown";
}

oa_q32_t oa_nmea_dec_q32(oa_nmea_dec_t d, uint32_t *flags)
{
    if (!d.present) {
        return 0;
    }
    /* 128 bits, the one rounding rule (a 32-bit path for short fields measured ~100 B more
     * flash than the board budget had) */
    return oa_q32_from_decimal(d.value, d.scale, flags);
}

/* value * mul / (den * 10^scale) in Q32: value <= 10^15 so value * mul (mul <= 463) fits int64,
 * and the Q32 scaling goes through 128 bits so the only rounding is the final division */
static oa_q32_t dec_ratio_q32(oa_nmea_dec_t d, int64_t mul, int64_t den, uint32_t *flags)
{
    if (!d.present) {
        return 0;
    }
    return oa_i128_div64(oa_i128_mul64(d.value * mul, OA_Q32_ONE), den * pow10_of(d.scale), flags);
}

oa_q32_t oa_nmea_knots_to_mps_q32(oa_nmea_dec_t knots, uint32_t *flags)
{
    return dec_ratio_q32(knots, 463, 900, flags); /* 1852/3600 = 463/900 m/s per knot */
}

oa_q32_t oa_nmea_kmh_to_mps_q32(oa_nmea_dec_t kmh, uint32_t *flags)
{
    return dec_ratio_q32(kmh, 10, 36, flags); /* 1/3.6 */
}

oa_q32_t oa_nmea_horizontal_speed_q32(oa_q32_t east_mps, oa_q32_t north_mps, uint32_t *flags)
{
    oa_q32_t sq = oa_q32_add(oa_q32_mul(east_mps, east_mps, flags), oa_q32_mul(north_mps, north_mps, flags), flags);
    return oa_q32_sqrt(sq, flags);
}

oa_q32_t oa_nmea_pgrmv_speed_q32(const oa_nmea_pgrmv_t *v, uint32_t *flags)
{
    oa_q32_t east = oa_nmea_dec_q32(v->east_mps, flags);
    oa_q32_t north = oa_nmea_dec_q32(v->north_mps, flags);
    return oa_nmea_horizontal_speed_q32(east, north, flags);
}
