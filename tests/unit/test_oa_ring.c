/* Unit tests for oa_ring: FIFO order, full ring drops and counts (never overwrites),
 * power-of-two checks, struct elements, and a two-thread producer/consumer run. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <pthread.h>
#include <string.h>

#include "oa_ring.h"

typedef struct {
    uint16_t code;
    uint32_t index;
} rec_t;

static void test_init_checks(void **state)
{
    (void)state;
    uint8_t buf[8];
    oa_ring_t ring;
    oa_ring_config_t cfg;
    oa_ring_default_config(&cfg);
    assert_int_equal(cfg.capacity, OA_UART_RING_SIZE);
    assert_int_equal(cfg.elem_size, 1);
    assert_int_equal(oa_ring_init(&ring, &cfg), OA_ERR_INVAL); /* no buffer */
    cfg.buffer = buf;
    cfg.capacity = 6;
    assert_int_equal(oa_ring_init(&ring, &cfg), OA_ERR_INVAL); /* not a power of two */
    cfg.capacity = 0;
    assert_int_equal(oa_ring_init(&ring, &cfg), OA_ERR_INVAL);
    cfg.capacity = 8;
    cfg.elem_size = 0;
    assert_int_equal(oa_ring_init(&ring, &cfg), OA_ERR_INVAL);
    cfg.elem_size = 1;
    assert_int_equal(oa_ring_init(&ring, &cfg), OA_OK);
    assert_int_equal(oa_ring_count(&ring), 0);
}

static void test_fifo_and_overrun(void **state)
{
    (void)state;
    uint8_t buf[4];
    oa_ring_t ring;
    oa_ring_config_t cfg;
    oa_ring_default_config(&cfg);
    cfg.buffer = buf;
    cfg.capacity = 4;
    assert_int_equal(oa_ring_init(&ring, &cfg), OA_OK);
    uint8_t out = 0;
    assert_int_equal(oa_ring_pop(&ring, &out), OA_ERR_EMPTY);
    for (uint8_t i = 0; i < 4; i++) {
        assert_int_equal(oa_ring_push(&ring, &i), OA_OK);
    }
    assert_int_equal(oa_ring_count(&ring), 4); /* every slot usable */
    /* a UART overrun: the fifth byte is dropped and counted, the four queued survive */
    uint8_t extra = 99;
    assert_int_equal(oa_ring_push(&ring, &extra), OA_ERR_FULL);
    assert_int_equal(oa_ring_push(&ring, &extra), OA_ERR_FULL);
    assert_int_equal(oa_ring_overruns(&ring), 2);
    assert_int_equal(oa_ring_count(&ring), 4);
    for (uint8_t i = 0; i < 4; i++) {
        assert_int_equal(oa_ring_pop(&ring, &out), OA_OK);
        assert_int_equal(out, i);
    }
    assert_int_equal(oa_ring_pop(&ring, &out), OA_ERR_EMPTY);
    assert_int_equal(oa_ring_overruns(&ring), 2);
    /* wraps around the buffer many times */
    for (uint32_t i = 0; i < 1000; i++) {
        uint8_t v = (uint8_t)i;
        assert_int_equal(oa_ring_push(&ring, &v), OA_OK);
        assert_int_equal(oa_ring_pop(&ring, &out), OA_OK);
        assert_int_equal(out, v);
    }
}

static void test_struct_elements(void **state)
{
    (void)state;
    rec_t buf[OA_ADC_RING_SIZE];
    oa_ring_t ring;
    oa_ring_config_t cfg = {buf, sizeof(rec_t), OA_ADC_RING_SIZE};
    assert_int_equal(oa_ring_init(&ring, &cfg), OA_OK);
    /* 20 records, or a full ring where it is smaller (the board's 8) */
    const uint32_t n = OA_ADC_RING_SIZE < 20u ? OA_ADC_RING_SIZE : 20u;
    for (uint32_t i = 0; i < n; i++) {
        rec_t r = {(uint16_t)(1000 + i), i};
        assert_int_equal(oa_ring_push(&ring, &r), OA_OK);
    }
    for (uint32_t i = 0; i < n; i++) {
        rec_t r;
        assert_int_equal(oa_ring_pop(&ring, &r), OA_OK);
        assert_int_equal(r.code, 1000 + i);
        assert_int_equal(r.index, i);
    }
}

#define STRESS_N 200000u
static oa_ring_t stress_ring;
static uint32_t stress_buf[64];
static uint32_t stress_full_tries;

/* Retries when full (an ISR cannot, but this makes every value pass through), and counts
 * its own failed tries so the ring's overrun counter can be checked against them. */
static void *producer(void *arg)
{
    (void)arg;
    uint32_t full = 0;
    for (uint32_t i = 0; i < STRESS_N; i++) {
        while (oa_ring_push(&stress_ring, &i) != OA_OK) {
            full++;
        }
    }
    stress_full_tries = full;
    return NULL;
}

/* A real producer thread against a real consumer: every value comes out once, in order,
 * untorn, and the overrun counter equals the pushes refused. */
static void test_two_threads(void **state)
{
    (void)state;
    oa_ring_config_t cfg = {stress_buf, sizeof(uint32_t), 64};
    assert_int_equal(oa_ring_init(&stress_ring, &cfg), OA_OK);
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, producer, NULL), 0);
    uint32_t expect = 0, bad = 0;
    while (expect < STRESS_N) {
        uint32_t v;
        if (oa_ring_pop(&stress_ring, &v) == OA_OK) {
            if (v != expect) {
                bad++;
            }
            expect++;
        }
    }
    pthread_join(th, NULL);
    uint32_t v;
    assert_int_equal(oa_ring_pop(&stress_ring, &v), OA_ERR_EMPTY);
    assert_int_equal(bad, 0);
    assert_int_equal(oa_ring_overruns(&stress_ring), stress_full_tries);
    print_message("ring stress: %u values through a 64-slot ring between two threads, in order; %u full pushes counted\n",
                  STRESS_N, oa_ring_overruns(&stress_ring));
}

/* peek/release (issue 16): the span stops at the buffer's end and resumes at its start, a
 * release beyond what is queued is held at it, and released slots are the producer's again. */
static void test_peek_release(void **state)
{
    (void)state;
    uint8_t buf[8];
    oa_ring_t ring;
    oa_ring_config_t cfg = {buf, 1, 8};
    assert_int_equal(oa_ring_init(&ring, &cfg), OA_OK);
    const void *span = NULL;
    assert_int_equal(oa_ring_peek(&ring, &span), 0);
    oa_ring_release(&ring, 5); /* nothing queued: tail stays */
    assert_int_equal(oa_ring_count(&ring), 0);
    for (uint8_t i = 0; i < 6u; i++) {
        assert_int_equal(oa_ring_push(&ring, &i), OA_OK);
    }
    assert_int_equal(oa_ring_peek(&ring, &span), 6);
    assert_ptr_equal(span, buf);
    oa_ring_release(&ring, 5);
    assert_int_equal(oa_ring_count(&ring), 1);
    for (uint8_t i = 6; i < 13u; i++) { /* slots 6, 7, then 0..4 again */
        assert_int_equal(oa_ring_push(&ring, &i), OA_OK);
    }
    uint8_t extra = 99;
    assert_int_equal(oa_ring_push(&ring, &extra), OA_ERR_FULL);
    /* 5, 6, 7 to the buffer's end, then 8..12 from its start */
    assert_int_equal(oa_ring_peek(&ring, &span), 3);
    assert_ptr_equal(span, buf + 5);
    assert_memory_equal(span, ((const uint8_t[]){5, 6, 7}), 3);
    oa_ring_release(&ring, 3);
    assert_int_equal(oa_ring_peek(&ring, &span), 5);
    assert_ptr_equal(span, buf);
    assert_memory_equal(span, ((const uint8_t[]){8, 9, 10, 11, 12}), 5);
    oa_ring_release(&ring, 100); /* held at the 5 queued */
    assert_int_equal(oa_ring_count(&ring), 0);
    assert_int_equal(oa_ring_peek(&ring, &span), 0);
    assert_int_equal(oa_ring_overruns(&ring), 1);
    /* the ring still works as a FIFO after wrapping by releases */
    assert_int_equal(oa_ring_push(&ring, &extra), OA_OK);
    uint8_t got = 0;
    assert_int_equal(oa_ring_pop(&ring, &got), OA_OK);
    assert_int_equal(got, 99);
}

/* The span consumer against a real producer thread: every value once, in order. */
static void *byte_producer(void *arg)
{
    oa_ring_t *ring = arg;
    for (uint32_t i = 0; i < STRESS_N; i++) {
        uint8_t b = (uint8_t)(i * 7u);
        while (oa_ring_push(ring, &b) != OA_OK) {
        }
    }
    return NULL;
}

static void test_two_threads_spans(void **state)
{
    (void)state;
    static uint8_t buf[64];
    static oa_ring_t ring;
    oa_ring_config_t cfg = {buf, 1, 64};
    assert_int_equal(oa_ring_init(&ring, &cfg), OA_OK);
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, byte_producer, &ring), 0);
    uint32_t expect = 0, bad = 0, spans = 0;
    while (expect < STRESS_N) {
        const void *span = NULL;
        uint32_t n = oa_ring_peek(&ring, &span);
        /* consume part of the span now and then, as a line event would stop the reader */
        uint32_t take = (n > 3u && (spans & 1u) != 0u) ? n / 2u : n;
        for (uint32_t k = 0; k < take; k++) {
            if (((const uint8_t *)span)[k] != (uint8_t)(expect * 7u)) {
                bad++;
            }
            expect++;
        }
        oa_ring_release(&ring, take);
        spans += n != 0u;
    }
    pthread_join(th, NULL);
    assert_int_equal(bad, 0);
    assert_int_equal(oa_ring_count(&ring), 0);
    print_message("ring spans: %u bytes in %u spans between two threads, in order\n", STRESS_N, spans);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_checks),
        cmocka_unit_test(test_fifo_and_overrun),
        cmocka_unit_test(test_struct_elements),
        cmocka_unit_test(test_two_threads),
        cmocka_unit_test(test_peek_release),
        cmocka_unit_test(test_two_threads_spans),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
