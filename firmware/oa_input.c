/*
 * oa_input.c - the input chain's set-up (oa_input.h).
 */
#include "oa_input.h"

oa_err_t oa_input_init(const oa_input_t *in, const oa_line_config_t *line, const oa_nmea_config_t *nmea,
                       const oa_align_config_t *align, uint32_t sample_rate_hz)
{
    oa_err_t err = OA_OK;
    if (in == NULL) {
        return OA_ERR_INVAL;
    }
    if (in->line != NULL) {
        oa_line_config_t lcfg;
        if (line != NULL) {
            lcfg = *line;
        } else {
            oa_line_default_config(&lcfg);
        }
        lcfg.buffer = in->line_buf;
        lcfg.buffer_size = in->line_buf_size;
        if ((err = oa_line_init(in->line, &lcfg)) != OA_OK) {
            return err;
        }
    }
    if (in->nmea != NULL) {
        oa_nmea_config_t ncfg;
        if (nmea == NULL) {
            oa_nmea_default_config(&ncfg);
            nmea = &ncfg;
        }
        if ((err = oa_nmea_init(in->nmea, nmea)) != OA_OK) {
            return err;
        }
    }
    if (in->align != NULL) {
        oa_align_config_t acfg;
        if (align != NULL) {
            acfg = *align;
        } else {
            oa_align_default_config(&acfg);
        }
        if (sample_rate_hz != 0u) {
            acfg.sample_rate_hz = sample_rate_hz;
        }
        err = oa_align_init(in->align, &acfg);
    }
    return err;
}
