/*
 * lib_replay.c - a replay: the log reader and virtual clock of hal/replay driving oa_app's
 * interrupt entry points and main loop, the HAL callbacks writing the core's outputs, and
 * the solution callback feeding the figures of merit.
 */
#define _POSIX_C_SOURCE 200809L
#include "lib_replay.h"
#include "lib_init_error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "oa_align.h"
#include "oa_dr.h"
#include "oa_input.h"
#include "oa_nav.h"
#include "oa_nmea.h"
#include "oa_record.h"

const char oa_run_strategies[] = "window|open-loop|limit|limit-nudge|limit-relearn|rls";

int oa_run_vehicle_from_name(const char *name, oa_vehicle_t *out)
{
    if (strcmp(name, "car") == 0) {
        *out = OA_VEHICLE_CAR;
    } else if (strcmp(name, "ultralight") == 0) {
        *out = OA_VEHICLE_ULTRALIGHT;
    } else if (strcmp(name, "thesis") == 0) {
        *out = OA_VEHICLE_THESIS;
    } else {
        return -1;
    }
    return 0;
}

void oa_run_default_opts(oa_run_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->can_ifname = "vcan0";
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* CPU time of this process: on a shared, loaded machine it is what the replay cost */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* A number an M record gave, and its line. */
typedef struct {
    long value; /* -1: not given */
    uint32_t line;
} meta_num_t;

typedef struct {
    const oa_run_opts_t *opts;
    oa_fom_t *fom;
    oa_run_result_t *res;
    uint64_t adc_t_us;       /* time of the sample being processed */
    double started;
    int bar_shown;
    double bar_after_s;      /* wall time before the bar appears (ONEAXIS_PROGRESS_AFTER_S, default 1) */
    int tty;
    int seen_record_header;  /* --record-raw: the core's header line has gone out */
    uint32_t adc_count;      /* samples handed to the core so far: an NMEA line's receive tick */
    oa_record_t rec;         /* firmware/oa_record: the raw-record copy of the inputs */
    int have_origin;         /* "M origin LAT LON COURSE" (simulated drives) */
    double origin_lat, origin_lon, origin_course;
    uint32_t dr_compared, dr_within2;
    /* the core's dead-reckoned positions of the last 6.4 s, for the withheld GPS fixes */
    struct {
        uint64_t t_us;
        int64_t lat_ndeg, lon_ndeg;
        double sigma_m;
    } dr_hist[64];
    uint32_t dr_hist_n, dr_gps_within2;
    double latency_us;
    oa_nmea_t nmea;
    oa_app_t *app;
    /* the core is configured from the log's leading metadata and started at the first record
     * that reaches it (A G N U P), as a board is configured for its parts before it runs */
    oa_app_config_t *cfg;
    meta_num_t meta_latency, meta_rate;
    meta_num_t meta_adc[3];   /* M adc_bits, adc_vref_uv, adc_zero_g_uv (adc_meta) */
    int failed;                    /* a record the replay refuses (err says why): the run stops */
    int bad_config;                /* ... because the core refused the configuration */
    char *err;
    size_t errcap;
} run_ctx_t;

static void progress(void *vctx, size_t done, size_t total)
{
    run_ctx_t *c = vctx;
    if (!c->tty || total == 0) {
        return;
    }
    /* only a replay that takes a while gets a bar; a fast one stays silent */
    if (!c->bar_shown && now_s() - c->started < c->bar_after_s) {
        return;
    }
    c->bar_shown = 1;
    int pct = (int)((double)done * 100.0 / (double)total);
    int fill = pct * 40 / 100;
    fprintf(stderr, "\rreplay [%.*s%*s] %3d%%", fill, "########################################", 40 - fill, "", pct);
    fflush(stderr);
}

/* M records the replay reads while it runs: outage intervals (the others are read up front). */
static void observe_meta(run_ctx_t *c, const oa_replay_rec_t *r)
{
    if (r->text_len == 6 && memcmp(r->text, "outage", 6) == 0) {
        unsigned long long from, to;
        if (sscanf(r->value, "%llu %llu", &from, &to) == 2 && from < to) {
            oa_fom_add_outage(c->fom, from, to);
        } else {
            c->res->bad_meta++; /* an outage we cannot read is reported, not guessed */
        }
    } else if (r->text_len == 6 && memcmp(r->text, "origin", 6) == 0) {
        c->have_origin = sscanf(r->value, "%lf %lf %lf", &c->origin_lat, &c->origin_lon, &c->origin_course) == 3;
        if (!c->have_origin) {
            c->res->bad_meta++;
        }
    }
}

/* Metres between a dead-reckoned position (nano-degrees) and a reference (degrees) on the
 * local sphere the simulator and oa_dr use; cos_lat scales longitude. */
static double dr_error_m(int64_t lat_ndeg, int64_t lon_ndeg, double lat, double lon, double cos_lat)
{
    double dn = ((double)lat_ndeg * 1e-9 - lat) * 111132.0;
    double de = ((double)lon_ndeg * 1e-9 - lon) * 111320.0 * cos_lat;
    return sqrt(dn * dn + de * de);
}

/* A GGA that --outage withholds from the core is still the receiver's real position at
 * t - latency: compare the core's dead-reckoned position of that sample with it. */
static void check_dr_gps(run_ctx_t *c, const oa_replay_rec_t *r)
{
    if (!c->opts->dead_reckon || c->dr_hist_n == 0u ||
        !oa_replay_in_intervals(c->opts->outages, c->opts->n_outages, r->t_us)) {
        return;
    }
    oa_nmea_sentence_t s;
    if (oa_nmea_parse(&c->nmea, r->text, r->text_len, &s) != OA_OK || s.type != OA_NMEA_GGA ||
        s.u.gga.quality <= 0 || !s.u.gga.lat.present || !s.u.gga.lon.present) {
        return;
    }
    double t_fix = (double)r->t_us - c->latency_us;
    uint32_t n = c->dr_hist_n < 64u ? c->dr_hist_n : 64u, best = UINT32_MAX;
    double best_dt = 60e3; /* within 60 ms of a sample, or not compared */
    for (uint32_t k = 0; k < n; k++) {
        double dt = fabs((double)c->dr_hist[k].t_us - t_fix);
        if (dt < best_dt) {
            best_dt = dt;
            best = k;
        }
    }
    if (best == UINT32_MAX) {
        return;
    }
    const double rad = 3.14159265358979323846 / 180.0;
    double lat = (double)s.u.gga.lat.ndeg * 1e-9, lon = (double)s.u.gga.lon.ndeg * 1e-9;
    double err = dr_error_m(c->dr_hist[best].lat_ndeg, c->dr_hist[best].lon_ndeg, lat, lon, cos(lat * rad));
    double sigma = c->dr_hist[best].sigma_m;
    c->res->dr_gps_fixes++;
    if (err > c->res->dr_gps_err_max_m) {
        c->res->dr_gps_err_max_m = err;
        c->res->dr_gps_sigma_at_max_m = sigma;
    }
    c->dr_gps_within2 += err <= 2.0 * sigma;
}

/* The inputs as the board's raw-record output would send them (same encoder). */
static void record_input(run_ctx_t *c, const oa_replay_rec_t *r)
{
    char line[OA_RECORD_LINE_MAX];
    size_t len = 0;
    oa_err_t e = OA_OK;
    if (r->type == OA_REC_ADC) {
        e = oa_record_adc(&c->rec, r->index, r->code, line, sizeof line, &len);
    } else if (r->type == OA_REC_NMEA &&
               !oa_replay_in_intervals(c->opts->outages, c->opts->n_outages, r->t_us)) {
        e = oa_record_nmea(&c->rec, c->adc_count, r->text, r->text_len, line, sizeof line, &len);
    } else if (r->type == OA_REC_PPS) {
        e = oa_record_pps(&c->rec, c->adc_count, line, sizeof line, &len);
    }
    if (e == OA_OK && len > 0) {
        fwrite(line, 1, len, c->opts->record_out);
    }
}

/* The dead-reckoned position of the sample just processed against the truth of the same
 * sample (the figures' pairing): the simulator's fix geometry, a straight drive from its
 * origin along its course, on the same local sphere. Only inside outages. */
static void check_dr(run_ctx_t *c, const oa_replay_rec_t *r)
{
    /* the core's own dead reckoner (oa_app dr_output), the one that writes $INGGA */
    if (!c->opts->dead_reckon || !c->have_origin || c->app == NULL || !c->app->dr.have_course) {
        return;
    }
    int in = 0;
    for (size_t k = 0; k < c->fom->n_outages; k++) {
        in |= r->t_us >= c->fom->outage_from_us[k] && r->t_us < c->fom->outage_to_us[k];
    }
    if (!in) {
        return;
    }
    const double rad = 3.14159265358979323846 / 180.0;
    double north = r->distance_m * cos(c->origin_course * rad), east = r->distance_m * sin(c->origin_course * rad);
    double lat = c->origin_lat + north / 111132.0;
    double lon = c->origin_lon + east / (111320.0 * cos(c->origin_lat * rad));
    const oa_dr_t *dr = &c->app->dr;
    double err = dr_error_m(dr->lat_ndeg, dr->lon_ndeg, lat, lon, cos(c->origin_lat * rad));
    double sigma = (double)dr->sigma_m / 4294967296.0;
    c->res->have_dr_check = 1;
    if (err > c->res->dr_err_max_m) {
        c->res->dr_err_max_m = err;
        c->res->dr_sigma_at_max_m = sigma;
    }
    c->dr_compared++;
    c->dr_within2 += err <= 2.0 * sigma;
}

static void observe(void *vctx, const oa_replay_rec_t *r)
{
    run_ctx_t *c = vctx;
    if (c->opts->record_out != NULL) {
        record_input(c, r);
    }
    switch (r->type) {
    case OA_REC_ADC:
        c->adc_t_us = r->t_us;
        c->adc_count++;
        break;
    case OA_REC_TRUTH:
        oa_fom_add_truth(c->fom, r->t_us, r->speed_mps, r->distance_m, r->bias_mps2);
        check_dr(c, r);
        break;
    case OA_REC_REF:
        oa_fom_add_ref(c->fom, r->t_us, r->speed_mps);
        break;
    case OA_REC_NMEA:
        check_dr_gps(c, r);
        break;
    case OA_REC_META:
        observe_meta(c, r);
        break;
    case OA_REC_GYRO:
        /* the gyro's record interrupt, just before its sample's ADC interrupt */
        if (c->app != NULL && r->nbytes == OA_GYRO_RECORD_BYTES) {
            oa_app_isr_gyro(c->app, r->bytes, r->index);
        }
        break;
    default:
        break;
    }
}

static double q32_to_double(int64_t q)
{
    return (double)q / 4294967296.0;
}

/* ---- the core's side: entry points and HAL callbacks ---- */
static void sink_adc(void *vctx, uint16_t code, uint32_t index)
{
    run_ctx_t *c = vctx;
    oa_app_isr_adc(c->app, code, index);
}

static void sink_pps(void *vctx)
{
    run_ctx_t *c = vctx;
    oa_app_isr_pps(c->app);
}

static void sink_uart(void *vctx, uint8_t byte)
{
    run_ctx_t *c = vctx;
    oa_app_isr_uart_rx(c->app, byte);
}

static uint32_t sink_poll(void *vctx)
{
    run_ctx_t *c = vctx;
    return oa_app_poll(c->app);
}

static void hal_serial(void *vctx, const uint8_t *data, size_t len)
{
    run_ctx_t *c = vctx;
    c->res->serial_bytes += len;
    if (c->opts->core_record_raw && !c->seen_record_header) {
        /* a capture of the recording starts at its header; what the board said before it
         * (the ready line) is not part of the log */
        if (len < 13 || memcmp(data, "#oneaxis-log ", 13) != 0) {
            return;
        }
        c->seen_record_header = 1;
    }
    if (c->opts->nmea_out != NULL) {
        fwrite(data, 1, len, c->opts->nmea_out);
    }
}

static int hal_can(void *vctx, const oa_can_frame_t *f)
{
    run_ctx_t *c = vctx;
    c->res->can_frames++;
    if (c->opts->candump != NULL) {
        FILE *o = c->opts->candump;
        fprintf(o, "(%llu.%06llu) %s ", (unsigned long long)(c->adc_t_us / 1000000u),
                (unsigned long long)(c->adc_t_us % 1000000u), c->opts->can_ifname);
        fprintf(o, f->extended ? "%08X#" : "%03X#", (unsigned)f->id);
        for (unsigned i = 0; i < f->dlc && i < 8u; i++) {
            fprintf(o, "%02X", f->data[i]);
        }
        fputc('\n', o);
    }
    if (c->opts->can_sink != NULL) {
        int rc = c->opts->can_sink(c->opts->can_sink_ctx, f, c->adc_t_us);
        if (rc != 0) {
            c->res->can_failures++;
            return rc;
        }
    }
    return 0;
}

static void hal_solution(void *vctx, const oa_solution_t *sol, const struct oa_gps_obs *gps)
{
    run_ctx_t *c = vctx;
    oa_fom_sample_t s;
    s.t_us = c->adc_t_us;
    s.tick = sol->tick;
    s.speed_mps = q32_to_double(sol->speed_mps);
    s.distance_m = q32_to_double(sol->distance_m);
    s.bias_mps2 = q32_to_double(sol->bias_mps2);
    s.bias_rate_mps3 = q32_to_double(sol->bias_rate_mps3);
    s.gps_speed_mps = gps != NULL ? q32_to_double(gps->speed_mps) : NAN;
    s.speed_sigma_mps = q32_to_double(sol->speed_sigma_mps);
    s.resets = sol->resets;
    s.epochs = sol->epochs;
    s.status = sol->status;
    s.bias_valid = (sol->status & OA_STATUS_BIAS_UNCONVERGED) == 0u;
    oa_fom_add_sample(c->fom, &s);
    if (gps != NULL) {
        oa_fom_add_epoch(c->fom, gps->obs_tick, s.gps_speed_mps);
#if OA_WITH_ASF_EST
        if (c->opts->asf_est != OA_ASF_EST_OFF && c->res->asf_est_from_s < 0 && oa_asf_estimate(&c->app->asf, NULL, NULL)) {
            c->res->asf_est_from_s = (double)c->adc_t_us / 1e6; /* "use" corrects from here on */
        }
#endif
    }
    if (c->opts->dead_reckon && c->app->dr.have_course) {
        uint32_t k = c->dr_hist_n % 64u;
        c->dr_hist[k].t_us = c->adc_t_us;
        c->dr_hist[k].lat_ndeg = c->app->dr.lat_ndeg;
        c->dr_hist[k].lon_ndeg = c->app->dr.lon_ndeg;
        c->dr_hist[k].sigma_m = q32_to_double(c->app->dr.sigma_m);
        c->dr_hist_n++;
    }
}

int oa_run_core_config(const oa_run_opts_t *o, oa_app_config_t *cfg, char *err, size_t errcap)
{
    oa_app_default_config(cfg);
    oa_vehicle_t vehicle = OA_VEHICLE_CAR;
    if (o->vehicle != NULL && oa_run_vehicle_from_name(o->vehicle, &vehicle) != 0) {
        snprintf(err, errcap, "unknown vehicle '%s' (car|ultralight|thesis)", o->vehicle);
        return OA_RUN_BAD_OPTION;
    }
    if (o->strategy != NULL && o->vehicle != NULL) {
        snprintf(err, errcap, "--vehicle and --strategy exclude each other (a strategy is the thesis' estimator)");
        return OA_RUN_BAD_OPTION;
    }
    /* a thesis strategy starts from the thesis' baseline, so Tables 4.x reproduce; so do the
     * thesis strategies' own settings given alone (--window 60 is the window strategy's) */
    const bool thesis_opts = o->have_window || o->have_limit || o->have_gain || o->have_lambda ||
                             o->process_noise_mps2 > 0.0 || o->jump_sigmas > 0.0 || o->three_state ||
                             o->window_slide;
    const bool thesis = o->strategy != NULL || (thesis_opts && o->vehicle == NULL);
    oa_app_vehicle_config(cfg, thesis ? OA_VEHICLE_THESIS : vehicle);
    if (o->strategy != NULL && (oa_nav_strategy_from_name(o->strategy, &cfg->nav.strategy) != OA_OK ||
                                cfg->nav.strategy == OA_STRATEGY_VEHICLE)) {
        snprintf(err, errcap, "unknown strategy '%s' (%s)", o->strategy, oa_run_strategies);
        return OA_RUN_BAD_OPTION;
    }
    if (o->have_asf) {
        cfg->accel.asf_umps2_per_v = (int32_t)lround(o->asf * 1e6);
    }
    cfg->nav.bias_rate_state = o->three_state ? 1u : 0u;
    cfg->nav.window_slide = o->window_slide ? 1u : 0u;
    if (o->gate_sigmas < 0.0 || o->gate_sigmas > 20.0) {
        snprintf(err, errcap, "--gate must be 0..20 sigmas");
        return OA_RUN_BAD_OPTION;
    }
    cfg->nav.gate_sigmas = (uint8_t)lround(o->gate_sigmas);
    cfg->gyro_pitch = o->gyro ? OA_GYRO_PITCH : OA_GYRO_OFF;
    cfg->align.close_on_velocity = o->close_on_velocity ? 1u : 0u;
    /* the plausibility limits: oa_align_init checks their range (1..1000), 0 keeps the default */
    if (o->gps_speed_max_mps != 0.0) {
        cfg->align.speed_max_mps = (oa_q32_t)llround(o->gps_speed_max_mps * 4294967296.0);
    }
    if (o->gps_accel_max_mps2 != 0.0) {
        cfg->align.accel_max_mps2 = (oa_q32_t)llround(o->gps_accel_max_mps2 * 4294967296.0);
    }
    if (o->gps_speed_max_mps < 0.0 || o->gps_speed_max_mps > 1000.0 || o->gps_accel_max_mps2 < 0.0 ||
        o->gps_accel_max_mps2 > 1000.0) {
        snprintf(err, errcap, "--gps-speed-max and --gps-accel-max must be 1..1000");
        return OA_RUN_BAD_OPTION;
    }
    cfg->gyro_deadband_rad_s = (oa_q32_t)llround(o->gyro_deadband_dps * 3.14159265358979323846 / 180.0 * 4294967296.0);
    cfg->nav.zupt = o->zupt ? 1u : 0u;
    cfg->latency_est = (oa_latency_est_t)o->latency_est;
    if (o->asf_est < OA_ASF_EST_OFF || o->asf_est > OA_ASF_EST_USE) {
        snprintf(err, errcap, "--asf-est must be report|use");
        return OA_RUN_BAD_OPTION;
    }
    cfg->asf_est = (oa_asf_est_t)o->asf_est;
    cfg->dr_output = o->dead_reckon ? OA_DR_OUTPUT_NMEA : OA_DR_OUTPUT_OFF;
    if (o->sigma_noise_mps2 < 0.0 || o->sigma_noise_mps2 > 10.0) {
        snprintf(err, errcap, "--sigma-noise must be 0..10 m/s^2");
        return OA_RUN_BAD_OPTION;
    }
    if (o->sigma_noise_mps2 > 0.0) { /* 0: the profile's own (the vehicle filter's sigma model) */
        cfg->nav.accel_noise_mps2 = (oa_q32_t)llround(o->sigma_noise_mps2 * 4294967296.0);
    }
    if (o->grade != NULL && oa_grade_source_from_name(o->grade, &cfg->grade.source) != OA_OK) {
        snprintf(err, errcap, "unknown grade source '%s' (off|auto|up|alt)", o->grade);
        return OA_RUN_BAD_OPTION;
    }
    if (o->have_window) {
        if (o->window_s < 1.0 || o->window_s > OA_LS_WINDOW_MAX_S) {
            snprintf(err, errcap, "--window must be 1..%d s", OA_LS_WINDOW_MAX_S);
            return OA_RUN_BAD_OPTION;
        }
        cfg->nav.window_s = (uint8_t)lround(o->window_s);
    }
    if (o->have_limit) {
        if (o->limit_mps <= 0.0 || o->limit_mps > 100.0) {
            snprintf(err, errcap, "--limit must be in (0, 100] m/s");
            return OA_RUN_BAD_OPTION;
        }
        cfg->nav.limit_mps = (oa_q32_t)llround(o->limit_mps * 4294967296.0);
    }
    if (o->have_gain) {
        if (o->gain < 0.0 || o->gain > 1.0) {
            snprintf(err, errcap, "--gain must be in [0, 1]");
            return OA_RUN_BAD_OPTION;
        }
        cfg->nav.nudge_gain = (oa_q32_t)llround(o->gain * 4294967296.0);
    }
    if (o->have_lambda) {
        if (o->lambda <= 0.5 || o->lambda > 1.0) {
            snprintf(err, errcap, "--lambda must be in (0.5, 1]");
            return OA_RUN_BAD_OPTION;
        }
        cfg->nav.rls_lambda = (oa_q32_t)llround(o->lambda * 4294967296.0);
    }
    if (o->process_noise_mps2 < 0.0 || o->process_noise_mps2 > 8.0 || o->bias_walk_mps2 < 0.0 || o->bias_walk_mps2 > 8.0) {
        snprintf(err, errcap, "--process-noise must be in [0, 8]");
        return OA_RUN_BAD_OPTION;
    }
    cfg->nav.rls_accel_noise_mps2 = (oa_q32_t)llround(o->process_noise_mps2 * 4294967296.0);
    cfg->nav.rls_bias_walk_mps2 = (oa_q32_t)llround(o->bias_walk_mps2 * 4294967296.0);
    if (o->jump_sigmas < 0.0 || o->jump_sigmas > 20.0) {
        snprintf(err, errcap, "--jump-sigmas must be 0..20");
        return OA_RUN_BAD_OPTION;
    }
    cfg->nav.rls_jump_sigmas = (uint8_t)lround(o->jump_sigmas);
    if (o->core_record_raw) {
        cfg->record_raw = 1;
        cfg->serial_enabled = 0; /* the serial line carries the recording alone */
    }
    return OA_RUN_OK;
}

static int setup_core(run_ctx_t *c, oa_app_config_t *cfg, char *err, size_t errcap)
{
    int rc = oa_run_core_config(c->opts, cfg, err, errcap);
    if (rc != OA_RUN_OK) {
        return rc;
    }
    cfg->hal.ctx = c;
    cfg->hal.serial_write = hal_serial;
    cfg->hal.can_send = hal_can;
    cfg->hal.on_solution = hal_solution;
    return OA_RUN_OK;
}

/* The two M keys that configure the core (docs/log-format.md): a decimal integer within
 * [lo, hi] at time 0, before the first record that reaches the core, given once (again only
 * with the same value). Anything else is an error naming the file and line, never ignored. */
/* The ADC's M keys (`oneaxis run --record` on a board whose converter is not the image's:
 * --adc-bits, the scale, --adc-offset-v), each a decimal integer in its range, under the same
 * rules as the two above. */
static const struct {
    const char *key;
    long lo, hi;
    const char *what;
} adc_meta[3] = {
    {"adc_bits", 8, 16, "the ADC's resolution must be a whole number of bits 8..16"},
    {"adc_vref_uv", 1, 100000000, "the ADC's full scale must be a whole number of microvolts 1..100000000"},
    {"adc_zero_g_uv", 0, 100000000, "the 0 g output must be a whole number of microvolts 0..100000000"},
};

static int take_adc_meta(run_ctx_t *c, const oa_replay_log_t *log, const oa_replay_rec_t *r, size_t k)
{
    const char *key = adc_meta[k].key;
    if (c->app != NULL || r->t_us != 0) {
        snprintf(c->err, c->errcap, "%s:%u: M %s %s: it configures the core, so it must be at time 0 before the "
                 "first A, G, N, U or P record", log->path, (unsigned)r->line, key, r->value);
        return -1;
    }
    const char *v = r->value;
    long n = 0;
    int digits = 0;
    while (*v >= '0' && *v <= '9' && n <= 1000000000L) {
        n = n * 10 + (*v++ - '0');
        digits++;
    }
    if (digits == 0 || *v != '\0' || n < adc_meta[k].lo || n > adc_meta[k].hi) {
        snprintf(c->err, c->errcap, "%s:%u: M %s '%s': %s", log->path, (unsigned)r->line, key, r->value,
                 adc_meta[k].what);
        return -1;
    }
    meta_num_t *m = &c->meta_adc[k];
    if (m->value >= 0 && m->value != n) {
        snprintf(c->err, c->errcap, "%s:%u: M %s %ld contradicts %ld at line %u", log->path, (unsigned)r->line,
                 key, n, m->value, (unsigned)m->line);
        return -1;
    }
    if (m->value < 0) {
        m->value = n;
        m->line = r->line;
    }
    return 0;
}

static int take_config_meta(run_ctx_t *c, const oa_replay_log_t *log, const oa_replay_rec_t *r)
{
    const int is_latency = r->text_len == 14 && memcmp(r->text, "gps_latency_ms", 14) == 0;
    const int is_rate = r->text_len == 14 && memcmp(r->text, "sample_rate_hz", 14) == 0;
    for (size_t k = 0; k < 3; k++) {
        if (r->text_len == strlen(adc_meta[k].key) && memcmp(r->text, adc_meta[k].key, r->text_len) == 0) {
            return take_adc_meta(c, log, r, k);
        }
    }
    if (!is_latency && !is_rate) {
        return 0;
    }
    const char *key = is_latency ? "gps_latency_ms" : "sample_rate_hz";
    if (c->app != NULL || r->t_us != 0) {
        snprintf(c->err, c->errcap, "%s:%u: M %s %s: it configures the core, so it must be at time 0 before the "
                 "first A, G, N, U or P record", log->path, (unsigned)r->line, key, r->value);
        return -1;
    }
    const char *v = r->value;
    long n = 0;
    int digits = 0;
    while (*v >= '0' && *v <= '9' && n <= 1000000L) {
        n = n * 10 + (*v++ - '0');
        digits++;
    }
    if (is_rate && digits > 0 && *v == '\0' && (n < 1 || n > 100)) {
        snprintf(c->err, c->errcap, "%s:%u: sample_rate_hz %ld is outside the core's 1..100 Hz", log->path,
                 (unsigned)r->line, n);
        return -1;
    }
    if (digits == 0 || *v != '\0' || (is_latency && n > 60000)) {
        snprintf(c->err, c->errcap, "%s:%u: M %s '%s': %s", log->path, (unsigned)r->line, key, r->value,
                 is_latency ? "the receiver's latency must be a whole number of milliseconds 0..60000"
                            : "the sample rate must be a whole number of Hz 1..100");
        return -1;
    }
    meta_num_t *m = is_latency ? &c->meta_latency : &c->meta_rate;
    if (m->value >= 0 && m->value != n) {
        snprintf(c->err, c->errcap, "%s:%u: M %s %ld contradicts %ld at line %u", log->path, (unsigned)r->line,
                 key, n, m->value, (unsigned)m->line);
        return -1;
    }
    if (m->value < 0) {
        m->value = n;
        m->line = r->line;
    }
    return 0;
}

/* The core, configured with what the metadata said, initialised and started. */
static int start_core(run_ctx_t *c)
{
    oa_app_config_t *cfg = c->cfg;
    /* a log may say what latency its receiver has (imported logs do) and its sample rate:
     * the core is told, as a board would be configured for its receiver and ADC timer */
    if (c->meta_latency.value >= 0) {
        cfg->align.latency_ms = (uint32_t)c->meta_latency.value;
    }
    if (c->meta_rate.value > 0) {
        cfg->nav.sample_rate_hz = (uint8_t)c->meta_rate.value;
        c->fom->sample_rate_hz = (double)c->meta_rate.value;
    }
    /* the converter a live record was made with (oneaxis run --adc-bits, its scale and offset) */
    if (c->meta_adc[0].value >= 0) {
        cfg->accel.adc_bits = (uint8_t)c->meta_adc[0].value;
    }
    if (c->meta_adc[1].value >= 0) {
        cfg->accel.vref_uv = (int32_t)c->meta_adc[1].value;
    }
    if (c->meta_adc[2].value >= 0) {
        cfg->accel.zero_g_uv = (int32_t)c->meta_adc[2].value;
    }
    c->latency_us = (double)cfg->align.latency_ms * 1000.0;
    c->app = calloc(1, sizeof *c->app);
    oa_init_error_t why = {0};
#if OA_WITH_INIT_DETAIL
    const oa_err_t init_err = c->app == NULL ? OA_ERR_INVAL : oa_app_init_detail(c->app, cfg, &why);
#else
    const oa_err_t init_err = c->app == NULL ? OA_ERR_INVAL : oa_app_init(c->app, cfg);
#endif
    if (init_err != OA_OK) {
        char detail[160];
        (void)oa_init_error_text(&why, detail, sizeof detail);
        if (c->meta_latency.value >= 0 || c->meta_rate.value >= 0) {
            snprintf(c->err, c->errcap, "configuration refused: %s (with the log's M gps_latency_ms %ld, "
                     "sample_rate_hz %ld; -1: not given)", detail, c->meta_latency.value, c->meta_rate.value);
        } else {
            snprintf(c->err, c->errcap, "configuration refused: %s", detail);
        }
        free(c->app);
        c->app = NULL;
        c->failed = c->bad_config = 1;
        return -1;
    }
    oa_app_start(c->app);
    return 0;
}

/* Before each record: the core's configuration from the leading metadata, and the core
 * started at the first record that reaches it. Nonzero stops the replay (c->err). */
static int before_record(void *vctx, const oa_replay_rec_t *r, const oa_replay_log_t *log)
{
    run_ctx_t *c = vctx;
    if (r->type == OA_REC_META) {
        if (take_config_meta(c, log, r) != 0) {
            c->failed = 1;
        }
    } else if (c->app == NULL && r->type != OA_REC_TRUTH && r->type != OA_REC_REF) {
        (void)start_core(c);
    }
    return c->failed;
}

static int run(oa_replay_log_t *log, const oa_run_opts_t *o, oa_run_result_t *res, oa_fom_t *fom_out, char *err,
               size_t errcap)
{
    oa_fom_t local;
    oa_fom_t *fom = fom_out ? fom_out : &local;
    run_ctx_t c;
    int rc = OA_RUN_OK;
    memset(res, 0, sizeof *res);
    memset(&c, 0, sizeof c);
    oa_fom_init(fom, 10.0);
    if (fom_out == NULL) {
        oa_fom_stream(fom); /* figures only: memory does not grow with the log */
    }
    c.opts = o;
    c.fom = fom;
    c.res = res;
    c.tty = o->progress && isatty(2);
    const char *after = getenv("ONEAXIS_PROGRESS_AFTER_S");
    c.bar_after_s = after != NULL ? atof(after) : 1.0;
    for (size_t i = 0; i < o->n_outages; i++) {
        oa_fom_add_outage(fom, o->outages[i].from_us, o->outages[i].to_us);
    }
    fom->eval_from_us = (uint64_t)(o->eval_from_s * 1e6);
    if (o->record_out != NULL) {
        oa_record_config_t rc_cfg;
        char hdr[32];
        size_t hlen = 0;
        oa_record_default_config(&rc_cfg);
        oa_record_init(&c.rec, &rc_cfg);
        if (oa_record_header(&c.rec, hdr, sizeof hdr, &hlen) == OA_OK) {
            fwrite(hdr, 1, hlen, o->record_out);
        }
    }
    oa_app_config_t cfg;
    rc = setup_core(&c, &cfg, err, errcap);
    if (rc != OA_RUN_OK) {
        goto out;
    }
    /* what the core runs, not what was asked: the default is the vehicle filter with its grade */
    res->strategy = oa_nav_strategy_name(cfg.nav.strategy);
    res->grade = oa_grade_source_name(cfg.grade.source);
    c.cfg = &cfg;
    c.meta_latency.value = c.meta_rate.value = -1;
    c.meta_adc[0].value = c.meta_adc[1].value = c.meta_adc[2].value = -1;
    c.err = err;
    c.errcap = errcap;
    res->asf_est_from_s = -1.0;
    {
        /* the replay's own look at the sentences: the core's parser, set up as the core does */
        const oa_input_t chain = {NULL, NULL, 0, &c.nmea, NULL};
        (void)oa_input_init(&chain, NULL, NULL, NULL, 0); /* the defaults: nothing to refuse */
    }
    oa_replay_sink_t sink = {&c, sink_adc, sink_uart, sink_poll, observe, sink_pps, before_record};
    oa_replay_config_t rcfg;
    oa_replay_default_config(&rcfg);
    rcfg.outages = o->outages;
    rcfg.n_outages = o->n_outages;
    rcfg.progress = progress;
    rcfg.progress_ctx = &c;
    c.started = now_s();
    double cpu0 = cpu_s();
    int r = oa_replay_run(log, &rcfg, &sink, &res->stats);
    if (c.app == NULL && !c.failed) {
        (void)start_core(&c); /* no record reached the core (none, or an error first): its counters */
    }
    if (c.failed) {
        if (c.bar_shown) {
            fprintf(stderr, "\r%60s\r", "");
        }
        rc = c.bad_config ? OA_RUN_BAD_OPTION : OA_RUN_LOG_ERROR;
        goto out;
    }
    if (r == 0) {
        /* end of input: the open epoch is closed and applied, as at the end of a board's log */
        oa_app_flush(c.app);
        while (oa_app_poll(c.app) != 0u) {
        }
    }
    res->core = *oa_app_counters(c.app);
    res->align = *oa_align_counters(&c.app->align);
    res->wall_s = now_s() - c.started;
    res->cpu_s = cpu_s() - cpu0;
    if (c.bar_shown) {
        fprintf(stderr, "\r%60s\r", "");
    }
    res->rejects = log->rejects;
    res->gate_rejected = oa_nav_counters(&c.app->nav)->rejected_gate;
    res->gate_overrides = oa_nav_counters(&c.app->nav)->gate_overrides;
    res->gyro_used = c.app->gyro.counters.records;
    res->zupt_updates = oa_nav_counters(&c.app->nav)->zupt_updates;
    if (c.dr_compared > 0) {
        res->dr_within_2sigma = (double)c.dr_within2 / (double)c.dr_compared;
    }
    if (res->dr_gps_fixes > 0) {
        res->dr_gps_within_2sigma = (double)c.dr_gps_within2 / (double)res->dr_gps_fixes;
    }
    res->latency_est_s = -1.0;
    if (o->latency_est != OA_LATENCY_EST_OFF && c.app->latency.pairs >= 2u) {
        bool done = false;
        res->latency_est_s = (double)oa_latency_ticks(&c.app->latency, &done) / (double)cfg.nav.sample_rate_hz;
        res->latency_est_done = done;
        res->latency_est_indistinct = c.app->latency.indistinct;
        res->latency_est_depth_permille = c.app->latency.depth_permille;
        res->latency_est_pairs = c.app->latency.pairs;
    }
    res->asf_assumed = (double)cfg.accel.asf_umps2_per_v / 1e6;
    res->asf_est = NAN;
    res->asf_est_sigma = NAN;
#if OA_WITH_ASF_EST
    if (o->asf_est != OA_ASF_EST_OFF) {
        oa_q32_t k = 0, sigma = 0;
        bool ok = oa_asf_estimate(&c.app->asf, &k, &sigma);
        res->asf_est_k_last = (double)k / 4294967296.0;
        if (ok) {
            res->asf_est = res->asf_assumed * (1.0 + res->asf_est_k_last);
            res->asf_est_sigma = res->asf_assumed * (double)sigma / 4294967296.0;
        }
        res->asf_est_updates = c.app->asf.updates;
        res->asf_est_low_excitation = c.app->asf.low_excitation;
        res->asf_est_bias_jumps = c.app->asf.bias_jumps;
    }
#endif
    res->rejected_total = oa_replay_log_rejected(log);
    res->log_s = (double)res->stats.last_t_us / 1e6;
    if (r != 0) {
        snprintf(err, errcap, "%s", log->error);
        rc = OA_RUN_LOG_ERROR;
        goto out;
    }
    oa_fom_finish(fom, &res->fom);
out:
    free(c.app);
    if (fom_out == NULL) {
        oa_fom_free(&local);
    }
    return rc;
}

/* The replay of a log just opened (open_rc: its open's result): the run, or the open's error
 * with empty results. Closes the log either way. */
static int run_opened(oa_replay_log_t *log, int open_rc, const oa_run_opts_t *o, oa_run_result_t *res, oa_fom_t *fom,
                      char *err, size_t errcap)
{
    int rc = OA_RUN_LOG_ERROR;
    if (open_rc != 0) {
        snprintf(err, errcap, "%s", log->error);
        if (fom != NULL) {
            oa_fom_init(fom, 10.0);
        }
        memset(res, 0, sizeof *res);
    } else {
        rc = run(log, o, res, fom, err, errcap);
    }
    oa_replay_log_close(log);
    return rc;
}

int oa_run_replay_file(const char *path, const oa_run_opts_t *o, oa_run_result_t *res, oa_fom_t *fom, char *err,
                       size_t errcap)
{
    oa_replay_log_t log;
    return run_opened(&log, oa_replay_log_open(&log, path, o->lenient), o, res, fom, err, errcap);
}

int oa_run_replay_mem(const char *name, const char *data, size_t len, const oa_run_opts_t *o, oa_run_result_t *res,
                      oa_fom_t *fom, char *err, size_t errcap)
{
    oa_replay_log_t log;
    return run_opened(&log, oa_replay_log_open_mem(&log, name, data, len, o->lenient), o, res, fom, err, errcap);
}
