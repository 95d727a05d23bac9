/*
 * oa_replay_log.h - reader for the oneaxis log format (docs/log-format.md, version 1).
 *
 * Host code (libc, doubles for the truth fields). The log is streamed: the header line is
 * checked from the first bytes, then records are read one line at a time through a fixed
 * read buffer and a fixed line buffer, so memory does not grow with the log's length (a
 * day-long drive, a 2 GB file of zeros, /dev/zero after a header). The replay dispatches
 * each record as soon as it is read and a later error stops it before any summary exists.
 * Every problem names the file and the line. In lenient mode a bad record is counted in a
 * named counter and skipped instead of ending the read.
 */
#ifndef OA_REPLAY_LOG_H
#define OA_REPLAY_LOG_H

#include <stddef.h>
#include <stdint.h>

#define OA_REPLAY_LOG_VERSION 1
#define OA_REPLAY_UART_MAX 256      /* bytes in one U record */
#define OA_REPLAY_GYRO_BYTES 4      /* the fixed-length gyro record */
#define OA_REPLAY_NMEA_MAX 160      /* characters in one N record (the core's own limit is lower) */
#define OA_REPLAY_LINE_MAX 4096     /* bytes in one record line (a U record of 256 bytes is 536) */
#define OA_REPLAY_SKIP_MAX (1u << 20) /* bytes of one comment or skipped line before the reader gives up:
                                        * text logs have short lines, binary data has no line feeds */
#define OA_REPLAY_CHUNK ((size_t)64 * 1024) /* bytes read from the file at a time */
#define OA_REPLAY_VALUE_MAX 1e9     /* |T and R fields|: beyond it a value is not a speed or distance */

typedef enum {
    OA_REC_ADC = 'A',   /* ADC conversion: sample index and code */
    OA_REC_GYRO = 'G',  /* rate-gyro record read before the sample of the same index */
    OA_REC_NMEA = 'N',  /* one NMEA line as received (CR LF not stored) */
    OA_REC_UART = 'U',  /* raw GPS UART bytes, hex */
    OA_REC_TRUTH = 'T', /* simulator truth: speed, distance, bias */
    OA_REC_REF = 'R',   /* reference speed (e.g. the car's CAN speed) */
    OA_REC_META = 'M',  /* key and value describing the log */
    OA_REC_PPS = 'P',   /* a PPS rising edge of the GPS receiver (no fields) */
    OA_REC_COMMENT = '#' /* a comment line, only when the log's keep_comments is set (text: the line) */
} oa_rec_type_t;

typedef struct {
    oa_rec_type_t type;
    uint64_t t_us;                 /* time stamp, microseconds since the log's start */
    uint32_t line;                 /* line number in the file, from 1 */
    uint32_t index;                /* A, G: sample index */
    uint16_t code;                 /* A: ADC code */
    const char *text;              /* N: the sentence; M: key (not NUL-terminated); valid until the next call */
    size_t text_len;
    const char *value;             /* M: the value (rest of the line, NUL-terminated); likewise */
    size_t value_len;
    uint8_t bytes[OA_REPLAY_UART_MAX]; /* U: the bytes; G: the record */
    size_t nbytes;
    double speed_mps;              /* T, R */
    double distance_m;             /* T */
    double bias_mps2;              /* T */
    const char *record;            /* the whole line as read, without CR LF (not NUL-terminated), for
                                    * a writer that passes records through (the fault injector);
                                    * valid until the next call */
    size_t record_len;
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
    void *file;         /* the FILE being read, NULL for a log in memory */
    char *buf;          /* read buffer (OA_REPLAY_CHUNK) or the copy of a log in memory, owned */
    size_t buf_len;     /* bytes in buf */
    size_t buf_pos;     /* next byte of buf */
    int at_end;         /* nothing more to read into buf */
    uint64_t done;      /* bytes consumed so far (for progress) */
    uint64_t size;      /* the file's size if it is a regular file (or the log in memory), else 0 */
    char text[OA_REPLAY_LINE_MAX + 1]; /* the current line, NUL-terminated */
    uint32_t line;
    uint64_t last_t_us;
    int lenient;
    uint32_t records;
    int live_record;    /* an "M source oneaxis-run" record was read: a field recording, whose
                         * cut last line (kill -9, the ignition off) is counted, not an error */
    int keep_comments;  /* set after opening: comment lines are records (OA_REC_COMMENT) instead of
                         * skipped, for a tool that rewrites a log and keeps its comments */
    oa_replay_log_rejects_t rejects;
    char error[320];    /* "FILE:LINE: problem" of the last error */
} oa_replay_log_t;

/* Open the file at path and check its header line (the first line only is read). 0 or -1
 * (log->error says why; the log then holds nothing, and closing it is harmless). */
int oa_replay_log_open(oa_replay_log_t *log, const char *path, int lenient);

/* Same for a log already in memory (copied); name is used in messages. */
int oa_replay_log_open_mem(oa_replay_log_t *log, const char *name, const char *data, size_t len, int lenient);

/* Next record: 1 and *rec filled, 0 at the end, -1 on an error (log->error): any bad record in
 * strict mode; in lenient mode only what cannot be skipped (a read error, a line longer than
 * OA_REPLAY_SKIP_MAX: binary data). */
int oa_replay_log_next(oa_replay_log_t *log, oa_replay_rec_t *rec);

/* Total rejects counted so far (lenient mode). */
uint32_t oa_replay_log_rejected(const oa_replay_log_t *log);

/* Close the file and free the buffer. */
void oa_replay_log_close(oa_replay_log_t *log);

#endif /* OA_REPLAY_LOG_H */
