/*
 * app_feed.h - test helpers shared by the oa_app unit tests: bytes into the GPS UART entry
 * point and a poll until idle, as a board's interrupt and main loop would; a sentence body
 * gets its '$', checksum and CR LF here; a Garmin GGA + PGRMV second.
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

/* One GPS second from a Garmin receiver: GGA (fix, altitude in m) then PGRMV (east, north,
 * up in m/s), the pair the app closes an epoch on. */
static inline void app_feed_garmin_epoch(oa_app_t *app, uint32_t second, double east_mps, double north_mps, double up_mps,
                                         double altitude_m)
{
    char body[112];
    snprintf(body, sizeof body, "GPGGA,%02u%02u%02u,2259.000,N,12013.000,E,1,08,0.9,%.1f,M,18.0,M,,",
             (unsigned)((second / 3600u) % 24u), (unsigned)((second / 60u) % 60u), (unsigned)(second % 60u),
             altitude_m);
    app_feed_sentence(app, body);
    snprintf(body, sizeof body, "PGRMV,%.2f,%.2f,%.2f", east_mps, north_mps, up_mps);
    app_feed_sentence(app, body);
}

#endif /* APP_FEED_H */
