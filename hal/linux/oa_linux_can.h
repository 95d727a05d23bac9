/*
 * oa_linux_can.h - SocketCAN raw socket for the core's can_send callback.
 *
 * One raw socket bound to one interface. Data frames go out; only error frames come in
 * (CAN_RAW_ERR_FILTER), and each is counted - bus-off separately. The interface may be
 * absent, down, or vanish and return while the core runs: a send then fails, is counted,
 * and one message names the interface; the socket is re-opened by name every
 * reopen_interval_ms, so output resumes by itself when the interface is back.
 */
#ifndef OA_LINUX_CAN_H
#define OA_LINUX_CAN_H

#include <stddef.h>
#include <stdint.h>

#include "oa_can.h" /* oa_can_frame_t */
#include "oa_err.h"

/* How hard a send tries before it counts a failure. */
typedef struct {
    uint32_t enobufs_retries;    /* waits for room in a full socket buffer before giving up */
    uint32_t enobufs_wait_ms;    /* longest wait for POLLOUT per retry */
    uint32_t reopen_interval_ms; /* least time between re-open attempts of a lost interface */
    int quiet;                   /* 1: no state-change messages on stderr (counters only) */
} oa_linux_can_config_t;

/* Counters, never reset by the module. */
typedef struct {
    uint32_t sent;              /* frames the kernel accepted */
    uint32_t enobufs_backoffs;  /* waits on a full socket buffer (ENOBUFS/EAGAIN) */
    uint32_t failures;          /* frames not sent (interface absent/down, buffer stayed full) */
    uint32_t error_frames;      /* error frames received */
    uint32_t bus_off;           /* error frames reporting bus-off */
    uint32_t reopens;           /* successful re-opens after the interface was lost */
    uint32_t down_events;       /* times the interface went from working to failing */
} oa_linux_can_counters_t;

/* Caller-owned handle. */
typedef struct {
    int fd;                     /* -1 while the interface is absent */
    int ifindex;
    int failing;                /* 1 from the first failed send until the next good one */
    int in_bus_off;             /* 1 from a bus-off error frame until a restart or good send */
    uint64_t next_reopen_ms;
    char ifname[16];
    char last_error[128];       /* the latest message, also without stderr */
    oa_linux_can_config_t cfg;
    oa_linux_can_counters_t count;
} oa_linux_can_t;

/* Defaults: 4 ENOBUFS retries of up to 5 ms, re-open every 500 ms, messages on. */
void oa_linux_can_default_config(oa_linux_can_config_t *cfg);

/* Open with the default config. See oa_linux_can_open_config. */
oa_err_t oa_linux_can_open(oa_linux_can_t *can, const char *ifname, char *err, size_t errlen);

/* Open a raw socket on ifname. OA_ERR_INVAL for a bad name; OA_ERR_IO when the interface
 * does not exist (the message in err names it): the handle is still usable, sends fail
 * and are counted, and it re-opens by itself once the interface appears. */
oa_err_t oa_linux_can_open_config(oa_linux_can_t *can, const char *ifname,
                                  const oa_linux_can_config_t *cfg, char *err, size_t errlen);

/* Send one frame; ctx is the oa_linux_can_t (usable as oa_app_hal_t.can_send).
 * OA_OK, OA_ERR_INVAL (bad frame), OA_ERR_FULL (socket buffer stayed full) or OA_ERR_IO. */
int oa_linux_can_send(void *ctx, const oa_can_frame_t *frame);

/* Read and count every pending error frame (non-blocking); returns how many it read. */
int oa_linux_can_poll(oa_linux_can_t *can);

/* The socket for poll(2) (POLLIN = error frames), or -1 while the interface is absent. */
int oa_linux_can_fd(const oa_linux_can_t *can);

/* Close the socket; counters stay readable. */
void oa_linux_can_close(oa_linux_can_t *can);

#endif /* OA_LINUX_CAN_H */
