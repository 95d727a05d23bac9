/*
 * ref_can_v1.h - the reference for the packing tests: firmware/oa_can.c as it was before issue 16's
 * rewrite (Q32 -> decimal through the 128-bit helpers, bit-by-bit put_bits, bitwise CRC-8),
 * public functions renamed v1_* and made static. The tests compare the
 * new encoders byte for byte against it; it is test code, never linked into the firmware.
 */
#ifndef REF_CAN_V1_H
#define REF_CAN_V1_H

#include <stddef.h>

#include "oa_can.h"
#include "oa_fix.h"

/* oa_q32_to_decimal as it was: the signed 128-bit product, rounded on the words. */
static int64_t v1_q32_to_decimal(oa_q32_t a, uint8_t scale, uint32_t *flags)
{
    int64_t p = 1;
    for (uint8_t i = 0; i < scale && i < 18u; i++) {
        p *= 10;
    }
    return oa_i128_shr_round(oa_i128_mul64(a, p), OA_Q32_FRAC, flags);
}
static uint8_t v1_can_crc8_j1850(const uint8_t *data, size_t len);

#define v1_STD_ID_MAX 0x7FFu
#define v1_J1939_SA_MAX 253u
#define v1_J1939_PRIORITY_MAX 7u

/* The common tail of every 11-bit frame. */
#define v1_SATURATED_BIT 48u
#define v1_COUNTER_BIT 52u
#define v1_COUNTER_SIZE 4u
#define v1_CRC_BYTE 7u

/* One frame being packed. */
typedef struct {
    oa_can_frame_t *frame;
    bool saturated;
} v1_packer_t;

/* Counters stop at UINT32_MAX rather than wrap back to small numbers. */
static void v1_count_one(uint32_t *counter)
{
    if (*counter < UINT32_MAX) {
        (*counter)++;
    }
}

static void v1_put_bits(uint8_t *data, unsigned start, unsigned size, uint64_t raw)
{
    for (unsigned i = 0; i < size && i < 64u; i++) {
        unsigned bit = start + i;
        if (bit >= 64u) {
            break;
        }
        if (((raw >> i) & 1u) != 0u) {
            data[bit / 8u] = (uint8_t)(data[bit / 8u] | (1u << (bit % 8u)));
        }
    }
}

/* One signal of an 11-bit frame, as a table row: where it sits, and where its value is in
 * the input struct (oa_solution_t or oa_can_diag_t). The frames are packed by one loop over
 * their rows (v1_pack_rows) instead of a call sequence per frame: the 64-bit arguments are set
 * up in one place. */
enum {
    v1_SIG_SIGNED = 1u << 0, /* two's complement; else unsigned */
    v1_SIG_COUNT = 1u << 1,  /* a uint32_t counter (saturates in its field); else a Q32 value */
    v1_SIG_HALF = 1u << 2    /* Q32 rows: the factor is 2 x 10^-decimals per bit */
};
typedef struct {
    uint8_t start;    /* first bit, Intel (little-endian) order */
    uint8_t size;     /* bits, 1..32 */
    uint8_t flags;    /* SIG_* */
    uint8_t decimals; /* Q32 rows: the factor is 10^-decimals per bit */
    uint8_t offset;   /* offsetof the value in the input struct */
} v1_signal_row_t;

/* Clamp v into the raw range of a size-bit signal (signed or not) and place it. */
static void v1_put_signal(v1_packer_t *p, unsigned start, unsigned size, bool is_signed, int64_t v)
{
    int64_t hi = is_signed ? ((int64_t)1 << (size - 1u)) - 1 : ((int64_t)1 << size) - 1;
    int64_t lo = is_signed ? -((int64_t)1 << (size - 1u)) : 0;
    if (v > hi) {
        v = hi;
        p->saturated = true;
    } else if (v < lo) {
        v = lo;
        p->saturated = true;
    }
    uint64_t mask = ((uint64_t)1 << size) - 1u;
    v1_put_bits(p->frame->data, start, size, (uint64_t)v & mask);
}

/* Every row of a frame, in order: a Q32 physical value rounded once to 10^-decimals per bit
 * (v1_q32_to_decimal), or a counter; each clamped to its field. */
static void v1_pack_rows(v1_packer_t *p, const v1_signal_row_t *rows, unsigned n, const void *input)
{
    const uint8_t *base = input; /* read by __builtin_memcpy: no alignment or aliasing assumption, and inlined
                                  * even where -ffreestanding turns memcpy into a call */
    for (unsigned i = 0; i < n; i++) {
        const v1_signal_row_t *r = &rows[i];
        int64_t v;
        if ((r->flags & v1_SIG_COUNT) != 0u) {
            uint32_t count;
            __builtin_memcpy(&count, base + r->offset, sizeof count);
            v = (int64_t)count;
        } else {
            oa_q32_t q;
            __builtin_memcpy(&q, base + r->offset, sizeof q);
            if ((r->flags & v1_SIG_HALF) != 0u) {
                /* truncating toward zero drops 2^-33 of an odd q: the rounding boundaries
                 * are even multiples of 2^-33 m, so the one rounding below decides the same */
                q /= 2;
            }
            uint32_t fix_flags = 0;
            v = v1_q32_to_decimal(q, r->decimals, &fix_flags);
            if (fix_flags != 0u) {
                p->saturated = true;
            }
        }
        v1_put_signal(p, r->start, r->size, (r->flags & v1_SIG_SIGNED) != 0u, v);
    }
}

static bool v1_begin(oa_can_t *can, const void *input, oa_can_frame_t *frame, v1_packer_t *p)
{
    if (can == NULL) {
        return false;
    }
    if (input == NULL || frame == NULL) {
        v1_count_one(&can->rejected_calls);
        return false;
    }
    *frame = (oa_can_frame_t){0};
    frame->dlc = 8;
    p->frame = frame;
    p->saturated = false;
    return true;
}

/* Saturated bit, counter, CRC: the last step before a frame leaves. */
static void v1_finish(oa_can_t *can, oa_can_msg_t msg, v1_packer_t *p)
{
    oa_can_frame_t *frame = p->frame;
    frame->id = (uint32_t)can->cfg.base_id + (uint32_t)msg;
    frame->extended = 0;
    v1_put_bits(frame->data, v1_SATURATED_BIT, 1u, p->saturated ? 1u : 0u);
    v1_put_bits(frame->data, v1_COUNTER_BIT, v1_COUNTER_SIZE, can->counter[msg]);
    can->counter[msg] = (uint8_t)((can->counter[msg] + 1u) & 0x0Fu);
    frame->data[v1_CRC_BYTE] = v1_can_crc8_j1850(frame->data, v1_CRC_BYTE);
    v1_count_one(&can->frames_packed);
    if (p->saturated) {
        v1_count_one(&can->saturated_frames);
    }
}

/* v1_begin, the rows, v1_finish: a whole 11-bit frame of the table kind. */
static oa_err_t v1_pack_frame(oa_can_t *can, oa_can_msg_t msg, const v1_signal_row_t *rows, unsigned n,
                           const void *input, oa_can_frame_t *frame)
{
    v1_packer_t p;
    if (!v1_begin(can, input, frame, &p)) {
        return OA_ERR_INVAL;
    }
    v1_pack_rows(&p, rows, n, input);
    v1_finish(can, msg, &p);
    return OA_OK;
}

#define v1_SOL(field) ((uint8_t)offsetof(oa_solution_t, field))
#define v1_DIAG(field) ((uint8_t)offsetof(oa_can_diag_t, field))

static const v1_signal_row_t v1_motion_rows[] = {
    {0u, 24u, v1_SIG_SIGNED, 3u, v1_SOL(speed_mps)},
    {24u, 16u, v1_SIG_SIGNED, 3u, v1_SOL(accel_mps2)},
};
/* DistanceSigma is 2 m per bit (0..131 070 m): the sigma integrates the speed sigma, 2.2 km
 * an hour GPS-aided and 3.8 km with a 60 s outage every 1000 s (car-highway), so a day's 91 km
 * fits where 0.01 m per bit (655.35 m) saturated after 17 minutes (issue 14 item 3). */
static const v1_signal_row_t v1_distance_rows[] = {
    {0u, 32u, v1_SIG_SIGNED, 2u, v1_SOL(distance_m)},
    {32u, 16u, v1_SIG_HALF, 0u, v1_SOL(distance_sigma_m)},
};
static const v1_signal_row_t v1_estimator_rows[] = {
    {0u, 20u, v1_SIG_SIGNED, 4u, v1_SOL(bias_mps2)},
    {20u, 16u, 0u, 3u, v1_SOL(speed_sigma_mps)},
    {36u, 12u, v1_SIG_COUNT, 0u, v1_SOL(resets)},
};
/* Epochs 17 bits (36.4 h at the aligner's one epoch per UTC second; 16 bits held 18.2 h),
 * the bit from BiasRate (11 bits, +-0.1023 m/s^3: the thesis' -0.008 with 12x headroom). */
static const v1_signal_row_t v1_aiding_rows[] = {
    {0u, 20u, v1_SIG_SIGNED, 3u, v1_SOL(gps_speed_mps)},
    {20u, 17u, v1_SIG_COUNT, 0u, v1_SOL(epochs)},
    {37u, 11u, v1_SIG_SIGNED, 4u, v1_SOL(bias_rate_mps3)},
};
static const v1_signal_row_t v1_diag_rows[] = {
    {0u, 16u, v1_SIG_COUNT, 0u, v1_DIAG(rejected_lines)},
    {16u, 8u, v1_SIG_COUNT, 0u, v1_DIAG(ring_overruns)},
    {24u, 8u, v1_SIG_COUNT, 0u, v1_DIAG(sample_gaps)},
    {32u, 8u, v1_SIG_COUNT, 0u, v1_DIAG(can_send_failures)},
    {40u, 8u, v1_SIG_COUNT, 0u, v1_DIAG(gps_rejected)},
};
/* Every offset must fit the row's uint8_t. */
_Static_assert(sizeof(oa_solution_t) <= 256u && sizeof(oa_can_diag_t) <= 256u, "v1_signal_row_t.offset is 8 bits");

#define v1_ROWS(t) (t), (unsigned)(sizeof(t) / sizeof((t)[0]))




static oa_err_t v1_can_pack_motion(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    v1_packer_t p;
    if (!v1_begin(can, sol, frame, &p)) {
        return OA_ERR_INVAL;
    }
    v1_pack_rows(&p, v1_ROWS(v1_motion_rows), sol);
    if (sol->status > 0xFFu) {
        p.saturated = true; /* a status bit the frame cannot carry */
    }
    uint32_t status = sol->status & 0xFFu;
    if (p.saturated) {
        status |= OA_STATUS_SATURATED;
    }
    v1_put_bits(frame->data, 40u, 8u, status);
    v1_finish(can, OA_CAN_MSG_MOTION, &p);
    return OA_OK;
}

static oa_err_t v1_can_pack_distance(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    return v1_pack_frame(can, OA_CAN_MSG_DISTANCE, v1_ROWS(v1_distance_rows), sol, frame);
}

static oa_err_t v1_can_pack_estimator(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    return v1_pack_frame(can, OA_CAN_MSG_ESTIMATOR, v1_ROWS(v1_estimator_rows), sol, frame);
}

static oa_err_t v1_can_pack_aiding(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    return v1_pack_frame(can, OA_CAN_MSG_AIDING, v1_ROWS(v1_aiding_rows), sol, frame);
}

static oa_err_t v1_can_pack_diag(oa_can_t *can, const oa_can_diag_t *counters, oa_can_frame_t *frame)
{
    return v1_pack_frame(can, OA_CAN_MSG_DIAG, v1_ROWS(v1_diag_rows), counters, frame);
}

static oa_err_t v1_can_pack_j1939_vds(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    if (can == NULL) {
        return OA_ERR_INVAL;
    }
    if (!can->cfg.j1939) {
        v1_count_one(&can->rejected_calls);
        return OA_ERR_UNSUPPORTED;
    }
    v1_packer_t p;
    if (!v1_begin(can, sol, frame, &p)) {
        return OA_ERR_INVAL;
    }
    /* km/h * 256 = m/s * 921.6 = m/s * 9216 / 10: one product, one rounded quotient. */
    uint32_t fix_flags = 0;
    oa_q32_t speed = oa_q32_abs(sol->speed_mps);
    int64_t raw = oa_i128_div64(oa_i128_mul64(speed, 9216), (int64_t)10 << OA_Q32_FRAC, &fix_flags);
    if (fix_flags != 0u || raw > (int64_t)OA_CAN_J1939_SPEED_MAX_RAW) {
        raw = OA_CAN_J1939_SPEED_MAX_RAW;
        p.saturated = true;
    }
    frame->id = ((uint32_t)can->cfg.j1939_priority << 26) | ((uint32_t)OA_CAN_J1939_PGN_VDS << 8) |
                can->cfg.j1939_source_address;
    frame->extended = 1;
    /* four little-endian 16-bit words, byte-aligned: stored directly, not bit by bit */
    const uint16_t words[4] = {OA_CAN_J1939_NOT_AVAILABLE, /* SPN 165 compass bearing */
                               (uint16_t)raw,              /* SPN 517 nav. speed (<= 0xFAFF) */
                               OA_CAN_J1939_NOT_AVAILABLE, /* SPN 583 pitch */
                               OA_CAN_J1939_NOT_AVAILABLE}; /* SPN 580 altitude */
    for (size_t i = 0; i < 4u; i++) {
        frame->data[2u * i] = (uint8_t)(words[i] & 0xFFu);
        frame->data[2u * i + 1u] = (uint8_t)(words[i] >> 8);
    }
    v1_count_one(&can->frames_packed);
    if (p.saturated) {
        v1_count_one(&can->saturated_frames);
    }
    return OA_OK;
}

static uint8_t v1_can_crc8_j1850(const uint8_t *data, size_t len)
{
    uint8_t crc = 0xFFu;
    if (data == NULL) {
        return (uint8_t)(crc ^ 0xFFu);
    }
    for (size_t i = 0; i < len; i++) {
        crc ^= data[i];
        for (unsigned b = 0; b < 8u; b++) {
            unsigned shifted = (unsigned)crc << 1;
            crc = (uint8_t)(((crc & 0x80u) != 0u ? shifted ^ 0x1Du : shifted) & 0xFFu);
        }
    }
    return (uint8_t)(crc ^ 0xFFu);
}

#endif /* REF_CAN_V1_H */
