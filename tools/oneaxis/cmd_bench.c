/*
 * cmd_bench.c - `oneaxis bench [--json] [--quick]`: speed and memory of the core, each figure
 * printed with how it was measured (docs/performance.md).
 *
 * The measuring is done by tools/bench/bench.py (it builds the cortex-m3/m0 trees, runs
 * QEMU, valgrind and gpsdecode); this command finds it in the source tree this binary was
 * built from (or $ONEAXIS_SOURCE_DIR) and runs it with lib_py's interpreter, passing its own
 * path so the quick mode can use this very build.
 *
 * One internal mode is implemented here because it must run the firmware's own code:
 *   oneaxis bench --parse-stdin
 * reads all of stdin, feeds it byte by byte through oa_line (line reader) and oa_nmea
 * (parsers), the firmware's NMEA input path, and prints one line:
 *   parse-stdin bytes=<n> lines=<n> parsed=<n> ignored=<n> rejected=<n> ns=<CPU time of the loop>
 * (the bench feeds the same bytes to gpsdecode and times both processes).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "lib_args.h"
#include "lib_py.h"
#include "oa_line.h"
#include "oa_input.h"
#include "oa_nmea.h"

const oa_opt_t oa_opts_bench[] = {
    {"--json", NULL, "the measurements as JSON", NULL},
    {"--quick", NULL, "shorter runs (less precise)", NULL},
    {"--help", NULL, "this help", NULL},
    {NULL, NULL, NULL, NULL},
};

int oa_cmd_bench(int argc, char **argv);

static const char usage[] = "oneaxis bench [--json] [--quick]";

#define STDIN_MAX (256u << 20)

static int parse_stdin(void)
{
    size_t cap = 1u << 20, len = 0;
    unsigned char *data = malloc(cap);
    if (data == NULL) {
        fprintf(stderr, "oneaxis bench: out of memory\n");
        return 1;
    }
    for (;;) {
        if (len == cap) {
            if (cap >= STDIN_MAX) {
                fprintf(stderr, "oneaxis bench: stdin larger than %u bytes\n", STDIN_MAX);
                free(data);
                return 1;
            }
            unsigned char *bigger = realloc(data, cap * 2u);
            if (bigger == NULL) {
                fprintf(stderr, "oneaxis bench: out of memory\n");
                free(data);
                return 1;
            }
            data = bigger;
            cap *= 2u;
        }
        size_t got = fread(data + len, 1, cap - len, stdin);
        len += got;
        if (got == 0) {
            break;
        }
    }
    if (ferror(stdin)) {
        fprintf(stderr, "oneaxis bench: reading stdin: %s\n", strerror(errno));
        free(data);
        return 1;
    }
    static char line_buf[OA_NMEA_LINE_MAX + 1];
    oa_line_t reader;
    oa_nmea_t parser;
    /* reader and parser as the core sets them up (oa_input); no alignment in this figure */
    const oa_input_t chain = {&reader, line_buf, sizeof line_buf, &parser, NULL};
    if (oa_input_init(&chain, NULL, NULL, NULL, 0) != OA_OK) {
        fprintf(stderr, "oneaxis bench: init failed\n");
        free(data);
        return 1;
    }
    unsigned long lines = 0, parsed = 0, ignored = 0, rejected = 0;
    struct timespec t0, t1;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t0);
    for (size_t i = 0; i < len; i++) {
        if (oa_line_feed(&reader, data[i]) == OA_LINE_SENTENCE) {
            size_t slen = 0;
            const char *s = oa_line_sentence(&reader, &slen);
            oa_nmea_sentence_t out;
            lines++;
            if (oa_nmea_parse(&parser, s, slen, &out) == OA_OK) {
                parsed++;
            } else if (oa_nmea_last_reject(&parser, NULL) == OA_NMEA_REJ_UNSUPPORTED) {
                ignored++;
            } else {
                rejected++;
            }
        }
    }
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t1);
    long long ns = (long long)(t1.tv_sec - t0.tv_sec) * 1000000000LL + (t1.tv_nsec - t0.tv_nsec);
    printf("parse-stdin bytes=%zu lines=%lu parsed=%lu ignored=%lu rejected=%lu ns=%lld\n", len, lines, parsed,
           ignored, rejected, ns);
    free(data);
    return 0;
}

int oa_cmd_bench(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--parse-stdin") == 0) {
            return parse_stdin();
        }
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            oa_args_help(stdout, usage, oa_opts_bench);
            return 0;
        }
        if (strcmp(argv[i], "--json") != 0 && strcmp(argv[i], "--quick") != 0) {
            fprintf(stderr, "oneaxis bench: unknown option '%s'\nusage: %s\n", argv[i], usage);
            return 2;
        }
    }
    char src[4096], script[4200], self[4096];
    if (oa_source_dir(src, sizeof src) != 0) {
        fprintf(stderr, "oneaxis bench: cannot tell the source tree; set ONEAXIS_SOURCE_DIR\n");
        return 1;
    }
    snprintf(script, sizeof script, "%s/tools/bench/bench.py", src);
    if (access(script, R_OK) != 0) {
        fprintf(stderr, "oneaxis bench: %s: %s\n", script, strerror(errno));
        return 1;
    }
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1u);
    if (n <= 0) {
        fprintf(stderr, "oneaxis bench: cannot find this program's path: %s\n", strerror(errno));
        return 1;
    }
    self[n] = '\0';
    char *args[16];
    int k = 0;
    args[k++] = (char *)oa_python;
    args[k++] = script;
    args[k++] = "--source";
    args[k++] = src;
    args[k++] = "--oneaxis";
    args[k++] = self;
    for (int i = 1; i < argc && k < 15; i++) {
        args[k++] = argv[i];
    }
    args[k] = NULL;
    fflush(stdout);
    execv(args[0], args);
    fprintf(stderr, "oneaxis bench: cannot run %s: %s\n", args[0], strerror(errno));
    return 1;
}
