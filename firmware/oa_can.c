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

/* A Q32 physical value at a factor of 10^-decimals per bit. */
static void put_decimal(packer_t *p, unsigned start, unsigned size, bool is_signed, oa_q32_t q,
                        uint8_t decimals)
{
    uint32_t fix_flags = 0;
    int64_t v = oa_q32_to_decimal(q, decimals, &fix_flags);
    if (fix_flags != 0u) {
        p->saturated = true;
    }
    put_signal(p, start, size, is_signed, v);
}

/* A counter that saturates in its field (a count must never wrap to look small). */
static void put_count(packer_t *p, unsigned start, unsigned size, uint32_t count)
{
    put_signal(p, start, size, false, (int64_t)count);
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

oa_err_t oa_can_init(oa_can_t *can, const oa_can_config_t *cfg)
{
    if (can == NULL || cfg == NULL) {
        return OA_ERR_INVAL;
    }
    if ((uint32_t)cfg->base_id + (uint32_t)OA_CAN_MSG_COUNT - 1u > STD_ID_MAX ||
        cfg->j1939_source_address > J1939_SA_MAX || cfg->j1939_priority > J1939_PRIORITY_MAX) {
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
    put_decimal(&p, 0u, 24u, true, sol->speed_mps, 3u);
    put_decimal(&p, 24u, 16u, true, sol->accel_mps2, 3u);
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
    packer_t p;
    if (!begin(can, sol, frame, &p)) {
        return OA_ERR_INVAL;
    }
    put_decimal(&p, 0u, 32u, true, sol->distance_m, 2u);
    put_decimal(&p, 32u, 16u, false, sol->distance_sigma_m, 2u);
    finish(can, OA_CAN_MSG_DISTANCE, &p);
    return OA_OK;
}

oa_err_t oa_can_pack_estimator(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    packer_t p;
    if (!begin(can, sol, frame, &p)) {
        return OA_ERR_INVAL;
    }
    put_decimal(&p, 0u, 20u, true, sol->bias_mps2, 4u);
    put_decimal(&p, 20u, 16u, false, sol->speed_sigma_mps, 3u);
    put_count(&p, 36u, 12u, sol->resets);
    finish(can, OA_CAN_MSG_ESTIMATOR, &p);
    return OA_OK;
}

oa_err_t oa_can_pack_aiding(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame)
{
    packer_t p;
    if (!begin(can, sol, frame, &p)) {
        return OA_ERR_INVAL;
    }
    put_decimal(&p, 0u, 20u, true, sol->gps_speed_mps, 3u);
    put_count(&p, 20u, 16u, sol->epochs);
    put_decimal(&p, 36u, 12u, true, sol->bias_rate_mps3, 4u);
    finish(can, OA_CAN_MSG_AIDING, &p);
    return OA_OK;
}

oa_err_t oa_can_pack_diag(oa_can_t *can, const oa_can_diag_t *counters, oa_can_frame_t *frame)
{
    packer_t p;
    if (!begin(can, counters, frame, &p)) {
        return OA_ERR_INVAL;
    }
    put_count(&p, 0u, 16u, counters->rejected_lines);
    put_count(&p, 16u, 8u, counters->ring_overruns);
    put_count(&p, 24u, 8u, counters->sample_gaps);
    put_count(&p, 32u, 8u, counters->can_send_failures);
    put_count(&p, 40u, 8u, counters->gps_rejected);
    finish(can, OA_CAN_MSG_DIAG, &p);
    return OA_OK;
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
    put_bits(frame->data, 0u, 16u, OA_CAN_J1939_NOT_AVAILABLE); /* SPN 165 compass bearing */
    put_bits(frame->data, 16u, 16u, (uint64_t)raw);             /* SPN 517 nav. speed */
    put_bits(frame->data, 32u, 16u, OA_CAN_J1939_NOT_AVAILABLE); /* SPN 583 pitch */
    put_bits(frame->data, 48u, 16u, OA_CAN_J1939_NOT_AVAILABLE); /* SPN 580 altitude */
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
