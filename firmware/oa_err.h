/*
 * oa_err.h - the error codes every oneaxis function returns (0 or negative, as littlefs).
 *
 * A function that can fail returns an oa_err_t; one that rejects input also counts the
 * rejection in a named counter of its module, so bad input is never silent.
 */
#ifndef OA_ERR_H
#define OA_ERR_H

#include <stddef.h>
#include <stdint.h>

#include "oa_config.h"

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

/* Why an init refused its configuration (littlefs: the negative code, plus a detail the caller
 * can read): the module, the field, how its value broke the limit, and the value and limit
 * where they are plain numbers, e.g. oa_nav.window_s 25 above OA_LS_WINDOW_MAX_S 20. Filled by
 * each module's oa_*_check_config and by oa_app_init_detail; static strings, no heap. Compiled
 * in where OA_WITH_INIT_DETAIL is 1 (the host); a board without a console for it builds it out
 * (the names would cost flash) and its inits return the bare OA_ERR_INVAL, as before. */
typedef enum {
    OA_INIT_VALUE_NONE, /* no number: a missing pointer, a feature built out, a combination */
    OA_INIT_VALUE_INT,  /* value and limit are integers */
    OA_INIT_VALUE_Q32   /* value and limit are Q31.32 (oa_fix.h), printed as decimals */
} oa_init_value_t;

typedef struct {
    const char *module;     /* "oa_nav"; NULL while nothing was refused */
    const char *field;      /* "window_s", as the config struct names it (NULL: the module's
                             * init failed for a reason its check does not see) */
    const char *rule;       /* how: "above", "below", "not above", "not below", "not allowed"... */
    const char *limit_name; /* the option or field that sets the limit, or NULL (a literal) */
    int64_t value;          /* the refused value (kind) */
    int64_t limit;          /* the limit it broke (kind) */
    oa_init_value_t kind;
} oa_init_error_t;

#if OA_WITH_INIT_DETAIL
/* Fill why (when not NULL) and return OA_ERR_INVAL: every refusal of a check goes through here. */
static inline oa_err_t oa_init_refuse(oa_init_error_t *why, const char *module, const char *field,
                                      const char *rule, const char *limit_name, int64_t value,
                                      int64_t limit, oa_init_value_t kind)
{
    if (why != NULL) {
        why->module = module;
        why->field = field;
        why->rule = rule;
        why->limit_name = limit_name;
        why->value = value;
        why->limit = limit;
        why->kind = kind;
    }
    return OA_ERR_INVAL;
}
#define OA_REFUSE(why, module, field, rule, limit_name, value, limit, kind)                                  \
    return oa_init_refuse((why), (module), (field), (rule), (limit_name), (int64_t)(value), (int64_t)(limit), \
                          (kind))
#else
/* built out: the bare code, nothing of the names in the image */
#define OA_REFUSE(why, module, field, rule, limit_name, value, limit, kind) return ((void)(why), OA_ERR_INVAL)
#endif

/* The checks every config check is made of: refuse cfg->f above hi, below lo, at or below lo
 * (it must be above), at or above hi (it must be below). kind is an oa_init_value_t. */
#define OA_CHECK_MAX(why, module, cfg, f, hi, hi_name, kind)                                       \
    do {                                                                                           \
        if ((cfg)->f > (hi)) {                                                                     \
            OA_REFUSE(why, module, #f, "above", hi_name, (cfg)->f, hi, kind);                      \
        }                                                                                          \
    } while (0)
#define OA_CHECK_MIN(why, module, cfg, f, lo, lo_name, kind)                                       \
    do {                                                                                           \
        if ((cfg)->f < (lo)) {                                                                     \
            OA_REFUSE(why, module, #f, "below", lo_name, (cfg)->f, lo, kind);                      \
        }                                                                                          \
    } while (0)
#define OA_CHECK_ABOVE(why, module, cfg, f, lo, lo_name, kind)                                     \
    do {                                                                                           \
        if ((cfg)->f <= (lo)) {                                                                    \
            OA_REFUSE(why, module, #f, "not above", lo_name, (cfg)->f, lo, kind);                  \
        }                                                                                          \
    } while (0)
#define OA_CHECK_BELOW(why, module, cfg, f, hi, hi_name, kind)                                     \
    do {                                                                                           \
        if ((cfg)->f >= (hi)) {                                                                    \
            OA_REFUSE(why, module, #f, "not below", hi_name, (cfg)->f, hi, kind);                  \
        }                                                                                          \
    } while (0)

#endif /* OA_ERR_H */
