/*
 * lib_init_error.h - an init refusal (oa_init_error_t, firmware/oa_err.h) as one line of text
 * for the CLI: "oa_nav.window_s 25 above OA_LS_WINDOW_MAX_S 20".
 */
#ifndef LIB_INIT_ERROR_H
#define LIB_INIT_ERROR_H

#include <stddef.h>

#include "oa_err.h"

/* Write the detail into buf (always NUL-terminated when cap > 0): module.field, the refused
 * value, the rule and the limit (its name, then its value, where known). A detail with no module
 * (nothing was refused, or the core was built without OA_WITH_INIT_DETAIL) gives "no detail".
 * Returns buf. */
const char *oa_init_error_text(const oa_init_error_t *why, char *buf, size_t cap);

#endif /* LIB_INIT_ERROR_H */
