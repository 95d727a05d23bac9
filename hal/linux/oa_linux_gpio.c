/*
 * oa_linux_gpio.c - libgpiod 1.6 lines (see oa_linux_gpio.h). The only file that includes
 * gpiod.h: a port to libgpiod 2.x replaces the bodies of the open/read/set calls.
 */
#include "oa_linux_gpio.h"

#include <errno.h>
#include <gpiod.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void oa_linux_gpio_default_config(oa_linux_gpio_config_t *cfg)
{
    cfg->consumer = "oneaxis";
    cfg->active_low = 0;
}

oa_err_t oa_linux_gpio_parse_spec(const char *spec, char *chip, size_t chiplen, unsigned *offset)
{
    if (spec == NULL || chip == NULL || chiplen == 0) {
        return OA_ERR_INVAL;
    }
    const char *colon = strrchr(spec, ':');
    if (colon == NULL || colon == spec || colon[1] == '\0' || (size_t)(colon - spec) >= chiplen) {
        return OA_ERR_SYNTAX;
    }
    char *end = NULL;
    errno = 0;
    unsigned long v = strtoul(colon + 1, &end, 10);
    if (errno != 0 || *end != '\0' || colon[1] < '0' || colon[1] > '9' || v > 1023u) {
        return OA_ERR_SYNTAX;
    }
    memcpy(chip, spec, (size_t)(colon - spec));
    chip[colon - spec] = '\0';
    *offset = (unsigned)v;
    return OA_OK;
}

/* Common part of both opens: parse, open the chip, get the line. */
static oa_err_t gpio_get_line(oa_linux_gpio_t *gpio, const char *spec,
                              const oa_linux_gpio_config_t *cfg, char *err, size_t errlen)
{
    memset(gpio, 0, sizeof *gpio);
    gpio->fd = -1;
    gpio->cfg = *cfg;
    snprintf(gpio->spec, sizeof gpio->spec, "%s", spec ? spec : "");
    char chip[64];
    unsigned offset = 0;
    if (oa_linux_gpio_parse_spec(spec, chip, sizeof chip, &offset) != OA_OK) {
        snprintf(err, errlen, "gpio: bad line '%s' (want CHIP:LINE, e.g. gpiochip0:17)", gpio->spec);
        return OA_ERR_SYNTAX;
    }
    gpio->chip = gpiod_chip_open_lookup(chip);
    if (gpio->chip == NULL) {
        snprintf(err, errlen, "gpio: no GPIO chip '%s' (%s)", chip, strerror(errno));
        return OA_ERR_IO;
    }
    gpio->line = gpiod_chip_get_line(gpio->chip, offset);
    if (gpio->line == NULL) {
        snprintf(err, errlen, "gpio: chip '%s' has no line %u (%s)", chip, offset, strerror(errno));
        gpiod_chip_close(gpio->chip);
        gpio->chip = NULL;
        return OA_ERR_IO;
    }
    return OA_OK;
}

static oa_err_t gpio_request_failed(oa_linux_gpio_t *gpio, const char *what, char *err, size_t errlen)
{
    snprintf(err, errlen, "gpio: cannot request %s as %s (%s)", gpio->spec, what, strerror(errno));
    gpiod_chip_close(gpio->chip);
    gpio->chip = NULL;
    gpio->line = NULL;
    return OA_ERR_IO;
}

oa_err_t oa_linux_gpio_open_pps(oa_linux_gpio_t *gpio, const char *spec,
                                const oa_linux_gpio_config_t *cfg, char *err, size_t errlen)
{
    oa_err_t rc = gpio_get_line(gpio, spec, cfg, err, errlen);
    if (rc != OA_OK) {
        return rc;
    }
    int flags = cfg->active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
    if (gpiod_line_request_rising_edge_events_flags(gpio->line, cfg->consumer, flags) != 0) {
        return gpio_request_failed(gpio, "a rising-edge input", err, errlen);
    }
    gpio->fd = gpiod_line_event_get_fd(gpio->line);
    return OA_OK;
}

oa_err_t oa_linux_gpio_open_led(oa_linux_gpio_t *gpio, const char *spec,
                                const oa_linux_gpio_config_t *cfg, char *err, size_t errlen)
{
    oa_err_t rc = gpio_get_line(gpio, spec, cfg, err, errlen);
    if (rc != OA_OK) {
        return rc;
    }
    int flags = cfg->active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
    if (gpiod_line_request_output_flags(gpio->line, cfg->consumer, flags, 0) != 0) {
        return gpio_request_failed(gpio, "an output", err, errlen);
    }
    return OA_OK;
}

int oa_linux_gpio_fd(const oa_linux_gpio_t *gpio)
{
    return gpio->fd;
}

int oa_linux_gpio_read_edge(oa_linux_gpio_t *gpio, uint64_t *ts_ns)
{
    /* Bounded: events of another type are skipped, at most a few per call. */
    for (int i = 0; i < 8 && gpio->fd >= 0; i++) {
        struct pollfd pfd = {.fd = gpio->fd, .events = POLLIN, .revents = 0};
        if (poll(&pfd, 1, 0) <= 0 || !(pfd.revents & POLLIN)) {
            return 0;
        }
        struct gpiod_line_event ev;
        if (gpiod_line_event_read_fd(gpio->fd, &ev) != 0) {
            gpio->count.read_failures++;
            return OA_ERR_IO;
        }
        if (ev.event_type != GPIOD_LINE_EVENT_RISING_EDGE) {
            gpio->count.other_events++;
            continue;
        }
        gpio->count.rising_edges++;
        *ts_ns = (uint64_t)ev.ts.tv_sec * 1000000000u + (uint64_t)ev.ts.tv_nsec;
        return 1;
    }
    return 0;
}

void oa_linux_gpio_set(void *ctx, int on)
{
    oa_linux_gpio_t *gpio = ctx;
    if (gpio->line == NULL || gpio->fd >= 0) {
        gpio->count.set_failures++;
        return;
    }
    if (gpiod_line_set_value(gpio->line, on ? 1 : 0) != 0) {
        gpio->count.set_failures++;
        return;
    }
    gpio->led_state = on ? 1 : 0;
}

void oa_linux_gpio_close(oa_linux_gpio_t *gpio)
{
    if (gpio->line != NULL) {
        gpiod_line_release(gpio->line);
    }
    if (gpio->chip != NULL) {
        gpiod_chip_close(gpio->chip);
    }
    gpio->line = NULL;
    gpio->chip = NULL;
    gpio->fd = -1;
}
