/*
 * oa_rls.h - recursive least squares with exponential forgetting for [speed, bias].
 *
 * State x = [V(t_obs), b]: V is the speed at the tick of the last observation, b the
 * accelerometer bias (measured = true + b). Between observations, with the known input
 * dA = A(k) - A(k_prev) (sum of measured accelerations) and dt = (k - k_prev)/rate:
 *     V <- V + (dA - b*(k - k_prev))/rate,   P <- F P F^T / lambda + Q,   F = [[1, -dt], [0, 1]]
 * (Q from the optional process noise: zero, the plain RLS of the thesis' path; with lambda 1
 * and Q set, a Kalman filter whose P is the honest covariance of the estimate)
 * then the GPS speed z (H = [1, 0], variance r) updates x and P in Joseph form.
 *
 * Covariance format: Q8.56 in int64 (range +-128, resolution 1.4e-17). Why not Q32: at
 * steady state with lambda = 0.99 the bias variance is ~2.5e-9 (m/s^2)^2, which Q32
 * (2.3e-10) would hold to 3 bits and Q16.48 to 20 bits; the bias is a sum of gains times
 * innovations, so the gains' relative error shows up in it directly (Q16.48 gave 5e-8
 * m/s^2 against the tests/reference model at lambda 0.99, Q8.56 gives 1e-10). The price is the
 * range: a speed variance above 128 (m/s)^2 (an outage of minutes) saturates, and P is
 * re-initialised as below. Only P00, P01, P11 are stored, so P is symmetric
 * by construction; after each step the diagonal is floored, det = P00 P11 - P01^2 is
 * checked exactly in 128 bits, and P01 is shrunk (bounded) until det > 0. If that or a
 * saturation fails, P is re-initialised, `reinits` counts it and `cov_reinit` is set.
 */
#ifndef OA_RLS_H
#define OA_RLS_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_fix.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* RLS: forgetting factor lambda, parts per million (0.8: a memory of ~5 epochs, so a 2.5 m/s^2 tilt step is tracked within seconds; docs/estimation.md compares 0.5-0.99). */
#ifndef OA_RLS_LAMBDA_PPM
#define OA_RLS_LAMBDA_PPM 800000
#endif

/* RLS: GPS velocity 1 sigma, mm/s (r = sigma^2, default (0.05 m/s)^2). */
#ifndef OA_RLS_GPS_SIGMA_MMPS
#define OA_RLS_GPS_SIGMA_MMPS 50
#endif

/* RLS: initial 1 sigma of speed (mm/s) and bias (mm/s^2). */
#ifndef OA_RLS_INIT_SPEED_SIGMA_MMPS
#define OA_RLS_INIT_SPEED_SIGMA_MMPS 1000
#endif
#ifndef OA_RLS_INIT_BIAS_SIGMA_MMPS2
#define OA_RLS_INIT_BIAS_SIGMA_MMPS2 1000
#endif

/* Fraction bits of the covariance entries. */
#define OA_RLS_COV_FRAC 56

/* Filter settings. */
typedef struct {
    uint8_t sample_rate_hz;         /* ticks per second, 1..100 */
    oa_q32_t lambda;                /* forgetting factor, (0.5, 1] */
    oa_q32_t gps_sigma_mps;         /* GPS speed 1 sigma, m/s (r = sigma^2), (0, 8] */
    oa_q32_t init_speed_sigma_mps;  /* initial speed 1 sigma, m/s, (0, 8] */
    oa_q32_t init_bias_sigma_mps2;  /* initial bias 1 sigma, m/s^2, (0, 8] */
    /* Process noise, which makes the filter a Kalman filter (0 and 0: plain RLS, the default).
     * accel_noise_mps2: white noise of one sample, m/s^2 (the speed random-walks by
     * accel_noise/rate per tick); bias_walk_mps2: bias random walk, m/s^2 per sqrt(s). [0, 8] */
    oa_q32_t accel_noise_mps2;
    oa_q32_t bias_walk_mps2;
    /* Bias jumps (the thesis: the bias does not drift but jumps with shocks and tilt): after
     * OA_RLS_JUMP_EPOCHS innovations of one sign in a row beyond jump_sigmas sqrt(P00 + r), speed
     * and bias variances are re-opened to their initial values, so the jump is learnt in a few
     * epochs and the sigma says so; the first large innovation is held back (not applied), so a
     * lone outlier neither pulls the state nor counts; 0: off (default), 1..20. */
    uint8_t jump_sigmas;
} oa_rls_config_t;

/* Consecutive large innovations that make a bias jump (one alone is an outlier). */
#define OA_RLS_JUMP_EPOCHS 2u

/* The caller-owned filter. P entries are Q8.56. */
typedef struct {
    oa_rls_config_t cfg;
    bool started;            /* first observation seen */
    uint32_t tick;           /* tick of the last observation */
    oa_q32_t accel_sum;      /* A(tick) of the last observation */
    oa_q32_t speed_mps;      /* V at tick, m/s */
    oa_q32_t bias_mps2;      /* b, m/s^2 */
    int64_t p00, p01, p11;   /* covariance, Q8.56: (m/s)^2, m^2/s^3, (m/s^2)^2 */
    int64_t r_cov;           /* GPS variance, Q8.56 */
    int64_t inv_lambda;      /* 1/lambda, Q8.56 */
    int64_t q_speed_per_tick; /* process noise: speed variance per tick, Q8.56 */
    int64_t q_bias_per_s;    /* process noise: bias variance per second, Q8.56 */
    uint32_t updates;        /* observations used */
    uint32_t reinits;        /* covariance re-initialisations */
    uint32_t det_repairs;    /* steps where P01 had to be shrunk to keep det > 0 */
    uint32_t jumps;          /* bias jumps detected (jump_sigmas) */
    uint32_t jump_held;      /* observations held back as a possible outlier or the start of a jump */
    uint8_t jump_run;        /* large innovations of one sign in a row so far */
    bool jump_positive;      /* their sign */
    uint32_t rejected_order; /* observations refused: tick not after the last one */
    uint32_t fix_flags;      /* OA_FIX_* raised, sticky */
    bool cov_reinit;         /* the last update re-initialised P */
} oa_rls_t;

/* Fill cfg: OA_SAMPLE_RATE_HZ, lambda OA_RLS_LAMBDA_PPM, sigmas from oa_config.h. */
void oa_rls_default_config(oa_rls_config_t *cfg);

/* Check cfg and reset rls (no observation yet). OA_ERR_INVAL for a value out of range. */
oa_err_t oa_rls_init(oa_rls_t *rls, const oa_rls_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_rls_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_rls_check_config(const oa_rls_config_t *cfg, oa_init_error_t *why);
#endif

/* Use one GPS speed valid at `tick`, with A(tick). The first call sets V = z, b = 0 and the
 * initial P. A tick not after the last one: OA_ERR_INVAL, counted in rejected_order. */
oa_err_t oa_rls_update(oa_rls_t *rls, uint32_t tick, oa_q32_t accel_sum, oa_q32_t gps_speed_mps);

/* sqrt(P00), m/s (Q32). */
oa_q32_t oa_rls_speed_sigma(const oa_rls_t *rls);

/* sqrt(P11), m/s^2 (Q32). */
oa_q32_t oa_rls_bias_sigma(const oa_rls_t *rls);

/* true when P is symmetric positive definite: P00 > 0, P11 > 0, P00 P11 - P01^2 > 0 (exact). */
bool oa_rls_cov_valid(const oa_rls_t *rls);

#endif /* OA_RLS_H */
