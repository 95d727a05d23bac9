/*
 * oa_can.c - packing of the docs/can/oneaxis.dbc frames.
 *
 * A signal is Q32 -> integer raw value (one exact rounding: oa_q32_to_decimal for the
 * decimal factors, a 128-bit product and quotient for J1939's 1/256 km/h) -> clamp to the
 * signal's raw range -> shifted and masked into the frame's 64 bits, kept as two 32-bit words
 * (bytes 0..3 and 4..7, Intel order) and stored once; the CRC-8 by table (OA_CAN_CRC8_TABLE_BYTES). Clamping marks the
 * frame's Saturated bit; nothing wraps. The bit positions here and the SG_ lines of the DBC
 * are checked against each other by tests/output (canmatrix decodes what this file packs);
 * test_oa_can.c compares every frame byte for byte with the bit-by-bit packer this one
 * replaced (tests/unit/ref_can_v1.h) over a sweep of signal values.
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

/* One frame being packed: its 64 data bits as two words, w[0] = bytes 0..3, w[1] = bytes 4..7,
 * each little-endian (bit n of the frame is bit n % 32 of w[n / 32]). */
typedef struct {
    oa_can_frame_t *frame;
    uint32_t w[2];
    bool saturated;
} packer_t;

/* Counters stop at UINT32_MAX rather than wrap back to small numbers. */
static void count_one(uint32_t *counter)
{
    if (*counter < UINT32_MAX) {
        (*counter)++;
    }
}

/* raw (already masked to size bits, size 1..32) at bit start: a shift into the word it starts
 * in and, when it straddles bit 32, the rest into the upper word. Every row below ends at or
 * before bit 48, where the common tail starts (the DBC's layout, which tests/output decodes). */
static void put_raw(packer_t *p, unsigned start, unsigned size, uint32_t raw)
{
    unsigned shift = start % 32u;
    if (start < 32u) {
        p->w[0] |= raw << shift;
        if (shift + size > 32u) {
            p->w[1] |= raw >> (32u - shift); /* shift > 0 here: size <= 32 */
        }
    } else {
        p->w[1] |= raw << shift;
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
    /* the range from 32-bit shifts (size 1..32), widened once: no 64-bit variable shifts */
    uint32_t mask = UINT32_MAX >> (32u - size);
    int64_t hi = is_signed ? (int64_t)(mask >> 1) : (int64_t)mask;
    int64_t lo = is_signed ? -hi - 1 : 0;
    if (v > hi) {
        v = hi;
        p->saturated = true;
    } else if (v < lo) {
        v = lo;
        p->saturated = true;
    }
    /* two's complement in the low size bits: the clamped v fits 32 bits */
    put_raw(p, start, size, (uint32_t)(uint64_t)v & mask);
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
    *frame = (oa_can_frame_t){0}; /* the padding too: a frame is the same bytes every time */
    frame->dlc = 8;
    p->frame = frame;
    p->w[0] = 0;
    p->w[1] = 0;
    p->saturated = false;
    return true;
}

/* The two words into data[0..7], low byte first: on a little-endian target that is the words'
 * own bytes (two stores; the M3 stores unaligned words), elsewhere byte by byte. */
static void store_words(uint8_t *data, const uint32_t w[2])
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    __builtin_memcpy(data, &w[0], 4u); /* __builtin_: inlined even under -ffreestanding */
    __builtin_memcpy(data + 4, &w[1], 4u);
#else
    for (unsigned i = 0; i < 4u; i++) {
        data[i] = (uint8_t)(w[0] >> (8u * i));
        data[4u + i] = (uint8_t)(w[1] >> (8u * i));
    }
#endif
}

/* Saturated bit, counter, CRC: the last step before a frame leaves. */
static void finish(oa_can_t *can, oa_can_msg_t msg, packer_t *p)
{
    oa_can_frame_t *frame = p->frame;
    frame->id = (uint32_t)can->cfg.base_id + (uint32_t)msg;
    frame->extended = 0;
    if (p->saturated) {
        p->w[1] |= 1u << (SATURATED_BIT - 32u);
    }
    p->w[1] |= (uint32_t)(can->counter[msg] & ((1u << COUNTER_SIZE) - 1u)) << (COUNTER_BIT - 32u);
    can->counter[msg] = (uint8_t)((can->counter[msg] + 1u) & 0x0Fu);
    store_words(frame->data, p->w); /* byte 7 is 0 until the CRC below */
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
    put_raw(&p, 40u, 8u, status);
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
    /* four little-endian 16-bit words, byte-aligned: stored directly */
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

#if OA_CAN_CRC8_TABLE_BYTES == 256
/* crc8_table[i]: the register i after 8 shifts through the polynomial 0x1D. */
static const uint8_t crc8_table[256] = {
    0x00u, 0x1Du, 0x3Au, 0x27u, 0x74u, 0x69u, 0x4Eu, 0x53u, 0xE8u, 0xF5u, 0xD2u, 0xCFu,
    0x9Cu, 0x81u, 0xA6u, 0xBBu, 0xCDu, 0xD0u, 0xF7u, 0xEAu, 0xB9u, 0xA4u, 0x83u, 0x9Eu,
    0x25u, 0x38u, 0x1Fu, 0x02u, 0x51u, 0x4Cu, 0x6Bu, 0x76u, 0x87u, 0x9Au, 0xBDu, 0xA0u,
    0xF3u, 0xEEu, 0xC9u, 0xD4u, 0x6Fu, 0x72u, 0x55u, 0x48u, 0x1Bu, 0x06u, 0x21u, 0x3Cu,
    0x4Au, 0x57u, 0x70u, 0x6Du, 0x3Eu, 0x23u, 0x04u, 0x19u, 0xA2u, 0xBFu, 0x98u, 0x85u,
    0xD6u, 0xCBu, 0xECu, 0xF1u, 0x13u, 0x0Eu, 0x29u, 0x34u, 0x67u, 0x7Au, 0x5Du, 0x40u,
    0xFBu, 0xE6u, 0xC1u, 0xDCu, 0x8Fu, 0x92u, 0xB5u, 0xA8u, 0xDEu, 0xC3u, 0xE4u, 0xF9u,
    0xAAu, 0xB7u, 0x90u, 0x8Du, 0x36u, 0x2Bu, 0x0Cu, 0x11u, 0x42u, 0x5Fu, 0x78u, 0x65u,
    0x94u, 0x89u, 0xAEu, 0xB3u, 0xE0u, 0xFDu, 0xDAu, 0xC7u, 0x7Cu, 0x61u, 0x46u, 0x5Bu,
    0x08u, 0x15u, 0x32u, 0x2Fu, 0x59u, 0x44u, 0x63u, 0x7Eu, 0x2Du, 0x30u, 0x17u, 0x0Au,
    0xB1u, 0xACu, 0x8Bu, 0x96u, 0xC5u, 0xD8u, 0xFFu, 0xE2u, 0x26u, 0x3Bu, 0x1Cu, 0x01u,
    0x52u, 0x4Fu, 0x68u, 0x75u, 0xCEu, 0xD3u, 0xF4u, 0xE9u, 0xBAu, 0xA7u, 0x80u, 0x9Du,
    0xEBu, 0xF6u, 0xD1u, 0xCCu, 0x9Fu, 0x82u, 0xA5u, 0xB8u, 0x03u, 0x1Eu, 0x39u, 0x24u,
    0x77u, 0x6Au, 0x4Du, 0x50u, 0xA1u, 0xBCu, 0x9Bu, 0x86u, 0xD5u, 0xC8u, 0xEFu, 0xF2u,
    0x49u, 0x54u, 0x73u, 0x6Eu, 0x3Du, 0x20u, 0x07u, 0x1Au, 0x6Cu, 0x71u, 0x56u, 0x4Bu,
    0x18u, 0x05u, 0x22u, 0x3Fu, 0x84u, 0x99u, 0xBEu, 0xA3u, 0xF0u, 0xEDu, 0xCAu, 0xD7u,
    0x35u, 0x28u, 0x0Fu, 0x12u, 0x41u, 0x5Cu, 0x7Bu, 0x66u, 0xDDu, 0xC0u, 0xE7u, 0xFAu,
    0xA9u, 0xB4u, 0x93u, 0x8Eu, 0xF8u, 0xE5u, 0xC2u, 0xDFu, 0x8Cu, 0x91u, 0xB6u, 0xABu,
    0x10u, 0x0Du, 0x2Au, 0x37u, 0x64u, 0x79u, 0x5Eu, 0x43u, 0xB2u, 0xAFu, 0x88u, 0x95u,
    0xC6u, 0xDBu, 0xFCu, 0xE1u, 0x5Au, 0x47u, 0x60u, 0x7Du, 0x2Eu, 0x33u, 0x14u, 0x09u,
    0x7Fu, 0x62u, 0x45u, 0x58u, 0x0Bu, 0x16u, 0x31u, 0x2Cu, 0x97u, 0x8Au, 0xADu, 0xB0u,
    0xE3u, 0xFEu, 0xD9u, 0xC4u,
};
#else
/* The 256-entry table split by linearity: crc8(x) = crc8_low[x & 0xF] ^ crc8_high[x >> 4], where
 * crc8_low[n] is the register n and crc8_high[n] the register n << 4, each after 8 shifts
 * through the polynomial 0x1D. One step a byte from 32 B (two independent lookups). */
static const uint8_t crc8_low[16] = {0x00u, 0x1Du, 0x3Au, 0x27u, 0x74u, 0x69u, 0x4Eu, 0x53u,
                                     0xE8u, 0xF5u, 0xD2u, 0xCFu, 0x9Cu, 0x81u, 0xA6u, 0xBBu};
static const uint8_t crc8_high[16] = {0x00u, 0xCDu, 0x87u, 0x4Au, 0x13u, 0xDEu, 0x94u, 0x59u,
                                      0x26u, 0xEBu, 0xA1u, 0x6Cu, 0x35u, 0xF8u, 0xB2u, 0x7Fu};
#endif

uint8_t oa_can_crc8_j1850(const uint8_t *data, size_t len)
{
    uint32_t crc = 0xFFu;
    if (data == NULL) {
        return (uint8_t)(crc ^ 0xFFu);
    }
    for (size_t i = 0; i < len; i++) {
        uint32_t x = (crc ^ data[i]) & 0xFFu;
#if OA_CAN_CRC8_TABLE_BYTES == 256
        crc = crc8_table[x];
#else
        crc = (uint32_t)crc8_low[x & 0x0Fu] ^ crc8_high[x >> 4];
#endif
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
