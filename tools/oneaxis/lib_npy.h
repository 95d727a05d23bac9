/*
 * lib_npy.h - reader for numpy's .npy format (version 1-3, little-endian f8/f4/i8/i4,
 * C order, 1-D or 2-D), enough for the comma2k19 arrays saved without an extension.
 */
#ifndef LIB_NPY_H
#define LIB_NPY_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    double *data;   /* rows * cols values, row-major */
    size_t rows;
    size_t cols;    /* 1 for a 1-D array */
} oa_npy_t;

/* Load path into arr (converted to double). 0, or -1 with err set to one line. */
int oa_npy_load(const char *path, oa_npy_t *arr, char *err, size_t errcap);

/* The same from an open stream (closed before it returns), path naming it in err; a
 * seekable stream's size is checked against the shape before anything is allocated. */
int oa_npy_read(FILE *f, const char *path, oa_npy_t *arr, char *err, size_t errcap);

void oa_npy_free(oa_npy_t *arr);

#endif /* LIB_NPY_H */
