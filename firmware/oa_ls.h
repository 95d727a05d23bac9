/*
 * oa_ls.h - windowed batch least squares for the accelerometer bias (thesis 3.1.1-3.1.2).
 *
 * Each GPS epoch j gives a speed z_j valid at sample tick k_j, and the caller passes the
 * running sum of measured accelerations A(k_j) = sum_{i<k_j} a_i (Q32 m/s^2, no dt) at that
 * tick. Over the observations of a window, referenced to its first tick k_0 (k' = k - k_0):
 *
 *     z_j = V0 + (A_j - A_0)/rate - b*k'/rate [- bdot*k'^2/(2 rate^2)]
 *
 * The solver multiplies through by rate, so with y'_j = rate*z_j - (A_j - A_0) and
 * H_j = [1, k', k'^2] the normal matrix M = sum H^T H holds the exact integers
 * n, sum k', ..., sum k'^4 and the unknowns are w = [rate*V0, -b, -bdot/(2 rate)] in Q32.
 * M is inverted exactly (adjugate and determinant in 128 bits); N = sum H^T r is formed
 * from the exact integer residual r = y' - H w*; x_hat = adj(M) N / det; w* += x_hat until
 * |x_hat| <= epsilon (bounded). With exact arithmetic the 2-state solve lands on the
 * correctly rounded answer in the first step and confirms it in the second. When a 3-state
 * product would pass 2^126 the solver right-shifts N for that step (a scaled step) and the
 * next iteration refines what the shift dropped. docs/estimation.md has the derivation.
 */
#ifndef OA_LS_H
#define OA_LS_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_fix.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Batch LS: longest span of one solve, ticks; older observations are left out. Bounds the
 * integer moments (sum of k^4 < 2^46) so every product of the solver fits in 128 bits. */
#ifndef OA_LS_SPAN_MAX_TICKS
#define OA_LS_SPAN_MAX_TICKS 1023
#endif

/* Batch LS: iteration bound and convergence threshold |x_hat| <= eps, Q32 LSBs (thesis 3.1.2). */
#ifndef OA_LS_MAX_ITERATIONS
#define OA_LS_MAX_ITERATIONS 8
#endif
#ifndef OA_LS_EPSILON_Q32
#define OA_LS_EPSILON_Q32 4
#endif
#if OA_LS_SPAN_MAX_TICKS > 1023
#error "OA_LS_SPAN_MAX_TICKS above 1023 overflows the solver's 128-bit moments (sum of k^4 < 2^46)"
#endif
#if OA_LS_WINDOW_MAX_S * OA_SAMPLE_RATE_HZ > OA_LS_SPAN_MAX_TICKS
#error "OA_LS_WINDOW_MAX_S at OA_SAMPLE_RATE_HZ is longer than one solve's span (OA_LS_SPAN_MAX_TICKS)"
#endif
#if OA_LS_MAX_ITERATIONS < 1
#error "OA_LS_MAX_ITERATIONS must be at least 1"
#endif

/* Solver settings. */
typedef struct {
    uint8_t states;          /* 2: [V0, b]; 3: [V0, b, bdot] */
    uint8_t sample_rate_hz;  /* ticks per second, 1..100 */
    uint8_t max_iterations;  /* 1..OA_LS_MAX_ITERATIONS */
    oa_q32_t epsilon;        /* convergence threshold on |x_hat|, Q32 of the scaled unknowns */
} oa_ls_config_t;

/* One stored observation. */
typedef struct {
    uint32_t tick;           /* sample tick the GPS speed is valid at */
    oa_q32_t gps_speed_mps;  /* GPS speed, m/s */
    oa_q32_t accel_sum;      /* A(tick): sum of measured accelerations before tick, m/s^2 */
} oa_ls_obs_t;

/* The caller-owned solver: a ring of the last OA_LS_EPOCHS_MAX observations and counters. */
typedef struct {
    oa_ls_config_t cfg;
    oa_ls_obs_t obs[OA_LS_EPOCHS_MAX];
    uint8_t head;            /* index of the next slot to write */
    uint8_t count;           /* observations held */
    uint32_t solves;         /* successful solves */
    uint32_t singular;       /* solves refused: too few epochs or singular M */
    uint32_t not_converged;  /* solves that hit max_iterations before epsilon */
    uint32_t rejected_order; /* observations refused: tick not after the previous one */
    uint32_t fix_flags;      /* OA_FIX_* raised by any solve, sticky */
} oa_ls_t;

/* What a solve found. speed_mps is V at ref_tick; propagate it with oa_ls_speed_at. */
typedef struct {
    uint32_t ref_tick;          /* first tick of the window (k_0) */
    oa_q32_t ref_accel_sum;     /* A(k_0) */
    oa_q32_t speed_mps;         /* V0 = speed at ref_tick, m/s */
    oa_q32_t bias_mps2;         /* b (at ref_tick with the 3-state model), m/s^2 */
    oa_q32_t bias_rate_mps3;    /* bdot, m/s^3 (0 with 2 states) */
    oa_q32_t residual_var;      /* a-posteriori variance of one GPS speed, (m/s)^2; -1 when n == states */
    oa_q32_t speed_var_gain;    /* var(V0) / sigma^2, dimensionless (adj00/det) */
    oa_q32_t bias_var_gain;     /* var(b) / sigma^2, 1/s^2 (rate^2 adj11/det) */
    uint8_t epochs;             /* observations used */
    uint8_t iterations;         /* iterations run */
    bool converged;             /* |x_hat| <= epsilon reached */
} oa_ls_result_t;

/* Fill cfg with the defaults: 2 states, OA_SAMPLE_RATE_HZ, OA_LS_MAX_ITERATIONS, OA_LS_EPSILON_Q32. */
void oa_ls_default_config(oa_ls_config_t *cfg);

/* Check cfg and empty ls. OA_ERR_INVAL for states not 2/3, rate 0 or > 100, iterations 0 or too many, epsilon < 0. */
oa_err_t oa_ls_init(oa_ls_t *ls, const oa_ls_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_ls_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_ls_check_config(const oa_ls_config_t *cfg, oa_init_error_t *why);
#endif

/* Forget every stored observation (counters stay). */
void oa_ls_clear(oa_ls_t *ls);

/* Store an observation, dropping the oldest when full. A tick not after the newest stored
 * one is refused with OA_ERR_INVAL and counted in rejected_order. */
oa_err_t oa_ls_add(oa_ls_t *ls, uint32_t tick, oa_q32_t gps_speed_mps, oa_q32_t accel_sum);

/* Observations held. */
uint8_t oa_ls_count(const oa_ls_t *ls);

/* Solve over the newest `epochs` observations (fewer if fewer are held or older ones fall
 * outside OA_LS_SPAN_MAX_TICKS). Fewer than `states` observations or a singular M:
 * OA_ERR_SINGULAR, counted, *out untouched. A saturated intermediate: OA_ERR_RANGE,
 * counted in fix_flags, *out untouched. */
oa_err_t oa_ls_solve(oa_ls_t *ls, uint8_t epochs, oa_ls_result_t *out);

/* Speed at `tick` implied by a solve, given A(tick): V0 + (A - A0 - b k' - bdot k'^2/(2 rate))/rate. */
oa_q32_t oa_ls_speed_at(const oa_ls_result_t *res, uint8_t sample_rate_hz, uint32_t tick,
                        oa_q32_t accel_sum, uint32_t *flags);

#endif /* OA_LS_H */
