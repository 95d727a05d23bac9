/*
 * lib_runopts.c - the replay options that configure the core (strategy, estimator settings,
 * outages): one parser shared by `oneaxis replay` and `oneaxis score`, so both take the same
 * options with the same checks and messages.
 */
#include <string.h>

#include "lib_args.h"
#include "lib_replay.h"

int oa_run_parse_option(int argc, char **argv, int *i, oa_run_opts_t *o, const char *cmd, const char *usage)
{
    const char *a = argv[*i], *v;
    if (strcmp(a, "--lenient") == 0) {
        o->lenient = 1;
    } else if (strcmp(a, "--gyro") == 0) {
        o->gyro = 1;
    } else if (strcmp(a, "--close-on-velocity") == 0) {
        o->close_on_velocity = 1;
    } else if (strcmp(a, "--window-slide") == 0) {
        o->window_slide = 1; /* solve every epoch over the last window, not every window */
    } else if (strcmp(a, "--bias-rate") == 0) {
        o->three_state = 1; /* [V0, b, bdot]: the thesis' 3.1.4 model (window strategies) */
    } else if (strcmp(a, "--zupt") == 0) {
        o->zupt = 1;
    } else if (strcmp(a, "--dead-reckon") == 0) {
        o->dead_reckon = 1;
    } else if (strcmp(a, "--vehicle") == 0) {
        if ((v = oa_arg_value(argc, argv, i, cmd, usage)) == NULL) {
            return -1;
        }
        oa_vehicle_t vehicle;
        if (oa_run_vehicle_from_name(v, &vehicle) != 0) {
            return -oa_arg_fail(cmd, usage, "unknown vehicle '%s' (car|ultralight)", v);
        }
        o->vehicle = v;
    } else if (strcmp(a, "--strategy") == 0 || strcmp(a, "--window") == 0 || strcmp(a, "--limit") == 0 ||
               strcmp(a, "--gain") == 0 || strcmp(a, "--lambda") == 0 || strcmp(a, "--process-noise") == 0 || strcmp(a, "--jump-sigmas") == 0 || strcmp(a, "--gyro-deadband") == 0 || strcmp(a, "--grade") == 0 || strcmp(a, "--gate") == 0 || strcmp(a, "--gps-speed-max") == 0 || strcmp(a, "--gps-accel-max") == 0 || strcmp(a, "--latency-est") == 0 || strcmp(a, "--asf-est") == 0 || strcmp(a, "--asf") == 0 || strcmp(a, "--sigma-noise") == 0 || strcmp(a, "--outage") == 0) {
        if ((v = oa_arg_value(argc, argv, i, cmd, usage)) == NULL) {
            return -1;
        }
        if (strcmp(a, "--strategy") == 0) {
            static const char *const names[] = {"window", "open-loop", "limit", "limit-nudge", "limit-relearn",
                                                "rls"};
            int ok = 0;
            for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
                ok |= strcmp(v, names[k]) == 0;
            }
            if (!ok) {
                return -oa_arg_fail(cmd, usage, "unknown strategy '%s' (one of %s)", v, oa_run_strategies);
            }
            o->strategy = v;
        } else if (strcmp(a, "--sigma-noise") == 0) {
            if (oa_arg_double(v, &o->sigma_noise_mps2) != 0 || o->sigma_noise_mps2 <= 0.0 || o->sigma_noise_mps2 > 10.0) {
                return -oa_arg_fail(cmd, usage, "--sigma-noise wants m/s^2 in (0, 10], not '%s'", v);
            }
        } else if (strcmp(a, "--latency-est") == 0) {
            if (strcmp(v, "report") != 0 && strcmp(v, "use") != 0) {
                return -oa_arg_fail(cmd, usage, "--latency-est wants report|use, not '%s'", v);
            }
            o->latency_est = strcmp(v, "use") == 0 ? OA_LATENCY_EST_USE : OA_LATENCY_EST_REPORT;
        } else if (strcmp(a, "--gps-speed-max") == 0) {
            if (oa_arg_double(v, &o->gps_speed_max_mps) != 0 || o->gps_speed_max_mps < 1.0 ||
                o->gps_speed_max_mps > 1000.0) {
                return -oa_arg_fail(cmd, usage, "--gps-speed-max wants m/s 1..1000, not '%s'", v);
            }
        } else if (strcmp(a, "--gps-accel-max") == 0) {
            if (oa_arg_double(v, &o->gps_accel_max_mps2) != 0 || o->gps_accel_max_mps2 < 1.0 ||
                o->gps_accel_max_mps2 > 1000.0) {
                return -oa_arg_fail(cmd, usage, "--gps-accel-max wants m/s^2 1..1000, not '%s'", v);
            }
        } else if (strcmp(a, "--asf") == 0) {
            /* the scale factor the core assumes (Table 4.1 sweep), m/s^2 per volt */
            if (oa_arg_double(v, &o->asf) != 0 || o->asf < 3.0 || o->asf > 5.0) {
                return -oa_arg_fail(cmd, usage, "--asf wants m/s^2 per volt 3..5, not '%s'", v);
            }
            o->have_asf = 1;
        } else if (strcmp(a, "--asf-est") == 0) {
            if (strcmp(v, "report") != 0 && strcmp(v, "use") != 0) {
                return -oa_arg_fail(cmd, usage, "--asf-est wants report|use, not '%s'", v);
            }
            o->asf_est = strcmp(v, "use") == 0 ? OA_ASF_EST_USE : OA_ASF_EST_REPORT;
        } else if (strcmp(a, "--gate") == 0) {
            if (oa_arg_double(v, &o->gate_sigmas) != 0 || o->gate_sigmas < 1.0 || o->gate_sigmas > 20.0) {
                return -oa_arg_fail(cmd, usage, "--gate wants sigmas 1..20, not '%s'", v);
            }
        } else if (strcmp(a, "--grade") == 0) {
            if (strcmp(v, "off") != 0 && strcmp(v, "auto") != 0 && strcmp(v, "up") != 0 && strcmp(v, "alt") != 0) {
                return -oa_arg_fail(cmd, usage, "--grade wants off|auto|up|alt, not '%s'", v);
            }
            o->grade = v;
        } else if (strcmp(a, "--window") == 0) {
            if (oa_arg_double(v, &o->window_s) != 0 || o->window_s < 1.0 || o->window_s > 60.0) {
                return -oa_arg_fail(cmd, usage, "--window wants seconds 1..60, not '%s'", v);
            }
            o->have_window = 1;
        } else if (strcmp(a, "--limit") == 0) {
            if (oa_arg_double(v, &o->limit_mps) != 0 || o->limit_mps <= 0.0 || o->limit_mps > 100.0) {
                return -oa_arg_fail(cmd, usage, "--limit wants m/s in (0, 100], not '%s'", v);
            }
            o->have_limit = 1;
        } else if (strcmp(a, "--gain") == 0) {
            if (oa_arg_double(v, &o->gain) != 0 || o->gain < 0.0 || o->gain > 1.0) {
                return -oa_arg_fail(cmd, usage, "--gain wants a number in [0, 1], not '%s'", v);
            }
            o->have_gain = 1;
        } else if (strcmp(a, "--gyro-deadband") == 0) {
            if (oa_arg_double(v, &o->gyro_deadband_dps) != 0 || o->gyro_deadband_dps < 0.0 || o->gyro_deadband_dps > 10.0) {
                return -oa_arg_fail(cmd, usage, "--gyro-deadband wants deg/s 0..10, not '%s'", v);
            }
        } else if (strcmp(a, "--process-noise") == 0) {
            /* the RLS as a Kalman filter: sample noise m/s^2, optionally :bias walk m/s^2/sqrt(s) */
            int have_walk = 0;
            if (oa_arg_pair(v, &o->process_noise_mps2, &o->bias_walk_mps2, &have_walk) != 0 ||
                o->process_noise_mps2 < 0.0 || o->process_noise_mps2 > 8.0 || o->bias_walk_mps2 < 0.0 ||
                o->bias_walk_mps2 > 8.0) {
                return -oa_arg_fail(cmd, usage, "--process-noise wants MPS2[:WALK], each 0..8, not '%s'", v);
            }
        } else if (strcmp(a, "--jump-sigmas") == 0) {
            if (oa_arg_double(v, &o->jump_sigmas) != 0 || o->jump_sigmas < 1.0 || o->jump_sigmas > 20.0) {
                return -oa_arg_fail(cmd, usage, "--jump-sigmas wants sigmas 1..20, not '%s'", v);
            }
        } else if (strcmp(a, "--lambda") == 0) {
            if (oa_arg_double(v, &o->lambda) != 0 || o->lambda <= 0.5 || o->lambda > 1.0) {
                return -oa_arg_fail(cmd, usage, "--lambda wants a forgetting factor in (0.5, 1], not '%s'", v);
            }
            o->have_lambda = 1;
        } else if (strcmp(a, "--outage") == 0) {
            double from, to;
            if (o->n_outages >= OA_RUN_MAX_OUTAGES) {
                return -oa_arg_fail(cmd, usage, "at most %d --outage intervals", OA_RUN_MAX_OUTAGES);
            }
            if (oa_arg_interval(v, &from, &to) != 0) {
                return -oa_arg_fail(cmd, usage, "--outage wants FROM:TO seconds with FROM < TO, not '%s'", v);
            }
            o->outages[o->n_outages].from_us = (uint64_t)(from * 1e6 + 0.5);
            o->outages[o->n_outages].to_us = (uint64_t)(to * 1e6 + 0.5);
            o->n_outages++;
        }
    } else {
        return 0;
    }
    return 1;
}

/* The core's options, shared by replay's and score's --help (one line each). */
const oa_opt_t oa_run_opts_help[] = {
    {"--vehicle", "car|ultralight", "the vehicle filter's tuning (default car; excludes --strategy)", NULL},
    {"--strategy", "S", "the thesis' estimator: window|open-loop|limit|limit-nudge|limit-relearn|rls", NULL},
    {"--window", "S", "the LS window, seconds 1..60", NULL},
    {"--window-slide", NULL, "solve every epoch over the last window, not every window", NULL},
    {"--bias-rate", NULL, "the three-state [V0, b, bdot] model (thesis 3.1.4, window strategies)", NULL},
    {"--limit", "MPS", "the limit strategies' speed limit, m/s in (0, 100]", NULL},
    {"--gain", "K", "the nudge gain, 0..1", NULL},
    {"--lambda", "L", "the RLS forgetting factor, (0.5, 1]", NULL},
    {"--process-noise", "MPS2[:WALK]", "the RLS as a Kalman filter: sample noise and bias walk, each 0..8", NULL},
    {"--jump-sigmas", "K", "a GPS speed this many sigmas off is a jump, 1..20", NULL},
    {"--grade", "off|auto|up|alt", "road grade from GPS taken out of the acceleration (default off)", NULL},
    {"--gate", "K", "reject a GPS speed this many sigmas off, 1..20", NULL},
    {"--gps-speed-max", "MPS", "reject GPS speeds above this, m/s 1..1000", NULL},
    {"--gps-accel-max", "MPS2", "reject GPS speed steps above this, m/s^2 1..1000", NULL},
    {"--sigma-noise", "MPS2", "the accelerometer noise the core assumes, m/s^2 (0, 10]", NULL},
    {"--gyro", NULL, "use the log's gyro records (pitch states)", NULL},
    {"--gyro-deadband", "DPS", "gyro deadband, deg/s 0..10", NULL},
    {"--close-on-velocity", NULL, "close a window on the GPS velocity, not only its speed", NULL},
    {"--zupt", NULL, "zero-velocity updates while standing", NULL},
    {"--latency-est", "report|use", "estimate the GPS latency, and report or use it", NULL},
    {"--asf", "ASF", "the scale factor the core assumes, m/s^2 per volt 3..5", NULL},
    {"--asf-est", "report|use", "estimate the scale factor, and report or use it", NULL},
    {"--dead-reckon", NULL, "while GPS is out, the dead-reckoned position as $INGGA/$INGST", NULL},
    {"--outage", "FROM:TO", "withhold GPS from FROM to TO seconds (repeatable)", NULL},
    {"--lenient", NULL, "skip bad log lines (counted) instead of stopping at the first", NULL},
    {NULL, NULL, NULL, NULL},
};
