/*
 * oa_err.h - the error codes every oneaxis function returns (0 or negative, as littlefs).
 *
 * A function that can fail returns an oa_err_t; one that rejects input also counts the
 * rejection in a named counter of its module, so bad input is never silent.
 */
#ifndef OA_ERR_H
#define OA_ERR_H

typedef enum {
    OA_OK = 0,
    OA_ERR_INVAL = -1,    /* an argument or configuration value is out of its range */
    OA_ERR_RANGE = -2,    /* a value does not fit its fixed-point format */
    OA_ERR_FULL = -3,     /* a ring or buffer is full: the element was dropped and counted */
    OA_ERR_EMPTY = -4,    /* nothing to take */
    OA_ERR_SINGULAR = -5, /* a least-squares system cannot be solved (too few epochs) */
    OA_ERR_SYNTAX = -6,   /* malformed input (sentence, record, field) */
    OA_ERR_CHECKSUM = -7, /* checksum missing or wrong */
    OA_ERR_UNSUPPORTED = -8, /* well-formed but of a kind not handled */
    OA_ERR_IO = -9        /* a HAL transfer failed (interface down, device gone) */
} oa_err_t;

#endif /* OA_ERR_H */
