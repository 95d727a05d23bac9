/*
 * lib_notify.h - `oneaxis run` under systemd: sd_notify readiness and the watchdog.
 *
 *  - READY=1 (with a STATUS= line) once, after the inputs are open and the first poll ran;
 *  - WATCHDOG=1 from the main loop every half of WATCHDOG_USEC (when the service manager set
 *    it, WatchdogSec=), and only while the sample timer keeps ticking: a loop that spins but
 *    no longer samples is not alive;
 *  - STOPPING=1 on the way out.
 * Built on Debian's libsystemd (libsystemd-dev) when it was found at configure time
 * (ONEAXIS_HAVE_SYSTEMD=1); without it every call is a no-op and oa_notify_built() is 0.
 * Outside systemd (no NOTIFY_SOCKET) nothing is sent either: sd_notify returns 0.
 */
#ifndef LIB_NOTIFY_H
#define LIB_NOTIFY_H

#include <stdint.h>

typedef struct {
    int active;             /* NOTIFY_SOCKET is set and this build can use it */
    int ready;              /* READY=1 sent */
    uint64_t interval_us;   /* WATCHDOG=1 period: WATCHDOG_USEC / 2; 0 = no watchdog */
    double last_ping_s;     /* monotonic time of the last WATCHDOG=1 (or of READY=1) */
    uint64_t last_ticks;    /* sample-timer ticks at the last ping */
    uint32_t watchdogs;     /* WATCHDOG=1 sent */
    uint32_t failures;      /* sd_notify calls that returned < 0 */
} oa_notify_t;

/* 1 when this build links libsystemd (the unit installed is Type=notify with WatchdogSec). */
int oa_notify_built(void);

/* Reads NOTIFY_SOCKET and WATCHDOG_USEC / WATCHDOG_PID from the environment. */
void oa_notify_init(oa_notify_t *n);

/* Call once per loop pass, after the core was polled: sends READY=1 the first time (with
 * status as STATUS=), then WATCHDOG=1 when interval_us has passed and ticks has moved on. */
void oa_notify_loop(oa_notify_t *n, double now_s, uint64_t ticks, const char *status);

/* STOPPING=1. */
void oa_notify_stopping(oa_notify_t *n);

#endif
