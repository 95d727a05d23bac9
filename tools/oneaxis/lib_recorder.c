/*
 * lib_recorder.c - the live record's file (lib_recorder.h says what it promises and why).
 */
#define _POSIX_C_SOURCE 200809L
#include "lib_recorder.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define KEEP_TRIES 1000 /* PATH.<stamp>.1 .. .999 before giving up on a free name */

static double mono_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* The directory entry of a new or renamed file reaches the disk only with its directory. */
static void sync_dir_of(const char *path)
{
    char dir[PATH_MAX];
    const char *slash = strrchr(path, '/');
    if (slash == NULL) {
        snprintf(dir, sizeof dir, ".");
    } else if (slash == path) {
        snprintf(dir, sizeof dir, "/");
    } else {
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    }
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd); /* best effort: some file systems refuse it on directories */
        (void)close(fd);
    }
}

/* Rename the file at path to path.<UTC stamp>[.k], never onto an existing name. */
static int keep_aside(oa_recorder_t *r, const char *why)
{
    const char *path = r->cfg.path;
    char stamp[32], name[PATH_MAX];
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
    for (int k = 0; k < KEEP_TRIES; k++) {
        int n = k == 0 ? snprintf(name, sizeof name, "%s.%s", path, stamp)
                       : snprintf(name, sizeof name, "%s.%s.%d", path, stamp, k);
        if (n < 0 || (size_t)n >= sizeof name) {
            break;
        }
        struct stat st;
        if (lstat(name, &st) == 0 || errno != ENOENT) {
            continue;
        }
        if (rename(path, name) != 0) {
            fprintf(stderr, "oneaxis: record: cannot rename %s to %s (%s)\n", path, name, strerror(errno));
            return -1;
        }
        sync_dir_of(path);
        if (why != NULL) {
            fprintf(stderr, "oneaxis: record: %s %s: kept as %s\n", path, why, name);
        }
        return 0;
    }
    fprintf(stderr, "oneaxis: record: no free name for %s.%s[.k]\n", path, stamp);
    return -1;
}

/* Write what is buffered. A short or failed write keeps the rest for the next try. */
static void write_out(oa_recorder_t *r, double now_s)
{
    r->last_write_s = now_s;
    size_t off = 0;
    while (r->fd >= 0 && off < r->len) {
        ssize_t n = write(r->fd, r->buf + off, r->len - off);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            r->count.write_failures++;
            if (!r->failing) {
                fprintf(stderr, "oneaxis: record: %s: %s; %zu bytes held in memory, retried\n", r->cfg.path,
                        n < 0 ? strerror(errno) : "nothing written", r->len - off);
                r->failing = 1;
            }
            break;
        }
        off += (size_t)n;
        r->count.bytes += (uint64_t)n;
        r->unsynced = 1;
    }
    if (off > 0 && r->failing && off == r->len) {
        fprintf(stderr, "oneaxis: record: %s: writing again\n", r->cfg.path);
        r->failing = 0;
    }
    /* a short write leaves the buffer starting inside a record whose head is in the file */
    if (off > 0) {
        r->partial = r->buf[off - 1] != '\n';
        memmove(r->buf, r->buf + off, r->len - off);
        r->len -= off;
    }
}

static void sync_out(oa_recorder_t *r, double now_s)
{
    r->last_sync_s = now_s;
    if (r->fd < 0 || !r->unsynced) {
        return;
    }
    double t0 = mono_now();
    if (fdatasync(r->fd) != 0 && errno != EINVAL && errno != EROFS) {
        r->count.sync_failures++; /* EINVAL: a pipe or device that cannot sync; nothing to lose there */
    } else {
        r->count.syncs++;
    }
    double ms = (mono_now() - t0) * 1000.0;
    if (ms > (double)r->count.sync_max_ms) {
        r->count.sync_max_ms = ms > 4e9 ? UINT32_MAX : (uint32_t)ms;
    }
    r->unsynced = 0;
}

/* Flush, sync and close the current file. A record cut by a failed write stays cut in it
 * (its last line, counted by the reader); its rest is dropped, not put at the top of the next
 * file where it would be a malformed first record. */
static void finish_file(oa_recorder_t *r, double now_s)
{
    write_out(r, now_s);
    sync_out(r, now_s);
    if (r->fd >= 0) {
        (void)close(r->fd);
        r->fd = -1;
    }
    if (r->partial) {
        char *nl = memchr(r->buf, '\n', r->len);
        size_t cut = nl ? (size_t)(nl - r->buf) + 1u : r->len;
        memmove(r->buf, r->buf + cut, r->len - cut);
        r->len -= cut;
        r->partial = 0;
        r->count.dropped++;
    }
}

/* Start a file at PATH: rename an existing one aside, create, put the preamble first. */
static int start_file(oa_recorder_t *r, double now_s, char *err, size_t errlen)
{
    const char *path = r->cfg.path;
    struct stat st;
    if (stat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
        if (keep_aside(r, "exists") != 0) {
            snprintf(err, errlen, "cannot write --record %s: it exists and cannot be renamed aside", path);
            return -1;
        }
        r->count.kept++;
    }
    int fd = open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0 || fstat(fd, &st) != 0) {
        snprintf(err, errlen, "cannot write --record %s (%s)", path, strerror(errno));
        if (fd >= 0) {
            (void)close(fd);
        }
        r->count.open_failures++;
        return -1;
    }
    r->fd = fd;
    r->regular = S_ISREG(st.st_mode);
    r->dev = st.st_dev;
    r->ino = st.st_ino;
    r->file_opened_s = now_s;
    r->file_records = 0;
    r->count.files++;
    if (r->regular) {
        sync_dir_of(path);
    }
    /* records a failed write left in the buffer go into this file: the first one's stamp */
    uint64_t first_t_us = UINT64_MAX;
    if (r->len > 0 && r->buf[0] >= '0' && r->buf[0] <= '9') {
        first_t_us = 0;
        for (size_t i = 0; i < r->len && i < 20u && r->buf[i] >= '0' && r->buf[i] <= '9'; i++) {
            first_t_us = first_t_us * 10u + (uint64_t)(r->buf[i] - '0');
        }
    }
    char pre[OA_RECORDER_PREAMBLE_MAX];
    size_t plen = r->cfg.preamble ? r->cfg.preamble(r->cfg.preamble_ctx, pre, sizeof pre, first_t_us) : 0;
    if (plen > sizeof pre) {
        plen = 0;
    }
    /* the preamble goes before anything still buffered (the buffer keeps room for it) */
    memmove(r->buf + plen, r->buf, r->len);
    memcpy(r->buf, pre, plen);
    r->len += plen;
    r->file_bytes = (uint64_t)(r->regular ? st.st_size : 0) + r->len;
    write_out(r, now_s);
    sync_out(r, now_s);
    return 0;
}

static void rotate(oa_recorder_t *r, double now_s)
{
    finish_file(r, now_s);
    if (keep_aside(r, NULL) != 0) {
        /* the file stays where it is, a new one cannot take its name: append to it */
        r->count.open_failures++;
    }
    r->count.rotations++;
    char err[PATH_MAX + 64];
    if (start_file(r, now_s, err, sizeof err) != 0) {
        fprintf(stderr, "oneaxis: record: %s; records held in memory, retried every second\n", err);
    }
}

int oa_recorder_open(oa_recorder_t *r, const oa_recorder_config_t *cfg, double now_s, char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    r->cfg = *cfg;
    r->fd = -1;
    r->last_write_s = r->last_sync_s = now_s;
    return start_file(r, now_s, err, errlen);
}

void oa_recorder_add(oa_recorder_t *r, const char *lines, size_t len, double now_s)
{
    r->count.records++;
    if (r->cfg.max_bytes > 0 && r->regular && r->fd >= 0 && r->file_records > 0 &&
        r->file_bytes + len > r->cfg.max_bytes) {
        rotate(r, now_s);
    }
    if (r->len + len > OA_RECORDER_BUF_BYTES) {
        write_out(r, now_s); /* make room if the file takes it */
    }
    if (r->len + len > OA_RECORDER_BUF_BYTES) {
        r->count.dropped++;
        return;
    }
    memcpy(r->buf + r->len, lines, len);
    r->len += len;
    r->file_bytes += len;
    r->file_records++;
}

void oa_recorder_tick(oa_recorder_t *r, double now_s)
{
    if (r->fd < 0) {
        if (now_s - r->file_opened_s >= 1.0) {
            char err[PATH_MAX + 64];
            r->file_opened_s = now_s;
            (void)start_file(r, now_s, err, sizeof err);
        }
        return;
    }
    if (r->cfg.rotate_s > 0.0 && r->regular && r->file_records > 0 && now_s - r->file_opened_s >= r->cfg.rotate_s) {
        rotate(r, now_s);
        return;
    }
    if (r->len > 0 && now_s - r->last_write_s >= OA_RECORDER_WRITE_S) {
        write_out(r, now_s);
    }
    if (r->unsynced && now_s - r->last_sync_s >= OA_RECORDER_SYNC_S) {
        sync_out(r, now_s);
    }
}

void oa_recorder_reopen(oa_recorder_t *r, double now_s)
{
    r->count.hups++;
    struct stat st;
    if (r->fd >= 0 && stat(r->cfg.path, &st) == 0 && st.st_dev == r->dev && st.st_ino == r->ino) {
        write_out(r, now_s); /* PATH is still this file: nothing moved it, go on appending */
        return;
    }
    finish_file(r, now_s);
    r->count.reopens++;
    char err[PATH_MAX + 64];
    if (start_file(r, now_s, err, sizeof err) != 0) {
        fprintf(stderr, "oneaxis: record: %s; records held in memory, retried every second\n", err);
    }
}

void oa_recorder_close(oa_recorder_t *r, double now_s)
{
    finish_file(r, now_s);
    if (r->len > 0) {
        /* still held in memory (the writes kept failing): lost at exit, so counted and said */
        uint32_t lost = 0;
        for (size_t i = 0; i < r->len; i++) {
            lost += r->buf[i] == '\n';
        }
        lost += r->buf[r->len - 1] != '\n';
        r->count.dropped += lost;
        fprintf(stderr, "oneaxis: record: %u record(s) held in memory could not be written before exit: lost\n",
                (unsigned)lost);
        r->len = 0;
    }
}
