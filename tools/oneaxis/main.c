/*
 * oneaxis - the host command: simulate drives, replay logs through the firmware core,
 * reproduce the thesis' tables, inspect NMEA, benchmark, and run live on a Linux board.
 */
#include <stdio.h>
#include <string.h>

typedef int (*oa_cmd_fn)(int argc, char **argv);

struct oa_cmd {
    const char *name;
    oa_cmd_fn fn;
    const char *summary;
};

/* Each sub-command lives in cmd_<name>.c (all of them built, listed here). */
#define OA_CMD_DECL(name) int oa_cmd_##name(int argc, char **argv);
OA_CMD_DECL(simulate)
OA_CMD_DECL(replay)
OA_CMD_DECL(tables)
OA_CMD_DECL(nmea)
OA_CMD_DECL(import)
OA_CMD_DECL(score)
OA_CMD_DECL(bench)
OA_CMD_DECL(run)
OA_CMD_DECL(fault)

static int cmd_version(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    printf("oneaxis %s\n", ONEAXIS_VERSION);
    return 0;
}

static const struct oa_cmd commands[] = {
    {"simulate", oa_cmd_simulate, "make a drive with known truth: --scenario NAME [--seconds S] [--seed N] -o FILE"},
    {"replay", oa_cmd_replay, "replay a log through the firmware core: FILE [--strategy S] [--json] ..."},
    {"tables", oa_cmd_tables, "reproduce the thesis' tables beside its own figures"},
    {"nmea", oa_cmd_nmea, "show what the firmware makes of an NMEA file: FILE [--json]"},
    {"score", oa_cmd_score, "the real-drive scorecard: GPS withheld over outage sets, against the reference speed"},
    {"import", oa_cmd_import, "convert logger output into the replay log format"},
    {"bench", oa_cmd_bench, "measure speed and memory, printed with how they were measured"},
    {"run", oa_cmd_run, "run the core live on a Linux board: --uart DEV --adc IIO_PATH [--can IFACE] ..."},
    {"fault", oa_cmd_fault, "inject faults into a log: --kind KIND[:AT[:SECONDS]] ... IN OUT"},
    {"version", cmd_version, "print the version"},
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
            return commands[i].fn(argc - 1, argv + 1);
        }
    }
    fprintf(stderr, "oneaxis: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
