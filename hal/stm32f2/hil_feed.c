/*
 * hil_feed.c - parser of the HIL sample feed records.
 */
#include "hil_feed.h"

#include <stddef.h>

void hil_feed_default_config(hil_feed_config_t *cfg)
{
    cfg->max_code = 4095u;
}

oa_err_t hil_feed_init(hil_feed_t *feed, const hil_feed_config_t *cfg)
{
    if (feed == NULL || cfg == NULL) {
        return OA_ERR_INVAL;
    }
    feed->len = 0u;
    feed->max_code = cfg->max_code;
    feed->records = 0u;
    feed->rejected = 0u;
    feed->overlong = 0u;
    return OA_OK;
}

/* Parse a decimal field at *pos (1..10 digits, <= UINT32_MAX); advances *pos. */
static int hil_feed_number(const char *text, uint32_t len, uint32_t *pos, uint32_t *value)
{
    uint64_t acc = 0u;
    uint32_t digits = 0u;
    while (*pos < len && text[*pos] >= '0' && text[*pos] <= '9') {
        acc = acc * 10u + (uint64_t)(text[*pos] - '0');
        digits++;
        (*pos)++;
        if (digits > 10u || acc > UINT32_MAX) {
            return 0;
        }
    }
    *value = (uint32_t)acc;
    return digits > 0u;
}

static hil_feed_kind_t hil_feed_parse(hil_feed_t *feed, hil_feed_record_t *record)
{
    const char *text = feed->line;
    uint32_t len = feed->len;
    if (len == 1u && text[0] == 'E') {
        feed->records++;
        return HIL_FEED_END;
    }
    uint32_t pos = 2u;
    uint32_t code = 0u;
    uint32_t gps_bytes = 0u;
    if (len < 5u || text[0] != 'S' || text[1] != ' ' || !hil_feed_number(text, len, &pos, &code) ||
        pos >= len || text[pos] != ' ') {
        return HIL_FEED_NONE;
    }
    pos++;
    if (!hil_feed_number(text, len, &pos, &gps_bytes) || pos != len || code > feed->max_code) {
        return HIL_FEED_NONE;
    }
    record->code = (uint16_t)code;
    record->gps_bytes = gps_bytes;
    feed->records++;
    return HIL_FEED_SAMPLE;
}

hil_feed_kind_t hil_feed_push(hil_feed_t *feed, uint8_t byte, hil_feed_record_t *record)
{
    if (byte == '\r') {
        return HIL_FEED_NONE;
    }
    if (byte != '\n') {
        if (feed->len < HIL_FEED_LINE_MAX) {
            feed->line[feed->len] = (char)byte;
        }
        if (feed->len <= HIL_FEED_LINE_MAX) {
            feed->len++;
        }
        return HIL_FEED_NONE;
    }
    hil_feed_kind_t kind = HIL_FEED_NONE;
    if (feed->len > HIL_FEED_LINE_MAX) {
        feed->overlong++;
        feed->rejected++;
    } else if (feed->len > 0u) {
        kind = hil_feed_parse(feed, record);
        if (kind == HIL_FEED_NONE) {
            feed->rejected++;
        }
    }
    feed->len = 0u;
    return kind;
}
