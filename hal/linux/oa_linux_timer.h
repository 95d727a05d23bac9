/*
 * oa_linux_timer.h - the sample clock: a periodic timerfd on CLOCK_MONOTONIC.
 *
 * Stands in for the board's timer interrupt that starts each ADC conversion. The loop
 * polls the descriptor; each read says how many periods elapsed, so a loop that was late
 * (a slow disk under --record, a stopped process) knows how many ticks it missed, and they
 * are counted rather than silently merged.
 */
#ifndef OA_LINUX_TIMER_H
#define OA_LINUX_TIMER_H

#include <stddef.h>
#include <stdint.h>

#include "oa_err.h"

typedef struct {
    uint32_t rate_hz; /* ticks per second, 1..1000 (the core samples at OA_SAMPLE_RATE_HZ) */
} oa_linux_timer_config_t;

typedef struct {
    int fd;
    uint32_t period_ns;
    uint64_t ticks;  /* periods elapsed since open */
    uint64_t missed; /* periods that elapsed beyond the first between two reads */
    oa_linux_timer_config_t cfg;
} oa_linux_timer_t;

/* Default: OA_SAMPLE_RATE_HZ (10 Hz). */
void oa_linux_timer_default_config(oa_linux_timer_config_t *cfg);

/* Create and arm the timer (first tick one period from now). OA_ERR_INVAL for a rate out
 * of range, OA_ERR_IO if the kernel refuses (err says why). */
oa_err_t oa_linux_timer_open(oa_linux_timer_t *timer, const oa_linux_timer_config_t *cfg,
                             char *err, size_t errlen);

/* The descriptor for poll(2). */
int oa_linux_timer_fd(const oa_linux_timer_t *timer);

/* Periods elapsed since the last read, without blocking (0 if none yet). */
uint64_t oa_linux_timer_read(oa_linux_timer_t *timer);

/* Disarm and close the timer; ticks and missed stay readable. */
void oa_linux_timer_close(oa_linux_timer_t *timer);

#endif /* OA_LINUX_TIMER_H */
