/*
 * host_ref.c - the host side of the QEMU comparison: runs the same app as the image over
 * a oneaxis log (docs/log-format.md v1: A, N and U records; others skipped) and writes the
 * serial output bytes, as `oneaxis replay LOG --nmea-out FILE` does.
 *
 * Order of calls, as on the board in lockstep: each N line's bytes + CR LF (or a U
 * record's raw bytes) into oa_app_isr_uart_rx, each A sample into oa_app_isr_adc with its
 * index; poll to idle after each record.
 * Usage: host_ref LOG OUT
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "oa_app.h"
#ifdef ONEAXIS_STAND_IN_APP
#include "oa_app_stand_in.h"
#endif

static void write_out(void *ctx, const uint8_t *data, size_t len)
{
    fwrite(data, 1, len, (FILE *)ctx);
}

static void poll_idle(oa_app_t *app)
{
    while (oa_app_poll(app) > 0) {
    }
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: host_ref EVENTS OUT\n");
        return 2;
    }
    FILE *in = fopen(argv[1], "r");
    FILE *out = fopen(argv[2], "wb");
    if (in == NULL || out == NULL) {
        perror("host_ref");
        return 1;
    }
    static oa_app_t app;
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.hal.ctx = out;
    cfg.hal.serial_write = write_out;
    if (oa_app_init(&app, &cfg) != OA_OK) {
        fprintf(stderr, "host_ref: oa_app_init failed\n");
        return 1;
    }
    oa_app_start(&app);
    char line[1024];
    uint32_t samples = 0;
    unsigned long lines = 0;
    unsigned long lineno = 0;
    while (fgets(line, sizeof(line), in) != NULL) {
        lineno++;
        size_t len = strcspn(line, "\r\n");
        line[len] = '\0';
        if (len == 0 || line[0] == '#') {
            continue;
        }
        char *type = strchr(line, ' ');
        if (type == NULL || type[1] == '\0' || type[2] != ' ') {
            fprintf(stderr, "host_ref: %s:%lu: not a log record: %s\n", argv[1], lineno, line);
            return 1;
        }
        char *fields = type + 3;
        if (type[1] == 'A') {
            char *end = NULL;
            unsigned long index = strtoul(fields, &end, 10);
            unsigned long code = strtoul(end, NULL, 10);
            oa_app_isr_adc(&app, (uint16_t)code, (uint32_t)index);
            samples++;
        } else if (type[1] == 'N') {
            for (char *c = fields; *c != '\0'; c++) {
                oa_app_isr_uart_rx(&app, (uint8_t)*c);
            }
            oa_app_isr_uart_rx(&app, '\r');
            oa_app_isr_uart_rx(&app, '\n');
            lines++;
        } else if (type[1] == 'U') {
            for (char *c = fields; c[0] != '\0' && c[1] != '\0'; c += 2) {
                char pair[3] = {c[0], c[1], '\0'};
                oa_app_isr_uart_rx(&app, (uint8_t)strtoul(pair, NULL, 16));
            }
        } else {
            continue; /* T, R, M, G: evaluation data, never fed to the core */
        }
        poll_idle(&app);
    }
    fclose(in);
    fclose(out);
    printf("host_ref: %u samples, %lu NMEA lines\n", (unsigned)samples, lines);
#ifdef ONEAXIS_STAND_IN_APP
    printf("host_ref: overruns uart=%u adc=%u\n", (unsigned)app.uart_overruns, (unsigned)app.adc_overruns);
    return (app.uart_overruns | app.adc_overruns) != 0 ? 1 : 0;
#else
    return 0;
#endif
}
