/*
 * hil_feed.h - the hardware-in-the-loop sample feed: a recorded log's ADC codes arrive as
 * text records on a UART (USART3 on the board) instead of from the ADC.
 *
 * Host -> board, one record per LF-terminated line:
 *   "S <code> <gps_bytes>"  one accelerometer sample; <gps_bytes> is how many bytes the host
 *                           has written to the GPS UART before this sample in the log, so
 *                           the board holds the sample until it has received exactly those
 *                           (the app stamps a line with the samples processed before it);
 *   "E"                     end of the log: report and stop.
 * Board -> host: "#HIL READY" once the UARTs are on, "A <index> <cost>" after sample <index>
 * has been processed (<cost>: TIM5 counts of that step), "#END ..." last. docs/firmware.md has the full protocol.
 *
 * Board-independent (no register access): the parser is compiled into host tests too.
 */
#ifndef HIL_FEED_H
#define HIL_FEED_H

#include <stdint.h>

#include "oa_err.h"

#define HIL_FEED_LINE_MAX 32

typedef enum {
    HIL_FEED_NONE = 0, /* no complete record yet */
    HIL_FEED_SAMPLE,   /* record.code / record.gps_bytes are valid */
    HIL_FEED_END       /* "E" */
} hil_feed_kind_t;

typedef struct {
    uint16_t code;
    uint32_t gps_bytes;
} hil_feed_record_t;

typedef struct {
    uint16_t max_code; /* largest accepted ADC code (4095 for 12 bits) */
} hil_feed_config_t;

/* Caller-owned parser state and its counters. */
typedef struct {
    char line[HIL_FEED_LINE_MAX];
    uint32_t len;
    uint16_t max_code;
    uint32_t records;        /* records accepted */
    uint32_t rejected;       /* lines that were not a valid record (counted, dropped) */
    uint32_t overlong;       /* lines longer than HIL_FEED_LINE_MAX (counted in rejected too) */
} hil_feed_t;

/* 12-bit codes. */
void hil_feed_default_config(hil_feed_config_t *cfg);

/* Reset the parser. OA_ERR_INVAL for a NULL argument. */
oa_err_t hil_feed_init(hil_feed_t *feed, const hil_feed_config_t *cfg);

/* Feed one byte; returns the kind of record it completed (and fills *record for a sample).
 * CR is ignored; a malformed line is counted in feed->rejected and yields HIL_FEED_NONE. */
hil_feed_kind_t hil_feed_push(hil_feed_t *feed, uint8_t byte, hil_feed_record_t *record);

#endif /* HIL_FEED_H */
