/*
 * cmd_replay.c - `oneaxis replay FILE`: a log through the firmware core on the replay
 * board, with a summary of the figures of merit (docs/replay.md).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "lib_args.h"
#include "lib_opts.h"
#include "lib_replay.h"
#include "oa_linux_can.h"

int oa_cmd_replay(int argc, char **argv);

/* where the summary goes: standard output, or standard error when an output file is "-" */
static FILE *sum_out;

/* The exit status of a replay that ran and wrote its outputs but has no figures (no GPS epoch
 * applied, or the bias never converged): not 0, since the figures were asked for, and not 1
 * (a log problem, nothing trustworthy written). */
#define OA_REPLAY_EXIT_NO_FIGURES 3

static const char usage[] = "oneaxis replay FILE [OPTIONS]   (oneaxis replay --help: one line per option)";

/* replay's own options; the core's (oa_core_opts) come first, one table for replay, score and run */
enum { K_CSV = 200, K_JSON, K_QUIET, K_NMEA_OUT, K_CANDUMP, K_RECORD, K_RECORD_RAW, K_CAN, K_REALTIME, K_HELP, K_H };
#define R OA_IN_REPLAY
const oa_optdef_t oa_opts_replay[] = {
    {NULL, OA_OPTK_FLAG, NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, oa_core_opts},
    {"--csv", OA_OPTK_TEXT, "OUT", "", 0, 0, 0, NULL, NULL, "every sample's figures of merit as CSV", K_CSV, R, NULL},
    {"--json", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "the summary as one JSON object", K_JSON, R, NULL},
    {"--quiet", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "no progress bar", K_QUIET, R, NULL},
    {"--nmea-out", OA_OPTK_TEXT, "FILE", "", 0, 0, 0, NULL, NULL, "the core's serial output ($POAX, NMEA)", K_NMEA_OUT,
     R, NULL},
    {"--candump", OA_OPTK_TEXT, "FILE", "", 0, 0, 0, NULL, NULL, "the CAN frames in candump -L format", K_CANDUMP, R,
     NULL},
    {"--record", OA_OPTK_TEXT, "FILE", "", 0, 0, 0, NULL, NULL, "a raw record of the inputs the core was given",
     K_RECORD, R, NULL},
    {"--record-raw", OA_OPTK_TEXT, "FILE", "", 0, 0, 0, NULL, NULL, "the core's own raw-record serial output",
     K_RECORD_RAW, R, NULL},
    {"--can", OA_OPTK_TEXT, "IFACE", "", 0, 0, 0, NULL, NULL, "also send the CAN frames on this SocketCAN interface",
     K_CAN, R, NULL},
    {"--realtime", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "pace --can to the log's own time stamps", K_REALTIME,
     R, NULL},
    {"--help", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "this help", K_HELP, R, NULL},
    {"-h", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "this help", K_H, R | OA_IN_UNLISTED, NULL},
    {NULL, OA_OPTK_FLAG, NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, NULL},
};
#undef R

/* --can: every frame also goes out on a SocketCAN interface (hal/linux); with --realtime
 * paced to the log's own time stamps, so a bus sees the board's timing. */
typedef struct {
    oa_linux_can_t can;
    int realtime;
    int started;
    uint64_t first_t_us;
    struct timespec start;
} replay_can_t;

static int replay_can_sink(void *ctx, const oa_can_frame_t *frame, uint64_t t_us)
{
    replay_can_t *c = ctx;
    if (c->realtime) {
        if (!c->started) {
            c->started = 1;
            c->first_t_us = t_us;
            clock_gettime(CLOCK_MONOTONIC, &c->start);
        }
        uint64_t off_ns = (t_us - c->first_t_us) * 1000u;
        struct timespec due = c->start;
        due.tv_sec += (time_t)(off_ns / 1000000000u);
        due.tv_nsec += (long)(off_ns % 1000000000u);
        if (due.tv_nsec >= 1000000000L) {
            due.tv_sec++;
            due.tv_nsec -= 1000000000L;
        }
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, NULL) == EINTR) {
        }
    }
    return oa_linux_can_send(&c->can, frame);
}

/* JSON members ", \"key\": value": a number that is not finite is null (JSON has no inf or
 * nan), so the line always parses */
static void jd(const char *key, double v, int prec)
{
    fprintf(sum_out, ", \"%s\": ", key);
    if (isfinite(v)) {
        fprintf(sum_out, "%.*f", prec, v);
    } else {
        fputs("null", sum_out);
    }
}

static void ju(const char *key, unsigned long long v)
{
    fprintf(sum_out, ", \"%s\": %llu", key, v);
}

static void jb(const char *key, int v)
{
    fprintf(sum_out, ", \"%s\": %s", key, v ? "true" : "false");
}

static void js(const char *key, const char *v)
{
    fprintf(sum_out, ", \"%s\": \"%s\"", key, v);
}

static void print_json(const char *path, const oa_run_opts_t *o, const oa_run_result_t *r)
{
    const oa_fom_result_t *f = &r->fom;
    fprintf(sum_out, "{\"file\": \"");
    for (const char *p = path; *p; p++) {
        if (*p == '"' || *p == '\\') {
            fputc('\\', sum_out);
            fputc(*p, sum_out);
        } else if ((unsigned char)*p < 0x20u) {
            fprintf(sum_out, "\\u%04x", (unsigned)(unsigned char)*p); /* a control byte in a file name */
        } else {
            fputc(*p, sum_out);
        }
    }
    fputc('"', sum_out);
    js("strategy", r->strategy ? r->strategy : "?");
    ju("samples", f->samples);
    ju("epochs", f->epochs);
    jd("v_rss_mps", f->v_rss_mps, 4);
    jd("pos_rss_m", f->pos_rss_m, 4);
    ju("resets", f->resets);
    jd("bias_mean", f->bias_mean, 4);
    jd("bias_rms", f->bias_rms, 4);
    if (f->have_truth || f->have_ref) {
        js("reference", f->have_truth ? "truth" : "ref");
        jd("v_err_rms_mps", f->v_err_rms_mps, 4);
        jd("v_err_max_mps", f->v_err_max_mps, 4);
        jd("pos_err_max_m", f->pos_err_max_m, 4);
        jd("sigma1_cover", f->sigma1_cover, 4);
        jd("sigma2_cover", f->sigma2_cover, 4);
        if (f->unevaluated > 0) {
            ju("unevaluated_samples", f->unevaluated); /* too far from any truth/reference record */
        }
        if (f->have_outage) {
            jd("outage_v_err_max_mps", f->outage_v_err_max_mps, 4);
            jd("outage_pos_err_max_m", f->outage_pos_err_max_m, 4);
            jd("outage_v_err_rms_mps", f->outage_v_err_rms_mps, 4);
        }
    }
    js("grade", r->grade ? r->grade : "?");
    jd("gate_sigmas", o->gate_sigmas, 0);
    ju("gate_rejected", r->gate_rejected);
    ju("gate_overrides", r->gate_overrides);
    jb("gyro", o->gyro);
    ju("gyro_used", r->gyro_used);
    ju("zupt_updates", r->zupt_updates);
    if (r->have_dr_check) {
        jd("outage_dr_pos_err_max_m", r->dr_err_max_m, 2);
        jd("outage_dr_sigma_at_max_m", r->dr_sigma_at_max_m, 2);
        jd("outage_dr_within_2sigma", r->dr_within_2sigma, 3);
    }
    if (r->dr_gps_fixes > 0) {
        ju("outage_dr_vs_gps_fixes", r->dr_gps_fixes);
        jd("outage_dr_vs_gps_err_max_m", r->dr_gps_err_max_m, 2);
        jd("outage_dr_vs_gps_sigma_at_max_m", r->dr_gps_sigma_at_max_m, 2);
        jd("outage_dr_vs_gps_within_2sigma", r->dr_gps_within_2sigma, 3);
    }
    if (o->latency_est != OA_LATENCY_EST_OFF) {
        if (r->latency_est_s >= 0) {
            jd("latency_est_s", r->latency_est_s, 1);
            jb("latency_est_frozen", r->latency_est_done);
            jb("latency_est_indistinct", r->latency_est_indistinct);
            fprintf(sum_out, ", \"latency_est_depth_permille\": %d", r->latency_est_depth_permille);
            ju("latency_est_pairs", r->latency_est_pairs);
        } else {
            fprintf(sum_out, ", \"latency_est_s\": null");
        }
    }
    if (o->asf_est != OA_ASF_EST_OFF) {
        /* null until k is reportable (enough excited epochs, sigma small enough) */
        js("asf_est_mode", o->asf_est == OA_ASF_EST_USE ? "use" : "report");
        jd("asf_assumed", r->asf_assumed, 4);
        jd("asf_est", r->asf_est, 4);          /* NaN: null */
        jd("asf_est_sigma", r->asf_est_sigma, 4);
        if (r->asf_est_from_s >= 0) {
            jd("asf_est_from_s", r->asf_est_from_s, 1);
        } else {
            fprintf(sum_out, ", \"asf_est_from_s\": null");
        }
        jd("asf_est_k", r->asf_est_k_last, 5);
        ju("asf_est_updates", r->asf_est_updates);
        ju("asf_est_low_excitation", r->asf_est_low_excitation);
        ju("asf_est_bias_jumps", r->asf_est_bias_jumps);
    }
    jd("eval_from_s", f->eval_from_s, 1);
    fprintf(sum_out, ", \"core\": {\"samples\": %u", r->core.samples);
    ju("epochs", r->core.epochs);
    ju("epochs_no_fix", r->core.epochs_no_fix);
    ju("gps_rejected", r->core.gps_rejected);
    ju("gps_time_refused", r->align.epochs_time_refused);
    ju("gps_speed_refused", r->align.speed_over_max);
    ju("gps_accel_refused", r->align.accel_over_max);
    ju("gps_fix_not_gnss", r->align.fix_not_gnss);
    ju("lines_rejected", r->core.lines_rejected);
    ju("sentences_rejected", r->core.sentences_rejected);
    ju("sentences_ignored", r->core.sentences_ignored);
    ju("uart_overruns", r->core.uart_overruns);
    ju("adc_overruns", r->core.adc_overruns);
    ju("pps_marks", r->core.pps_marks);
    fputc('}', sum_out);
    ju("nmea_lines", r->stats.nmea_lines);
    ju("nmea_dropped", r->stats.nmea_dropped);
    ju("gyro_records", r->stats.gyro_records);
    ju("pps_records", r->stats.pps_records);
    ju("rejected_records", r->rejected_total);
    ju("bad_meta", r->bad_meta);
    ju("can_frames", r->can_frames);
    ju("serial_bytes", (unsigned long long)r->serial_bytes);
    jd("log_s", r->log_s, 1);
    jd("wall_s", r->wall_s, 6);
    jd("cpu_s", r->cpu_s, 6);
    fprintf(sum_out, "}\n");
}

/* Why a replay has no figures (NULL: it has them). */
static const char *no_figures(const oa_run_result_t *r, char *buf, size_t cap)
{
    const oa_fom_result_t *f = &r->fom;
    if (f->have_figures) {
        return NULL;
    }
    if (f->samples == 0) {
        if (r->rejected_total > 0) {
            snprintf(buf, cap, "no figures: no accelerometer sample could be read (%u bad records skipped)", r->rejected_total);
        } else {
            snprintf(buf, cap, "no figures: the log has no accelerometer samples");
        }
    } else if (f->epochs == 0) {
        snprintf(buf, cap, "no figures: no GPS epoch was applied (%u NMEA lines, %u dropped by outages, %u epochs "
                 "without fix)", r->stats.nmea_lines, r->stats.nmea_dropped, r->core.epochs_no_fix);
    } else {
        snprintf(buf, cap, "no figures: the bias never converged (%u GPS epochs applied over %.1f s)", f->epochs,
                 r->log_s);
    }
    return buf;
}

static void print_table(const char *path, const oa_run_opts_t *o, const oa_run_result_t *r)
{
    const oa_fom_result_t *f = &r->fom;
    fprintf(sum_out, "replay %s  (strategy %s%s, grade %s)\n", path, r->strategy ? r->strategy : "?",
           o->strategy == NULL ? ", the default" : "", r->grade ? r->grade : "?");
    fprintf(sum_out, "  %-28s %u (%.1f s of log)\n", "samples", f->samples, r->log_s);
    fprintf(sum_out, "  %-28s %u applied, %u NMEA lines, %u dropped by outages\n", "GPS epochs", f->epochs,
           r->stats.nmea_lines, r->stats.nmea_dropped);
    char why[200];
    if (no_figures(r, why, sizeof why) != NULL) {
        fprintf(sum_out, "  %-28s none: %s\n", "figures", why + strlen("no figures: "));
    } else {
        fprintf(sum_out, "  %-28s from %.1f s (first GPS epoch applied and bias estimated)\n", "figures",
                f->eval_from_s);
        fprintf(sum_out, "  %-28s %.3f m/s\n", "velocity RSS vs GPS", f->v_rss_mps);
        fprintf(sum_out, "  %-28s %.3f m\n", "position RSS vs GPS", f->pos_rss_m);
    }
    fprintf(sum_out, "  %-28s %u\n", "resets", f->resets);
    if (o->gate_sigmas > 0) {
        fprintf(sum_out, "  %-28s %u rejected by the %.0f-sigma gate, %u taken after a run\n", "innovation gate",
               r->gate_rejected, o->gate_sigmas, r->gate_overrides);
    }
    if (f->have_figures) {
        fprintf(sum_out, "  %-28s %.3f m/s^2 mean, %.3f RMS\n", "bias", f->bias_mean, f->bias_rms);
    }
    if (f->have_figures && (f->have_truth || f->have_ref)) {
        const char *against = f->have_truth ? "truth" : "reference";
        fprintf(sum_out, "  %-28s RMS %.3f, max %.3f m/s (vs %s)\n", "speed error", f->v_err_rms_mps, f->v_err_max_mps,
               against);
        fprintf(sum_out, "  %-28s max %.2f m (vs %s)\n", "distance error", f->pos_err_max_m, against);
        if (f->unevaluated > 0) {
            fprintf(sum_out, "  %-28s %u (no %s record within %u samples)\n", "samples not compared", f->unevaluated, against,
                   (unsigned)OA_FOM_PENDING_MAX);
        }
        if (f->have_outage) {
            fprintf(sum_out, "  %-28s speed RMS %.3f, max %.3f m/s; distance growth max %.2f m\n", "in GPS outages",
                   f->outage_v_err_rms_mps, f->outage_v_err_max_mps, f->outage_pos_err_max_m);
        }
    }
    if (o->asf_est != OA_ASF_EST_OFF) {
        if (isnan(r->asf_est)) {
            fprintf(sum_out, "  %-28s not reportable (k %.4f; %u excited epochs, %u low excitation, %u bias jumps)\n",
                   "scale factor estimate", r->asf_est_k_last, r->asf_est_updates, r->asf_est_low_excitation,
                   r->asf_est_bias_jumps);
        } else {
            fprintf(sum_out, "  %-28s %.4f +- %.4f m/s^2/V (assumed %.4f; %u excited epochs, %u low excitation, %u bias "
                   "jumps%s)\n", "scale factor estimate", r->asf_est, r->asf_est_sigma, r->asf_assumed,
                   r->asf_est_updates, r->asf_est_low_excitation, r->asf_est_bias_jumps,
                   o->asf_est == OA_ASF_EST_USE ? "; used" : "");
        }
    }
    if (r->rejected_total > 0) {
        fprintf(sum_out, "  %-28s %u (malformed %u, unknown type %u, time backwards %u, truncated %u)\n",
               o->lenient ? "skipped records (--lenient)" : "skipped records (cut record)", r->rejected_total, r->rejects.malformed, r->rejects.unknown_type,
               r->rejects.time_backwards, r->rejects.truncated);
    }
    if (r->bad_meta > 0) {
        fprintf(sum_out, "  %-28s %u (not evaluated as outages)\n", "unreadable M outage records", r->bad_meta);
    }
    if (r->stats.gyro_records > 0) {
        fprintf(sum_out, "  %-28s %u read, %u decoded by the core (pitch compensation %s)\n", "gyro records",
               r->stats.gyro_records, r->gyro_used, o->gyro ? "on, --gyro" : "off");
    }
    fprintf(sum_out, "  %-28s %u epochs closed (%u without fix), %u GPS speeds refused, %u lines and %u sentences "
           "rejected, %u ignored, overruns %u UART / %u ADC\n",
           "core counted", r->core.epochs, r->core.epochs_no_fix, r->core.gps_rejected, r->core.lines_rejected,
           r->core.sentences_rejected, r->core.sentences_ignored, r->core.uart_overruns, r->core.adc_overruns);
    fprintf(sum_out, "  %-28s %u UTC seconds held (step back or unconfirmed jump), %u speeds over the maximum, "
           "%u epochs over the acceleration limit, %u fixes not from GNSS (GGA quality 6-9, RMC mode E/M/N/S/V)\n",
           "GPS refused as implausible", r->align.epochs_time_refused, r->align.speed_over_max,
           r->align.accel_over_max, r->align.fix_not_gnss);
    fprintf(sum_out, "  %-28s %u CAN frames, %llu serial bytes\n", "outputs", r->can_frames,
           (unsigned long long)r->serial_bytes);
    fprintf(sum_out, "  %-28s %.3f s wall, %.3f s CPU (%.0fx real time on CPU time)\n", "replay took", r->wall_s, r->cpu_s,
           r->cpu_s > 0 ? r->log_s / r->cpu_s : 0.0);
}

static FILE *open_out(const char *path, const char *what)
{
    FILE *f = oa_open(path, "w");
    if (f == NULL) {
        fprintf(stderr, "oneaxis replay: cannot write %s '%s': ", what, path);
        perror(NULL);
    }
    return f;
}

/* What replay's options set: the core's into o, replay's own here. */
typedef struct {
    oa_run_opts_t o;
    const char *csv, *nmea_out, *candump, *record, *record_raw, *can_if;
    int json, quiet, realtime, help;
} replay_args_t;

static int replay_apply(void *ctx, const oa_optdef_t *d, const char *v, double num, oa_optsrc_t src, char *err,
                        size_t errcap)
{
    replay_args_t *r = ctx;
    (void)src;
    switch (d->key) {
    case K_CSV:
        r->csv = v;
        return 0;
    case K_JSON:
        r->json = 1;
        return 0;
    case K_QUIET:
        r->quiet = 1;
        return 0;
    case K_NMEA_OUT:
        r->nmea_out = v;
        return 0;
    case K_CANDUMP:
        r->candump = v;
        return 0;
    case K_RECORD:
        r->record = v;
        return 0;
    case K_RECORD_RAW:
        r->record_raw = v;
        return 0;
    case K_CAN:
        r->can_if = v;
        return 0;
    case K_REALTIME:
        r->realtime = 1;
        return 0;
    case K_HELP:
    case K_H:
        r->help = 1;
        return 0;
    default:
        return oa_run_apply_core(&r->o, d, v, num, err, errcap) < 0 ? -1 : 0;
    }
}

int oa_cmd_replay(int argc, char **argv)
{
    static replay_args_t ra;
    memset(&ra, 0, sizeof ra);
    oa_run_default_opts(&ra.o);
    const char *operands[8];
    size_t n_operands = 0;
    if (oa_opts_parse("replay", usage, oa_opts_replay, OA_IN_REPLAY, argc, argv, replay_apply, &ra, operands, 8,
                      &n_operands) != 0) {
        return 2;
    }
    if (ra.help) {
        oa_opts_help(stdout, "oneaxis replay FILE [OPTIONS]   (FILE '-': standard input)", oa_opts_replay,
                     OA_IN_REPLAY);
        return 0;
    }
    if (n_operands > 1) {
        return oa_arg_fail("replay", usage, "one log file only ('%s' and '%s')", operands[0], operands[1]);
    }
    oa_run_opts_t o = ra.o;
    const char *path = n_operands > 0 ? operands[0] : NULL, *csv = ra.csv, *nmea_out = ra.nmea_out;
    const char *candump = ra.candump, *record = ra.record, *can_if = ra.can_if, *record_raw = ra.record_raw;
    int json = ra.json, quiet = ra.quiet, realtime = ra.realtime, summary_to_stderr = 0;
    sum_out = stdout;
    static replay_can_t live;
    if (path == NULL) {
        return oa_arg_fail("replay", usage, "no log file given");
    }
    char *stdin_log = NULL;
    size_t stdin_len = 0;
    if (oa_is_std(path)) {
        /* the log from standard input, read whole (the reader wants it in memory or a file) */
        if (oa_read_all(path, &stdin_log, &stdin_len, "replay") != 0) {
            return 1;
        }
    } else {
        FILE *probe = fopen(path, "rb");
        if (probe == NULL) {
            /* a missing file is a usage slip as often as not: say so, with the hint */
            fprintf(stderr, "oneaxis replay: %s: %s\nusage: %s\n", path, strerror(errno), usage);
            return 1;
        }
        fclose(probe);
    }
    {
        /* one of the outputs may be standard output; the summary then goes to standard error */
        const char *outs_named[5] = {csv, nmea_out, candump, record, record_raw};
        int n_std = 0;
        for (int k = 0; k < 5; k++) {
            n_std += oa_is_std(outs_named[k]);
        }
        if (n_std > 1) {
            free(stdin_log);
            return oa_arg_fail("replay", usage, "only one output can be '-' (standard output)");
        }
        summary_to_stderr = n_std == 1;
    }
    if (record_raw != NULL) {
        /* the core's own raw-record output: it goes out on the serial line, so that is the file */
        if (nmea_out != NULL) {
            return oa_arg_fail("replay", usage, "--record-raw and --nmea-out both want the serial output");
        }
        nmea_out = record_raw;
        o.core_record_raw = 1;
    }
    if (realtime && can_if == NULL) {
        return oa_arg_fail("replay", usage, "--realtime paces --can; give --can IFACE");
    }
    if (can_if != NULL) {
        char cerr[160];
        oa_err_t e = oa_linux_can_open(&live.can, can_if, cerr, sizeof cerr);
        if (e == OA_ERR_INVAL) {
            return oa_arg_fail("replay", usage, "%s", cerr);
        }
        if (e != OA_OK) {
            /* Not fatal: frames are counted as failures until the interface appears. */
            fprintf(stderr, "oneaxis: %s; replaying without it, retrying\n", cerr);
        }
        live.realtime = realtime;
        o.can_ifname = can_if;
        o.can_sink = replay_can_sink;
        o.can_sink_ctx = &live;
    }
    o.progress = !quiet;
    int rc = 0;
    if (nmea_out && (o.nmea_out = open_out(nmea_out, "--nmea-out")) == NULL) {
        return 1;
    }
    if (candump && (o.candump = open_out(candump, "--candump")) == NULL) {
        rc = 1;
    }
    if (rc == 0 && record && (o.record_out = open_out(record, "--record")) == NULL) {
        rc = 1;
    }
    oa_fom_t fom;
    oa_run_result_t res;
    char err[400];
    int run_rc = OA_RUN_OK, fom_live = 0;
    if (rc == 0) {
        if (stdin_log != NULL || oa_is_std(path)) {
            run_rc = oa_run_replay_mem("standard input", stdin_log ? stdin_log : "", stdin_len, &o, &res,
                                       csv ? &fom : NULL, err, sizeof err);
        } else {
            run_rc = oa_run_replay_file(path, &o, &res, csv ? &fom : NULL, err, sizeof err);
        }
        fom_live = csv != NULL;
        if (run_rc != OA_RUN_OK) {
            /* no summary: a partial replay must not look like a whole one */
            fprintf(stderr, "oneaxis replay: %s\n", err);
            if (run_rc == OA_RUN_BAD_OPTION) {
                fprintf(stderr, "usage: %s\n", usage);
            }
            rc = run_rc == OA_RUN_BAD_OPTION ? 2 : 1;
        }
    }
    if (rc == 0 && csv) {
        FILE *f = open_out(csv, "--csv");
        if (f == NULL || oa_fom_write_csv(&fom, f) != 0 || oa_close(f) != 0) {
            fprintf(stderr, "oneaxis replay: write error on '%s'\n", csv);
            rc = 1;
        }
    }
    if (fom_live) {
        oa_fom_free(&fom);
    }
    FILE *outs[3] = {o.nmea_out, o.candump, o.record_out};
    for (int k = 0; k < 3; k++) {
        if (outs[k] != NULL && oa_close(outs[k]) != 0) {
            fprintf(stderr, "oneaxis replay: write error on an output file\n");
            rc = rc ? rc : 1;
        }
    }
    if (can_if != NULL) {
        fprintf(stderr, "replay: can ifname=%s sent=%u enobufs_backoffs=%u failures=%u error_frames=%u bus_off=%u "
                "down_events=%u reopens=%u\n", live.can.ifname, live.can.count.sent, live.can.count.enobufs_backoffs,
                live.can.count.failures, live.can.count.error_frames, live.can.count.bus_off,
                live.can.count.down_events, live.can.count.reopens);
        oa_linux_can_close(&live.can);
    }
    if (rc == 0) {
        if (summary_to_stderr) {
            sum_out = stderr;
        }
        if (json) {
            print_json(path, &o, &res);
        } else {
            print_table(path, &o, &res);
        }
        /* exit 0 only when the replay did what was asked: not when every sample was rejected
         * (bad records skipped and none read; a cut last line alone is a cut record, not a
         * rejection: exit 1), and not with CAN frames unsent (1). Without GPS epochs, or with a
         * bias that never converged (a short, cut or quiet drive), there are no figures: said
         * here in one line and in the summary, exit 3 (OA_REPLAY_EXIT_NO_FIGURES): the replay
         * ran and wrote its outputs, which a caller that wants only those can take (docs/replay.md). */
        char why[200];
        if (no_figures(&res, why, sizeof why) != NULL) {
            fprintf(stderr, "oneaxis replay: %s: %s\n", path, why);
            rc = res.fom.samples == 0 && res.rejected_total > res.rejects.truncated ? 1 : OA_REPLAY_EXIT_NO_FIGURES;
        }
        if (can_if != NULL && live.can.count.failures > 0) {
            fprintf(stderr, "oneaxis replay: --can %s: %u CAN frames not sent (%u sent; the interface is absent or "
                    "down)\n", can_if, live.can.count.failures, live.can.count.sent);
            rc = 1;
        }
    }
    free(stdin_log);
    return rc;
}
