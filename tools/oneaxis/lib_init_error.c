/*
 * lib_init_error.c - an init refusal as text (lib_init_error.h).
 */
#include "lib_init_error.h"

#include <inttypes.h>
#include <stdio.h>

/* A value of the detail: an integer as it is, a Q31.32 as a decimal with up to 9 digits. */
static void put_value(char *buf, size_t cap, int64_t v, oa_init_value_t kind)
{
    if (kind == OA_INIT_VALUE_Q32) {
        snprintf(buf, cap, "%.9g", (double)v / 4294967296.0);
    } else {
        snprintf(buf, cap, "%" PRId64, v);
    }
}

const char *oa_init_error_text(const oa_init_error_t *why, char *buf, size_t cap)
{
    if (cap == 0) {
        return buf;
    }
    if (why == NULL || why->module == NULL) {
        snprintf(buf, cap, "no detail");
        return buf;
    }
    const char *field = why->field != NULL ? why->field : "(its init)";
    const char *rule = why->rule != NULL ? why->rule : "refused";
    if (why->kind == OA_INIT_VALUE_NONE) {
        /* no number: "oa_app.dr_output built out (OA_WITH_DR 0)" */
        if (why->limit_name != NULL) {
            snprintf(buf, cap, "%s.%s %s (%s)", why->module, field, rule, why->limit_name);
        } else {
            snprintf(buf, cap, "%s.%s %s", why->module, field, rule);
        }
        return buf;
    }
    char value[32], limit[32];
    put_value(value, sizeof value, why->value, why->kind);
    put_value(limit, sizeof limit, why->limit, why->kind);
    if (why->limit_name != NULL) {
        snprintf(buf, cap, "%s.%s %s %s %s %s", why->module, field, value, rule, why->limit_name, limit);
    } else {
        snprintf(buf, cap, "%s.%s %s %s %s", why->module, field, value, rule, limit);
    }
    return buf;
}
