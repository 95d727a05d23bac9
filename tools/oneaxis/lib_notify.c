/*
 * lib_notify.c - sd_notify for `oneaxis run` (lib_notify.h). A thin wrapper over libsystemd.
 */
#include "lib_notify.h"

#include <stdio.h>
#include <string.h>

#if ONEAXIS_HAVE_SYSTEMD
#include <systemd/sd-daemon.h>
#include <stdlib.h>
#endif

int oa_notify_built(void)
{
    return ONEAXIS_HAVE_SYSTEMD ? 1 : 0;
}

#if ONEAXIS_HAVE_SYSTEMD
static void notify_send(oa_notify_t *n, const char *msg)
{
    if (sd_notify(0, msg) < 0) {
        n->failures++;
    }
}
#endif

void oa_notify_init(oa_notify_t *n)
{
    memset(n, 0, sizeof *n);
#if ONEAXIS_HAVE_SYSTEMD
    const char *sock = getenv("NOTIFY_SOCKET");
    n->active = sock != NULL && sock[0] != '\0';
    uint64_t usec = 0;
    if (n->active && sd_watchdog_enabled(0, &usec) > 0) {
        n->interval_us = usec / 2u;
    }
#endif
}

void oa_notify_loop(oa_notify_t *n, double now_s, uint64_t ticks, const char *status)
{
#if ONEAXIS_HAVE_SYSTEMD
    if (!n->active) {
        return;
    }
    if (!n->ready) {
        char msg[512];
        snprintf(msg, sizeof msg, "READY=1\nSTATUS=%s", status != NULL ? status : "running");
        notify_send(n, msg);
        n->ready = 1;
        n->last_ping_s = now_s;
        n->last_ticks = ticks;
        return;
    }
    if (n->interval_us > 0u && (now_s - n->last_ping_s) * 1e6 >= (double)n->interval_us && ticks != n->last_ticks) {
        notify_send(n, "WATCHDOG=1");
        n->watchdogs++;
        n->last_ping_s = now_s;
        n->last_ticks = ticks;
    }
#else
    (void)n;
    (void)now_s;
    (void)ticks;
    (void)status;
#endif
}

void oa_notify_stopping(oa_notify_t *n)
{
#if ONEAXIS_HAVE_SYSTEMD
    if (n->active) {
        notify_send(n, "STOPPING=1");
    }
#else
    (void)n;
#endif
}
