/*
 * oa_asf.h - the accelerometer scale-factor error k estimated from GPS speed, jointly with
 * the bias (issue 9 item 5; the thesis holds Asf at the factory 3.92 m/s^2 per volt).
 *
 * Model: true acceleration = measured (1 + k) - b, measured = the converted sample with the
 * assumed Asf. Between two GPS epochs valid at ticks t1 < t2 (dt = (t2 - t1)/rate) the
 * accelerometer's own velocity change is u = sum of the measured samples of [t1, t2) / rate
 * and the GPS speed changed by dz, so
 *     r = dz - u = k u - b dt + e.
 * A 2-state Kalman filter (state k, b; covariance form, 2x2, Q32) takes one r per epoch:
 *   - k is a constant with a long exponential memory (P / lambda, lambda = 1 - 1/memory);
 *   - b is a random walk (bias_walk per epoch): the bias wanders with temperature and tilt;
 *   - k is observable only while the vehicle accelerates: an epoch whose GPS speed change is
 *     below excitation_min (per s) updates the bias alone (k held) and is counted in
 *     low_excitation;
 *   - a bias jump (a tilt step) is not a scale error: an innovation beyond gate_sigmas
 *     sigmas re-opens the bias (its variance back to the initial one, its correlation with k
 *     dropped) and updates the bias alone; counted in bias_jumps.
 * The samples are the raw converted ones (before any scale correction or grade term), kept
 * as running sums in the module's own history, so using k to correct the navigator does
 * not feed back into its own estimate.
 */
#ifndef OA_ASF_H
#define OA_ASF_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_fix.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Memory of k, epochs (P / lambda with lambda = 1 - 1/memory). */
#ifndef OA_ASF_MEMORY_EPOCHS
#define OA_ASF_MEMORY_EPOCHS 300
#endif
/* 1 sigma of the per-epoch residual dz - u, mm/s (GPS speed noise of two epochs plus one
 * second of sample noise; docs/estimation.md). */
#ifndef OA_ASF_RESID_SIGMA_MMPS
#define OA_ASF_RESID_SIGMA_MMPS 50
#endif
/* Prior 1 sigma of k (per mille) and of the bias (mm/s^2); bias random walk per epoch (mm/s^2). */
#ifndef OA_ASF_INIT_SIGMA_K_PERMILLE
#define OA_ASF_INIT_SIGMA_K_PERMILLE 100
#endif
#ifndef OA_ASF_INIT_SIGMA_BIAS_MMPS2
#define OA_ASF_INIT_SIGMA_BIAS_MMPS2 1000
#endif
#ifndef OA_ASF_BIAS_WALK_MMPS2
#define OA_ASF_BIAS_WALK_MMPS2 20
#endif
/* GPS speed change per second below which an epoch says nothing of k, mm/s^2. */
#ifndef OA_ASF_EXCITATION_MIN_MMPS2
#define OA_ASF_EXCITATION_MIN_MMPS2 200
#endif
/* Bias-jump gate, innovation sigmas; excited epochs and sigma of k (per mille) to report k;
 * epochs farther apart than this (ticks) start a new pair. */
#ifndef OA_ASF_GATE_SIGMAS
#define OA_ASF_GATE_SIGMAS 5
#endif
#ifndef OA_ASF_MIN_UPDATES
#define OA_ASF_MIN_UPDATES 20
#endif
#ifndef OA_ASF_REPORT_SIGMA_MAX_PERMILLE
#define OA_ASF_REPORT_SIGMA_MAX_PERMILLE 50
#endif
#ifndef OA_ASF_MAX_GAP_TICKS
#define OA_ASF_MAX_GAP_TICKS 30
#endif

/* Settings (oa_asf_default_config fills them from oa_config.h). */
typedef struct {
    uint8_t sample_rate_hz;     /* samples per second, 1..100 */
    uint8_t gate_sigmas;        /* bias-jump gate, innovation sigmas, 1..20 */
    uint8_t max_gap_ticks;      /* epochs farther apart only start a new pair, >= 1 */
    uint16_t memory_epochs;     /* forgetting of k: P grows by 1/memory per epoch, >= 2 */
    uint16_t min_updates;       /* k is reported once this many excited epochs were used */
    oa_q32_t resid_sigma_mps;   /* 1 sigma of r per epoch (GPS speed noise twice, latency), > 0 */
    oa_q32_t init_sigma_k;      /* prior 1 sigma of k (dimensionless), > 0 */
    oa_q32_t init_sigma_bias_mps2; /* prior 1 sigma of b, > 0 */
    oa_q32_t bias_walk_mps2;    /* bias random walk per epoch, 1 sigma, >= 0 */
    oa_q32_t excitation_min_mps2; /* |dz| / dt below this: k not observable (low excitation), >= 0 */
    oa_q32_t report_sigma_max;  /* k reported only while its sigma is at most this, > 0 */
} oa_asf_config_t;

/* The estimator: caller-owned, filled by oa_asf_init. */
typedef struct {
    oa_asf_config_t cfg;
    oa_q32_t sum_hist[OA_ASF_HISTORY_TICKS]; /* A(t), the sum of samples before tick t, at t % N */
    oa_q32_t accel_sum;      /* A(tick) */
    uint32_t tick;           /* samples taken */
    bool have_prev;
    uint32_t prev_tick;      /* obs tick of the previous epoch */
    oa_q32_t prev_sum;       /* A(prev_tick) */
    oa_q32_t prev_speed_mps;
    oa_q32_t scale_err;      /* k */
    oa_q32_t bias_mps2;      /* b */
    oa_q32_t p_kk, p_kb, p_bb; /* covariance of (k, b) */
    oa_q32_t last_innovation_mps;
    uint32_t updates;        /* excited epochs that updated k and b */
    uint32_t low_excitation; /* epochs that updated only b: not enough acceleration */
    uint32_t bias_jumps;     /* epochs gated as a bias jump (b re-opened, k held) */
    uint32_t gaps;           /* pairs skipped: too far apart, or the tick is no longer buffered */
    uint32_t rejected;       /* epochs refused: after the current tick or not after the previous */
    uint32_t flags;          /* OA_FIX_* raised here (saturated, covariance clamped) */
} oa_asf_t;

/* Defaults from oa_config.h: memory 300 epochs, residual 0.05 m/s, prior k 0.1 and b 1 m/s^2,
 * walk 0.02 m/s^2, excitation 0.2 m/s^2, gate 5 sigmas, 20 updates and sigma 0.05 to report. */
void oa_asf_default_config(oa_asf_config_t *cfg);

/* Check cfg and start at tick 0 with k = b = 0 and the prior covariance. OA_ERR_INVAL for a
 * value out of range (see oa_asf_config_t). */
oa_err_t oa_asf_init(oa_asf_t *asf, const oa_asf_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_asf_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_asf_check_config(const oa_asf_config_t *cfg, oa_init_error_t *why);
#endif

/* One measured sample (m/s^2, bias and scale error included, before any correction);
 * advances the tick. At UINT32_MAX ticks the tick holds and SATURATED is flagged. */
void oa_asf_sample(oa_asf_t *asf, oa_q32_t accel_mps2);

/* One GPS speed valid at obs_tick (the navigator took it). OA_OK: the filter was updated
 * (k and b, or b alone for low excitation or a bias jump: see the counters). OA_ERR_EMPTY:
 * it only started a pair. OA_ERR_RANGE: after the current tick (rejected), or the pair is
 * too far apart or no longer buffered (gaps; it starts a new pair). OA_ERR_INVAL: not after
 * the previous epoch (rejected, nothing changed). */
oa_err_t oa_asf_epoch(oa_asf_t *asf, uint32_t obs_tick, oa_q32_t speed_mps);

/* k and its 1 sigma (either pointer may be NULL). Returns true when k is reportable: at
 * least min_updates excited epochs and sigma at most report_sigma_max. */
bool oa_asf_estimate(const oa_asf_t *asf, oa_q32_t *scale_err, oa_q32_t *sigma);

/* A measured sample corrected for the scale error ("use"): m + k (m - m0), with
 * m0 = b / (1 + k) the reading at zero true acceleration. The true acceleration is scaled by
 * (1 + k) and the zero reading is left where it was, so a bias a navigator learned before k
 * was known (open-loop, limit) stays right. The sample itself while k is not reportable. */
oa_q32_t oa_asf_correct(const oa_asf_t *asf, oa_q32_t accel_mps2, uint32_t *flags);

#endif /* OA_ASF_H */
