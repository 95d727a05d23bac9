/*
 * bxcan_timing.h - the board-independent half of the bxCAN driver: bit timing from the
 * APB1 clock, and the packing of a frame into a transmit mailbox's four words.
 *
 * No register is touched here, so the host test suite compiles and checks this file
 * (tests/unit/test_stm32_can_timing.c); stm32_bxcan.c writes what it computes.
 *
 * Bit time = (1 + TS1 + TS2) time quanta of BRP / f_APB1 each; the sample point sits after
 * 1 + TS1 quanta. RM0033 ranges: BRP 1..1024, TS1 1..16, TS2 1..8, SJW 1..4.
 */
#ifndef BXCAN_TIMING_H
#define BXCAN_TIMING_H

#include <stdint.h>

#include "oa_can.h"
#include "oa_err.h"

typedef struct {
    uint32_t clock_hz;             /* APB1 clock feeding bxCAN */
    uint32_t bitrate;              /* wanted bit rate, bit/s */
    uint16_t sample_point_permille; /* wanted sample point (CiA 301: 875) */
} bxcan_timing_config_t;

/* One bit timing; brp/ts1/ts2/sjw as counts (not the register's minus-one codes). */
typedef struct {
    uint16_t brp;
    uint8_t ts1;
    uint8_t ts2;
    uint8_t sjw;
    uint16_t sample_point_permille; /* achieved, rounded */
    uint32_t btr;                   /* the BTR register value (loop-back/silent bits clear) */
} bxcan_timing_t;

/* The four words of a transmit mailbox, TXRQ clear (the driver sets it last). */
typedef struct {
    uint32_t tir;
    uint32_t tdtr;
    uint32_t tdlr;
    uint32_t tdhr;
} bxcan_mbox_words_t;

/* 30 MHz APB1, 500 kbit/s, 87.5 %. */
void bxcan_timing_default_config(bxcan_timing_config_t *cfg);

/* The exact timing (no bit-rate error) whose sample point is nearest the wanted one, ties
 * to more quanta per bit (finer re-synchronisation); TS2 >= 2 and SJW = min(4, TS2).
 * OA_ERR_INVAL when no BRP/TS1/TS2 gives the rate exactly or cfg is out of range. */
oa_err_t bxcan_timing_compute(const bxcan_timing_config_t *cfg, bxcan_timing_t *timing);

/* The free transmit mailbox to use given TSR (lowest of TME0..2), or OA_ERR_FULL. */
int bxcan_mbox_pick(uint32_t tsr);

/* Pack frame into mailbox words. OA_ERR_INVAL for dlc > 8 or an identifier wider than
 * 11 (standard) / 29 (extended) bits. */
oa_err_t bxcan_mbox_encode(const oa_can_frame_t *frame, bxcan_mbox_words_t *words);

/* Error state from ESR: 0 error-active, 1 warning, 2 passive, 3 bus-off. */
int bxcan_esr_state(uint32_t esr);

#endif /* BXCAN_TIMING_H */
