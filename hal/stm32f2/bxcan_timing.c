/*
 * bxcan_timing.c - bxCAN bit timing and mailbox packing (no register access).
 */
#include "bxcan_timing.h"

#include <stddef.h>

#define BXCAN_BRP_MAX 1024u
#define BXCAN_TS1_MAX 16u
#define BXCAN_TS2_MAX 8u
/* The hardware allows TS2 = 1, but then SJW is 1 quantum too: too little re-synchronisation
 * for a bus of cheap oscillators, so (as the Linux kernel's algorithm) TS2 >= 2. */
#define BXCAN_TS2_MIN 2u
#define BXCAN_SJW_MAX 4u
#define BXCAN_TQ_MIN 8u  /* below 8 quanta the sample point cannot be placed usefully */
#define BXCAN_TQ_MAX 25u /* 1 + 16 + 8 */

void bxcan_timing_default_config(bxcan_timing_config_t *cfg)
{
    cfg->clock_hz = 30000000u;
    cfg->bitrate = 500000u;
    cfg->sample_point_permille = 875u;
}

static uint32_t bxcan_abs_diff(uint32_t a, uint32_t b)
{
    return a > b ? a - b : b - a;
}

oa_err_t bxcan_timing_compute(const bxcan_timing_config_t *cfg, bxcan_timing_t *timing)
{
    if (cfg == NULL || timing == NULL || cfg->bitrate == 0u || cfg->clock_hz < cfg->bitrate ||
        cfg->sample_point_permille < 500u || cfg->sample_point_permille > 950u) {
        return OA_ERR_INVAL;
    }
    /* Sample-point error of a candidate as the exact fraction err_num / tq (permille):
     * compared by cross-multiplying, so no rounding decides between two candidates. */
    uint32_t best_num = UINT32_MAX;
    uint32_t best_tq = 1u;
    for (uint32_t tq = BXCAN_TQ_MAX; tq >= BXCAN_TQ_MIN; tq--) {
        /* bitrate * tq above the clock gives no prescaler; below it the product fits 32 bits,
         * so the divisions are the M3's own, not 64-bit library calls */
        if (cfg->bitrate > cfg->clock_hz / tq) {
            continue;
        }
        uint32_t per_bit = cfg->bitrate * tq;
        if (cfg->clock_hz % per_bit != 0u) {
            continue;
        }
        uint32_t brp = cfg->clock_hz / per_bit;
        if (brp > BXCAN_BRP_MAX) { /* >= 1: per_bit <= clock_hz */
            continue;
        }
        for (uint32_t ts2 = BXCAN_TS2_MIN; ts2 <= BXCAN_TS2_MAX; ts2++) {
            if (tq < ts2 + 2u) {
                break;
            }
            uint32_t ts1 = tq - 1u - ts2;
            if (ts1 > BXCAN_TS1_MAX) {
                continue;
            }
            uint32_t num = bxcan_abs_diff((1u + ts1) * 1000u, (uint32_t)cfg->sample_point_permille * tq);
            /* strict: on a tie the larger tq (found first) stays */
            if ((uint64_t)num * best_tq < (uint64_t)best_num * tq) {
                best_num = num;
                best_tq = tq;
                timing->brp = (uint16_t)brp;
                timing->ts1 = (uint8_t)ts1;
                timing->ts2 = (uint8_t)ts2;
                timing->sjw = (uint8_t)(ts2 < BXCAN_SJW_MAX ? ts2 : BXCAN_SJW_MAX);
                timing->sample_point_permille = (uint16_t)(((1u + ts1) * 1000u + tq / 2u) / tq);
            }
        }
    }
    if (best_num == UINT32_MAX) {
        return OA_ERR_INVAL;
    }
    timing->btr = ((uint32_t)(timing->sjw - 1u) << 24) | ((uint32_t)(timing->ts2 - 1u) << 20) |
                  ((uint32_t)(timing->ts1 - 1u) << 16) | (uint32_t)(timing->brp - 1u);
    return OA_OK;
}

int bxcan_mbox_pick(uint32_t tsr)
{
    for (int box = 0; box < 3; box++) {
        if ((tsr & (1u << (26 + box))) != 0u) {
            return box;
        }
    }
    return OA_ERR_FULL;
}

oa_err_t bxcan_mbox_encode(const oa_can_frame_t *frame, bxcan_mbox_words_t *words)
{
    if (frame == NULL || words == NULL || frame->dlc > 8u) {
        return OA_ERR_INVAL;
    }
    if (frame->extended != 0u) {
        if (frame->id > 0x1FFFFFFFu) {
            return OA_ERR_INVAL;
        }
        words->tir = (frame->id << 3) | (1u << 2); /* EXID, IDE */
    } else {
        if (frame->id > 0x7FFu) {
            return OA_ERR_INVAL;
        }
        words->tir = frame->id << 21; /* STID */
    }
    words->tdtr = frame->dlc;
    uint32_t lo = 0u;
    uint32_t hi = 0u;
    for (unsigned i = 0; i < 4u; i++) {
        if (i < frame->dlc) {
            lo |= (uint32_t)frame->data[i] << (8u * i);
        }
        if (i + 4u < frame->dlc) {
            hi |= (uint32_t)frame->data[i + 4u] << (8u * i);
        }
    }
    words->tdlr = lo;
    words->tdhr = hi;
    return OA_OK;
}

int bxcan_esr_state(uint32_t esr)
{
    if ((esr & (1u << 2)) != 0u) {
        return 3;
    }
    if ((esr & (1u << 1)) != 0u) {
        return 2;
    }
    if ((esr & 1u) != 0u) {
        return 1;
    }
    return 0;
}
