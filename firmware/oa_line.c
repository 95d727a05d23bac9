/*
 * oa_line.c - byte-at-a-time NMEA line reader.
 */
#include "oa_line.h"

#include <string.h>

enum {
    ST_HUNT = 0, /* between lines, nothing discarded yet: junk here is counted */
    ST_DISCARD,  /* after a rejection: skip silently to the next '$' */
    ST_AIS,      /* inside a '!' line: skip to LF */
    ST_BODY,     /* between '$' and '*' */
    ST_HEX,      /* after '*': the two checksum digits */
    ST_CR_BODY,  /* a CR arrived before any '*': only LF may follow */
    ST_CR_HEX    /* a CR arrived after the '*': only LF may follow */
};

static const char *const reject_names[OA_LINE_REJ_COUNT] = {
    "none", "overlong", "non_printable", "bad_checksum", "missing_checksum",
    "no_dollar", "truncated", "bare_cr", "ais",
};

static void count(uint32_t *counter)
{
    if (*counter != UINT32_MAX) {
        (*counter)++;
    }
}

static void start_line(oa_line_t *r)
{
    r->buffer[0] = '$';
    r->len = 1;
    r->checksum = 0;
    r->given = 0;
    r->hex_digits = 0;
    r->state = ST_BODY;
}

/* Discard the current line: count the reason; a '$' that caused it starts the next line. */
static oa_line_event_t reject(oa_line_t *r, oa_line_reject_t reason, uint8_t byte)
{
    count(&r->counters.rejected[reason]);
    r->last_reject = reason;
    r->len = 0;
    if (byte == (uint8_t)'$') {
        start_line(r);
    } else if (byte == (uint8_t)'\n') {
        r->state = ST_HUNT;
    } else {
        r->state = ST_DISCARD;
    }
    return OA_LINE_REJECTED;
}

static int hex_value(uint8_t c)
{
    if (c >= (uint8_t)'0' && c <= (uint8_t)'9') {
        return c - (uint8_t)'0';
    }
    if (c >= (uint8_t)'A' && c <= (uint8_t)'F') {
        return c - (uint8_t)'A' + 10;
    }
    if (c >= (uint8_t)'a' && c <= (uint8_t)'f') {
        return c - (uint8_t)'a' + 10;
    }
    return -1;
}

static bool printable(uint8_t c)
{
    return c >= 0x20u && c <= 0x7Eu;
}

/* LF (possibly after CR): the line is complete; check it. */
static oa_line_event_t finish(oa_line_t *r, uint8_t byte)
{
    if (r->state == ST_BODY || r->state == ST_CR_BODY) {
        if (!r->allow_no_checksum) {
            return reject(r, OA_LINE_REJ_MISSING_CHECKSUM, byte);
        }
        count(&r->counters.no_checksum_accepted);
    } else if (r->hex_digits != 2u || r->given != r->checksum) {
        return reject(r, OA_LINE_REJ_BAD_CHECKSUM, byte);
    }
    r->buffer[r->len] = '\0';
    r->ready_len = r->len;
    r->len = 0;
    r->state = ST_HUNT;
    count(&r->counters.sentences);
    return OA_LINE_SENTENCE;
}

void oa_line_default_config(oa_line_config_t *cfg)
{
    cfg->buffer = NULL;
    cfg->buffer_size = 0;
    cfg->max_len = OA_NMEA_LINE_MAX;
    cfg->allow_no_checksum = OA_NMEA_ALLOW_NO_CHECKSUM != 0;
}

static oa_err_t check(const oa_line_config_t *cfg, oa_init_error_t *why)
{
    if (cfg->buffer == NULL) {
        OA_REFUSE(why, "oa_line", "buffer", "missing", NULL, 0, 0, OA_INIT_VALUE_NONE);
    }
    OA_CHECK_MIN(why, "oa_line", cfg, max_len, 6u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_line", cfg, max_len, 4096u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_line", cfg, buffer_size, (size_t)cfg->max_len + 1u, "max_len + 1", OA_INIT_VALUE_INT);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_line_check_config(const oa_line_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_line_init(oa_line_t *reader, const oa_line_config_t *cfg)
{
    if (reader == NULL || cfg == NULL || check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(reader, 0, sizeof *reader);
    reader->buffer = cfg->buffer;
    reader->buffer_size = cfg->buffer_size;
    reader->max_len = cfg->max_len;
    reader->allow_no_checksum = cfg->allow_no_checksum;
    reader->state = ST_HUNT;
    reader->last_reject = OA_LINE_REJ_NONE;
    return OA_OK;
}

/* One byte through the state machine; the caller counts it and clears ready_len. */
static oa_line_event_t step(oa_line_t *r, uint8_t byte)
{
    switch (r->state) {
    case ST_HUNT:
    case ST_DISCARD:
        if (byte == (uint8_t)'$') {
            start_line(r);
        } else if (byte == (uint8_t)'!') {
            r->state = ST_AIS;
            count(&r->counters.rejected[OA_LINE_REJ_AIS]);
            r->last_reject = OA_LINE_REJ_AIS;
            return OA_LINE_REJECTED;
        } else if (byte == (uint8_t)'\n' || byte == (uint8_t)'\r') {
            /* an empty line, or the CR of an LF-CR pair: carries nothing to lose */
            if (byte == (uint8_t)'\n') {
                r->state = ST_HUNT;
            }
        } else if (r->state == ST_HUNT) {
            return reject(r, OA_LINE_REJ_NO_DOLLAR, byte);
        }
        return OA_LINE_MORE;
    case ST_AIS:
        if (byte == (uint8_t)'$') {
            start_line(r);
        } else if (byte == (uint8_t)'\n') {
            r->state = ST_HUNT;
        }
        return OA_LINE_MORE;
    case ST_CR_BODY:
    case ST_CR_HEX:
        if (byte == (uint8_t)'\n') {
            return finish(r, byte);
        }
        if (byte == (uint8_t)'\r') {
            return OA_LINE_MORE; /* "\r\r\n" (telit-pls83-w): still one line end */
        }
        return reject(r, OA_LINE_REJ_BARE_CR, byte);
    default:
        break;
    }

    /* inside a line: ST_BODY or ST_HEX */
    if (byte == (uint8_t)'\n') {
        return finish(r, byte);
    }
    if (byte == (uint8_t)'\r') {
        r->state = r->state == ST_BODY ? (uint8_t)ST_CR_BODY : (uint8_t)ST_CR_HEX;
        return OA_LINE_MORE;
    }
    if (byte == (uint8_t)'$') {
        return reject(r, OA_LINE_REJ_TRUNCATED, byte);
    }
    if (!printable(byte)) {
        return reject(r, OA_LINE_REJ_NON_PRINTABLE, byte);
    }
    if (r->len >= r->max_len) {
        return reject(r, OA_LINE_REJ_OVERLONG, byte);
    }
    r->buffer[r->len++] = (char)byte;
    if (r->state == ST_BODY) {
        if (byte == (uint8_t)'*') {
            r->state = ST_HEX;
        } else {
            r->checksum ^= byte;
        }
        return OA_LINE_MORE;
    }
    int v = hex_value(byte);
    if (v < 0 || r->hex_digits >= 2u) {
        return reject(r, OA_LINE_REJ_BAD_CHECKSUM, byte);
    }
    r->given = (uint8_t)((r->given << 4) | (uint8_t)v);
    r->hex_digits++;
    return OA_LINE_MORE;
}

oa_line_event_t oa_line_feed(oa_line_t *r, uint8_t byte)
{
    count(&r->counters.bytes);
    r->ready_len = 0;
    return step(r, byte);
}

size_t oa_line_feed_bytes(oa_line_t *r, const uint8_t *bytes, size_t n, oa_line_event_t *event)
{
    oa_line_event_t ev = OA_LINE_MORE;
    size_t k = 0;
    if (n != 0u) {
        r->ready_len = 0;
    }
    while (k < n) {
        if (r->state == ST_BODY) {
            /* the body of a sentence, most of every byte: what step() does to a printable byte
             * other than '$' and '*' while the line has room (store it, XOR it, stay in the
             * body), without its dispatch; any other byte leaves the loop for step() */
            size_t room = (size_t)r->max_len - r->len; /* len <= max_len always */
            size_t stop = n - k < room ? n : k + room;
            char *dst = r->buffer + r->len;
            const char *const first = dst;
            uint8_t sum = r->checksum;
            while (k < stop) {
                const uint8_t b = bytes[k];
                if ((uint8_t)(b - 0x20u) > 0x5Eu || b == (uint8_t)'$' || b == (uint8_t)'*') {
                    break;
                }
                *dst++ = (char)b;
                sum ^= b;
                k++;
            }
            r->len = (uint16_t)(r->len + (size_t)(dst - first));
            r->checksum = sum;
            if (k == n) {
                break;
            }
        }
        ev = step(r, bytes[k]);
        k++;
        if (ev != OA_LINE_MORE) {
            break;
        }
    }
    /* the byte counter once per call, saturating as count() does */
    uint32_t room = UINT32_MAX - r->counters.bytes;
    r->counters.bytes += k < room ? (uint32_t)k : room;
    *event = ev;
    return k;
}

oa_line_event_t oa_line_end(oa_line_t *r)
{
    r->ready_len = 0;
    if (r->state == ST_BODY || r->state == ST_HEX) {
        return reject(r, OA_LINE_REJ_TRUNCATED, (uint8_t)'\n');
    }
    if (r->state == ST_CR_BODY || r->state == ST_CR_HEX) {
        return reject(r, OA_LINE_REJ_BARE_CR, (uint8_t)'\n');
    }
    r->state = ST_HUNT;
    return OA_LINE_MORE;
}

const char *oa_line_sentence(const oa_line_t *reader, size_t *len)
{
    if (reader->ready_len == 0u) {
        return NULL;
    }
    if (len != NULL) {
        *len = reader->ready_len;
    }
    return reader->buffer;
}

oa_line_reject_t oa_line_last_reject(const oa_line_t *reader)
{
    return reader->last_reject;
}

const oa_line_counters_t *oa_line_counters(const oa_line_t *reader)
{
    return &reader->counters;
}

const char *oa_line_reject_name(oa_line_reject_t reason)
{
    if ((unsigned)reason >= (unsigned)OA_LINE_REJ_COUNT) {
        return "unknown";
    }
    return reject_names[reason];
}
