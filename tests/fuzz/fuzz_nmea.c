/*
 * fuzz_nmea.c - libFuzzer target over the whole NMEA input path: line reader, parsers,
 * epoch alignment, fed byte by byte as the UART ring would.
 *
 * Besides "no crash, no UB, no leak" (ASan + UBSan), it checks the invariants the modules
 * promise: every line ends in exactly one counted outcome, an accepted sentence is at
 * most max_len bytes of printable ASCII starting with '$', a failed parse leaves its
 * output cleared, and the epoch count never goes backwards. The first input byte picks
 * the policy (checksum optional or not, a short max_len) so both paths get explored.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "oa_align.h"
#include "oa_input.h"
#include "oa_line.h"
#include "oa_nmea.h"

#define CHECK(cond) \
    do { \
        if (!(cond)) { \
            abort(); \
        } \
    } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0) {
        return 0;
    }
    static char buf[OA_NMEA_LINE_MAX + 1];
    oa_line_config_t lcfg;
    oa_line_t reader;
    oa_line_default_config(&lcfg);
    lcfg.allow_no_checksum = (data[0] & 1u) != 0;
    if ((data[0] & 2u) != 0) {
        lcfg.max_len = 40;
    }
    oa_nmea_t parser;
    oa_align_t align;
    /* the core's set-up (oa_input), with the reader's options the first byte picks */
    const oa_input_t chain = {&reader, buf, sizeof buf, &parser, &align};
    CHECK(oa_input_init(&chain, &lcfg, NULL, NULL, 0) == OA_OK);

    uint32_t tick = 0, epochs = 0, events = 0;
    oa_gps_obs_t obs;
    static const oa_nmea_sentence_t zero;
    for (size_t i = 1; i < size; i++) {
        if (data[i] == 0x01u) {
            tick++; /* a sample boundary, as the main loop interleaves them */
            if ((tick & 7u) == 0u && oa_align_pps(&align, tick, &obs) == 1) {
                CHECK(obs.epoch == epochs);
                epochs++;
            }
        }
        oa_line_event_t ev = oa_line_feed(&reader, data[i]);
        if (ev == OA_LINE_REJECTED) {
            events++;
            CHECK(oa_line_last_reject(&reader) > OA_LINE_REJ_NONE && oa_line_last_reject(&reader) < OA_LINE_REJ_COUNT);
            CHECK(oa_line_sentence(&reader, NULL) == NULL);
        } else if (ev == OA_LINE_SENTENCE) {
            events++;
            size_t len = 0;
            const char *s = oa_line_sentence(&reader, &len);
            CHECK(s != NULL && len >= 1u && len <= lcfg.max_len && s[0] == '$' && s[len] == '\0');
            for (size_t k = 0; k < len; k++) {
                CHECK(s[k] >= 0x20 && s[k] <= 0x7E);
            }
            oa_nmea_sentence_t out;
            oa_err_t err = oa_nmea_parse(&parser, s, len, &out);
            if (err != OA_OK) {
                CHECK(err == OA_ERR_SYNTAX || err == OA_ERR_UNSUPPORTED);
                CHECK(memcmp(&out, &zero, sizeof out) == 0);
                continue;
            }
            CHECK(out.type > OA_NMEA_NONE && out.type < OA_NMEA_TYPE_COUNT);
            int r = oa_align_sentence(&align, &out, tick, &obs);
            if (r == 1) {
                CHECK(obs.epoch == epochs);
                CHECK(obs.obs_tick <= obs.receive_tick);
                epochs++;
            }
        }
    }
    /* the end of the input: a line still open (no LF, or a CR alone last) is counted */
    if (oa_line_end(&reader) == OA_LINE_REJECTED) {
        events++;
        CHECK(oa_line_last_reject(&reader) == OA_LINE_REJ_BARE_CR || oa_line_last_reject(&reader) == OA_LINE_REJ_TRUNCATED);
    }
    CHECK(oa_line_end(&reader) == OA_LINE_MORE);
    if (oa_align_flush(&align, &obs) == 1) {
        CHECK(obs.epoch == epochs);
    }
    const oa_line_counters_t *lc = oa_line_counters(&reader);
    uint64_t outcomes = lc->sentences;
    for (int r = 1; r < OA_LINE_REJ_COUNT; r++) {
        outcomes += lc->rejected[r];
    }
    CHECK(outcomes == events);
    CHECK(lc->bytes == size - 1u);
    const oa_nmea_counters_t *nc = oa_nmea_counters(&parser);
    uint64_t parsed = 0;
    for (int t = 1; t < OA_NMEA_TYPE_COUNT; t++) {
        parsed += nc->parsed[t];
    }
    for (int r = 1; r < OA_NMEA_REJ_COUNT; r++) {
        parsed += nc->rejected[r];
    }
    CHECK(parsed == lc->sentences);
    return 0;
}
