/*
 * oa_line.h - NMEA 0183 line reader: one byte in, at most one complete sentence out.
 *
 * A sentence starts at '$', ends at LF (CRs just before the LF are allowed, not needed),
 * holds only printable ASCII (0x20..0x7E), is at most max_len bytes from '$' to the last
 * checksum digit, and carries "*hh" whose XOR checksum matches (hex digits of either case).
 * Anything else discards the line being read, counts one rejection under its reason, and
 * the reader resynchronises at the next '$' (a '$' that interrupts a line starts the next
 * one at once). Because the reader keeps its whole state in the handle and looks at one
 * byte at a time, a stream split at any byte boundary gives exactly the same sentences.
 * '!' lines (AIS encapsulation) are skipped and counted apart: not ours, not errors.
 */
#ifndef OA_LINE_H
#define OA_LINE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Accept sentences without "*hh" checksum (0: reject and count). */
#ifndef OA_NMEA_ALLOW_NO_CHECKSUM
#define OA_NMEA_ALLOW_NO_CHECKSUM 0
#endif

/* Why a line was discarded; each has its own counter. */
typedef enum {
    OA_LINE_REJ_NONE = 0,
    OA_LINE_REJ_OVERLONG,         /* more than max_len bytes before the LF */
    OA_LINE_REJ_NON_PRINTABLE,    /* a byte outside 0x20..0x7E (NUL, 8-bit, control) in a line */
    OA_LINE_REJ_BAD_CHECKSUM,     /* "*hh" present but wrong, or not two hex digits */
    OA_LINE_REJ_MISSING_CHECKSUM, /* no '*' before the LF (and not allowed by config) */
    OA_LINE_REJ_NO_DOLLAR,        /* bytes between lines that do not start with '$' (one per run) */
    OA_LINE_REJ_TRUNCATED,        /* a '$' arrived before the LF of the line being read */
    OA_LINE_REJ_BARE_CR,          /* a CR followed by something else than CR or LF (CR-only line ends) */
    OA_LINE_REJ_AIS,              /* a '!' line (AIS), skipped: not an error */
    OA_LINE_REJ_COUNT
} oa_line_reject_t;

/* What one byte did. */
typedef enum {
    OA_LINE_MORE = 0,     /* nothing complete yet */
    OA_LINE_SENTENCE = 1, /* a checked sentence is ready: oa_line_sentence() */
    OA_LINE_REJECTED = 2  /* a line was discarded: oa_line_last_reject() says why */
} oa_line_event_t;

/* Buffer and policy. */
typedef struct {
    char *buffer;           /* caller-owned, at least max_len + 1 bytes */
    size_t buffer_size;     /* bytes in buffer */
    uint16_t max_len;       /* longest line, '$' to last checksum digit (default OA_NMEA_LINE_MAX) */
    bool allow_no_checksum; /* accept a line without "*hh" (default OA_NMEA_ALLOW_NO_CHECKSUM) */
} oa_line_config_t;

/* Counters since init; every byte of input ends up in exactly one of these outcomes. */
typedef struct {
    uint32_t bytes;                        /* bytes fed */
    uint32_t sentences;                    /* sentences accepted */
    uint32_t no_checksum_accepted;         /* of those, accepted without "*hh" (config) */
    uint32_t rejected[OA_LINE_REJ_COUNT];  /* lines discarded, by reason */
} oa_line_counters_t;

/* The reader: caller-owned, filled by oa_line_init. Fields are private. */
typedef struct {
    char *buffer;
    size_t buffer_size;
    uint16_t max_len;
    bool allow_no_checksum;
    uint8_t state;
    uint8_t checksum;  /* running XOR of the bytes between '$' and '*' */
    uint8_t given;     /* the checksum the line gives, as its hex digits arrive */
    uint8_t hex_digits;
    uint16_t len;
    uint16_t ready_len;
    oa_line_reject_t last_reject;
    oa_line_counters_t counters;
} oa_line_t;

/* Defaults: max_len OA_NMEA_LINE_MAX, checksum per OA_NMEA_ALLOW_NO_CHECKSUM; buffer unset. */
void oa_line_default_config(oa_line_config_t *cfg);

/* Check cfg and reset the reader. OA_ERR_INVAL: NULL buffer, max_len < 6 (shortest "$ttsss")
 * or above 4096, or a buffer shorter than max_len + 1. */
oa_err_t oa_line_init(oa_line_t *reader, const oa_line_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_line_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_line_check_config(const oa_line_config_t *cfg, oa_init_error_t *why);
#endif

/* Feed one byte. After OA_LINE_SENTENCE the sentence stays readable until the next call. */
oa_line_event_t oa_line_feed(oa_line_t *reader, uint8_t byte);

/* Feed up to n bytes, exactly as n calls of oa_line_feed would, stopping after the first byte
 * that completes or rejects a line: returns the bytes consumed (n if none did) and the last
 * byte's event in *event (OA_LINE_MORE when all n were consumed without one). The caller
 * handles the event and feeds the rest. A sentence's body is copied and checksummed in one
 * tight loop, and the byte counter is added to once per call (issue 16). */
size_t oa_line_feed_bytes(oa_line_t *reader, const uint8_t *bytes, size_t n, oa_line_event_t *event);

/* The end of the input (a file's end; a stream has none): a line still being read is
 * discarded and counted, OA_LINE_REJ_BARE_CR when its CR was the last byte (a CR-only line
 * end), OA_LINE_REJ_TRUNCATED when it had no line end at all; OA_LINE_REJECTED then, else
 * OA_LINE_MORE. The reader is ready for a new input afterwards. */
oa_line_event_t oa_line_end(oa_line_t *reader);

/* The sentence just completed, NUL-terminated, from '$' to the last checksum digit (no CR/LF);
 * *len (if not NULL) gets its length. NULL unless the last feed returned OA_LINE_SENTENCE. */
const char *oa_line_sentence(const oa_line_t *reader, size_t *len);

/* The reason of the last OA_LINE_REJECTED (OA_LINE_REJ_NONE before any). */
oa_line_reject_t oa_line_last_reject(const oa_line_t *reader);

/* The counters. */
const oa_line_counters_t *oa_line_counters(const oa_line_t *reader);

/* A short stable name for a reason ("overlong", "bad_checksum", ...), for logs and JSON. */
const char *oa_line_reject_name(oa_line_reject_t reason);

#endif /* OA_LINE_H */
