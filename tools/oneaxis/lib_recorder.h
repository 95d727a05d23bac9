/*
 * lib_recorder.h - the live record's file: what `oneaxis run --record` writes, kept so that a
 * logger switched off by its ignition loses at most about a second of records and what is on
 * disk always replays up to its last whole record.
 *
 *  - Records are handed over whole (one or more complete lines) and buffered in memory; the
 *    buffer goes to the file with write(2) every OA_RECORDER_WRITE_S (kill -9 loses at most
 *    that much) and is fdatasync'ed every OA_RECORDER_SYNC_S (power loss loses at most that
 *    plus the write period). The file is never written through stdio, so nothing sits in a
 *    4 KB stdio buffer.
 *  - A cut is possible only inside the last line (a write cut by SIGKILL or the power); the
 *    replay reader counts such a line as truncated in a live record (docs/log-format.md).
 *  - Every file starts with the caller's preamble (the header and "M source oneaxis-run").
 *  - An existing non-empty file at the path is never overwritten: it is renamed aside as
 *    PATH.<UTC yyyymmddThhmmssZ>[.k] first (counted as kept). Rotation (size or age) renames the
 *    current file the same way and starts a new one at PATH; a reopen (SIGHUP, after logrotate
 *    moved the file) starts a new file at PATH unless PATH is still the file being written.
 *  - A failing write (disk full, I/O error) keeps the records in memory and is retried; when
 *    the buffer is full, new records are dropped and counted. One message per failing run.
 * Host code (POSIX), single-threaded: the caller's loop calls oa_recorder_tick.
 */
#ifndef LIB_RECORDER_H
#define LIB_RECORDER_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#define OA_RECORDER_BUF_BYTES 65536u /* about 2.5 min of a 10 Hz drive with 1 Hz NMEA */
#define OA_RECORDER_PREAMBLE_MAX 256u
#define OA_RECORDER_WRITE_S 0.1 /* buffered records reach the kernel at least this often */
#define OA_RECORDER_SYNC_S 0.8  /* ... and the disk at least this often (<= 1 s lost) */

/* Writes the first lines of a new file into buf (cap bytes); returns their length. first_t_us
 * is the time stamp of the first record still buffered for the file (UINT64_MAX: none), so a
 * stamped preamble line can stay at or before it (time stamps never decrease). */
typedef size_t (*oa_recorder_preamble_fn)(void *ctx, char *buf, size_t cap, uint64_t first_t_us);

typedef struct {
    const char *path;
    uint64_t max_bytes; /* a file is rotated before it would exceed this; 0: never */
    double rotate_s;    /* a file is rotated after this many seconds; 0: never */
    oa_recorder_preamble_fn preamble;
    void *preamble_ctx;
} oa_recorder_config_t;

typedef struct {
    uint32_t records;        /* records handed over */
    uint32_t dropped;        /* records lost: the buffer was full, or cut by a failed write */
    uint32_t write_failures; /* write(2) calls that failed (retried) */
    uint32_t syncs;
    uint32_t sync_failures;
    uint32_t files;          /* files started (1 + rotations + reopens) */
    uint32_t rotations;      /* by size or age */
    uint32_t reopens;        /* SIGHUP: a new file because PATH was moved */
    uint32_t hups;           /* reopen requests (SIGHUP) */
    uint32_t kept;           /* existing files renamed aside instead of overwritten */
    uint32_t open_failures;
    uint64_t bytes;          /* bytes written to files */
    uint32_t sync_max_ms;    /* the slowest fdatasync */
} oa_recorder_counters_t;

typedef struct {
    oa_recorder_config_t cfg;
    int fd;
    int regular;          /* a regular file: can be rotated and renamed aside */
    dev_t dev;
    ino_t ino;
    uint64_t file_bytes;  /* bytes of the current file, written or buffered for it */
    double file_opened_s;
    double last_write_s;
    double last_sync_s;
    int unsynced;
    int failing;          /* a write failure has been reported and not yet recovered */
    int partial;          /* the buffer starts inside a record whose head a short write put in the file */
    uint32_t file_records; /* records added for the current file (a file always gets one before rotating) */
    size_t len;
    char buf[OA_RECORDER_BUF_BYTES + OA_RECORDER_PREAMBLE_MAX];
    oa_recorder_counters_t count;
} oa_recorder_t;

/* Open cfg->path (renaming an existing file aside) and write the preamble now. 0, or -1 with
 * err naming the file and the reason. now_s: CLOCK_MONOTONIC seconds. */
int oa_recorder_open(oa_recorder_t *r, const oa_recorder_config_t *cfg, double now_s, char *err, size_t errlen);

/* One or more whole records. Rotates first when they would take the file past max_bytes. */
void oa_recorder_add(oa_recorder_t *r, const char *lines, size_t len, double now_s);

/* Write, sync and rotate as due. Call from the loop at least every OA_RECORDER_WRITE_S. */
void oa_recorder_tick(oa_recorder_t *r, double now_s);

/* SIGHUP: flush into the current file, and start a new one if PATH no longer is it. */
void oa_recorder_reopen(oa_recorder_t *r, double now_s);

/* Flush, sync and close. */
void oa_recorder_close(oa_recorder_t *r, double now_s);

#endif /* LIB_RECORDER_H */
