/*
 * lib_log.h - the host's writer of the oneaxis log format (docs/log-format.md): one whole
 * record line at a time, for the simulator, the importers and the fault injector.
 *
 * The records the core reads (A G N U P) are firmware/oa_record's lines at an explicit time
 * stamp, the very code the board's recorder runs; this file adds what only the host writes:
 * the header with its comment, truth (T), reference (R) and metadata (M) records, whose
 * decimal fields need printf. The one reader is hal/replay/oa_replay_log.
 *
 * Each oa_log_* formatter writes one line, LF and then a NUL, into line (OA_LOG_LINE_MAX
 * bytes) and returns its length without the NUL, or 0 when a field is outside the format
 * (an N line that is empty, too long or not printable; U bytes beyond 256; T/R values that
 * are not finite or beyond 1e9, which the reader would refuse); oa_log_put reports a 0 as
 * an error rather than writing a hole into the log.
 */
#ifndef LIB_LOG_H
#define LIB_LOG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "oa_record.h"

/* The longest line written: a U record of 256 bytes (24 + 512 + LF) or an M record's text. */
#define OA_LOG_LINE_MAX 1024u

/* "#oneaxis-log 1\n# <comment>\n" (two lines; no comment line for NULL). */
size_t oa_log_header(char *line, const char *comment);

size_t oa_log_adc(char *line, uint64_t t_us, uint32_t index, unsigned code);
size_t oa_log_gyro(char *line, uint64_t t_us, uint32_t index, const uint8_t bytes[OA_RECORD_GYRO_BYTES],
                   oa_record_hex_t hex);
size_t oa_log_nmea(char *line, uint64_t t_us, const char *sentence);
size_t oa_log_uart(char *line, uint64_t t_us, const uint8_t *bytes, size_t n, oa_record_hex_t hex);
size_t oa_log_pps(char *line, uint64_t t_us);

/* "<t_us> T <speed> <distance> <bias>" with 4 decimals each (the simulator's truth). */
size_t oa_log_truth(char *line, uint64_t t_us, double speed_mps, double distance_m, double bias_mps2);

/* "<t_us> R <speed>" with 4 decimals (an importer's reference speed). */
size_t oa_log_ref(char *line, uint64_t t_us, double speed_mps);

/* "<t_us> M <key> [value]": the text is printf's (fmt starts with the key). */
size_t oa_log_meta(char *line, uint64_t t_us, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* A record kept as read: "<t_us> <type> <body>" (the fault injector's untouched records). */
size_t oa_log_verbatim(char *line, uint64_t t_us, char type, const char *body, size_t body_len);

/* Write len bytes of line to out: 0, or -1 for a refused line (len 0: "internal error: a record
 * outside the log format", on stderr with who) or a write error. */
int oa_log_put(FILE *out, const char *line, size_t len, const char *who);

#endif /* LIB_LOG_H */
