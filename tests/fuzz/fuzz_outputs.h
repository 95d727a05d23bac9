/*
 * fuzz_outputs.h - the output invariants both core fuzz targets (fuzz_log, fuzz_estimator)
 * assert on every solution, sentence and frame the core hands out, whatever the input:
 *   - one solution per processed sample: tick rises by exactly 1;
 *   - exactly one of GPS_VALID / COASTING; no status bit beyond the eight defined;
 *   - sigmas never negative; epochs and resets never decrease, resets <= epochs;
 *   - utc_ms unknown (UINT32_MAX) or a time of day;
 *   - |gps_speed| at most the largest speed the input could carry (caller's bound);
 *   - every serial write is whole sentences: '$', printable, '*hh' checksum that matches,
 *     CR LF, at most 82 bytes;
 *   - every CAN frame: DLC 8, an identifier of the configured set, CRC-8 in byte 7 of the
 *     11-bit frames;
 *   - a $POAX whose status says SATURATED is followed by an OA_Motion frame saying it too
 *     (issue 14 item 3).
 * A violation aborts (libFuzzer records the input).
 */
#ifndef FUZZ_OUTPUTS_H
#define FUZZ_OUTPUTS_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "oa_app.h"

#define FUZZ_CHECK(cond) \
    do { \
        if (!(cond)) { \
            abort(); \
        } \
    } while (0)

typedef struct {
    uint32_t solutions;
    uint32_t last_tick;
    uint32_t last_epochs, last_resets;
    oa_q32_t gps_speed_max_mps; /* bound on |gps_speed_mps|, set by the target */
    int poax_pending;           /* a $POAX went out; its tick's OA_Motion is still to come */
    int poax_saturated;         /* ... and its status had bit 3 */
} fuzz_outputs_t;

static inline void fuzz_on_solution(void *ctx, const oa_solution_t *sol, const struct oa_gps_obs *gps)
{
    fuzz_outputs_t *o = ctx;
    (void)gps;
    if (o->solutions > 0u) {
        FUZZ_CHECK(sol->tick == o->last_tick + 1u);
    }
    o->last_tick = sol->tick;
    o->solutions++;
    const uint32_t valid = sol->status & OA_STATUS_GPS_VALID, coast = sol->status & OA_STATUS_COASTING;
    FUZZ_CHECK((valid != 0u) != (coast != 0u));
    FUZZ_CHECK((sol->status & ~0xFFu) == 0u);
    FUZZ_CHECK(sol->speed_sigma_mps >= 0 && sol->distance_sigma_m >= 0);
    FUZZ_CHECK(sol->epochs >= o->last_epochs && sol->resets >= o->last_resets && sol->resets <= sol->epochs);
    o->last_epochs = sol->epochs;
    o->last_resets = sol->resets;
    FUZZ_CHECK(sol->utc_ms == UINT32_MAX || sol->utc_ms < 86400000u);
    FUZZ_CHECK(sol->gps_speed_mps <= o->gps_speed_max_mps && sol->gps_speed_mps >= -o->gps_speed_max_mps);
}

static inline int fuzz_hex(char c)
{
    return c >= '0' && c <= '9' ? c - '0' : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
}

static inline void fuzz_serial_write(void *ctx, const uint8_t *data, size_t len)
{
    fuzz_outputs_t *o = ctx;
    FUZZ_CHECK(len >= 6u && len <= 82u && data[0] == '$' && data[len - 2] == '\r' && data[len - 1] == '\n');
    if (memcmp(data, "$POAX,", 6) == 0) {
        /* the status is field 6: the hex digits after the sixth comma */
        size_t k = 0;
        for (int commas = 0; k < len && commas < 6; k++) {
            commas += data[k] == ',';
        }
        uint32_t status = 0;
        for (; k < len && fuzz_hex((char)data[k]) >= 0; k++) {
            status = status * 16u + (uint32_t)fuzz_hex((char)data[k]);
        }
        o->poax_pending = 1;
        o->poax_saturated = (status & OA_STATUS_SATURATED) != 0u;
    }
    uint8_t sum = 0;
    size_t i = 1;
    for (; i < len - 2 && data[i] != '*'; i++) {
        FUZZ_CHECK(data[i] >= 0x20u && data[i] <= 0x7Eu);
        sum ^= data[i];
    }
    FUZZ_CHECK(i + 5u == len);
    int hi = fuzz_hex((char)data[i + 1]), lo = fuzz_hex((char)data[i + 2]);
    FUZZ_CHECK(hi >= 0 && lo >= 0 && (uint8_t)(hi * 16 + lo) == sum);
}

static inline uint8_t fuzz_crc8_j1850(const uint8_t *d, size_t n)
{
    uint8_t crc = 0xFF;
    for (size_t i = 0; i < n; i++) {
        crc ^= d[i];
        for (int b = 0; b < 8; b++) {
            crc = (uint8_t)((crc & 0x80u) ? (crc << 1) ^ 0x1Du : crc << 1);
        }
    }
    return (uint8_t)(crc ^ 0xFFu);
}

static inline int fuzz_can_send(void *ctx, const oa_can_frame_t *f)
{
    fuzz_outputs_t *o = ctx;
    FUZZ_CHECK(f->dlc == 8u);
    if (!f->extended && f->id == OA_CAN_BASE_ID && o->poax_pending) {
        FUZZ_CHECK(!o->poax_saturated || (f->data[5] & OA_STATUS_SATURATED) != 0u);
        o->poax_pending = 0;
    }
    if (f->extended) {
        FUZZ_CHECK(((f->id >> 8) & 0xFFFFu) == 65256u); /* J1939 VDS */
    } else {
        FUZZ_CHECK(f->id >= OA_CAN_BASE_ID && f->id <= OA_CAN_BASE_ID + 4u);
        FUZZ_CHECK(fuzz_crc8_j1850(f->data, 7) == f->data[7]);
    }
    return OA_OK;
}

/* An app wired to the checkers above (J1939 on, so every encoder runs). */
static inline void fuzz_app_init(oa_app_t *app, fuzz_outputs_t *o, uint8_t strategy)
{
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.hal.ctx = o;
    cfg.hal.on_solution = fuzz_on_solution;
    cfg.hal.serial_write = fuzz_serial_write;
    cfg.hal.can_send = fuzz_can_send;
    cfg.can.j1939 = true;
    cfg.nav.strategy = (oa_strategy_t)(strategy % OA_STRATEGY_COUNT);
    memset(o, 0, sizeof *o);
    FUZZ_CHECK(oa_app_init(app, &cfg) == OA_OK);
}

#endif /* FUZZ_OUTPUTS_H */
