/*
 * oa_replay.h - the replay board: a virtual clock that walks a log in time-stamp order
 * and calls the same entry points a real board's interrupts call.
 *
 * For each A record the sink's adc() runs (the ADC-done interrupt), for each N record
 * every byte of the line and its CR LF goes to uart_rx() (the UART interrupt), U records
 * go byte by byte likewise; after every event poll() runs until it reports no work, which
 * is the timing rule of docs/timing.md (the main loop drains all bytes before the next
 * sample). Records with equal time stamps keep their file order. T, R and M records go
 * to observe() only: evaluation data never reaches the core. GPS outages drop the UART
 * bytes of lines stamped inside an interval, as an antenna outage would.
 */
#ifndef OA_REPLAY_H
#define OA_REPLAY_H

#include <stddef.h>
#include <stdint.h>

#include "oa_replay_log.h"

/* What the clock drives. Any member but poll may be NULL. */
typedef struct {
    void *ctx;
    void (*adc)(void *ctx, uint16_t code, uint32_t index);  /* ADC conversion done */
    void (*uart_rx)(void *ctx, uint8_t byte);                /* one GPS UART byte */
    uint32_t (*poll)(void *ctx);                             /* main-loop step: work done */
    void (*observe)(void *ctx, const oa_replay_rec_t *rec);  /* every record, before it is driven */
    void (*pps)(void *ctx);                                  /* a PPS edge (NULL: counted only) */
    /* before each record, before observe(): nonzero stops the run, which returns -1 with the
     * sink's own error (e.g. a record that configures the core after the core has started) */
    int (*before)(void *ctx, const oa_replay_rec_t *rec, const oa_replay_log_t *log);
} oa_replay_sink_t;

/* A GPS outage [from_us, to_us). */
typedef struct {
    uint64_t from_us;
    uint64_t to_us;
} oa_replay_interval_t;

typedef struct {
    const oa_replay_interval_t *outages;
    size_t n_outages;
    uint32_t poll_limit;      /* polls per event before it counts as a stuck main loop */
    void *progress_ctx;       /* progress(ctx, bytes read, bytes total), every few thousand records */
    void (*progress)(void *ctx, size_t done, size_t total);
} oa_replay_config_t;

/* What the clock did, counted. */
typedef struct {
    uint32_t adc_samples;
    uint32_t gyro_records;     /* read and passed to observe() (the replay hands them to oa_app_isr_gyro) */
    uint32_t nmea_lines;
    uint32_t nmea_dropped;     /* lines not sent because of an outage */
    uint32_t uart_records;
    uint64_t uart_bytes;
    uint32_t truth_records;
    uint32_t ref_records;
    uint32_t meta_records;
    uint32_t pps_records;      /* PPS edges driven (also inside GPS outages: the pulse is the receiver's clock) */
    uint64_t polls;
    uint32_t poll_limit_hits;  /* events after which poll() still had work at poll_limit */
    uint64_t last_t_us;
} oa_replay_stats_t;

/* Defaults: no outage, poll limit 100000, no progress. */
void oa_replay_default_config(oa_replay_config_t *cfg);

/* Drive sink from log to its end. 0 when the whole log was driven, -1 on a log error
 * (log->error names file and line; the stats then describe a partial run) or when
 * sink->before stopped it (the sink has the error). */
int oa_replay_run(oa_replay_log_t *log, const oa_replay_config_t *cfg, const oa_replay_sink_t *sink,
                  oa_replay_stats_t *stats);

/* true when t_us is inside one of the intervals. */
int oa_replay_in_intervals(const oa_replay_interval_t *iv, size_t n, uint64_t t_us);

#endif /* OA_REPLAY_H */
