/*
 * oa_rls.c - recursive LS with forgetting; covariance in Q8.56 (see oa_rls.h).
 */
#include "oa_rls.h"

#include <string.h>

#define QCOV_ONE ((int64_t)1 << OA_RLS_COV_FRAC)
/* Floors: (0.1 mm/s)^2 and (1 um/s^2)^2, far below anything the filter reaches in use, so
 * they only stop rounding from driving a diagonal to zero. */
#define P00_FLOOR ((int64_t)720575940) /* 1e-8 * 2^56 */
#define P11_FLOOR ((int64_t)72058)     /* 1e-12 * 2^56 */
/* P01 shrink steps allowed before giving up and re-initialising. */
#define DET_REPAIR_STEPS 16u

void oa_rls_default_config(oa_rls_config_t *cfg)
{
    uint32_t flags = 0;
    cfg->sample_rate_hz = OA_SAMPLE_RATE_HZ;
    cfg->lambda = oa_q32_from_decimal(OA_RLS_LAMBDA_PPM, 6, &flags);
    cfg->gps_sigma_mps = oa_q32_from_decimal(OA_RLS_GPS_SIGMA_MMPS, 3, &flags);
    cfg->init_speed_sigma_mps = oa_q32_from_decimal(OA_RLS_INIT_SPEED_SIGMA_MMPS, 3, &flags);
    cfg->init_bias_sigma_mps2 = oa_q32_from_decimal(OA_RLS_INIT_BIAS_SIGMA_MMPS2, 3, &flags);
    cfg->accel_noise_mps2 = 0;
    cfg->bias_walk_mps2 = 0;
    cfg->jump_sigmas = 0;
}

#if OA_WITH_RLS

static int64_t qcov_mul(int64_t a, int64_t b, uint32_t *flags)
{
    return oa_i128_shr_round(oa_i128_mul64(a, b), OA_RLS_COV_FRAC, flags);
}

static int64_t qcov_div(int64_t a, int64_t b, uint32_t *flags)
{
    return oa_i128_div64(oa_i128_mul64(a, QCOV_ONE), b, flags);
}

/* sigma (Q32) squared into the covariance format. */
static int64_t qcov_square_of_q32(oa_q32_t sigma, uint32_t *flags)
{
    return oa_i128_shr_round(oa_i128_mul64(sigma, sigma), 2u * OA_Q32_FRAC - OA_RLS_COV_FRAC, flags);
}

/* sqrt of a Q8.56 variance as a Q32 sigma: sqrt(x 2^-56) 2^32 = sqrt(x 2^8). */
static oa_q32_t qcov_sqrt_to_q32(int64_t var)
{
    if (var <= 0) {
        return 0;
    }
    if (var < ((int64_t)1 << 55)) {
        return (oa_q32_t)oa_isqrt64((uint64_t)var << 8);
    }
    return (oa_q32_t)oa_isqrt64((uint64_t)var) << 4;
}

static void cov_init(oa_rls_t *rls, uint32_t *flags)
{
    rls->p00 = qcov_square_of_q32(rls->cfg.init_speed_sigma_mps, flags);
    rls->p01 = 0;
    rls->p11 = qcov_square_of_q32(rls->cfg.init_bias_sigma_mps2, flags);
}

static oa_err_t check(const oa_rls_config_t *cfg, oa_init_error_t *why)
{
    /* sigmas up to 8 keep sigma^2 (and the first propagation) inside the Q8.56 range */
    const oa_q32_t sigma_max = OA_Q32_FROM_INT(8);
    OA_CHECK_MIN(why, "oa_rls", cfg, sample_rate_hz, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_rls", cfg, sample_rate_hz, 100u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_ABOVE(why, "oa_rls", cfg, lambda, OA_Q32_ONE / 2, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_rls", cfg, lambda, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_rls", cfg, gps_sigma_mps, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_rls", cfg, gps_sigma_mps, sigma_max, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_rls", cfg, init_speed_sigma_mps, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_rls", cfg, init_speed_sigma_mps, sigma_max, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_ABOVE(why, "oa_rls", cfg, init_bias_sigma_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_rls", cfg, init_bias_sigma_mps2, sigma_max, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_rls", cfg, accel_noise_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_rls", cfg, accel_noise_mps2, sigma_max, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_rls", cfg, bias_walk_mps2, 0, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_rls", cfg, bias_walk_mps2, sigma_max, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_rls", cfg, jump_sigmas, 20u, NULL, OA_INIT_VALUE_INT);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_rls_check_config(const oa_rls_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_rls_init(oa_rls_t *rls, const oa_rls_config_t *cfg)
{
    if (check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(rls, 0, sizeof(*rls));
    rls->cfg = *cfg;
    uint32_t flags = 0;
    rls->r_cov = qcov_square_of_q32(cfg->gps_sigma_mps, &flags);
    if (rls->r_cov <= 0) {
        return OA_ERR_INVAL; /* sigma so small that sigma^2 rounds to 0 in Q8.56 */
    }
    /* 1/lambda = 2^88 / lambda_q32, in Q56 */
    rls->inv_lambda = oa_i128_div64(oa_i128_mul64((int64_t)1 << 44, (int64_t)1 << 44), cfg->lambda, &flags);
    /* per-tick speed variance (accel_noise/rate)^2 and per-second bias variance walk^2 */
    rls->q_speed_per_tick = qcov_square_of_q32(oa_q32_div_int(cfg->accel_noise_mps2, cfg->sample_rate_hz, &flags), &flags);
    rls->q_bias_per_s = qcov_square_of_q32(cfg->bias_walk_mps2, &flags);
    cov_init(rls, &flags);
    rls->fix_flags = flags;
    return OA_OK;
}

bool oa_rls_cov_valid(const oa_rls_t *rls)
{
    if (rls->p00 <= 0 || rls->p11 <= 0) {
        return false;
    }
    oa_i128_t det = oa_i128_sub(oa_i128_mul64(rls->p00, rls->p11), oa_i128_mul64(rls->p01, rls->p01));
    return !oa_i128_is_neg(det) && (det.hi != 0 || det.lo != 0u);
}

/* Floors and det > 0; returns false when P cannot be kept positive definite. */
static bool cov_repair(oa_rls_t *rls)
{
    if (rls->p00 < P00_FLOOR) {
        rls->p00 = P00_FLOOR;
    }
    if (rls->p11 < P11_FLOOR) {
        rls->p11 = P11_FLOOR;
    }
    bool repaired = false;
    for (unsigned i = 0; i < DET_REPAIR_STEPS && !oa_rls_cov_valid(rls); i++) {
        rls->p01 -= rls->p01 / 16; /* shrink the correlation by 1/16 */
        repaired = true;
    }
    if (repaired) {
        rls->det_repairs++;
    }
    return oa_rls_cov_valid(rls);
}

typedef enum { JUMP_NONE, JUMP_HOLD, JUMP_FOUND } jump_verdict_t;

/* innovation^2 > jump_sigmas^2 s (exact in 128 bits: innovation^2 is Q64, s is Q56, shifted
 * up by 8). The first such innovation is held back (not applied: an outlier must not pull the
 * state, or its aftermath looks like a jump the other way); OA_RLS_JUMP_EPOCHS of one sign in
 * a row are a jump. */
static jump_verdict_t jump_test(oa_rls_t *rls, oa_q32_t innovation, int64_t s, uint32_t *flags)
{
    const int64_t k = rls->cfg.jump_sigmas;
    oa_i128_t lhs = oa_i128_mul64(innovation, innovation);
    oa_i128_t rhs = oa_i128_mul_i64(oa_i128_mul64(s, k * k), 256, flags);
    /* same sign each time: a jump keeps pushing one way, while an outlier's next innovation
     * points back (the state moved towards it) */
    bool positive = innovation > 0;
    if (oa_i128_is_neg(oa_i128_sub(rhs, lhs))) {
        rls->jump_run = rls->jump_run != 0u && positive != rls->jump_positive ? 1u : (uint8_t)(rls->jump_run + 1u);
        rls->jump_positive = positive;
    } else {
        rls->jump_run = 0;
    }
    if (rls->jump_run >= OA_RLS_JUMP_EPOCHS) {
        rls->jump_run = 0;
        return JUMP_FOUND;
    }
    return rls->jump_run != 0u ? JUMP_HOLD : JUMP_NONE;
}

oa_err_t oa_rls_update(oa_rls_t *rls, uint32_t tick, oa_q32_t accel_sum, oa_q32_t gps_speed_mps)
{
    uint32_t flags = 0;
    rls->cov_reinit = false;
    if (!rls->started) {
        rls->started = true;
        rls->tick = tick;
        rls->accel_sum = accel_sum;
        rls->speed_mps = gps_speed_mps;
        rls->bias_mps2 = 0;
        cov_init(rls, &flags);
        rls->updates++;
        rls->fix_flags |= flags;
        return OA_OK;
    }
    if (tick <= rls->tick) {
        rls->rejected_order++;
        return OA_ERR_INVAL;
    }
    const int64_t rate = rls->cfg.sample_rate_hz;
    const int64_t dk = (int64_t)(tick - rls->tick);

    /* propagate the state with the known input, one rounding */
    oa_q32_t dv_num = oa_q32_sub(oa_q32_sub(accel_sum, rls->accel_sum, &flags),
                                 oa_q32_mul_int(rls->bias_mps2, dk, &flags), &flags);
    rls->speed_mps = oa_q32_add(rls->speed_mps, oa_q32_div_int(dv_num, rate, &flags), &flags);
    rls->tick = tick;
    rls->accel_sum = accel_sum;

    /* P <- F P F^T / lambda, with dt = dk/rate kept as the integer pair (one rounding each):
     * P00 + (dk^2 P11 - 2 dk rate P01)/rate^2,  P01 - dk P11/rate */
    oa_i128_t n00 = oa_i128_mul64(rls->p00, rate * rate);
    n00 = oa_i128_sub(n00, oa_i128_mul64(rls->p01, 2 * dk * rate));
    n00 = oa_i128_add(n00, oa_i128_mul_i64(oa_i128_mul64(rls->p11, dk), dk, &flags));
    int64_t p00 = oa_i128_div64(n00, rate * rate, &flags);
    int64_t p01 = oa_q32_sub(rls->p01, oa_i128_div64(oa_i128_mul64(rls->p11, dk), rate, &flags), &flags);
    int64_t p11 = rls->p11;
    p00 = qcov_mul(p00, rls->inv_lambda, &flags);
    p01 = qcov_mul(p01, rls->inv_lambda, &flags);
    p11 = qcov_mul(p11, rls->inv_lambda, &flags);
    /* + Q over dt = dk/rate: the sample noise walks the speed (dk q_v), the bias walk adds
     * q_b [dt^3/3, -dt^2/2; -dt^2/2, dt] (b enters the speed with a minus sign) */
    if (rls->q_speed_per_tick != 0 || rls->q_bias_per_s != 0) {
        p00 = oa_q32_add(p00, oa_q32_mul_int(rls->q_speed_per_tick, dk, &flags), &flags);
        oa_i128_t qb = oa_i128_mul64(rls->q_bias_per_s, dk);
        p11 = oa_q32_add(p11, oa_i128_div64(qb, rate, &flags), &flags);
        p01 = oa_q32_sub(p01, oa_i128_div64(oa_i128_mul_i64(qb, dk, &flags), 2 * rate * rate, &flags), &flags);
        p00 = oa_q32_add(p00, oa_i128_div64(oa_i128_mul_i64(oa_i128_mul_i64(qb, dk, &flags), dk, &flags),
                                            3 * rate * rate * rate, &flags), &flags);
    }

    /* update with H = [1, 0]: gains, state, then P in Joseph form */
    int64_t s = oa_q32_add(p00, rls->r_cov, &flags);
    oa_q32_t innovation = oa_q32_sub(gps_speed_mps, rls->speed_mps, &flags);
    jump_verdict_t jump = rls->cfg.jump_sigmas != 0u ? jump_test(rls, innovation, s, &flags) : JUMP_NONE;
    if (jump == JUMP_HOLD) {
        rls->p00 = p00; /* propagated, not updated: the next epoch decides */
        rls->p01 = p01;
        rls->p11 = p11;
        rls->jump_held++;
        rls->fix_flags |= flags;
        return OA_OK;
    }
    if (jump == JUMP_FOUND) {
        /* re-open speed and bias: this epoch re-seeds the speed, the next ones learn the bias */
        p00 = qcov_square_of_q32(rls->cfg.init_speed_sigma_mps, &flags);
        p11 = qcov_square_of_q32(rls->cfg.init_bias_sigma_mps2, &flags);
        p01 = 0;
        s = oa_q32_add(p00, rls->r_cov, &flags);
        rls->jumps++;
    }
    int64_t k0 = qcov_div(p00, s, &flags);
    int64_t k1 = qcov_div(p01, s, &flags);
    rls->speed_mps = oa_q32_add(rls->speed_mps, qcov_mul(k0, innovation, &flags), &flags);
    rls->bias_mps2 = oa_q32_add(rls->bias_mps2, qcov_mul(k1, innovation, &flags), &flags);

    int64_t one_minus_k0 = QCOV_ONE - k0;
    int64_t j00 = oa_q32_add(qcov_mul(qcov_mul(one_minus_k0, one_minus_k0, &flags), p00, &flags),
                             qcov_mul(qcov_mul(k0, k0, &flags), rls->r_cov, &flags), &flags);
    int64_t j01 = oa_q32_add(qcov_mul(one_minus_k0, oa_q32_sub(p01, qcov_mul(k1, p00, &flags), &flags), &flags),
                             qcov_mul(qcov_mul(k0, k1, &flags), rls->r_cov, &flags), &flags);
    int64_t j11 = oa_q32_add(oa_q32_sub(p11, oa_q32_mul_int(qcov_mul(k1, p01, &flags), 2, &flags), &flags),
                             qcov_mul(k1, qcov_mul(k1, s, &flags), &flags), &flags);
    rls->p00 = j00;
    rls->p01 = j01;
    rls->p11 = j11;
    rls->updates++;

    if ((flags & OA_FIX_SATURATED) != 0u || !cov_repair(rls)) {
        cov_init(rls, &flags);
        rls->reinits++;
        rls->cov_reinit = true;
    }
    rls->fix_flags |= flags;
    return OA_OK;
}

oa_q32_t oa_rls_speed_sigma(const oa_rls_t *rls)
{
    return qcov_sqrt_to_q32(rls->p00);
}

oa_q32_t oa_rls_bias_sigma(const oa_rls_t *rls)
{
    return qcov_sqrt_to_q32(rls->p11);
}

#endif /* OA_WITH_RLS */
