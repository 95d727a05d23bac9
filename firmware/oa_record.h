/*
 * oa_record.h - raw-record encoder: the board's inputs as lines of the oneaxis log format
 * (docs/log-format.md, version 1), for field recording, so that a drive recorded on the
 * board replays on the host through the same core with the same results.
 *
 * Two records: an ADC conversion ("<t_us> A <index> <code>") and an NMEA line as received
 * ("<t_us> N <line>", stamped with its receive tick: the samples processed before its LF).
 * Time is the core's own clock, tick * sample period, so a recording needs no wall clock.
 * Integer-only, no heap: every call writes one complete line into the caller's buffer or
 * nothing at all (a line that does not fit is counted, never cut).
 */
#ifndef OA_RECORD_H
#define OA_RECORD_H

#include <stddef.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"

/* Longest line oa_record writes: "18446744073709551615 N " + an NMEA line + LF. */
#define OA_RECORD_LINE_MAX (24u + OA_NMEA_LINE_MAX + 1u)

/* The format's own limits (docs/log-format.md): characters in an N record (the board's lines
 * are shorter, OA_NMEA_LINE_MAX; a host's capture may hold longer ones) and bytes in a gyro
 * record. */
#define OA_RECORD_NMEA_MAX 160u
#define OA_RECORD_GYRO_BYTES 4u

/* Bytes in one U record (the log format's limit), and the longest such line: prefix, two hex
 * digits a byte, LF. */
#define OA_RECORD_UART_MAX 256u
#define OA_RECORD_UART_LINE_MAX (24u + 2u * OA_RECORD_UART_MAX + 1u)

/* How hex digits are spelled in U and G records: the reader takes either; each writer keeps
 * the spelling its logs have always had (the simulator's and the fault injector's upper case,
 * the recorder's and the importers' raw lines lower case), so logs stay byte-identical. */
typedef enum { OA_RECORD_HEX_LOWER = 0, OA_RECORD_HEX_UPPER = 1 } oa_record_hex_t;

typedef struct {
    uint32_t sample_rate_hz; /* 1..1000000; the time stamp is tick * (1e6 / rate) us */
} oa_record_config_t;

/* The encoder: caller-owned. Counters say what it refused. */
typedef struct {
    uint32_t sample_period_us;
    uint32_t lines_written;
    uint32_t rejected_no_room;  /* the caller's buffer could not hold the whole line */
    uint32_t rejected_bad_line; /* empty, too long, or a byte outside printable ASCII */
} oa_record_t;

/* Defaults: OA_SAMPLE_RATE_HZ. */
void oa_record_default_config(oa_record_config_t *cfg);

/* Check cfg and clear rec. OA_ERR_INVAL for a rate of 0 or above 1 MHz. */
oa_err_t oa_record_init(oa_record_t *rec, const oa_record_config_t *cfg);

/* The header line "#oneaxis-log 1\n" into buf; *len its length. OA_ERR_FULL if cap is short. */
oa_err_t oa_record_header(oa_record_t *rec, char *buf, size_t cap, size_t *len);

/* One ADC record for the sample with this index (time = index * period). */
oa_err_t oa_record_adc(oa_record_t *rec, uint32_t index, uint16_t code, char *buf, size_t cap, size_t *len);

/* One NMEA record: the line without CR LF, stamped rx_tick * period. OA_ERR_SYNTAX (and
 * counted) for an empty line, one longer than OA_NMEA_LINE_MAX, or a non-printable byte. */
oa_err_t oa_record_nmea(oa_record_t *rec, uint32_t rx_tick, const char *line, size_t line_len, char *buf,
                        size_t cap, size_t *len);

/* One raw UART record "<t_us> U <hex pairs>", stamped rx_tick * period: 1..OA_RECORD_UART_MAX
 * bytes exactly as received (CR, LF, NUL, 8-bit: anything), for what is not a clean NMEA line,
 * so a replay feeds the core the very bytes the board's UART gave it. Written straight into
 * buf (no scratch copy: the line is up to OA_RECORD_UART_LINE_MAX bytes). OA_ERR_SYNTAX (and
 * counted as a bad line) for 0 or more than OA_RECORD_UART_MAX bytes; OA_ERR_FULL if cap is short. */
oa_err_t oa_record_uart(oa_record_t *rec, uint32_t rx_tick, const uint8_t *bytes, size_t n, char *buf, size_t cap,
                        size_t *len);

/* One PPS record "<t_us> P", stamped tick * period (the samples processed before the edge). */
oa_err_t oa_record_pps(oa_record_t *rec, uint32_t tick, char *buf, size_t cap, size_t *len);

/* ---- the lines at an explicit time stamp: the one writer of the format ----
 * The functions above stamp with the core's tick clock and count; these take the stamp in
 * microseconds and write one whole line, LF included (no NUL), into buf: its length, or 0 and
 * nothing written when cap is short or a field is outside the format (the caller counts or
 * reports it). The host's writers (tools/oneaxis/lib_log: simulator, importers, fault
 * injector) use them for every record the core reads, so the board and the host cannot write
 * the format two ways. */

/* "<t_us> A <index> <code>\n" */
size_t oa_record_line_adc(uint64_t t_us, uint32_t index, uint16_t code, char *buf, size_t cap);

/* "<t_us> N <line>\n": 1..OA_RECORD_NMEA_MAX printable ASCII characters (0x20..0x7e), else 0. */
size_t oa_record_line_nmea(uint64_t t_us, const char *line, size_t line_len, char *buf, size_t cap);

/* "<t_us> U <hex pairs>\n": 1..OA_RECORD_UART_MAX bytes, any values, else 0. */
size_t oa_record_line_uart(uint64_t t_us, const uint8_t *bytes, size_t n, oa_record_hex_t hex, char *buf,
                           size_t cap);

/* "<t_us> G <index> <8 hex digits>\n": the gyro's fixed-length record, verbatim. */
size_t oa_record_line_gyro(uint64_t t_us, uint32_t index, const uint8_t bytes[OA_RECORD_GYRO_BYTES],
                           oa_record_hex_t hex, char *buf, size_t cap);

/* "<t_us> P\n" */
size_t oa_record_line_pps(uint64_t t_us, char *buf, size_t cap);

/* "<t_us> <type> " (no LF) for the host's own records (T, R, M), which it finishes with its
 * decimal fields: at most 23 bytes, else 0. */
size_t oa_record_line_prefix(uint64_t t_us, char type, char *buf, size_t cap);

#endif /* OA_RECORD_H */
