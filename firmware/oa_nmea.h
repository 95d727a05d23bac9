/*
 * oa_nmea.h - NMEA 0183 sentence parsers into integers and fixed point.
 *
 * Input: one checked sentence from oa_line ("$GPGGA,...*hh", no CR/LF). Talker-agnostic:
 * $GPGGA, $GNGGA, $GLGGA, $GAGGA, $BDGGA... all parse as GGA; the talker is kept.
 * Handled: GGA, RMC, VTG, GSA and Garmin's $PGRMV (velocity) and $PGRME (errors); anything
 * else is OA_ERR_UNSUPPORTED (counted, not an error of the stream).
 *
 * Numbers stay decimal (minmea style): an oa_nmea_dec_t holds value / 10^scale exactly as
 * the sentence wrote it, with a `present` flag, because an empty field means "absent",
 * never zero. Q32 getters convert. A numeric field may hold at most max_digits digits
 * (leading zeros included, default OA_NMEA_FIELD_DIGITS_MAX = 15): 10^15 fits int64 with
 * room, so accumulation can never overflow, and 30 digits or 20 leading zeros are rejected
 * (OA_NMEA_REJ_TOO_MANY_DIGITS) rather than misread.
 * Latitude/longitude are int64 nano-degrees, rounded to nearest from the exact ddmm.mmmm
 * value: 1 ndeg is 0.11 mm, finer than any receiver's last digit (a 1e-5 minute = 17 ndeg).
 * Times are ms of the UTC day (digits below 1 ms are dropped, never rounded up into the
 * next second).
 */
#ifndef OA_NMEA_H
#define OA_NMEA_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_fix.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Longest numeric NMEA field, digits including leading zeros (10^15 fits int64 with room). */
#ifndef OA_NMEA_FIELD_DIGITS_MAX
#define OA_NMEA_FIELD_DIGITS_MAX 15
#endif

/* A decimal number as written: value / 10^scale. */
typedef struct {
    int64_t value;
    uint8_t scale;
    bool present; /* false: the field was empty (absent), value is 0 but means nothing */
} oa_nmea_dec_t;

/* UTC time of day. */
typedef struct {
    uint32_t ms;  /* ms since 00:00:00 UTC, 0 .. 86 400 999: 86 400 000.. is the leap second
                   * 23:59:60, the only second 60 accepted */
    bool present;
} oa_nmea_time_t;

/* A calendar date (RMC). The two-digit year maps 80..99 -> 19yy, 00..79 -> 20yy; a day the
 * month does not have (31 April, 29 February outside leap years) is out_of_range. */
typedef struct {
    uint16_t year;
    uint8_t month, day;
    bool present;
} oa_nmea_date_t;

/* A latitude or longitude. */
typedef struct {
    int64_t ndeg; /* nano-degrees, north and east positive */
    bool present;
} oa_nmea_angle_t;

typedef enum {
    OA_NMEA_NONE = 0,
    OA_NMEA_GGA,
    OA_NMEA_RMC,
    OA_NMEA_VTG,
    OA_NMEA_GSA,
    OA_NMEA_PGRMV,
    OA_NMEA_PGRME,
    OA_NMEA_TYPE_COUNT
} oa_nmea_type_t;

/* GGA: fix data. */
typedef struct {
    oa_nmea_time_t time;
    oa_nmea_angle_t lat, lon;
    int16_t quality;        /* 0 invalid, 1 GPS, 2 DGPS, ... 6 dead reckoning; -1 absent */
    int16_t satellites;     /* in use; -1 absent */
    oa_nmea_dec_t hdop;
    oa_nmea_dec_t alt_m;    /* above mean sea level */
    oa_nmea_dec_t geoid_sep_m;
} oa_nmea_gga_t;

/* RMC: recommended minimum. */
typedef struct {
    oa_nmea_time_t time;
    char status;            /* 'A' valid, 'V' warning; 0 absent */
    oa_nmea_angle_t lat, lon;
    oa_nmea_dec_t speed_kn;
    oa_nmea_dec_t course_deg;
    oa_nmea_date_t date;
    oa_nmea_dec_t magvar_deg; /* east positive */
    char mode;              /* NMEA 2.3 mode: 'A','D','E','N',...; 0 absent */
    char nav_status;        /* NMEA 4.1 navigational status: 'S' safe, 'C' caution, 'U' unsafe, 'V' not valid; 0 absent */
} oa_nmea_rmc_t;

/* VTG: course and speed over ground (NMEA 2.x "x,T,x,M,x,N,x,K" and the older 4-field form). */
typedef struct {
    oa_nmea_dec_t course_true_deg;
    oa_nmea_dec_t course_mag_deg;
    oa_nmea_dec_t speed_kn;
    oa_nmea_dec_t speed_kmh;
    char mode;              /* 0 absent */
} oa_nmea_vtg_t;

/* GSA: DOP and active satellites. */
typedef struct {
    char selection;         /* 'A' auto, 'M' manual; 0 absent */
    int16_t fix_mode;       /* 1 none, 2 2-D, 3 3-D; -1 absent */
    uint8_t satellites;     /* non-empty PRN fields */
    oa_nmea_dec_t pdop, hdop, vdop;
} oa_nmea_gsa_t;

/* Garmin PGRMV: velocity, m/s. */
typedef struct {
    oa_nmea_dec_t east_mps, north_mps, up_mps;
} oa_nmea_pgrmv_t;

/* Garmin PGRME: estimated position errors, m. */
typedef struct {
    oa_nmea_dec_t hpe_m, vpe_m, epe_m;
} oa_nmea_pgrme_t;

/* One parsed sentence. */
typedef struct {
    oa_nmea_type_t type;
    char talker[3];         /* "GP", "GN", ...; "P" + NUL for proprietary */
    union {
        oa_nmea_gga_t gga;
        oa_nmea_rmc_t rmc;
        oa_nmea_vtg_t vtg;
        oa_nmea_gsa_t gsa;
        oa_nmea_pgrmv_t pgrmv;
        oa_nmea_pgrme_t pgrme;
    } u;
} oa_nmea_sentence_t;

/* Why a sentence was not parsed; each has its own counter. */
typedef enum {
    OA_NMEA_REJ_NONE = 0,
    OA_NMEA_REJ_UNSUPPORTED,     /* a type we do not handle (GSV, ZDA, $PSRF..., $LOG108) */
    OA_NMEA_REJ_BAD_ADDRESS,     /* an empty address or one with a character outside A-Z 0-9 */
    OA_NMEA_REJ_TOO_FEW_FIELDS,  /* truncated: fewer fields than the sentence type needs */
    OA_NMEA_REJ_TOO_MANY_DIGITS, /* a numeric field longer than max_digits */
    OA_NMEA_REJ_FIELD_SYNTAX,    /* a character that does not belong in the field */
    OA_NMEA_REJ_OUT_OF_RANGE,    /* e.g. minutes >= 60, hour >= 24, latitude > 90, a date no calendar has
                                  * (310299, 290223), second 60 other than at 23:59:60, a speed
                                  * field of 1 000 m/s, 10 000 kn or 10 000 km/h and more */
    OA_NMEA_REJ_COUNT
} oa_nmea_reject_t;

/* Parser policy. */
typedef struct {
    uint8_t max_digits;     /* longest numeric field, 1..15 (default OA_NMEA_FIELD_DIGITS_MAX) */
} oa_nmea_config_t;

/* Counters since init. */
typedef struct {
    uint32_t parsed[OA_NMEA_TYPE_COUNT];   /* by type (index OA_NMEA_NONE unused) */
    uint32_t rejected[OA_NMEA_REJ_COUNT];  /* by reason */
    uint32_t lenient_fields; /* malformed fields the observation never uses (RMC magnetic
                              * variation, mode letters), made absent instead of costing
                              * the sentence */
} oa_nmea_counters_t;

/* The parser: caller-owned, filled by oa_nmea_init. Fields are private. */
typedef struct {
    uint8_t max_digits;
    oa_nmea_reject_t last_reject;
    uint8_t last_field;     /* 1-based field of the last rejection (0: the address) */
    oa_nmea_counters_t counters;
} oa_nmea_t;

/* Defaults: max_digits = OA_NMEA_FIELD_DIGITS_MAX. */
void oa_nmea_default_config(oa_nmea_config_t *cfg);

/* Check cfg and reset counters. OA_ERR_INVAL for max_digits outside 1..15 (keeps
 * every intermediate product of the conversions inside int64). */
oa_err_t oa_nmea_init(oa_nmea_t *parser, const oa_nmea_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_nmea_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_nmea_check_config(const oa_nmea_config_t *cfg, oa_init_error_t *why);
#endif

/* Parse one sentence of len bytes ('$' .. optional "*hh"; the checksum is oa_line's job).
 * OA_OK and *out filled; OA_ERR_UNSUPPORTED for an unhandled type; OA_ERR_SYNTAX for a
 * malformed one (reason in oa_nmea_last_reject). On error *out is cleared, never half-set. */
oa_err_t oa_nmea_parse(oa_nmea_t *parser, const char *sentence, size_t len, oa_nmea_sentence_t *out);

/* The reason of the last failed parse, and the 1-based field it concerned. */
oa_nmea_reject_t oa_nmea_last_reject(const oa_nmea_t *parser, uint8_t *field);

/* The counters. */
const oa_nmea_counters_t *oa_nmea_counters(const oa_nmea_t *parser);

/* Stable names for logs and JSON ("GGA", "too_many_digits", ...). */
const char *oa_nmea_type_name(oa_nmea_type_t type);
const char *oa_nmea_reject_name(oa_nmea_reject_t reason);

/* A decimal as Q32 (saturating, flags). An absent field gives 0: check .present first. */
oa_q32_t oa_nmea_dec_q32(oa_nmea_dec_t d, uint32_t *flags);

/* Knots to m/s in Q32, exactly 1852/3600 m/s per knot, rounded once. */
oa_q32_t oa_nmea_knots_to_mps_q32(oa_nmea_dec_t knots, uint32_t *flags);

/* km/h to m/s in Q32 (1/3.6), rounded once. */
oa_q32_t oa_nmea_kmh_to_mps_q32(oa_nmea_dec_t kmh, uint32_t *flags);

/* PGRMV horizontal speed sqrt(E^2 + N^2), m/s Q32. */
oa_q32_t oa_nmea_pgrmv_speed_q32(const oa_nmea_pgrmv_t *v, uint32_t *flags);

/* The same from east and north already in Q32 (oa_nmea_dec_q32 of the fields): oa_align
 * converts them once for both the speed and the vector. */
oa_q32_t oa_nmea_horizontal_speed_q32(oa_q32_t east_mps, oa_q32_t north_mps, uint32_t *flags);

#endif /* OA_NMEA_H */
