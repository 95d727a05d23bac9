/*
 * oa_vkf.c - the vehicle filter [speed, bias, scale error]; covariance in Q16.48 (oa_vkf.h).
 */
#include "oa_vkf.h"

#include <string.h>

#if OA_WITH_VKF

#define QCOV_FRAC OA_VKF_COV_FRAC
/* Floors: (0.1 mm/s)^2, (1 um/s^2)^2, (1e-6)^2: far below anything reached in use; they only
 * stop rounding from driving a diagonal to zero. */
#define P00_FLOOR ((int64_t)2814750)  /* 1e-8 * 2^48 */
#define P11_FLOOR ((int64_t)281)      /* 1e-12 * 2^48 */
#define P22_FLOOR ((int64_t)281)
#define P33_FLOOR ((int64_t)281)      /* (1 urad)^2 */
#define P44_FLOOR ((int64_t)1)        /* (6e-8 rad/s)^2 */
#define NS OA_VKF_STORED

/* P_ij (either order) in the stored upper triangle. */
static int64_t *cov(oa_vkf_t *vkf, uint32_t i, uint32_t j)
{
    if (i > j) {
        uint32_t t = i;
        i = j;
        j = t;
    }
    return &vkf->p[i * NS - i * (i - 1u) / 2u + (j - i)];
}

static int64_t cov_get(const oa_vkf_t *vkf, uint32_t i, uint32_t j)
{
    return *cov((oa_vkf_t *)vkf, i, j);
}

/* The states the filter estimates: V and b always, k if it has an initial sigma, th and w with
 * the pitch. */
static uint32_t n_states(const oa_vkf_t *vkf)
{
    return vkf->cfg.pitch_on != 0u ? NS : 3u; /* pitch_on is 0 where the pitch is built out */
}
/* Off-diagonal shrink steps (by 1/8 each) before the covariance is re-initialised. */
#define CORR_REPAIR_STEPS 16u

/* Q32 x Q48 -> Q48 (f a Jacobian entry, p a covariance entry): exactly the Q32 product's
 * rounding and saturation, so one helper serves both (a faster oa_q32_mul speeds both). */
static int64_t mul_q32_cov(oa_q32_t f, int64_t p, uint32_t *flags)
{
    return oa_q32_mul(f, p, flags);
}

/* a b / s, all Q48 -> Q48. */
static int64_t cov_mul_div(int64_t a, int64_t b, int64_t s, uint32_t *flags)
{
    return oa_i128_div64(oa_i128_mul64(a, b), s, flags);
}

/* sigma (Q32) squared into Q48. */
static int64_t cov_square_of_q32(oa_q32_t sigma, uint32_t *flags)
{
    return oa_i128_shr_round(oa_i128_mul64(sigma, sigma), 2u * OA_Q32_FRAC - QCOV_FRAC, flags);
}

/* sqrt of a Q48 variance as a Q32 sigma: sqrt(x 2^-48) 2^32 = sqrt(x 2^16). */
static oa_q32_t cov_sqrt_to_q32(int64_t var)
{
    if (var <= 0) {
        return 0;
    }
    if (var < ((int64_t)1 << 47)) {
        return (oa_q32_t)oa_isqrt64((uint64_t)var << 16);
    }
    return (oa_q32_t)oa_isqrt64((uint64_t)var) << 8;
}

void oa_vkf_default_config(oa_vkf_config_t *cfg)
{
    uint32_t flags = 0;
    cfg->sample_rate_hz = OA_SAMPLE_RATE_HZ;
    cfg->gps_sigma_mps = oa_q32_from_decimal(OA_VKF_GPS_SIGMA_MMPS, 3, &flags);
    cfg->init_speed_sigma_mps = oa_q32_from_decimal(OA_VKF_INIT_SPEED_SIGMA_MMPS, 3, &flags);
    cfg->init_bias_sigma_mps2 = oa_q32_from_decimal(OA_VKF_INIT_BIAS_SIGMA_MMPS2, 3, &flags);
    cfg->init_scale_sigma = oa_q32_from_decimal(OA_VKF_INIT_SCALE_SIGMA_PPM, 6, &flags);
    cfg->accel_noise_mps2 = oa_q32_from_decimal(OA_VKF_ACCEL_NOISE_MMPS2, 3, &flags);
    cfg->bias_walk_mps2 = oa_q32_from_decimal(OA_VKF_BIAS_WALK_UMPS2, 6, &flags);
    cfg->scale_walk = oa_q32_from_decimal(OA_VKF_SCALE_WALK_PPM, 6, &flags);
    cfg->bias_max_mps2 = oa_q32_from_decimal(OA_VKF_BIAS_MAX_MMPS2, 3, &flags);
    cfg->scale_max = oa_q32_from_decimal(OA_VKF_SCALE_MAX_PPM, 6, &flags);
    cfg->jump_sigmas = OA_VKF_JUMP_SIGMAS;
    cfg->pitch_on = 0;
#if OA_WITH_VKF_PITCH
    cfg->init_pitch_sigma_rad = oa_q32_from_decimal(OA_VKF_INIT_PITCH_SIGMA_URAD, 6, &flags);
    cfg->init_gyro_bias_sigma_rad_s = oa_q32_from_decimal(OA_VKF_INIT_GYRO_BIAS_SIGMA_URADPS, 6, &flags);
    cfg->pitch_walk_rad = oa_q32_from_decimal(OA_VKF_PITCH_WALK_URAD, 6, &flags);
    cfg->gyro_bias_walk_rad_s = oa_q32_from_decimal(OA_VKF_GYRO_BIAS_WALK_URADPS, 6, &flags);
    cfg->gyro_bias_max_rad_s = oa_q32_from_decimal(OA_VKF_GYRO_BIAS_MAX_URADPS, 6, &flags);
    cfg->grade_up_sigma_mps = oa_q32_from_decimal(OA_VKF_GRADE_UP_SIGMA_MMPS, 3, &flags);
    cfg->grade_alt_sigma_mps = oa_q32_from_decimal(OA_VKF_GRADE_ALT_SIGMA_MMPS, 3, &flags);
    cfg->grade_gate_sigmas = OA_VKF_GRADE_GATE_SIGMAS;
    cfg->still_speed_mps = oa_q32_from_decimal(OA_VKF_STILL_SPEED_MMPS, 3, &flags);
    cfg->still_rate_sigma_rad_s = oa_q32_from_decimal(OA_VKF_STILL_RATE_SIGMA_URADPS, 6, &flags);
#endif
}

static void cov_init(oa_vkf_t *vkf, uint32_t *flags)
{
    memset(vkf->p, 0, sizeof vkf->p);
    *cov(vkf, 0, 0) = cov_square_of_q32(vkf->cfg.init_speed_sigma_mps, flags);
    *cov(vkf, 1, 1) = cov_square_of_q32(vkf->cfg.init_bias_sigma_mps2, flags);
    *cov(vkf, 2, 2) = cov_square_of_q32(vkf->cfg.init_scale_sigma, flags);
#if OA_WITH_VKF_PITCH
    if (vkf->cfg.pitch_on != 0u) {
        *cov(vkf, 3, 3) = cov_square_of_q32(vkf->cfg.init_pitch_sigma_rad, flags);
        *cov(vkf, 4, 4) = cov_square_of_q32(vkf->cfg.init_gyro_bias_sigma_rad_s, flags);
    }
#endif
}

static oa_err_t check(const oa_vkf_config_t *cfg, oa_init_error_t *why)
{
    /* sigmas up to 8 keep sigma^2 and a first propagation far inside the Q16.48 range */
    const oa_q32_t sigma_max = OA_Q32_FROM_INT(8);
    OA_CHECK_MIN(why, "oa_vkf", cfg, sample_rate_hz, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_vkf", cfg, sample_rate_hz, 100u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_ABOVE(why, "oa_vkf", cfg, gps_sigma_mps, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_vkf", cfg, gps_sigma_mps, sigma_max, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_vkf", cfg, init_speed_sigma_mps, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_vkf", cfg, init_speed_sigma_mps, sigma_max, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_vkf", cfg, init_bias_sigma_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_vkf", cfg, init_bias_sigma_mps2, sigma_max, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_vkf", cfg, init_scale_sigma, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_vkf", cfg, init_scale_sigma, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_vkf", cfg, accel_noise_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_vkf", cfg, accel_noise_mps2, sigma_max, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_vkf", cfg, bias_walk_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_vkf", cfg, bias_walk_mps2, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_vkf", cfg, scale_walk, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_vkf", cfg, scale_walk, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_vkf", cfg, bias_max_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_vkf", cfg, bias_max_mps2, sigma_max, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_vkf", cfg, scale_max, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_vkf", cfg, scale_max, OA_Q32_ONE / 2, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_vkf", cfg, jump_sigmas, 20u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_vkf", cfg, pitch_on, 1u, NULL, OA_INIT_VALUE_INT);
#if OA_WITH_VKF_PITCH
    if (cfg->pitch_on != 0u) {
        OA_CHECK_ABOVE(why, "oa_vkf", cfg, init_pitch_sigma_rad, 0, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MAX(why, "oa_vkf", cfg, init_pitch_sigma_rad, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_ABOVE(why, "oa_vkf", cfg, init_gyro_bias_sigma_rad_s, 0, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MAX(why, "oa_vkf", cfg, init_gyro_bias_sigma_rad_s, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MIN(why, "oa_vkf", cfg, pitch_walk_rad, 0, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MAX(why, "oa_vkf", cfg, pitch_walk_rad, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MIN(why, "oa_vkf", cfg, gyro_bias_walk_rad_s, 0, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MAX(why, "oa_vkf", cfg, gyro_bias_walk_rad_s, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_ABOVE(why, "oa_vkf", cfg, gyro_bias_max_rad_s, 0, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MAX(why, "oa_vkf", cfg, gyro_bias_max_rad_s, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_ABOVE(why, "oa_vkf", cfg, grade_up_sigma_mps, 0, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MAX(why, "oa_vkf", cfg, grade_up_sigma_mps, sigma_max, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_ABOVE(why, "oa_vkf", cfg, grade_alt_sigma_mps, 0, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MAX(why, "oa_vkf", cfg, grade_alt_sigma_mps, sigma_max, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MIN(why, "oa_vkf", cfg, grade_gate_sigmas, 1u, NULL, OA_INIT_VALUE_INT);
        OA_CHECK_MAX(why, "oa_vkf", cfg, grade_gate_sigmas, 20u, NULL, OA_INIT_VALUE_INT);
        OA_CHECK_MIN(why, "oa_vkf", cfg, still_speed_mps, 0, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MAX(why, "oa_vkf", cfg, still_speed_mps, sigma_max, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_ABOVE(why, "oa_vkf", cfg, still_rate_sigma_rad_s, 0, NULL, OA_INIT_VALUE_Q32);
        OA_CHECK_MAX(why, "oa_vkf", cfg, still_rate_sigma_rad_s, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
    }
#else
    if (cfg->pitch_on != 0u) {
        OA_REFUSE(why, "oa_vkf", "pitch_on", "built out", "OA_WITH_VKF_PITCH 0", 0, 0, OA_INIT_VALUE_NONE);
    }
#endif
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_vkf_check_config(const oa_vkf_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_vkf_init(oa_vkf_t *vkf, const oa_vkf_config_t *cfg)
{
    if (check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(vkf, 0, sizeof(*vkf));
    vkf->cfg = *cfg;
    uint32_t flags = 0;
    vkf->r_cov = cov_square_of_q32(cfg->gps_sigma_mps, &flags);
    oa_q32_t per_tick = oa_q32_div_int(cfg->accel_noise_mps2, cfg->sample_rate_hz, &flags);
    vkf->q_speed_per_tick = cov_square_of_q32(per_tick, &flags);
    vkf->q_bias_per_s = cov_square_of_q32(cfg->bias_walk_mps2, &flags);
    /* k not estimated: it is 0 and known, so its variance stays 0 (no walk) */
    vkf->q_scale_per_s = cfg->init_scale_sigma > 0 ? cov_square_of_q32(cfg->scale_walk, &flags) : 0;
#if OA_WITH_VKF_PITCH
    vkf->q_pitch_per_s = cov_square_of_q32(cfg->pitch_walk_rad, &flags);
    vkf->q_gyro_bias_per_s = cov_square_of_q32(cfg->gyro_bias_walk_rad_s, &flags);
#endif
    if (vkf->r_cov <= 0 || flags != 0u) {
        return OA_ERR_INVAL; /* a GPS sigma too small for the format */
    }
    cov_init(vkf, &flags);
    return OA_OK;
}

/* |p_ij| <= sqrt(p_ii p_jj) (exact, 128 bits), shrinking p_ij by 1/8 a step; false if the
 * bounded repair did not get there. */
static bool bound_corr(int64_t *pij, int64_t pii, int64_t pjj)
{
    oa_i128_t limit = oa_i128_mul64(pii, pjj);
    for (uint32_t i = 0; i < CORR_REPAIR_STEPS; i++) {
        if (oa_i128_cmp(oa_i128_mul64(*pij, *pij), limit) < 0) {
            return true;
        }
        *pij -= *pij / 8;
    }
    return oa_i128_cmp(oa_i128_mul64(*pij, *pij), limit) < 0;
}

/* Floors and bounds after a step; a saturation or a failed repair re-initialises P. */
static void cov_repair(oa_vkf_t *vkf, uint32_t step_flags)
{
#if OA_WITH_VKF_PITCH
    static const int64_t floors[NS] = {P00_FLOOR, P11_FLOOR, P22_FLOOR, P33_FLOOR, P44_FLOOR};
#else
    static const int64_t floors[NS] = {P00_FLOOR, P11_FLOOR, P22_FLOOR};
#endif
    /* k not estimated: its row and column stay exactly 0 (the 2-state filter), no floor */
    const bool scale_on = vkf->cfg.init_scale_sigma > 0;
    const uint32_t n = n_states(vkf);
    for (uint32_t i = 0; i < n; i++) {
        if ((i != OA_VKF_K || scale_on) && *cov(vkf, i, i) < floors[i]) {
            *cov(vkf, i, i) = floors[i];
        }
    }
    bool ok = step_flags == 0u;
    for (uint32_t i = 0; ok && i < n; i++) {
        for (uint32_t j = i + 1u; ok && j < n; j++) {
            if (scale_on || (i != OA_VKF_K && j != OA_VKF_K)) {
                ok = bound_corr(cov(vkf, i, j), cov_get(vkf, i, i), cov_get(vkf, j, j));
            }
        }
    }
    if (!ok) {
        uint32_t flags = 0;
        cov_init(vkf, &flags);
        vkf->reinits++;
        vkf->cov_reinit = true;
    }
}

/* One row of F P: P_rj + sum over the states l of e_l P_lj (e = F's row r without its 1). */
static int64_t fp_entry(const oa_vkf_t *vkf, uint32_t r, const oa_q32_t e[NS], uint32_t j, uint32_t n, uint32_t *fl)
{
    int64_t acc = cov_get(vkf, r, j);
    for (uint32_t l = 0; l < n; l++) {
        if (e[l] != 0) {
            acc = oa_q32_add(acc, mul_q32_cov(e[l], cov_get(vkf, l, j), fl), fl);
        }
    }
    return acc;
}

/* F's first row without its 1 over n ticks (T = n/rate): dV/db = -(1 - k) T, dV/dk = -(dA - b n)
 * / rate (resid = dA - b n), and with the pitch dV/dth = -g (1 - k) T, dV/dw = g (1 - k) T^2/2. */
static void speed_row(const oa_vkf_t *vkf, uint32_t n, oa_q32_t resid, oa_q32_t e[NS], uint32_t *fl)
{
    const int64_t rate = vkf->cfg.sample_rate_hz;
    const oa_q32_t one_minus_k = oa_q32_sub(OA_Q32_ONE, vkf->scale_err, fl);
    e[OA_VKF_V] = 0;
    e[OA_VKF_B] = oa_q32_neg(oa_q32_div_int(oa_q32_mul_int(one_minus_k, n, fl), rate, fl), fl);
    e[OA_VKF_K] = oa_q32_neg(oa_q32_div_int(resid, rate, fl), fl);
#if OA_WITH_VKF_PITCH
    e[OA_VKF_TH] = 0;
    e[OA_VKF_W] = 0;
    if (vkf->cfg.pitch_on != 0u) {
        const oa_q32_t g = oa_q32_from_decimal(OA_GRAVITY_UMPS2, 6, fl);
        e[OA_VKF_TH] = oa_q32_mul(g, e[OA_VKF_B], fl);
        const oa_q32_t t_s = oa_q32_div_int(OA_Q32_FROM_INT(n), rate, fl);
        e[OA_VKF_W] = oa_q32_neg(oa_q32_div_int(oa_q32_mul(e[OA_VKF_TH], t_s, fl), 2, fl), fl);
    }
#endif
}

/* The prediction from the last observation over n ticks with input sum d_accel_sum. */
static void predict(oa_vkf_t *vkf, uint32_t n, oa_q32_t d_accel_sum, uint32_t *fl)
{
    const int64_t rate = vkf->cfg.sample_rate_hz;
    const uint32_t ns = n_states(vkf);
    const oa_q32_t one_minus_k = oa_q32_sub(OA_Q32_ONE, vkf->scale_err, fl);
    const oa_q32_t resid = oa_q32_sub(d_accel_sum, oa_q32_mul_int(vkf->bias_mps2, n, fl), fl);
    vkf->speed_mps = oa_q32_add(vkf->speed_mps, oa_q32_div_int(oa_q32_mul(one_minus_k, resid, fl), rate, fl), fl);
    oa_q32_t e0[NS];
    speed_row(vkf, n, resid, e0, fl);
    /* F = I + E, E non-zero in row 0 (e0) and, with the pitch, at (th, w) = -T. Rows 0 and th of
     * F P, then F P F^T: its column 0 and th are those rows again (P symmetric); the rest stays. */
    int64_t r0[NS] = {0};
    for (uint32_t j = 0; j < ns; j++) {
        r0[j] = fp_entry(vkf, OA_VKF_V, e0, j, ns, fl);
    }
#if OA_WITH_VKF_PITCH
    int64_t r3[NS];
    oa_q32_t e3[NS] = {0, 0, 0, 0, 0};
    if (vkf->cfg.pitch_on != 0u) {
        e3[OA_VKF_W] = oa_q32_neg(oa_q32_div_int(OA_Q32_FROM_INT(n), rate, fl), fl);
        for (uint32_t j = 0; j < ns; j++) {
            r3[j] = fp_entry(vkf, OA_VKF_TH, e3, j, ns, fl);
        }
        /* th <- th + dTheta - w T */
        const oa_q32_t d_gyro = oa_q32_sub(vkf->gyro_angle_next_rad, vkf->gyro_angle_rad, fl);
        vkf->pitch_rad = oa_q32_add(vkf->pitch_rad, oa_q32_add(d_gyro, oa_q32_mul(vkf->gyro_bias_rad_s, e3[OA_VKF_W], fl), fl), fl);
        vkf->gyro_angle_rad = vkf->gyro_angle_next_rad;
    }
#endif
    int64_t p00 = r0[0];
    for (uint32_t l = 1; l < ns; l++) {
        if (e0[l] != 0) {
            p00 = oa_q32_add(p00, mul_q32_cov(e0[l], r0[l], fl), fl);
        }
    }
    for (uint32_t j = 1; j < ns; j++) {
        *cov(vkf, 0, j) = r0[j];
    }
    *cov(vkf, 0, 0) = p00;
#if OA_WITH_VKF_PITCH
    if (vkf->cfg.pitch_on != 0u) {
        *cov(vkf, 0, OA_VKF_TH) = oa_q32_add(r0[OA_VKF_TH], mul_q32_cov(e3[OA_VKF_W], r0[OA_VKF_W], fl), fl);
        *cov(vkf, OA_VKF_TH, OA_VKF_TH) =
            oa_q32_add(r3[OA_VKF_TH], mul_q32_cov(e3[OA_VKF_W], r3[OA_VKF_W], fl), fl);
        *cov(vkf, OA_VKF_TH, OA_VKF_B) = r3[OA_VKF_B];
        *cov(vkf, OA_VKF_TH, OA_VKF_K) = r3[OA_VKF_K];
        *cov(vkf, OA_VKF_TH, OA_VKF_W) = r3[OA_VKF_W];
    }
    const int64_t q_per_s[NS] = {0, vkf->q_bias_per_s, vkf->q_scale_per_s, vkf->q_pitch_per_s, vkf->q_gyro_bias_per_s};
#else
    const int64_t q_per_s[NS] = {0, vkf->q_bias_per_s, vkf->q_scale_per_s};
#endif
    /* Q: per tick and per second (n ticks = n / rate s); saturating, like every sum here */
    *cov(vkf, 0, 0) = oa_q32_add(*cov(vkf, 0, 0), oa_q32_mul_int(vkf->q_speed_per_tick, n, fl), fl);
    for (uint32_t i = 1; i < ns; i++) {
        *cov(vkf, i, i) = oa_q32_add(*cov(vkf, i, i), oa_q32_div_int(oa_q32_mul_int(q_per_s[i], n, fl), rate, fl), fl);
    }
}

/* The state of index i. */
static oa_q32_t *state(oa_vkf_t *vkf, uint32_t i)
{
    switch (i) {
    case OA_VKF_V:
        return &vkf->speed_mps;
    case OA_VKF_B:
        return &vkf->bias_mps2;
#if OA_WITH_VKF_PITCH
    case OA_VKF_TH:
        return &vkf->pitch_rad;
    case OA_VKF_W:
        return &vkf->gyro_bias_rad_s;
#endif
    default:
        return &vkf->scale_err;
    }
}

/* A measurement z of state m with variance r (Q48): x += P H^T y / S, P -= P H^T H P / S. */
static void correct(oa_vkf_t *vkf, uint32_t m, oa_q32_t z, int64_t r, uint32_t *fl)
{
    const uint32_t ns = n_states(vkf);
    const int64_t s = oa_q32_add(cov_get(vkf, m, m), r, fl);
    const oa_q32_t y = oa_q32_sub(z, *state(vkf, m), fl);
    int64_t c[NS];
    for (uint32_t i = 0; i < ns; i++) {
        c[i] = cov_get(vkf, i, m);
        /* K_i y = P_im y / S: Q48 x Q32 / Q48 = Q32 */
        if (i != OA_VKF_K || vkf->cfg.init_scale_sigma > 0) {
            *state(vkf, i) = oa_q32_add(*state(vkf, i), oa_i128_div64(oa_i128_mul64(c[i], y), s, fl), fl);
        }
    }
    for (uint32_t i = 0; i < ns; i++) {
        for (uint32_t j = i; j < ns; j++) {
            if (i == m || j == m) {
                /* P_mj - P_mm P_mj / S = P_mj R / S: P_mm never negative */
                *cov(vkf, i, j) = cov_mul_div(c[i == m ? j : i], r, s, fl);
            } else {
                *cov(vkf, i, j) = oa_q32_sub(*cov(vkf, i, j), cov_mul_div(c[i], c[j], s, fl), fl);
            }
        }
    }
}

/* Bias-jump detection (jump_sigmas): a second innovation of one sign beyond jump_sigmas
 * sqrt(S) re-opens the bias variance before the correction, so this epoch already moves b. */
static void detect_jump(oa_vkf_t *vkf, oa_q32_t gps_speed_mps, uint32_t *fl)
{
    if (vkf->cfg.jump_sigmas == 0u) {
        return;
    }
    const oa_q32_t y = oa_q32_sub(gps_speed_mps, vkf->speed_mps, fl);
    const int64_t s = oa_q32_add(cov_get(vkf, 0, 0), vkf->r_cov, fl);
    /* y^2 (Q64) against k^2 S (Q48 -> Q64), exactly in 128 bits */
    const int64_t k2 = (int64_t)vkf->cfg.jump_sigmas * vkf->cfg.jump_sigmas;
    const oa_i128_t y2 = oa_i128_mul64(y, y);
    /* k2 <= 400, so k2 2^16 fits easily and S k2 is exact in 128 bits (S itself may be large) */
    const oa_i128_t limit = oa_i128_mul64(s, k2 << (2u * OA_Q32_FRAC - QCOV_FRAC));
    if (oa_i128_cmp(y2, limit) <= 0) {
        vkf->jump_run = 0;
        return;
    }
    const bool positive = y > 0;
    vkf->jump_run = (vkf->jump_run > 0u && positive == vkf->jump_positive) ? (uint8_t)(vkf->jump_run + 1u) : 1u;
    vkf->jump_positive = positive;
    if (vkf->jump_run >= OA_VKF_JUMP_EPOCHS) {
        uint32_t flags = 0;
        int64_t reopened = cov_square_of_q32(vkf->cfg.init_bias_sigma_mps2, &flags);
        if (cov_get(vkf, OA_VKF_B, OA_VKF_B) < reopened) {
            /* the old correlations belonged to the old bias */
            for (uint32_t j = 0; j < n_states(vkf); j++) {
                *cov(vkf, OA_VKF_B, j) = 0;
            }
            *cov(vkf, OA_VKF_B, OA_VKF_B) = reopened;
        }
        vkf->jumps++;
        vkf->jump_run = 0;
    }
}

/* The physical bounds on b and k (oa_vkf.h); true if one was applied. */
static bool clamp_state(oa_vkf_t *vkf)
{
    uint32_t ignored = 0; /* a clamp here is the bound doing its job, not an overflow */
    oa_q32_t b = oa_q32_clamp(vkf->bias_mps2, -vkf->cfg.bias_max_mps2, vkf->cfg.bias_max_mps2, &ignored);
    oa_q32_t k = oa_q32_clamp(vkf->scale_err, -vkf->cfg.scale_max, vkf->cfg.scale_max, &ignored);
    bool clamped = b != vkf->bias_mps2 || k != vkf->scale_err;
    vkf->bias_mps2 = b;
    vkf->scale_err = k;
#if OA_WITH_VKF_PITCH
    oa_q32_t w = oa_q32_clamp(vkf->gyro_bias_rad_s, -vkf->cfg.gyro_bias_max_rad_s, vkf->cfg.gyro_bias_max_rad_s, &ignored);
    /* |th| <= 0.5 rad (29 deg): beyond any road and body pitch, inside small_sin's range */
    oa_q32_t th = oa_q32_clamp(vkf->pitch_rad, -OA_Q32_ONE / 2, OA_Q32_ONE / 2, &ignored);
    clamped = clamped || w != vkf->gyro_bias_rad_s || th != vkf->pitch_rad;
    vkf->gyro_bias_rad_s = w;
    vkf->pitch_rad = th;
#endif
    return clamped;
}

oa_err_t oa_vkf_update(oa_vkf_t *vkf, uint32_t tick, oa_q32_t accel_sum, oa_q32_t gps_speed_mps)
{
    vkf->cov_reinit = false;
    if (!vkf->started) {
        vkf->started = true;
        vkf->tick = tick;
        vkf->accel_sum = accel_sum;
        vkf->speed_mps = gps_speed_mps;
#if OA_WITH_VKF_PITCH
        vkf->gyro_angle_rad = vkf->gyro_angle_next_rad;
#endif
        vkf->updates = 1;
        return OA_OK;
    }
    if (tick <= vkf->tick) {
        vkf->rejected_order++;
        return OA_ERR_INVAL;
    }
    uint32_t fl = 0;
#if OA_WITH_VKF_PITCH
    /* standing still at both ends: the gyro's raw rate over the epoch is its bias */
    const bool still = vkf->cfg.pitch_on != 0u && oa_q32_abs(vkf->speed_mps) < vkf->cfg.still_speed_mps &&
                       oa_q32_abs(gps_speed_mps) < vkf->cfg.still_speed_mps;
    const oa_q32_t t_s = oa_q32_div_int(OA_Q32_FROM_INT(tick - vkf->tick), vkf->cfg.sample_rate_hz, &fl);
    const oa_q32_t still_rate =
        still ? oa_q32_div(oa_q32_sub(vkf->gyro_angle_next_rad, vkf->gyro_angle_rad, &fl), t_s, &fl) : 0;
#endif
    predict(vkf, tick - vkf->tick, oa_q32_sub(accel_sum, vkf->accel_sum, &fl), &fl);
    detect_jump(vkf, gps_speed_mps, &fl);
    correct(vkf, OA_VKF_V, gps_speed_mps, vkf->r_cov, &fl);
#if OA_WITH_VKF_PITCH
    if (still) {
        correct(vkf, OA_VKF_W, still_rate, cov_square_of_q32(vkf->cfg.still_rate_sigma_rad_s, &fl), &fl);
        vkf->still_updates++;
    }
#endif
    if (clamp_state(vkf)) {
        vkf->clamps++;
    }
    vkf->fix_flags |= fl;
    cov_repair(vkf, fl);
    vkf->tick = tick;
    vkf->accel_sum = accel_sum;
    vkf->updates++;
    return OA_OK;
}

#if OA_WITH_VKF_PITCH
void oa_vkf_set_gyro_angle(oa_vkf_t *vkf, oa_q32_t gyro_angle_rad)
{
    vkf->gyro_angle_next_rad = gyro_angle_rad;
}

oa_err_t oa_vkf_grade(oa_vkf_t *vkf, oa_q32_t sin_grade, oa_q32_t speed_mps, bool from_alt)
{
    if (vkf->cfg.pitch_on == 0u || !vkf->started) {
        return OA_ERR_INVAL;
    }
    uint32_t fl = 0;
    const oa_q32_t floor_mps = OA_Q32_FROM_INT(10);
    const oa_q32_t sigma_up = from_alt ? vkf->cfg.grade_alt_sigma_mps : vkf->cfg.grade_up_sigma_mps;
    const oa_q32_t sigma_sin = oa_q32_div(sigma_up, speed_mps > floor_mps ? speed_mps : floor_mps, &fl);
    const int64_t r = cov_square_of_q32(sigma_sin, &fl);
    const int64_t s = oa_q32_add(cov_get(vkf, OA_VKF_TH, OA_VKF_TH), r, &fl);
    const oa_q32_t y = oa_q32_sub(sin_grade, vkf->pitch_rad, &fl);
    /* the gate: y^2 (Q64) against k^2 S (Q48 -> Q64), exactly in 128 bits, as detect_jump */
    const int64_t k2 = (int64_t)vkf->cfg.grade_gate_sigmas * vkf->cfg.grade_gate_sigmas;
    if (oa_i128_cmp(oa_i128_mul64(y, y), oa_i128_mul64(s, k2 << (2u * OA_Q32_FRAC - QCOV_FRAC))) > 0) {
        vkf->grade_gated++;
        return OA_ERR_RANGE;
    }
    correct(vkf, OA_VKF_TH, sin_grade, r, &fl);
    if (clamp_state(vkf)) {
        vkf->clamps++;
    }
    vkf->fix_flags |= fl;
    cov_repair(vkf, fl);
    vkf->grade_updates++;
    return OA_OK;
}

#endif

oa_q32_t oa_vkf_coast_sigma(const oa_vkf_t *vkf, uint32_t n_ticks, oa_q32_t dv_mps, oa_q32_t unknown_accel_mps2,
                            uint32_t unknown_ticks, uint32_t *flags)
{
    const int64_t rate = vkf->cfg.sample_rate_hz;
    const uint32_t ns = n_states(vkf);
    const oa_q32_t one_minus_k = oa_q32_sub(OA_Q32_ONE, vkf->scale_err, flags);
    /* the prediction's Jacobian over the coast, as predict's (dV/dk = -dv / (1 - k): the speed
     * change since the observation is (1 - k) times the residual) */
    oa_q32_t e0[NS];
    speed_row(vkf, n_ticks, 0, e0, flags);
    e0[OA_VKF_K] = oa_q32_neg(oa_q32_div(dv_mps, one_minus_k, flags), flags);
    int64_t r0[NS] = {0};
    for (uint32_t j = 0; j < ns; j++) {
        r0[j] = fp_entry(vkf, OA_VKF_V, e0, j, ns, flags);
    }
    int64_t var = r0[0];
    for (uint32_t l = 1; l < ns; l++) {
        if (e0[l] != 0) {
            var = oa_q32_add(var, mul_q32_cov(e0[l], r0[l], flags), flags);
        }
    }
    var = oa_q32_add(var, oa_q32_mul_int(vkf->q_speed_per_tick, n_ticks, flags), flags);
#if OA_WITH_VKF_PITCH
    if (vkf->cfg.pitch_on != 0u) {
        /* the pitch's walk through the coast, integrated twice: g^2 q T^3 / 3 (T in s) */
        const oa_q32_t t_s = oa_q32_div_int(OA_Q32_FROM_INT(n_ticks), rate, flags);
        const oa_q32_t g = oa_q32_from_decimal(OA_GRAVITY_UMPS2, 6, flags);
        const oa_q32_t walk_mps = oa_q32_mul(oa_q32_mul(g, vkf->cfg.pitch_walk_rad, flags), t_s, flags);
        const oa_q32_t sq_t = oa_q32_sqrt(oa_q32_div_int(t_s, 3, flags), flags);
        var = oa_q32_add(var, cov_square_of_q32(oa_q32_mul(walk_mps, sq_t, flags), flags), flags);
    }
#endif
    /* with a gyro what it cannot see acts from the observation on (a turn in the last seconds
     * before an outage already tilts its axis) */
    const uint32_t ticks = vkf->cfg.pitch_on != 0u ? n_ticks : unknown_ticks;
    const oa_q32_t unknown_mps = oa_q32_div_int(oa_q32_mul_int(unknown_accel_mps2, ticks, flags), rate, flags);
    var = oa_q32_add(var, cov_square_of_q32(unknown_mps, flags), flags);
    return cov_sqrt_to_q32(var);
}

int64_t oa_vkf_cov(const oa_vkf_t *vkf, uint32_t i, uint32_t j)
{
    return (i < NS && j < NS) ? cov_get(vkf, i, j) : 0;
}

#if OA_WITH_VKF_PITCH
oa_q32_t oa_vkf_pitch_sigma(const oa_vkf_t *vkf)
{
    return cov_sqrt_to_q32(cov_get(vkf, OA_VKF_TH, OA_VKF_TH));
}
#endif

oa_q32_t oa_vkf_speed_sigma(const oa_vkf_t *vkf)
{
    return cov_sqrt_to_q32(cov_get(vkf, 0, 0));
}

oa_q32_t oa_vkf_bias_sigma(const oa_vkf_t *vkf)
{
    return cov_sqrt_to_q32(cov_get(vkf, 1, 1));
}

oa_q32_t oa_vkf_scale_sigma(const oa_vkf_t *vkf)
{
    return cov_sqrt_to_q32(cov_get(vkf, 2, 2));
}

#endif /* OA_WITH_VKF */
