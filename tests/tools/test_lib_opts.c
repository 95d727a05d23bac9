/*
 * test_lib_opts.c - the option table (tools/oneaxis/lib_opts.h) through its public functions,
 * on a table of its own with every kind of entry: the generic checks and their messages,
 * getopt_long parsing (--opt=value, operands in any place, --, full names only, missing values,
 * flags given a value), the configuration file (comments, flags yes/no, FILE:LINE errors, a key
 * given twice, command-line-only keys), --help (one line per listed entry, ranges and defaults,
 * wrapped at 118 columns), and the flag lookup main.c uses. The commands' own tables are
 * checked through the binary (tests/linux/run_options.py, tests/replay/check_replay.py).
 */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "lib_opts.h"

enum { K_NUM = 1, K_OPEN, K_CHOICE, K_TEXT, K_FLAG, K_PAIR, K_CLI_ONLY, K_HELP, K_H, K_MORE };

static const oa_optdef_t more_table[] = {
    {"--more", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "an entry of an included table", K_MORE,
     OA_IN_RUN | OA_IN_CONFIG, NULL},
    {NULL, OA_OPTK_FLAG, NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, NULL},
};

static const oa_optdef_t table[] = {
    {"--num", OA_OPTK_NUMBER, "S", "s", 0, 4, 0, NULL, "2 s: OA_TEST_DEFAULT", "a number", K_NUM,
     OA_IN_RUN | OA_IN_CONFIG, NULL},
    {"--open", OA_OPTK_NUMBER, "MPS", "m/s", 0, 100, 1, NULL, NULL, "a number above its minimum", K_OPEN,
     OA_IN_RUN | OA_IN_CONFIG, NULL},
    {"--choice", OA_OPTK_CHOICE, "a|bb|c", "", 0, 0, 0, "a|bb|c", "a", "one of three", K_CHOICE,
     OA_IN_RUN | OA_IN_CONFIG, NULL},
    {"--text", OA_OPTK_TEXT, "FILE", "", 0, 0, 0, NULL, NULL, "any text", K_TEXT, OA_IN_RUN | OA_IN_CONFIG, NULL},
    {"--flag", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "a flag", K_FLAG, OA_IN_RUN | OA_IN_CONFIG, NULL},
    {"--pair", OA_OPTK_CUSTOM, "X:Y", "", 0, 0, 0, NULL, NULL,
     "the apply callback's own check: a help text long enough to be wrapped under the help column at 118 columns "
     "wide, so the man page generator sees a continued line",
     K_PAIR, OA_IN_RUN | OA_IN_CONFIG, NULL},
    {"--cli-only", OA_OPTK_TEXT, "FILE", "", 0, 0, 0, NULL, NULL, "not a configuration key", K_CLI_ONLY, OA_IN_RUN,
     NULL},
    {"--replay-only", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "another command's", 0, OA_IN_REPLAY, NULL},
    {NULL, OA_OPTK_FLAG, NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, more_table},
    {"--help", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "this help", K_HELP, OA_IN_RUN, NULL},
    {"-h", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "this help", K_H, OA_IN_RUN | OA_IN_UNLISTED, NULL},
    {NULL, OA_OPTK_FLAG, NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, NULL},
};

/* What the apply callback was given, in order. */
typedef struct {
    int n;
    int key[16];
    char value[16][64];
    double num[16];
    oa_optsrc_t src[16];
    unsigned line[16];
    unsigned cfg_line;
} seen_t;

static int apply(void *ctx, const oa_optdef_t *d, const char *value, double num, oa_optsrc_t src, char *err,
                 size_t errcap)
{
    seen_t *s = ctx;
    if (d->key == K_PAIR && strchr(value, ':') == NULL) {
        snprintf(err, errcap, "wants X:Y");
        return -1;
    }
    if (s->n < 16) {
        s->key[s->n] = d->key;
        snprintf(s->value[s->n], sizeof s->value[0], "%s", value);
        s->num[s->n] = num;
        s->src[s->n] = src;
        s->line[s->n] = s->cfg_line;
        s->n++;
    }
    return 0;
}

/* argv from a string list (getopt permutes it, so a fresh copy each time) */
static int parse(seen_t *s, const char **ops, size_t *n_ops, int argc, ...)
{
    char *argv[32];
    va_list ap;
    va_start(ap, argc);
    argv[0] = "test";
    for (int i = 1; i < argc; i++) {
        argv[i] = va_arg(ap, char *);
    }
    va_end(ap);
    argv[argc] = NULL;
    memset(s, 0, sizeof *s);
    return oa_opts_parse("test", "test [OPTIONS]", table, OA_IN_RUN, argc, argv, apply, s, ops, 4, n_ops);
}

static void check_messages(void **state)
{
    (void)state;
    char err[128];
    double num = -1;
    const oa_optdef_t *d = oa_opt_find(table, OA_IN_RUN, "num");
    assert_non_null(d);
    assert_ptr_equal(d, oa_opt_find(table, OA_IN_RUN, "--num"));
    assert_int_equal(oa_opt_check(d, "9", &num, err, sizeof err), -1);
    assert_string_equal(err, "above 4 s (0..4 s)");
    assert_int_equal(oa_opt_check(d, "-0.5", &num, err, sizeof err), -1);
    assert_string_equal(err, "below 0 s (0..4 s)");
    assert_int_equal(oa_opt_check(d, "2s", &num, err, sizeof err), -1);
    assert_string_equal(err, "not a number (0..4 s)");
    assert_int_equal(oa_opt_check(d, "nan", &num, err, sizeof err), -1);
    assert_int_equal(oa_opt_check(d, "4", &num, err, sizeof err), 0);
    assert_true(num == 4.0);
    d = oa_opt_find(table, OA_IN_RUN, "open");
    assert_int_equal(oa_opt_check(d, "0", &num, err, sizeof err), -1);
    assert_string_equal(err, "not above 0 m/s ((0, 100] m/s)");
    assert_int_equal(oa_opt_check(d, "0.001", &num, err, sizeof err), 0);
    d = oa_opt_find(table, OA_IN_RUN, "choice");
    assert_int_equal(oa_opt_check(d, "b", &num, err, sizeof err), -1);
    assert_string_equal(err, "unknown choice 'b' (one of a|bb|c)");
    assert_int_equal(oa_opt_check(d, "bb", &num, err, sizeof err), 0);
    assert_int_equal(oa_opt_check(oa_opt_find(table, OA_IN_RUN, "text"), "", &num, err, sizeof err), -1);
    /* another command's entries are not found for this one; an included table's are */
    assert_null(oa_opt_find(table, OA_IN_RUN, "replay-only"));
    assert_non_null(oa_opt_find(table, OA_IN_REPLAY, "replay-only"));
    assert_non_null(oa_opt_find(table, OA_IN_RUN, "more"));
    /* main.c's --opt=value rule */
    assert_int_equal(oa_opts_is_flag(table, "--flag", 6), 1);
    assert_int_equal(oa_opts_is_flag(table, "--num=3", 5), 0);
    assert_int_equal(oa_opts_is_flag(table, "--nope", 6), -1);
}

static void check_parse(void **state)
{
    (void)state;
    seen_t s;
    const char *ops[4];
    size_t n_ops = 0;
    /* operands anywhere, --opt=value and --opt value, a flag, an included table's entry, '-' */
    assert_int_equal(parse(&s, ops, &n_ops, 10, "in.log", "--num=1.5", "--choice", "c", "-", "--flag", "--more",
                           "--text", "a b"), 0);
    assert_int_equal(s.n, 5);
    assert_int_equal(s.key[0], K_NUM);
    assert_true(s.num[0] == 1.5);
    assert_int_equal(s.src[0], OA_SRC_CMDLINE);
    assert_int_equal(s.key[1], K_CHOICE);
    assert_string_equal(s.value[1], "c");
    assert_int_equal(s.key[2], K_FLAG);
    assert_true(s.num[2] == 1.0);
    assert_int_equal(s.key[3], K_MORE);
    assert_string_equal(s.value[4], "a b");
    assert_int_equal(n_ops, 2);
    assert_string_equal(ops[0], "in.log");
    assert_string_equal(ops[1], "-");
    /* -- ends the options */
    assert_int_equal(parse(&s, ops, &n_ops, 4, "--flag", "--", "--num"), 0);
    assert_int_equal(n_ops, 1);
    assert_string_equal(ops[0], "--num");
    /* -h is taken though not listed */
    assert_int_equal(parse(&s, ops, &n_ops, 2, "-h"), 0);
    assert_int_equal(s.key[0], K_H);
    /* refused (exit status 2), nothing applied after the bad one */
    assert_int_equal(parse(&s, ops, &n_ops, 3, "--num", "9"), 2);
    assert_int_equal(s.n, 0);
    assert_int_equal(parse(&s, ops, &n_ops, 3, "--nu", "1"), 2);   /* an abbreviation of --num */
    assert_int_equal(parse(&s, ops, &n_ops, 3, "--fla", "x"), 2);   /* of --flag */
    assert_int_equal(parse(&s, ops, &n_ops, 2, "--bogus"), 2);
    assert_int_equal(parse(&s, ops, &n_ops, 2, "--num"), 2);        /* no value */
    assert_int_equal(parse(&s, ops, &n_ops, 2, "--flag=yes"), 2);   /* a flag given a value */
    assert_int_equal(parse(&s, ops, &n_ops, 2, "--replay-only"), 2); /* another command's */
    assert_int_equal(parse(&s, ops, &n_ops, 3, "--pair", "12"), 2);  /* the callback refuses */
    assert_int_equal(parse(&s, ops, &n_ops, 6, "a", "b", "c", "d", "e"), 2); /* 5 operands, room for 4 */
    /* parsing twice starts afresh (run reads its arguments twice) */
    assert_int_equal(parse(&s, ops, &n_ops, 3, "--num", "2"), 0);
    assert_int_equal(parse(&s, ops, &n_ops, 3, "--num", "3"), 0);
    assert_int_equal(s.n, 1);
    assert_true(s.num[0] == 3.0);
}

static char *write_tmp(const char *text)
{
    char *path = strdup("/tmp/test_lib_opts_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, text, strlen(text)), (ssize_t)strlen(text));
    close(fd);
    return path;
}

static int config(seen_t *s, const char *text)
{
    char *path = write_tmp(text);
    memset(s, 0, sizeof *s);
    int rc = oa_opts_config("test", path, table, OA_IN_RUN, apply, s, &s->cfg_line);
    unlink(path);
    free(path);
    return rc;
}

static void check_config(void **state)
{
    (void)state;
    seen_t s;
    assert_int_equal(config(&s, "# a comment\n\n  num = 3   # seconds\nflag = no\nmore=yes\ntext = a#b c\n"
                                "choice\t=\tbb\r\n"), 0);
    assert_int_equal(s.n, 5);
    assert_int_equal(s.key[0], K_NUM);
    assert_true(s.num[0] == 3.0);
    assert_int_equal(s.src[0], OA_SRC_FILE);
    assert_int_equal(s.line[0], 3);
    assert_int_equal(s.key[1], K_FLAG);
    assert_true(s.num[1] == 0.0); /* "no": the flag off */
    assert_true(s.num[2] == 1.0);
    assert_string_equal(s.value[3], "a#b c"); /* '#' inside a value is not a comment */
    assert_string_equal(s.value[4], "bb");
    assert_int_equal(s.line[4], 7);
    /* each refused with exit status 2, at its line */
    static const char *const bad[] = {
        "num = 9\n",             /* out of range */
        "bogus = 1\n",           /* unknown key */
        "--num = 1\n",           /* a key is the name without -- */
        "h = yes\n",             /* a short option is not a key */
        "cli-only = x\n",        /* a command-line-only option */
        "replay-only = yes\n",   /* another command's */
        "num 3\n",               /* not key = value */
        "num = \n",              /* no value */
        "flag = maybe\n",        /* a flag is yes or no */
        "num = 1\nnum = 2\n",    /* twice */
        "pair = 12\n",           /* the callback refuses */
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(config(&s, bad[i]), 2);
    }
    assert_int_equal(config(&s, "num = 1\nnum = 2\n"), 2);
    assert_int_equal(s.n, 1); /* the first was applied, then line 2 refused */
    assert_int_equal(s.cfg_line, 2);
    /* a line over the buffer */
    char *longline = malloc(3000);
    memset(longline, 'x', 2998);
    memcpy(longline, "text = ", 7);
    longline[2998] = '\n';
    longline[2999] = '\0';
    assert_int_equal(config(&s, longline), 2);
    free(longline);
    /* a file that cannot be read: 1 */
    memset(&s, 0, sizeof s);
    assert_int_equal(oa_opts_config("test", "/nonexistent/test.conf", table, OA_IN_RUN, apply, &s, &s.cfg_line), 1);
}

static void check_help(void **state)
{
    (void)state;
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    assert_non_null(m);
    oa_opts_help(m, "test [OPTIONS]", table, OA_IN_RUN);
    assert_int_equal(fclose(m), 0);
    assert_true(strncmp(buf, "usage: test [OPTIONS]\n", 22) == 0);
    int entries = 0, long_lines = 0, continued = 0;
    for (char *line = strtok(buf, "\n"); line != NULL; line = strtok(NULL, "\n")) {
        entries += strncmp(line, "  -", 3) == 0;
        long_lines += strlen(line) > 118;
        continued += strncmp(line, "                           ", 27) == 0;
        assert_false(strncmp(line, "  -h", 4) == 0);          /* unlisted */
        assert_null(strstr(line, "--replay-only"));          /* another command's */
    }
    /* num open choice text flag pair cli-only more help: one line each */
    assert_int_equal(entries, 9);
    assert_int_equal(long_lines, 0);
    assert_true(continued >= 1);
    free(buf);
    m = open_memstream(&buf, &len);
    oa_opts_help(m, "test", table, OA_IN_RUN);
    fclose(m);
    assert_non_null(strstr(buf, "  --num S                  a number; 0..4 s (default 2 s: OA_TEST_DEFAULT)\n"));
    assert_non_null(strstr(buf, "  --open MPS               a number above its minimum; (0, 100] m/s\n"));
    assert_non_null(strstr(buf, "  --choice a|bb|c          one of three (default a)\n"));
    free(buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(check_messages),
        cmocka_unit_test(check_parse),
        cmocka_unit_test(check_config),
        cmocka_unit_test(check_help),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
