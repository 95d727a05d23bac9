/*
 * lib_py.h - where things are: the source tree and the Python interpreter for the helper scripts
 * (tools/bench/bench.py, tools/plot_score.py), and the shared real data.
 */
#ifndef LIB_PY_H
#define LIB_PY_H

#include <stddef.h>

/* The interpreter every helper script runs with (the one place it is chosen). */
extern const char oa_python[];

/* The source tree: $ONEAXIS_SOURCE_DIR, else the one this binary was compiled from. 0 or -1. */
int oa_source_dir(char *out, size_t cap);

/* The real data (../shared/data, or $ONEAXIS_SHARED_DATA): the default of --data. */
const char *oa_shared_data(void);

#endif /* LIB_PY_H */
