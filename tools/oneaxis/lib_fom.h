/*
 * lib_fom.h - figures of merit of a replay (thesis 3.1.3), collected per processed sample.
 *
 * "RSS" = sqrt(sum (X - X_ref)^2 / n) against GPS at each applied epoch, the INS taken at
 * the epoch's observation tick (the velocity's time of validity, not its receive time);
 * position RSS compares INS distance with the GPS speed integrated over the epochs.
 * "RMS" = spread about the mean. With truth (T records) or a reference speed (R records,
 * e.g. CAN) the errors against it are computed too, and restricted to GPS outages.
 * Every figure starts at the first sample at which the core has applied a GPS epoch and has
 * a bias estimate (no OA_STATUS_BIAS_UNCONVERGED), or at eval_from_us if that is later:
 * before it the core has no speed, or is still learning the bias (thesis 4.4 likewise starts
 * its car analysis after the gear change). The outage figures alone start at the first epoch
 * (or eval_from_us): a tunnel does not wait for the bias to converge.
 *
 * The figures are computed as the samples arrive (one pass, bounded memory: the last
 * OA_FOM_RING samples for the epochs' observation ticks, and the samples still waiting for
 * their truth or reference record), so a replay's memory does not grow with the log. Every
 * sample, truth and reference record is also kept in the arrays below unless oa_fom_stream()
 * said not to: the CSV and `oneaxis score` read them.
 */
#ifndef LIB_FOM_H
#define LIB_FOM_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define OA_FOM_MAX_OUTAGES 16
#define OA_FOM_RING 8192u       /* samples kept for the epochs' observation ticks (60 s of latency at 100 Hz) */
#define OA_FOM_PENDING_MAX 65536u /* samples waiting for their reference (109 min at 10 Hz): beyond, not evaluated */

typedef struct {
    uint64_t t_us;
    uint32_t tick;
    double speed_mps, distance_m, bias_mps2, bias_rate_mps3;
    double gps_speed_mps;  /* NaN when no epoch was applied at this sample */
    double speed_sigma_mps; /* the core's 1 sigma of speed (oa_solution_t), 0 if none */
    uint32_t resets, epochs, status;
    int bias_valid;
} oa_fom_sample_t;

typedef struct {
    uint64_t t_us;
    double speed_mps, distance_m, bias_mps2;
} oa_fom_truth_t;

typedef struct {
    uint64_t t_us;
    double speed_mps;
} oa_fom_ref_t;

typedef struct {
    uint32_t tick;
    double gps_speed_mps;
} oa_fom_epoch_t;

/* A sample as the comparison with truth or reference needs it. */
typedef struct {
    uint64_t t_us;
    double speed_mps, distance_m, sigma_mps;
    int whole;               /* past the figures' start (a bias): in the whole-run figures too */
} oa_fom_pend_t;

/* The samples waiting for their truth or reference record (a FIFO, grown to OA_FOM_PENDING_MAX). */
typedef struct {
    oa_fom_pend_t *q;
    size_t head, n, cap;
} oa_fom_queue_t;

/* The error figures against one reference (truth or the reference speed), accumulated. */
typedef struct {
    double ve2, ov2, ins0, ref0, ref_dist, prev_ref;
    uint64_t prev_t;
    size_t ne, no, n_in1, n_in2;
    int have0, have_outage;
    double v_err_max, pos_err_max, outage_v_err_max, outage_pos_err_max;
    double outage_err0[OA_FOM_MAX_OUTAGES];
    int outage_started[OA_FOM_MAX_OUTAGES];
    /* the same distances from the first compared sample on, for an outage that begins before
     * the figures' start (outage_early) */
    double ins0_all, ref0_all, ref_dist_all, prev_ref_all;
    uint64_t prev_t_all;
    int have0_all;
    int outage_early[OA_FOM_MAX_OUTAGES];
} oa_fom_cmp_t;

typedef struct {
    uint64_t t_us;
    double speed_mps, distance_m;
} oa_fom_point_t;

typedef struct {
    int keep;                /* 1 (default): keep every sample, truth and reference record below */
    oa_fom_sample_t *samples;
    size_t n_samples, cap_samples;
    oa_fom_truth_t *truth;
    size_t n_truth, cap_truth;
    oa_fom_ref_t *ref;
    size_t n_ref, cap_ref;
    oa_fom_epoch_t *epochs;
    size_t n_epochs, cap_epochs;
    uint64_t outage_from_us[OA_FOM_MAX_OUTAGES], outage_to_us[OA_FOM_MAX_OUTAGES];
    size_t n_outages;
    double sample_rate_hz;
    uint64_t eval_from_us;
    /* ---- the one-pass figures ---- */
    size_t count_samples, count_truth, count_ref, count_epochs;
    uint64_t first_t_us, last_t_us;
    uint32_t last_resets;
    int started;             /* the figures' first sample has been seen */
    int speed_started;       /* the outage figures' first sample (an epoch applied) has been seen */
    uint32_t start_tick, first_tick;
    double eval_from_s;
    struct {
        uint32_t tick;
        double speed_mps, distance_m;
    } *ring;                 /* the last OA_FOM_RING samples, by position */
    /* against GPS: sums of squared speed ((m/s)^2) and distance (m^2) errors, the GPS speed
     * integrated over the epochs (m), the last epoch's speed (m/s), the INS distance at the first (m) */
    double gps_sv, gps_sp, gps_dist, gps_prev_speed, gps_first_dist;
    size_t gps_n;
    int gps_have_first;
    uint32_t gps_prev_tick;
    double bias_sum, bias_rate_sum;             /* m/s^2, m/s^3 summed: the means */
    double bias_mean_running, bias_sqdev_sum;  /* Welford: running mean (m/s^2), sum of squared deviations ((m/s^2)^2) */
    size_t bias_n;
    int have_truth_group;    /* the first truth record of the latest stamp */
    oa_fom_point_t truth_group;
    oa_fom_point_t ref_prev, ref_last;
    oa_fom_queue_t truth_wait, ref_wait;
    oa_fom_cmp_t truth_cmp, ref_cmp;
    uint32_t ref_unevaluated; /* samples that waited longer than OA_FOM_PENDING_MAX for a reference */
    uint32_t truth_unevaluated; /* samples beyond OA_FOM_PENDING_MAX of one stamp waiting for truth */
} oa_fom_t;

typedef struct {
    uint32_t samples, epochs, resets;
    double v_rss_mps, pos_rss_m, bias_mean, bias_rms;
    double bias_rate_mean;             /* m/s^3, over the samples with a bias estimate */
    int have_truth, have_ref;          /* the error figures below are against truth, else the reference */
    double v_err_rms_mps, v_err_max_mps, pos_err_max_m;
    int have_outage;                   /* samples inside an outage interval were compared */
    double outage_v_err_max_mps, outage_pos_err_max_m, outage_v_err_rms_mps;
    double eval_from_s, duration_s;  /* where the figures start; the replayed length */
    /* sigma calibration against truth or reference: the fraction of compared samples whose
     * |speed error| is within 1 and 2 of the core's speed sigmas */
    double sigma1_cover, sigma2_cover;
    uint32_t unevaluated;              /* samples not compared: their truth or reference record was out of reach */
    int have_figures;                  /* 0: none (no sample, no GPS epoch applied, or the bias never converged) */
} oa_fom_result_t;

void oa_fom_init(oa_fom_t *f, double sample_rate_hz);
/* Figures only: samples, truth and reference records are not kept (no CSV from this one). */
void oa_fom_stream(oa_fom_t *f);
void oa_fom_free(oa_fom_t *f);
/* An outage interval for the outage figures (from the log's M records or --outage). */
void oa_fom_add_outage(oa_fom_t *f, uint64_t from_us, uint64_t to_us);
void oa_fom_add_truth(oa_fom_t *f, uint64_t t_us, double speed, double dist, double bias);
void oa_fom_add_ref(oa_fom_t *f, uint64_t t_us, double speed);
/* One processed sample's solution. */
void oa_fom_add_sample(oa_fom_t *f, const oa_fom_sample_t *s);
/* An applied GPS epoch: its speed, valid at obs_tick (a tick as in oa_fom_sample_t). */
void oa_fom_add_epoch(oa_fom_t *f, uint32_t obs_tick, double gps_speed_mps);
/* Compute the figures. */
void oa_fom_finish(const oa_fom_t *f, oa_fom_result_t *r);
/* One CSV row per sample (header first): the columns tools/plot_replay.py reads. gps_speed_mps
 * is the GPS speed valid at that sample (its epoch's obs tick), empty elsewhere. */
int oa_fom_write_csv(const oa_fom_t *f, FILE *out);
/* The truth (or interpolated reference) speed at t_us; NaN when there is none. */
double oa_fom_ref_speed_at(const oa_fom_t *f, uint64_t t_us);

#endif /* LIB_FOM_H */
