/*
 * oa_linux_uart.h - a serial port through termios: raw 8N1, a fixed baud rate, non-blocking.
 *
 * The GPS receiver's port. Read it when poll(2) says so; its bytes go to the core's UART
 * entry point. A USB adapter unplugged (or a pty whose other side closed) reads as EOF or
 * EIO: the port is closed, the loss is counted and named once on stderr, and it is re-opened
 * by path every reopen_interval_ms, so reception resumes when the device returns.
 */
#ifndef OA_LINUX_UART_H
#define OA_LINUX_UART_H

#include <stddef.h>
#include <stdint.h>

#include "oa_err.h"

typedef struct {
    uint32_t baud;               /* one of the standard rates 1200..921600 */
    uint32_t reopen_interval_ms; /* least time between re-open attempts of a vanished device */
    int quiet;                   /* 1: no state-change messages on stderr */
} oa_linux_uart_config_t;

typedef struct {
    uint32_t rx_bytes;
    uint32_t tx_bytes;
    uint32_t tx_failures;  /* bytes that could not be written (device absent or full) */
    uint32_t vanished;     /* times the open device went away */
    uint32_t reopens;      /* successful re-opens after it went away */
} oa_linux_uart_counters_t;

typedef struct {
    int fd; /* -1 while the device is absent */
    uint64_t next_reopen_ms;
    char path[128];
    char last_error[192];
    oa_linux_uart_config_t cfg;
    oa_linux_uart_counters_t count;
} oa_linux_uart_t;

/* Defaults: 4800 baud (NMEA 0183), re-open every 500 ms, messages on. */
void oa_linux_uart_default_config(oa_linux_uart_config_t *cfg);

/* Open path in raw mode at cfg->baud. OA_ERR_INVAL for an unsupported rate or a path that is
 * not a terminal; OA_ERR_IO if it cannot be opened (err names it). Either way the handle can
 * be passed to the other calls. */
oa_err_t oa_linux_uart_open(oa_linux_uart_t *uart, const char *path,
                            const oa_linux_uart_config_t *cfg, char *err, size_t errlen);

/* Read up to cap bytes without blocking: the count (0 if none), or OA_ERR_IO when the device
 * is absent or has just vanished (then re-opened by a later call when due). */
int oa_linux_uart_read(oa_linux_uart_t *uart, uint8_t *buf, size_t cap);

/* Write bytes (ctx is the oa_linux_uart_t; usable as oa_app_hal_t.gps_write). Bytes that
 * cannot be written are counted in tx_failures. */
void oa_linux_uart_write(void *ctx, const uint8_t *data, size_t len);

/* The descriptor for poll(2), or -1 while the device is absent. */
int oa_linux_uart_fd(const oa_linux_uart_t *uart);

/* termios speed constant for a rate, or 0 if unsupported (exposed for option checking). */
uint32_t oa_linux_uart_speed(uint32_t baud);

/* Close the port and stop re-opening it; counters stay readable. */
void oa_linux_uart_close(oa_linux_uart_t *uart);

#endif /* OA_LINUX_UART_H */
