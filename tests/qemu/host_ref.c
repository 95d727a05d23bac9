/*
 * host_ref.c - the host side of the QEMU comparison at full precision: runs firmware/oa_app
 * over a oneaxis log (docs/log-format.md v1: A, N and U records; others skipped) exactly as
 * `oneaxis replay` does (default configuration, the log's gps_latency_ms, oa_app_start,
 * each record into its entry point, poll to idle after each), and writes after every sample
 * the solution as the HIL image acknowledges it on USART3:
 *   <index> <tick> <speed> <distance> <bias> <bias_rate> <speed_sigma> <distance_sigma> <status>
 * (Q32 values as 16 hex digits), plus the serial output bytes.
 * Usage: host_ref LOG SOLUTIONS_OUT SERIAL_OUT
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "oa_app.h"

static void write_out(void *ctx, const uint8_t *data, size_t len)
{
    fwrite(data, 1, len, (FILE *)ctx);
}

static void poll_idle(oa_app_t *app)
{
    for (int i = 0; i < 100000 && oa_app_poll(app) > 0u; i++) {
    }
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: host_ref LOG SOLUTIONS_OUT SERIAL_OUT\n");
        return 2;
    }
    FILE *in = fopen(argv[1], "r");
    FILE *sol_out = fopen(argv[2], "w");
    FILE *serial = fopen(argv[3], "wb");
    if (in == NULL || sol_out == NULL || serial == NULL) {
        perror("host_ref");
        return 1;
    }
    static oa_app_t app;
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.hal.ctx = serial;
    cfg.hal.serial_write = write_out;
    char line[1024];
    unsigned long lineno = 0;
    int started = 0;
    uint32_t samples = 0;
    unsigned long nmea_lines = 0;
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
        if (!started && type[1] == 'M') {
            if (strncmp(fields, "gps_latency_ms ", 15) == 0) {
                cfg.align.latency_ms = (uint32_t)strtoul(fields + 15, NULL, 10); /* as oneaxis replay */
            }
            continue;
        }
        if (!started && (type[1] == 'A' || type[1] == 'N' || type[1] == 'U')) {
            if (oa_app_init(&app, &cfg) != OA_OK) {
                fprintf(stderr, "host_ref: oa_app_init refused the configuration\n");
                return 1;
            }
            oa_app_start(&app);
            started = 1;
        }
        if (type[1] == 'A') {
            char *end = NULL;
            unsigned long index = strtoul(fields, &end, 10);
            unsigned long code = strtoul(end, NULL, 10);
            oa_app_isr_adc(&app, (uint16_t)code, (uint32_t)index);
            poll_idle(&app);
            const oa_solution_t *s = oa_app_solution(&app);
            fprintf(sol_out, "%" PRIu32 " %" PRIu32, samples, s->tick);
            const oa_q32_t v[] = {s->speed_mps, s->distance_m, s->bias_mps2,
                                  s->bias_rate_mps3, s->speed_sigma_mps, s->distance_sigma_m};
            for (size_t i = 0; i < sizeof(v) / sizeof(v[0]); i++) {
                fprintf(sol_out, " %016" PRIx64, (uint64_t)v[i]);
            }
            fprintf(sol_out, " %" PRIu32 "\n", s->status);
            samples++;
        } else if (type[1] == 'N') {
            for (char *c = fields; *c != '\0'; c++) {
                oa_app_isr_uart_rx(&app, (uint8_t)*c);
            }
            oa_app_isr_uart_rx(&app, '\r');
            oa_app_isr_uart_rx(&app, '\n');
            poll_idle(&app);
            nmea_lines++;
        } else if (type[1] == 'U') {
            for (char *c = fields; c[0] != '\0' && c[1] != '\0'; c += 2) {
                char pair[3] = {c[0], c[1], '\0'};
                oa_app_isr_uart_rx(&app, (uint8_t)strtoul(pair, NULL, 16));
            }
            poll_idle(&app);
        }
        /* T, R, M, G: evaluation data, never fed to the core */
    }
    fclose(in);
    fclose(sol_out);
    fclose(serial);
    const oa_app_counters_t *c = oa_app_counters(&app);
    printf("host_ref: %u samples, %lu NMEA lines, %u epochs, overruns uart=%u adc=%u\n", (unsigned)samples, nmea_lines,
           (unsigned)c->epochs, (unsigned)c->uart_overruns, (unsigned)c->adc_overruns);
    return (c->uart_overruns | c->adc_overruns) != 0 ? 1 : 0;
}
