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
/* Off-diagonal shrink steps (by 1/8 each) before the covariance is re-initialised. */
#define CORR_REPAIR_STEPS 16u

/* Q32 x Q48 -> Q48 (f a Jacobian entry, p a covariance entry). */
static int64_t mul_q32_cov(oa_q32_t f, int64_t p, uint32_t *flags)
{
    return oa_i128_shr_round(oa_i128_mul64(f, p), OA_Q32_FRAC, flags);
}

/* p + f1 q + f2 r (one entry of F P), saturating. */
static int64_t row_entry(int64_t p, oa_q32_t f1, int64_t q, oa_q32_t f2, int64_t r, uint32_t *flags)
{
    return oa_q32_add(oa_q32_add(p, mul_q32_cov(f1, q, flags), flags), mul_q32_cov(f2, r, flags), flags);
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
}

static void cov_init(oa_vkf_t *vkf, uint32_t *flags)
{
    vkf->p00 = cov_square_of_q32(vkf->cfg.init_speed_sigma_mps, flags);
    vkf->p11 = cov_square_of_q32(vkf->cfg.init_bias_sigma_mps2, flags);
    vkf->p22 = cov_square_of_q32(vkf->cfg.init_scale_sigma, flags);
    vkf->p01 = 0;
    vkf->p02 = 0;
    vkf->p12 = 0;
}

oa_err_t oa_vkf_init(oa_vkf_t *vkf, const oa_vkf_config_t *cfg)
{
    /* sigmas up to 8 keep sigma^2 and a first propagation far inside the Q16.48 range */
    const oa_q32_t sigma_max = OA_Q32_FROM_INT(8);
    if (cfg->sample_rate_hz == 0u || cfg->sample_rate_hz > 100u || cfg->gps_sigma_mps <= 0 ||
        cfg->gps_sigma_mps > sigma_max || cfg->init_speed_sigma_mps <= 0 || cfg->init_speed_sigma_mps > sigma_max ||
        cfg->init_bias_sigma_mps2 <= 0 || cfg->init_bias_sigma_mps2 > sigma_max || cfg->init_scale_sigma < 0 ||
        cfg->init_scale_sigma > OA_Q32_ONE || cfg->accel_noise_mps2 < 0 || cfg->accel_noise_mps2 > sigma_max ||
        cfg->bias_walk_mps2 < 0 || cfg->bias_walk_mps2 > OA_Q32_ONE || cfg->scale_walk < 0 ||
        cfg->scale_walk > OA_Q32_ONE || cfg->bias_max_mps2 <= 0 || cfg->bias_max_mps2 > sigma_max ||
        cfg->scale_max < 0 || cfg->scale_max > OA_Q32_ONE / 2 || cfg->jump_sigmas > 20u) {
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
    if (vkf->p00 < P00_FLOOR) {
        vkf->p00 = P00_FLOOR;
    }
    if (vkf->p11 < P11_FLOOR) {
        vkf->p11 = P11_FLOOR;
    }
    /* k not estimated: its row and column stay exactly 0 (the 2-state filter), no floor */
    const bool scale_on = vkf->cfg.init_scale_sigma > 0;
    if (scale_on && vkf->p22 < P22_FLOOR) {
        vkf->p22 = P22_FLOOR;
    }
    bool ok = step_flags == 0u && bound_corr(&vkf->p01, vkf->p00, vkf->p11) &&
              (!scale_on ||
               (bound_corr(&vkf->p02, vkf->p00, vkf->p22) && bound_corr(&vkf->p12, vkf->p11, vkf->p22)));
    if (!ok) {
        uint32_t flags = 0;
        cov_init(vkf, &flags);
        vkf->reinits++;
        vkf->cov_reinit = true;
    }
}

/* The prediction from the last observation over n ticks with input sum d_accel_sum. */
static void predict(oa_vkf_t *vkf, uint32_t n, oa_q32_t d_accel_sum, uint32_t *fl)
{
    const int64_t rate = vkf->cfg.sample_rate_hz;
    const oa_q32_t one_minus_k = oa_q32_sub(OA_Q32_ONE, vkf->scale_err, fl);
    const oa_q32_t resid = oa_q32_sub(d_accel_sum, oa_q32_mul_int(vkf->bias_mps2, n, fl), fl);
    vkf->speed_mps = oa_q32_add(vkf->speed_mps, oa_q32_div_int(oa_q32_mul(one_minus_k, resid, fl), rate, fl), fl);
    /* F's first row: dV/db = -(1 - k) n / rate, dV/dk = -(dA - b n) / rate */
    const oa_q32_t f1 = oa_q32_neg(oa_q32_div_int(oa_q32_mul_int(one_minus_k, n, fl), rate, fl), fl);
    const oa_q32_t f2 = oa_q32_neg(oa_q32_div_int(resid, rate, fl), fl);
    /* row 0 of F P, then (F P F^T)_00 = r00 + f1 r01 + f2 r02; rows 1 and 2 of P stay */
    const int64_t r00 = row_entry(vkf->p00, f1, vkf->p01, f2, vkf->p02, fl);
    const int64_t r01 = row_entry(vkf->p01, f1, vkf->p11, f2, vkf->p12, fl);
    const int64_t r02 = row_entry(vkf->p02, f1, vkf->p12, f2, vkf->p22, fl);
    vkf->p00 = row_entry(r00, f1, r01, f2, r02, fl);
    vkf->p01 = r01;
    vkf->p02 = r02;
    /* Q: per tick and per second (n ticks = n / rate s); saturating, like every sum here */
    vkf->p00 = oa_q32_add(vkf->p00, oa_q32_mul_int(vkf->q_speed_per_tick, n, fl), fl);
    vkf->p11 = oa_q32_add(vkf->p11, oa_q32_div_int(oa_q32_mul_int(vkf->q_bias_per_s, n, fl), rate, fl), fl);
    vkf->p22 = oa_q32_add(vkf->p22, oa_q32_div_int(oa_q32_mul_int(vkf->q_scale_per_s, n, fl), rate, fl), fl);
}

/* The GPS speed z: x += P H^T y / S, P -= P H^T H P / S. */
static void correct(oa_vkf_t *vkf, oa_q32_t gps_speed_mps, uint32_t *fl)
{
    const int64_t s = oa_q32_add(vkf->p00, vkf->r_cov, fl);
    const oa_q32_t y = oa_q32_sub(gps_speed_mps, vkf->speed_mps, fl);
    /* K_i y = P_i0 y / S: Q48 x Q32 / Q48 = Q32 */
    vkf->speed_mps = oa_q32_add(vkf->speed_mps, oa_i128_div64(oa_i128_mul64(vkf->p00, y), s, fl), fl);
    vkf->bias_mps2 = oa_q32_add(vkf->bias_mps2, oa_i128_div64(oa_i128_mul64(vkf->p01, y), s, fl), fl);
    if (vkf->cfg.init_scale_sigma > 0) {
        vkf->scale_err = oa_q32_add(vkf->scale_err, oa_i128_div64(oa_i128_mul64(vkf->p02, y), s, fl), fl);
    }
    const int64_t p00 = vkf->p00, p01 = vkf->p01, p02 = vkf->p02;
    vkf->p11 = oa_q32_sub(vkf->p11, cov_mul_div(p01, p01, s, fl), fl);
    vkf->p12 = oa_q32_sub(vkf->p12, cov_mul_div(p01, p02, s, fl), fl);
    vkf->p22 = oa_q32_sub(vkf->p22, cov_mul_div(p02, p02, s, fl), fl);
    vkf->p00 = cov_mul_div(p00, vkf->r_cov, s, fl); /* P00 - P00^2/S = P00 R / S, never negative */
    vkf->p01 = cov_mul_div(p01, vkf->r_cov, s, fl);
    vkf->p02 = cov_mul_div(p02, vkf->r_cov, s, fl);
}

/* Bias-jump detection (jump_sigmas): a second innovation of one sign beyond jump_sigmas
 * sqrt(S) re-opens the bias variance before the correction, so this epoch already moves b. */
static void detect_jump(oa_vkf_t *vkf, oa_q32_t gps_speed_mps, uint32_t *fl)
{
    if (vkf->cfg.jump_sigmas == 0u) {
        return;
    }
    const oa_q32_t y = oa_q32_sub(gps_speed_mps, vkf->speed_mps, fl);
    const int64_t s = oa_q32_add(vkf->p00, vkf->r_cov, fl);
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
        if (vkf->p11 < reopened) {
            vkf->p11 = reopened;
            vkf->p01 = 0; /* the old correlation belonged to the old bias */
            vkf->p12 = 0;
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
        vkf->updates = 1;
        return OA_OK;
    }
    if (tick <= vkf->tick) {
        vkf->rejected_order++;
        return OA_ERR_INVAL;
    }
    uint32_t fl = 0;
    predict(vkf, tick - vkf->tick, oa_q32_sub(accel_sum, vkf->accel_sum, &fl), &fl);
    detect_jump(vkf, gps_speed_mps, &fl);
    correct(vkf, gps_speed_mps, &fl);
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

oa_q32_t oa_vkf_coast_sigma(const oa_vkf_t *vkf, uint32_t n_ticks, oa_q32_t dv_mps, oa_q32_t unknown_accel_mps2,
                            uint32_t unknown_ticks, uint32_t *flags)
{
    const int64_t rate = vkf->cfg.sample_rate_hz;
    const oa_q32_t one_minus_k = oa_q32_sub(OA_Q32_ONE, vkf->scale_err, flags);
    /* the prediction's Jacobian over the coast: dV/db = -(1 - k) n / rate, dV/dk = -dv / (1 - k) */
    const oa_q32_t f1 = oa_q32_neg(oa_q32_div_int(oa_q32_mul_int(one_minus_k, n_ticks, flags), rate, flags), flags);
    const oa_q32_t f2 = oa_q32_neg(oa_q32_div(dv_mps, one_minus_k, flags), flags);
    const int64_t r0 = row_entry(vkf->p00, f1, vkf->p01, f2, vkf->p02, flags);
    const int64_t r1 = row_entry(vkf->p01, f1, vkf->p11, f2, vkf->p12, flags);
    const int64_t r2 = row_entry(vkf->p02, f1, vkf->p12, f2, vkf->p22, flags);
    int64_t var = row_entry(r0, f1, r1, f2, r2, flags);
    var = oa_q32_add(var, oa_q32_mul_int(vkf->q_speed_per_tick, n_ticks, flags), flags);
    const oa_q32_t unknown_mps = oa_q32_div_int(oa_q32_mul_int(unknown_accel_mps2, unknown_ticks, flags), rate, flags);
    var = oa_q32_add(var, cov_square_of_q32(unknown_mps, flags), flags);
    return cov_sqrt_to_q32(var);
}

oa_q32_t oa_vkf_speed_sigma(const oa_vkf_t *vkf)
{
    return cov_sqrt_to_q32(vkf->p00);
}

oa_q32_t oa_vkf_bias_sigma(const oa_vkf_t *vkf)
{
    return cov_sqrt_to_q32(vkf->p11);
}

oa_q32_t oa_vkf_scale_sigma(const oa_vkf_t *vkf)
{
    return cov_sqrt_to_q32(vkf->p22);
}

#endif /* OA_WITH_VKF */
