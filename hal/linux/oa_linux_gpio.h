/*
 * oa_linux_gpio.h - GPIO lines through the character device (libgpiod, 1.6 API).
 *
 * Two uses: the GPS receiver's PPS output as an input line with rising-edge events (the
 * kernel timestamps each edge, CLOCK_MONOTONIC, so the epoch mark does not depend on when
 * the loop gets to it), and the status LED as an output line. libgpiod types stay inside
 * oa_linux_gpio.c, so moving to the 2.x API touches that file only.
 *
 * A line is named "CHIP:LINE": CHIP is anything gpiod_chip_open_lookup takes (gpiochip0,
 * /dev/gpiochip0, 0, or the chip's label), LINE its offset.
 */
#ifndef OA_LINUX_GPIO_H
#define OA_LINUX_GPIO_H

#include <stddef.h>
#include <stdint.h>

#include "oa_err.h"

struct gpiod_chip;
struct gpiod_line;

typedef struct {
    const char *consumer; /* the name the kernel shows as the line's user */
    int active_low;       /* 1: the line is inverted (LED to VCC, open-drain PPS) */
} oa_linux_gpio_config_t;

typedef struct {
    uint32_t rising_edges;  /* edges read (each one an epoch mark) */
    uint32_t other_events;  /* events of another type (counted, ignored) */
    uint32_t read_failures; /* event reads that failed */
    uint32_t set_failures;  /* LED writes that failed */
} oa_linux_gpio_counters_t;

/* Caller-owned handle for one requested line. */
typedef struct {
    struct gpiod_chip *chip;
    struct gpiod_line *line;
    int fd;        /* the event descriptor of an input line; -1 for an output */
    int led_state; /* last value written to an output line */
    char spec[96];
    oa_linux_gpio_config_t cfg;
    oa_linux_gpio_counters_t count;
} oa_linux_gpio_t;

/* Defaults: consumer "oneaxis", active high. */
void oa_linux_gpio_default_config(oa_linux_gpio_config_t *cfg);

/* Split "CHIP:LINE" into chip (NUL-terminated, at most chiplen-1 characters) and offset.
 * OA_ERR_SYNTAX when the form or the number is bad. */
oa_err_t oa_linux_gpio_parse_spec(const char *spec, char *chip, size_t chiplen, unsigned *offset);

/* Request spec as an input with rising-edge events (the PPS). OA_ERR_SYNTAX for a bad spec,
 * OA_ERR_IO when the chip or line cannot be had (err names it). */
oa_err_t oa_linux_gpio_open_pps(oa_linux_gpio_t *gpio, const char *spec,
                                const oa_linux_gpio_config_t *cfg, char *err, size_t errlen);

/* Request spec as an output, initially off (the LED). Errors as oa_linux_gpio_open_pps. */
oa_err_t oa_linux_gpio_open_led(oa_linux_gpio_t *gpio, const char *spec,
                                const oa_linux_gpio_config_t *cfg, char *err, size_t errlen);

/* The descriptor to poll(2) for POLLIN (PPS edges), or -1. */
int oa_linux_gpio_fd(const oa_linux_gpio_t *gpio);

/* Take one pending edge without blocking: 1 and its kernel timestamp (CLOCK_MONOTONIC, ns)
 * in *ts_ns, 0 when none is pending, OA_ERR_IO on a failed read (counted). */
int oa_linux_gpio_read_edge(oa_linux_gpio_t *gpio, uint64_t *ts_ns);

/* Set the LED (ctx is the oa_linux_gpio_t; usable as oa_app_hal_t.set_led). */
void oa_linux_gpio_set(void *ctx, int on);

/* Release the line and close the chip. */
void oa_linux_gpio_close(oa_linux_gpio_t *gpio);

#endif /* OA_LINUX_GPIO_H */
