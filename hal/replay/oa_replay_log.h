/*
 * oa_replay_log.h - reader for the oneaxis log format (docs/log-format.md, version 1).
 *
 * Host code (libc, doubles for the truth fields). The whole file is read into memory once
 * (a one-hour drive is a few MB) and records are handed out one at a time, so the replay
 * dispatches each record as soon as it is read and a later error stops it before any
 * summary exists. Every problem names the file and the line. In lenient mode a bad record
 * is counted in a named counter and skipped instead of ending the read.
 */
#ifndef OA_REPLAY_LOG_H
#define OA_REPLAY_LOG_H

#include <stddef.h>
#include <stdint.h>

#define OA_REPLAY_LOG_VERSION 1
#define OA_REPLAY_UART_MAX 256      /* bytes in one U record */
#define OA_REPLAY_GYRO_BYTES 4      /* the fixed-length gyro record */
#define OA_REPLAY_NMEA_MAX 160      /* characters in one N record (the core's own limit is lower) */

typedef enum {
    OA_REC_ADC = 'A',   /* ADC conversion: sample index and code */
    OA_REC_GYRO = 'G',  /* rate-gyro record read before the sample of the same index */
    OA_REC_NMEA = 'N',  /* one NMEA line as received (CR LF not stored) */
    OA_REC_UART = 'U',  /* raw GPS UART bytes, hex */
    OA_REC_TRUTH = 'T', /* simulator truth: speed, distance, bias */
    OA_REC_REF = 'R',   /* reference speed (e.g. the car's CAN speed) */
    OA_REC_META = 'M',  /* key and value describing the log */
    OA_REC_PPS = 'P'    /* a PPS rising edge of the GPS receiver (no fields) */
} oa_rec_type_t;

typedef struct {
    oa_rec_type_t type;
    uint64_t t_us;                 /* time stamp, microseconds since the log's start */
    uint32_t line;                 /* line number in the file, from 1 */
    uint32_t index;                /* A, G: sample index */
    uint16_t code;                 /* A: ADC code */
    const char *text;              /* N: the sentence; M: key (not NUL-terminated) */
    size_t text_len;
    const char *value;             /* M: the value (rest of the line) */
    size_t value_len;
    uint8_t bytes[OA_REPLAY_UART_MAX]; /* U: the bytes; G: the record */
    size_t nbytes;
    double speed_mps;              /* T, R */
    double distance_m;             /* T */
    double bias_mps2;              /* T */
} oa_replay_rec_t;

/* Counters of what lenient mode skipped (strict mode stops at the first). */
typedef struct {
    uint32_t malformed;       /* a known record type with bad fields */
    uint32_t unknown_type;    /* a record letter this version does not define */
    uint32_t time_backwards;  /* a time stamp earlier than the one before */
    uint32_t truncated;       /* the last line has no line feed */
} oa_replay_log_rejects_t;

typedef struct {
    const char *path;   /* for messages */
    char *buf;          /* the whole file, owned */
    size_t len;
    size_t pos;
    uint32_t line;
    uint64_t last_t_us;
    int lenient;
    uint32_t records;
    int live_record;    /* an "M source oneaxis-run" record was read: a field recording, whose
                         * cut last line (kill -9, the ignition off) is counted, not an error */
    oa_replay_log_rejects_t rejects;
    char error[320];    /* "FILE:LINE: problem" of the last error */
} oa_replay_log_t;

/* Read the file at path and check its header line. 0 or -1 (log->error says why). */
int oa_replay_log_open(oa_replay_log_t *log, const char *path, int lenient);

/* Same for a log already in memory (copied); name is used in messages. */
int oa_replay_log_open_mem(oa_replay_log_t *log, const char *name, const char *data, size_t len, int lenient);

/* Next record: 1 and *rec filled, 0 at the end, -1 on an error (strict mode; log->error). */
int oa_replay_log_next(oa_replay_log_t *log, oa_replay_rec_t *rec);

/* Total rejects counted so far (lenient mode). */
uint32_t oa_replay_log_rejected(const oa_replay_log_t *log);

/* Free the buffer. */
void oa_replay_log_close(oa_replay_log_t *log);

#endif /* OA_REPLAY_LOG_H */
