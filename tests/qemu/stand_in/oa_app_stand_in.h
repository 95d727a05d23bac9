/*
 * oa_app_stand_in.h - a stand-in for firmware/oa_app until it lands: the planned oa_app
 * API (init, start, the isr entry points, poll) over the existing core (oa_accel, oa_fix), integer-only.
 *
 * It exists so the board image and its QEMU test can be built and compared with the host
 * before the real app is merged; hal/stm32f2 and tests/qemu use it only while
 * firmware/oa_app.c does not exist. It runs the real estimator chain: drivers/oa_accel
 * (code -> m/s^2), firmware/oa_nav (window LS, delay buffer) fed with the speed of each
 * valid $PGRMV (stamped at its LF, valid OA_GPS_LATENCY_MS earlier), firmware/oa_sentence.
 * Output, one line each (NMEA checksum):
 *   $OASIL,<samples>,<len>,<xor>,<gps_err>*hh  a received GPS line, stamped at its LF
 *   $OASIS,<tick>,<code>,<speed>,<dist>,<bias>,<speed_sigma>,<status>*hh  every sample,
 *                                   the solution at full precision (Q32 as 16 hex digits)
 *   $POAX,...                       oa_sentence at 1 Hz
 */
#ifndef OA_APP_STAND_IN_H
#define OA_APP_STAND_IN_H

#include <stdint.h>

#include "oa_accel.h"
#include "oa_app.h"
#include "oa_config.h"
#include "oa_nav.h"
#include "oa_sentence.h"

typedef struct {
    oa_app_hal_t hal;
} oa_app_config_t;

typedef struct {
    oa_app_hal_t hal;
    oa_accel_t accel;
    volatile uint32_t uart_head, uart_tail;
    uint8_t uart_ring[OA_UART_RING_SIZE];
    volatile uint32_t adc_head, adc_tail;
    uint16_t adc_code[OA_ADC_RING_SIZE];
    uint32_t adc_index[OA_ADC_RING_SIZE];
    uint32_t uart_overruns; /* bytes dropped: ring full */
    uint32_t adc_overruns;  /* samples dropped: ring full */
    uint32_t line_overlong; /* lines longer than OA_NMEA_LINE_MAX (counted, dropped) */
    uint32_t line_len;
    uint8_t line_xor;
    char line[OA_NMEA_LINE_MAX];
    oa_nav_t nav;
    oa_sentence_t sentence;
    uint32_t gps_used;      /* $PGRMV speeds handed to oa_nav */
    uint32_t gps_rejected;  /* $PGRMV lines refused (syntax, checksum, or by oa_nav) */
    uint32_t samples;
    uint32_t lines;
    oa_q32_t speed_mps;
    oa_q32_t distance_m;
    uint32_t flags;
} oa_app_t;

/* No outputs. */
void oa_app_default_config(oa_app_config_t *cfg);
/* Prepare app; OA_ERR_INVAL for NULL. */
oa_err_t oa_app_init(oa_app_t *app, const oa_app_config_t *cfg);
/* Write the ready line. */
void oa_app_start(oa_app_t *app);
/* ISR: one ADC code and its sample index into the sample ring (full: counted). */
void oa_app_isr_adc(oa_app_t *app, uint16_t code, uint32_t index);
/* ISR: one received GPS byte into the byte ring (full: counted). */
void oa_app_isr_uart_rx(oa_app_t *app, uint8_t byte);
/* ISR: PPS edge (unused by the stand-in). */
void oa_app_isr_pps(oa_app_t *app);
/* Main loop: every queued byte, then one sample; returns work done (0 idle). */
int oa_app_poll(oa_app_t *app);

#endif /* OA_APP_STAND_IN_H */
