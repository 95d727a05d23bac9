/*
 * oa_linux_timer.c - periodic timerfd (see oa_linux_timer.h).
 */
#include "oa_linux_timer.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include "oa_config.h"

void oa_linux_timer_default_config(oa_linux_timer_config_t *cfg)
{
    cfg->rate_hz = OA_SAMPLE_RATE_HZ;
}

oa_err_t oa_linux_timer_open(oa_linux_timer_t *timer, const oa_linux_timer_config_t *cfg,
                             char *err, size_t errlen)
{
    memset(timer, 0, sizeof *timer);
    timer->fd = -1;
    timer->cfg = *cfg;
    if (cfg->rate_hz < 1 || cfg->rate_hz > 1000) {
        snprintf(err, errlen, "timer: rate %u Hz out of range 1..1000", (unsigned)cfg->rate_hz);
        return OA_ERR_INVAL;
    }
    timer->period_ns = 1000000000u / cfg->rate_hz;
    timer->fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (timer->fd < 0) {
        snprintf(err, errlen, "timer: timerfd_create failed (%s)", strerror(errno));
        return OA_ERR_IO;
    }
    struct itimerspec its;
    memset(&its, 0, sizeof its);
    its.it_interval.tv_nsec = (long)(timer->period_ns % 1000000000u);
    its.it_interval.tv_sec = (time_t)(timer->period_ns / 1000000000u);
    its.it_value = its.it_interval;
    if (timerfd_settime(timer->fd, 0, &its, NULL) != 0) {
        snprintf(err, errlen, "timer: timerfd_settime failed (%s)", strerror(errno));
        close(timer->fd);
        timer->fd = -1;
        return OA_ERR_IO;
    }
    return OA_OK;
}

int oa_linux_timer_fd(const oa_linux_timer_t *timer)
{
    return timer->fd;
}

uint64_t oa_linux_timer_read(oa_linux_timer_t *timer)
{
    uint64_t expirations = 0;
    ssize_t n = read(timer->fd, &expirations, sizeof expirations);
    if (n != (ssize_t)sizeof expirations) {
        return 0;
    }
    timer->ticks += expirations;
    if (expirations > 1) {
        timer->missed += expirations - 1;
    }
    return expirations;
}

void oa_linux_timer_close(oa_linux_timer_t *timer)
{
    if (timer->fd >= 0) {
        close(timer->fd);
    }
    timer->fd = -1;
}
