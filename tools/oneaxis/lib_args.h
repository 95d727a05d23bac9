/*
 * lib_args.h - small option helpers shared by the oneaxis sub-commands: one clear line
 * and a usage hint for every bad option.
 */
#ifndef LIB_ARGS_H
#define LIB_ARGS_H

#include <stdint.h>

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

#endif /* LIB_ARGS_H */
