/*
 * oa_app.h - the firmware application: one caller-owned handle that ties the data path
 * together, top-down as the data flows:
 *
 *   interrupt entry points -> rings -> sampler / line reader -> parsers -> alignment
 *   -> estimator + navigation (oa_nav) -> outputs (serial sentence, CAN frames, raw record)
 *
 * A board (hal/stm32f2), the Linux program (hal/linux) and the replay harness (hal/replay)
 * all drive the same three kinds of call:
 *   - oa_app_isr_*: from interrupt context (or the replay's virtual clock); they only move
 *     data into a ring and count overruns, nothing else;
 *   - oa_app_poll: from the main loop; bounded work per call (see OA_APP_POLL_BUDGET);
 *   - the oa_app_hal_t callbacks: how the core reaches the outside (write bytes, send a frame).
 *
 * Timing rule (docs/timing.md): the core's clock is the sample index. An NMEA line is
 * stamped, when its LF is processed, with the number of samples processed before it; the
 * poll loop drains every received byte before it takes the next sample, so a replay that
 * calls the entry points in timestamp order, and a HIL bench that feeds in lockstep,
 * compute exactly what the board computes.
 */
#ifndef OA_APP_H
#define OA_APP_H

#include <stddef.h>
#include <stdint.h>

#include "oa_err.h"
#include "oa_solution.h"

struct oa_gps_obs; /* oa_align.h: one GPS epoch's velocity observation */

/* A CAN frame as the encoders produce it and a HAL sends it. */
typedef struct {
    uint32_t id;      /* 11-bit standard or 29-bit extended identifier */
    uint8_t extended; /* 1 for a 29-bit identifier (J1939) */
    uint8_t dlc;      /* 0..8 */
    uint8_t data[8];
} oa_can_frame_t;

/* How the core reaches the outside. Any callback may be NULL (that output is off). */
typedef struct {
    void *ctx;
    /* output sentences and raw records (USART2 on the board, a tty or file on Linux) */
    void (*serial_write)(void *ctx, const uint8_t *data, size_t len);
    /* bytes to the GPS receiver (its set-up sentences; USART1 TX on the board) */
    void (*gps_write)(void *ctx, const uint8_t *data, size_t len);
    /* one CAN frame; returns OA_OK or a negative oa_err_t (the core counts failures) */
    int (*can_send)(void *ctx, const oa_can_frame_t *frame);
    /* status LED on/off */
    void (*set_led)(void *ctx, int on);
    /* every solution, once per processed sample (host tools and tests; NULL on a board).
     * gps is the GPS observation applied at this sample, or NULL. */
    void (*on_solution)(void *ctx, const oa_solution_t *sol, const struct oa_gps_obs *gps);
} oa_app_hal_t;

#endif /* OA_APP_H */
