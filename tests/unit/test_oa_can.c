/* Unit tests of oa_can: frame packing, CRC-8 SAE J1850, rolling counters, J1939 PGN 65256.
 * The bit reader below is the test's own (Intel order, as docs/can/oneaxis.dbc says); the
 * DBC itself is checked against the packer by tests/output with canmatrix. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "oa_can.h"
#include "oa_fix.h"
#include "pack_values.h"
#include "ref_can_v1.h"

static oa_q32_t dec(int64_t value, uint8_t scale)
{
    uint32_t flags = 0;
    return oa_q32_from_decimal(value, scale, &flags);
}

static uint64_t bits(const oa_can_frame_t *f, unsigned start, unsigned size)
{
    uint64_t v = 0;
    for (unsigned i = 0; i < size; i++) {
        unsigned bit = start + i;
        v |= (uint64_t)((f->data[bit / 8u] >> (bit % 8u)) & 1u) << i;
    }
    return v;
}

static int64_t sbits(const oa_can_frame_t *f, unsigned start, unsigned size)
{
    uint64_t v = bits(f, start, size);
    if ((v >> (size - 1u)) & 1u) {
        return (int64_t)v - ((int64_t)1 << size);
    }
    return (int64_t)v;
}

static unsigned saturated(const oa_can_frame_t *f)
{
    return (unsigned)bits(f, 48, 1);
}

static unsigned counter(const oa_can_frame_t *f)
{
    return (unsigned)bits(f, 52, 4);
}

static oa_can_t make_can(bool j1939)
{
    oa_can_config_t cfg;
    oa_can_default_config(&cfg);
    cfg.j1939 = j1939;
    oa_can_t can;
    assert_int_equal(oa_can_init(&can, &cfg), OA_OK);
    return can;
}

static oa_solution_t zero_solution(void)
{
    oa_solution_t sol;
    memset(&sol, 0, sizeof sol);
    return sol;
}

/* A packed 11-bit frame: 8 bytes, CRC over bytes 0..6, reserved bits zero. */
static void assert_wellformed(const oa_can_frame_t *f, uint32_t id)
{
    assert_int_equal(f->id, id);
    assert_int_equal(f->extended, 0);
    assert_int_equal(f->dlc, 8);
    assert_int_equal(f->data[7], oa_can_crc8_j1850(f->data, 7));
    assert_true(oa_can_crc_ok(f));
    assert_int_equal(bits(f, 49, 3), 0);
}

static void test_crc8_j1850_check_values(void **state)
{
    (void)state;
    /* the catalogue check value ("123456789") and AUTOSAR's CRC-8 SAE J1850 examples */
    assert_int_equal(oa_can_crc8_j1850((const uint8_t *)"123456789", 9), 0x4B);
    static const struct {
        uint8_t data[9];
        size_t len;
        uint8_t crc;
    } v[] = {
        {{0x00, 0x00, 0x00, 0x00}, 4, 0x59},
        {{0xF2, 0x01, 0x83}, 3, 0x37},
        {{0x0F, 0xAA, 0x00, 0x55}, 4, 0x79},
        {{0x00, 0xFF, 0x55, 0x11}, 4, 0xB8},
        {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 9, 0xCB},
        {{0x92, 0x6B, 0x55}, 3, 0x8C},
        {{0xFF, 0xFF, 0xFF, 0xFF}, 4, 0x74},
    };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        assert_int_equal(oa_can_crc8_j1850(v[i].data, v[i].len), v[i].crc);
    }
}

static void test_config(void **state)
{
    (void)state;
    oa_can_config_t cfg;
    oa_can_default_config(&cfg);
    assert_int_equal(cfg.base_id, OA_CAN_BASE_ID);
    assert_int_equal(cfg.j1939_priority, 6);
    oa_can_t can;
    cfg.base_id = 0x7FB; /* 0x7FB..0x7FF: the last that fits */
    assert_int_equal(oa_can_init(&can, &cfg), OA_OK);
    assert_int_equal(oa_can_id(&can, OA_CAN_MSG_DIAG), 0x7FF);
    cfg.base_id = 0x7FC;
    assert_int_equal(oa_can_init(&can, &cfg), OA_ERR_INVAL);
    oa_can_default_config(&cfg);
    cfg.j1939_source_address = 254; /* the J1939 null address */
    assert_int_equal(oa_can_init(&can, &cfg), OA_ERR_INVAL);
    oa_can_default_config(&cfg);
    cfg.j1939_priority = 8;
    assert_int_equal(oa_can_init(&can, &cfg), OA_ERR_INVAL);
    assert_int_equal(oa_can_init(NULL, &cfg), OA_ERR_INVAL);
    can = make_can(false);
    for (unsigned m = 0; m < OA_CAN_MSG_COUNT; m++) {
        assert_int_equal(oa_can_id(&can, (oa_can_msg_t)m), OA_CAN_BASE_ID + m);
    }
    assert_int_equal(oa_can_id(&can, OA_CAN_MSG_COUNT), 0);
}

static void test_counter_wraps_and_is_per_message(void **state)
{
    (void)state;
    oa_can_t can = make_can(false);
    oa_solution_t sol = zero_solution();
    oa_can_frame_t f;
    for (unsigned i = 0; i < 33u; i++) {
        assert_int_equal(oa_can_pack_motion(&can, &sol, &f), OA_OK);
        assert_wellformed(&f, OA_CAN_BASE_ID);
        assert_int_equal(counter(&f), i % 16u); /* ..., 14, 15, 0, 1, ... */
    }
    /* the other messages have their own counters, untouched by 33 motion frames */
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_int_equal(counter(&f), 0);
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_int_equal(counter(&f), 1);
    assert_int_equal(can.frames_packed, 35);
    /* a refused call packs nothing and does not advance */
    assert_int_equal(oa_can_pack_distance(&can, NULL, &f), OA_ERR_INVAL);
    assert_int_equal(oa_can_pack_distance(&can, &sol, NULL), OA_ERR_INVAL);
    assert_int_equal(can.rejected_calls, 2);
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_int_equal(counter(&f), 2);
    /* the statistics stop at their maximum; the rolling counter still rolls */
    can.frames_packed = UINT32_MAX;
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_int_equal(can.frames_packed, UINT32_MAX);
    assert_int_equal(counter(&f), 3);
}

static void test_crc_detects_corruption(void **state)
{
    (void)state;
    oa_can_t can = make_can(false);
    oa_solution_t sol = zero_solution();
    sol.speed_mps = dec(12345, 3);
    oa_can_frame_t f;
    assert_int_equal(oa_can_pack_motion(&can, &sol, &f), OA_OK);
    for (unsigned byte = 0; byte < 8u; byte++) {
        oa_can_frame_t g = f;
        g.data[byte] ^= 0x10u;
        assert_false(oa_can_crc_ok(&g));
    }
    assert_false(oa_can_crc_ok(NULL));
}

static void test_motion_signals(void **state)
{
    (void)state;
    oa_can_t can = make_can(false);
    oa_solution_t sol = zero_solution();
    oa_can_frame_t f;

    sol.speed_mps = dec(-1500, 3); /* negative speed: two's complement */
    sol.accel_mps2 = dec(2500, 3);
    sol.status = OA_STATUS_GPS_VALID | OA_STATUS_RESET;
    assert_int_equal(oa_can_pack_motion(&can, &sol, &f), OA_OK);
    assert_wellformed(&f, 0x300);
    assert_int_equal(sbits(&f, 0, 24), -1500);
    assert_int_equal(f.data[0], 0x24); /* -1500 = 0xFFFA24, little-endian */
    assert_int_equal(f.data[1], 0xFA);
    assert_int_equal(f.data[2], 0xFF);
    assert_int_equal(sbits(&f, 24, 16), 2500);
    assert_int_equal(bits(&f, 40, 8), OA_STATUS_GPS_VALID | OA_STATUS_RESET);
    assert_int_equal(saturated(&f), 0);

    /* exactly at both ends: no saturation */
    sol.speed_mps = dec(8388607, 3);
    sol.accel_mps2 = dec(-32768, 3);
    assert_int_equal(oa_can_pack_motion(&can, &sol, &f), OA_OK);
    assert_int_equal(sbits(&f, 0, 24), 8388607);
    assert_int_equal(sbits(&f, 24, 16), -32768);
    assert_int_equal(saturated(&f), 0);
    assert_int_equal(bits(&f, 40, 8) & OA_STATUS_SATURATED, 0);

    /* one LSB past: clamped, Saturated bit and status bit 3 */
    sol.speed_mps = dec(8388608, 3);
    assert_int_equal(oa_can_pack_motion(&can, &sol, &f), OA_OK);
    assert_int_equal(sbits(&f, 0, 24), 8388607);
    assert_int_equal(saturated(&f), 1);
    assert_int_equal(bits(&f, 40, 8) & OA_STATUS_SATURATED, OA_STATUS_SATURATED);
    sol.speed_mps = OA_Q32_MIN;
    sol.accel_mps2 = OA_Q32_MAX;
    assert_int_equal(oa_can_pack_motion(&can, &sol, &f), OA_OK);
    assert_int_equal(sbits(&f, 0, 24), -8388608);
    assert_int_equal(sbits(&f, 24, 16), 32767);
    assert_int_equal(saturated(&f), 1);
    assert_int_equal(can.saturated_frames, 2);

    /* a status bit above bit 7 cannot travel: flagged, not dropped silently */
    sol = zero_solution();
    sol.status = 1u << 9;
    assert_int_equal(oa_can_pack_motion(&can, &sol, &f), OA_OK);
    assert_int_equal(saturated(&f), 1);
    assert_int_equal(bits(&f, 40, 8), OA_STATUS_SATURATED);
}

static void test_distance_signals(void **state)
{
    (void)state;
    oa_can_t can = make_can(false);
    oa_solution_t sol = zero_solution();
    oa_can_frame_t f;
    /* 10 h at 100 m/s is 3.6e6 m: well inside int32 at 0.01 m; the sigma is 2 m per bit */
    sol.distance_m = OA_Q32_FROM_INT(3600000);
    sol.distance_sigma_m = OA_Q32_FROM_INT(131070);
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_wellformed(&f, 0x301);
    assert_int_equal(sbits(&f, 0, 32), 360000000);
    assert_int_equal(bits(&f, 32, 16), 65535);
    assert_int_equal(saturated(&f), 0);
    sol.distance_sigma_m = OA_Q32_FROM_INT(655); /* 655 m: saturated 0.01 m per bit, 327.5 -> 328 now */
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_int_equal(bits(&f, 32, 16), 328);
    sol.distance_sigma_m = dec(299, 2); /* 2.99 m -> 1.495 -> 1; 3.00 m -> 1.5 -> 2 (tie away) */
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_int_equal(bits(&f, 32, 16), 1);
    sol.distance_sigma_m = OA_Q32_FROM_INT(3);
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_int_equal(bits(&f, 32, 16), 2);
    assert_int_equal(saturated(&f), 0);
    sol.distance_m = dec(-12345, 2); /* reversing past the start */
    sol.distance_sigma_m = OA_Q32_FROM_INT(-1); /* impossible negative sigma: -0.5 LSB clamps to 0 */
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_int_equal(sbits(&f, 0, 32), -12345);
    assert_int_equal(bits(&f, 32, 16), 0);
    assert_int_equal(saturated(&f), 1);
    sol = zero_solution();
    sol.distance_m = dec(2147483648, 2);
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_int_equal(sbits(&f, 0, 32), 2147483647);
    assert_int_equal(saturated(&f), 1);
    sol.distance_m = dec(-2147483648, 2);
    sol.distance_sigma_m = OA_Q32_FROM_INT(131071); /* 65 535.5 rounds to 65 536: one past */
    assert_int_equal(oa_can_pack_distance(&can, &sol, &f), OA_OK);
    assert_int_equal(sbits(&f, 0, 32), -2147483648LL);
    assert_int_equal(bits(&f, 32, 16), 65535);
    assert_int_equal(saturated(&f), 1);
}

static void test_estimator_and_aiding_signals(void **state)
{
    (void)state;
    oa_can_t can = make_can(false);
    oa_solution_t sol = zero_solution();
    oa_can_frame_t f;
    sol.bias_mps2 = dec(-25400, 4); /* the thesis' 15 deg tilt: -2.54 m/s^2 */
    sol.speed_sigma_mps = dec(30, 3);
    sol.resets = 4095;
    assert_int_equal(oa_can_pack_estimator(&can, &sol, &f), OA_OK);
    assert_wellformed(&f, 0x302);
    assert_int_equal(sbits(&f, 0, 20), -25400);
    assert_int_equal(bits(&f, 20, 16), 30);
    assert_int_equal(bits(&f, 36, 12), 4095);
    assert_int_equal(saturated(&f), 0);
    sol.resets = 4096;
    sol.bias_mps2 = dec(524288, 4);
    assert_int_equal(oa_can_pack_estimator(&can, &sol, &f), OA_OK);
    assert_int_equal(bits(&f, 36, 12), 4095); /* saturates, never wraps to 0 */
    assert_int_equal(sbits(&f, 0, 20), 524287);
    assert_int_equal(saturated(&f), 1);

    sol = zero_solution();
    sol.gps_speed_mps = dec(-524288, 3);
    sol.epochs = 36000;
    sol.bias_rate_mps3 = dec(-118, 4); /* thesis ultralight: -0.01176 m/s^3 */
    assert_int_equal(oa_can_pack_aiding(&can, &sol, &f), OA_OK);
    assert_wellformed(&f, 0x303);
    assert_int_equal(sbits(&f, 0, 20), -524288);
    assert_int_equal(bits(&f, 20, 17), 36000);
    assert_int_equal(sbits(&f, 37, 11), -118);
    assert_int_equal(saturated(&f), 0);
    sol.epochs = 86400; /* a day at one epoch per second: 16 bits saturated at 65 535 */
    sol.bias_rate_mps3 = dec(-1024, 4);
    assert_int_equal(oa_can_pack_aiding(&can, &sol, &f), OA_OK);
    assert_int_equal(bits(&f, 20, 17), 86400);
    assert_int_equal(sbits(&f, 37, 11), -1024);
    assert_int_equal(saturated(&f), 0);
    sol.epochs = 131072;
    sol.bias_rate_mps3 = dec(1024, 4);
    assert_int_equal(oa_can_pack_aiding(&can, &sol, &f), OA_OK);
    assert_int_equal(bits(&f, 20, 17), 131071);
    assert_int_equal(sbits(&f, 37, 11), 1023);
    assert_int_equal(saturated(&f), 1);
}

static void test_diag_counters_saturate(void **state)
{
    (void)state;
    oa_can_t can = make_can(false);
    oa_can_diag_t d = {65535u, 255u, 3u, 4u, 5u};
    oa_can_frame_t f;
    assert_int_equal(oa_can_pack_diag(&can, &d, &f), OA_OK);
    assert_wellformed(&f, 0x304);
    assert_int_equal(bits(&f, 0, 16), 65535);
    assert_int_equal(bits(&f, 16, 8), 255);
    assert_int_equal(bits(&f, 24, 8), 3);
    assert_int_equal(bits(&f, 32, 8), 4);
    assert_int_equal(bits(&f, 40, 8), 5);
    assert_int_equal(saturated(&f), 0);
    d.rejected_lines = 70000u;
    d.gps_rejected = 256u;
    assert_int_equal(oa_can_pack_diag(&can, &d, &f), OA_OK);
    assert_int_equal(bits(&f, 0, 16), 65535);
    assert_int_equal(bits(&f, 40, 8), 255);
    assert_int_equal(saturated(&f), 1);
    assert_int_equal(oa_can_pack_diag(&can, NULL, &f), OA_ERR_INVAL);
}

static void test_j1939_vds(void **state)
{
    (void)state;
    oa_can_t can = make_can(true);
    oa_solution_t sol = zero_solution();
    oa_can_frame_t f;
    sol.speed_mps = oa_q32_div_int(OA_Q32_FROM_INT(1000), 36, NULL); /* 100 km/h */
    assert_int_equal(oa_can_pack_j1939_vds(&can, &sol, &f), OA_OK);
    /* priority 6, PGN 65256 = 0xFEE8, source address 0x80 */
    assert_int_equal(f.id, 0x18FEE880u);
    assert_int_equal(f.id, (6u << 26) | (65256u << 8) | 0x80u);
    assert_int_equal(f.extended, 1);
    assert_int_equal(f.dlc, 8);
    assert_int_equal(bits(&f, 0, 16), 0xFFFF);  /* SPN 165 bearing: not available */
    assert_int_equal(bits(&f, 16, 16), 25600);  /* SPN 517: 100 km/h * 256 */
    assert_int_equal(bits(&f, 32, 16), 0xFFFF); /* SPN 583 pitch */
    assert_int_equal(bits(&f, 48, 16), 0xFFFF); /* SPN 580 altitude */
    /* reversing: the J1939 speed is a magnitude */
    sol.speed_mps = -sol.speed_mps;
    assert_int_equal(oa_can_pack_j1939_vds(&can, &sol, &f), OA_OK);
    assert_int_equal(bits(&f, 16, 16), 25600);
    /* 5 * 2^22 / 2^32 m/s is exactly 4.5 raw units: the tie rounds away from zero */
    sol.speed_mps = (oa_q32_t)5 << 22;
    assert_int_equal(oa_can_pack_j1939_vds(&can, &sol, &f), OA_OK);
    assert_int_equal(bits(&f, 16, 16), 5);
    /* above 250.996 km/h: the highest valid value, never an error or NA code */
    sol.speed_mps = OA_Q32_FROM_INT(70);
    assert_int_equal(oa_can_pack_j1939_vds(&can, &sol, &f), OA_OK);
    assert_int_equal(bits(&f, 16, 16), OA_CAN_J1939_SPEED_MAX_RAW);
    assert_int_equal(can.saturated_frames, 1);
    sol.speed_mps = OA_Q32_MAX;
    assert_int_equal(oa_can_pack_j1939_vds(&can, &sol, &f), OA_OK);
    assert_int_equal(bits(&f, 16, 16), OA_CAN_J1939_SPEED_MAX_RAW);

    oa_can_config_t cfg;
    oa_can_default_config(&cfg);
    cfg.j1939 = true;
    cfg.j1939_source_address = 0x1C;
    cfg.j1939_priority = 3;
    assert_int_equal(oa_can_init(&can, &cfg), OA_OK);
    assert_int_equal(oa_can_pack_j1939_vds(&can, &sol, &f), OA_OK);
    assert_int_equal(f.id, 0x0CFEE81Cu);

    can = make_can(false);
    assert_int_equal(oa_can_pack_j1939_vds(&can, &sol, &f), OA_ERR_UNSUPPORTED);
    assert_int_equal(can.rejected_calls, 1);
}

/* ---- byte-identical to the bit-by-bit packer this one replaced (tests/unit/ref_can_v1.h) ---- */

static void assert_same_frame(const char *what, size_t index, const oa_can_frame_t *a, const oa_can_frame_t *b)
{
    if (a->id != b->id || a->extended != b->extended || a->dlc != b->dlc || memcmp(a->data, b->data, 8) != 0) {
        print_error("%s #%zu differs: new id %x ext %u dlc %u %02x%02x%02x%02x%02x%02x%02x%02x, "
                    "old id %x ext %u dlc %u %02x%02x%02x%02x%02x%02x%02x%02x\n",
                    what, index, (unsigned)a->id, a->extended, a->dlc, a->data[0], a->data[1], a->data[2], a->data[3],
                    a->data[4], a->data[5], a->data[6], a->data[7], (unsigned)b->id, b->extended, b->dlc, b->data[0],
                    b->data[1], b->data[2], b->data[3], b->data[4], b->data[5], b->data[6], b->data[7]);
        fail();
    }
}

/* A 32-bit counter value: the edges of every field width (8, 11, 12, 16, 17 bits) and beyond,
 * or random at a random magnitude. */
static uint32_t sweep_count(size_t i, uint64_t *rnd)
{
    static const uint32_t edges[] = {0u, 1u, 254u, 255u, 256u, 2047u, 2048u, 4095u, 4096u, 65535u, 65536u,
                                     131071u, 131072u, UINT32_MAX - 1u, UINT32_MAX};
    size_t n = sizeof edges / sizeof edges[0];
    if (i % 3u == 0u) {
        return edges[(i / 3u) % n];
    }
    uint64_t r = pack_values_next(rnd);
    return (uint32_t)r >> (unsigned)((r >> 32) % 32u);
}

/* Every frame kind over ~2 600 signal values (each Q32 signal alone at the value, and mixed
 * with others), counters at every width's edges, status words of every size, with the base
 * identifier and J1939 on: frames, rolling counters and the packer's counts all equal. */
static void test_frames_match_v1_sweep(void **state)
{
    (void)state;
    static oa_q32_t v[3000];
    size_t n = pack_values_fill(v, sizeof v / sizeof v[0], 1500u, 0xCA1u);
    assert_true(n > 2000u);
    oa_can_config_t cfg;
    oa_can_default_config(&cfg);
    cfg.base_id = 0x120;
    cfg.j1939 = true;
    cfg.j1939_source_address = 0x1C;
    oa_can_t can_new, can_old;
    assert_int_equal(oa_can_init(&can_new, &cfg), OA_OK);
    assert_int_equal(oa_can_init(&can_old, &cfg), OA_OK);
    uint64_t rnd = 0xF00Du;
    size_t frames = 0;
    for (size_t i = 0; i < n; i++) {
        for (unsigned mix = 0; mix < 2u; mix++) {
            oa_solution_t sol = zero_solution();
            size_t k = mix == 0u ? 0u : 1u;
            sol.speed_mps = v[i];
            sol.accel_mps2 = v[(i + k * 17u) % n];
            sol.distance_m = v[(i + k * 101u) % n];
            sol.distance_sigma_m = v[(i + k * 211u) % n];
            sol.bias_mps2 = v[(i + k * 307u) % n];
            sol.speed_sigma_mps = v[(i + k * 401u) % n];
            sol.gps_speed_mps = v[(i + k * 503u) % n];
            sol.bias_rate_mps3 = v[(i + k * 601u) % n];
            sol.resets = sweep_count(i + mix, &rnd);
            sol.epochs = sweep_count(i + 2u * mix + 1u, &rnd);
            sol.status = sweep_count(i + 3u * mix + 2u, &rnd);
            oa_can_diag_t diag = {sweep_count(i, &rnd), sweep_count(i + 1u, &rnd), sweep_count(i + 2u, &rnd),
                                  sweep_count(i + 4u, &rnd), sweep_count(i + 5u, &rnd)};
            oa_can_frame_t a, b;
            memset(&a, 0xA5, sizeof a);
            memset(&b, 0x5A, sizeof b);
#define SAME(call_new, call_old, what)                                                                                 \
    do {                                                                                                               \
        assert_int_equal(call_new, call_old);                                                                          \
        assert_same_frame(what, i, &a, &b);                                                                            \
        frames++;                                                                                                      \
    } while (0)
            SAME(oa_can_pack_motion(&can_new, &sol, &a), v1_can_pack_motion(&can_old, &sol, &b), "OA_Motion");
            SAME(oa_can_pack_distance(&can_new, &sol, &a), v1_can_pack_distance(&can_old, &sol, &b), "OA_Distance");
            SAME(oa_can_pack_estimator(&can_new, &sol, &a), v1_can_pack_estimator(&can_old, &sol, &b),
                 "OA_Estimator");
            SAME(oa_can_pack_aiding(&can_new, &sol, &a), v1_can_pack_aiding(&can_old, &sol, &b), "OA_Aiding");
            SAME(oa_can_pack_diag(&can_new, &diag, &a), v1_can_pack_diag(&can_old, &diag, &b), "OA_Diag");
            SAME(oa_can_pack_j1939_vds(&can_new, &sol, &a), v1_can_pack_j1939_vds(&can_old, &sol, &b), "J1939 VDS");
#undef SAME
        }
    }
    assert_int_equal(frames, 6u * 2u * n);
    assert_memory_equal(can_new.counter, can_old.counter, sizeof can_new.counter);
    assert_int_equal(can_new.frames_packed, can_old.frames_packed);
    assert_int_equal(can_new.saturated_frames, can_old.saturated_frames);
    assert_int_equal(can_new.rejected_calls, can_old.rejected_calls);
    assert_true(can_new.saturated_frames > n); /* the ranges were crossed, not only approached */
}

/* The table CRC against the bitwise one over every length 0..64 of random bytes, and every
 * single byte value (each table entry reached). */
static void test_crc8_table_matches_bitwise(void **state)
{
    (void)state;
    uint64_t rnd = 0xC8Cu;
    uint8_t data[64];
    for (unsigned round = 0; round < 200u; round++) {
        for (size_t i = 0; i < sizeof data; i++) {
            data[i] = (uint8_t)pack_values_next(&rnd);
        }
        for (size_t len = 0; len <= sizeof data; len++) {
            assert_int_equal(oa_can_crc8_j1850(data, len), v1_can_crc8_j1850(data, len));
        }
    }
    for (unsigned b0 = 0; b0 < 256u; b0++) {
        for (unsigned b1 = 0; b1 < 256u; b1 += 17u) {
            uint8_t two[2] = {(uint8_t)b0, (uint8_t)b1};
            assert_int_equal(oa_can_crc8_j1850(two, 2), v1_can_crc8_j1850(two, 2));
        }
    }
    assert_int_equal(oa_can_crc8_j1850(NULL, 3), v1_can_crc8_j1850(NULL, 3));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc8_j1850_check_values),
        cmocka_unit_test(test_frames_match_v1_sweep),
        cmocka_unit_test(test_crc8_table_matches_bitwise),
        cmocka_unit_test(test_config),
        cmocka_unit_test(test_counter_wraps_and_is_per_message),
        cmocka_unit_test(test_crc_detects_corruption),
        cmocka_unit_test(test_motion_signals),
        cmocka_unit_test(test_distance_signals),
        cmocka_unit_test(test_estimator_and_aiding_signals),
        cmocka_unit_test(test_diag_counters_saturate),
        cmocka_unit_test(test_j1939_vds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
