/*
 * oa_checksum.h - the NMEA 0183 checksum, the one definition every reader and writer uses
 * (base layer: depends on nothing but <stdbool.h>/<stddef.h>/<stdint.h>).
 */
#ifndef OA_CHECKSUM_H
#define OA_CHECKSUM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* The NMEA checksum: XOR of the bytes strictly between '$' and '*' (data, len bytes);
 * 0 for a NULL data. */
uint8_t oa_checksum_nmea(const char *data, size_t len);

/* Finish a sentence in place: buf[0..len) holds '$' and the fields; "*HH" (upper-case hex of
 * the checksum of buf[1..len)) goes at buf + len, then CR LF when crlf, then a NUL. The length
 * without the NUL, or 0 with nothing written when buf is NULL, does not start with '$' or
 * cap (which counts the NUL) is short. Every writer of a sentence ends it here: the receiver's
 * set-up (oa_garmin), the simulator, the importers and the fault injector, so there is one
 * way a checksum is spelled. */
size_t oa_checksum_finish(char *buf, size_t len, size_t cap, bool crlf);

#endif /* OA_CHECKSUM_H */
