/*
 * oa_sentence.h - the serial output sentence, a proprietary NMEA 0183 sentence:
 *
 *   $POAX,hhmmss.ss,speed,distance,bias,speed_sigma,status,resets*hh<CR><LF>
 *
 * "P" marks a proprietary sentence, "OAX" is the manufacturer code (oneaxis); the fields
 * are docs/output.md's. Formatting is integer-only (no printf on the board): every number
 * is rounded to nearest (ties away from zero) from its Q31.32 value and clamped to its
 * field width; a clamp sets OA_STATUS_SATURATED in the sentence's status field and counts,
 * so a consumer never reads a wrapped or silently truncated number. The widest sentence is
 * OA_SENTENCE_MAX_LEN (79) characters, inside NMEA's 82.
 */
#ifndef OA_SENTENCE_H
#define OA_SENTENCE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_solution.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Output sentence ($POAX) rate, Hz, 1..OA_SAMPLE_RATE_HZ (docs/output.md). */
#ifndef OA_SENTENCE_RATE_HZ
#define OA_SENTENCE_RATE_HZ 10
#endif

/* Decimals of the sentence's distance field, 1..3 (2: centimetres). */
#ifndef OA_SENTENCE_DISTANCE_DECIMALS
#define OA_SENTENCE_DISTANCE_DECIMALS 2
#endif
#if OA_SENTENCE_RATE_HZ < 1 || OA_SENTENCE_RATE_HZ > OA_SAMPLE_RATE_HZ
#error "OA_SENTENCE_RATE_HZ must be 1..OA_SAMPLE_RATE_HZ (at most one sentence per sample)"
#endif
#if OA_SENTENCE_DISTANCE_DECIMALS < 1 || OA_SENTENCE_DISTANCE_DECIMALS > 3
#error "OA_SENTENCE_DISTANCE_DECIMALS must be 1..3"
#endif

/* Longest sentence this encoder writes, "$" to LF inclusive (every field at its widest). */
#define OA_SENTENCE_MAX_LEN 79u

/* Buffer a caller must pass to oa_sentence_encode: the sentence plus a terminating NUL. */
#define OA_SENTENCE_BUF_SIZE (OA_SENTENCE_MAX_LEN + 1u)

/* Run-time options. */
typedef struct {
    uint8_t rate_hz;           /* sentences per second, 1..OA_SAMPLE_RATE_HZ */
    uint8_t distance_decimals; /* decimals of the distance field, 1..3 */
} oa_sentence_config_t;

/* The encoder: caller-owned, filled by oa_sentence_init. */
typedef struct {
    oa_sentence_config_t cfg;
    uint32_t sentences;      /* sentences written */
    uint32_t clamped_fields; /* fields clamped to their width (each also flagged in status) */
    uint32_t bad_utc;        /* utc_ms values that were neither unknown nor a time of day */
    uint32_t rejected_calls; /* encode calls refused: NULL argument or buffer too small */
} oa_sentence_t;

/* Fill cfg with the defaults of oa_config.h (10 Hz, 2 distance decimals). */
void oa_sentence_default_config(oa_sentence_config_t *cfg);

/* Check cfg and reset enc's counters. OA_ERR_INVAL for a rate outside 1..OA_SAMPLE_RATE_HZ,
 * decimals outside 1..3, or a NULL argument (enc is then left untouched). */
oa_err_t oa_sentence_init(oa_sentence_t *enc, const oa_sentence_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_sentence_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_sentence_check_config(const oa_sentence_config_t *cfg, oa_init_error_t *why);
#endif

/* true when the sample with index tick should carry a sentence at the configured rate.
 * Spreads rate_hz sentences evenly over each OA_SAMPLE_RATE_HZ ticks (tick 0 always). */
bool oa_sentence_due(const oa_sentence_t *enc, uint32_t tick);

/* Write sol's sentence into buf (cap >= OA_SENTENCE_BUF_SIZE), NUL-terminated. Returns its
 * length in bytes without the NUL (what serial_write sends), or 0 when refused (a NULL
 * argument or cap too small; counted in rejected_calls, buf untouched). */
size_t oa_sentence_encode(oa_sentence_t *enc, const oa_solution_t *sol, char *buf, size_t cap);

/* A dead-reckoned position for oa_sentence_encode_dr_gga / _gst. */
typedef struct {
    uint32_t utc_ms;        /* time of day, ms; UINT32_MAX: unknown (time field empty) */
    int64_t lat_ndeg;       /* nano-degrees, north positive */
    int64_t lon_ndeg;       /* nano-degrees, east positive */
    oa_q32_t sigma_m;       /* horizontal 1 sigma, m */
    oa_q32_t alt_m;         /* altitude of the fix it is reckoned from, m (MSL) */
    bool have_alt;
    uint8_t satellites;     /* satellites of the fix it is reckoned from */
} oa_sentence_dr_t;

/* $INGGA,hhmmss.ss,ddmm.mmmmm,N,dddmm.mmmmm,E,6,ss,,alt,M,,M,,*hh: the position with fix
 * quality 6 (estimated / dead reckoning), talker IN (integrated navigation). Same buffer and
 * return rules as oa_sentence_encode; a latitude beyond +-90 or longitude beyond +-180 deg,
 * or an altitude beyond +-9999.9 m, is clamped and counted in clamped_fields. */
size_t oa_sentence_encode_dr_gga(oa_sentence_t *enc, const oa_sentence_dr_t *dr, char *buf, size_t cap);

/* $INGST,hhmmss.ss,,s,s,0.0,s,s,*hh: the 1 sigma (m, 0.1 m, clamped at 99999.9) as the
 * semi-axes and the latitude and longitude errors; the RMS and altitude fields empty. */
size_t oa_sentence_encode_dr_gst(oa_sentence_t *enc, const oa_sentence_dr_t *dr, char *buf, size_t cap);

/* The corrected solution for a navigation daemon (gpsd) as standard sentences. */
typedef struct {
    uint32_t utc_ms;      /* time of day, ms; UINT32_MAX: unknown (empty) */
    uint32_t date_ddmmyy; /* the receiver's date as ddmmyy; UINT32_MAX: unknown (empty) */
    bool have_pos;        /* lat/lon hold a position (the dead reckoner's, tied to the last fix) */
    int64_t lat_ndeg;
    int64_t lon_ndeg;
    oa_q32_t speed_mps;   /* the corrected along-track speed; its magnitude is sent */
    bool have_course;
    oa_q32_t course_deg;  /* course over ground of the last fix, 0..360 */
    char mode;            /* 'A' GPS-aided, 'E' dead reckoning (coasting), 'N' no solution */
} oa_sentence_nav_t;

/* $INRMC,hhmmss.ss,A,ddmm.mmmmm,N,dddmm.mmmmm,E,k.kk,c.c,ddmmyy,,,M*hh: status A with the
 * mode (NMEA 2.3 field 12) A or E, V with mode N (no position or mode 'N'); speed in knots
 * (2 decimals, clamped at 9999.99 and counted). Same buffer and return rules as
 * oa_sentence_encode. */
size_t oa_sentence_encode_rmc(oa_sentence_t *enc, const oa_sentence_nav_t *nav, char *buf, size_t cap);

/* $INVTG,c.c,T,,M,k.kk,N,k.kk,K,M*hh: course true, speed in knots and km/h, the mode. */
size_t oa_sentence_encode_vtg(oa_sentence_t *enc, const oa_sentence_nav_t *nav, char *buf, size_t cap);

#endif /* OA_SENTENCE_H */
