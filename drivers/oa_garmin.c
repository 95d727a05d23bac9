/*
 * oa_garmin.c - Garmin receiver set-up sentences.
 */
#include "oa_garmin.h"

#include <string.h>

#include "oa_checksum.h"

void oa_garmin_default_config(oa_garmin_config_t *cfg)
{
    cfg->disable_all_first = true;
    cfg->enable_gga = true;
    cfg->enable_pgrmv = true;
    cfg->enable_rmc = false;
    cfg->enable_pgrme = false;
    cfg->output_period_s = 1;
}

oa_err_t oa_garmin_sentence(const char *body, char *buf, size_t size, size_t *len)
{
    size_t body_len = strlen(body);
    size_t need = body_len + 6u; /* '$' body '*' h h CR LF */
    *len = need;
    if (buf == NULL || need + 1u > size) {
        return OA_ERR_FULL;
    }
    buf[0] = '$';
    memcpy(buf + 1, body, body_len + 1u); /* its NUL too: the finisher writes over it */
    /* the checksum, CR LF and the NUL: the one sentence finisher (base), which cannot refuse
     * here (the '$' is written and size was checked) */
    (void)oa_checksum_finish(buf, body_len + 1u, size, true);
    return OA_OK;
}

oa_err_t oa_garmin_setup(const oa_garmin_config_t *cfg, char *buf, size_t size, size_t *len)
{
    if (cfg->output_period_s > 900u) {
        *len = 0;
        return OA_ERR_INVAL;
    }
    /* the sentences in the order the receiver gets them, each with the flag that sends it */
    const bool wanted[5] = {cfg->disable_all_first, cfg->enable_gga, cfg->enable_rmc, cfg->enable_pgrmv,
                            cfg->enable_pgrme};
    static const char *const switches[5] = {"PGRMO,,2", "PGRMO,GPGGA,1", "PGRMO,GPRMC,1", "PGRMO,PGRMV,1",
                                            "PGRMO,PGRME,1"};
    const char *bodies[6];
    size_t n = 0;
    for (size_t i = 0; i < 5u; i++) {
        if (wanted[i]) {
            bodies[n++] = switches[i];
        }
    }
    char period[16];
    if (cfg->output_period_s != 0u) {
        /* "PGRMC1," + up to three digits, written without libc formatting */
        memcpy(period, "PGRMC1,", 7);
        size_t k = 7;
        uint16_t v = cfg->output_period_s;
        if (v >= 100u) {
            period[k++] = (char)('0' + v / 100u);
        }
        if (v >= 10u) {
            period[k++] = (char)('0' + (v / 10u) % 10u);
        }
        period[k++] = (char)('0' + v % 10u);
        period[k] = '\0';
        bodies[n++] = period;
    }
    size_t used = 0;
    oa_err_t result = OA_OK;
    for (size_t i = 0; i < n; i++) {
        size_t one = 0;
        if (result == OA_OK && oa_garmin_sentence(bodies[i], buf == NULL ? NULL : buf + used,
                                                  size > used ? size - used : 0u, &one) == OA_OK) {
            used += one;
        } else {
            if (result == OA_OK && buf != NULL && size > used) {
                buf[used] = '\0'; /* whole sentences only */
            }
            result = OA_ERR_FULL;
            (void)oa_garmin_sentence(bodies[i], NULL, 0, &one);
            used += one;
        }
    }
    *len = used;
    return result;
}
