/* lib_opts.c - the option table: parsing (getopt_long), checks, --help and config files. */
#define _GNU_SOURCE /* getopt_long */
#include "lib_opts.h"

#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lib_args.h"

/* Tables are small (run has about 50 entries with the core's); more is a bug in the table. */
#define OPTS_MAX 128

static int is_end(const oa_optdef_t *d)
{
    return d->name == NULL && d->more == NULL;
}

static void each(const oa_optdef_t *defs, unsigned where, void (*fn)(void *, const oa_optdef_t *), void *ctx)
{
    for (const oa_optdef_t *d = defs; d != NULL && !is_end(d); d++) {
        if (d->name == NULL) {
            each(d->more, where, fn, ctx);
        } else if ((d->where & where) != 0u) {
            fn(ctx, d);
        }
    }
}

void oa_opts_each(const oa_optdef_t *defs, unsigned where, void (*fn)(void *ctx, const oa_optdef_t *def), void *ctx)
{
    each(defs, where, fn, ctx);
}

typedef struct {
    const oa_optdef_t *d[OPTS_MAX];
    size_t n;
} flat_t;

static void add_flat(void *ctx, const oa_optdef_t *d)
{
    flat_t *f = ctx;
    if (f->n < OPTS_MAX) {
        f->d[f->n++] = d;
    }
}

static void flatten(const oa_optdef_t *defs, unsigned where, flat_t *f)
{
    f->n = 0;
    each(defs, where, add_flat, f);
}

/* "--window" and "window" both name the entry --window; "-h" names -h. */
static int name_is(const oa_optdef_t *d, const char *name, size_t len)
{
    const char *n = d->name;
    if (name[0] != '-' && n[0] == '-' && n[1] == '-') {
        n += 2;
    }
    return strlen(n) == len && strncmp(n, name, len) == 0;
}

const oa_optdef_t *oa_opt_find(const oa_optdef_t *defs, unsigned where, const char *name)
{
    flat_t f;
    flatten(defs, where, &f);
    for (size_t i = 0; i < f.n; i++) {
        if (name_is(f.d[i], name, strlen(name))) {
            return f.d[i];
        }
    }
    return NULL;
}

int oa_opts_is_flag(const oa_optdef_t *defs, const char *name, size_t len)
{
    flat_t f;
    flatten(defs, ~0u, &f);
    for (size_t i = 0; i < f.n; i++) {
        if (name_is(f.d[i], name, len)) {
            return f.d[i]->kind == OA_OPTK_FLAG;
        }
    }
    return -1;
}

/* "1..60 s", "(0, 100] m/s", "0..1" */
static void range_text(const oa_optdef_t *d, char *buf, size_t cap)
{
    const char *sp = d->unit != NULL && d->unit[0] != '\0' ? " " : "";
    const char *u = d->unit != NULL ? d->unit : "";
    if (d->min_open) {
        snprintf(buf, cap, "(%g, %g]%s%s", d->min, d->max, sp, u);
    } else {
        snprintf(buf, cap, "%g..%g%s%s", d->min, d->max, sp, u);
    }
}

static int choice_ok(const char *choices, const char *v)
{
    size_t len = strlen(v);
    for (const char *c = choices; *c != '\0';) {
        const char *bar = strchr(c, '|');
        size_t n = bar != NULL ? (size_t)(bar - c) : strlen(c);
        if (n == len && strncmp(c, v, n) == 0) {
            return 1;
        }
        c += n + (bar != NULL);
    }
    return 0;
}

int oa_opt_check(const oa_optdef_t *def, const char *value, double *num, char *err, size_t errcap)
{
    char range[64];
    const char *u = def->unit != NULL ? def->unit : "", *sp = u[0] != '\0' ? " " : "";
    *num = 0.0;
    switch (def->kind) {
    case OA_OPTK_NUMBER:
        range_text(def, range, sizeof range);
        if (oa_arg_double(value, num) != 0) {
            snprintf(err, errcap, "not a number (%s)", range);
            return -1;
        }
        if (def->min_open ? !(*num > def->min) : !(*num >= def->min)) {
            snprintf(err, errcap, "%s %g%s%s (%s)", def->min_open ? "not above" : "below", def->min, sp, u, range);
            return -1;
        }
        if (*num > def->max) {
            snprintf(err, errcap, "above %g%s%s (%s)", def->max, sp, u, range);
            return -1;
        }
        return 0;
    case OA_OPTK_CHOICE:
        if (!choice_ok(def->choices, value)) {
            snprintf(err, errcap, "unknown %s '%s' (one of %s)", def->name + (def->name[1] == '-' ? 2 : 1), value,
                     def->choices);
            return -1;
        }
        return 0;
    case OA_OPTK_TEXT:
        if (value[0] == '\0') {
            snprintf(err, errcap, "an empty value");
            return -1;
        }
        return 0;
    case OA_OPTK_FLAG:
        *num = 1.0;
        return 0;
    case OA_OPTK_CUSTOM:
    default:
        return 0;
    }
}

static int fail(const char *cmd, const char *usage, const char *fmt, const char *a, const char *b)
{
    fprintf(stderr, "oneaxis %s: ", cmd);
    fprintf(stderr, fmt, a, b);
    fprintf(stderr, "\nusage: %s\n", usage);
    return 2;
}

int oa_opts_parse(const char *cmd, const char *usage, const oa_optdef_t *defs, unsigned where, int argc,
                  char **argv, oa_opt_apply_fn apply, void *ctx, const char **operands, size_t max_operands,
                  size_t *n_operands)
{
    flat_t f;
    flatten(defs, where, &f);
    struct option longs[OPTS_MAX + 1];
    char shorts[2 * OPTS_MAX + 2] = ":"; /* ':' first: a missing value is told apart from an unknown option */
    size_t nl = 0, ns = 1;
    for (size_t i = 0; i < f.n; i++) {
        const oa_optdef_t *d = f.d[i];
        int has = d->kind == OA_OPTK_FLAG ? no_argument : required_argument;
        if (d->name[1] == '-') {
            longs[nl++] = (struct option){d->name + 2, has, NULL, 256 + (int)i};
        } else {
            shorts[ns++] = d->name[1];
            if (has == required_argument) {
                shorts[ns++] = ':';
            }
        }
    }
    shorts[ns] = '\0';
    longs[nl] = (struct option){NULL, 0, NULL, 0};
    *n_operands = 0;
    opterr = 0;
    optind = 0; /* glibc: 0 starts afresh (run parses its arguments twice) */
    for (;;) {
        int li = -1;
        int c = getopt_long(argc, argv, shorts, longs, &li);
        if (c == -1) {
            break;
        }
        if (c == ':') {
            return fail(cmd, usage, "option %s needs a value%s", argv[optind - 1], "");
        }
        if (c == '?') {
            const char *a = argv[optind - 1];
            if (optopt >= 256 && optopt < 256 + (int)f.n) {
                return fail(cmd, usage, "option %s takes no value (not '%s')", f.d[optopt - 256]->name, a);
            }
            return fail(cmd, usage, "unknown option '%s'%s", a, "");
        }
        const oa_optdef_t *d = NULL;
        if (c >= 256) {
            d = f.d[c - 256];
            /* full names only: getopt_long takes "--win" for --window, a file could not */
            const char *used = d->kind != OA_OPTK_FLAG && optarg == argv[optind - 1] ? argv[optind - 2]
                                                                                      : argv[optind - 1];
            size_t ulen = strcspn(used, "=");
            if (ulen != strlen(d->name) || strncmp(used, d->name, ulen) != 0) {
                fprintf(stderr, "oneaxis %s: unknown option '%.*s' (%s? names are not abbreviated)\nusage: %s\n", cmd,
                        (int)ulen, used, d->name, usage);
                return 2;
            }
        } else {
            for (size_t i = 0; i < f.n && d == NULL; i++) {
                if (f.d[i]->name[1] == c && f.d[i]->name[2] == '\0') {
                    d = f.d[i];
                }
            }
        }
        if (d == NULL) {
            return fail(cmd, usage, "unknown option '%s'%s", argv[optind - 1], "");
        }
        const char *v = d->kind == OA_OPTK_FLAG ? "yes" : optarg;
        double num = 0.0;
        char why[256];
        why[0] = '\0';
        if (oa_opt_check(d, v, &num, why, sizeof why) != 0 ||
            (apply != NULL && apply(ctx, d, v, num, OA_SRC_CMDLINE, why, sizeof why) != 0)) {
            fprintf(stderr, "oneaxis %s: %s%s%s: %s\nusage: %s\n", cmd, d->name, d->kind == OA_OPTK_FLAG ? "" : " ",
                    d->kind == OA_OPTK_FLAG ? "" : v, why, usage);
            return 2;
        }
    }
    for (int i = optind; i < argc; i++) {
        if (*n_operands >= max_operands) {
            return fail(cmd, usage, "too many operands ('%s'%s)", argv[i], "");
        }
        operands[(*n_operands)++] = argv[i];
    }
    return 0;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') {
        s++;
    }
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n')) {
        s[--n] = '\0';
    }
    return s;
}

static int flag_value(const char *v, double *num)
{
    static const char *const yes[] = {"yes", "true", "on", "1"}, *const no[] = {"no", "false", "off", "0"};
    for (size_t i = 0; i < 4; i++) {
        if (strcmp(v, yes[i]) == 0) {
            *num = 1.0;
            return 0;
        }
        if (strcmp(v, no[i]) == 0) {
            *num = 0.0;
            return 0;
        }
    }
    return -1;
}

int oa_opts_config(const char *cmd, const char *path, const oa_optdef_t *defs, unsigned where,
                   oa_opt_apply_fn apply, void *ctx, unsigned *line)
{
    FILE *fp = oa_open(path, "r");
    const char *name = oa_is_std(path) ? "standard input" : path;
    if (fp == NULL) {
        fprintf(stderr, "oneaxis %s: --config %s: %s\n", cmd, path, strerror(errno));
        return 1;
    }
    const oa_optdef_t *seen[OPTS_MAX];
    unsigned seen_line[OPTS_MAX];
    size_t n_seen = 0;
    char buf[1024];
    unsigned ln = 0;
    int rc = 0;
    while (rc == 0 && fgets(buf, sizeof buf, fp) != NULL) {
        ln++;
        *line = ln;
        size_t len = strlen(buf);
        if (len == sizeof buf - 1 && buf[len - 1] != '\n' && !feof(fp)) {
            fprintf(stderr, "oneaxis %s: %s:%u: a line over %zu characters\n", cmd, name, ln, sizeof buf - 2);
            rc = 2;
            break;
        }
        /* '#' at the start or after a blank starts a comment (a value may hold '#' otherwise) */
        for (char *h = strchr(buf, '#'); h != NULL; h = strchr(h + 1, '#')) {
            if (h == buf || h[-1] == ' ' || h[-1] == '\t') {
                *h = '\0';
                break;
            }
        }
        char *s = trim(buf);
        if (*s == '\0') {
            continue;
        }
        char *eq = strchr(s, '=');
        if (eq == NULL) {
            fprintf(stderr, "oneaxis %s: %s:%u: '%s': not a 'key = value' line\n", cmd, name, ln, s);
            rc = 2;
            break;
        }
        *eq = '\0';
        char *key = trim(s), *val = trim(eq + 1);
        const oa_optdef_t *d = key[0] != '-' ? oa_opt_find(defs, where, key) : NULL;
        if (d == NULL || d->name[1] != '-') {
            fprintf(stderr, "oneaxis %s: %s:%u: unknown key '%s' (the keys are the long options of `oneaxis %s "
                    "--help`, without the --)\n", cmd, name, ln, key, cmd);
            rc = 2;
            break;
        }
        if ((d->where & OA_IN_CONFIG) == 0u) {
            fprintf(stderr, "oneaxis %s: %s:%u: '%s' is a command-line option only, not a configuration key\n", cmd,
                    name, ln, key);
            rc = 2;
            break;
        }
        for (size_t i = 0; i < n_seen; i++) {
            if (seen[i] == d) {
                fprintf(stderr, "oneaxis %s: %s:%u: '%s' given twice (first at line %u)\n", cmd, name, ln, key,
                        seen_line[i]);
                rc = 2;
            }
        }
        if (rc != 0) {
            break;
        }
        if (n_seen < OPTS_MAX) {
            seen[n_seen] = d;
            seen_line[n_seen++] = ln;
        }
        double num = 0.0;
        char why[256];
        why[0] = '\0';
        if (*val == '\0') {
            snprintf(why, sizeof why, "no value");
        } else if (d->kind == OA_OPTK_FLAG) {
            if (flag_value(val, &num) != 0) {
                snprintf(why, sizeof why, "a flag is yes or no");
            }
        } else {
            (void)oa_opt_check(d, val, &num, why, sizeof why);
        }
        if (why[0] == '\0' && apply(ctx, d, val, num, OA_SRC_FILE, why, sizeof why) != 0 && why[0] == '\0') {
            snprintf(why, sizeof why, "refused");
        }
        if (why[0] != '\0') {
            fprintf(stderr, "oneaxis %s: %s:%u: %s = %s: %s\n", cmd, name, ln, key, val, why);
            rc = 2;
        }
    }
    if (rc == 0 && ferror(fp)) {
        fprintf(stderr, "oneaxis %s: %s: cannot read (%s)\n", cmd, name, strerror(errno));
        rc = 1;
    }
    oa_close(fp);
    return rc;
}

/* One help line: "  NAME ARG" in 24 columns, then the text wrapped at 118 columns under it. */
static void help_line(FILE *out, const char *left, const char *text)
{
    const size_t col = 27, width = 118;
    if (strlen(left) > 23) {
        fprintf(out, "  %s\n%*s", left, (int)col, "");
    } else {
        fprintf(out, "  %-24s ", left);
    }
    size_t at = col;
    const char *p = text;
    while (*p != '\0') {
        size_t w = strcspn(p, " ");
        if (at > col && at + 1 + w > width) {
            fprintf(out, "\n%*s", (int)col, "");
            at = col;
        } else if (at > col) {
            fputc(' ', out);
            at++;
        }
        fwrite(p, 1, w, out);
        at += w;
        p += w;
        while (*p == ' ') {
            p++;
        }
    }
    fputc('\n', out);
}

static void help_entry(void *ctx, const oa_optdef_t *d)
{
    FILE *out = ctx;
    char left[96], text[512], range[64];
    if ((d->where & OA_IN_UNLISTED) != 0u) {
        return;
    }
    snprintf(left, sizeof left, "%s%s%s", d->name, d->arg ? " " : "", d->arg ? d->arg : "");
    size_t n = (size_t)snprintf(text, sizeof text, "%s", d->help);
    if (d->kind == OA_OPTK_NUMBER) {
        range_text(d, range, sizeof range);
        n += (size_t)snprintf(text + n, sizeof text - n, "; %s", range);
    } else if (d->kind == OA_OPTK_CHOICE && (d->arg == NULL || strcmp(d->arg, d->choices) != 0)) {
        n += (size_t)snprintf(text + n, sizeof text - n, "; one of %s", d->choices);
    }
    if (d->dflt != NULL && n < sizeof text) {
        snprintf(text + n, sizeof text - n, " (default %s)", d->dflt);
    }
    help_line(out, left, text);
}

void oa_opts_help(FILE *out, const char *usage, const oa_optdef_t *defs, unsigned where)
{
    fprintf(out, "usage: %s\n", usage);
    fprintf(out, "\noptions (--opt=value is --opt value; -- ends the options; a FILE of '-' is standard "
                 "input or output):\n");
    each(defs, where, help_entry, out);
}
