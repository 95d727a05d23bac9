/*
 * oa_ring.h - the ISR-to-main ring: single producer (an interrupt), single consumer (the
 * main loop), fixed-size elements in a caller-supplied buffer, no locks.
 *
 * The capacity is a power of two and the head/tail indices run free (uint32_t, compared
 * by difference), so all `capacity` slots are usable and "full" needs no spare slot.
 * Only the producer writes head and the overrun counter; only the consumer writes tail.
 * Publication order is enforced with a barrier: on ARM a `dmb` (Cortex-M3/M4 reorder
 * nothing across it, and it also orders the store against a DMA or a second core), on a
 * host C11 acquire/release atomics. A push into a full ring drops the new element and
 * counts it in `overruns`: what was already queued is never overwritten.
 */
#ifndef OA_RING_H
#define OA_RING_H

#include <stddef.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"

#if defined(__arm__) || defined(__STDC_NO_ATOMICS__)
typedef volatile uint32_t oa_ring_index_t; /* ordered by explicit dmb */
#else
#include <stdatomic.h> /* freestanding C11 header: no libc code */
typedef _Atomic uint32_t oa_ring_index_t;
#endif

/* Where the ring lives and what it holds. */
typedef struct {
    void *buffer;      /* capacity * elem_size bytes, owned by the caller */
    size_t elem_size;  /* bytes per element, >= 1 (1 for UART bytes) */
    uint32_t capacity; /* elements; a power of two, 1 .. 2^31 */
} oa_ring_config_t;

/* The ring: caller-owned, filled by oa_ring_init. Fields are private. */
typedef struct {
    uint8_t *buffer;
    size_t elem_size;
    uint32_t mask;
    oa_ring_index_t head;     /* next slot to write; producer only */
    oa_ring_index_t tail;     /* next slot to read; consumer only */
    oa_ring_index_t overruns; /* pushes dropped because the ring was full; producer only */
} oa_ring_t;

/* Defaults: a byte ring of OA_UART_RING_SIZE elements; buffer must still be set. */
void oa_ring_default_config(oa_ring_config_t *cfg);

/* Check cfg and make an empty ring. OA_ERR_INVAL: NULL buffer, elem_size 0, capacity not a
 * power of two (or 0, or above 2^31). */
oa_err_t oa_ring_init(oa_ring_t *ring, const oa_ring_config_t *cfg);

/* Producer (ISR): copy one element in. OA_ERR_FULL when full: dropped and counted. */
oa_err_t oa_ring_push(oa_ring_t *ring, const void *elem);

/* Consumer (main loop): copy the oldest element out. OA_ERR_EMPTY when there is none. */
oa_err_t oa_ring_pop(oa_ring_t *ring, void *elem);

/* Consumer (main loop), without copying: the oldest queued elements that lie contiguously
 * in the buffer (up to its end; the rest follows from the start on the next call). Returns
 * their count (0 when empty) and points *elems at the first. They stay the consumer's, never
 * overwritten by the producer, until oa_ring_release hands them back: read them in place. */
uint32_t oa_ring_peek(oa_ring_t *ring, const void **elems);

/* Consumer: hand back the first n elements of the last peek (consumed). n is held at what is
 * queued, so a too large n can never move tail past head. */
void oa_ring_release(oa_ring_t *ring, uint32_t n);

/* Elements queued now (a snapshot; the producer may add more meanwhile). */
uint32_t oa_ring_count(const oa_ring_t *ring);

/* Pushes dropped because the ring was full, since init. */
uint32_t oa_ring_overruns(const oa_ring_t *ring);

#endif /* OA_RING_H */
