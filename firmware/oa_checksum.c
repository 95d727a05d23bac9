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
