/*
 * oneaxis - the host command: simulate drives, replay logs through the firmware core,
 * reproduce the thesis' tables, inspect NMEA, benchmark, and run live on a Linux board.
 */
#include <stdio.h>
#include <string.h>

#include "lib_args.h"
#include "lib_opts.h"

typedef int (*oa_cmd_fn)(int argc, char **argv);

struct oa_cmd {
    const char *name;
    oa_cmd_fn fn;
    const char *summary;
    const oa_opt_t *opts; /* its options (--help, and the --opt=value check), or NULL */
    const oa_optdef_t *defs; /* or its option table (lib_opts.h: replay, score, run) */
};

/* Each sub-command lives in cmd_<name>.c (all of them built, listed here). */
#define OA_CMD_DECL(name) int oa_cmd_##name(int argc, char **argv);
OA_CMD_DECL(simulate)
extern const oa_opt_t oa_opts_simulate[];
OA_CMD_DECL(replay)
extern const oa_optdef_t oa_opts_replay[];
OA_CMD_DECL(tables)
extern const oa_opt_t oa_opts_tables[];
OA_CMD_DECL(nmea)
extern const oa_opt_t oa_opts_nmea[];
OA_CMD_DECL(import)
extern const oa_opt_t oa_opts_import[];
OA_CMD_DECL(score)
extern const oa_optdef_t oa_opts_score[];
OA_CMD_DECL(bench)
extern const oa_opt_t oa_opts_bench[];
OA_CMD_DECL(run)
extern const oa_optdef_t oa_opts_run[];
OA_CMD_DECL(fault)
extern const oa_opt_t oa_opts_fault[];

static int cmd_version(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    printf("oneaxis %s\n", ONEAXIS_VERSION);
    return 0;
}

static const struct oa_cmd commands[] = {
    {"simulate", oa_cmd_simulate, "make a drive with known truth: --scenario NAME [--seconds S] [--seed N] -o FILE", oa_opts_simulate, NULL},
    {"replay", oa_cmd_replay, "replay a log through the firmware core: FILE [--strategy S] [--json] ...", NULL, oa_opts_replay},
    {"tables", oa_cmd_tables, "reproduce the thesis' tables beside its own figures", oa_opts_tables, NULL},
    {"nmea", oa_cmd_nmea, "show what the firmware makes of an NMEA file: FILE [--json]", oa_opts_nmea, NULL},
    {"score", oa_cmd_score, "the real-drive scorecard: GPS withheld over outage sets, against the reference speed", NULL, oa_opts_score},
    {"import", oa_cmd_import, "convert logger output into the replay log format", oa_opts_import, NULL},
    {"bench", oa_cmd_bench, "measure speed and memory, printed with how they were measured", oa_opts_bench, NULL},
    {"run", oa_cmd_run, "run the core live on a Linux board: --uart DEV --adc IIO_PATH [--can IFACE] ...", NULL, oa_opts_run},
    {"fault", oa_cmd_fault, "inject faults into a log: --kind KIND[:AT[:SECONDS]] ... IN OUT", oa_opts_fault, NULL},
    {"version", cmd_version, "print the version", NULL, NULL},
};

static void usage(FILE *out)
{
    fprintf(out, "usage: oneaxis COMMAND [OPTIONS]   (oneaxis COMMAND --help for its options)\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        fprintf(out, "  %-9s %s\n", commands[i].name, commands[i].summary);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        return cmd_version(argc - 1, argv + 1);
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        if (strcmp(argv[1], commands[i].name) == 0) {
            int n = argc - 1;
            char **args = argv + 1;
            if (oa_args_normalize(commands[i].name, commands[i].opts, commands[i].defs, &n, &args) != 0) {
                return 2;
            }
            return commands[i].fn(n, args);
        }
    }
    fprintf(stderr, "oneaxis: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
