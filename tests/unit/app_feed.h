/*
 * app_feed.h - test helpers shared by the oa_app unit tests: bytes into the GPS UART entry
 * point and a poll until idle, as a board's interrupt and main loop would; a sentence body
 * gets its '$', checksum and CR LF here.
 */
#ifndef APP_FEED_H
#define APP_FEED_H

#include <stdint.h>
#include <stdio.h>

#include "oa_app.h"

static void app_feed_text(oa_app_t *app, const char *text)
{
    for (const char *p = text; *p != '\0'; p++) {
        oa_app_isr_uart_rx(app, (uint8_t)*p);
    }
    while (oa_app_poll(app) != 0u) {
    }
}

/* "$" body "*hh\r\n", then fed. */
static void app_feed_sentence(oa_app_t *app, const char *body)
{
    uint8_t sum = 0;
    for (const char *p = body; *p != '\0'; p++) {
        sum ^= (uint8_t)*p;
    }
    char line[128];
    snprintf(line, sizeof line, "$%s*%02X\r\n", body, sum);
    app_feed_text(app, line);
}

#endif /* APP_FEED_H */
