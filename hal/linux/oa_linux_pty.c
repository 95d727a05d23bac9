/*
 * oa_linux_pty.c - the pty a GPS daemon reads (oa_linux_pty.h).
 */
#include "oa_linux_pty.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#define WRITE_TRIES 4 /* each after throwing away one read of unread bytes */

static void close_fd(int *fd)
{
    if (*fd >= 0) {
        (void)close(*fd);
        *fd = -1;
    }
}

oa_err_t oa_linux_pty_open(oa_linux_pty_t *pty, const char *link, char *err, size_t errlen)
{
    memset(pty, 0, sizeof *pty);
    pty->master = -1;
    pty->slave = -1;
    if (link == NULL || strlen(link) >= sizeof pty->link) {
        snprintf(err, errlen, "gps-pty: path too long");
        return OA_ERR_INVAL;
    }
    snprintf(pty->link, sizeof pty->link, "%s", link);
    struct stat st;
    if (lstat(link, &st) == 0) {
        if (!S_ISLNK(st.st_mode)) {
            snprintf(err, errlen, "gps-pty: %s exists and is not a symlink; not replaced", link);
            return OA_ERR_INVAL;
        }
        (void)unlink(link); /* a stale link of an earlier run */
    }
    pty->master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (pty->master < 0 || grantpt(pty->master) != 0 || unlockpt(pty->master) != 0 ||
        ptsname_r(pty->master, pty->slave_name, sizeof pty->slave_name) != 0) {
        snprintf(err, errlen, "gps-pty: cannot make a pty (%s)", strerror(errno));
        close_fd(&pty->master);
        return OA_ERR_IO;
    }
    pty->slave = open(pty->slave_name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    struct termios tio;
    if (pty->slave < 0 || tcgetattr(pty->slave, &tio) != 0) {
        snprintf(err, errlen, "gps-pty: cannot open %s (%s)", pty->slave_name, strerror(errno));
        close_fd(&pty->slave);
        close_fd(&pty->master);
        return OA_ERR_IO;
    }
    cfmakeraw(&tio); /* lines pass as written: no CR/LF translation, no echo back to us */
    (void)tcsetattr(pty->slave, TCSANOW, &tio);
    if (symlink(pty->slave_name, link) != 0) {
        snprintf(err, errlen, "gps-pty: cannot create %s -> %s (%s)", link, pty->slave_name, strerror(errno));
        close_fd(&pty->slave);
        close_fd(&pty->master);
        return OA_ERR_IO;
    }
    return OA_OK;
}

void oa_linux_pty_write(void *ctx, const uint8_t *data, size_t len)
{
    oa_linux_pty_t *pty = ctx;
    if (pty->master < 0) {
        pty->count.dropped_bytes += (uint32_t)len;
        return;
    }
    size_t off = 0;
    for (int tries = 0; off < len && tries < WRITE_TRIES;) {
        ssize_t n = write(pty->master, data + off, len - off);
        if (n > 0) {
            off += (size_t)n;
            pty->count.tx_bytes += (uint32_t)n;
            continue;
        }
        if (n < 0 && errno == EINTR) {
            continue;
        }
        tries++;
        if (n < 0 && errno != EAGAIN) {
            pty->count.write_failures++;
            break;
        }
        /* nobody has read for a while: the oldest unread bytes go, the newest line comes */
        uint8_t junk[4096];
        ssize_t got = read(pty->slave, junk, sizeof junk);
        pty->count.overflows++;
        if (got > 0) {
            pty->count.dropped_bytes += (uint32_t)got;
        }
    }
    pty->count.dropped_bytes += (uint32_t)(len - off);
}

void oa_linux_pty_drain(oa_linux_pty_t *pty)
{
    uint8_t buf[512];
    for (int i = 0; i < 16 && pty->master >= 0; i++) {
        ssize_t n = read(pty->master, buf, sizeof buf);
        if (n <= 0) {
            break;
        }
        pty->count.rx_bytes += (uint32_t)n;
    }
}

int oa_linux_pty_fd(const oa_linux_pty_t *pty)
{
    return pty->master;
}

void oa_linux_pty_close(oa_linux_pty_t *pty)
{
    char target[sizeof pty->slave_name];
    ssize_t n = pty->link[0] != '\0' ? readlink(pty->link, target, sizeof target - 1u) : -1;
    if (n > 0) {
        target[n] = '\0';
        if (strcmp(target, pty->slave_name) == 0) {
            (void)unlink(pty->link);
        }
    }
    close_fd(&pty->slave);
    close_fd(&pty->master);
}
