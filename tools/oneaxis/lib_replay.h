/*
 * lib_replay.h - one replay of a log through the firmware core (oa_app) on the replay
 * board (hal/replay), with the figures of merit collected from the per-sample solution
 * callback. Shared by `oneaxis replay`, `oneaxis tables` and the tests: there is no
 * second pipeline.
 */
#ifndef LIB_REPLAY_H
#define LIB_REPLAY_H

#include <stdio.h>

#include "lib_fom.h"
#include "lib_opts.h"
#include "oa_app.h"
#include "oa_replay.h"

#define OA_RUN_MAX_OUTAGES 8

typedef struct {
    const char *vehicle;      /* "car" | "ultralight": the vehicle filter's profile; NULL: the core's default */
    const char *strategy;     /* a thesis strategy (from the thesis' baseline); NULL: the vehicle filter */
    int have_window, have_limit, have_gain, have_lambda;
    double window_s, limit_mps, gain, lambda; /* lambda: the RLS forgetting factor */
    double process_noise_mps2, bias_walk_mps2; /* RLS process noise (0 0: plain RLS) */
    double jump_sigmas;       /* RLS bias-jump detection, sigmas (0: off) */
    int have_asf;             /* the core's scale factor (Table 4.1 sweep), m/s^2 per volt */
    double asf;
    int three_state;          /* estimate the bias rate too (Table 4.4) */
    int window_slide;         /* the window strategy solves every epoch over the last window */
    const char *grade;        /* road grade source: NULL/"off", "auto", "up", "alt" (oa_grade) */
    double gate_sigmas;       /* innovation gate width in sigmas, 0: off */
    double gps_speed_max_mps; /* oa_align speed_max_mps (1..1000), 0: the core's default */
    double gps_accel_max_mps2; /* oa_align accel_max_mps2 (1..1000), 0: the core's default */
    double sigma_noise_mps2;  /* speed sigma model: sample white noise, m/s^2; 0: the linear model */
    int gyro;                 /* pitch from the log's G records taken out of the acceleration */
    int close_on_velocity;    /* an epoch closes on its PGRMV (oa_align close_on_velocity) */
    double gyro_deadband_dps; /* gyro rates within +-this integrate as zero; 0: off */
    int zupt;                 /* zero-velocity updates */
    int latency_est;          /* oa_latency_est_t: OFF, REPORT (estimate the GPS latency), USE it */
    int asf_est;              /* oa_asf_est_t: OFF, REPORT (estimate the scale factor, oa_asf), USE it */
    int dead_reckon;          /* a dead-reckoned position (oa_dr), checked against "M origin" truth */
    double eval_from_s;       /* figures from this time on (0: from the first applied epoch) */
    oa_replay_interval_t outages[OA_RUN_MAX_OUTAGES]; /* GPS ignored in these (bytes dropped) */
    size_t n_outages;
    int lenient;
    int progress;             /* a progress bar on stderr if it is a terminal and the run is long */
    FILE *nmea_out;           /* the core's serial output bytes, or NULL */
    FILE *candump;            /* CAN frames in `candump -L` format, or NULL */
    const char *can_ifname;   /* the interface name written in candump lines (default vcan0) */
    /* A live CAN sink (hal/linux's --can IFACE): called for every frame as well, with the
     * replay time stamp, when set; return OA_OK or a negative oa_err_t. */
    int (*can_sink)(void *ctx, const oa_can_frame_t *frame, uint64_t t_us);
    void *can_sink_ctx;
    /* A raw-record copy of the core's inputs made here with firmware/oa_record, or NULL. */
    FILE *record_out;
    /* 1: the core itself streams raw records (oa_app record_raw) instead of its sentences;
     * they arrive through serial_write, i.e. in nmea_out. */
    int core_record_raw;
} oa_run_opts_t;

typedef struct {
    const char *strategy;      /* the estimator the core ran ("vehicle", "window", ...) */
    const char *grade;         /* its grade source ("auto", "off", ...) */
    oa_fom_result_t fom;
    oa_replay_stats_t stats;
    oa_replay_log_rejects_t rejects;
    uint32_t rejected_total;
    uint32_t bad_meta;         /* M outage records that could not be read (the interval is not evaluated) */
    uint32_t can_frames, can_failures;
    oa_app_counters_t core;    /* what the core itself counted (rejected lines, GPS speeds, overruns) */
    oa_align_counters_t align; /* the aligner's counters (GPS times and speeds refused as implausible) */
    uint64_t serial_bytes;
    double wall_s;             /* host time the replay took */
    double cpu_s;              /* CPU time it took (the benchmark figure on a shared machine) */
    double log_s;              /* the log's own length */
    uint32_t gate_rejected;    /* GPS speeds the navigator's innovation gate refused */
    uint32_t gate_overrides;   /* gated speeds taken after a run of rejections */
    uint32_t gyro_used;        /* gyro records the core decoded */
    uint32_t zupt_updates;     /* samples the core held at zero speed */
    double latency_est_s;      /* the core's latency estimate (latency_est), -1 if none */
    int latency_est_done;
    int latency_est_indistinct;    /* stopped without a distinct minimum (never used) */
    int latency_est_depth_permille; /* how far the minimum stands out */
    uint32_t latency_est_pairs;
    double asf_assumed;        /* the core's Asf, m/s^2 per volt */
    double asf_est;            /* assumed Asf (1 + k), m/s^2 per volt (asf_est on), NAN until reportable */
    double asf_est_sigma;      /* its 1 sigma, m/s^2 per volt (NAN as above) */
    double asf_est_k_last;     /* k as it stands, reportable or not */
    double asf_est_from_s;     /* log time k first became reportable, -1 never */
    uint32_t asf_est_updates;  /* excited epochs that updated k */
    uint32_t asf_est_low_excitation; /* epochs that updated only the bias */
    uint32_t asf_est_bias_jumps;     /* epochs gated as a bias jump */
    int have_dr_check;         /* truth positions were compared in outages */
    double dr_err_max_m;       /* max |DR position - truth| in outages */
    double dr_sigma_at_max_m;  /* the core's position sigma at that sample */
    double dr_within_2sigma;   /* fraction of compared samples with error <= 2 sigma */
    /* the same against the receiver's own positions that --outage withheld (real drives) */
    uint32_t dr_gps_fixes;     /* withheld GGA fixes compared */
    double dr_gps_err_max_m, dr_gps_sigma_at_max_m, dr_gps_within_2sigma;
} oa_run_result_t;

/* Outcome codes. */
enum {
    OA_RUN_OK = 0,
    OA_RUN_LOG_ERROR = 1,     /* err: "FILE:LINE: problem" */
    OA_RUN_BAD_OPTION = 2     /* err: which option and why */
};

void oa_run_default_opts(oa_run_opts_t *o);

/* Replay the file at path. fom, when not NULL, receives the per-sample data (caller frees
 * with oa_fom_free, whatever the outcome) for CSV output. Returns an OA_RUN_* code; err gets one line. */
int oa_run_replay_file(const char *path, const oa_run_opts_t *o, oa_run_result_t *res, oa_fom_t *fom, char *err,
                       size_t errcap);

/* Same for a log in memory; name is used in messages. */
int oa_run_replay_mem(const char *name, const char *data, size_t len, const oa_run_opts_t *o, oa_run_result_t *res,
                      oa_fom_t *fom, char *err, size_t errcap);

/* "car" / "ultralight" / "thesis" -> *out; -1 if unknown. */
int oa_run_vehicle_from_name(const char *name, oa_vehicle_t *out);

/* The core's options (lib_runopts.c): one table for replay, score and run (lib_opts.h). */
extern const oa_optdef_t oa_core_opts[];

/* A checked value of one of oa_core_opts into o: 1 when it is one of them, 0 when it is not
 * (another table's key), -1 with the reason in err. num is the number (a flag: 1, or 0 for
 * "no" in a configuration file). */
int oa_run_apply_core(oa_run_opts_t *o, const oa_optdef_t *d, const char *value, double num, char *err,
                      size_t errcap);

/* The core's configuration for o, as a replay sets it up (oa_app_default_config, the profile,
 * then every option), without the HAL: OA_RUN_OK, or OA_RUN_BAD_OPTION with the reason in err.
 * `oneaxis run` configures its core with it too, so an option means the same live. */
int oa_run_core_config(const oa_run_opts_t *o, oa_app_config_t *cfg, char *err, size_t errcap);

/* One option of argv at *i that configures the core (--strategy, --window, --gyro, --outage,
 * ... as docs/replay.md lists them), parsed into o, *i advanced past its value: 1 when taken,
 * 0 when it is not one of these, negative after printing the error and usage (exit 2). */
int oa_run_parse_option(int argc, char **argv, int *i, oa_run_opts_t *o, const char *cmd, const char *usage);

/* The strategy names the core knows, for usage text. */
extern const char oa_run_strategies[];

#endif /* LIB_REPLAY_H */
