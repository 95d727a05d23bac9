/*
 * oa_linux_iio.c - IIO sysfs ADC channel (see oa_linux_iio.h).
 */
#include "oa_linux_iio.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

void oa_linux_iio_default_config(oa_linux_iio_config_t *cfg)
{
    cfg->code_max = 4095;
}

oa_err_t oa_linux_iio_parse_nano(const char *text, int64_t *nano)
{
    const char *p = text;
    int neg = 0;
    while (*p == ' ' || *p == '\t') {
        p++;
    }
    if (*p == '-' || *p == '+') {
        neg = (*p == '-');
        p++;
    }
    int64_t whole = 0;
    int64_t frac = 0;
    int digits = 0;
    int frac_digits = 0;
    for (; *p >= '0' && *p <= '9' && digits < 12; p++, digits++) {
        whole = whole * 10 + (*p - '0');
    }
    if (*p == '.') {
        p++;
        /* IIO prints up to 9 decimals; more are truncated, not rounded. */
        for (; *p >= '0' && *p <= '9'; p++) {
            if (frac_digits < 9) {
                frac = frac * 10 + (*p - '0');
                frac_digits++;
                digits++;
            }
        }
    }
    while (*p == ' ' || *p == '\n' || *p == '\r') {
        p++;
    }
    if (digits == 0 || *p != '\0') {
        return OA_ERR_SYNTAX;
    }
    for (; frac_digits < 9; frac_digits++) {
        frac *= 10;
    }
    int64_t v = whole * 1000000000 + frac;
    *nano = neg ? -v : v;
    return OA_OK;
}

/* Read a small attribute file from offset 0 (sysfs regenerates it on each read). */
static int iio_read_text(int fd, char *buf, size_t cap)
{
    ssize_t n = pread(fd, buf, cap - 1, 0);
    if (n < 0) {
        return -1;
    }
    buf[n] = '\0';
    return (int)n;
}

static int64_t iio_find_scale(const char *raw_path)
{
    char scale_path[224];
    size_t len = strlen(raw_path);
    const char *tails[2] = {NULL, NULL};
    char channel_scale[224];
    char shared_scale[224];
    /* in_voltage0_raw -> in_voltage0_scale, then the type-wide in_voltage_scale. */
    if (len > 4 && strcmp(raw_path + len - 4, "_raw") == 0 && len < sizeof channel_scale - 8) {
        snprintf(channel_scale, sizeof channel_scale, "%.*s_scale", (int)(len - 4), raw_path);
        tails[0] = channel_scale;
        size_t cut = len - 4;
        while (cut > 0 && raw_path[cut - 1] >= '0' && raw_path[cut - 1] <= '9') {
            cut--;
        }
        snprintf(shared_scale, sizeof shared_scale, "%.*s_scale", (int)cut, raw_path);
        tails[1] = shared_scale;
    }
    for (int i = 0; i < 2; i++) {
        if (tails[i] == NULL) {
            continue;
        }
        snprintf(scale_path, sizeof scale_path, "%s", tails[i]);
        int fd = open(scale_path, O_RDONLY | O_CLOEXEC);
        if (fd < 0) {
            continue;
        }
        char text[48];
        int64_t nano = 0;
        int n = iio_read_text(fd, text, sizeof text);
        close(fd);
        if (n > 0 && oa_linux_iio_parse_nano(text, &nano) == OA_OK && nano > 0) {
            /* IIO voltage scales are millivolts per code; 1e-9 mV units / 1000 = nV. */
            return nano / 1000;
        }
    }
    return 0;
}

oa_err_t oa_linux_iio_open(oa_linux_iio_t *iio, const char *raw_path,
                           const oa_linux_iio_config_t *cfg, char *err, size_t errlen)
{
    memset(iio, 0, sizeof *iio);
    iio->fd = -1;
    iio->cfg = *cfg;
    if (raw_path == NULL || strlen(raw_path) >= sizeof iio->path || cfg->code_max > 65535u) {
        snprintf(err, errlen, "adc: bad IIO path or code_max");
        return OA_ERR_INVAL;
    }
    memcpy(iio->path, raw_path, strlen(raw_path) + 1);
    iio->fd = open(raw_path, O_RDONLY | O_CLOEXEC);
    if (iio->fd < 0) {
        snprintf(err, errlen, "adc: cannot open IIO channel %s (%s)", raw_path, strerror(errno));
        return OA_ERR_IO;
    }
    iio->scale_nv = iio_find_scale(raw_path);
    return OA_OK;
}

oa_err_t oa_linux_iio_read(oa_linux_iio_t *iio, uint16_t *code)
{
    char text[32];
    if (iio->fd < 0 || iio_read_text(iio->fd, text, sizeof text) <= 0) {
        iio->count.read_failures++;
        return OA_ERR_IO;
    }
    int64_t nano = 0;
    if (oa_linux_iio_parse_nano(text, &nano) != OA_OK || nano % 1000000000 != 0) {
        iio->count.rejected++;
        return OA_ERR_SYNTAX;
    }
    int64_t v = nano / 1000000000;
    if (v < 0 || v > (int64_t)iio->cfg.code_max) {
        iio->count.rejected++;
        return OA_ERR_RANGE;
    }
    iio->count.reads++;
    *code = (uint16_t)v;
    return OA_OK;
}

void oa_linux_iio_close(oa_linux_iio_t *iio)
{
    if (iio->fd >= 0) {
        close(iio->fd);
    }
    iio->fd = -1;
}
