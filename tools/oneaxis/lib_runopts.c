/*
 * lib_runopts.c - the core's options (strategy, vehicle, estimator settings, outages): one
 * table (lib_opts.h) shared by `oneaxis replay`, `oneaxis score` and `oneaxis run`, so all
 * three take the same names with the same ranges, checks, messages and help. The defaults
 * given are the image's compile-time ones (firmware/oa_config.h), named by their macro.
 */
#include <string.h>

#include "lib_args.h"
#include "lib_opts.h"
#include "lib_replay.h"
#include "oa_config.h"

/* keys 1..99 are the core's; a command's own keys start at 100 */
enum {
    K_VEHICLE = 1,
    K_STRATEGY,
    K_WINDOW,
    K_WINDOW_SLIDE,
    K_BIAS_RATE,
    K_LIMIT,
    K_GAIN,
    K_LAMBDA,
    K_PROCESS_NOISE,
    K_JUMP_SIGMAS,
    K_GRADE,
    K_GATE,
    K_GPS_SPEED_MAX,
    K_GPS_ACCEL_MAX,
    K_SIGMA_NOISE,
    K_GYRO,
    K_GYRO_DEADBAND,
    K_CLOSE_ON_VELOCITY,
    K_ZUPT,
    K_LATENCY_EST,
    K_ASF,
    K_ASF_EST,
    K_DEAD_RECKON,
    K_OUTAGE,
    K_LENIENT
};

#define STR_(x) #x
#define STR(x) STR_(x)
/* replay and score read a log; run has no gyro input and no log to withhold GPS from */
#define LOGS (OA_IN_REPLAY | OA_IN_SCORE)

const oa_optdef_t oa_core_opts[] = {
    {"--vehicle", OA_OPTK_CHOICE, "car|ultralight|thesis", "", 0, 0, 0, "car|ultralight|thesis",
     "car: the vehicle filter", "the estimator's profile (thesis: the thesis' window LS; excludes --strategy)",
     K_VEHICLE, OA_IN_CORE, NULL},
    {"--strategy", OA_OPTK_CHOICE, "S", "", 0, 0, 0, "window|open-loop|limit|limit-nudge|limit-relearn|rls", NULL,
     "the thesis' estimator, from the thesis' baseline", K_STRATEGY, OA_IN_CORE, NULL},
    {"--window", OA_OPTK_NUMBER, "S", "s", 1, OA_LS_WINDOW_MAX_S, 0, NULL,
     STR(OA_LS_WINDOW_DEFAULT_S) " s: OA_LS_WINDOW_DEFAULT_S", "the LS window", K_WINDOW, OA_IN_CORE, NULL},
    {"--window-slide", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL,
     "solve every epoch over the last window, not every window", K_WINDOW_SLIDE, OA_IN_CORE, NULL},
    {"--bias-rate", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL,
     "the three-state [V0, b, bdot] model (thesis 3.1.4, window strategies)", K_BIAS_RATE, OA_IN_CORE, NULL},
    {"--limit", OA_OPTK_NUMBER, "MPS", "m/s", 0, 100, 1, NULL, STR(OA_NAV_LIMIT_MMPS) " mm/s: OA_NAV_LIMIT_MMPS",
     "the limit strategies' speed limit", K_LIMIT, OA_IN_CORE, NULL},
    {"--gain", OA_OPTK_NUMBER, "K", "", 0, 1, 0, NULL,
     STR(OA_NAV_NUDGE_GAIN_PERMILLE) " permille: OA_NAV_NUDGE_GAIN_PERMILLE", "the nudge gain", K_GAIN, OA_IN_CORE,
     NULL},
    {"--lambda", OA_OPTK_NUMBER, "L", "", 0.5, 1, 1, NULL, STR(OA_RLS_LAMBDA_PPM) " ppm: OA_RLS_LAMBDA_PPM",
     "the RLS forgetting factor", K_LAMBDA, OA_IN_CORE, NULL},
    {"--process-noise", OA_OPTK_CUSTOM, "MPS2[:WALK]", "", 0, 0, 0, NULL, "0: plain RLS",
     "the RLS as a Kalman filter: sample noise and bias walk, each 0..8", K_PROCESS_NOISE, OA_IN_CORE, NULL},
    {"--jump-sigmas", OA_OPTK_NUMBER, "K", "sigmas", 1, 20, 0, NULL, "off",
     "a GPS speed this many sigmas off is a bias jump (RLS)", K_JUMP_SIGMAS, OA_IN_CORE, NULL},
    {"--grade", OA_OPTK_CHOICE, "off|auto|up|alt", "", 0, 0, 0, "off|auto|up|alt", NULL,
     "road grade from GPS taken out of the acceleration (default auto for the vehicle filter, off for a strategy)",
     K_GRADE, OA_IN_CORE, NULL},
    {"--gate", OA_OPTK_NUMBER, "K", "sigmas", 1, 20, 0, NULL, "off", "reject a GPS speed this many sigmas off",
     K_GATE, OA_IN_CORE, NULL},
    {"--gps-speed-max", OA_OPTK_NUMBER, "MPS", "m/s", 1, 1000, 0, NULL,
     STR(OA_GPS_SPEED_MAX_MMPS) " mm/s: OA_GPS_SPEED_MAX_MMPS", "reject GPS speeds above this", K_GPS_SPEED_MAX,
     OA_IN_CORE, NULL},
    {"--gps-accel-max", OA_OPTK_NUMBER, "MPS2", "m/s^2", 1, 1000, 0, NULL,
     STR(OA_GPS_ACCEL_MAX_MMPS2) " mm/s^2: OA_GPS_ACCEL_MAX_MMPS2", "reject GPS speed steps above this",
     K_GPS_ACCEL_MAX, OA_IN_CORE, NULL},
    {"--sigma-noise", OA_OPTK_NUMBER, "MPS2", "m/s^2", 0, 10, 1, NULL, "the profile's own",
     "the accelerometer noise the core assumes", K_SIGMA_NOISE, OA_IN_CORE, NULL},
    {"--gyro", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "use the log's gyro records (pitch states)", K_GYRO, OA_IN_REPLAY,
     NULL},
    {"--gyro-deadband", OA_OPTK_NUMBER, "DPS", "deg/s", 0, 10, 0, NULL, "off", "gyro deadband", K_GYRO_DEADBAND, LOGS,
     NULL},
    {"--close-on-velocity", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL,
     "close a GPS epoch on its $PGRMV velocity (a Garmin's last sentence), not the next second", K_CLOSE_ON_VELOCITY,
     OA_IN_CORE, NULL},
    {"--zupt", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "zero-velocity updates while standing", K_ZUPT,
     OA_IN_CORE, NULL},
    {"--latency-est", OA_OPTK_CHOICE, "report|use", "", 0, 0, 0, "report|use", "off",
     "estimate the GPS latency, and report or use it", K_LATENCY_EST, OA_IN_CORE, NULL},
    {"--asf", OA_OPTK_NUMBER, "ASF", "m/s^2 per volt", 3, 5, 0, NULL,
     STR(OA_ASF_UMPS2_PER_V) " um/s^2 per V: OA_ASF_UMPS2_PER_V", "the scale factor the core assumes", K_ASF,
     OA_IN_CORE, NULL},
    {"--asf-est", OA_OPTK_CHOICE, "report|use", "", 0, 0, 0, "report|use", "off",
     "estimate the scale factor, and report or use it", K_ASF_EST, OA_IN_CORE, NULL},
    {"--dead-reckon", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL,
     "while GPS is out, the dead-reckoned position as $INGGA/$INGST", K_DEAD_RECKON, OA_IN_CORE, NULL},
    {"--outage", OA_OPTK_CUSTOM, "FROM:TO", "", 0, 0, 0, NULL, NULL,
     "withhold GPS from FROM to TO seconds (repeatable)", K_OUTAGE, OA_IN_REPLAY, NULL},
    {"--lenient", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL,
     "skip bad log lines (counted) instead of stopping at the first", K_LENIENT, LOGS, NULL},
    {NULL, OA_OPTK_FLAG, NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, NULL},
};

int oa_run_apply_core(oa_run_opts_t *o, const oa_optdef_t *d, const char *v, double num, char *err, size_t errcap)
{
    const int on = num != 0.0; /* a flag: 1, or 0 for "no" in a config file */
    switch (d->key) {
    case K_VEHICLE:
        o->vehicle = v;
        break;
    case K_STRATEGY:
        o->strategy = v;
        break;
    case K_WINDOW:
        o->window_s = num;
        o->have_window = 1;
        break;
    case K_WINDOW_SLIDE:
        o->window_slide = on;
        break;
    case K_BIAS_RATE:
        o->three_state = on; /* [V0, b, bdot]: the thesis' 3.1.4 model (window strategies) */
        break;
    case K_LIMIT:
        o->limit_mps = num;
        o->have_limit = 1;
        break;
    case K_GAIN:
        o->gain = num;
        o->have_gain = 1;
        break;
    case K_LAMBDA:
        o->lambda = num;
        o->have_lambda = 1;
        break;
    case K_PROCESS_NOISE: {
        /* the RLS as a Kalman filter: sample noise m/s^2, optionally :bias walk m/s^2/sqrt(s) */
        int have_walk = 0;
        double a = 0.0, b = 0.0;
        if (oa_arg_pair(v, &a, &b, &have_walk) != 0 || a < 0.0 || a > 8.0 || b < 0.0 || b > 8.0) {
            snprintf(err, errcap, "wants MPS2[:WALK], each 0..8");
            return -1;
        }
        o->process_noise_mps2 = a;
        o->bias_walk_mps2 = b;
        break;
    }
    case K_JUMP_SIGMAS:
        o->jump_sigmas = num;
        break;
    case K_GRADE:
        o->grade = v;
        break;
    case K_GATE:
        o->gate_sigmas = num;
        break;
    case K_GPS_SPEED_MAX:
        o->gps_speed_max_mps = num;
        break;
    case K_GPS_ACCEL_MAX:
        o->gps_accel_max_mps2 = num;
        break;
    case K_SIGMA_NOISE:
        o->sigma_noise_mps2 = num;
        break;
    case K_GYRO:
        o->gyro = on;
        break;
    case K_GYRO_DEADBAND:
        o->gyro_deadband_dps = num;
        break;
    case K_CLOSE_ON_VELOCITY:
        o->close_on_velocity = on;
        break;
    case K_ZUPT:
        o->zupt = on;
        break;
    case K_LATENCY_EST:
        o->latency_est = strcmp(v, "use") == 0 ? OA_LATENCY_EST_USE : OA_LATENCY_EST_REPORT;
        break;
    case K_ASF:
        o->asf = num; /* the scale factor the core assumes (Table 4.1 sweep), m/s^2 per volt */
        o->have_asf = 1;
        break;
    case K_ASF_EST:
        o->asf_est = strcmp(v, "use") == 0 ? OA_ASF_EST_USE : OA_ASF_EST_REPORT;
        break;
    case K_DEAD_RECKON:
        o->dead_reckon = on;
        break;
    case K_OUTAGE: {
        double from, to;
        if (o->n_outages >= OA_RUN_MAX_OUTAGES) {
            snprintf(err, errcap, "at most %d --outage intervals", OA_RUN_MAX_OUTAGES);
            return -1;
        }
        if (oa_arg_interval(v, &from, &to) != 0) {
            snprintf(err, errcap, "wants FROM:TO seconds with FROM < TO");
            return -1;
        }
        o->outages[o->n_outages].from_us = (uint64_t)(from * 1e6 + 0.5);
        o->outages[o->n_outages].to_us = (uint64_t)(to * 1e6 + 0.5);
        o->n_outages++;
        break;
    }
    case K_LENIENT:
        o->lenient = on;
        break;
    default:
        return 0;
    }
    return 1;
}

int oa_run_parse_option(int argc, char **argv, int *i, oa_run_opts_t *o, const char *cmd, const char *usage)
{
    const char *a = argv[*i];
    const oa_optdef_t *d = a[0] == '-' && a[1] == '-' ? oa_opt_find(oa_core_opts, OA_IN_SCORE, a) : NULL;
    if (d == NULL) {
        return 0;
    }
    const char *v = "yes";
    if (d->kind != OA_OPTK_FLAG && (v = oa_arg_value(argc, argv, i, cmd, usage)) == NULL) {
        return -1;
    }
    double num = 0.0;
    char why[256] = "";
    if (oa_opt_check(d, v, &num, why, sizeof why) != 0 || oa_run_apply_core(o, d, v, num, why, sizeof why) < 0) {
        fprintf(stderr, "oneaxis %s: %s%s%s: %s\nusage: %s\n", cmd, d->name, d->kind == OA_OPTK_FLAG ? "" : " ",
                d->kind == OA_OPTK_FLAG ? "" : v, why, usage);
        return -2;
    }
    return 1;
}
