/*
 * cmd_fault.c - `oneaxis fault`: write a copy of a log with faults injected (lib_fault.c).
 */
#include <stdio.h>
#include <string.h>

#include "lib_args.h"
#include "lib_fault.h"

const oa_opt_t oa_opts_fault[] = {
    {"--kind", "KIND[:AT[:SECONDS]]", "the fault, at AT s for SECONDS (repeatable; --list for the kinds)", NULL},
    {"--at", "S", "the default AT for the --kind without one", NULL},
    {"--seconds", "S", "the default SECONDS for the --kind without one", NULL},
    {"--seed", "N", "the seed for the random faults", NULL},
    {"--list", NULL, "list the kinds with their defaults", NULL},
    {"--help", NULL, "this help", NULL},
    {NULL, NULL, NULL, NULL},
};

int oa_cmd_fault(int argc, char **argv);

#define FAULT_MAX_KINDS 16

static const char usage[] =
    "oneaxis fault --kind KIND[:AT[:SECONDS]] [--kind ...] [--at S] [--seconds S] [--seed N] IN OUT\n"
    "       oneaxis fault --list\n"
    "  KIND: outage fix-lost corrupt drop-lf overrun adc-gap adc-dup adc-rail spike time-back\n"
    "        midnight receiver-reset   (IN/OUT '-' for standard input/output)";

int oa_cmd_fault(int argc, char **argv)
{
    oa_fault_t faults[FAULT_MAX_KINDS];
    int n_faults = 0;
    double at_s = -1.0, seconds = -1.0;
    uint64_t seed = 1;
    const char *files[2] = {NULL, NULL};
    int n_files = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            oa_args_help(stdout, usage, oa_opts_fault);
            return 0;
        } else if (strcmp(a, "--list") == 0) {
            for (int k = 0; k < OA_FAULT_KIND_COUNT; k++) {
                oa_fault_t f = {(oa_fault_kind_t)k, -1.0, -1.0};
                oa_fault_resolve(&f, 400.0);
                printf("%-15s at %g s, %g s (defaults for a 400 s log)\n", oa_fault_kind_name(f.kind), f.at_s,
                       f.seconds);
            }
            return 0;
        } else if (strcmp(a, "--kind") == 0) {
            if ((v = oa_arg_value(argc, argv, &i, "fault", usage)) == NULL) {
                return 2;
            }
            if (n_faults >= FAULT_MAX_KINDS) {
                return oa_arg_fail("fault", usage, "at most %d --kind", FAULT_MAX_KINDS);
            }
            if (oa_fault_parse(v, &faults[n_faults]) != 0) {
                return oa_arg_fail("fault", usage, "--kind wants KIND[:AT[:SECONDS]] with a known KIND, not '%s'", v);
            }
            n_faults++;
        } else if (strcmp(a, "--at") == 0 || strcmp(a, "--seconds") == 0) {
            if ((v = oa_arg_value(argc, argv, &i, "fault", usage)) == NULL) {
                return 2;
            }
            double x;
            if (oa_arg_double(v, &x) != 0 || x < 0.0 || (a[2] == 's' && x <= 0.0)) {
                return oa_arg_fail("fault", usage, "%s wants a number of seconds%s, not '%s'", a,
                                   a[2] == 's' ? " > 0" : " >= 0", v);
            }
            *(a[2] == 'a' ? &at_s : &seconds) = x;
        } else if (strcmp(a, "--seed") == 0) {
            if ((v = oa_arg_value(argc, argv, &i, "fault", usage)) == NULL) {
                return 2;
            }
            if (oa_arg_u64(v, &seed) != 0) {
                return oa_arg_fail("fault", usage, "--seed wants an unsigned integer, not '%s'", v);
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            return oa_arg_fail("fault", usage, "unknown option '%s'", a);
        } else {
            if (n_files >= 2) {
                return oa_arg_fail("fault", usage, "one IN and one OUT file, not '%s' as well", a);
            }
            files[n_files++] = a;
        }
    }
    if (n_faults == 0) {
        return oa_arg_fail("fault", usage, "--kind is required");
    }
    if (n_files != 2) {
        return oa_arg_fail("fault", usage, "IN and OUT are required");
    }
    /* --at / --seconds apply to every --kind that did not give its own */
    for (int k = 0; k < n_faults; k++) {
        if (faults[k].at_s < 0.0) {
            faults[k].at_s = at_s;
        }
        if (faults[k].seconds < 0.0) {
            faults[k].seconds = seconds;
        }
    }
    FILE *in = strcmp(files[0], "-") == 0 ? stdin : fopen(files[0], "r");
    if (in == NULL) {
        perror(files[0]);
        return 1;
    }
    oa_fault_log_t *log = oa_fault_log_read(in, files[0]);
    if (in != stdin) {
        fclose(in);
    }
    if (log == NULL) {
        return 1;
    }
    oa_fault_stats_t stats;
    memset(&stats, 0, sizeof stats);
    const double log_s = oa_fault_log_seconds(log);
    for (int k = 0; k < n_faults; k++) {
        oa_fault_resolve(&faults[k], log_s);
        oa_fault_apply(log, &faults[k], seed + (uint64_t)k, &stats);
        fprintf(stderr, "fault: %s at %g s for %g s\n", oa_fault_kind_name(faults[k].kind), faults[k].at_s,
                faults[k].seconds);
    }
    FILE *out = strcmp(files[1], "-") == 0 ? stdout : fopen(files[1], "w");
    if (out == NULL) {
        perror(files[1]);
        oa_fault_log_free(log);
        return 1;
    }
    int rc = oa_fault_log_write(log, out, &stats);
    if (out != stdout && fclose(out) != 0) {
        rc = -1;
    }
    oa_fault_log_free(log);
    if (rc != 0) {
        fprintf(stderr, "oneaxis fault: %s: write error\n", files[1]);
        return 1;
    }
    fprintf(stderr,
            "fault: records_out=%llu nmea_dropped=%llu nmea_rewritten=%llu uart_bytes_hit=%llu adc_dropped=%llu "
            "adc_duplicated=%llu adc_railed=%llu\n",
            (unsigned long long)stats.records_out, (unsigned long long)stats.nmea_dropped,
            (unsigned long long)stats.nmea_rewritten, (unsigned long long)stats.uart_bytes_hit,
            (unsigned long long)stats.adc_dropped, (unsigned long long)stats.adc_duplicated,
            (unsigned long long)stats.adc_railed);
    return 0;
}
