/*
 * oa_linux_uart.c - termios serial port (see oa_linux_uart.h).
 */
#include "oa_linux_uart.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

static uint64_t uart_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u;
}

static void uart_say(oa_linux_uart_t *uart, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(uart->last_error, sizeof uart->last_error, fmt, ap);
    va_end(ap);
    if (!uart->cfg.quiet) {
        (void)fprintf(stderr, "oneaxis: %s\n", uart->last_error);
    }
}

void oa_linux_uart_default_config(oa_linux_uart_config_t *cfg)
{
    cfg->baud = 4800;
    cfg->reopen_interval_ms = 500;
    cfg->quiet = 0;
}

uint32_t oa_linux_uart_speed(uint32_t baud)
{
    static const struct {
        uint32_t baud;
        speed_t speed;
    } rates[] = {
        {1200, B1200},     {2400, B2400},     {4800, B4800},     {9600, B9600},
        {19200, B19200},   {38400, B38400},   {57600, B57600},   {115200, B115200},
        {230400, B230400}, {460800, B460800}, {921600, B921600},
    };
    for (size_t i = 0; i < sizeof rates / sizeof rates[0]; i++) {
        if (rates[i].baud == baud) {
            return (uint32_t)rates[i].speed;
        }
    }
    return 0;
}

/* Open and configure; on failure fd stays -1 and msg says why. */
static oa_err_t uart_dev_open(oa_linux_uart_t *uart, char *msg, size_t msglen)
{
    int fd = open(uart->path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        snprintf(msg, msglen, "uart: cannot open %s (%s)", uart->path, strerror(errno));
        return OA_ERR_IO;
    }
    struct termios tio;
    if (tcgetattr(fd, &tio) != 0) {
        snprintf(msg, msglen, "uart: %s is not a serial port (%s)", uart->path, strerror(errno));
        close(fd);
        return OA_ERR_INVAL;
    }
    cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cflag &= (tcflag_t)~(CSTOPB | PARENB | CRTSCTS);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    speed_t speed = (speed_t)oa_linux_uart_speed(uart->cfg.baud);
    if (cfsetispeed(&tio, speed) != 0 || cfsetospeed(&tio, speed) != 0 ||
        tcsetattr(fd, TCSANOW, &tio) != 0) {
        snprintf(msg, msglen, "uart: cannot set %s to %u baud raw (%s)", uart->path,
                 (unsigned)uart->cfg.baud, strerror(errno));
        close(fd);
        return OA_ERR_IO;
    }
    (void)tcflush(fd, TCIFLUSH);
    uart->fd = fd;
    return OA_OK;
}

oa_err_t oa_linux_uart_open(oa_linux_uart_t *uart, const char *path,
                            const oa_linux_uart_config_t *cfg, char *err, size_t errlen)
{
    memset(uart, 0, sizeof *uart);
    uart->fd = -1;
    uart->cfg = *cfg;
    char msg[sizeof uart->last_error];
    msg[0] = '\0';
    oa_err_t rc;
    if (path == NULL || path[0] == '\0' || strlen(path) >= sizeof uart->path) {
        snprintf(msg, sizeof msg, "uart: bad device path '%s'", path ? path : "");
        rc = OA_ERR_INVAL;
    } else if (oa_linux_uart_speed(cfg->baud) == 0) {
        memcpy(uart->path, path, strlen(path) + 1);
        snprintf(msg, sizeof msg, "uart: %s: unsupported baud rate %u (1200..921600, standard rates)",
                 path, (unsigned)cfg->baud);
        rc = OA_ERR_INVAL;
    } else {
        memcpy(uart->path, path, strlen(path) + 1);
        rc = uart_dev_open(uart, msg, sizeof msg);
        uart->next_reopen_ms = uart_now_ms() + uart->cfg.reopen_interval_ms;
    }
    memcpy(uart->last_error, msg, sizeof msg);
    if (err != NULL && errlen > 0) {
        snprintf(err, errlen, "%s", msg);
    }
    return rc;
}

static void uart_lost(oa_linux_uart_t *uart, const char *why)
{
    close(uart->fd);
    uart->fd = -1;
    uart->count.vanished++;
    uart->next_reopen_ms = uart_now_ms() + uart->cfg.reopen_interval_ms;
    uart_say(uart, "uart: %s vanished (%s); retrying every %u ms", uart->path, why,
             (unsigned)uart->cfg.reopen_interval_ms);
}

static void uart_try_reopen(oa_linux_uart_t *uart)
{
    uint64_t now = uart_now_ms();
    if (uart->path[0] == '\0' || now < uart->next_reopen_ms) {
        return;
    }
    uart->next_reopen_ms = now + uart->cfg.reopen_interval_ms;
    char msg[sizeof uart->last_error];
    if (uart_dev_open(uart, msg, sizeof msg) == OA_OK) {
        uart->count.reopens++;
        uart_say(uart, "uart: %s is back (re-open %u)", uart->path, (unsigned)uart->count.reopens);
    }
}

int oa_linux_uart_read(oa_linux_uart_t *uart, uint8_t *buf, size_t cap)
{
    if (uart->fd < 0) {
        uart_try_reopen(uart);
        if (uart->fd < 0) {
            return OA_ERR_IO;
        }
    }
    for (int tries = 0;; tries++) {
        ssize_t n = read(uart->fd, buf, cap);
        if (n > 0) {
            uart->count.rx_bytes += (uint32_t)n;
            return (int)n;
        }
        if (n < 0 && errno == EINTR && tries < 8) {
            continue;
        }
        if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
            return 0;
        }
        if (n == 0) {
            /* With VMIN = VTIME = 0 an empty read is "no data"; only poll tells a hang-up. */
            struct pollfd pfd = {.fd = uart->fd, .events = POLLIN, .revents = 0};
            if (poll(&pfd, 1, 0) <= 0 || !(pfd.revents & (POLLHUP | POLLERR | POLLNVAL))) {
                return 0;
            }
        }
        /* A hang-up, or EIO/ENXIO/ENODEV: the adapter was unplugged, the pty master closed. */
        uart_lost(uart, n == 0 ? "hang-up" : strerror(errno));
        return OA_ERR_IO;
    }
}

void oa_linux_uart_write(void *ctx, const uint8_t *data, size_t len)
{
    oa_linux_uart_t *uart = ctx;
    size_t done = 0;
    /* Bounded: the GPS set-up sentences are short; a port that takes nothing for a few
     * tries is counted, not waited for. */
    for (int tries = 0; uart->fd >= 0 && done < len && tries < 8; tries++) {
        ssize_t n = write(uart->fd, data + done, len - done);
        if (n > 0) {
            done += (size_t)n;
            continue;
        }
        if (n < 0 && errno == EAGAIN) {
            struct pollfd pfd = {.fd = uart->fd, .events = POLLOUT, .revents = 0};
            (void)poll(&pfd, 1, 10);
            continue;
        }
        if (n < 0 && errno == EINTR) {
            continue;
        }
        break;
    }
    uart->count.tx_bytes += (uint32_t)done;
    uart->count.tx_failures += (uint32_t)(len - done);
}

int oa_linux_uart_fd(const oa_linux_uart_t *uart)
{
    return uart->fd;
}

void oa_linux_uart_close(oa_linux_uart_t *uart)
{
    if (uart->fd >= 0) {
        close(uart->fd);
    }
    uart->fd = -1;
    uart->path[0] = '\0';
}
