/* lib_npy.c - a minimal .npy reader (the format is a magic, a Python dict header, raw data). */
#include "lib_npy.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(char *err, size_t cap, const char *path, const char *what)
{
    snprintf(err, cap, "%s: %s", path, what);
    return -1;
}

int oa_npy_load(const char *path, oa_npy_t *arr, char *err, size_t errcap)
{
    memset(arr, 0, sizeof *arr);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return fail(err, errcap, path, strerror(errno));
    }
    return oa_npy_read(f, path, arr, err, errcap);
}

int oa_npy_read(FILE *f, const char *path, oa_npy_t *arr, char *err, size_t errcap)
{
    memset(arr, 0, sizeof *arr);
    unsigned char pre[12];
    if (fread(pre, 1, 10, f) != 10 || memcmp(pre, "\x93NUMPY", 6) != 0) {
        fclose(f);
        return fail(err, errcap, path, "not a numpy .npy file");
    }
    size_t hlen;
    if (pre[6] == 1) {
        hlen = (size_t)pre[8] | ((size_t)pre[9] << 8);
    } else if (pre[6] == 2 || pre[6] == 3) {
        if (fread(pre + 10, 1, 2, f) != 2) {
            fclose(f);
            return fail(err, errcap, path, "truncated header");
        }
        hlen = (size_t)pre[8] | ((size_t)pre[9] << 8) | ((size_t)pre[10] << 16) | ((size_t)pre[11] << 24);
    } else {
        fclose(f);
        return fail(err, errcap, path, "unsupported .npy version");
    }
    if (hlen > 65536) {
        fclose(f);
        return fail(err, errcap, path, "header too long");
    }
    char *hdr = malloc(hlen + 1);
    if (hdr == NULL || fread(hdr, 1, hlen, f) != hlen) {
        free(hdr);
        fclose(f);
        return fail(err, errcap, path, "truncated header");
    }
    hdr[hlen] = '\0';
    const char *d = strstr(hdr, "'descr':");
    const char *fo = strstr(hdr, "'fortran_order':");
    const char *sh = strstr(hdr, "'shape':");
    int elem = 0, is_float = 0;
    if (d != NULL) {
        d = strchr(d + 8, '\'');
    }
    if (d != NULL) {
        if (strncmp(d, "'<f8'", 5) == 0) {
            elem = 8, is_float = 1;
        } else if (strncmp(d, "'<f4'", 5) == 0) {
            elem = 4, is_float = 1;
        } else if (strncmp(d, "'<i8'", 5) == 0) {
            elem = 8;
        } else if (strncmp(d, "'<i4'", 5) == 0) {
            elem = 4;
        }
    }
    int fortran = fo != NULL && strncmp(fo + 16, " True", 5) == 0;
    if (elem == 0 || fo == NULL || (!fortran && strncmp(fo + 16, " False", 6) != 0) || sh == NULL) {
        free(hdr);
        fclose(f);
        return fail(err, errcap, path, "unsupported dtype (want little-endian f8/f4/i8/i4)");
    }
    /* the whole shape tuple: a third dimension must be an error, not ignored ((N,1,3) read
     * as N x 1 before) */
    unsigned long long dim[3] = {0, 1, 1};
    int n = 0;
    char shape_text[96];
    const char *p = sh + 8;
    while (*p == ' ') {
        p++;
    }
    const char *close = *p == '(' ? strchr(p, ')') : NULL;
    int shape_ok = close != NULL;
    snprintf(shape_text, sizeof shape_text, "%.*s", close ? (int)(close - p + 1) : 0, p);
    for (const char *q = p + 1; shape_ok && q < close;) {
        while (*q == ' ') {
            q++;
        }
        if (q == close) {
            break;
        }
        char *end;
        errno = 0;
        unsigned long long v = strtoull(q, &end, 10);
        if (end == q || errno != 0 || *q == '-' || n == 3) {
            shape_ok = 0;
            break;
        }
        dim[n++] = v;
        q = end;
        if (*q == 'L') {
            q++; /* Python 2's numpy wrote longs: (6256L, 3L) */
        }
        while (*q == ' ') {
            q++;
        }
        if (*q == ',') {
            q++;
        } else if (q != close) {
            shape_ok = 0;
        }
    }
    free(hdr);
    unsigned long long r = dim[0], c = dim[1];
    if (!shape_ok || n < 1 || n > 2 || r == 0 || c == 0 || r > 100000000ull || c > 64) {
        char why[256];
        snprintf(why, sizeof why, "unsupported shape %s (want 1-D or 2-D: (rows,) or (rows, 1..64), non-empty)",
                 shape_ok ? shape_text : "(unreadable)");
        fclose(f);
        return fail(err, errcap, path, why);
    }
    size_t count = (size_t)(r * c);
    /* the data must be in the file before it is allocated: a header claiming 10^8 x 64
     * rows over a few bytes is an error, not 5 GB of malloc */
    long pos = ftell(f), end = -1;
    if (pos >= 0 && fseek(f, 0, SEEK_END) == 0) {
        end = ftell(f);
        if (fseek(f, pos, SEEK_SET) != 0) {
            fclose(f);
            return fail(err, errcap, path, "cannot seek back to the data");
        }
    }
    if (end >= pos && pos >= 0 && (unsigned long long)(end - pos) < (unsigned long long)count * (unsigned)elem) {
        fclose(f);
        return fail(err, errcap, path, "data shorter than its shape says");
    }
    unsigned char *raw = malloc(count * (size_t)elem);
    arr->data = malloc(count * sizeof(double));
    if (raw == NULL || arr->data == NULL || fread(raw, (size_t)elem, count, f) != count) {
        free(raw);
        free(arr->data);
        arr->data = NULL;
        fclose(f);
        return fail(err, errcap, path, "data shorter than its shape says");
    }
    fclose(f);
    for (size_t i = 0; i < count; i++) {
        /* Fortran order stores column by column: element i is (i % r, i / r) */
        size_t dst = fortran ? (i % (size_t)r) * (size_t)c + i / (size_t)r : i;
        const unsigned char *p = raw + i * (size_t)elem;
        if (elem == 8) {
            uint64_t u = 0;
            for (int b = 7; b >= 0; b--) {
                u = (u << 8) | p[b];
            }
            if (is_float) {
                double v;
                memcpy(&v, &u, sizeof v);
                arr->data[dst] = v;
            } else {
                arr->data[dst] = (double)(int64_t)u;
            }
        } else {
            uint32_t u = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
            if (is_float) {
                float v;
                memcpy(&v, &u, sizeof v);
                arr->data[dst] = (double)v;
            } else {
                arr->data[dst] = (double)(int32_t)u;
            }
        }
    }
    free(raw);
    arr->rows = (size_t)r;
    arr->cols = (size_t)c;
    return 0;
}

void oa_npy_free(oa_npy_t *arr)
{
    free(arr->data);
    memset(arr, 0, sizeof *arr);
}
