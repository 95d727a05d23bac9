/*
 * oa_checksum.c - the NMEA 0183 checksum (oa_checksum.h).
 */
#include "oa_checksum.h"

uint8_t oa_checksum_nmea(const char *data, size_t len)
{
    uint8_t sum = 0;
    if (data == NULL) {
        return 0;
    }
    for (size_t i = 0; i < len; i++) {
        sum ^= (uint8_t)data[i];
    }
    return sum;
}

size_t oa_checksum_finish(char *buf, size_t len, size_t cap, bool crlf)
{
    static const char hex_digits[] = "0123456789ABCDEF";
    const size_t total = len + (crlf ? 5u : 3u);
    /* total < cap leaves the NUL its byte (len indexes a buffer of cap bytes: no wrap) */
    if (buf == NULL || len == 0u || total >= cap || buf[0] != '$') {
        return 0;
    }
    const uint8_t sum = oa_checksum_nmea(buf + 1, len - 1u);
    char *p = buf + len;
    *p++ = '*';
    *p++ = hex_digits[sum >> 4];
    *p++ = hex_digits[sum & 0x0Fu];
    if (crlf) {
        *p++ = '\r';
        *p++ = '\n';
    }
    *p = '\0';
    return total;
}
