/*
 * oa_garmin.h - set-up sentences for a Garmin GPS 25/15/16/17/18 receiver (NMEA input).
 *
 * Garmin's technical specifications (GPS 25 LP, GPS 15/15L/15H, GPS 16x/17x/18x) define
 * input sentences that configure which output sentences are sent:
 *   $PGRMO,,2          disable all output sentences
 *   $PGRMO,GPGGA,1     enable one sentence (mode 1), here GGA
 *   $PGRMO,PGRMV,1     enable Garmin's velocity sentence (east, north, up m/s)
 *   $PGRMC1,1          set the NMEA output period to 1 s (PGRMC1 field 1; empty
 *                      fields leave the other settings unchanged)
 * The driver writes them, each with its "*hh" checksum and CR LF, into a caller buffer
 * for the board's GPS UART (oa_app_hal_t.gps_write). It knows no UART and no timing.
 */
#ifndef OA_GARMIN_H
#define OA_GARMIN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "oa_err.h"

/* What the receiver should send. */
typedef struct {
    bool disable_all_first; /* $PGRMO,,2 before the enables (default true) */
    bool enable_gga;        /* $PGRMO,GPGGA,1 (default true) */
    bool enable_pgrmv;      /* $PGRMO,PGRMV,1 (default true) */
    bool enable_rmc;        /* $PGRMO,GPRMC,1 (default false: PGRMV gives the speed) */
    bool enable_pgrme;      /* $PGRMO,PGRME,1 (default false) */
    uint16_t output_period_s; /* $PGRMC1,<s>: 1..900; 0 sends no PGRMC1 (default 1) */
} oa_garmin_config_t;

/* Defaults: disable all, then GGA and PGRMV at 1 Hz. */
void oa_garmin_default_config(oa_garmin_config_t *cfg);

/* Write the set-up sentences into buf (size bytes, NUL-terminated when it fits) and the
 * byte count (without the NUL) into *len. OA_ERR_INVAL for a period above 900 s;
 * OA_ERR_FULL if buf is too small: *len then says how many bytes (plus 1 for the NUL) it
 * takes, and buf holds only whole sentences. */
oa_err_t oa_garmin_setup(const oa_garmin_config_t *cfg, char *buf, size_t size, size_t *len);

/* Write one "$<body>*hh\r\n" for body (the text between '$' and '*'). OA_ERR_FULL when it
 * does not fit in size bytes with its NUL; *len gets the sentence length either way. */
oa_err_t oa_garmin_sentence(const char *body, char *buf, size_t size, size_t *len);

#endif /* OA_GARMIN_H */
