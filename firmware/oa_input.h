/*
 * oa_input.h - the GPS input chain's set-up: line reader (oa_line) -> sentence parser
 * (oa_nmea) -> epoch alignment (oa_align), initialised the one same way for the core
 * (oa_app) and every host tool that runs the chain or its front (replay, import, nmea, bench,
 * the conformance bench and the fuzzer), so a tool cannot read the receiver's bytes with other
 * settings than the board.
 *
 * Set-up only: the three modules keep their own state, counters and calls (oa_line_feed,
 * oa_nmea_parse, oa_align_sentence); their handles and the line buffer are the caller's (no
 * heap). Integer-only, like the rest of firmware/.
 */
#ifndef OA_INPUT_H
#define OA_INPUT_H

#include <stddef.h>
#include <stdint.h>

#include "oa_align.h"
#include "oa_err.h"
#include "oa_line.h"
#include "oa_nmea.h"

/* The chain's handles, caller-owned. nmea or align NULL: a caller that runs only the front of
 * the chain (the importer's line check runs the reader alone, the bench no alignment); line
 * NULL likewise (the replay's own look at sentences is the parser alone). */
typedef struct {
    oa_line_t *line;
    char *line_buf;       /* the reader's buffer: at least max_len + 1 bytes (OA_NMEA_LINE_MAX + 1 holds the default) */
    size_t line_buf_size;
    oa_nmea_t *nmea;
    oa_align_t *align;
} oa_input_t;

/* Initialise each handle in in that is not NULL, from its configuration or, for a NULL one, its
 * module's defaults (the board's). The line configuration's buffer fields are ignored (the
 * chain's line_buf is used); sample_rate_hz, when not 0, is the alignment's tick rate (the core's
 * sample rate) over the configuration's. The first module's error (OA_ERR_INVAL: a
 * configuration out of range, a line buffer shorter than max_len + 1), with handles before it
 * initialised. */
oa_err_t oa_input_init(const oa_input_t *in, const oa_line_config_t *line, const oa_nmea_config_t *nmea,
                       const oa_align_config_t *align, uint32_t sample_rate_hz);

#endif /* OA_INPUT_H */
