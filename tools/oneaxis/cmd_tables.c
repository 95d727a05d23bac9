/*
 * cmd_tables.c - `oneaxis tables`: the thesis' tables and strategy results reproduced on
 * simulated drives, each beside the thesis' own figure (docs/thesis-reproduction.md).
 *
 * The table is data: one row per run (scenario, seed, strategy and settings, the thesis'
 * figures). Adding a row is adding a line to `rows`; each run simulates the drive into
 * memory and replays it through the core exactly as `oneaxis replay` does.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "lib_args.h"
#include "lib_py.h"
#include "lib_replay.h"
#include "lib_sim.h"

int oa_cmd_tables(int argc, char **argv);
int oa_cmd_import(int argc, char **argv);

static const char usage[] = "oneaxis tables [--markdown] [--only TEXT] [--data DIR]";

enum { COL_V = 1, COL_POS = 2, COL_RESETS = 4, COL_BIAS = 8, COL_SLOPE = 16, COL_TRUTH = 32, COL_OUTAGE = 64, COL_SIGMA = 128, COL_LATENCY = 256, COL_ASF = 512 };

typedef struct {
    const char *section; /* rows with the same section print as one table */
    unsigned cols;
    const char *label;
    const char *scenario;
    double seconds;      /* 0: the scenario's length */
    uint64_t seed;
    const char *strategy;
    double window_s, limit_mps, gain, asf; /* 0: the core's default */
    int three_state;
    /* the thesis' figures, NAN where it gives none */
    double v_rss, pos_rss, resets, bias_mean, bias_rms, slope;
} row_t;

/* Beyond the thesis (issue 9): the features a row switches on besides its strategy. */
typedef struct {
    const char *grade;                 /* replay --grade source, NULL: off */
    double outage_from_s, outage_to_s; /* a GPS outage of the simulated receiver, 0 0: none */
    double gate_sigmas;                /* replay --gate, 0: off */
    int spike_every;                   /* simulate --spikes, 0: none */
    double sigma_noise_mps2;           /* replay --sigma-noise, 0: the linear sigma */
    int gyro;                          /* simulate --gyro and replay --gyro */
    int zupt;                          /* replay --zupt */
    double skip_s;                     /* 0: car-level/car-tilt not cut at the gear change; -1: cut (default) */
    int latency_est;                   /* replay --latency-est: oa_latency_est_t */
    double lambda;                     /* replay --lambda, 0: the core's default */
    double gyro_deadband_dps;          /* replay --gyro-deadband, 0: off */
    int steps_only;                    /* simulate --bias-wander 0: the thesis' bias model (jumps, no drift) */
    double process_noise_mps2;         /* replay --process-noise, 0: plain RLS */
    int close_on_velocity;             /* replay --close-on-velocity */
    double asf_true;                   /* simulate --asf-true, 0: the nominal 3.92 */
    int asf_est;                       /* replay --asf-est: oa_asf_est_t */
    double jump_sigmas;                /* replay --jump-sigmas, 0: off */
    int window_slide;                  /* replay --window-slide */
    double gps_accel_max_mps2;         /* replay --gps-accel-max, 0: the core's default (15 m/s^2) */
} extras_t;

typedef struct {
    row_t row;
    extras_t x;
} beyond_row_t;

#define N NAN
#define T41 "Table 4.1  scale factor vs velocity RSS (car-level from 12 s, open-loop, 3 s LS, 50 s)"
#define T42 "Table 4.2  LS window vs velocity RSS (car-level from 12 s, open-loop, 50 s; C0227/C02272 = seeds 1/2)"
#define T43 "Table 4.3  bias mean and RMS per run (window 3 s, 12-86 s)"
#define T44 "Table 4.4  bias slope vs window, 3-state LS (ultralight)"
#define S44 "4.4  car, window 3 s and open loop (car-level, 12-86 s)"
#define S441 "4.4.1-4.4.2  car, limit and limit + nudge 0.15 (car-level, 12-86 s)"
#define S443 "4.4.3  car with tilt steps 90-170 s and 220-300 s (car-highway, limit 1 m/s)"
#define S45 "4.5  ultralight, window 3 s"
#define S451 "4.5.1-4.5.3  ultralight, limit, limit + nudge, limit + LS"
#define B1 "beyond 1  road grade from GPS (car-hilly: 3 deg hills; no thesis figure)"
#define B1O "beyond 1  road grade, GPS outage 310-370 s (car-hilly / car-highway)"
#define BROW(sec, lab, scen, strat, gr, from, to)                                                                \
    {{sec, COL_TRUTH | COL_OUTAGE, lab, scen, 0, 1, strat, 3, 0, 0, 0, 0, N, N, N, N, N, N}, {gr, from, to, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}
#define B2 "beyond 2  innovation gate, 5 sigma (car-level with a 20 m/s multipath spike every 10th fix; GPS acceleration limit off but in the last row)"
/* accel: the aligner's GPS acceleration limit; 1000 m/s^2 (off in effect) so the gate's own
 * effect shows, 0 the default 15 m/s^2, which refuses these spikes before the gate sees them */
#define GROW(lab, strat, gate, accel)                                                                            \
    {{B2, COL_TRUTH | COL_OUTAGE, lab, "car-level", 0, 1, strat, 3, 0, 0, 0, 0, N, N, N, N, N, N}, {NULL, 0, 0, gate, 10, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, accel}}
#define B3 "beyond 3  speed sigma calibration: fraction of samples with |error| <= 1 / 2 sigma (goal 0.60-0.75 / >= 0.93)"
#define SROW(lab, scen, strat, noise, from, to)                                                                  \
    {{B3, COL_TRUTH | COL_SIGMA, lab, scen, 0, 1, strat, 3, 0, 0, 0, 0, N, N, N, N, N, N}, {"auto", from, to, 0, 0, noise, 0, 0, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}
#define B6 "beyond 6  GPS latency estimated (simulated receiver: 2.0 s; the core assumed 2.0 s before)"
#define LROW(lab, scen, strat, mode)                                                                             \
    {{B6, COL_TRUTH | COL_LATENCY, lab, scen, 0, 1, strat, 3, 0, 0, 0, 0, N, N, N, N, N, N},                     \
     {NULL, 0, 0, 0, 0, 0, 0, 0, -1, mode, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}
#define B5 "beyond 5  gyro pitch compensation (--gyro; the car-highway tilt steps and the car-hilly grade seen by the gyro)"
#define YROW(lab, scen, strat, gy, from, to)                                                                     \
    {{B5, COL_TRUTH | COL_OUTAGE, lab, scen, 0, 1, strat, 3, 0, 0, 0, 0, N, N, N, N, N, N}, {NULL, from, to, 0, 0, 0, gy, 0, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}
#define B4 "beyond 4  zero-velocity updates (car-level not cut: at rest until 14 s, GPS out 6-14 s)"
#define ZROW(lab, strat, z)                                                                                      \
    {{B4, COL_TRUTH | COL_OUTAGE, lab, "car-level", 0, 1, strat, 3, 0, 0, 0, 0, N, N, N, N, N, N},                \
     {NULL, 6, 14, 0, 0, 0, 0, z, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}
#define B7 "beyond 7  scale factor estimated (simulated part Asf 3.72 / 3.92 / 4.12 m/s^2/V; the core assumes 3.92)"
#define AROW(lab, scen, strat, asf_true, mode)                                                                  \
    {{B7, COL_V | COL_TRUTH | COL_ASF, lab, scen, 0, 1, strat, 3, 0, 0, 0, 0, N, N, N, N, N, N},              \
     {NULL, 0, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, asf_true, mode, 0, 0, 0}}
#define B7C "beyond 7  comma2k19 minute: Table 4.1 sweep (assumed Asf) and the estimate; v err vs the car's CAN speed"
#define KROW(lab, strat, asf, mode, thesis)                                                                     \
    {{B7C, COL_V | COL_TRUTH | COL_ASF, lab, "comma2k19", 0, 1, strat, 3, 0, 0, asf, 0, thesis, N, N, N, N, N}, \
     {NULL, 0, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 0, mode, 0, 0, 0}}
#define B9 "beyond 9  vehicle profiles (car: rls lambda 0.97, process noise and sigma model 0.085 m/s^2, bias jumps at 3 sigma, gyro with a 0.075 deg/s deadband, epochs closed on PGRMV; ultralight: 40 s sliding window + bias rate + gyro with the deadband) on two bias models: wander (the simulator's default) and steps (--bias-wander 0, the thesis' 'jumps, no drift')"
/* three: the 3-state LS, and then also the sliding window (the ultralight profile) */
#define PROW(lab, scen, strat, win, three, lam, db, from, to, steps)                                             \
    {{B9, COL_TRUTH | COL_OUTAGE | COL_SIGMA, lab, scen, 0, 1, strat, win, 0, 0, 0, three, N, N, N, N, N, N},                 \
     {NULL, from, to, 0, 0, 0, 1, 0, -1, 0, lam, db, steps, 0, 0, 0, 0, 0, three, 0}}
/* the car profile: rls lambda 0.97 with process noise and the sigma model at the part's
 * sample noise (0.085 m/s^2), bias jumps at 3 sigma, gyro with a 0.075 deg/s deadband,
 * epochs closed on PGRMV */
#define CROW(lab, scen, from, to, steps)                                                                         \
    {{B9, COL_TRUTH | COL_OUTAGE | COL_SIGMA, lab, scen, 0, 1, "rls", 3, 0, 0, 0, 0, N, N, N, N, N, N},             \
     {NULL, from, to, 0, 0, 0.085, 1, 0, -1, 0, 0.97, 0.075, steps, 0.085, 1, 0, 0, 3, 0, 0}}

/* the car profile without the gyro: the tilt steps are bias jumps for the filter to find */
#define JROW(lab, scen, from, to, steps)                                                                         \
    {{B9, COL_TRUTH | COL_OUTAGE | COL_SIGMA, lab, scen, 0, 1, "rls", 3, 0, 0, 0, 0, N, N, N, N, N, N},             \
     {NULL, from, to, 0, 0, 0.085, 0, 0, -1, 0, 0.97, 0, steps, 0.085, 1, 0, 0, 3, 0, 0}}

#define TROW(lab, scen, strat, from, to, steps)                                                                  \
    {{B9, COL_TRUTH | COL_OUTAGE | COL_SIGMA, lab, scen, 0, 1, strat, 3, 0, 0, 0, 0, N, N, N, N, N, N},                      \
     {NULL, from, to, 0, 0, 0, 0, 0, -1, 0, 0, 0, steps, 0, 0, 0, 0, 0, 0, 0}}

static const row_t rows[] = {
    {T41, COL_V, "Asf 3.60", "car-level", 50, 1, "open-loop", 3, 0, 0, 3.60, 0, 0.90, N, N, N, N, N},
    {T41, COL_V, "Asf 3.65", "car-level", 50, 1, "open-loop", 3, 0, 0, 3.65, 0, 0.84, N, N, N, N, N},
    {T41, COL_V, "Asf 3.70", "car-level", 50, 1, "open-loop", 3, 0, 0, 3.70, 0, 0.79, N, N, N, N, N},
    {T41, COL_V, "Asf 3.75", "car-level", 50, 1, "open-loop", 3, 0, 0, 3.75, 0, 0.75, N, N, N, N, N},
    {T41, COL_V, "Asf 3.80", "car-level", 50, 1, "open-loop", 3, 0, 0, 3.80, 0, 0.73, N, N, N, N, N},
    {T41, COL_V, "Asf 3.85", "car-level", 50, 1, "open-loop", 3, 0, 0, 3.85, 0, 0.73, N, N, N, N, N},
    {T41, COL_V, "Asf 3.88", "car-level", 50, 1, "open-loop", 3, 0, 0, 3.88, 0, 0.73, N, N, N, N, N},
    {T41, COL_V, "Asf 3.90", "car-level", 50, 1, "open-loop", 3, 0, 0, 3.90, 0, 0.74, N, N, N, N, N},
    {T41, COL_V, "Asf 3.92", "car-level", 50, 1, "open-loop", 3, 0, 0, 3.92, 0, 0.74, N, N, N, N, N},
    {T41, COL_V, "Asf 3.94", "car-level", 50, 1, "open-loop", 3, 0, 0, 3.94, 0, 0.75, N, N, N, N, N},
    {T41, COL_V, "Asf 4.00", "car-level", 50, 1, "open-loop", 3, 0, 0, 4.00, 0, 0.79, N, N, N, N, N},
    {T41, COL_V, "Asf 4.05", "car-level", 50, 1, "open-loop", 3, 0, 0, 4.05, 0, 0.85, N, N, N, N, N},
    {T41, COL_V, "Asf 4.10", "car-level", 50, 1, "open-loop", 3, 0, 0, 4.10, 0, 0.90, N, N, N, N, N},
    {T42, COL_V, "3 s, seed 1", "car-level", 50, 1, "open-loop", 3, 0, 0, 0, 0, 0.74, N, N, N, N, N},
    {T42, COL_V, "5 s, seed 1", "car-level", 50, 1, "open-loop", 5, 0, 0, 0, 0, 1.57, N, N, N, N, N},
    {T42, COL_V, "10 s, seed 1", "car-level", 50, 1, "open-loop", 10, 0, 0, 0, 0, 1.25, N, N, N, N, N},
    {T42, COL_V, "3 s, seed 2", "car-level", 50, 2, "open-loop", 3, 0, 0, 0, 0, 1.14, N, N, N, N, N},
    {T42, COL_V, "5 s, seed 2", "car-level", 50, 2, "open-loop", 5, 0, 0, 0, 0, 0.84, N, N, N, N, N},
    {T42, COL_V, "10 s, seed 2", "car-level", 50, 2, "open-loop", 10, 0, 0, 0, 0, 0.66, N, N, N, N, N},
    {T43, COL_BIAS | COL_TRUTH, "level, seed 1 (C0227)", "car-level", 0, 1, "window", 3, 0, 0, 0, 0, N, N, N, -0.23, 0.24, N},
    {T43, COL_BIAS | COL_TRUTH, "level, seed 2 (C02272)", "car-level", 0, 2, "window", 3, 0, 0, 0, 0, N, N, N, -0.18, 0.16, N},
    {T43, COL_BIAS | COL_TRUTH, "tilt 15, seed 1 (C02273)", "car-tilt", 0, 1, "window", 3, 0, 0, 0, 0, N, N, N, 2.74, 0.24, N},
    {T43, COL_BIAS | COL_TRUTH, "tilt 15, seed 2 (C02274)", "car-tilt", 0, 2, "window", 3, 0, 0, 0, 0, N, N, N, 2.78, 0.16, N},
    {T44, COL_SLOPE, "3 s", "ultralight", 0, 1, "window", 3, 0, 0, 0, 1, N, N, N, N, N, 0.0784},
    {T44, COL_SLOPE, "5 s", "ultralight", 0, 1, "window", 5, 0, 0, 0, 1, N, N, N, N, N, -0.0392},
    {T44, COL_SLOPE, "10 s", "ultralight", 0, 1, "window", 10, 0, 0, 0, 1, N, N, N, N, N, -0.00784},
    {T44, COL_SLOPE, "20 s", "ultralight", 0, 1, "window", 20, 0, 0, 0, 1, N, N, N, N, N, -0.01176},
    {T44, COL_SLOPE, "30 s", "ultralight", 0, 1, "window", 30, 0, 0, 0, 1, N, N, N, N, N, -0.00392},
    {T44, COL_SLOPE, "40 s", "ultralight", 0, 1, "window", 40, 0, 0, 0, 1, N, N, N, N, N, -0.01176},
    {S44, COL_V | COL_POS | COL_TRUTH, "window 3 s", "car-level", 0, 1, "window", 3, 0, 0, 0, 0, 0.12, 0.07, N, N, N, N},
    {S44, COL_V | COL_POS | COL_TRUTH, "open loop (1-51 s: 0.82)", "car-level", 0, 1, "open-loop", 3, 0, 0, 0, 0, 2.14, N, N, N, N, N},
    {S441, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "limit 1 m/s", "car-level", 0, 1, "limit", 3, 1, 0, 0, 0, 0.61, 2.81, 7, N, N, N},
    {S441, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "limit 2 m/s", "car-level", 0, 1, "limit", 3, 2, 0, 0, 0, 1.00, 8.58, 2, N, N, N},
    {S441, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "limit 3 m/s", "car-level", 0, 1, "limit", 3, 3, 0, 0, 0, 1.20, 13.86, 1, N, N, N},
    {S441, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "nudge, limit 1 m/s", "car-level", 0, 1, "limit-nudge", 3, 1, 0.15, 0, 0, 0.67, 3.58, 9, N, N, N},
    {S441, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "nudge, limit 2 m/s", "car-level", 0, 1, "limit-nudge", 3, 2, 0.15, 0, 0, 1.11, 4.50, 4, N, N, N},
    {S441, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "nudge, limit 3 m/s", "car-level", 0, 1, "limit-nudge", 3, 3, 0.15, 0, 0, 1.35, 12.83, 2, N, N, N},
    {S443, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "limit + nudge", "car-highway", 0, 1, "limit-nudge", 3, 1, 0.15, 0, 0, 0.95, 6.8, 8, N, N, N},
    {S443, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "limit + LS re-estimate", "car-highway", 0, 1, "limit-relearn", 3, 1, 0, 0, 0, 0.74, 6.5, 1, N, N, N},
    {S45, COL_V | COL_POS | COL_BIAS | COL_TRUTH, "window 3 s", "ultralight", 0, 1, "window", 3, 0, 0, 0, 0, 0.10, 0.06, N, -5.04, 0.31, N},
    {S451, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "limit 1 m/s", "ultralight", 0, 1, "limit", 3, 1, 0, 0, 0, 0.7, 12.34, 9, N, N, N},
    {S451, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "limit 2 m/s", "ultralight", 0, 1, "limit", 3, 2, 0, 0, 0, 1.1, 20.76, N, N, N, N},
    {S451, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "limit 3 m/s", "ultralight", 0, 1, "limit", 3, 3, 0, 0, 0, 1.8, 37.19, N, N, N, N},
    {S451, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "nudge, limit 1 m/s", "ultralight", 0, 1, "limit-nudge", 3, 1, 0.15, 0, 0, 0.53, 6.32, 2, N, N, N},
    {S451, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "nudge, limit 2 m/s", "ultralight", 0, 1, "limit-nudge", 3, 2, 0.15, 0, 0, 0.75, 9.63, 2, N, N, N},
    {S451, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "nudge, limit 3 m/s", "ultralight", 0, 1, "limit-nudge", 3, 3, 0.15, 0, 0, 1.09, 10.14, 3, N, N, N},
    {S451, COL_V | COL_POS | COL_RESETS | COL_TRUTH, "limit 1 m/s + LS", "ultralight", 0, 1, "limit-relearn", 3, 1, 0, 0, 0, 0.57, 3.45, 4, N, N, N},
};

static const beyond_row_t beyond_rows[] = {
    BROW(B1, "window", "car-hilly", "window", NULL, 0, 0),
    BROW(B1, "window + grade", "car-hilly", "window", "up", 0, 0),
    BROW(B1, "rls", "car-hilly", "rls", NULL, 0, 0),
    BROW(B1, "rls + grade", "car-hilly", "rls", "up", 0, 0),
    BROW(B1, "limit-relearn", "car-hilly", "limit-relearn", NULL, 0, 0),
    BROW(B1, "limit-relearn + grade", "car-hilly", "limit-relearn", "up", 0, 0),
    BROW(B1O, "hilly window", "car-hilly", "window", NULL, 310, 370),
    BROW(B1O, "hilly window + grade", "car-hilly", "window", "up", 310, 370),
    BROW(B1O, "hilly limit-relearn", "car-hilly", "limit-relearn", NULL, 310, 370),
    BROW(B1O, "hilly limit-relearn + grade", "car-hilly", "limit-relearn", "up", 310, 370),
    BROW(B1O, "highway window", "car-highway", "window", NULL, 310, 370),
    BROW(B1O, "highway window + grade", "car-highway", "window", "up", 310, 370),
    GROW("window", "window", 0, 1000),
    GROW("window + gate", "window", 5, 1000),
    GROW("limit-relearn", "limit-relearn", 0, 1000),
    GROW("limit-relearn + gate", "limit-relearn", 5, 1000),
    GROW("rls", "rls", 0, 1000),
    GROW("rls + gate", "rls", 5, 1000),
    GROW("window, GPS accel limit 15 m/s^2 (default)", "window", 0, 0),
    SROW("car-level, linear sigma", "car-level", "window", 0, 0, 0),
    SROW("car-level, model 0.25", "car-level", "window", 0.25, 0, 0),
    SROW("car-hilly, linear sigma", "car-hilly", "window", 0, 0, 0),
    SROW("car-hilly, model 0.25", "car-hilly", "window", 0.25, 0, 0),
    SROW("car-hilly rls, model 0.25", "car-hilly", "rls", 0.25, 0, 0),
    SROW("ultralight 60-90 s out, model 0.25", "ultralight", "window", 0.25, 60, 90),
    ZROW("window", "window", 0),
    ZROW("window + zupt", "window", 1),
    ZROW("rls", "rls", 0),
    ZROW("rls + zupt", "rls", 1),
    YROW("highway window", "car-highway", "window", 0, 0, 0),
    YROW("highway window + gyro", "car-highway", "window", 1, 0, 0),
    YROW("highway rls", "car-highway", "rls", 0, 0, 0),
    YROW("highway rls + gyro", "car-highway", "rls", 1, 0, 0),
    YROW("highway 310-370 out, window", "car-highway", "window", 0, 310, 370),
    YROW("highway 310-370 out, window + gyro", "car-highway", "window", 1, 310, 370),
    YROW("hilly 310-370 out, window", "car-hilly", "window", 0, 310, 370),
    YROW("hilly 310-370 out, window + gyro", "car-hilly", "window", 1, 310, 370),
    YROW("hilly 310-370 out, rls", "car-hilly", "rls", 0, 310, 370),
    YROW("hilly 310-370 out, rls + gyro", "car-hilly", "rls", 1, 310, 370),
    LROW("car-level, assumed", "car-level", "window", OA_LATENCY_EST_REPORT),
    LROW("car-level, estimate used", "car-level", "window", OA_LATENCY_EST_USE),
    LROW("car-highway, assumed", "car-highway", "window", OA_LATENCY_EST_REPORT),
    LROW("car-highway, estimate used", "car-highway", "window", OA_LATENCY_EST_USE),
    LROW("ultralight, assumed", "ultralight", "window", OA_LATENCY_EST_REPORT),
    LROW("ultralight, estimate used", "ultralight", "window", OA_LATENCY_EST_USE),
    AROW("highway 3.72, window, nominal 3.92", "car-highway", "window", 3.72, OA_ASF_EST_REPORT),
    AROW("highway 3.72, window, estimate used", "car-highway", "window", 3.72, OA_ASF_EST_USE),
    AROW("highway 3.72, limit-relearn, nominal 3.92", "car-highway", "limit-relearn", 3.72, OA_ASF_EST_REPORT),
    AROW("highway 3.72, limit-relearn, estimate used", "car-highway", "limit-relearn", 3.72, OA_ASF_EST_USE),
    AROW("highway 3.92, window, nominal 3.92", "car-highway", "window", 3.92, OA_ASF_EST_REPORT),
    AROW("highway 3.92, window, estimate used", "car-highway", "window", 3.92, OA_ASF_EST_USE),
    AROW("highway 3.92, limit-relearn, nominal 3.92", "car-highway", "limit-relearn", 3.92, OA_ASF_EST_REPORT),
    AROW("highway 3.92, limit-relearn, estimate used", "car-highway", "limit-relearn", 3.92, OA_ASF_EST_USE),
    AROW("highway 4.12, window, nominal 3.92", "car-highway", "window", 4.12, OA_ASF_EST_REPORT),
    AROW("highway 4.12, window, estimate used", "car-highway", "window", 4.12, OA_ASF_EST_USE),
    AROW("highway 4.12, limit-relearn, nominal 3.92", "car-highway", "limit-relearn", 4.12, OA_ASF_EST_REPORT),
    AROW("highway 4.12, limit-relearn, estimate used", "car-highway", "limit-relearn", 4.12, OA_ASF_EST_USE),
    AROW("level 3.72, window, nominal 3.92", "car-level", "window", 3.72, OA_ASF_EST_REPORT),
    AROW("level 3.72, window, estimate used", "car-level", "window", 3.72, OA_ASF_EST_USE),
    AROW("level 3.72, open-loop, nominal 3.92", "car-level", "open-loop", 3.72, OA_ASF_EST_REPORT),
    AROW("level 3.72, open-loop, estimate used", "car-level", "open-loop", 3.72, OA_ASF_EST_USE),
    AROW("level 3.92, window, nominal 3.92", "car-level", "window", 3.92, OA_ASF_EST_REPORT),
    AROW("level 3.92, window, estimate used", "car-level", "window", 3.92, OA_ASF_EST_USE),
    AROW("level 3.92, open-loop, nominal 3.92", "car-level", "open-loop", 3.92, OA_ASF_EST_REPORT),
    AROW("level 3.92, open-loop, estimate used", "car-level", "open-loop", 3.92, OA_ASF_EST_USE),
    AROW("level 4.12, window, nominal 3.92", "car-level", "window", 4.12, OA_ASF_EST_REPORT),
    AROW("level 4.12, window, estimate used", "car-level", "window", 4.12, OA_ASF_EST_USE),
    AROW("level 4.12, open-loop, nominal 3.92", "car-level", "open-loop", 4.12, OA_ASF_EST_REPORT),
    AROW("level 4.12, open-loop, estimate used", "car-level", "open-loop", 4.12, OA_ASF_EST_USE),
    KROW("open-loop, Asf 3.60", "open-loop", 3.60, 0, 0.9),
    KROW("open-loop, Asf 3.65", "open-loop", 3.65, 0, 0.84),
    KROW("open-loop, Asf 3.70", "open-loop", 3.70, 0, 0.79),
    KROW("open-loop, Asf 3.75", "open-loop", 3.75, 0, 0.75),
    KROW("open-loop, Asf 3.80", "open-loop", 3.80, 0, 0.73),
    KROW("open-loop, Asf 3.85", "open-loop", 3.85, 0, 0.73),
    KROW("open-loop, Asf 3.88", "open-loop", 3.88, 0, 0.73),
    KROW("open-loop, Asf 3.90", "open-loop", 3.90, 0, 0.74),
    KROW("open-loop, Asf 3.92", "open-loop", 3.92, 0, 0.74),
    KROW("open-loop, Asf 3.94", "open-loop", 3.94, 0, 0.75),
    KROW("open-loop, Asf 4.00", "open-loop", 4.00, 0, 0.79),
    KROW("open-loop, Asf 4.05", "open-loop", 4.05, 0, 0.85),
    KROW("open-loop, Asf 4.10", "open-loop", 4.10, 0, 0.9),
    KROW("window, Asf 3.60", "window", 3.60, 0, N),
    KROW("window, Asf 3.65", "window", 3.65, 0, N),
    KROW("window, Asf 3.70", "window", 3.70, 0, N),
    KROW("window, Asf 3.75", "window", 3.75, 0, N),
    KROW("window, Asf 3.80", "window", 3.80, 0, N),
    KROW("window, Asf 3.85", "window", 3.85, 0, N),
    KROW("window, Asf 3.88", "window", 3.88, 0, N),
    KROW("window, Asf 3.90", "window", 3.90, 0, N),
    KROW("window, Asf 3.92", "window", 3.92, 0, N),
    KROW("window, Asf 3.94", "window", 3.94, 0, N),
    KROW("window, Asf 4.00", "window", 4.00, 0, N),
    KROW("window, Asf 4.05", "window", 4.05, 0, N),
    KROW("window, Asf 4.10", "window", 4.10, 0, N),
    KROW("open-loop, estimate reported", "open-loop", 0, 1, N),
    KROW("open-loop, estimate used", "open-loop", 0, 2, N),
    KROW("window, estimate reported", "window", 0, 1, N),
    KROW("window, estimate used", "window", 0, 2, N),
    KROW("rls, estimate reported", "rls", 0, 1, N),
    KROW("rls, estimate used", "rls", 0, 2, N),
    TROW("highway, thesis rls, wander", "car-highway", "rls", 0, 0, 0),
    TROW("highway, thesis rls, steps", "car-highway", "rls", 0, 0, 1),
    TROW("highway 310-370 out, thesis limit-relearn, wander", "car-highway", "limit-relearn", 310, 370, 0),
    TROW("highway 310-370 out, thesis limit-relearn, steps", "car-highway", "limit-relearn", 310, 370, 1),
    TROW("ultralight 60-90 out, thesis limit-nudge, wander", "ultralight", "limit-nudge", 60, 90, 0),
    TROW("ultralight 60-90 out, thesis limit-nudge, steps", "ultralight", "limit-nudge", 60, 90, 1),
    PROW("highway, window + gyro, wander", "car-highway", "window", 3, 0, 0, 0, 0, 0, 0),
    CROW("highway, car profile, wander", "car-highway", 0, 0, 0),
    PROW("highway, window + gyro, steps", "car-highway", "window", 3, 0, 0, 0, 0, 0, 1),
    CROW("highway, car profile, steps", "car-highway", 0, 0, 1),
    PROW("highway 310-370 out, window + gyro, wander", "car-highway", "window", 3, 0, 0, 0, 310, 370, 0),
    CROW("highway 310-370 out, car profile, wander", "car-highway", 310, 370, 0),
    PROW("highway 310-370 out, window + gyro, steps", "car-highway", "window", 3, 0, 0, 0, 310, 370, 1),
    CROW("highway 310-370 out, car profile, steps", "car-highway", 310, 370, 1),
    JROW("highway, car profile without gyro, wander", "car-highway", 0, 0, 0),
    JROW("highway, car profile without gyro, steps", "car-highway", 0, 0, 1),
    JROW("highway 310-370 out, car profile without gyro, wander", "car-highway", 310, 370, 0),
    JROW("highway 310-370 out, car profile without gyro, steps", "car-highway", 310, 370, 1),
    PROW("hilly 310-370 out, window + gyro, steps", "car-hilly", "window", 3, 0, 0, 0, 310, 370, 1),
    CROW("hilly 310-370 out, car profile, steps", "car-hilly", 310, 370, 1),
    PROW("ultralight 60-90 out, window + gyro, wander", "ultralight", "window", 3, 0, 0, 0, 60, 90, 0),
    PROW("ultralight 60-90 out, ultralight profile, wander", "ultralight", "window", 40, 1, 0, 0.075, 60, 90, 0),
    PROW("ultralight 60-90 out, window + gyro, steps", "ultralight", "window", 3, 0, 0, 0, 60, 90, 1),
    PROW("ultralight 60-90 out, ultralight profile, steps", "ultralight", "window", 40, 1, 0, 0.075, 60, 90, 1),
};
#undef N

/* The real comma2k19 minute, imported once (rows of scenario "comma2k19"); NULL until then. */
static const char *comma_log;

/* The replay options of a row. */
static void row_opts(const row_t *row, const extras_t *x, oa_run_opts_t *o)
{
    oa_run_default_opts(o);
    o->strategy = row->strategy;
    if (row->window_s > 0) {
        o->have_window = 1, o->window_s = row->window_s;
    }
    if (row->limit_mps > 0) {
        o->have_limit = 1, o->limit_mps = row->limit_mps;
    }
    if (row->gain > 0) {
        o->have_gain = 1, o->gain = row->gain;
    }
    if (row->asf > 0) {
        o->have_asf = 1, o->asf = row->asf;
    }
    o->three_state = row->three_state;
    o->grade = x->grade;
    o->gate_sigmas = x->gate_sigmas;
    o->sigma_noise_mps2 = x->sigma_noise_mps2;
    o->gyro = x->gyro;
    o->zupt = x->zupt;
    o->latency_est = x->latency_est;
    if (x->lambda > 0) {
        o->have_lambda = 1, o->lambda = x->lambda;
    }
    o->gyro_deadband_dps = x->gyro_deadband_dps;
    o->process_noise_mps2 = x->process_noise_mps2;
    o->close_on_velocity = x->close_on_velocity;
    o->jump_sigmas = x->jump_sigmas;
    o->window_slide = x->window_slide;
    o->asf_est = x->asf_est;
    o->gps_accel_max_mps2 = x->gps_accel_max_mps2;
}

/* Simulate the row's drive into memory and replay it (or replay the imported real log). */
static int run_row(const row_t *row, const extras_t *x, oa_run_result_t *res, char *err, size_t errcap)
{
    if (strcmp(row->scenario, "comma2k19") == 0) {
        if (comma_log == NULL) {
            snprintf(err, errcap, "the comma2k19 minute could not be imported (--data DIR)");
            return -1;
        }
        oa_run_opts_t o;
        row_opts(row, x, &o);
        return oa_run_replay_file(comma_log, &o, res, NULL, err, errcap) == OA_RUN_OK ? 0 : -1;
    }
    oa_sim_options_t so;
    if (oa_sim_default_options(&so, row->scenario) != 0) {
        snprintf(err, errcap, "unknown scenario '%s'", row->scenario);
        return -1;
    }
    /* thesis 4.4: the car analysis starts after the N->D gear change at 12 s, so the town
     * drives are cut there (the open-loop bias is then learned in gear, as the thesis' -0.18) */
    if ((strcmp(row->scenario, "car-level") == 0 || strcmp(row->scenario, "car-tilt") == 0) && x->skip_s < 0) {
        so.skip_s = 12.0;
        so.seconds -= 12.0;
    }
    if (row->seconds > 0) {
        so.seconds = row->seconds;
    }
    so.seed = row->seed;
    so.gps_spike_every = x->spike_every;
    so.write_gyro = x->gyro;
    if (x->steps_only) {
        so.bias_wander_mps2 = 0.0;
    }
    if (x->asf_true > 0) {
        so.asf_true = x->asf_true;
    }
    if (x->outage_to_s > x->outage_from_s) {
        so.outages[0].from_s = x->outage_from_s;
        so.outages[0].to_s = x->outage_to_s;
        so.n_outages = 1;
    }
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    if (mem == NULL || oa_sim_write(&so, mem) != 0 || fclose(mem) != 0) {
        snprintf(err, errcap, "simulation failed");
        free(buf);
        return -1;
    }
    oa_run_opts_t o;
    row_opts(row, x, &o);
    /* the highway drive is not cut (its tilt steps are at drive time); its figures start
     * after the gear change too */
    if (strcmp(row->scenario, "car-highway") == 0 || strcmp(row->scenario, "car-hilly") == 0) {
        o.eval_from_s = 12.0;
    }
    int rc = oa_run_replay_mem(row->scenario, buf, len, &o, res, NULL, err, errcap);
    free(buf);
    return rc == OA_RUN_OK ? 0 : -1;
}

static void cell(char *out, size_t cap, double ours, double thesis, const char *fmt)
{
    char a[32], b[32];
    snprintf(a, sizeof a, fmt, ours);
    if (isnan(thesis)) {
        snprintf(b, sizeof b, "-");
    } else {
        snprintf(b, sizeof b, fmt, thesis);
    }
    snprintf(out, cap, "%s / %s", a, b);
}

static void header(const row_t *row, int md)
{
    printf("\n%s%s\n", md ? "#### " : "", row->section);
    if (md) {
        printf("\n| run |");
    } else {
        printf("  %-26s", "run (ours / thesis)");
    }
    const char *names[] = {"v RSS m/s", "pos RSS m", "resets", "bias mean", "bias RMS", "bias slope m/s^3",
                           "v err vs truth RMS m/s", "v err max m/s", "outage v max m/s", "outage dist max m",
                           "within 1 sigma", "within 2 sigma", "latency est s", "Asf est +- 1 sigma",
                           "excited/low/jumps"};
    unsigned masks[] = {COL_V, COL_POS, COL_RESETS, COL_BIAS, COL_BIAS, COL_SLOPE, COL_TRUTH, COL_OUTAGE, COL_OUTAGE,
                        COL_OUTAGE, COL_SIGMA, COL_SIGMA, COL_LATENCY, COL_ASF, COL_ASF};
    const int n_cols = (int)(sizeof masks / sizeof masks[0]);
    for (int k = 0; k < n_cols; k++) {
        if (row->cols & masks[k]) {
            printf(md ? " %s |" : " %-18s", names[k]);
        }
    }
    printf("\n");
    if (md) {
        printf("|---|");
        for (int k = 0; k < n_cols; k++) {
            if (row->cols & masks[k]) {
                printf("---|");
            }
        }
        printf("\n");
    }
}

/* Import the comma2k19 minute of data_dir into a temporary log (comma_log); 0 on success. */
static int import_comma(const char *data_dir, char *path, size_t cap)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(path, cap, "%s/oneaxis-tables-XXXXXX", tmp != NULL ? tmp : "/tmp");
    int fd = mkstemp(path);
    if (fd < 0) {
        return -1;
    }
    close(fd);
    char dir[512];
    snprintf(dir, sizeof dir, "%s/comma2k19-rav4", data_dir);
    char *args[] = {"import", "comma2k19", dir, "-o", path, NULL};
    if (oa_cmd_import(5, args) != 0) {
        remove(path);
        return -1;
    }
    comma_log = path;
    return 0;
}

const oa_opt_t oa_opts_tables[] = {
    {"--markdown", NULL, "the tables as Markdown", NULL},
    {"--only", "TEXT", "only the tables whose title contains TEXT", NULL},
    {"--data", "DIR", "the shared data folder (default: ONEAXIS_DATA or /work/shared/data)", NULL},
    {"--help", NULL, "this help", NULL},
    {NULL, NULL, NULL, NULL},
};

int oa_cmd_tables(int argc, char **argv)
{
    int md = 0;
    const char *only = NULL;
    const char *data_dir = oa_shared_data();
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            oa_args_help(stdout, usage, oa_opts_tables);
            return 0;
        } else if (strcmp(argv[i], "--markdown") == 0) {
            md = 1;
        } else if (strcmp(argv[i], "--only") == 0) {
            if ((only = oa_arg_value(argc, argv, &i, "tables", usage)) == NULL) {
                return 2;
            }
        } else if (strcmp(argv[i], "--data") == 0) {
            if ((data_dir = oa_arg_value(argc, argv, &i, "tables", usage)) == NULL) {
                return 2;
            }
        } else {
            return oa_arg_fail("tables", usage, "unknown option '%s'", argv[i]);
        }
    }
    const char *last = NULL;
    int failures = 0, ran = 0;
    oa_progress("tables", "starting");
    static const extras_t none = {NULL, 0, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    const size_t n_thesis = sizeof rows / sizeof rows[0];
    const size_t n_beyond = sizeof beyond_rows / sizeof beyond_rows[0];
    char comma_path[512];
    for (size_t r = 0; r < n_beyond && comma_log == NULL; r++) {
        const row_t *row = &beyond_rows[r].row;
        if (strcmp(row->scenario, "comma2k19") == 0 &&
            (only == NULL || strstr(row->section, only) != NULL || strstr(row->label, only) != NULL) &&
            import_comma(data_dir, comma_path, sizeof comma_path) != 0) {
            fprintf(stderr, "oneaxis tables: cannot import %s/comma2k19-rav4 (--data DIR)\n", data_dir);
            break;
        }
    }
    for (size_t r = 0; r < n_thesis + sizeof beyond_rows / sizeof beyond_rows[0]; r++) {
        const row_t *row = r < n_thesis ? &rows[r] : &beyond_rows[r - n_thesis].row;
        const extras_t *x = r < n_thesis ? &none : &beyond_rows[r - n_thesis].x;
        if (only != NULL && strstr(row->section, only) == NULL && strstr(row->label, only) == NULL) {
            continue;
        }
        if (last == NULL || strcmp(last, row->section) != 0) {
            header(row, md);
            last = row->section;
        }
        oa_run_result_t res;
        char err[400];
        oa_progress("tables", "%s: %s (row %zu of %zu)", row->section, row->label, r + 1, n_thesis + n_beyond);
        int row_rc = run_row(row, x, &res, err, sizeof err);
        oa_progress_done();
        if (row_rc != 0) {
            fprintf(stderr, "oneaxis tables: %s: %s\n", row->label, err);
            failures++;
            continue;
        }
        ran++;
        const oa_fom_result_t *f = &res.fom;
        char c[80];
        printf(md ? "| %s |" : "  %-26s", row->label);
        if (row->cols & COL_V) {
            cell(c, sizeof c, f->v_rss_mps, row->v_rss, "%.2f");
            printf(md ? " %s |" : " %-18s", c);
        }
        if (row->cols & COL_POS) {
            cell(c, sizeof c, f->pos_rss_m, row->pos_rss, "%.2f");
            printf(md ? " %s |" : " %-18s", c);
        }
        if (row->cols & COL_RESETS) {
            cell(c, sizeof c, (double)f->resets, row->resets, "%.0f");
            printf(md ? " %s |" : " %-18s", c);
        }
        if (row->cols & COL_BIAS) {
            cell(c, sizeof c, f->bias_mean, row->bias_mean, "%.2f");
            printf(md ? " %s |" : " %-18s", c);
            cell(c, sizeof c, f->bias_rms, row->bias_rms, "%.2f");
            printf(md ? " %s |" : " %-18s", c);
        }
        if (row->cols & COL_SLOPE) {
            cell(c, sizeof c, f->bias_rate_mean, row->slope, "%.4f");
            printf(md ? " %s |" : " %-18s", c);
        }
        if (row->cols & COL_TRUTH) {
            snprintf(c, sizeof c, "%.2f", f->v_err_rms_mps);
            printf(md ? " %s |" : " %-18s", c);
        }
        if (row->cols & COL_OUTAGE) {
            snprintf(c, sizeof c, "%.2f", f->v_err_max_mps);
            printf(md ? " %s |" : " %-18s", c);
            if (f->have_outage) {
                snprintf(c, sizeof c, "%.2f", f->outage_v_err_max_mps);
                printf(md ? " %s |" : " %-18s", c);
                snprintf(c, sizeof c, "%.1f", f->outage_pos_err_max_m);
            } else {
                snprintf(c, sizeof c, "-");
                printf(md ? " %s |" : " %-18s", c);
            }
            printf(md ? " %s |" : " %-18s", c);
        }
        if (row->cols & COL_SIGMA) {
            snprintf(c, sizeof c, "%.3f", f->sigma1_cover);
            printf(md ? " %s |" : " %-18s", c);
            snprintf(c, sizeof c, "%.3f", f->sigma2_cover);
            printf(md ? " %s |" : " %-18s", c);
        }
        if (row->cols & COL_LATENCY) {
            snprintf(c, sizeof c, "%.1f", res.latency_est_s);
            printf(md ? " %s |" : " %-18s", c);
        }
        if (row->cols & COL_ASF) {
            if (x->asf_est == OA_ASF_EST_OFF) {
                snprintf(c, sizeof c, "-");
            } else if (isnan(res.asf_est)) {
                snprintf(c, sizeof c, "n/r (k %.3f)", res.asf_est_k_last);
            } else {
                snprintf(c, sizeof c, "%.3f +- %.3f", res.asf_est, res.asf_est_sigma);
            }
            printf(md ? " %s |" : " %-18s", c);
            if (x->asf_est == OA_ASF_EST_OFF) {
                snprintf(c, sizeof c, "-");
            } else {
                snprintf(c, sizeof c, "%u/%u/%u", res.asf_est_updates, res.asf_est_low_excitation,
                         res.asf_est_bias_jumps);
            }
            printf(md ? " %s |" : " %-18s", c);
        }
        printf("\n");
    }
    if (comma_log != NULL) {
        remove(comma_log);
        comma_log = NULL;
    }
    if (ran == 0 && failures == 0) {
        return oa_arg_fail("tables", usage, "no row matches '%s'", only ? only : "");
    }
    return failures ? 1 : 0;
}
