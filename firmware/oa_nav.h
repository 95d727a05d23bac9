/*
 * oa_nav.h - navigation: integrate corrected acceleration to speed and distance, and
 * correct them from delayed GPS speeds with one of six strategies (thesis 4.4).
 *
 * Time is the sample tick: after n calls of oa_nav_sample the state is at tick n. Per
 * sample (dt = 1/rate):
 *     speed(t+1)    = speed(t) + (a_t - b(t)) dt          (rectangle: a_t held over the tick)
 *     distance(t+1) = distance(t) + (speed(t) + speed(t+1)) dt / 2      (trapezoid)
 * with b(t) = b + bdot (t + 1/2 - t_b)/rate (bdot = 0 with the 2-state model): the bias of
 * a sample is taken at the middle of its tick, so k samples sum to b k + bdot k^2/(2 rate),
 * exactly the dt^2/2 term of the 3-state LS model. The solution reports b at the tick.
 *
 * A bounded delay buffer keeps, for the last OA_DELAY_BUFFER_SAMPLES ticks, the INS speed,
 * distance and each measured sample; A(t), the sum of measured accelerations before t, is
 * A(now) minus the samples since t (exact integer sums). A GPS speed valid at a
 * past tick is compared with the INS history at that tick; a correction re-seeds the speed
 * at that tick and re-integrates the buffer forward to now with the new bias, so speed and
 * distance since the observation carry the correction (distance before it stays).
 *
 * Strategies (names as on the command line):
 *   window        LS every N epochs over the last N s (N*rate+1 epochs) -> speed and bias
 *   open-loop     bias = mean of the first two window biases, then dead reckoning only
 *   limit         as open-loop, then at each epoch |V_ins(t_obs) - GPS| > L re-seeds from GPS
 *   limit-nudge   as limit, and at a breach bias += k (V_ins - V_gps)
 *   limit-relearn as limit, and at a breach LS over the last window re-seeds speed and bias
 *   rls           recursive LS with forgetting at every epoch (oa_rls)
 *   vehicle       the vehicle filter [speed, bias, scale error] at every epoch (oa_vkf): the
 *                 road profile (oneaxis --vehicle car|ultralight); the output speed is clamped
 *                 at 0 unless reversing is allowed (the state is not)
 * Every strategy seeds the speed from the first GPS epoch (not counted as a reset).
 *
 * Files: oa_nav.c integrates and dispatches; each strategy is its own file pair named after it
 * (oa_nav_window, oa_nav_open_loop, oa_nav_limit, oa_nav_rls, oa_nav_vehicle), as are the gate
 * (oa_nav_gate), zero-velocity updates (oa_nav_zupt) and the grade term (oa_nav_grade), each
 * owning its state (a sub-struct below); oa_nav_strategy.h is the interface between them.
 * Callers read the navigator through the functions and getters here, not its fields.
 */
#ifndef OA_NAV_H
#define OA_NAV_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_fix.h"
#include "oa_ls.h"
#include "oa_nav_strategy.h"
#include "oa_nav_gate.h"
#include "oa_nav_grade.h"
#include "oa_nav_limit.h"
#include "oa_nav_open_loop.h"
#include "oa_nav_rls.h"
#include "oa_nav_vehicle.h"
#include "oa_nav_window.h"
#include "oa_nav_zupt.h"
#include "oa_rls.h"
#include "oa_solution.h"
#include "oa_vkf.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Default batch-LS window, s (thesis 4.3 picks 3 s). */
#ifndef OA_LS_WINDOW_DEFAULT_S
#define OA_LS_WINDOW_DEFAULT_S 3
#endif
#if OA_LS_WINDOW_DEFAULT_S < 1 || OA_LS_WINDOW_DEFAULT_S > OA_LS_WINDOW_MAX_S
#error "OA_LS_WINDOW_DEFAULT_S must be 1..OA_LS_WINDOW_MAX_S (oa_nav_init would refuse the default)"
#endif

/* Navigation defaults: velocity-difference limit (mm/s) and bias nudge gain (per mille, 1/s). */
#ifndef OA_NAV_LIMIT_MMPS
#define OA_NAV_LIMIT_MMPS 1000
#endif
#ifndef OA_NAV_NUDGE_GAIN_PERMILLE
#define OA_NAV_NUDGE_GAIN_PERMILLE 150
#endif

/* Navigation: bias 1 sigma above which BIAS_UNCONVERGED stays set, mm/s^2. */
#ifndef OA_NAV_BIAS_SIGMA_MAX_MMPS2
#define OA_NAV_BIAS_SIGMA_MAX_MMPS2 100
#endif

/* Innovation gate (oa_nav, off by default): a GPS speed whose difference from the INS speed
 * at its tick passes gate_sigmas x sqrt(speed sigma^2 + GPS sigma^2), and the floor (mm/s),
 * is rejected; after OA_NAV_GATE_MAX_REJECTS in a row the next one is taken, so a real
 * change the estimator missed cannot lock GPS out. */
#ifndef OA_NAV_GATE_FLOOR_MMPS
#define OA_NAV_GATE_FLOOR_MMPS 2000
#endif
#ifndef OA_NAV_GATE_MAX_REJECTS
#define OA_NAV_GATE_MAX_REJECTS 1
#endif

/* Zero-velocity updates (oa_nav, off by default): stationary when the samples of the last
 * second spread by at most this much (mm/s^2, 1 sigma) and the last GPS speed (or, coasting,
 * the INS speed) is at most OA_NAV_ZUPT_SPEED_MMPS; the speed is then 0 with this sigma. */
#ifndef OA_NAV_ZUPT_ACCEL_SIGMA_MMPS2
#define OA_NAV_ZUPT_ACCEL_SIGMA_MMPS2 50
#endif
#ifndef OA_NAV_ZUPT_SPEED_MMPS
#define OA_NAV_ZUPT_SPEED_MMPS 300
#endif
#ifndef OA_NAV_ZUPT_SIGMA_MMPS
#define OA_NAV_ZUPT_SIGMA_MMPS 20
#endif

typedef enum {
    OA_STRATEGY_WINDOW,
    OA_STRATEGY_OPEN_LOOP,
    OA_STRATEGY_LIMIT,
    OA_STRATEGY_LIMIT_NUDGE,
    OA_STRATEGY_LIMIT_RELEARN,
    OA_STRATEGY_RLS,
    OA_STRATEGY_VEHICLE /* the vehicle filter (oa_vkf): --vehicle car, not one of the thesis' */
} oa_strategy_t;

/* Number of the thesis' strategies (for loops over all of them; the reference models and
 * Tables 4.x cover these six). */
#define OA_STRATEGY_COUNT 6
/* Every strategy the navigator knows, the vehicle filter included. */
#define OA_STRATEGY_ALL_COUNT 7

/* Run-time settings. */
typedef struct {
    oa_strategy_t strategy;
    uint8_t sample_rate_hz;   /* accelerometer samples per second, 1..100 */
    uint8_t window_s;         /* LS window, s, 1..OA_LS_WINDOW_MAX_S */
    oa_q32_t limit_mps;       /* velocity-difference limit L, m/s, > 0 */
    oa_q32_t nudge_gain;      /* k, 1/s, >= 0 */
    uint8_t bias_rate_state;  /* 1: estimate bdot too (3-state LS, every LS-based strategy; rls ignores it) */
    uint8_t window_slide;     /* window strategy: 1 solves every epoch over the last window (a sliding
                               * window), 0 every window_s (the thesis' "LS every 3 s"; default) */
    oa_q32_t rls_lambda;      /* RLS forgetting factor, (0.5, 1] */
    oa_q32_t rls_accel_noise_mps2; /* RLS process noise (a Kalman filter): sample white noise, m/s^2 (0: plain RLS) */
    oa_q32_t rls_bias_walk_mps2;   /* RLS process noise: bias random walk, m/s^2 per sqrt(s) (0: none) */
    uint8_t rls_jump_sigmas;       /* RLS bias-jump detection, sigmas (0: off), 0..20 */
    oa_q32_t gps_sigma_mps;   /* GPS speed 1 sigma, m/s: RLS r, and the floor of LS sigmas */
    uint8_t gps_rate_hz;      /* GPS epochs per second, 1..sample_rate_hz */
    oa_q32_t bias_sigma_max_mps2; /* BIAS_UNCONVERGED while the bias sigma is above this */
    oa_q32_t gate_floor_mps;  /* the gate is never narrower than this, m/s, > 0 */
    oa_q32_t accel_noise_mps2; /* sigma model: white noise per sample, m/s^2 (0: the linear
                                * sigma0 + bias_sigma t of the thesis' path), >= 0 */
    oa_q32_t zupt_accel_sigma_mps2; /* stationary: sample spread over the last second <= this, > 0 */
    oa_q32_t zupt_speed_mps;  /* ... and GPS (coasting: INS) speed <= this, > 0 */
    oa_q32_t zupt_sigma_mps;  /* speed sigma after a zero-velocity update, > 0 */
#if OA_WITH_VKF
    oa_vkf_config_t vkf;      /* the vehicle filter's settings (strategy vehicle; rate from above) */
#endif
    oa_q32_t coast_grade_sigma_mps2; /* vehicle: the unknown grade's g sin 1 sigma while coasting,
                               * m/s^2, added to the bias sigma of the speed sigma model, >= 0 */
    uint8_t gate_sigmas;      /* innovation gate, sigmas (0: off, the thesis' path), 0..20 */
    uint8_t gate_max_rejects; /* after this many agreeing gated in a row the next is taken, 1..255 */
    uint8_t zupt;             /* 1: zero-velocity updates (default 0) */
    uint8_t allow_reverse;    /* vehicle: 1 lets the output speed go below 0 (default 0: clamped) */
} oa_nav_config_t;

/* One tick of INS history. A(tick) is not stored: A(now) minus the samples since is exact. */
struct oa_nav_hist {
    oa_q32_t speed_mps;    /* speed at this tick */
    oa_q32_t distance_m;   /* distance at this tick */
    oa_q32_t accel_mps2;   /* the measured sample taken at this tick (valid once integrated) */
};

/* What the navigator counted (each only ever rises). */
typedef struct {
    uint32_t epochs;             /* GPS speeds taken */
    uint32_t resets;             /* limit breaches (the limit family's re-seeds) */
    uint32_t rejected_old;       /* GPS speeds older than the delay buffer */
    uint32_t rejected_future;    /* GPS speeds valid after the current tick */
    uint32_t rejected_order;     /* GPS speeds not after the previous one */
    uint32_t ls_failures;        /* LS solves that returned an error (singular, range) */
    uint32_t rejected_gate;      /* GPS speeds outside the innovation gate */
    uint32_t gate_overrides;     /* gated speeds taken after gate_max_rejects in a row */
    uint32_t zupt_updates;       /* samples at which the speed was set to 0 (stationary) */
} oa_nav_counters_t;

/* The caller-owned navigator. */
struct oa_nav {
    oa_nav_config_t cfg;
    oa_ls_t ls;
#if OA_WITH_RLS
    oa_rls_t rls;
#endif
#if OA_WITH_VKF
    oa_vkf_t vkf;
#endif
    oa_nav_hist_t hist[OA_DELAY_BUFFER_SAMPLES];
    /* 64-bit fields first, then 32-bit, then the small ones: no padding between them */
    oa_q32_t speed_mps;
    oa_q32_t distance_m;
    oa_q32_t accel_sum;          /* A(tick) */
    oa_q32_t accel_corr_mps2;    /* corrected acceleration of the last sample */
    oa_q32_t bias_mps2;          /* b at bias_ref_tick */
    oa_q32_t bias_rate_mps3;
    oa_q32_t scale_err;          /* k: corrected = (a - b)(1 - k) (vehicle; 0 for the thesis') */
    oa_q32_t gps_speed_mps;      /* the last GPS speed taken */
    oa_q32_t speed_sigma_mps;
    oa_q32_t distance_sigma_m;
    oa_q32_t bias_sigma_mps2;
    oa_q32_t sigma0_mps;         /* speed sigma at the last correction (sigma model) */
    oa_nav_epoch_t epoch;        /* the GPS speed oa_nav_gps is applying (its gate and strategy read it) */
    oa_nav_grade_t grade;        /* g sin(grade) taken out of every sample (oa_nav_grade.h) */
    oa_nav_open_loop_t open_loop;
    oa_nav_gate_t gate;
    uint32_t tick;               /* samples integrated */
    uint32_t bias_ref_tick;      /* t_b */
    uint32_t last_obs_tick;      /* obs_tick of the last GPS speed taken */
    uint32_t last_gps_tick;      /* tick (now) when the last GPS speed was used */
    uint32_t coast_ticks;        /* ticks since the tick the last correction was valid at */
    uint32_t status_epoch;       /* RESET / GPS_REJECTED of the last epoch */
    uint32_t sticky;             /* SATURATED / COV_REINIT until oa_nav_clear_flags */
    uint32_t fix_flags;          /* OA_FIX_* raised by the navigator itself */
    oa_nav_counters_t counters;
    oa_nav_window_t window;
    bool have_bias;
    bool have_gps;
};

/* Thesis baseline: window, 3 s, limit 1 m/s, gain 0.15/s, 2 states, OA_SAMPLE_RATE_HZ,
 * RLS lambda and GPS sigma from oa_config.h. */
void oa_nav_default_config(oa_nav_config_t *cfg);

/* Check cfg and start at tick 0 with speed, distance and bias 0. OA_ERR_INVAL for a value
 * out of range (unknown strategy, window 0 or > OA_LS_WINDOW_MAX_S, a window longer than
 * OA_LS_SPAN_MAX_TICKS samples, rate, limit <= 0, ...). */
oa_err_t oa_nav_init(oa_nav_t *nav, const oa_nav_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_nav_init on cfg alone, naming the first field refused in why (oa_err.h). The filter settings
 * a strategy uses are checked as its filter's (oa_rls, oa_vkf), as oa_nav_init does. */
oa_err_t oa_nav_check_config(const oa_nav_config_t *cfg, oa_init_error_t *why);
#endif

/* Integrate one measured acceleration sample (m/s^2, bias included); advances the tick. */
void oa_nav_sample(oa_nav_t *nav, oa_q32_t accel_mps2);

/* Use a GPS speed valid at obs_tick (<= current tick). Older than the delay buffer:
 * OA_ERR_RANGE (rejected_old); after the current tick: OA_ERR_RANGE (rejected_future); not
 * after the previous observation: OA_ERR_INVAL (rejected_order); with the gate on, an
 * innovation |GPS - INS(obs_tick)| above max(gate_sigmas sqrt(speed_sigma^2 + gps_sigma^2),
 * gate_floor_mps): OA_ERR_RANGE (rejected_gate), unless gate_max_rejects gated just before
 * it (their GPS speeds) agree with it within gate_floor_mps (then it is taken: gate_overrides). A rejected speed changes nothing but the
 * counter and OA_STATUS_GPS_REJECTED. */
oa_err_t oa_nav_gps(oa_nav_t *nav, oa_q32_t gps_speed_mps, uint32_t obs_tick);

/* The grade term (oa_nav_grade, g sin(grade) out of every sample): oa_nav_grade.h. */

/* Zero-velocity updates (zupt = 1): oa_nav_zupt.h. */

/* Speed sigma (sigma model on, accel_noise_mps2 > 0): after a correction of 1 sigma s0 valid
 * k ticks ago, sigma^2 = s0^2 + (bias_sigma k/rate)^2 + accel_noise^2 k/rate^2 (the bias error
 * grows the speed error linearly, the sample noise as a random walk); the distance sigma
 * integrates the speed sigma. */

/* *sum := the sum of the (grade-corrected) samples taken at ticks [from_tick, to_tick), m/s^2
 * (bounded by the delay buffer). OA_ERR_RANGE if from > to, to is after now, or from is no
 * longer buffered. */
oa_err_t oa_nav_accel_sum(const oa_nav_t *nav, uint32_t from_tick, uint32_t to_tick, oa_q32_t *sum);

/* The current solution (utc_ms is left UINT32_MAX: the app knows the time of day). */
void oa_nav_solution(const oa_nav_t *nav, oa_solution_t *out);

/* Clear the sticky flags (SATURATED, COV_REINIT) once an output has reported them. */
void oa_nav_clear_flags(oa_nav_t *nav);

/* For the navigator's own files (oa_nav_strategy.h): the history entry of a tick still in the
 * delay buffer. */
static inline oa_nav_hist_t *oa_nav_hist_at(oa_nav_t *nav, uint32_t tick)
{
    return &nav->hist[tick % OA_DELAY_BUFFER_SAMPLES];
}

/* Samples integrated so far: the current tick. */
static inline uint32_t oa_nav_tick(const oa_nav_t *nav)
{
    return nav->tick;
}

/* The INS distance at `tick`, m: tick must still be in the delay buffer (less than
 * OA_DELAY_BUFFER_SAMPLES before now, e.g. the obs_tick of an epoch just taken). */
static inline oa_q32_t oa_nav_distance_at(const oa_nav_t *nav, uint32_t tick)
{
    return nav->hist[tick % OA_DELAY_BUFFER_SAMPLES].distance_m;
}

/* GPS was there and no speed has been taken for two GPS epochs: the navigator coasts on the
 * INS (before the first GPS speed: false, there is nothing to coast from). */
static inline bool oa_nav_gps_lost(const oa_nav_t *nav)
{
    const uint32_t coast_ticks = 2u * nav->cfg.sample_rate_hz / nav->cfg.gps_rate_hz;
    return nav->have_gps && nav->tick - nav->last_gps_tick > coast_ticks;
}

/* The navigator's counters. */
static inline const oa_nav_counters_t *oa_nav_counters(const oa_nav_t *nav)
{
    return &nav->counters;
}

/* The g sin(grade) term the samples are corrected by (oa_nav_grade), m/s^2; 0 = off. */
static inline oa_q32_t oa_nav_grade_accel(const oa_nav_t *nav)
{
    return nav->grade.accel_mps2;
}

/* "window", "open-loop", "limit", "limit-nudge", "limit-relearn", "rls", "vehicle"; "?" if unknown. */
const char *oa_nav_strategy_name(oa_strategy_t s);

/* The strategy of a name as above; OA_ERR_INVAL (and *out untouched) if unknown. */
oa_err_t oa_nav_strategy_from_name(const char *name, oa_strategy_t *out);

#endif /* OA_NAV_H */
