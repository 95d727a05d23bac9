/*
 * lib_sim.h - the drive simulator: a known truth (speed, distance, bias) and what the
 * board's sensors would have made of it, written in the log format (docs/log-format.md).
 * Host code; deterministic for a seed (its own PRNG, never rand()).
 */
#ifndef LIB_SIM_H
#define LIB_SIM_H

#include <stdint.h>
#include <stdio.h>

#define OA_SIM_MAX_OUTAGES 8

typedef struct {
    double from_s;
    double to_s;
} oa_sim_interval_t;

/* Everything a run depends on; oa_sim_default_options() fills the scenario's defaults. */
typedef struct {
    const char *scenario;     /* car-level, car-tilt, car-highway, car-hilly, ultralight */
    double seconds;           /* length of the log */
    double skip_s;            /* the log starts this far into the drive (thesis 4.4: after the gear change) */
    uint64_t seed;
    oa_sim_interval_t outages[OA_SIM_MAX_OUTAGES]; /* receiver reports no fix (receive time, log time) */
    int n_outages;
    double accel_noise_mps2;  /* white noise of the sensor, 1 sigma */
    double gps_vel_noise_mps; /* per-axis velocity noise of the receiver, 1 sigma */
    double gps_latency_s;     /* velocity in a sentence received at t is the truth at t - latency; 0..60 s
                               * (what M gps_latency_ms can say): oa_sim_write refuses others */
    double asf_true;          /* the part's true scale factor, m/s^2 per volt (3.92 nominal) */
    int write_truth;          /* T records */
    int write_gyro;           /* G records: the pitch-rate gyro's record before each sample */
    int write_pps;            /* P records: the receiver's PPS edge at each whole second it has a fix */
    int gps_spike_every;      /* every Nth fix (from 20 s) reports 20 m/s too fast (multipath); 0: none */
    double bias_wander_mps2;  /* 1 sigma of the in-gear bias wander (Gauss-Markov); 0: steps only */
    double bias_wander_tau_s; /* its correlation time */
    double gyro_noise_dps;    /* white noise of one gyro record, deg/s (0.025: the thesis' part) */
    double gyro_bias_dps;     /* a constant gyro drift, deg/s (0 by default) */
    double start_utc_s;       /* the receiver's UTC at drive time 0, seconds of day (03:20:00 = 12000 by
                               * default); the UTC wraps at midnight and the RMC date (14 May 2002 on
                               * the first day) advances, so a day-long drive keeps valid times */
} oa_sim_options_t;

/* The scenario names, NULL-terminated, for usage text and the tables. */
extern const char *const oa_sim_scenarios[];

/* Defaults for a scenario: 0, or -1 for an unknown name. */
int oa_sim_default_options(oa_sim_options_t *opt, const char *scenario);

/* Write the whole log to out. 0, or -1 on a write error. */
int oa_sim_write(const oa_sim_options_t *opt, FILE *out);

/* The simulator's PRNG (xoshiro256** seeded by splitmix64; never libc rand), also used by
 * the importers' optional receiver noise so a seed gives the same stream everywhere. */
typedef struct {
    uint64_t s[4];
    int have_spare;
    double spare;
} oa_sim_rng_t;

void oa_sim_rng_seed(oa_sim_rng_t *r, uint64_t seed);
uint64_t oa_sim_rng_next(oa_sim_rng_t *r);
double oa_sim_rng_gauss(oa_sim_rng_t *r); /* N(0, 1) */

#define OA_SIM_SENTENCE_MAX 128

/* One receiver fix as the simulated Garmin reports it. */
typedef struct {
    double utc_s;         /* UTC seconds of day (printed as whole seconds) */
    int valid;            /* 0: no fix (empty GGA/RMC fields, no PGRMV) */
    double lat_deg, lon_deg, alt_m;
    int sats;
    double ve_mps, vn_mps, vu_mps; /* east, north, up velocity (PGRMV; RMC speed and course from it) */
    const char *date_ddmmyy;       /* the RMC date field */
} oa_sim_fix_t;

/* $GPGGA, $GPRMC and (valid fixes only) $PGRMV with checksums; returns how many (2 or 3).
 * Each is sent oa_sim_fix_offsets_us[k] after the first, as a GPS 25 at 38400 baud does. */
int oa_sim_fix_sentences(const oa_sim_fix_t *fix, char s[3][OA_SIM_SENTENCE_MAX]);
extern const uint32_t oa_sim_fix_offsets_us[3];


#endif /* LIB_SIM_H */
