/*
 * lib_py.c - where the command finds its Python helpers: the source tree it was built from
 * and the interpreter that runs them (the build's ONEAXIS_PYTHON: Debian's, which has the
 * python3-* packages tools/deps.sh installs; a pyenv or venv python3 on PATH would lack them).
 */
#include "lib_py.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The build's interpreter (the CMake variable ONEAXIS_PYTHON, tools/oneaxis/CMakeLists.txt). */
const char oa_python[] = ONEAXIS_PYTHON;

int oa_source_dir(char *out, size_t cap)
{
    const char *env = getenv("ONEAXIS_SOURCE_DIR");
    if (env != NULL && env[0] != '\0') {
        return snprintf(out, cap, "%s", env) < (int)cap ? 0 : -1;
    }
    const char *file = __FILE__; /* <src>/tools/oneaxis/lib_py.c, absolute under CMake */
    const char *tail = strstr(file, "/tools/oneaxis/lib_py.c");
    if (file[0] != '/' || tail == NULL || (size_t)(tail - file) >= cap) {
        return -1;
    }
    memcpy(out, file, (size_t)(tail - file));
    out[tail - file] = '\0';
    return 0;
}

const char *oa_shared_data(void)
{
    const char *env = getenv("ONEAXIS_SHARED_DATA");
    return env != NULL ? env : "../shared/data";
}
