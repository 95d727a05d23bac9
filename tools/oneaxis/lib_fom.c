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
    f->keep = 1;
    f->sample_rate_hz = sample_rate_hz;
    f->truth_cmp.prev_ref = NAN;
    f->ref_cmp.prev_ref = NAN;
    f->truth_cmp.prev_ref_all = NAN;
    f->ref_cmp.prev_ref_all = NAN;
}

void oa_fom_stream(oa_fom_t *f)
{
    f->keep = 0;
}

void oa_fom_free(oa_fom_t *f)
{
    free(f->samples);
    free(f->truth);
    free(f->ref);
    free(f->epochs);
    free(f->ring);
    free(f->truth_wait.q);
    free(f->ref_wait.q);
    memset(f, 0, sizeof *f);
}

void oa_fom_add_outage(oa_fom_t *f, uint64_t from_us, uint64_t to_us)
{
    if (f->n_outages < OA_FOM_MAX_OUTAGES) {
        f->outage_from_us[f->n_outages] = from_us;
        f->outage_to_us[f->n_outages] = to_us;
        f->n_outages++;
    }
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

/* ---- the FIFO of samples waiting for their reference ---- */
static int queue_push(oa_fom_queue_t *q, const oa_fom_pend_t *p)
{
    if (q->n == q->cap) {
        if (q->cap >= OA_FOM_PENDING_MAX) {
            return -1;
        }
        size_t ncap = q->cap ? q->cap * 2 : 64;
        oa_fom_pend_t *nq = malloc(ncap * sizeof *nq);
        if (nq == NULL) {
            fprintf(stderr, "oneaxis: out of memory\n");
            exit(1);
        }
        for (size_t i = 0; i < q->n; i++) {
            nq[i] = q->q[(q->head + i) % q->cap];
        }
        free(q->q);
        q->q = nq;
        q->head = 0;
        q->cap = ncap;
    }
    q->q[(q->head + q->n) % q->cap] = *p;
    q->n++;
    return 0;
}

static const oa_fom_pend_t *queue_front(const oa_fom_queue_t *q)
{
    return q->n > 0 ? &q->q[q->head] : NULL;
}

static void queue_pop(oa_fom_queue_t *q)
{
    q->head = (q->head + 1) % q->cap;
    q->n--;
}

/* One sample against its reference (speed and distance), in sample order: the error figures.
 * For the reference speed (is_ref) the distance is its integral over the compared samples. */
static void compare(const oa_fom_t *f, oa_fom_cmp_t *c, const oa_fom_pend_t *s, double ref_speed, double truth_d,
                    int is_ref)
{
    double ref_d = truth_d, ref_d_all = truth_d;
    if (is_ref) {
        if (!isnan(c->prev_ref_all)) {
            c->ref_dist_all += 0.5 * (ref_speed + c->prev_ref_all) * (double)(s->t_us - c->prev_t_all) / 1e6;
        }
        c->prev_ref_all = ref_speed;
        c->prev_t_all = s->t_us;
        ref_d_all = c->ref_dist_all;
        if (s->whole) {
            if (!isnan(c->prev_ref)) {
                c->ref_dist += 0.5 * (ref_speed + c->prev_ref) * (double)(s->t_us - c->prev_t) / 1e6;
            }
            c->prev_ref = ref_speed;
            c->prev_t = s->t_us;
            ref_d = c->ref_dist;
        }
    }
    if (!c->have0_all) {
        c->ref0_all = ref_d_all;
        c->ins0_all = s->distance_m;
        c->have0_all = 1;
    }
    double dv = s->speed_mps - ref_speed;
    double dp = 0;
    const double dp_all = (s->distance_m - c->ins0_all) - (ref_d_all - c->ref0_all);
    if (s->whole) {
        if (!c->have0) {
            c->ref0 = ref_d;
            c->ins0 = s->distance_m;
            c->have0 = 1;
        }
        dp = (s->distance_m - c->ins0) - (ref_d - c->ref0);
        c->ve2 += dv * dv;
        c->ne++;
        c->n_in1 += fabs(dv) <= s->sigma_mps;
        c->n_in2 += fabs(dv) <= 2.0 * s->sigma_mps;
        if (fabs(dv) > c->v_err_max) {
            c->v_err_max = fabs(dv);
        }
        if (fabs(dp) > c->pos_err_max) {
            c->pos_err_max = fabs(dp);
        }
    }
    size_t w;
    if (in_outage(f, s->t_us, &w)) {
        /* the distance error an outage adds: growth from its first sample (measured from the
         * first compared sample if the outage began before the figures' start) */
        if (!c->outage_started[w]) {
            c->outage_started[w] = 1;
            c->outage_early[w] = !s->whole;
            c->outage_err0[w] = s->whole ? dp : dp_all;
        }
        const double grown = (c->outage_early[w] ? dp_all : dp) - c->outage_err0[w];
        c->have_outage = 1;
        c->ov2 += dv * dv;
        c->no++;
        if (fabs(dv) > c->outage_v_err_max) {
            c->outage_v_err_max = fabs(dv);
        }
        if (fabs(grown) > c->outage_pos_err_max) {
            c->outage_pos_err_max = fabs(grown);
        }
    }
}

/* The reference speed at t between two reference records (a.t <= t <= b.t). */
static double interpolate(const oa_fom_point_t *a, const oa_fom_point_t *b, uint64_t t_us)
{
    if (b->t_us == a->t_us) {
        return a->speed_mps;
    }
    double w = (double)(t_us - a->t_us) / (double)(b->t_us - a->t_us);
    return a->speed_mps + w * (b->speed_mps - a->speed_mps);
}

/* Samples before this stamp can no longer meet a truth record of their own stamp. */
static void truth_expire(oa_fom_t *f, uint64_t t_us)
{
    const oa_fom_pend_t *p;
    while ((p = queue_front(&f->truth_wait)) != NULL && p->t_us < t_us) {
        queue_pop(&f->truth_wait);
    }
}

void oa_fom_add_truth(oa_fom_t *f, uint64_t t_us, double speed, double dist, double bias)
{
    if (f->keep) {
        f->truth = grow(f->truth, &f->cap_truth, f->n_truth + 1, sizeof *f->truth);
        f->truth[f->n_truth++] = (oa_fom_truth_t){t_us, speed, dist, bias};
    }
    f->count_truth++;
    if (!f->have_truth_group || f->truth_group.t_us != t_us) {
        f->truth_group = (oa_fom_point_t){t_us, speed, dist}; /* a sample of this stamp takes the first */
        f->have_truth_group = 1;
    }
    /* the waiting samples: of this stamp, compared; earlier ones have no truth */
    const oa_fom_pend_t *p;
    while ((p = queue_front(&f->truth_wait)) != NULL && p->t_us <= t_us) {
        if (p->t_us == t_us) {
            compare(f, &f->truth_cmp, p, f->truth_group.speed_mps, f->truth_group.distance_m, 0);
        }
        queue_pop(&f->truth_wait);
    }
    /* with truth, the reference speed is not the figures' reference: nothing waits for it */
    f->ref_wait.n = 0;
}

void oa_fom_add_ref(oa_fom_t *f, uint64_t t_us, double speed)
{
    if (f->keep) {
        f->ref = grow(f->ref, &f->cap_ref, f->n_ref + 1, sizeof *f->ref);
        f->ref[f->n_ref++] = (oa_fom_ref_t){t_us, speed};
    }
    f->count_ref++;
    const oa_fom_point_t cur = {t_us, speed, 0.0};
    /* the samples before this record lie between the last record and it (or before the first) */
    const oa_fom_pend_t *p;
    while ((p = queue_front(&f->ref_wait)) != NULL && p->t_us < t_us) {
        if (f->count_ref >= 2 && f->count_truth == 0) {
            compare(f, &f->ref_cmp, p, interpolate(&f->ref_last, &cur, p->t_us), 0.0, 1);
        }
        queue_pop(&f->ref_wait);
    }
    f->ref_prev = f->ref_last;
    f->ref_last = cur;
}

void oa_fom_add_sample(oa_fom_t *f, const oa_fom_sample_t *s)
{
    if (f->keep) {
        f->samples = grow(f->samples, &f->cap_samples, f->n_samples + 1, sizeof *f->samples);
        f->samples[f->n_samples++] = *s;
    }
    if (f->ring == NULL) {
        f->ring = malloc(OA_FOM_RING * sizeof *f->ring);
        if (f->ring == NULL) {
            fprintf(stderr, "oneaxis: out of memory\n");
            exit(1);
        }
    }
    if (f->count_samples == 0) {
        f->first_t_us = s->t_us;
        f->first_tick = s->tick;
    }
    size_t slot = f->count_samples % OA_FOM_RING;
    f->ring[slot].tick = s->tick;
    f->ring[slot].speed_mps = s->speed_mps;
    f->ring[slot].distance_m = s->distance_m;
    f->count_samples++;
    f->last_t_us = s->t_us;
    f->last_resets = s->resets;
    /* start: the core has a speed (an epoch applied) and a bias, and the caller's start */
    if (!f->started && s->epochs != 0 && s->bias_valid && s->t_us >= f->eval_from_us) {
        f->started = 1;
        f->start_tick = s->tick;
        f->eval_from_s = (double)s->t_us / 1e6;
    }
    /* the outages count from the first epoch on, a bias or not */
    if (!f->speed_started && s->epochs != 0 && s->t_us >= f->eval_from_us) {
        f->speed_started = 1;
    }
    if (!f->speed_started) {
        return;
    }
    if (f->started && s->bias_valid) {
        /* the mean as a plain sum (as it always was); the spread about it by Welford's update */
        f->bias_sum += s->bias_mps2;
        f->bias_rate_sum += s->bias_rate_mps3;
        f->bias_n++;
        double d = s->bias_mps2 - f->bias_mean_running;
        f->bias_mean_running += d / (double)f->bias_n;
        f->bias_sqdev_sum += d * (s->bias_mps2 - f->bias_mean_running);
    }
    const oa_fom_pend_t p = {s->t_us, s->speed_mps, s->distance_m, s->speed_sigma_mps, f->started};
    truth_expire(f, s->t_us);
    if (f->have_truth_group && f->truth_group.t_us == s->t_us && f->truth_wait.n == 0) {
        compare(f, &f->truth_cmp, &p, f->truth_group.speed_mps, f->truth_group.distance_m, 0);
    } else if (queue_push(&f->truth_wait, &p) != 0) {
        /* OA_FOM_PENDING_MAX samples of one stamp: the oldest is not compared */
        queue_pop(&f->truth_wait);
        f->truth_unevaluated++;
        (void)queue_push(&f->truth_wait, &p);
    }
    if (f->count_truth == 0 && queue_push(&f->ref_wait, &p) != 0) {
        /* no reference record for OA_FOM_PENDING_MAX samples: the oldest is not compared */
        queue_pop(&f->ref_wait);
        f->ref_unevaluated++;
        (void)queue_push(&f->ref_wait, &p);
    }
}

void oa_fom_add_epoch(oa_fom_t *f, uint32_t obs_tick, double gps_speed_mps)
{
    if (f->keep) {
        f->epochs = grow(f->epochs, &f->cap_epochs, f->n_epochs + 1, sizeof *f->epochs);
        f->epochs[f->n_epochs++] = (oa_fom_epoch_t){obs_tick, gps_speed_mps};
    }
    f->count_epochs++;
    /* the sample of the epoch's time of validity, by position from the first sample */
    if (!f->started || f->count_samples == 0) {
        return;
    }
    size_t pos = (size_t)(uint32_t)(obs_tick - f->first_tick);
    if (obs_tick < f->first_tick || pos >= f->count_samples || f->count_samples - pos > OA_FOM_RING) {
        return;
    }
    const size_t slot = pos % OA_FOM_RING;
    if (f->ring[slot].tick != obs_tick || obs_tick < f->start_tick) {
        return;
    }
    /* against GPS, at each epoch's time of validity */
    const double speed = f->ring[slot].speed_mps, dist = f->ring[slot].distance_m;
    if (!f->gps_have_first) {
        f->gps_have_first = 1;
        f->gps_first_dist = dist;
    } else {
        f->gps_dist += 0.5 * (gps_speed_mps + f->gps_prev_speed) * (double)(obs_tick - f->gps_prev_tick) / f->sample_rate_hz;
    }
    double dv = speed - gps_speed_mps, dp = (dist - f->gps_first_dist) - f->gps_dist;
    f->gps_sv += dv * dv;
    f->gps_sp += dp * dp;
    f->gps_n++;
    f->gps_prev_speed = gps_speed_mps;
    f->gps_prev_tick = obs_tick;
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

void oa_fom_finish(const oa_fom_t *f, oa_fom_result_t *r)
{
    memset(r, 0, sizeof *r);
    r->samples = (uint32_t)f->count_samples;
    r->epochs = (uint32_t)f->count_epochs;
    if (f->count_samples == 0) {
        return;
    }
    r->resets = f->last_resets;
    r->duration_s = (double)(f->last_t_us - f->first_t_us) / 1e6;
    if (!f->speed_started) {
        return;
    }
    r->eval_from_s = f->eval_from_s;
    r->have_figures = f->started;
    if (f->gps_n > 0) {
        r->v_rss_mps = sqrt(f->gps_sv / (double)f->gps_n);
        r->pos_rss_m = sqrt(f->gps_sp / (double)f->gps_n);
    }
    /* bias: mean and spread about it over the samples with an estimate */
    if (f->bias_n > 0) {
        r->bias_mean = f->bias_sum / (double)f->bias_n;
        r->bias_rate_mean = f->bias_rate_sum / (double)f->bias_n;
        r->bias_rms = sqrt(f->bias_sqdev_sum / (double)f->bias_n);
    }
    /* against truth or the reference speed */
    r->have_truth = f->count_truth > 0;
    r->have_ref = !r->have_truth && f->count_ref > 1;
    if (!r->have_truth && !r->have_ref) {
        return;
    }
    oa_fom_cmp_t c = r->have_truth ? f->truth_cmp : f->ref_cmp;
    if (r->have_ref) {
        /* the samples still waiting: at the last record's stamp, between the two last records;
         * after it, no reference */
        for (size_t i = 0; i < f->ref_wait.n; i++) {
            const oa_fom_pend_t *p = &f->ref_wait.q[(f->ref_wait.head + i) % f->ref_wait.cap];
            if (p->t_us == f->ref_last.t_us) {
                compare(f, &c, p, interpolate(&f->ref_prev, &f->ref_last, p->t_us), 0.0, 1);
            }
        }
        r->unevaluated = f->ref_unevaluated;
    } else {
        r->unevaluated = f->truth_unevaluated;
    }
    r->v_err_max_mps = c.v_err_max;
    r->pos_err_max_m = c.pos_err_max;
    r->have_outage = c.have_outage;
    r->outage_v_err_max_mps = c.outage_v_err_max;
    r->outage_pos_err_max_m = c.outage_pos_err_max;
    if (c.ne > 0) {
        r->v_err_rms_mps = sqrt(c.ve2 / (double)c.ne);
        r->sigma1_cover = (double)c.n_in1 / (double)c.ne;
        r->sigma2_cover = (double)c.n_in2 / (double)c.ne;
    }
    if (c.no > 0) {
        r->outage_v_err_rms_mps = sqrt(c.ov2 / (double)c.no);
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
