/*
 * lib_fault.h - fault injection on a oneaxis log (docs/log-format.md): the faults of issue 8
 * (GPS outages, lost fix, UART corruption and overruns, ADC gaps/duplicates/rails, velocity
 * spikes, UTC steps and midnight, receiver resets) written as an ordinary log, so the replay
 * and every test see them through the same interrupt entry points as a real drive.
 * Host tool code: doubles and the heap are fine here. Details and figures: docs/reliability.md.
 */
#ifndef LIB_FAULT_H
#define LIB_FAULT_H

#include <stdint.h>
#include <stdio.h>

typedef enum {
    OA_FAULT_OUTAGE,         /* NMEA records dropped for S seconds */
    OA_FAULT_FIX_LOST,       /* GGA quality 0, RMC status V, sentences keep coming */
    OA_FAULT_CORRUPT,        /* 1 % of the UART bytes replaced by random bytes */
    OA_FAULT_DROP_LF,        /* line ends (CR LF) lost, 1 line in 10 */
    OA_FAULT_OVERRUN,        /* one run of lost UART bytes (S seconds at 4800 baud) */
    OA_FAULT_ADC_GAP,        /* A records dropped */
    OA_FAULT_ADC_DUP,        /* A records sent twice */
    OA_FAULT_ADC_RAIL,       /* A codes stuck at the top rail */
    OA_FAULT_SPIKE,          /* +20 m/s on PGRMV and RMC speed for one epoch */
    OA_FAULT_TIME_BACK,      /* from AT on, UTC is S seconds earlier (one backward step) */
    OA_FAULT_MIDNIGHT,       /* UTC shifted so the epoch at AT reads 00:00:00 (date +1 after) */
    OA_FAULT_RECEIVER_RESET, /* S seconds silent, then 10 s without fix, then a fresh start */
    OA_FAULT_KIND_COUNT
} oa_fault_kind_t;

/* One fault: what, from when, for how long (negative: the kind's default). */
typedef struct {
    oa_fault_kind_t kind;
    double at_s;
    double seconds;
} oa_fault_t;

/* What the injector did (printed by `oneaxis fault` on stderr, one line). */
typedef struct {
    uint64_t records_in, records_out;
    uint64_t nmea_dropped;    /* N/U records removed */
    uint64_t nmea_rewritten;  /* N records changed and re-checksummed */
    uint64_t uart_bytes_hit;  /* bytes corrupted or lost (corrupt, overrun, drop-lf) */
    uint64_t adc_dropped, adc_duplicated, adc_railed;
} oa_fault_stats_t;

/* The kind's command-line name ("outage", ...), or NULL. */
const char *oa_fault_kind_name(oa_fault_kind_t kind);

/* Parse "KIND[:AT[:SECONDS]]"; 0, or -1 for an unknown kind or a bad number. */
int oa_fault_parse(const char *spec, oa_fault_t *out);

/* The default AT and SECONDS of a kind for a log of log_s seconds (resolves negatives). */
void oa_fault_resolve(oa_fault_t *fault, double log_s);

/* A fault-injecting log: every record of a whole log, in memory. */
typedef struct oa_fault_log oa_fault_log_t;

/* Read a log (strict: the header must be '#oneaxis-log 1'). NULL with a message on stderr. */
oa_fault_log_t *oa_fault_log_read(FILE *in, const char *name);

/* Read a log already in memory (text, len bytes). NULL with a message on stderr. */
oa_fault_log_t *oa_fault_log_parse(const char *text, size_t len, const char *name);

/* Seconds of log time (the last record's stamp). */
double oa_fault_log_seconds(const oa_fault_log_t *log);

/* Apply one fault (defaults resolved against the log). seed drives the random kinds. */
void oa_fault_apply(oa_fault_log_t *log, const oa_fault_t *fault, uint64_t seed, oa_fault_stats_t *stats);

/* Write the log; 0 or -1 on a write error. */
int oa_fault_log_write(const oa_fault_log_t *log, FILE *out, oa_fault_stats_t *stats);

/* The whole log as text (malloc'ed, *len bytes), or NULL. */
char *oa_fault_log_text(const oa_fault_log_t *log, size_t *len);

void oa_fault_log_free(oa_fault_log_t *log);

/* A log producer with faults applied on its way out: write(ctx, f) writes a whole log to a
 * memory stream, the faults are applied in order (seed, seed+1, ...), the result goes to out
 * (`oneaxis simulate --fault`). 0, or -1 on a write or parse error (message on stderr). */
int oa_fault_filter(int (*write)(void *ctx, FILE *f), void *ctx, const oa_fault_t *faults, int n_faults,
                    uint64_t seed, FILE *out);

#endif /* LIB_FAULT_H */
