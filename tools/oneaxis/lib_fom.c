/* lib_fom.c - figures of merit of a replay; host code, doubles. */
#include "lib_fom.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void *grow(void *p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap) {
        return p;
    }
    size_t ncap = *cap ? *cap * 2 : 4096;
    while (ncap < need) {
        ncap *= 2;
    }
    void *q = realloc(p, ncap * elem);
    if (q == NULL) {
        fprintf(stderr, "oneaxis: out of memory\n");
        exit(1);
    }
    *cap = ncap;
    return q;
}

void oa_fom_init(oa_fom_t *f, double sample_rate_hz)
{
    memset(f, 0, sizeof *f);
    f->sample_rate_hz = sample_rate_hz;
}

void oa_fom_free(oa_fom_t *f)
{
    free(f->samples);
    free(f->truth);
    free(f->ref);
    free(f->epochs);
    memset(f, 0, sizeof *f);
}

void oa_fom_reserve(oa_fom_t *f, size_t samples)
{
    f->samples = grow(f->samples, &f->cap_samples, samples, sizeof *f->samples);
}

void oa_fom_add_outage(oa_fom_t *f, uint64_t from_us, uint64_t to_us)
{
    if (f->n_outages < OA_FOM_MAX_OUTAGES) {
        f->outage_from_us[f->n_outages] = from_us;
        f->outage_to_us[f->n_outages] = to_us;
        f->n_outages++;
    }
}

void oa_fom_add_truth(oa_fom_t *f, uint64_t t_us, double speed, double dist, double bias)
{
    f->truth = grow(f->truth, &f->cap_truth, f->n_truth + 1, sizeof *f->truth);
    f->truth[f->n_truth++] = (oa_fom_truth_t){t_us, speed, dist, bias};
}

void oa_fom_add_ref(oa_fom_t *f, uint64_t t_us, double speed)
{
    f->ref = grow(f->ref, &f->cap_ref, f->n_ref + 1, sizeof *f->ref);
    f->ref[f->n_ref++] = (oa_fom_ref_t){t_us, speed};
}

void oa_fom_add_sample(oa_fom_t *f, const oa_fom_sample_t *s)
{
    f->samples = grow(f->samples, &f->cap_samples, f->n_samples + 1, sizeof *f->samples);
    f->samples[f->n_samples++] = *s;
}

void oa_fom_add_epoch(oa_fom_t *f, uint32_t obs_tick, double gps_speed_mps)
{
    f->epochs = grow(f->epochs, &f->cap_epochs, f->n_epochs + 1, sizeof *f->epochs);
    f->epochs[f->n_epochs++] = (oa_fom_epoch_t){obs_tick, gps_speed_mps};
}

/* Index of the sample with this tick (ticks rise by one per sample). */
static const oa_fom_sample_t *sample_at_tick(const oa_fom_t *f, uint32_t tick)
{
    if (f->n_samples == 0) {
        return NULL;
    }
    uint32_t first = f->samples[0].tick;
    if (tick < first || (size_t)(tick - first) >= f->n_samples) {
        return NULL;
    }
    const oa_fom_sample_t *s = &f->samples[tick - first];
    return s->tick == tick ? s : NULL;
}

/* Truth record at exactly t_us (truth is written with each sample), else NULL. */
static const oa_fom_truth_t *truth_at(const oa_fom_t *f, uint64_t t_us, size_t *hint)
{
    size_t i = *hint;
    while (i < f->n_truth && f->truth[i].t_us < t_us) {
        i++;
    }
    *hint = i;
    return (i < f->n_truth && f->truth[i].t_us == t_us) ? &f->truth[i] : NULL;
}

double oa_fom_ref_speed_at(const oa_fom_t *f, uint64_t t_us)
{
    if (f->n_truth > 0) {
        size_t hint = 0;
        /* binary search would do; this is only used for single look-ups */
        size_t lo = 0, hi = f->n_truth;
        while (lo < hi) {
            size_t mid = (lo + hi) / 2;
            if (f->truth[mid].t_us < t_us) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        hint = lo;
        const oa_fom_truth_t *t = truth_at(f, t_us, &hint);
        return t ? t->speed_mps : NAN;
    }
    if (f->n_ref < 2 || t_us < f->ref[0].t_us || t_us > f->ref[f->n_ref - 1].t_us) {
        return NAN;
    }
    size_t lo = 0, hi = f->n_ref - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (f->ref[mid].t_us <= t_us) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    const oa_fom_ref_t *a = &f->ref[lo], *b = &f->ref[hi];
    if (b->t_us == a->t_us) {
        return a->speed_mps;
    }
    double w = (double)(t_us - a->t_us) / (double)(b->t_us - a->t_us);
    return a->speed_mps + w * (b->speed_mps - a->speed_mps);
}

static int in_outage(const oa_fom_t *f, uint64_t t_us, size_t *which)
{
    for (size_t i = 0; i < f->n_outages; i++) {
        if (t_us >= f->outage_from_us[i] && t_us < f->outage_to_us[i]) {
            *which = i;
            return 1;
        }
    }
    return 0;
}

void oa_fom_finish(const oa_fom_t *f, oa_fom_result_t *r)
{
    memset(r, 0, sizeof *r);
    r->samples = (uint32_t)f->n_samples;
    r->epochs = (uint32_t)f->n_epochs;
    if (f->n_samples == 0) {
        return;
    }
    r->resets = f->samples[f->n_samples - 1].resets;
    r->duration_s = (double)(f->samples[f->n_samples - 1].t_us - f->samples[0].t_us) / 1e6;

    /* first: the core has a speed (an epoch applied), from the caller's start on; start: it
     * also has a bias. An outage counts from first (a driver's tunnel does not wait for the
     * bias to converge); every other figure from start. */
    size_t first_speed = 0;
    while (first_speed < f->n_samples &&
           (f->samples[first_speed].epochs == 0 || f->samples[first_speed].t_us < f->eval_from_us)) {
        first_speed++;
    }
    size_t start = first_speed;
    while (start < f->n_samples && !f->samples[start].bias_valid) {
        start++;
    }
    if (first_speed == f->n_samples) {
        return;
    }
    /* no bias ever: only the outages' figures (start past the end skips the rest) */
    if (start < f->n_samples) {
        r->eval_from_s = (double)f->samples[start].t_us / 1e6;
    }
    const uint32_t start_tick = start < f->n_samples ? f->samples[start].tick : UINT32_MAX;

    /* against GPS, at each epoch's time of validity */
    double sv = 0, sp = 0, gps_dist = 0, prev_speed = 0;
    size_t nv = 0;
    const oa_fom_sample_t *first = NULL;
    uint32_t prev_tick = 0;
    for (size_t e = 0; e < f->n_epochs; e++) {
        const oa_fom_sample_t *s = sample_at_tick(f, f->epochs[e].tick);
        if (s == NULL || s->tick < start_tick) {
            continue;
        }
        double g = f->epochs[e].gps_speed_mps;
        if (first == NULL) {
            first = s;
        } else {
            gps_dist += 0.5 * (g + prev_speed) * (double)(s->tick - prev_tick) / f->sample_rate_hz;
        }
        double dv = s->speed_mps - g, dp = (s->distance_m - first->distance_m) - gps_dist;
        sv += dv * dv;
        sp += dp * dp;
        nv++;
        prev_speed = g;
        prev_tick = s->tick;
    }
    if (nv > 0) {
        r->v_rss_mps = sqrt(sv / (double)nv);
        r->pos_rss_m = sqrt(sp / (double)nv);
    }

    /* bias: mean and spread about it over the samples with an estimate */
    double bsum = 0, bsq = 0, rsum = 0;
    size_t nb = 0;
    for (size_t i = start; i < f->n_samples; i++) {
        if (f->samples[i].bias_valid) {
            bsum += f->samples[i].bias_mps2;
            rsum += f->samples[i].bias_rate_mps3;
            nb++;
        }
    }
    if (nb > 0) {
        r->bias_mean = bsum / (double)nb;
        r->bias_rate_mean = rsum / (double)nb;
        for (size_t i = start; i < f->n_samples; i++) {
            if (f->samples[i].bias_valid) {
                double d = f->samples[i].bias_mps2 - r->bias_mean;
                bsq += d * d;
            }
        }
        r->bias_rms = sqrt(bsq / (double)nb);
    }

    /* against truth or the reference speed */
    r->have_truth = f->n_truth > 0;
    r->have_ref = !r->have_truth && f->n_ref > 1;
    if (!r->have_truth && !r->have_ref) {
        return;
    }
    double ve2 = 0, ref_dist = 0, ref0 = 0, ov2 = 0, prev_ref = NAN;
    /* the same from first_speed, for an outage that begins before start (outage_early) */
    double ref_dist_all = 0, ref0_all = 0, prev_ref_all = NAN, ins0_all = 0;
    double outage_err0[OA_FOM_MAX_OUTAGES];
    int outage_started[OA_FOM_MAX_OUTAGES] = {0}, outage_early[OA_FOM_MAX_OUTAGES] = {0};
    size_t ne = 0, no = 0, hint = 0, n_in1 = 0, n_in2 = 0;
    double ins0 = start < f->n_samples ? f->samples[start].distance_m : 0;
    int have0 = 0, have0_all = 0;
    uint64_t prev_t = 0, prev_t_all = 0;
    for (size_t i = first_speed; i < f->n_samples; i++) {
        const oa_fom_sample_t *s = &f->samples[i];
        const int whole = i >= start; /* the figures over the whole run */
        double ref_speed, ref_d = 0, ref_d_all;
        if (r->have_truth) {
            const oa_fom_truth_t *t = truth_at(f, s->t_us, &hint);
            if (t == NULL) {
                continue;
            }
            ref_speed = t->speed_mps;
            ref_d = t->distance_m;
            ref_d_all = ref_d;
        } else {
            ref_speed = oa_fom_ref_speed_at(f, s->t_us);
            if (isnan(ref_speed)) {
                continue;
            }
            if (!isnan(prev_ref_all)) {
                ref_dist_all += 0.5 * (ref_speed + prev_ref_all) * (double)(s->t_us - prev_t_all) / 1e6;
            }
            prev_ref_all = ref_speed;
            prev_t_all = s->t_us;
            ref_d_all = ref_dist_all;
            if (whole) {
                if (!isnan(prev_ref)) {
                    ref_dist += 0.5 * (ref_speed + prev_ref) * (double)(s->t_us - prev_t) / 1e6;
                }
                prev_ref = ref_speed;
                prev_t = s->t_us;
                ref_d = ref_dist;
            }
        }
        if (!have0_all) {
            ref0_all = ref_d_all;
            ins0_all = s->distance_m;
            have0_all = 1;
        }
        double dv = s->speed_mps - ref_speed;
        double dp_all = (s->distance_m - ins0_all) - (ref_d_all - ref0_all);
        double dp = 0;
        if (whole) {
            if (!have0) {
                ref0 = ref_d;
                ins0 = s->distance_m;
                have0 = 1;
            }
            dp = (s->distance_m - ins0) - (ref_d - ref0);
            ve2 += dv * dv;
            ne++;
            n_in1 += fabs(dv) <= s->speed_sigma_mps;
            n_in2 += fabs(dv) <= 2.0 * s->speed_sigma_mps;
            if (fabs(dv) > r->v_err_max_mps) {
                r->v_err_max_mps = fabs(dv);
            }
            if (fabs(dp) > r->pos_err_max_m) {
                r->pos_err_max_m = fabs(dp);
            }
        }
        size_t w;
        if (in_outage(f, s->t_us, &w)) {
            /* the distance error an outage adds: growth from its first sample */
            if (!outage_started[w]) {
                outage_started[w] = 1;
                outage_early[w] = !whole;
                outage_err0[w] = whole ? dp : dp_all;
            }
            const double grown = (outage_early[w] ? dp_all : dp) - outage_err0[w];
            r->have_outage = 1;
            ov2 += dv * dv;
            no++;
            if (fabs(dv) > r->outage_v_err_max_mps) {
                r->outage_v_err_max_mps = fabs(dv);
            }
            if (fabs(grown) > r->outage_pos_err_max_m) {
                r->outage_pos_err_max_m = fabs(grown);
            }
        }
    }
    if (ne > 0) {
        r->v_err_rms_mps = sqrt(ve2 / (double)ne);
        r->sigma1_cover = (double)n_in1 / (double)ne;
        r->sigma2_cover = (double)n_in2 / (double)ne;
    }
    if (no > 0) {
        r->outage_v_err_rms_mps = sqrt(ov2 / (double)no);
    }
}

static void put_opt(FILE *out, double v)
{
    if (isnan(v)) {
        fputc(',', out);
    } else {
        fprintf(out, ",%.4f", v);
    }
}

int oa_fom_write_csv(const oa_fom_t *f, FILE *out)
{
    size_t hint = 0;
    /* GPS speeds at their time of validity (obs tick), not at the later sample that applied them */
    double *gps = malloc((f->n_samples + 1) * sizeof *gps);
    if (gps == NULL) {
        return -1;
    }
    for (size_t i = 0; i < f->n_samples; i++) {
        gps[i] = NAN;
    }
    for (size_t e = 0; e < f->n_epochs; e++) {
        const oa_fom_sample_t *s = sample_at_tick(f, f->epochs[e].tick);
        if (s != NULL) {
            gps[s - f->samples] = f->epochs[e].gps_speed_mps;
        }
    }
    fprintf(out, "t_s,tick,speed_mps,distance_m,bias_mps2,gps_speed_mps,resets,epochs,status,"
                 "truth_speed_mps,truth_distance_m,truth_bias_mps2,ref_speed_mps\n");
    for (size_t i = 0; i < f->n_samples; i++) {
        const oa_fom_sample_t *s = &f->samples[i];
        fprintf(out, "%.3f,%u,%.4f,%.3f,%.5f", (double)s->t_us / 1e6, (unsigned)s->tick, s->speed_mps,
                s->distance_m, s->bias_mps2);
        put_opt(out, gps[i]);
        fprintf(out, ",%u,%u,%u", (unsigned)s->resets, (unsigned)s->epochs, (unsigned)s->status);
        const oa_fom_truth_t *t = f->n_truth ? truth_at(f, s->t_us, &hint) : NULL;
        put_opt(out, t ? t->speed_mps : NAN);
        put_opt(out, t ? t->distance_m : NAN);
        put_opt(out, t ? t->bias_mps2 : NAN);
        put_opt(out, f->n_ref > 1 ? oa_fom_ref_speed_at(f, s->t_us) : NAN);
        fputc('\n', out);
    }
    free(gps);
    return ferror(out) ? -1 : 0;
}
