/*
 * oa_checksum.h - the NMEA 0183 checksum, the one definition every reader and writer uses
 * (base layer: depends on nothing but <stddef.h>/<stdint.h>).
 */
#ifndef OA_CHECKSUM_H
#define OA_CHECKSUM_H

#include <stddef.h>
#include <stdint.h>

/* The NMEA checksum: XOR of the bytes strictly between '$' and '*' (data, len bytes);
 * 0 for a NULL data. */
uint8_t oa_checksum_nmea(const char *data, size_t len);

#endif /* OA_CHECKSUM_H */
