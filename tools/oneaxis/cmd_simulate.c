/*
 * cmd_simulate.c - `oneaxis simulate`: a drive with known truth, in the log format.
 */
#include <stdio.h>
#include <string.h>

#include "lib_args.h"
#include "lib_fault.h"
#include "lib_sim.h"

int oa_cmd_simulate(int argc, char **argv);

static const char usage[] =
    "oneaxis simulate --scenario NAME [OPTIONS] -o FILE   (oneaxis simulate --help: one line per option)";

static int sim_write(void *opt, FILE *f)
{
    return oa_sim_write(opt, f);
}

const oa_opt_t oa_opts_simulate[] = {
    {"--scenario", "NAME", "car-level|car-tilt|car-highway|car-hilly|ultralight (required)", NULL},
    {"-o", "FILE", "the log to write (also --output; '-' is standard output)", NULL},
    {"--seconds", "S", "the drive's length, 1..86400", NULL},
    {"--skip", "S", "start this far into the scenario, 0..86400", NULL},
    {"--seed", "N", "the noise seed (default 1)", NULL},
    {"--outage", "FROM:TO", "a GPS outage from FROM to TO seconds (repeatable)", NULL},
    {"--no-truth", NULL, "leave out the T (truth) records", NULL},
    {"--gyro", NULL, "write G (gyro) records", NULL},
    {"--pps", NULL, "write P (PPS) records", NULL},
    {"--spikes", "N", "a speed spike every N-th fix, 2..3600", NULL},
    {"--bias-wander", "SIGMA[:TAU]", "a Gauss-Markov bias wander, SIGMA m/s^2 0..2, TAU s", NULL},
    {"--asf-true", "X", "the sensor's true scale factor, m/s^2 per volt 3..5", NULL},
    {"--start-utc", "HH:MM:SS", "the first fix's UTC time", NULL},
    {"--gyro-noise", "DPS", "gyro noise, deg/s 0..10", NULL},
    {"--gyro-bias", "DPS", "gyro bias, deg/s -10..10", NULL},
    {"--fault", "KIND[:AT[:SECONDS]]", "inject a fault (oneaxis fault --list; repeatable)", NULL},
    {"--help", NULL, "this help", NULL},
    {NULL, NULL, NULL, NULL},
};

int oa_cmd_simulate(int argc, char **argv)
{
    const char *scenario = NULL, *outfile = NULL;
    double seconds = 0.0, skip = 0.0;
    uint64_t seed = 1;
    oa_fault_t faults[16];
    int n_faults = 0;
    int have_seed = 0, no_truth = 0, gyro = 0, pps = 0, spike_every = 0, have_wander = 0;
    double wander_mps2 = 0.0, wander_tau_s = 0.0, asf_true = 0.0, gyro_noise = -1.0, gyro_bias = 0.0;
    oa_sim_interval_t outages[OA_SIM_MAX_OUTAGES];
    int n_outages = 0;
    double start_utc_s = -1.0; /* -1: the simulator's default (03:20:00) */
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            oa_args_help(stdout, usage, oa_opts_simulate);
            return 0;
        } else if (strcmp(a, "--scenario") == 0) {
            if ((scenario = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
            if ((outfile = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
        } else if (strcmp(a, "--seconds") == 0) {
            if ((v = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
            if (oa_arg_double(v, &seconds) != 0 || seconds < 1.0 || seconds > 86400.0) {
                return oa_arg_fail("simulate", usage, "--seconds wants a number of seconds 1..86400, not '%s'", v);
            }
        } else if (strcmp(a, "--skip") == 0) {
            if ((v = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
            if (oa_arg_double(v, &skip) != 0 || skip < 0.0 || skip > 86400.0) {
                return oa_arg_fail("simulate", usage, "--skip wants seconds 0..86400, not '%s'", v);
            }
        } else if (strcmp(a, "--seed") == 0) {
            if ((v = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
            if (oa_arg_u64(v, &seed) != 0) {
                return oa_arg_fail("simulate", usage, "--seed wants an unsigned integer, not '%s'", v);
            }
            have_seed = 1;
        } else if (strcmp(a, "--outage") == 0) {
            if ((v = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
            if (n_outages >= OA_SIM_MAX_OUTAGES) {
                return oa_arg_fail("simulate", usage, "at most %d --outage intervals", OA_SIM_MAX_OUTAGES);
            }
            if (oa_arg_interval(v, &outages[n_outages].from_s, &outages[n_outages].to_s) != 0) {
                return oa_arg_fail("simulate", usage, "--outage wants FROM:TO seconds with FROM < TO, not '%s'", v);
            }
            n_outages++;
        } else if (strcmp(a, "--no-truth") == 0) {
            no_truth = 1;
        } else if (strcmp(a, "--gyro") == 0) {
            gyro = 1;
        } else if (strcmp(a, "--pps") == 0) {
            pps = 1;
        } else if (strcmp(a, "--spikes") == 0) {
            uint64_t every = 0;
            if ((v = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
            if (oa_arg_u64(v, &every) != 0 || every < 2 || every > 3600) {
                return oa_arg_fail("simulate", usage, "--spikes wants every N-th fix, 2..3600, not '%s'", v);
            }
            spike_every = (int)every;
        } else if (strcmp(a, "--bias-wander") == 0) {
            /* SIGMA m/s^2, optionally :TAU s; 0 leaves only the bias steps (thesis 4.4) */
            if ((v = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
            int have_tau = 0;
            if (oa_arg_pair(v, &wander_mps2, &wander_tau_s, &have_tau) != 0 || wander_mps2 < 0.0 || wander_mps2 > 2.0) {
                return oa_arg_fail("simulate", usage, "--bias-wander wants SIGMA[:TAU], SIGMA m/s^2 0..2, not '%s'", v);
            }
            if (have_tau && (wander_tau_s < 0.5 || wander_tau_s > 86400.0)) {
                return oa_arg_fail("simulate", usage, "--bias-wander wants TAU seconds 0.5..86400, not '%s'", v);
            }
            have_wander = 1;
        } else if (strcmp(a, "--gyro-noise") == 0 || strcmp(a, "--gyro-bias") == 0) {
            const int is_noise = strcmp(a, "--gyro-noise") == 0;
            double dps;
            if ((v = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
            if (oa_arg_double(v, &dps) != 0 || dps < (is_noise ? 0.0 : -10.0) || dps > 10.0) {
                return oa_arg_fail("simulate", usage, "%s wants deg/s %s..10, not '%s'", a, is_noise ? "0" : "-10", v);
            }
            *(is_noise ? &gyro_noise : &gyro_bias) = dps;
        } else if (strcmp(a, "--asf-true") == 0) {
            if ((v = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
            if (oa_arg_double(v, &asf_true) != 0 || asf_true < 3.0 || asf_true > 5.0) {
                return oa_arg_fail("simulate", usage, "--asf-true wants m/s^2 per volt 3..5, not '%s'", v);
            }
        } else if (strcmp(a, "--start-utc") == 0) {
            /* the receiver's UTC at the drive's start: a drive can be made to cross midnight */
            unsigned hh, mm, ss;
            char tail;
            if ((v = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
            if (sscanf(v, "%2u:%2u:%2u%c", &hh, &mm, &ss, &tail) != 3 || hh > 23 || mm > 59 || ss > 59) {
                return oa_arg_fail("simulate", usage, "--start-utc wants HH:MM:SS (00:00:00..23:59:59), not '%s'", v);
            }
            start_utc_s = hh * 3600.0 + mm * 60.0 + ss;
        } else if (strcmp(a, "--fault") == 0) { /* lib_fault.h, docs/reliability.md */
            if ((v = oa_arg_value(argc, argv, &i, "simulate", usage)) == NULL) {
                return 2;
            }
            if (n_faults >= 16 || oa_fault_parse(v, &faults[n_faults]) != 0) {
                return oa_arg_fail("simulate", usage, "--fault wants KIND[:AT[:SECONDS]] (oneaxis fault --list), at most 16, not '%s'", v);
            }
            n_faults++;
        } else {
            return oa_arg_fail("simulate", usage, "unknown option '%s'", a);
        }
    }
    if (scenario == NULL) {
        return oa_arg_fail("simulate", usage, "--scenario is required");
    }
    if (outfile == NULL) {
        return oa_arg_fail("simulate", usage, "-o FILE is required ('-' for standard output)");
    }
    oa_sim_options_t opt;
    if (oa_sim_default_options(&opt, scenario) != 0) {
        return oa_arg_fail("simulate", usage, "unknown scenario '%s'", scenario);
    }
    if (seconds > 0.0) {
        opt.seconds = seconds;
    }
    if (have_seed) {
        opt.seed = seed;
    }
    opt.write_truth = !no_truth;
    opt.write_gyro = gyro;
    opt.write_pps = pps;
    opt.gps_spike_every = spike_every;
    opt.skip_s = skip;
    if (start_utc_s >= 0.0) {
        opt.start_utc_s = start_utc_s;
    }
    if (have_wander) {
        opt.bias_wander_mps2 = wander_mps2;
        if (wander_tau_s > 0.0) {
            opt.bias_wander_tau_s = wander_tau_s;
        }
    }
    if (gyro_noise >= 0.0) {
        opt.gyro_noise_dps = gyro_noise;
    }
    opt.gyro_bias_dps = gyro_bias;
    if (asf_true > 0.0) {
        opt.asf_true = asf_true;
    }
    memcpy(opt.outages, outages, sizeof outages);
    opt.n_outages = n_outages;
    FILE *out = strcmp(outfile, "-") == 0 ? stdout : fopen(outfile, "w");
    if (out == NULL) {
        perror(outfile);
        return 1;
    }
    int rc = n_faults > 0 ? oa_fault_filter(sim_write, &opt, faults, n_faults, opt.seed, out) : oa_sim_write(&opt, out);
    if (out != stdout && fclose(out) != 0) {
        rc = -1;
    }
    if (rc != 0) {
        fprintf(stderr, "oneaxis simulate: %s: write error\n", outfile);
        return 1;
    }
    return 0;
}
