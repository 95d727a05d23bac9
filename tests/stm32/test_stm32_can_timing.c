/*
 * test_stm32_can_timing.c - bxCAN bit timing and mailbox packing of hal/stm32f2, on the host.
 *
 * Expected values come from an independent brute force over every BRP/TS1/TS2 the
 * reference manual allows (the oracle below), or from decoding what the code packed.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "bxcan_timing.h"

/* Smallest |sample point - want| (permille, as a rational num/tq scaled by 1e6) over all
 * exact timings with TS2 >= 2; -1 when none exists. */
static long long oracle_best_error(uint32_t clock, uint32_t rate, uint32_t want)
{
    long long best = -1;
    for (uint32_t brp = 1; brp <= 1024; brp++) {
        for (uint32_t ts1 = 1; ts1 <= 16; ts1++) {
            for (uint32_t ts2 = 2; ts2 <= 8; ts2++) {
                uint32_t tq = 1 + ts1 + ts2;
                if (tq < 8 || (uint64_t)brp * tq * rate != clock) {
                    continue;
                }
                long long err = llabs((long long)(1 + ts1) * 1000 - (long long)want * tq) * 1000000 / tq;
                if (best < 0 || err < best) {
                    best = err;
                }
            }
        }
    }
    return best;
}

static void check_timing(uint32_t clock, uint32_t rate)
{
    bxcan_timing_config_t cfg;
    bxcan_timing_default_config(&cfg);
    cfg.clock_hz = clock;
    cfg.bitrate = rate;
    bxcan_timing_t t;
    oa_err_t err = bxcan_timing_compute(&cfg, &t);
    long long best = oracle_best_error(clock, rate, cfg.sample_point_permille);
    if (best < 0) {
        assert_int_equal(err, OA_ERR_INVAL);
        return;
    }
    assert_int_equal(err, OA_OK);
    uint32_t tq = 1u + t.ts1 + t.ts2;
    assert_int_equal((uint64_t)t.brp * tq * rate, clock);
    assert_in_range(t.ts1, 1, 16);
    assert_in_range(t.ts2, 2, 8);
    assert_int_equal(t.sjw, t.ts2 < 4 ? t.ts2 : 4);
    long long mine = llabs((long long)(1 + t.ts1) * 1000 - (long long)cfg.sample_point_permille * tq) * 1000000 / tq;
    assert_int_equal(mine, best);
    /* BTR decodes back to the fields */
    assert_int_equal((t.btr & 0x3FFu) + 1u, t.brp);
    assert_int_equal(((t.btr >> 16) & 0xFu) + 1u, t.ts1);
    assert_int_equal(((t.btr >> 20) & 0x7u) + 1u, t.ts2);
    assert_int_equal(((t.btr >> 24) & 0x3u) + 1u, t.sjw);
    assert_int_equal(t.btr & 0xC0000000u, 0u); /* never loop-back or silent */
}

static void test_board_clock_500k(void **state)
{
    (void)state;
    check_timing(30000000u, 500000u); /* APB1 at 120 MHz SYSCLK */
    check_timing(16000000u, 500000u); /* HSI fallback */
}

static void test_clock_rate_grid(void **state)
{
    (void)state;
    static const uint32_t clocks[] = {8000000u, 16000000u, 24000000u, 30000000u, 36000000u, 42000000u, 7000000u};
    static const uint32_t rates[] = {10000u, 50000u, 125000u, 250000u, 500000u, 800000u, 1000000u};
    for (size_t c = 0; c < sizeof(clocks) / sizeof(clocks[0]); c++) {
        for (size_t r = 0; r < sizeof(rates) / sizeof(rates[0]); r++) {
            check_timing(clocks[c], rates[r]);
        }
    }
}

static void test_invalid_config(void **state)
{
    (void)state;
    bxcan_timing_config_t cfg;
    bxcan_timing_t t;
    bxcan_timing_default_config(&cfg);
    cfg.bitrate = 0u;
    assert_int_equal(bxcan_timing_compute(&cfg, &t), OA_ERR_INVAL);
    bxcan_timing_default_config(&cfg);
    cfg.sample_point_permille = 990u;
    assert_int_equal(bxcan_timing_compute(&cfg, &t), OA_ERR_INVAL);
    assert_int_equal(bxcan_timing_compute(NULL, &t), OA_ERR_INVAL);
    assert_int_equal(bxcan_timing_compute(&cfg, NULL), OA_ERR_INVAL);
    /* 7 MHz cannot make 1 Mbit/s with >= 8 quanta */
    bxcan_timing_default_config(&cfg);
    cfg.clock_hz = 7000000u;
    cfg.bitrate = 1000000u;
    assert_int_equal(bxcan_timing_compute(&cfg, &t), OA_ERR_INVAL);
}

static void test_mailbox_pick(void **state)
{
    (void)state;
    const uint32_t tme0 = 1u << 26, tme1 = 1u << 27, tme2 = 1u << 28;
    assert_int_equal(bxcan_mbox_pick(tme0 | tme1 | tme2), 0);
    assert_int_equal(bxcan_mbox_pick(tme1 | tme2), 1);
    assert_int_equal(bxcan_mbox_pick(tme2), 2);
    assert_int_equal(bxcan_mbox_pick(0u), OA_ERR_FULL);
    /* status bits outside TME (RQCP, TXOK, CODE, LOW) never count as a free box */
    assert_int_equal(bxcan_mbox_pick(0xE3FFFFFFu & ~(tme0 | tme1 | tme2)), OA_ERR_FULL);
}

static void test_mailbox_encode(void **state)
{
    (void)state;
    oa_can_frame_t f = {.id = 0x123u, .extended = 0u, .dlc = 8u, .data = {1, 2, 3, 4, 5, 6, 7, 8}};
    bxcan_mbox_words_t w;
    assert_int_equal(bxcan_mbox_encode(&f, &w), OA_OK);
    assert_int_equal(w.tir >> 21, f.id);
    assert_int_equal(w.tir & 7u, 0u); /* IDE, RTR, TXRQ clear */
    assert_int_equal(w.tdtr & 15u, 8u);
    for (unsigned i = 0; i < 4; i++) {
        assert_int_equal((w.tdlr >> (8 * i)) & 0xFFu, f.data[i]);
        assert_int_equal((w.tdhr >> (8 * i)) & 0xFFu, f.data[i + 4]);
    }
    oa_can_frame_t x = {.id = 0x18FEF100u, .extended = 1u, .dlc = 3u, .data = {0xAA, 0xBB, 0xCC, 0xDD, 0xEE}};
    assert_int_equal(bxcan_mbox_encode(&x, &w), OA_OK);
    assert_int_equal(w.tir >> 3, x.id);
    assert_int_equal(w.tir & 7u, 4u); /* IDE */
    assert_int_equal(w.tdlr, 0x00CCBBAAu); /* bytes past dlc are not sent */
    assert_int_equal(w.tdhr, 0u);
    oa_can_frame_t bad = f;
    bad.dlc = 9u;
    assert_int_equal(bxcan_mbox_encode(&bad, &w), OA_ERR_INVAL);
    bad = f;
    bad.id = 0x800u;
    assert_int_equal(bxcan_mbox_encode(&bad, &w), OA_ERR_INVAL);
    bad = x;
    bad.id = 0x20000000u;
    assert_int_equal(bxcan_mbox_encode(&bad, &w), OA_ERR_INVAL);
}

static void test_esr_state(void **state)
{
    (void)state;
    assert_int_equal(bxcan_esr_state(0u), 0);
    assert_int_equal(bxcan_esr_state(1u), 1);
    assert_int_equal(bxcan_esr_state(3u), 2);
    assert_int_equal(bxcan_esr_state(7u | (255u << 16)), 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_board_clock_500k), cmocka_unit_test(test_clock_rate_grid),
        cmocka_unit_test(test_invalid_config),   cmocka_unit_test(test_mailbox_pick),
        cmocka_unit_test(test_mailbox_encode),   cmocka_unit_test(test_esr_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
