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

/* Bytes in one U record (the log format's limit), and the longest such line: prefix, two hex
 * digits a byte, LF. */
#define OA_RECORD_UART_MAX 256u
#define OA_RECORD_UART_LINE_MAX (24u + 2u * OA_RECORD_UART_MAX + 1u)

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

#endif /* OA_RECORD_H */
