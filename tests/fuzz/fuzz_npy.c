/*
 * fuzz_npy.c - libFuzzer target over the .npy reader of `oneaxis import comma2k19`
 * (tools/oneaxis/lib_npy.c), the input as a seekable in-memory stream (fmemopen).
 *
 * Besides "no crash, no UB, no leak" (ASan + UBSan): a load either fails with a message
 * naming the input, or gives 1..1e8 rows of 1..64 columns whose values all came from the
 * input (rows x cols x 4 bytes at most, the smallest element) - never an allocation larger
 * than what the input holds (a header may claim 10^8 x 64), never a third dimension read
 * as a 2-D shape.
 */
#define _POSIX_C_SOURCE 200809L
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lib_npy.h"

#define CHECK(cond) \
    do { \
        if (!(cond)) { \
            abort(); \
        } \
    } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0) {
        return 0; /* fmemopen wants a non-empty buffer */
    }
    FILE *f = fmemopen((void *)data, size, "rb");
    if (f == NULL) {
        return 0;
    }
    oa_npy_t arr;
    char err[512];
    err[0] = '\0';
    if (oa_npy_read(f, "fuzz", &arr, err, sizeof err) != 0) {
        CHECK(strncmp(err, "fuzz: ", 6) == 0 && err[6] != '\0');
        CHECK(arr.data == NULL);
        return 0;
    }
    CHECK(arr.data != NULL && arr.rows >= 1 && arr.rows <= 100000000u && arr.cols >= 1 && arr.cols <= 64);
    CHECK(arr.rows * arr.cols * 4u <= size);
    /* the values are readable (ASan: inside the allocation) */
    volatile double sink = 0;
    for (size_t i = 0; i < arr.rows * arr.cols; i++) {
        sink += arr.data[i] == arr.data[i] ? 0.0 : 1.0;
    }
    (void)sink;
    oa_npy_free(&arr);
    return 0;
}
