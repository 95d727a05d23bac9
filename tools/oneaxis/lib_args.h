/*
 * lib_args.h - small option helpers shared by the oneaxis sub-commands: one clear line
 * and a usage hint for every bad option.
 */
#ifndef LIB_ARGS_H
#define LIB_ARGS_H

#include <stdint.h>
#include <stdio.h>

/* Parse a finite double; 0 or -1. */
int oa_arg_double(const char *s, double *out);

/* Parse an unsigned 64-bit decimal; 0 or -1. */
int oa_arg_u64(const char *s, uint64_t *out);

/* Parse "FROM:TO" seconds with 0 <= FROM < TO; 0 or -1. */
int oa_arg_interval(const char *s, double *from_s, double *to_s);

/* Parse "X" or "X:Y" (two finite doubles); *have_second says whether Y was given. 0 or -1. */
int oa_arg_pair(const char *s, double *first, double *second, int *have_second);

/* Print "oneaxis CMD: message" and "usage: ..." to stderr; returns 2 (the exit code). */
int oa_arg_fail(const char *cmd, const char *usage, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* The value of option argv[*i] (advancing *i), or NULL after printing the error. */
const char *oa_arg_value(int argc, char **argv, int *i, const char *cmd, const char *usage);

/*
 * One option of a command, for its --help and the shared argument conventions. A table is an
 * array ended by an all-NULL entry; an entry with only `more` set stands for that table's
 * entries (replay and score share the core's options this way). `arg` is the value's name
 * (NULL: a flag, which takes no value). The commands that configure the core (replay, score,
 * run) have the full option table of lib_opts.h instead, with units, ranges and defaults.
 */
typedef struct oa_opt {
    const char *name; /* "--json", "-o" */
    const char *arg;  /* "FILE", or NULL for a flag */
    const char *help; /* one short line */
    const struct oa_opt *more;
} oa_opt_t;

/* "usage: USAGE" then one line per option of OPTS (and its `more` tables) to OUT. */
void oa_args_help(FILE *out, const char *usage, const oa_opt_t *opts);

/*
 * The conventions every command gets from main.c before it sees its arguments:
 * "--opt=value" becomes "--opt" "value" (a flag of OPTS given a value is an error), and "--"
 * ends the options: it is dropped and a later argument that starts with '-' (other than "-"
 * itself, standard input/output) is passed on as "./ARG", the same file, so no command takes it
 * for an option. OPTS (or DEFS, an option table of lib_opts.h) may be NULL (no flag check). Returns 0, or 2 after printing the error.
 */
struct oa_optdef;
int oa_args_normalize(const char *cmd, const oa_opt_t *opts, const struct oa_optdef *defs, int *argc, char ***argv);

/* Open PATH for MODE, "-" meaning standard input (a read mode) or standard output. */
FILE *oa_open(const char *path, const char *mode);

/* Close what oa_open gave (standard streams are flushed, not closed); 0 or EOF. */
int oa_close(FILE *f);

/* Whether PATH is "-" (standard input/output). */
int oa_is_std(const char *path);

/* The whole of PATH ("-": standard input) in a malloc'd buffer with a NUL after its *len bytes;
 * 0, or -1 after "oneaxis CMD: PATH: reason" on stderr. */
int oa_read_all(const char *path, char **data, size_t *len, const char *cmd);

/*
 * A one-line progress note on stderr ("oneaxis CMD: ..."), redrawn in place: only when stderr
 * is a terminal and the job has run ONEAXIS_PROGRESS_AFTER_S seconds (default 1) since the
 * first call; never in a pipe, a file or a test. oa_progress_done() clears the line.
 */
void oa_progress(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void oa_progress_done(void);

#endif /* LIB_ARGS_H */
