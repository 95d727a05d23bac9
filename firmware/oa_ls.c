/*
 * oa_ls.c - batch least squares in exact integer arithmetic (see oa_ls.h for the model).
 */
#include "oa_ls.h"

#include <string.h>

#define LS_STATES_MAX 3

void oa_ls_default_config(oa_ls_config_t *cfg)
{
    cfg->states = 2;
    cfg->sample_rate_hz = OA_SAMPLE_RATE_HZ;
    cfg->max_iterations = OA_LS_MAX_ITERATIONS;
    cfg->epsilon = OA_LS_EPSILON_Q32;
}

static oa_err_t check(const oa_ls_config_t *cfg, oa_init_error_t *why)
{
    OA_CHECK_MIN(why, "oa_ls", cfg, states, 2u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_ls", cfg, states, 3u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_ls", cfg, sample_rate_hz, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_ls", cfg, sample_rate_hz, 100u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_ls", cfg, max_iterations, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_ls", cfg, max_iterations, OA_LS_MAX_ITERATIONS, "OA_LS_MAX_ITERATIONS", OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_ls", cfg, epsilon, 0, NULL, OA_INIT_VALUE_Q32);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_ls_check_config(const oa_ls_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_ls_init(oa_ls_t *ls, const oa_ls_config_t *cfg)
{
    if (check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(ls, 0, sizeof(*ls));
    ls->cfg = *cfg;
    return OA_OK;
}

void oa_ls_clear(oa_ls_t *ls)
{
    ls->head = 0;
    ls->count = 0;
}

uint8_t oa_ls_count(const oa_ls_t *ls)
{
    return ls->count;
}

/* The i-th newest observation (0 = newest). */
static const oa_ls_obs_t *newest(const oa_ls_t *ls, unsigned i)
{
    unsigned idx = (ls->head + OA_LS_EPOCHS_MAX - 1u - i) % OA_LS_EPOCHS_MAX;
    return &ls->obs[idx];
}

oa_err_t oa_ls_add(oa_ls_t *ls, uint32_t tick, oa_q32_t gps_speed_mps, oa_q32_t accel_sum)
{
    if (ls->count > 0u && tick <= newest(ls, 0)->tick) {
        ls->rejected_order++;
        return OA_ERR_INVAL;
    }
    oa_ls_obs_t *o = &ls->obs[ls->head];
    o->tick = tick;
    o->gps_speed_mps = gps_speed_mps;
    o->accel_sum = accel_sum;
    ls->head = (uint8_t)((ls->head + 1u) % OA_LS_EPOCHS_MAX);
    if (ls->count < OA_LS_EPOCHS_MAX) {
        ls->count++;
    }
    return OA_OK;
}

/* 2x2 or 3x3 minor determinant helpers on the Hankel moments K[a+b], exact in 128 bits
 * (each entry < 2^46, so each product < 2^92 and the sums stay far below 2^127). */
static oa_i128_t det2(int64_t a, int64_t b, int64_t c, int64_t d)
{
    return oa_i128_sub(oa_i128_mul64(a, d), oa_i128_mul64(b, c));
}

/* Adjugate (symmetric, so cofactors) and determinant of the p x p Hankel matrix M_ab = K[a+b]. */
static oa_i128_t adjugate(const int64_t *k, unsigned p, oa_i128_t adj[LS_STATES_MAX][LS_STATES_MAX],
                          uint32_t *flags)
{
    if (p == 2u) {
        adj[0][0] = oa_i128_from_i64(k[2]);
        adj[0][1] = oa_i128_from_i64(-k[1]);
        adj[1][0] = adj[0][1];
        adj[1][1] = oa_i128_from_i64(k[0]);
        return det2(k[0], k[1], k[1], k[2]);
    }
    adj[0][0] = det2(k[2], k[3], k[3], k[4]);
    adj[0][1] = oa_i128_neg(det2(k[1], k[3], k[2], k[4]));
    adj[0][2] = det2(k[1], k[2], k[2], k[3]);
    adj[1][1] = det2(k[0], k[2], k[2], k[4]);
    adj[1][2] = oa_i128_neg(det2(k[0], k[2], k[1], k[3]));
    adj[2][2] = det2(k[0], k[1], k[1], k[2]);
    adj[1][0] = adj[0][1];
    adj[2][0] = adj[0][2];
    adj[2][1] = adj[1][2];
    /* det = first row of M times first column of adj */
    oa_i128_t det = oa_i128_mul_i64(adj[0][0], k[0], flags);
    det = oa_i128_add(det, oa_i128_mul_i64(adj[1][0], k[1], flags));
    det = oa_i128_add(det, oa_i128_mul_i64(adj[2][0], k[2], flags));
    return det;
}

/* H w for one observation: w0 + w1 k + w2 k^2, saturating. */
static oa_q32_t model(const oa_q32_t *w, unsigned p, int64_t k, uint32_t *flags)
{
    oa_q32_t v = oa_q32_add(w[0], oa_q32_mul_int(w[1], k, flags), flags);
    if (p == 3u) {
        v = oa_q32_add(v, oa_q32_mul_int(w[2], k * k, flags), flags);
    }
    return v;
}

/* k' of the j-th (oldest first) of the n newest observations. Recomputed rather than
 * stored: the solve then needs no per-epoch arrays on the stack (a board has 2.5 KB). */
static int64_t offset(const oa_ls_t *ls, const oa_ls_obs_t *first, unsigned n, unsigned j)
{
    return (int64_t)(newest(ls, n - 1u - j)->tick - first->tick);
}

/* y' = rate z - (A - A_0) of the j-th of the n newest observations, exact. */
static oa_q32_t scaled_obs(const oa_ls_t *ls, const oa_ls_obs_t *first, unsigned n, unsigned j, int64_t rate,
                           uint32_t *flags)
{
    const oa_ls_obs_t *o = newest(ls, n - 1u - j);
    return oa_q32_sub(oa_q32_mul_int(o->gps_speed_mps, rate, flags),
                      oa_q32_sub(o->accel_sum, first->accel_sum, flags), flags);
}

oa_err_t oa_ls_solve(oa_ls_t *ls, uint8_t epochs, oa_ls_result_t *out)
{
    const unsigned p = ls->cfg.states;
    const int64_t rate = ls->cfg.sample_rate_hz;
    unsigned n = epochs < ls->count ? epochs : ls->count;
    /* keep only what fits the span bound, counting from the newest */
    unsigned used = 0;
    while (used < n && newest(ls, 0)->tick - newest(ls, used)->tick <= OA_LS_SPAN_MAX_TICKS) {
        used++;
    }
    n = used;
    if (n < p) {
        ls->singular++;
        return OA_ERR_SINGULAR;
    }
    uint32_t flags = 0;
    const oa_ls_obs_t *first = newest(ls, n - 1u);
    int64_t mom[2 * LS_STATES_MAX - 1] = {0};
    for (unsigned j = 0; j < n; j++) {
        int64_t k = offset(ls, first, n, j);
        int64_t kp = 1;
        for (unsigned a = 0; a < 2u * p - 1u; a++) {
            mom[a] += kp;
            kp *= k;
        }
    }
    oa_i128_t adj[LS_STATES_MAX][LS_STATES_MAX];
    oa_i128_t det = adjugate(mom, p, adj, &flags);
    if (det.hi < 0 || (det.hi == 0 && det.lo == 0u)) {
        ls->singular++;
        return OA_ERR_SINGULAR;
    }
    unsigned adj_bits = 0;
    for (unsigned a = 0; a < p; a++) {
        for (unsigned b = 0; b < p; b++) {
            unsigned bits = oa_i128_bit_length(adj[a][b]);
            adj_bits = bits > adj_bits ? bits : adj_bits;
        }
    }

    oa_q32_t w[LS_STATES_MAX] = {0};
    unsigned it = 0;
    bool converged = false;
    while (it < ls->cfg.max_iterations && !converged) {
        it++;
        /* N = H^T r from the exact integer residuals */
        oa_i128_t nvec[LS_STATES_MAX];
        for (unsigned a = 0; a < p; a++) {
            nvec[a] = oa_i128_from_i64(0);
        }
        for (unsigned j = 0; j < n; j++) {
            int64_t k = offset(ls, first, n, j);
            oa_q32_t r = oa_q32_sub(scaled_obs(ls, first, n, j, rate, &flags), model(w, p, k, &flags), &flags);
            int64_t kp = 1;
            for (unsigned a = 0; a < p; a++) {
                nvec[a] = oa_i128_add(nvec[a], oa_i128_mul64(r, kp));
                kp *= k;
            }
        }
        /* scale N down so that adj * N (p terms) stays below 2^126 */
        unsigned n_bits = 0;
        for (unsigned a = 0; a < p; a++) {
            unsigned bits = oa_i128_bit_length(nvec[a]);
            n_bits = bits > n_bits ? bits : n_bits;
        }
        unsigned shift = adj_bits + n_bits + 2u > 125u ? adj_bits + n_bits + 2u - 125u : 0u;
        if (n_bits > 62u && n_bits - 62u > shift) {
            shift = n_bits - 62u; /* each scaled N must also fit an int64 */
        }
        if (shift > 62u) {
            flags |= OA_FIX_SATURATED;
            break;
        }
        int64_t ns[LS_STATES_MAX];
        for (unsigned a = 0; a < p; a++) {
            ns[a] = oa_i128_shr_round(nvec[a], shift, &flags);
        }
        oa_q32_t step_max = 0;
        for (unsigned i = 0; i < p; i++) {
            oa_i128_t num = oa_i128_from_i64(0);
            for (unsigned a = 0; a < p; a++) {
                num = oa_i128_add(num, oa_i128_mul_i64(adj[i][a], ns[a], &flags));
            }
            oa_q32_t step = oa_q32_mul_int(oa_i128_div128(num, det, &flags), (int64_t)1 << shift, &flags);
            w[i] = oa_q32_add(w[i], step, &flags);
            oa_q32_t mag = oa_q32_abs(step);
            step_max = mag > step_max ? mag : step_max;
        }
        converged = step_max <= ls->cfg.epsilon;
    }
    if (flags != 0u) {
        ls->fix_flags |= flags;
        return OA_ERR_RANGE;
    }

    /* a-posteriori variance of one GPS speed from the residuals (y' is rate * m/s) */
    oa_i128_t rss = oa_i128_from_i64(0);
    for (unsigned j = 0; j < n; j++) {
        oa_q32_t r = oa_q32_sub(scaled_obs(ls, first, n, j, rate, &flags),
                                model(w, p, offset(ls, first, n, j), &flags), &flags);
        rss = oa_i128_add(rss, oa_i128_mul64(r, r));
    }
    oa_q32_t residual_var = -1;
    if (n > p) {
        /* rss is Q64; one shift to Q32, one division by dof * rate^2 */
        residual_var = oa_i128_div64(oa_i128_from_i64(oa_i128_shr_round(rss, 32, &flags)),
                                     (int64_t)(n - p) * rate * rate, &flags);
    }
    out->speed_var_gain = oa_i128_div128(oa_i128_mul_i64(adj[0][0], OA_Q32_ONE, &flags), det, &flags);
    out->bias_var_gain = oa_i128_div128(oa_i128_mul_i64(oa_i128_mul_i64(adj[1][1], rate * rate, &flags),
                                                        OA_Q32_ONE, &flags), det, &flags);
    out->ref_tick = first->tick;
    out->ref_accel_sum = first->accel_sum;
    out->speed_mps = oa_q32_div_int(w[0], rate, &flags);
    out->bias_mps2 = oa_q32_neg(w[1], &flags);
    out->bias_rate_mps3 = p == 3u ? oa_q32_mul_int(w[2], -2 * rate, &flags) : 0;
    out->residual_var = residual_var;
    out->epochs = (uint8_t)n;
    out->iterations = (uint8_t)it;
    out->converged = converged;
    ls->fix_flags |= flags;
    ls->solves++;
    if (!converged) {
        ls->not_converged++;
    }
    return OA_OK;
}

oa_q32_t oa_ls_speed_at(const oa_ls_result_t *res, uint8_t sample_rate_hz, uint32_t tick,
                        oa_q32_t accel_sum, uint32_t *flags)
{
    const int64_t rate = sample_rate_hz == 0u ? 1 : sample_rate_hz;
    const int64_t k = (int64_t)tick - (int64_t)res->ref_tick;
    /* everything times 2 rate^2, one rounding at the end:
     * 2 rate^2 V0 + 2 rate (dA - b k) - bdot k^2 */
    oa_i128_t num = oa_i128_mul64(res->speed_mps, 2 * rate * rate);
    oa_q32_t da = oa_q32_sub(accel_sum, res->ref_accel_sum, flags);
    num = oa_i128_add(num, oa_i128_mul64(da, 2 * rate));
    num = oa_i128_sub(num, oa_i128_mul_i64(oa_i128_mul64(res->bias_mps2, k), 2 * rate, flags));
    num = oa_i128_sub(num, oa_i128_mul64(res->bias_rate_mps3, k * k));
    return oa_i128_div64(num, 2 * rate * rate, flags);
}
