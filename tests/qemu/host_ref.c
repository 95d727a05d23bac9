/*
 * host_ref.c - the host side of the QEMU comparison: runs the same app as the image over
 * an event file (gen_scenario.py) and writes the serial output bytes, as
 * `oneaxis replay LOG --nmea-out FILE` will once it lands.
 *
 * Order of calls, as on the board in lockstep: each NMEA sentence's bytes into
 * oa_app_isr_uart_rx (then poll to idle), each sample into oa_app_isr_adc with its index
 * (then poll to idle).
 * Usage: host_ref EVENTS OUT
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "oa_app.h"
#include "oa_app_stand_in.h"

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
    char line[256];
    uint32_t index = 0;
    unsigned long lines = 0;
    while (fgets(line, sizeof(line), in) != NULL) {
        size_t len = strcspn(line, "\r\n");
        line[len] = '\0';
        if (line[0] == 'A' && line[1] == ' ') {
            oa_app_isr_adc(&app, (uint16_t)strtoul(line + 2, NULL, 10), index++);
            poll_idle(&app);
        } else if (line[0] == 'N' && line[1] == ' ') {
            for (size_t i = 2; i < len; i++) {
                oa_app_isr_uart_rx(&app, (uint8_t)line[i]);
            }
            oa_app_isr_uart_rx(&app, '\r');
            oa_app_isr_uart_rx(&app, '\n');
            poll_idle(&app);
            lines++;
        } else if (len > 0) {
            fprintf(stderr, "host_ref: bad event line: %s\n", line);
            return 1;
        }
    }
    fclose(in);
    fclose(out);
    printf("host_ref: %u samples, %lu NMEA lines, overruns uart=%u adc=%u\n", (unsigned)index, lines,
           (unsigned)app.uart_overruns, (unsigned)app.adc_overruns);
    return (app.uart_overruns | app.adc_overruns) != 0 ? 1 : 0;
}
