/*
 * oa_ring.c - lock-free SPSC ring (see oa_ring.h for the memory-ordering contract).
 */
#include "oa_ring.h"

#include <string.h>

#if defined(__arm__) || defined(__STDC_NO_ATOMICS__)
/* ARMv6-M and ARMv7-M both have dmb; it also keeps the compiler from moving the copy. */
#define OA_RING_DMB() __asm__ volatile("dmb" ::: "memory")

static uint32_t load_acquire(const oa_ring_index_t *p)
{
    uint32_t v = *p;
    OA_RING_DMB();
    return v;
}

static uint32_t load_relaxed(const oa_ring_index_t *p)
{
    return *p;
}

static void store_release(oa_ring_index_t *p, uint32_t v)
{
    OA_RING_DMB();
    *p = v;
}
#else
static uint32_t load_acquire(const oa_ring_index_t *p)
{
    return atomic_load_explicit(p, memory_order_acquire);
}

static uint32_t load_relaxed(const oa_ring_index_t *p)
{
    return atomic_load_explicit(p, memory_order_relaxed);
}

static void store_release(oa_ring_index_t *p, uint32_t v)
{
    atomic_store_explicit(p, v, memory_order_release);
}
#endif

void oa_ring_default_config(oa_ring_config_t *cfg)
{
    cfg->buffer = NULL;
    cfg->elem_size = 1;
    cfg->capacity = OA_UART_RING_SIZE;
}

oa_err_t oa_ring_init(oa_ring_t *ring, const oa_ring_config_t *cfg)
{
    if (ring == NULL || cfg == NULL || cfg->buffer == NULL || cfg->elem_size == 0u ||
        cfg->capacity == 0u || cfg->capacity > (UINT32_C(1) << 31) ||
        (cfg->capacity & (cfg->capacity - 1u)) != 0u) {
        return OA_ERR_INVAL;
    }
    ring->buffer = (uint8_t *)cfg->buffer;
    ring->elem_size = cfg->elem_size;
    ring->mask = cfg->capacity - 1u;
    store_release(&ring->head, 0);
    store_release(&ring->tail, 0);
    store_release(&ring->overruns, 0);
    return OA_OK;
}

oa_err_t oa_ring_push(oa_ring_t *ring, const void *elem)
{
    uint32_t head = load_relaxed(&ring->head);
    uint32_t tail = load_acquire(&ring->tail); /* the consumer's copy-out is finished */
    if (head - tail > ring->mask) {
        /* full: the producer alone writes this counter, so a plain increment is safe;
         * it stops at UINT32_MAX instead of wrapping back to "no overrun" */
        uint32_t n = load_relaxed(&ring->overruns);
        if (n != UINT32_MAX) {
            store_release(&ring->overruns, n + 1u);
        }
        return OA_ERR_FULL;
    }
    memcpy(ring->buffer + (size_t)(head & ring->mask) * ring->elem_size, elem, ring->elem_size);
    store_release(&ring->head, head + 1u); /* the element is visible before the index */
    return OA_OK;
}

oa_err_t oa_ring_pop(oa_ring_t *ring, void *elem)
{
    uint32_t tail = load_relaxed(&ring->tail);
    uint32_t head = load_acquire(&ring->head); /* the producer's copy-in is visible */
    if (head == tail) {
        return OA_ERR_EMPTY;
    }
    memcpy(elem, ring->buffer + (size_t)(tail & ring->mask) * ring->elem_size, ring->elem_size);
    store_release(&ring->tail, tail + 1u); /* the slot is read before it is handed back */
    return OA_OK;
}

uint32_t oa_ring_peek(oa_ring_t *ring, const void **elems)
{
    uint32_t tail = load_relaxed(&ring->tail);
    uint32_t head = load_acquire(&ring->head); /* the producer's copies-in are visible */
    uint32_t queued = head - tail;
    uint32_t slot = tail & ring->mask;
    uint32_t to_end = ring->mask + 1u - slot; /* slots from tail to the buffer's end */
    *elems = ring->buffer + (size_t)slot * ring->elem_size;
    return queued < to_end ? queued : to_end;
}

void oa_ring_release(oa_ring_t *ring, uint32_t n)
{
    uint32_t tail = load_relaxed(&ring->tail);
    uint32_t queued = load_acquire(&ring->head) - tail;
    /* the slots were read in place before this store hands them back */
    store_release(&ring->tail, tail + (n < queued ? n : queued));
}

uint32_t oa_ring_count(const oa_ring_t *ring)
{
    uint32_t tail = load_acquire(&ring->tail);
    uint32_t head = load_acquire(&ring->head);
    return head - tail;
}

uint32_t oa_ring_overruns(const oa_ring_t *ring)
{
    return load_acquire(&ring->overruns);
}
