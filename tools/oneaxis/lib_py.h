/*
 * lib_py.h - the source tree and the Python interpreter for the command's helper scripts
 * (tools/bench/bench.py, tools/plot_score.py).
 */
#ifndef LIB_PY_H
#define LIB_PY_H

#include <stddef.h>

/* The interpreter every helper script runs with (the one place it is chosen). */
extern const char oa_python[];

/* The source tree: $ONEAXIS_SOURCE_DIR, else the one this binary was compiled from. 0 or -1. */
int oa_source_dir(char *out, size_t cap);

#endif /* LIB_PY_H */
