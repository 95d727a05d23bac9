/*
 * fuzz_log.c - libFuzzer target over the replay log reader (hal/replay/oa_replay_log) and
 * the virtual clock (oa_replay_run) driving the whole core (oa_app) as `oneaxis replay` does.
 *
 * The first byte picks the mode: bit 0 lenient, bit 1 prepend the '#oneaxis-log 1' header
 * (so most inputs get past it), bits 2..4 the navigation strategy. Checked besides ASan/UBSan:
 *   - the reader: every record it hands out has a line number that rises, a time stamp that
 *     never decreases, N text of 1..160 printable characters, U 1..256 bytes, A and G an
 *     index; strict mode ends in an error with a "FILE:LINE: " message or at the end, lenient
 *     mode never errors except on the header, and its counters add up to what it skipped;
 *   - the core: the output invariants of fuzz_outputs.h on every solution, sentence, frame.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_outputs.h"
#include "oa_app.h"
#include "oa_replay.h"
#include "oa_replay_log.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct {
    oa_app_t *app;
    uint32_t last_line;
    uint64_t last_t_us;
    uint32_t records;
} fuzz_log_ctx_t;

static void sink_adc(void *ctx, uint16_t code, uint32_t index)
{
    oa_app_isr_adc(((fuzz_log_ctx_t *)ctx)->app, code, index);
}

static void sink_uart(void *ctx, uint8_t byte)
{
    oa_app_isr_uart_rx(((fuzz_log_ctx_t *)ctx)->app, byte);
}

static void sink_pps(void *ctx)
{
    oa_app_isr_pps(((fuzz_log_ctx_t *)ctx)->app);
}

static uint32_t sink_poll(void *ctx)
{
    return oa_app_poll(((fuzz_log_ctx_t *)ctx)->app);
}

static void sink_observe(void *vctx, const oa_replay_rec_t *rec)
{
    fuzz_log_ctx_t *c = vctx;
    FUZZ_CHECK(rec->line > c->last_line);
    FUZZ_CHECK(rec->t_us >= c->last_t_us);
    c->last_line = rec->line;
    c->last_t_us = rec->t_us;
    c->records++;
    switch (rec->type) {
    case OA_REC_NMEA:
        FUZZ_CHECK(rec->text_len >= 1u && rec->text_len <= OA_REPLAY_NMEA_MAX);
        for (size_t i = 0; i < rec->text_len; i++) {
            FUZZ_CHECK(rec->text[i] >= 0x20 && rec->text[i] <= 0x7E);
        }
        break;
    case OA_REC_UART:
        FUZZ_CHECK(rec->nbytes >= 1u && rec->nbytes <= OA_REPLAY_UART_MAX);
        break;
    case OA_REC_GYRO:
        FUZZ_CHECK(rec->nbytes == OA_REPLAY_GYRO_BYTES);
        break;
    case OA_REC_ADC:
    case OA_REC_TRUTH:
    case OA_REC_REF:
    case OA_REC_META:
    case OA_REC_PPS:
        break;
    default:
        FUZZ_CHECK(0);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0) {
        return 0;
    }
    static const char header[] = "#oneaxis-log 1\n";
    const int lenient = data[0] & 1u;
    const size_t hlen = (data[0] & 2u) ? sizeof header - 1 : 0;
    char *text = malloc(hlen + size);
    FUZZ_CHECK(text != NULL);
    memcpy(text, header, hlen);
    memcpy(text + hlen, data + 1, size - 1);

    static oa_app_t app;
    fuzz_outputs_t out;
    fuzz_app_init(&app, &out, (uint8_t)(data[0] >> 2));
    out.gps_speed_max_mps = INT64_MAX; /* any speed a sentence can spell */

    oa_replay_log_t log;
    if (oa_replay_log_open_mem(&log, "fuzz", text, hlen + size - 1, lenient) != 0) {
        FUZZ_CHECK(strncmp(log.error, "fuzz:", 5) == 0);
        free(text);
        return 0;
    }
    free(text); /* open_mem copies */
    fuzz_log_ctx_t ctx = {&app, 0, 0, 0};
    oa_replay_sink_t sink = {&ctx, sink_adc, sink_uart, sink_poll, sink_observe, sink_pps, NULL};
    oa_replay_config_t rcfg;
    oa_replay_default_config(&rcfg);
    rcfg.poll_limit = 4096;
    oa_replay_stats_t stats;
    int rc = oa_replay_run(&log, &rcfg, &sink, &stats);
    if (rc != 0) {
        /* lenient mode skips bad records; it stops only at what is not a text log at all */
        FUZZ_CHECK(!lenient || strstr(log.error, "without a line feed") != NULL);
        FUZZ_CHECK(strncmp(log.error, "fuzz:", 5) == 0 && strlen(log.error) > 6);
    } else {
        oa_app_flush(&app);
    }
    FUZZ_CHECK(stats.adc_samples + stats.gyro_records + stats.nmea_lines + stats.uart_records +
               stats.truth_records + stats.ref_records + stats.meta_records + stats.pps_records == ctx.records);
    FUZZ_CHECK(oa_app_counters(&app)->pps_marks == stats.pps_records); /* no edge lost */
    FUZZ_CHECK(out.solutions == oa_app_counters(&app)->samples);
    oa_replay_log_close(&log);
    return 0;
}
