/* lib_args.c - option parsing helpers for the oneaxis sub-commands. */
#define _POSIX_C_SOURCE 200809L
#include "lib_args.h"
#include "lib_opts.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>
#include <string.h>

int oa_arg_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !isfinite(v)) {
        return -1;
    }
    *out = v;
    return 0;
}

int oa_arg_u64(const char *s, uint64_t *out)
{
    char *end;
    if (*s < '0' || *s > '9') {
        return -1;
    }
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    if (*end != '\0' || errno != 0) {
        return -1;
    }
    *out = v;
    return 0;
}

int oa_arg_interval(const char *s, double *from_s, double *to_s)
{
    char *end;
    errno = 0;
    double a = strtod(s, &end);
    if (end == s || *end != ':' || errno != 0) {
        return -1;
    }
    if (oa_arg_double(end + 1, to_s) != 0 || !isfinite(a) || a < 0.0 || *to_s <= a) {
        return -1;
    }
    *from_s = a;
    return 0;
}

int oa_arg_pair(const char *s, double *first, double *second, int *have_second)
{
    char *end;
    errno = 0;
    double a = strtod(s, &end);
    if (end == s || errno != 0 || !isfinite(a) || (*end != '\0' && *end != ':')) {
        return -1;
    }
    *have_second = *end == ':';
    if (*have_second && oa_arg_double(end + 1, second) != 0) {
        return -1;
    }
    *first = a;
    return 0;
}

int oa_arg_fail(const char *cmd, const char *usage, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "oneaxis %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\nusage: %s\n", usage);
    return 2;
}

const char *oa_arg_value(int argc, char **argv, int *i, const char *cmd, const char *usage)
{
    if (*i + 1 >= argc) {
        oa_arg_fail(cmd, usage, "option %s needs a value", argv[*i]);
        return NULL;
    }
    (*i)++;
    return argv[*i];
}

static const oa_opt_t *find_opt(const oa_opt_t *opts, const char *name, size_t len)
{
    for (; opts != NULL && (opts->name != NULL || opts->more != NULL); opts++) {
        if (opts->name == NULL) {
            const oa_opt_t *hit = find_opt(opts->more, name, len);
            if (hit != NULL) {
                return hit;
            }
        } else if (strlen(opts->name) == len && strncmp(opts->name, name, len) == 0) {
            return opts;
        }
    }
    return NULL;
}

static void help_lines(FILE *out, const oa_opt_t *opts)
{
    for (; opts != NULL && (opts->name != NULL || opts->more != NULL); opts++) {
        if (opts->name == NULL) {
            help_lines(out, opts->more);
            continue;
        }
        char left[64];
        snprintf(left, sizeof left, "%s%s%s", opts->name, opts->arg ? " " : "", opts->arg ? opts->arg : "");
        if (strlen(left) > 23) {
            fprintf(out, "  %s\n  %-24s %s\n", left, "", opts->help);
        } else {
            fprintf(out, "  %-24s %s\n", left, opts->help);
        }
    }
}

void oa_args_help(FILE *out, const char *usage, const oa_opt_t *opts)
{
    fprintf(out, "usage: %s\n", usage);
    if (opts != NULL) {
        fprintf(out, "\noptions (--opt=value is --opt value; -- ends the options; a FILE of '-' is standard "
                     "input or output):\n");
        help_lines(out, opts);
    }
}

/* the normalized argument vector: kept for the process's life, reachable (no leak report) */
static char **normalized_argv;

int oa_args_normalize(const char *cmd, const oa_opt_t *opts, const oa_optdef_t *defs, int *argc, char ***argv)
{
    int n = *argc;
    char **in = *argv;
    char **out = calloc((size_t)n * 2 + 1, sizeof *out);
    if (out == NULL) {
        fprintf(stderr, "oneaxis %s: out of memory\n", cmd);
        return 2;
    }
    normalized_argv = out;
    int k = 0, ended = 0;
    for (int i = 0; i < n; i++) {
        char *a = in[i];
        if (i == 0) {
            out[k++] = a;
        } else if (ended) {
            if (a[0] == '-' && a[1] != '\0') {
                size_t len = strlen(a) + 3;
                char *p = malloc(len);
                if (p == NULL) {
                    fprintf(stderr, "oneaxis %s: out of memory\n", cmd);
                    return 2;
                }
                snprintf(p, len, "./%s", a);
                a = p;
            }
            out[k++] = a;
        } else if (strcmp(a, "--") == 0) {
            ended = 1;
        } else if (a[0] == '-' && a[1] == '-' && strchr(a, '=') != NULL) {
            char *eq = strchr(a, '=');
            size_t len = (size_t)(eq - a);
            const oa_opt_t *o = find_opt(opts, a, len);
            if ((o != NULL && o->arg == NULL) || (defs != NULL && oa_opts_is_flag(defs, a, len) == 1)) {
                fprintf(stderr, "oneaxis %s: option %.*s takes no value (not '%s')\n", cmd, (int)len, a, a);
                return 2;
            }
            char *name = malloc(len + 1);
            if (name == NULL) {
                fprintf(stderr, "oneaxis %s: out of memory\n", cmd);
                return 2;
            }
            memcpy(name, a, len);
            name[len] = '\0';
            out[k++] = name;
            out[k++] = eq + 1;
        } else {
            out[k++] = a;
        }
    }
    out[k] = NULL;
    *argc = k;
    *argv = out;
    return 0;
}

int oa_is_std(const char *path)
{
    return path != NULL && strcmp(path, "-") == 0;
}

FILE *oa_open(const char *path, const char *mode)
{
    if (oa_is_std(path)) {
        return mode[0] == 'r' ? stdin : stdout;
    }
    return fopen(path, mode);
}

int oa_close(FILE *f)
{
    if (f == stdin) {
        return 0;
    }
    if (f == stdout) {
        return fflush(f);
    }
    return fclose(f);
}

int oa_read_all(const char *path, char **data, size_t *len, const char *cmd)
{
    const char *name = oa_is_std(path) ? "standard input" : path;
    FILE *f = oa_open(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "oneaxis %s: %s: %s\n", cmd, path, strerror(errno));
        return -1;
    }
    char *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n + 65537 > cap) {
            cap = cap * 2 + 65537;
            char *p = realloc(buf, cap);
            if (p == NULL) {
                fprintf(stderr, "oneaxis %s: %s: out of memory\n", cmd, name);
                free(buf);
                oa_close(f);
                return -1;
            }
            buf = p;
        }
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) {
            break;
        }
    }
    if (ferror(f)) {
        fprintf(stderr, "oneaxis %s: %s: cannot read (%s)\n", cmd, name, strerror(errno));
        free(buf);
        oa_close(f);
        return -1;
    }
    oa_close(f);
    buf[n] = '\0';
    *data = buf;
    *len = n;
    return 0;
}

static int progress_state; /* 0: not started, 1: on a terminal, -1: off */
static int progress_shown;
static double progress_t0, progress_after_s;

static double mono_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec / 1e9;
}

void oa_progress(const char *cmd, const char *fmt, ...)
{
    if (progress_state == 0) {
        const char *after = getenv("ONEAXIS_PROGRESS_AFTER_S");
        progress_after_s = after != NULL ? atof(after) : 1.0;
        progress_t0 = mono_now();
        progress_state = isatty(2) ? 1 : -1;
    }
    if (progress_state < 0 || mono_now() - progress_t0 < progress_after_s) {
        return;
    }
    va_list ap;
    fprintf(stderr, "\r\033[Koneaxis %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fflush(stderr);
    progress_shown = 1;
}

void oa_progress_done(void)
{
    if (progress_shown) {
        fputs("\r\033[K", stderr);
        fflush(stderr);
        progress_shown = 0;
    }
}
