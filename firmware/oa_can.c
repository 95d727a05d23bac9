/*
 * oa_can.c - packing of the docs/can/oneaxis.dbc frames.
 *
 * A signal is Q32 -> integer raw value (one exact rounding: oa_q32_to_decimal for the
 * decimal factors, a 128-bit product and quotient for J1939's 1/256 km/h) -> clamp to the
 * signal's raw range -> bits. Clamping marks the frame's Saturated bit; nothing wraps.
 * The bit positions here and the SG_ lines of the DBC are checked against each other by
 * tests/output (canmatrix decodes what this file packs).
 */
#include "oa_can.h"

#include <stddef.h>

#include "oa_fix.h"

#define STD_ID_MAX 0x7FFu
#define J1939_SA_MAX 253u
#define J1939_PRIORITY_MAX 7u

/* The common tail of every 11-bit frame. */
#define SATURATED_BIT 48u
#define COUNTER_BIT 52u
#define COUNTER_SIZE 4u
#define CRC_BYTE 7u

/* One frame being packed. */
typedef struct {
    oa_can_frame_t *frame;
    bool saturated;
} packer_t;

/* Counters stop at UINT32_MAX rather than wrap back to small numbers. */
static void count_one(uint32_t *counter)
{
    if (*counter < UINT32_MAX) {
        (*counter)++;
    }
}

static void put_bits(uint8_t *data, unsigned start, unsigned size, uint64_t raw)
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
 * their rows (pack_rows) instead of a call sequence per frame: the 64-bit arguments are set
 * up in one place. */
enum {
    SIG_SIGNED = 1u << 0, /* two's complement; else unsigned */
    SIG_COUNT = 1u << 1,  /* a uint32_t counter (saturates in its field); else a Q32 value */
    SIG_HALF = 1u << 2    /* Q32 rows: the factor is 2 x 10^-decimals per bit */
};
typedef struct {
    uint8_t start;    /* first bit, Intel (little-endian) order */
    uint8_t size;     /* bits, 1..32 */
    uint8_t flags;    /* SIG_* */
    uint8_t decimals; /* Q32 rows: the factor is 10^-decimals per bit */
    uint8_t offset;   /* offsetof the value in the input struct */
} signal_row_t;

/* Clamp v into the raw range of a size-bit signal (signed or not) and place it. */
static void put_signal(packer_t *p, unsigned start, unsigned size, bool is_signed, int64_t v)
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
    put_bits(p->frame->data, start, size, (uint64_t)v & mask);
}

/* Every row of a frame, in order: a Q32 physical value rounded once to 10^-decimals per bit
 * (oa_q32_to_decimal), or a counter; each clamped to its field. */
static void pack_rows(packer_t *p, const signal_row_t *rows, unsigned n, const void *input)
{
    const uint8_t *base = input; /* read by __builtin_memcpy: no alignment or aliasing assumption, and inlined
                                  * even where -ffreestanding turns memcpy into a call */
    for (unsigned i = 0; i < n; i++) {
        const signal_row_t *r = &rows[i];
        int64_t v;
        if ((r->flags & SIG_COUNT) != 0u) {
            uint32_t count;
            __builtin_memcpy(&count, base + r->offset, sizeof count);
            v = (int64_t)count;
        } else {
            oa_q32_t q;
            __builtin_memcpy(&q, base + r->offset, sizeof q);
            if ((r->flags & SIG_HALF) != 0u) {
                /* truncating toward zero drops 2^-33 of an odd q: the rounding boundaries
                 * are even multiples of 2^-33 m, so the one rounding below decides the same */
                q /= 2;
            }
            uint32_t fix_flags = 0;
            v = oa_q32_to_decimal(q, r->decimals, &fix_flags);
            if (fix_flags != 0u) {
                p->saturated = true;
            }
        }
        put_signal(p, r->start, r->size, (r->flags & SIG_SIGNED) != 0u, v);
    }
}

static bool begin(oa_can_t *can, const void *input, oa_can_frame_t *frame, packer_t *p)
{
    if (can == NULL) {
        return false;
    }
    if (input == NULL || frame == NULL) {
        count_one(&can->rejected_calls);
        return false;
    }
    *frame = (oa_can_frame_t){0};
    frame->dlc = 8;
    p->frame = frame;
    p->saturated = false;
    return true;
}

/* Saturated bit, counter, CRC: the last step before a frame leaves. */
static void finish(oa_can_t *can, oa_can_msg_t msg, packer_t *p)
{
    oa_can_frame_t *frame = p->frame;
    frame->id = (uint32_t)can->cfg.base_id + (uint32_t)msg;
    frame->extended = 0;
    put_bits(frame->data, SATURATED_BIT, 1u, p->saturated ? 1u : 0u);
    put_bits(frame->data, COUNTER_BIT, COUNTER_SIZE, can->counter[msg]);
    can->counter[msg] = (uint8_t)((can->counter[msg] + 1u) & 0x0Fu);
    frame->data[CRC_BYTE] = oa_can_crc8_j1850(frame->data, CRC_BYTE);
    count_one(&can->frames_packed);
    if (p->saturated) {
        count_one(&can->saturated_frames);
    }
}

/* begin, the rows, finish: a whole 11-bit frame of the table kind. */
static oa_err_t pack_frame(oa_can_t *can, oa_can_msg_t msg, const signal_row_t *rows, unsigned n,
                           const void *input, oa_can_frame_t *frame)
{
    packer_t p;
    if (!begin(can, input, frame, &p)) {
        return OA_ERR_INVAL;
    }
    pack_rows(&p, rows, n, input);
    finish(can, msg, &p);
    return OA_OK;
}

#define SOL(field) ((uint8_t)offsetof(oa_solution_t, field))
#define DIAG(field) ((uint8_t)offsetof(oa_can_diag_t, field))

static const signal_row_t motion_rows[] = {
    {0u, 24u, SIG_SIGNED, 3u, SOL(speed_mps)},
    {24u, 16u, SIG_SIGNED, 3u, SOL(accel_mps2)},
};
/* DistanceSigma is 2 m per bit (0..131 070 m): the sigma integrates the speed sigma, 2.2 km
 * an hour GPS-aided and 3.8 km with a 60 s outage every 1000 s (car-highway), so a day's 91 km
 * fits where 0.01 m per bit (655.35 m) saturated after 17 minutes (issue 14 item 3). */
static const signal_row_t distance_rows[] = {
    {0u, 32u, SIG_SIGNED, 2u, SOL(distance_m)},
    {32u, 16u, SIG_HALF, 0u, SOL(distance_sigma_m)},
};
static const signal_row_t estimator_rows[] = {
    {0u, 20u, SIG_SIGNED, 4u, SOL(bias_mps2)},
    {20u, 16u, 0u, 3u, SOL(speed_sigma_mps)},
    {36u, 12u, SIG_COUNT, 0u, SOL(resets)},
};
/* Epochs 17 bits (36.4 h at the aligner's one epoch per UTC second; 16 bits held 18.2 h),
 * the bit from BiasRate (11 bits, +-0.1023 m/s^3: the thesis' -0.008 with 12x headroom). */
static const signal_row_t aiding_rows[] = {
    {0u, 20u, SIG_SIGNED, 3u, SOL(gps_speed_mps)},
    {20u, 17u, SIG_COUNT, 0u, SOL(epochs)},
    {37u, 11u, SIG_SIGNED, 4u, SOL(bias_rate_mps3)},
};
static const signal_row_t diag_rows[] = {
    {0u, 16u, SIG_COUNT, 0u, DIAG(rejected_lines)},
    {16u, 8u, SIG_COUNT, 0u, DIAG(ring_overruns)},
    {24u, 8u, SIG_COUNT, 0u, DIAG(sample_gaps)},
    {32u, 8u, SIG_COUNT, 0u, DIAG(can_send_failures)},
    {40u, 8u, SIG_COUNT, 0u, DIAG(gps_rejected)},
};
/* Every offset must fit the row's uint8_t. */
_Static_assert(sizeof(oa_solution_t) <= 256u && sizeof(oa_can_diag_t) <= 256u, "signal_row_t.offset is 8 bits");

#define ROWS(t) (t), (unsigned)(sizeof(t) / sizeof((t)[0]))

void oa_can_default_config(oa_can_config_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    cfg->base_id = OA_CAN_BASE_ID;
    cfg->j1939 = OA_CAN_J1939_ENABLE != 0;
    cfg->j1939_source_address = OA_CAN_J1939_SOURCE_ADDRESS;
    cfg->j1939_priority = OA_CAN_J1939_PRIORITY;
}

static oa_err_t check(const oa_can_config_t *cfg, oa_init_error_t *why)
{
    /* the messages use base_id .. base_id + OA_CAN_MSG_COUNT - 1, all 11-bit */
    OA_CHECK_MAX(why, "oa_can", cfg, base_id, STD_ID_MAX + 1u - (uint32_t)OA_CAN_MSG_COUNT,
                 "0x7FF - (OA_CAN_MSG_COUNT - 1)", OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_can", cfg, j1939_source_address, J1939_SA_MAX, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_can", cfg, j1939_priority, J1939_PRIORITY_MAX, NULL, OA_INIT_VALUE_INT);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_can_check_config(const oa_can_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_can_init(oa_can_t *can, const oa_can_config_t *cfg)
{
    if (can == NULL || cfg == NULL || check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    *can = (oa_can_t){0};
    can->cfg = *cfg;
    return OA_OK;
}

uint32_t oa_can_id(const oa_can_t *can, oa_can_msg_t msg)
{
    if (can == NULL || (unsigned)msg >= (unsigned)OA_CAN_MSG_COUNT) {
        return 0;
    }
    return (uint32_t)can->cfg.base_id + (uint32_t)msg;
}

oa_err_t oa_can_pack_motion(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    packer_t p;
    if (!begin(can, sol, frame, &p)) {
        return OA_ERR_INVAL;
    }
    pack_rows(&p, ROWS(motion_rows), sol);
    if (sol->status > 0xFFu) {
        p.saturated = true; /* a status bit the frame cannot carry */
    }
    uint32_t status = sol->status & 0xFFu;
    if (p.saturated) {
        status |= OA_STATUS_SATURATED;
    }
    put_bits(frame->data, 40u, 8u, status);
    finish(can, OA_CAN_MSG_MOTION, &p);
    return OA_OK;
}

oa_err_t oa_can_pack_distance(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    return pack_frame(can, OA_CAN_MSG_DISTANCE, ROWS(distance_rows), sol, frame);
}

oa_err_t oa_can_pack_estimator(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    return pack_frame(can, OA_CAN_MSG_ESTIMATOR, ROWS(estimator_rows), sol, frame);
}

oa_err_t oa_can_pack_aiding(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    return pack_frame(can, OA_CAN_MSG_AIDING, ROWS(aiding_rows), sol, frame);
}

oa_err_t oa_can_pack_diag(oa_can_t *can, const oa_can_diag_t *counters, oa_can_frame_t *frame)
{
    return pack_frame(can, OA_CAN_MSG_DIAG, ROWS(diag_rows), counters, frame);
}

oa_err_t oa_can_pack_j1939_vds(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    if (can == NULL) {
        return OA_ERR_INVAL;
    }
    if (!can->cfg.j1939) {
        count_one(&can->rejected_calls);
        return OA_ERR_UNSUPPORTED;
    }
    packer_t p;
    if (!begin(can, sol, frame, &p)) {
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
    count_one(&can->frames_packed);
    if (p.saturated) {
        count_one(&can->saturated_frames);
    }
    return OA_OK;
}

uint8_t oa_can_crc8_j1850(const uint8_t *data, size_t len)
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

bool oa_can_crc_ok(const oa_can_frame_t *frame)
{
    if (frame == NULL || frame->dlc != 8u || frame->extended != 0u) {
        return false;
    }
    return frame->data[CRC_BYTE] == oa_can_crc8_j1850(frame->data, CRC_BYTE);
}
