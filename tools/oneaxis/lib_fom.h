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
 */
#ifndef LIB_FOM_H
#define LIB_FOM_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define OA_FOM_MAX_OUTAGES 16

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

typedef struct {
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
} oa_fom_result_t;

void oa_fom_init(oa_fom_t *f, double sample_rate_hz);
void oa_fom_free(oa_fom_t *f);
/* Room for this many samples up front (a guess from the log size), so collecting never reallocates. */
void oa_fom_reserve(oa_fom_t *f, size_t samples);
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
