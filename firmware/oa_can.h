/*
 * oa_can.h - the CAN output frames of docs/can/oneaxis.dbc, packed from a solution.
 *
 * Five 11-bit messages from a configurable base identifier (default 0x300):
 *
 *   base+0  OA_Motion     10 Hz  speed, acceleration, status
 *   base+1  OA_Distance   10 Hz  along-track distance and its sigma
 *   base+2  OA_Estimator   1 Hz  bias, speed sigma, resets
 *   base+3  OA_Aiding      1 Hz  last GPS speed, GPS epochs used, bias rate
 *   base+4  OA_Diag        1 Hz  input counters (rejected lines, overruns, gaps, send failures)
 *
 * and, in J1939 mode, PGN 65256 Vehicle Direction/Speed as a 29-bit frame.
 *
 * Every 11-bit frame is 8 bytes, signals little-endian (Intel) from bit 0 upwards, and ends
 * with the same protection: bit 48 "Saturated" (a signal of this frame was clamped to its
 * range), bits 49..51 zero, bits 52..55 a 4-bit rolling counter of that message, byte 7 a
 * CRC-8 SAE J1850 (poly 0x1D, init 0xFF, final XOR 0xFF) over bytes 0..6.
 *
 * The counter of a message advances exactly when one of its frames is packed, so every
 * frame leaves with a fresh counter and a CRC computed over it. When can_send fails the app
 * drops that frame (and counts the failure): it packs a new one at the next period and never
 * re-sends the old bytes; the receiver sees the counter skip, which is the truth.
 */
#ifndef OA_CAN_H
#define OA_CAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_solution.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* First 11-bit CAN identifier of the output messages; they use base .. base+4. */
#ifndef OA_CAN_BASE_ID
#define OA_CAN_BASE_ID 0x300
#endif

/* Send J1939 PGN 65256 (Vehicle Direction/Speed) as well (0: off). */
#ifndef OA_CAN_J1939_ENABLE
#define OA_CAN_J1939_ENABLE 0
#endif

/* J1939 source address of this node (0..253) and the priority of its PGN 65256 frame. */
#ifndef OA_CAN_J1939_SOURCE_ADDRESS
#define OA_CAN_J1939_SOURCE_ADDRESS 0x80
#endif
#ifndef OA_CAN_J1939_PRIORITY
#define OA_CAN_J1939_PRIORITY 6
#endif
#if OA_CAN_BASE_ID < 0 || OA_CAN_BASE_ID + 4 > 0x7FF
#error "OA_CAN_BASE_ID .. OA_CAN_BASE_ID + 4 must be 11-bit identifiers (0..0x7FF)"
#endif
#if OA_CAN_J1939_SOURCE_ADDRESS < 0 || OA_CAN_J1939_SOURCE_ADDRESS > 253
#error "OA_CAN_J1939_SOURCE_ADDRESS must be 0..253 (254 is the null address, 255 global)"
#endif
#if OA_CAN_J1939_PRIORITY < 0 || OA_CAN_J1939_PRIORITY > 7
#error "OA_CAN_J1939_PRIORITY must be 0..7 (3 bits)"
#endif

/* The frames' CRC-8 table, bytes of flash: 32 (two 16-entry tables, the 256 one split by
 * linearity: two lookups a byte) or 256 (one lookup); the same CRC either way. 32 by default:
 * oneaxis bench measured 16 B (one nibble table, two dependent steps a byte), 32 B and 256 B,
 * docs/output.md; flash is what the board image runs short of. */
#ifndef OA_CAN_CRC8_TABLE_BYTES
#define OA_CAN_CRC8_TABLE_BYTES 32
#endif
#if OA_CAN_CRC8_TABLE_BYTES != 32 && OA_CAN_CRC8_TABLE_BYTES != 256
#error "OA_CAN_CRC8_TABLE_BYTES must be 32 or 256"
#endif

/* A CAN frame as the encoders produce it and a HAL sends it. */
typedef struct {
    uint32_t id;      /* 11-bit standard or 29-bit extended identifier */
    uint8_t extended; /* 1 for a 29-bit identifier (J1939) */
    uint8_t dlc;      /* 0..8 */
    uint8_t data[8];
} oa_can_frame_t;

/* The 11-bit messages, by offset from the base identifier. */
typedef enum {
    OA_CAN_MSG_MOTION = 0,
    OA_CAN_MSG_DISTANCE = 1,
    OA_CAN_MSG_ESTIMATOR = 2,
    OA_CAN_MSG_AIDING = 3,
    OA_CAN_MSG_DIAG = 4,
    OA_CAN_MSG_COUNT = 5
} oa_can_msg_t;

/* J1939 PGN 65256 (0xFEE8) Vehicle Direction/Speed, and its "not available" word. */
#define OA_CAN_J1939_PGN_VDS 0xFEE8u
#define OA_CAN_J1939_NOT_AVAILABLE 0xFFFFu
/* Highest valid SPN 517 value, 250.996 km/h at 1/256 km/h per bit (J1939-71). */
#define OA_CAN_J1939_SPEED_MAX_RAW 0xFAFFu

/* Run-time options. */
typedef struct {
    uint16_t base_id;              /* first 11-bit identifier; base_id + 4 <= 0x7FF */
    bool j1939;                    /* oa_can_pack_j1939_vds allowed */
    uint8_t j1939_source_address;  /* 0..253 (254 is the null address, 255 global) */
    uint8_t j1939_priority;        /* 0..7 (J1939-71 default for PGN 65256: 6) */
} oa_can_config_t;

/* The input counters OA_Diag reports, as the app keeps them (each saturates in the frame). */
typedef struct {
    uint32_t rejected_lines;    /* NMEA lines rejected (checksum, syntax, length) */
    uint32_t ring_overruns;     /* bytes or samples dropped by a full ISR ring */
    uint32_t sample_gaps;       /* missing ADC samples detected */
    uint32_t can_send_failures; /* can_send calls that returned an error */
    uint32_t gps_rejected;      /* GPS velocities refused: the navigator's, and oa_align's time and speed limits */
} oa_can_diag_t;

/* The packer: caller-owned, filled by oa_can_init. */
typedef struct {
    oa_can_config_t cfg;
    uint8_t counter[OA_CAN_MSG_COUNT]; /* next rolling counter value of each message */
    uint32_t frames_packed;            /* frames packed, all messages */
    uint32_t saturated_frames;         /* frames with at least one clamped signal */
    uint32_t rejected_calls;           /* pack calls refused (NULL argument, J1939 off) */
} oa_can_t;

/* Fill cfg with the defaults of oa_config.h (base 0x300, J1939 off, SA 0x80, priority 6). */
void oa_can_default_config(oa_can_config_t *cfg);

/* Check cfg and reset the counters to 0. OA_ERR_INVAL for base_id + 4 > 0x7FF, a source
 * address above 253, a priority above 7 or a NULL argument (can is then left untouched). */
oa_err_t oa_can_init(oa_can_t *can, const oa_can_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_can_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_can_check_config(const oa_can_config_t *cfg, oa_init_error_t *why);
#endif

/* The identifier of message msg (base_id + msg); 0 for an unknown msg. */
uint32_t oa_can_id(const oa_can_t *can, oa_can_msg_t msg);

/* Pack OA_Motion (10 Hz): speed 0.001 m/s int24, accel 0.001 m/s^2 int16, status uint8
 * (sol->status; bit 3 also when this frame clamped: oa_app sets it in sol->status when the
 * tick's $POAX clamped a field, so the bus shows it wherever the sentence does). */
oa_err_t oa_can_pack_motion(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame);

/* Pack OA_Distance (10 Hz): distance 0.01 m int32, distance sigma 2 m uint16 (0..131 070 m). */
oa_err_t oa_can_pack_distance(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame);

/* Pack OA_Estimator (1 Hz): bias 0.0001 m/s^2 int20, speed sigma 0.001 m/s uint16,
 * resets uint12. */
oa_err_t oa_can_pack_estimator(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame);

/* Pack OA_Aiding (1 Hz): GPS speed 0.001 m/s int20, epochs uint17, bias rate
 * 0.0001 m/s^3 int11. */
oa_err_t oa_can_pack_aiding(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame);

/* Pack OA_Diag (1 Hz): rejected lines uint16, ring overruns, sample gaps, CAN send failures,
 * GPS rejections uint8 each. */
oa_err_t oa_can_pack_diag(oa_can_t *can, const oa_can_diag_t *counters, oa_can_frame_t *frame);

/* Pack J1939 PGN 65256 from the configured source address: SPN 517 navigation-based speed
 * (|speed|, 1/256 km/h, clamped to 250.996 km/h) in bytes 3-4; bearing, pitch, altitude
 * 0xFFFF (not available). OA_ERR_UNSUPPORTED when cfg.j1939 is off. */
oa_err_t oa_can_pack_j1939_vds(oa_can_t *can, const oa_solution_t *sol, oa_can_frame_t *frame);

/* CRC-8 SAE J1850 (poly 0x1D, init 0xFF, final XOR 0xFF) of len bytes. */
uint8_t oa_can_crc8_j1850(const uint8_t *data, size_t len);

/* true when frame is an 8-byte oneaxis frame whose byte 7 is the CRC of bytes 0..6. */
bool oa_can_crc_ok(const oa_can_frame_t *frame);

#endif /* OA_CAN_H */
