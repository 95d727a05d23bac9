/* align_feed.h - the reliability tests' parser -> aligner bench: one sentence body (no '$', no
 * checksum) checksummed, parsed and handed to the aligner at a tick. Include after cmocka.h. */
#ifndef ALIGN_FEED_H
#define ALIGN_FEED_H

#include <stdio.h>

#include "oa_align.h"
#include "oa_nmea.h"

static oa_nmea_t parser;
static oa_align_t align;

/* Both modules from their defaults. */
static void setup_align(void)
{
    oa_nmea_config_t ncfg;
    oa_nmea_default_config(&ncfg);
    oa_align_config_t acfg;
    oa_align_default_config(&acfg);
    assert_int_equal(oa_nmea_init(&parser, &ncfg), OA_OK);
    assert_int_equal(oa_align_init(&align, &acfg), OA_OK);
}

/* One sentence body through the parser into the aligner; the aligner's return. */
static int feed(const char *body, uint32_t tick, oa_gps_obs_t *obs)
{
    uint8_t sum = 0;
    for (const char *p = body; *p != '\0'; p++) {
        sum ^= (uint8_t)*p;
    }
    char line[128];
    int n = snprintf(line, sizeof line, "$%s*%02X", body, sum);
    oa_nmea_sentence_t s;
    assert_int_equal(oa_nmea_parse(&parser, line, (size_t)n, &s), OA_OK);
    return oa_align_sentence(&align, &s, tick, obs);
}

#endif /* ALIGN_FEED_H */
