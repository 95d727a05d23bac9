/*
 * lib_opts.h - the option table: one entry per option, with its name, value, unit, range,
 * choices, default and help, driving the parsing (getopt_long), the validation and its
 * messages, `--help` (one line per option, and so the man page, tools/dist/mkman.sh), and a
 * `key = value` configuration file with the same names (`oneaxis run --config`).
 *
 * The core's options (lib_runopts.c, oa_core_opts) are one such table, shared by `replay`,
 * `score` and `run`; each command adds its own entries and says which ones it takes (where).
 * The checks here are the generic ones (a number in its range, a value among its choices);
 * what a value means is the command's apply callback, which may refuse it with a reason.
 */
#ifndef LIB_OPTS_H
#define LIB_OPTS_H

#include <stddef.h>
#include <stdio.h>

/* What kind of value an option takes. */
typedef enum {
    OA_OPTK_FLAG = 0, /* no value (in a config file: yes|no) */
    OA_OPTK_TEXT,     /* any text: a file, a device, an interface */
    OA_OPTK_NUMBER,   /* a finite decimal in [min, max] (min excluded when min_open), in unit */
    OA_OPTK_CHOICE,   /* one of the '|'-separated choices */
    OA_OPTK_CUSTOM    /* the apply callback parses and checks it (FROM:TO, MPS2[:WALK]) */
} oa_optk_t;

/* Which commands (and the config file) take an option. */
enum {
    OA_IN_REPLAY = 1u << 0,
    OA_IN_SCORE = 1u << 1,
    OA_IN_RUN = 1u << 2,
    OA_IN_CONFIG = 1u << 3, /* may be a key of run's --config file */
    OA_IN_UNLISTED = 1u << 4, /* taken, not listed in --help (-h, which is --help) */
    OA_IN_CORE = OA_IN_REPLAY | OA_IN_SCORE | OA_IN_RUN | OA_IN_CONFIG
};

/*
 * One option. A table is an array ended by an entry without name and more; an entry with only
 * `more` set stands for that table's entries (the core's options inside replay's table).
 */
typedef struct oa_optdef {
    const char *name;     /* "--window", or a short "-h" */
    oa_optk_t kind;
    const char *arg;      /* the value's name in --help ("S", "FILE"); NULL for a flag */
    const char *unit;     /* a number's unit ("s", "m/s"; "" none), shown with its range */
    double min, max;      /* a number's range */
    int min_open;         /* 1: min itself is outside the range */
    const char *choices;  /* OA_OPTK_CHOICE: "car|ultralight|thesis" */
    const char *dflt;     /* the default, in words ("2 s: OA_GPS_LATENCY_MS", the image's own) */
    const char *help;     /* what it does, one short phrase */
    int key;              /* what the apply callback switches on (unique within a command) */
    unsigned where;       /* OA_IN_* */
    const struct oa_optdef *more;
} oa_optdef_t;

/* Where a value came from, for `run --print-config`. */
typedef enum { OA_SRC_DEFAULT = 0, OA_SRC_FILE, OA_SRC_CMDLINE } oa_optsrc_t;

/*
 * A value that passed the generic checks, handed to the command: value is the text (a flag:
 * "yes" or "no", from a config file), num the number (NUMBER; a flag: 1 or 0). The callback
 * returns 0, or -1 with the reason in err (without the option's name: the caller prefixes
 * "--name value: " or "FILE:LINE: name = value: ").
 */
typedef int (*oa_opt_apply_fn)(void *ctx, const oa_optdef_t *def, const char *value, double num,
                               oa_optsrc_t src, char *err, size_t errcap);

/* The entry named NAME ("--window" or "window") among those of WHERE, or NULL. */
const oa_optdef_t *oa_opt_find(const oa_optdef_t *defs, unsigned where, const char *name);

/* The generic check of VALUE for DEF: 0 and *num (NUMBER), or -1 and the reason in err
 * ("above 4 s (0..4 s)", "not one of garmin|ublox|generic"). */
int oa_opt_check(const oa_optdef_t *def, const char *value, double *num, char *err, size_t errcap);

/*
 * argv through getopt_long over the entries of WHERE (full names only: an abbreviation is
 * refused, so a name is the same on the command line and in a file); each option checked and
 * handed to apply (src OA_SRC_CMDLINE; apply NULL: checked only). The operands (argv's
 * non-options, in order) are put in operands[0 .. *n_operands), at most max_operands.
 * Returns 0, or 2 after "oneaxis CMD: ..." and "usage: USAGE" on stderr.
 */
int oa_opts_parse(const char *cmd, const char *usage, const oa_optdef_t *defs, unsigned where, int argc,
                  char **argv, oa_opt_apply_fn apply, void *ctx, const char **operands, size_t max_operands,
                  size_t *n_operands);

/*
 * A configuration file: "key = value" lines, the keys the long names without "--" of the
 * entries of WHERE & OA_IN_CONFIG; '#' starts a comment (at a line's start or after a blank),
 * blank lines are skipped; a flag is "yes" or "no". apply gets src OA_SRC_FILE, and *line the
 * line being applied (for the caller's record of where a value came from).
 * Returns 0, or 2 after "oneaxis CMD: FILE:LINE: reason" on stderr (1 when FILE cannot be read).
 */
int oa_opts_config(const char *cmd, const char *path, const oa_optdef_t *defs, unsigned where,
                   oa_opt_apply_fn apply, void *ctx, unsigned *line);

/* "usage: USAGE" and one line per entry of WHERE to OUT: name, value, help, then the unit and
 * range or the choices, and the default; wrapped under the help column past 118 columns. */
void oa_opts_help(FILE *out, const char *usage, const oa_optdef_t *defs, unsigned where);

/* Whether the long option NAME (up to len characters) is a flag of defs: for main.c's
 * "--opt=value" rule (a flag given a value is refused). 1 flag, 0 takes a value, -1 unknown. */
int oa_opts_is_flag(const oa_optdef_t *defs, const char *name, size_t len);

/* Call fn for every entry of WHERE, in table order (into `more` tables). */
void oa_opts_each(const oa_optdef_t *defs, unsigned where, void (*fn)(void *ctx, const oa_optdef_t *def),
                  void *ctx);

#endif /* LIB_OPTS_H */
