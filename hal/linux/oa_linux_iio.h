/*
 * oa_linux_iio.h - one ADC channel through the Linux IIO sysfs interface.
 *
 * The path is the channel's raw attribute, e.g.
 *   /sys/bus/iio/devices/iio:device0/in_voltage0_raw
 * Its scale (millivolts per code) is read once from in_voltage0_scale beside it, or the
 * device-wide in_voltage_scale; a channel without one has scale 0 ("unknown"). Any file
 * tree of the same shape works, which is how the tests feed it without an ADC.
 */
#ifndef OA_LINUX_IIO_H
#define OA_LINUX_IIO_H

#include <stddef.h>
#include <stdint.h>

#include "oa_err.h"

typedef struct {
    uint32_t code_max; /* highest code accepted (4095 for 12 bits); above is a rejection */
} oa_linux_iio_config_t;

typedef struct {
    uint32_t reads;        /* samples read */
    uint32_t read_failures; /* reads that failed (device gone, I/O error) */
    uint32_t rejected;     /* values that were not a number in 0..code_max */
} oa_linux_iio_counters_t;

typedef struct {
    int fd;
    int64_t scale_nv;      /* nanovolts per code from the _scale file, 0 if there is none */
    char path[192];
    oa_linux_iio_config_t cfg;
    oa_linux_iio_counters_t count;
} oa_linux_iio_t;

/* Default: 12-bit codes (code_max 4095). */
void oa_linux_iio_default_config(oa_linux_iio_config_t *cfg);

/* Open the raw attribute and read its scale. OA_ERR_IO if it cannot be opened (err names
 * it), OA_ERR_INVAL for a path too long or a code_max above 65535. */
oa_err_t oa_linux_iio_open(oa_linux_iio_t *iio, const char *raw_path,
                           const oa_linux_iio_config_t *cfg, char *err, size_t errlen);

/* Read one conversion into *code. OA_OK; OA_ERR_IO (counted in read_failures);
 * OA_ERR_SYNTAX or OA_ERR_RANGE for a value that is not a code (counted in rejected). */
oa_err_t oa_linux_iio_read(oa_linux_iio_t *iio, uint16_t *code);

/* Parse an IIO fixed-point decimal ("0.805664062", "-3", "2.5") into nano-units. */
oa_err_t oa_linux_iio_parse_nano(const char *text, int64_t *nano);

/* Close the channel; counters stay readable. */
void oa_linux_iio_close(oa_linux_iio_t *iio);

#endif /* OA_LINUX_IIO_H */
