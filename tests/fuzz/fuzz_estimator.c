/*
 * fuzz_estimator.c - libFuzzer target over the estimator and navigation (oa_nav through
 * oa_app): arbitrary sequences of ADC samples and GPS epochs, as the board would see them.
 *
 * The input is a program of 4-byte steps [op, a, b, c]:
 *   op & 3 == 0, 1: an ADC sample, code = a | b << 8 (any 16-bit code: rails, noise), the
 *                   index advanced by 1, or by c & 7 (0 = a duplicate, >1 = a gap) when op & 4;
 *   op & 3 == 2:    a GPS epoch: GGA + RMC + PGRMV with valid checksums, the UTC second
 *                   advanced by c & 3 (0 repeats it, so it is stale), speed (a | b << 8) as
 *                   signed cm/s over +-327 m/s east/north, fix valid unless op & 8;
 *   op & 3 == 3:    up to 8 raw UART bytes (a, b, c repeated), a PPS edge when op & 4.
 * The first byte picks the strategy. After every step the main loop is polled until idle.
 * Asserted besides ASan/UBSan: the output invariants of fuzz_outputs.h, among them the
 * bound |gps_speed_mps| <= 327.67 * sqrt(2) m/s (the largest speed a step can spell) and
 * one solution per processed sample.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_outputs.h"
#include "oa_app.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void feed(oa_app_t *app, const char *body)
{
    uint8_t sum = 0;
    for (const char *p = body; *p; p++) {
        sum ^= (uint8_t)*p;
    }
    char line[128];
    int n = snprintf(line, sizeof line, "$%s*%02X\r\n", body, sum);
    FUZZ_CHECK(n > 0 && (size_t)n < sizeof line);
    for (int i = 0; i < n; i++) {
        oa_app_isr_uart_rx(app, (uint8_t)line[i]);
    }
}

static void drain(oa_app_t *app)
{
    for (int i = 0; i < 10000 && oa_app_poll(app) != 0u; i++) {
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0) {
        return 0;
    }
    static oa_app_t app;
    fuzz_outputs_t out;
    fuzz_app_init(&app, &out, data[0]);
    /* 327.67 m/s on each axis: the horizontal speed is at most 463.4 m/s */
    out.gps_speed_max_mps = (oa_q32_t)464 << 32;
    uint32_t index = 0, utc_s = 3 * 3600;
    for (size_t i = 1; i + 4 <= size; i += 4) {
        const uint8_t op = data[i], a = data[i + 1], b = data[i + 2], c = data[i + 3];
        const int16_t cms = (int16_t)(uint16_t)(a | (uint16_t)(b << 8));
        char body[100];
        switch (op & 3u) {
        case 0:
        case 1:
            index += (op & 4u) ? (uint32_t)(c & 7u) : 1u;
            oa_app_isr_adc(&app, (uint16_t)(a | (uint16_t)(b << 8)), index);
            break;
        case 2: {
            utc_s = (utc_s + (c & 3u)) % 86400u;
            const unsigned hh = utc_s / 3600u, mm = utc_s / 60u % 60u, ss = utc_s % 60u;
            const int valid = (op & 8u) == 0u;
            const double east = cms / 100.0, north = (op & 16u) ? -cms / 100.0 : cms / 200.0;
            snprintf(body, sizeof body, "GPGGA,%02u%02u%02u,2259.8008,N,12013.1000,E,%d,08,1.1,39.7,M,18.3,M,,",
                     hh, mm, ss, valid);
            feed(&app, body);
            snprintf(body, sizeof body, "GPRMC,%02u%02u%02u,%c,2259.8008,N,12013.1000,E,%05.1f,274.9,140502,003.1,W",
                     hh, mm, ss, valid ? 'A' : 'V', (cms < 0 ? -cms : cms) / 100.0 * 1.943844);
            feed(&app, body);
            snprintf(body, sizeof body, "PGRMV,%.2f,%.2f,0.0", east, north);
            feed(&app, body);
            break;
        }
        default:
            for (unsigned k = 0; k < (c & 7u) + 1u; k++) {
                oa_app_isr_uart_rx(&app, k % 2u ? a : b);
            }
            if (op & 4u) {
                oa_app_isr_pps(&app);
            }
            break;
        }
        drain(&app);
    }
    oa_app_flush(&app);
    drain(&app);
    FUZZ_CHECK(out.solutions == oa_app_counters(&app)->samples);
    return 0;
}
