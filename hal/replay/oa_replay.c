/*
 * oa_replay.c - the virtual clock. Time stamps only order events: the core's own clock is
 * the sample index, so nothing here waits or sleeps.
 */
#include "oa_replay.h"

#include <string.h>

void oa_replay_default_config(oa_replay_config_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->poll_limit = 100000u;
}

int oa_replay_in_intervals(const oa_replay_interval_t *iv, size_t n, uint64_t t_us)
{
    for (size_t i = 0; i < n; i++) {
        if (t_us >= iv[i].from_us && t_us < iv[i].to_us) {
            return 1;
        }
    }
    return 0;
}

static void drain(const oa_replay_config_t *cfg, const oa_replay_sink_t *sink, oa_replay_stats_t *st)
{
    for (uint32_t n = 0; n < cfg->poll_limit; n++) {
        st->polls++;
        if (sink->poll(sink->ctx) == 0u) {
            return;
        }
    }
    st->poll_limit_hits++;
}

static void send_bytes(const oa_replay_sink_t *sink, const uint8_t *bytes, size_t n, oa_replay_stats_t *st)
{
    if (sink->uart_rx != NULL) {
        for (size_t i = 0; i < n; i++) {
            sink->uart_rx(sink->ctx, bytes[i]);
        }
    }
    st->uart_bytes += n;
}

int oa_replay_run(oa_replay_log_t *log, const oa_replay_config_t *cfg, const oa_replay_sink_t *sink,
                  oa_replay_stats_t *st)
{
    static const uint8_t crlf[2] = {'\r', '\n'};
    oa_replay_rec_t rec;
    int rc;
    uint32_t since_progress = 0;
    memset(st, 0, sizeof *st);
    while ((rc = oa_replay_log_next(log, &rec)) == 1) {
        if (sink->before != NULL && sink->before(sink->ctx, &rec, log) != 0) {
            return -1;
        }
        st->last_t_us = rec.t_us;
        if (sink->observe != NULL) {
            sink->observe(sink->ctx, &rec);
        }
        switch (rec.type) {
        case OA_REC_ADC:
            st->adc_samples++;
            if (sink->adc != NULL) {
                sink->adc(sink->ctx, rec.code, rec.index);
            }
            drain(cfg, sink, st);
            break;
        case OA_REC_NMEA:
            st->nmea_lines++;
            if (oa_replay_in_intervals(cfg->outages, cfg->n_outages, rec.t_us)) {
                st->nmea_dropped++;
                break;
            }
            /* the core sees each byte as the UART interrupt would, and polls in between
             * only where a real main loop could: after the whole burst */
            send_bytes(sink, (const uint8_t *)rec.text, rec.text_len, st);
            send_bytes(sink, crlf, sizeof crlf, st);
            drain(cfg, sink, st);
            break;
        case OA_REC_UART:
            st->uart_records++;
            if (oa_replay_in_intervals(cfg->outages, cfg->n_outages, rec.t_us)) {
                st->nmea_dropped++;
                break;
            }
            send_bytes(sink, rec.bytes, rec.nbytes, st);
            drain(cfg, sink, st);
            break;
        case OA_REC_GYRO:
            st->gyro_records++;
            break;
        case OA_REC_TRUTH:
            st->truth_records++;
            break;
        case OA_REC_REF:
            st->ref_records++;
            break;
        case OA_REC_META:
            st->meta_records++;
            break;
        case OA_REC_COMMENT:
            break; /* only with keep_comments, which a replay does not set */
        case OA_REC_PPS:
            st->pps_records++;
            if (sink->pps != NULL) {
                sink->pps(sink->ctx);
            }
            drain(cfg, sink, st);
            break;
        }
        if (cfg->progress != NULL && ++since_progress >= 4096u) {
            since_progress = 0;
            cfg->progress(cfg->progress_ctx, (size_t)log->done, (size_t)log->size);
        }
    }
    if (cfg->progress != NULL) {
        cfg->progress(cfg->progress_ctx, (size_t)log->done, (size_t)log->size);
    }
    return rc < 0 ? -1 : 0;
}
