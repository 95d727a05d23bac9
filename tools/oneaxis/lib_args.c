/* lib_args.c - option parsing helpers for the oneaxis sub-commands. */
#include "lib_args.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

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
