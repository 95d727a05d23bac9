/*
 * oa_linux_can.c - SocketCAN raw socket (see oa_linux_can.h).
 */
#include "oa_linux_can.h"

#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

static uint64_t can_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u;
}

/* Every state change is said once, on stderr and in last_error, naming the interface. */
static void can_say(oa_linux_can_t *can, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(can->last_error, sizeof can->last_error, fmt, ap);
    va_end(ap);
    if (!can->cfg.quiet) {
        (void)fprintf(stderr, "oneaxis: %s\n", can->last_error);
    }
}

void oa_linux_can_default_config(oa_linux_can_config_t *cfg)
{
    cfg->enobufs_retries = 4;
    cfg->enobufs_wait_ms = 5;
    cfg->reopen_interval_ms = 500;
    cfg->quiet = 0;
}

/* Create and bind the socket; on failure leave fd at -1 and describe why in msg. */
static oa_err_t can_socket_open(oa_linux_can_t *can, char *msg, size_t msglen)
{
    unsigned int idx = if_nametoindex(can->ifname);
    if (idx == 0) {
        snprintf(msg, msglen, "can: interface %s does not exist (%s)", can->ifname, strerror(errno));
        return OA_ERR_IO;
    }
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        snprintf(msg, msglen, "can: no CAN raw socket for %s (%s; is the can-raw module loaded?)",
                 can->ifname, strerror(errno));
        return OA_ERR_IO;
    }
    /* Nothing but error frames is read: data frames of other nodes would only fill the buffer. */
    (void)setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, NULL, 0);
    can_err_mask_t err_mask = CAN_ERR_MASK;
    (void)setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask);
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        snprintf(msg, msglen, "can: cannot bind to %s (%s)", can->ifname, strerror(errno));
        close(fd);
        return OA_ERR_IO;
    }
    can->fd = fd;
    can->ifindex = (int)idx;
    return OA_OK;
}

oa_err_t oa_linux_can_open(oa_linux_can_t *can, const char *ifname, char *err, size_t errlen)
{
    oa_linux_can_config_t cfg;
    oa_linux_can_default_config(&cfg);
    return oa_linux_can_open_config(can, ifname, &cfg, err, errlen);
}

oa_err_t oa_linux_can_open_config(oa_linux_can_t *can, const char *ifname,
                                  const oa_linux_can_config_t *cfg, char *err, size_t errlen)
{
    memset(can, 0, sizeof *can);
    can->fd = -1;
    can->cfg = *cfg;
    char msg[sizeof can->last_error];
    msg[0] = '\0';
    oa_err_t rc = OA_OK;
    if (ifname == NULL || ifname[0] == '\0' || strlen(ifname) >= sizeof can->ifname) {
        snprintf(msg, sizeof msg, "can: bad interface name '%s' (1..%zu characters)",
                 ifname ? ifname : "", sizeof can->ifname - 1);
        rc = OA_ERR_INVAL;
    } else {
        memcpy(can->ifname, ifname, strlen(ifname) + 1);
        rc = can_socket_open(can, msg, sizeof msg);
        if (rc != OA_OK) {
            can->failing = 1;
            can->count.down_events = 1;
            can->next_reopen_ms = can_now_ms() + can->cfg.reopen_interval_ms;
        }
    }
    memcpy(can->last_error, msg, sizeof msg);
    if (err != NULL && errlen > 0) {
        snprintf(err, errlen, "%s", msg);
    }
    return rc;
}

/* The send failed for a reason that says the interface is gone or down. */
static void can_mark_failing(oa_linux_can_t *can, int errnum)
{
    if (!can->failing) {
        can->failing = 1;
        can->count.down_events++;
        can_say(can, "can: %s: %s; frames are counted as failures until it returns",
                can->ifname, strerror(errnum));
    }
    if (errnum == ENODEV || errnum == ENXIO) {
        /* Deleted: the ifindex is stale, so re-open by name later. */
        close(can->fd);
        can->fd = -1;
        can->next_reopen_ms = can_now_ms() + can->cfg.reopen_interval_ms;
    }
}

static void can_try_reopen(oa_linux_can_t *can)
{
    uint64_t now = can_now_ms();
    if (now < can->next_reopen_ms) {
        return;
    }
    can->next_reopen_ms = now + can->cfg.reopen_interval_ms;
    char msg[sizeof can->last_error];
    if (can_socket_open(can, msg, sizeof msg) == OA_OK) {
        can->count.reopens++;
    }
}

int oa_linux_can_send(void *ctx, const oa_can_frame_t *frame)
{
    oa_linux_can_t *can = ctx;
    if (can == NULL || frame == NULL || frame->dlc > 8 ||
        frame->id > (frame->extended ? CAN_EFF_MASK : CAN_SFF_MASK)) {
        if (can != NULL) {
            can->count.failures++;
        }
        return OA_ERR_INVAL;
    }
    if (can->fd < 0) {
        can_try_reopen(can);
        if (can->fd < 0) {
            can->count.failures++;
            return OA_ERR_IO;
        }
    }
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = frame->id | (frame->extended ? CAN_EFF_FLAG : 0u);
    cf.len = frame->dlc;
    memcpy(cf.data, frame->data, frame->dlc);
    for (uint32_t attempt = 0;; attempt++) {
        ssize_t n = write(can->fd, &cf, sizeof cf);
        if (n == (ssize_t)sizeof cf) {
            can->count.sent++;
            if (can->failing) {
                can->failing = 0;
                can_say(can, "can: %s is back; sending again (%u frames failed so far)",
                        can->ifname, can->count.failures);
            }
            can->in_bus_off = 0;
            return OA_OK;
        }
        int e = (n < 0) ? errno : EIO;
        if (e == EINTR && attempt < can->cfg.enobufs_retries + 8u) {
            continue;
        }
        if ((e == ENOBUFS || e == EAGAIN) && attempt < can->cfg.enobufs_retries) {
            /* A full queue drains at the bus rate: wait a little for room, then retry.
             * EAGAIN (socket buffer full) is signalled by POLLOUT; ENOBUFS (the device's
             * queue full) is not - the socket looks writable - so that one simply sleeps. */
            can->count.enobufs_backoffs++;
            struct pollfd pfd = {.fd = can->fd, .events = POLLOUT, .revents = 0};
            (void)poll(&pfd, e == EAGAIN ? 1u : 0u, (int)can->cfg.enobufs_wait_ms);
            continue;
        }
        can->count.failures++;
        if (e == ENOBUFS || e == EAGAIN) {
            return OA_ERR_FULL;
        }
        can_mark_failing(can, e);
        return OA_ERR_IO;
    }
}

int oa_linux_can_poll(oa_linux_can_t *can)
{
    int got = 0;
    /* Bounded: a storm of error frames is read in slices, the rest on the next call. */
    for (int i = 0; i < 64 && can->fd >= 0; i++) {
        struct can_frame cf;
        ssize_t n = read(can->fd, &cf, sizeof cf);
        if (n != (ssize_t)sizeof cf) {
            if (n < 0 && (errno == ENODEV || errno == ENXIO || errno == ENETDOWN)) {
                can_mark_failing(can, errno);
            }
            break;
        }
        if (!(cf.can_id & CAN_ERR_FLAG)) {
            continue;
        }
        got++;
        can->count.error_frames++;
        if (cf.can_id & CAN_ERR_BUSOFF) {
            can->count.bus_off++;
            if (!can->in_bus_off) {
                can->in_bus_off = 1;
                can_say(can, "can: %s is bus-off (error frame 0x%08x); frames fail until it restarts",
                        can->ifname, (unsigned)cf.can_id);
            }
        }
        if ((cf.can_id & CAN_ERR_RESTARTED) && can->in_bus_off) {
            can->in_bus_off = 0;
            can_say(can, "can: %s restarted after bus-off", can->ifname);
        }
    }
    return got;
}

int oa_linux_can_fd(const oa_linux_can_t *can)
{
    return can->fd;
}

void oa_linux_can_close(oa_linux_can_t *can)
{
    if (can->fd >= 0) {
        close(can->fd);
    }
    can->fd = -1;
}
