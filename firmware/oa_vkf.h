/*
 * oa_vkf.h - the vehicle filter: a 3-state Kalman filter for [speed, bias, scale error],
 * the default estimator on real roads (docs/estimation.md, "The default: the vehicle filter").
 *
 * Sensor model (fitted on the real drives, docs/real-drives.md): the along-track accelerometer
 * reads  f = (1 + k) a + b + g sin(grade) + noise.  The grade term is taken out before the
 * filter sees a sample (oa_grade while GPS is there, decaying to level through an outage;
 * oa_nav_grade), so with u = f - g sin(grade) the corrected acceleration is
 *     a = (u - b)(1 - k)                       (first order in k: |k| stays below 0.3)
 * k carries the sensor's scale error and the body pitching under acceleration and braking
 * (both proportional to a); b the sensor offset and the mount's pitch (slow).
 *
 * State x = [V(t_obs), b, k] at the tick of the last observation. Between observations, with
 * the known input dA = A(k) - A(k_prev) (sum of the grade-corrected samples) over n ticks:
 *     V <- V + (1 - k)(dA - b n)/rate,   P <- F P F^T + Q,
 *     F = [[1, -(1 - k) n/rate, -(dA - b n)/rate], [0, 1, 0], [0, 0, 1]]
 * Q: the speed random-walks by accel_noise/rate per tick (vibration, the grade's error), b by
 * bias_walk per sqrt(s), k by scale_walk per sqrt(s): long memory, so a hill is not learnt as
 * bias. The GPS speed z (H = [1, 0, 0], variance gps_sigma^2) updates x and P.
 *
 * With a pitch-rate gyro (pitch_on, OA_WITH_VKF_PITCH) two states join: the total pitch th
 * (road grade plus the body's pitch, what the accelerometer sees of gravity) at the observation's
 * tick and the gyro's bias w. The caller then takes g sin(th_nom(t)) out of each sample, with
 * th_nom propagated by the gyro from the filter's th and w (oa_app), so the residual is linear:
 *     V <- V + (1 - k)(dA - b n)/rate,  th <- th + dTheta - w T     (T = n/rate, dTheta = the raw
 *     gyro angle over the interval, oa_vkf_set_gyro_angle)
 *     F adds dV/dth = -g (1 - k) T, dV/dw = g (1 - k) T^2/2, dth/dw = -T
 * and the GPS grade measures th (oa_vkf_grade, H = e_th, its variance from the vertical
 * velocity's). Speed alone cannot tell b from th (both shift the speed alike): the grade
 * separates them as far as its noise allows, and where it is noisy (an altitude rate) b and th
 * are learnt together, the gyro carrying th's changes. Standing still (the speed below
 * still_speed at both ends of an epoch) the pitch did not move, so the gyro's mean raw rate over
 * the epoch measures w directly (a zero-rate update). Through an outage th is the gyro's, its
 * variance growing by the pitch walk, plus an unknown acceleration the gyro cannot see.
 *
 * Physically bounded: |b| <= bias_max and |k| <= scale_max (clamped, counted in clamps, and
 * the state's variance kept); the speed is never clamped here (a clamped state would make the
 * bias unobservable while the car stands still); the navigator clamps what it outputs.
 *
 * Covariance: Q16.48 in int64 (range +-32768, so a speed sigma up to 181 m/s; resolution
 * 3.6e-15, which holds a bias variance of 1e-8 (m/s^2)^2 to 21 bits). The upper triangle is
 * stored (P is symmetric by construction), 6 entries or 15 with the pitch; after each step the diagonal is floored and each off-diagonal
 * bounded by the geometric mean of its diagonals, so P stays a covariance; a saturation
 * re-initialises P (reinits, sticky cov_reinit).
 */
#ifndef OA_VKF_H
#define OA_VKF_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_fix.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* The vehicle filter (oa_vkf), the default estimator: GPS speed sigma (mm/s), initial
 * sigmas of speed (mm/s), bias (mm/s^2) and scale error (ppm), the white acceleration noise of
 * a sample (mm/s^2: vibration and the GPS grade's error), the random walks of bias
 * (um/s^2 per sqrt(s)) and scale error (ppm per sqrt(s)), and the physical bounds of bias
 * (mm/s^2: a MEMS offset plus a mount pitched 10 degrees) and scale error (ppm). Tuned on the
 * real drives (docs/estimation.md). */
#ifndef OA_VKF_GPS_SIGMA_MMPS
#define OA_VKF_GPS_SIGMA_MMPS 200
#endif
#ifndef OA_VKF_INIT_SPEED_SIGMA_MMPS
#define OA_VKF_INIT_SPEED_SIGMA_MMPS 1000
#endif
#ifndef OA_VKF_INIT_BIAS_SIGMA_MMPS2
#define OA_VKF_INIT_BIAS_SIGMA_MMPS2 1000
#endif
#ifndef OA_VKF_INIT_SCALE_SIGMA_PPM
#define OA_VKF_INIT_SCALE_SIGMA_PPM 50000
#endif
#ifndef OA_VKF_ACCEL_NOISE_MMPS2
#define OA_VKF_ACCEL_NOISE_MMPS2 950
#endif
#ifndef OA_VKF_BIAS_WALK_UMPS2
#define OA_VKF_BIAS_WALK_UMPS2 3000
#endif
#ifndef OA_VKF_SCALE_WALK_PPM
#define OA_VKF_SCALE_WALK_PPM 1000
#endif
#ifndef OA_VKF_BIAS_MAX_MMPS2
#define OA_VKF_BIAS_MAX_MMPS2 3000
#endif
/* The ultralight profile: bias bound and initial sigma (mm/s^2), and a faster bias walk (um/s^2
 * per sqrt(s)): the thesis' flight showed its bias drifting 0.008 m/s^3 (Table 4.4). */
#ifndef OA_VKF_ULTRALIGHT_BIAS_MAX_MMPS2
#define OA_VKF_ULTRALIGHT_BIAS_MAX_MMPS2 8000
#endif
#ifndef OA_VKF_ULTRALIGHT_INIT_BIAS_SIGMA_MMPS2
#define OA_VKF_ULTRALIGHT_INIT_BIAS_SIGMA_MMPS2 4000
#endif
#ifndef OA_VKF_ULTRALIGHT_BIAS_WALK_UMPS2
#define OA_VKF_ULTRALIGHT_BIAS_WALK_UMPS2 30000
#endif
#ifndef OA_VKF_JUMP_SIGMAS
#define OA_VKF_JUMP_SIGMAS 3
#endif
#ifndef OA_VKF_SCALE_MAX_PPM
#define OA_VKF_SCALE_MAX_PPM 300000
#endif
/* Through an outage the vehicle filter's grade term decays to a level road with this time
 * constant (s x 10; holding a hill's grade is worse than assuming level), and the speed sigma
 * grows with this unknown grade (g sin(grade) 1 sigma, mm/s^2). */
#ifndef OA_VKF_GRADE_DECAY_DS
#define OA_VKF_GRADE_DECAY_DS 50
#endif
#ifndef OA_VKF_COAST_GRADE_SIGMA_MMPS2
#define OA_VKF_COAST_GRADE_SIGMA_MMPS2 300
#endif
#if OA_VKF_GRADE_DECAY_DS < 1
#error "OA_VKF_GRADE_DECAY_DS must be at least 1 (0.1 s)"
#endif

/* The vehicle filter's pitch states (a pitch-rate gyro, gyro_pitch on): the pitch and the gyro's
 * bias join the filter (oa_vkf_t below), the gyro propagates the pitch and the GPS grade measures it.
 * Initial sigmas of pitch (urad) and gyro bias (urad/s), their random walks (urad per sqrt(s):
 * the gyro's angle noise and the body pitching it sees; urad/s per sqrt(s): the bias wander),
 * the gyro bias bound (urad/s), the vertical velocity's 1 sigma for PGRMV up and for the GGA
 * altitude rate (mm/s; the grade's sigma is it over the speed, at least 10 m/s), and the gate on
 * a grade innovation (sigmas). Tuned on the real drives (docs/estimation.md). */
#ifndef OA_VKF_INIT_PITCH_SIGMA_URAD
#define OA_VKF_INIT_PITCH_SIGMA_URAD 50000
#endif
#ifndef OA_VKF_INIT_GYRO_BIAS_SIGMA_URADPS
#define OA_VKF_INIT_GYRO_BIAS_SIGMA_URADPS 5000
#endif
#ifndef OA_VKF_PITCH_WALK_URAD
#define OA_VKF_PITCH_WALK_URAD 10000
#endif
#ifndef OA_VKF_GYRO_BIAS_WALK_URADPS
#define OA_VKF_GYRO_BIAS_WALK_URADPS 200
#endif
#ifndef OA_VKF_GYRO_BIAS_MAX_URADPS
#define OA_VKF_GYRO_BIAS_MAX_URADPS 20000
#endif
#ifndef OA_VKF_GRADE_UP_SIGMA_MMPS
#define OA_VKF_GRADE_UP_SIGMA_MMPS 50
#endif
#ifndef OA_VKF_GRADE_ALT_SIGMA_MMPS
#define OA_VKF_GRADE_ALT_SIGMA_MMPS 1000
#endif
/* Standing still (the GPS speed below OA_VKF_STILL_SPEED_MMPS at both ends of an epoch): the
 * pitch did not change, so the gyro's raw rate over the epoch is its bias, 1 sigma
 * OA_VKF_STILL_RATE_SIGMA_URADPS (an idling engine's shake; a zero-rate update). */
#ifndef OA_VKF_STILL_SPEED_MMPS
#define OA_VKF_STILL_SPEED_MMPS 200
#endif
#ifndef OA_VKF_STILL_RATE_SIGMA_URADPS
#define OA_VKF_STILL_RATE_SIGMA_URADPS 5000
#endif
/* With a gyro, the speed sigma through an outage still grows by an acceleration the gyro cannot
 * see (mm/s^2, 1 sigma, in place of OA_VKF_COAST_GRADE_SIGMA_MMPS2): a turn's yaw leaking into a
 * pitch axis mounted a degree off (rtklib-car's gyro: 2.5 %, so 90 degrees of turn tilt it 2.3
 * degrees, 0.38 m/s^2) and the body's squat that the GPS grade never measured. */
#ifndef OA_VKF_GYRO_UNSEEN_MMPS2
#define OA_VKF_GYRO_UNSEEN_MMPS2 400
#endif
#ifndef OA_VKF_GRADE_GATE_SIGMAS
#define OA_VKF_GRADE_GATE_SIGMAS 5
#endif

/* Fraction bits of the covariance entries. */
#define OA_VKF_COV_FRAC 48

/* Filter settings. Every sigma is Q32 in its unit. */
typedef struct {
    uint8_t sample_rate_hz;          /* ticks per second, 1..100 */
    oa_q32_t gps_sigma_mps;          /* GPS speed 1 sigma, m/s, (0, 8] */
    oa_q32_t init_speed_sigma_mps;   /* initial speed 1 sigma, m/s, (0, 8] */
    oa_q32_t init_bias_sigma_mps2;   /* initial bias 1 sigma, m/s^2, (0, 8] */
    oa_q32_t init_scale_sigma;       /* initial k 1 sigma, [0, 1] (0: k is not estimated) */
    oa_q32_t accel_noise_mps2;       /* white acceleration noise of one sample, m/s^2, [0, 8] */
    oa_q32_t bias_walk_mps2;         /* bias random walk, m/s^2 per sqrt(s), [0, 1] */
    oa_q32_t scale_walk;             /* k random walk, 1 per sqrt(s), [0, 1] */
    oa_q32_t bias_max_mps2;          /* |b| bound, m/s^2, (0, 8] */
    oa_q32_t scale_max;              /* |k| bound, [0, 0.5] */
    /* Bias jumps (a sensor that shifts in its mount, a tilt the GPS cannot see): after
     * OA_VKF_JUMP_EPOCHS innovations of one sign in a row beyond jump_sigmas sqrt(S), the bias
     * variance is re-opened to its initial value, so the long-memory bias learns the step in a
     * few epochs instead of minutes; 0: off, 1..20. */
    uint8_t jump_sigmas;
    /* The pitch states (a gyro; OA_WITH_VKF_PITCH): 0 off (the 3-state filter), 1 on (refused
     * where they are built out). */
    uint8_t pitch_on;
#if OA_WITH_VKF_PITCH
    oa_q32_t init_pitch_sigma_rad;      /* initial pitch 1 sigma, rad, (0, 1] */
    oa_q32_t init_gyro_bias_sigma_rad_s; /* initial gyro bias 1 sigma, rad/s, (0, 1] */
    oa_q32_t pitch_walk_rad;            /* pitch random walk, rad per sqrt(s), [0, 1] */
    oa_q32_t gyro_bias_walk_rad_s;      /* gyro bias random walk, rad/s per sqrt(s), [0, 1] */
    oa_q32_t gyro_bias_max_rad_s;       /* |w| bound, rad/s, (0, 1] */
    oa_q32_t grade_up_sigma_mps;        /* vertical velocity 1 sigma from PGRMV up, m/s, (0, 8] */
    oa_q32_t grade_alt_sigma_mps;       /* ... from the GGA altitude rate, m/s, (0, 8] */
    uint8_t grade_gate_sigmas;          /* a grade innovation beyond this x sqrt(S) is refused, 1..20 */
    oa_q32_t still_speed_mps;           /* standing still below this speed, m/s, [0, 8] (0: never) */
    oa_q32_t still_rate_sigma_rad_s;    /* the gyro's mean rate over a still epoch, 1 sigma, (0, 1] */
#endif
} oa_vkf_config_t;

/* States (indices of x and P). */
enum { OA_VKF_V = 0, OA_VKF_B, OA_VKF_K, OA_VKF_TH, OA_VKF_W, OA_VKF_STATES };
/* The states P is stored for: all five, or three where the pitch is built out. */
#define OA_VKF_STORED (OA_WITH_VKF_PITCH ? 5 : 3)

/* Consecutive large innovations of one sign that make a bias jump (one alone is an outlier). */
#define OA_VKF_JUMP_EPOCHS 2u

/* The caller-owned filter. P entries are Q16.48. */
typedef struct {
    oa_vkf_config_t cfg;
    bool started;            /* first observation seen */
    uint32_t tick;           /* tick of the last observation */
    oa_q32_t accel_sum;      /* A(tick) of the last observation */
    oa_q32_t speed_mps;      /* V at tick */
    oa_q32_t bias_mps2;      /* b */
    oa_q32_t scale_err;      /* k */
#if OA_WITH_VKF_PITCH
    oa_q32_t pitch_rad;      /* th at tick (pitch_on), rad, positive nose up */
    oa_q32_t gyro_bias_rad_s; /* w (pitch_on), rad/s */
    oa_q32_t gyro_angle_rad; /* the raw gyro angle at tick, and the one for the next update */
    oa_q32_t gyro_angle_next_rad;
#endif
    int64_t p[OA_VKF_STORED * (OA_VKF_STORED + 1) / 2]; /* upper triangle of P, Q16.48 */
    int64_t r_cov;           /* GPS variance, Q16.48 */
    int64_t q_speed_per_tick;
    int64_t q_bias_per_s;
    int64_t q_scale_per_s;
#if OA_WITH_VKF_PITCH
    int64_t q_pitch_per_s;
    int64_t q_gyro_bias_per_s;
    uint32_t grade_updates;  /* GPS grades used (pitch_on) */
    uint32_t grade_gated;    /* GPS grades refused by the gate */
    uint32_t still_updates;  /* epochs standing still whose gyro rate measured its bias */
#endif
    uint32_t updates;        /* observations used */
    uint32_t clamps;         /* updates whose b or k was clamped to its bound */
    uint32_t reinits;        /* covariance re-initialisations */
    uint32_t jumps;          /* bias jumps detected (jump_sigmas) */
    uint8_t jump_run;        /* large innovations of one sign in a row so far */
    bool jump_positive;      /* their sign */
    uint32_t rejected_order; /* observations refused: tick not after the last one */
    uint32_t fix_flags;      /* OA_FIX_* raised, sticky */
    bool cov_reinit;         /* the last update re-initialised P */
} oa_vkf_t;

/* Fill cfg with the car's values from oa_config.h (OA_VKF_*); pitch_on 0. */
void oa_vkf_default_config(oa_vkf_config_t *cfg);

/* Check cfg and reset vkf (no observation yet). OA_ERR_INVAL for a value out of range. */
oa_err_t oa_vkf_init(oa_vkf_t *vkf, const oa_vkf_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_vkf_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_vkf_check_config(const oa_vkf_config_t *cfg, oa_init_error_t *why);
#endif

/* Use one GPS speed valid at `tick`, with A(tick). The first call sets V = z, b = k = 0 and
 * the initial P. A tick not after the last one: OA_ERR_INVAL, counted in rejected_order. */
oa_err_t oa_vkf_update(oa_vkf_t *vkf, uint32_t tick, oa_q32_t accel_sum, oa_q32_t gps_speed_mps);

/* The speed's 1 sigma n_ticks after the last observation, m/s (Q32): P propagated through the
 * coast exactly as the prediction would (so the scale error's sigma grows with the speed change
 * dv_mps since the observation, the bias's with the time), plus the white noise, plus
 * unknown_accel_mps2 (1 sigma, m/s^2) held for unknown_ticks (a grade the filter cannot see
 * while GPS is out; with pitch_on the pitch's own variance and walk are added too, and
 * unknown_accel_mps2 is what the gyro cannot see, held for all n_ticks: a turn's yaw leaking into
 * a pitch axis mounted a degree off, the body's squat that the GPS grade never measured). */
oa_q32_t oa_vkf_coast_sigma(const oa_vkf_t *vkf, uint32_t n_ticks, oa_q32_t dv_mps, oa_q32_t unknown_accel_mps2,
                            uint32_t unknown_ticks, uint32_t *flags);

#if OA_WITH_VKF_PITCH
/* The raw gyro angle (the integral of its rate since any fixed start, rad, Q32) at the tick of
 * the next oa_vkf_update; its change since the last update propagates the pitch (pitch_on). */
void oa_vkf_set_gyro_angle(oa_vkf_t *vkf, oa_q32_t gyro_angle_rad);

/* The GPS grade at the last update's tick as a measurement of th (small angles, sin th = th):
 * sin_grade = vertical velocity / speed_mps, so its 1 sigma is the vertical velocity's (PGRMV up,
 * or the altitude rate: from_alt) over the speed, taken as at least 10 m/s. OA_ERR_RANGE if the
 * gate refused it (counted in grade_gated), OA_ERR_INVAL if pitch_on is 0 or no update yet. */
oa_err_t oa_vkf_grade(oa_vkf_t *vkf, oa_q32_t sin_grade, oa_q32_t speed_mps, bool from_alt);

#endif

/* sqrt(P00) at the last observation, m/s (Q32). */
oa_q32_t oa_vkf_speed_sigma(const oa_vkf_t *vkf);

/* P_ij (Q16.48, either order; 0 outside the states). */
int64_t oa_vkf_cov(const oa_vkf_t *vkf, uint32_t i, uint32_t j);

/* sqrt(P_th,th), rad (Q32; pitch_on). */
oa_q32_t oa_vkf_pitch_sigma(const oa_vkf_t *vkf);

/* sqrt(P11), m/s^2 (Q32). */
oa_q32_t oa_vkf_bias_sigma(const oa_vkf_t *vkf);

/* sqrt(P22), 1 (Q32). */
oa_q32_t oa_vkf_scale_sigma(const oa_vkf_t *vkf);

#endif /* OA_VKF_H */
