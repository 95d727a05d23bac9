/*
 * oa_linux_pty.h - a pseudo-terminal another program reads as if it were the GPS receiver
 * (gpsd, `gpsd -b PATH`): oneaxis writes lines to the master side, the reader opens PATH,
 * a symlink to the slave side (/dev/pts/N), like socat's link=.
 *
 * The reader may be absent, slow or restarted: oneaxis keeps the slave open itself, so the
 * pty never hangs up, and when the unread queue is full it throws the oldest bytes away
 * (counted) rather than block the loop or lose the newest lines. What the reader writes back
 * (gpsd's probes, if it is not run with -b) is read and discarded, counted: the receiver is
 * the core's, and a probe could switch it to a binary protocol.
 */
#ifndef OA_LINUX_PTY_H
#define OA_LINUX_PTY_H

#include <stddef.h>
#include <stdint.h>

#include "oa_err.h"

typedef struct {
    uint32_t tx_bytes;       /* bytes written for the reader */
    uint32_t dropped_bytes;  /* bytes thrown away unread (queue full) or never written */
    uint32_t overflows;      /* times the queue was full */
    uint32_t rx_bytes;       /* bytes the reader wrote, discarded */
    uint32_t write_failures; /* writes that failed otherwise */
} oa_linux_pty_counters_t;

typedef struct {
    int master;          /* -1 when closed */
    int slave;           /* held open by us: no hang-up when the reader closes */
    char link[256];      /* the path the reader opens */
    char slave_name[64]; /* /dev/pts/N */
    oa_linux_pty_counters_t count;
} oa_linux_pty_t;

/* Create a pty in raw mode and the symlink link -> its slave. A stale symlink at link is
 * replaced; anything else there is refused (OA_ERR_INVAL). OA_ERR_IO if the pty cannot be
 * made. err names the path and the reason. */
oa_err_t oa_linux_pty_open(oa_linux_pty_t *pty, const char *link, char *err, size_t errlen);

/* Write bytes for the reader without blocking (ctx is the oa_linux_pty_t). */
void oa_linux_pty_write(void *ctx, const uint8_t *data, size_t len);

/* Read and discard what the reader wrote; call when poll(2) says the master is readable. */
void oa_linux_pty_drain(oa_linux_pty_t *pty);

/* The master's descriptor for poll(2), or -1. */
int oa_linux_pty_fd(const oa_linux_pty_t *pty);

/* Close both sides and remove the symlink if it still points at this pty. */
void oa_linux_pty_close(oa_linux_pty_t *pty);

#endif /* OA_LINUX_PTY_H */
