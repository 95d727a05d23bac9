/*
 * main.c - the STM32F205 image: bring the board up, wire the app's HAL callbacks to the
 * peripherals, feed its interrupt entry points, and run its poll loop.
 *
 * Two builds of this file:
 *   oneaxis.elf      samples from ADC1, started by the 10 Hz TIM2 tick;
 *   oneaxis-hil.elf  (OA_BOARD_HIL=1) samples from recorded ADC codes on USART3 (hil_feed.h),
 *                    through the same oa_app_isr_adc entry, in lockstep with the host.
 * Both answer "E" on USART3 with a "#END" status line; under the emulator they then
 * exit QEMU through semihosting (status 0 when no counter shows a loss, else 1).
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "board.h"
#include "hil_feed.h"
#include "stm32_adc.h"
#include "stm32_board.h"
#include "stm32_bxcan.h"
#include "stm32_iwdg.h"
#include "stm32_tim.h"
#include "stm32_usart.h"
#include "stm32f2_regs.h"

#include "oa_app.h"
#include "oa_ring.h"

#ifndef OA_BOARD_HIL
#define OA_BOARD_HIL 0
#endif

/* USART3 receive ring (HIL records / bench commands): ISR producer, main-loop consumer; an
 * oa_ring, whose push and pop carry the dmb the ISR-to-main handover needs (oa_ring.h). */
#define HIL_RING_SIZE 256u

static oa_app_t app;
static board_status_t board;
static stm32_usart_port_t gps_port, out_port, hil_port;
static stm32_adc_port_t adc_port;
static stm32_bxcan_port_t can_port;
static hil_feed_t hil;

static oa_ring_t hil_ring;
static uint8_t hil_ring_buf[HIL_RING_SIZE];
/* in flash, not on main's frame (main never returns: its frame is stack for good) */
static const oa_ring_config_t hil_ring_cfg = {.buffer = hil_ring_buf, .elem_size = 1u, .capacity = HIL_RING_SIZE};

static volatile uint32_t tick_count;      /* TIM2 updates */
static volatile uint32_t adc_samples;     /* samples handed to the app (ADC or HIL) */
static volatile uint64_t emu_time_cycles; /* TIM5 counts accumulated at each tick */
static uint32_t tim5_last;
static uint32_t can_failures;
/* Bumped by every handler: the main loop sleeps only if none ran since its last pass. */
static volatile uint32_t irq_events;

/* Cost hook: TIM5 counts (= instructions under -icount shift=0) per poll that did work, and
 * in the HIL image per sample step: the polls right after a sample is pushed, when every
 * byte before it is already processed, no GPS byte comes before the ack and USART3 is held
 * off, so that figure is the sample's own cost, the same on every run. */
static uint32_t poll_cost_max, poll_cost_last;
static uint64_t poll_cost_total;
static uint32_t poll_work_calls;
static uint32_t sample_cost_max;
static uint64_t sample_cost_total;

/* --- interrupt handlers: only move data into a ring --- */

void stm32_tim2_irq(void);
void stm32_usart1_irq(void);
void stm32_usart3_irq(void);

void stm32_tim2_irq(void)
{
    irq_events++;
    if (!stm32_tim_ack_update(STM32_TIM2)) {
        return;
    }
    tick_count++;
    uint32_t now = stm32_tim_count(STM32_TIM5);
    emu_time_cycles += (uint32_t)(now - tim5_last);
    tim5_last = now;
#if !OA_BOARD_HIL
    uint16_t code = 0u;
    if (stm32_adc_tick(&adc_port, &code)) {
        oa_app_isr_adc(&app, code, adc_samples);
        adc_samples++;
    }
#endif
}

void stm32_usart1_irq(void)
{
    irq_events++;
    uint32_t overruns = gps_port.rx_overruns;
    stm32_usart_rx_irq(&gps_port);
    if (gps_port.rx_overruns != overruns) {
        oa_app_isr_uart_overrun(&app); /* bytes lost in hardware: the app counts them too */
    }
}

void stm32_usart3_irq(void)
{
    irq_events++;
    stm32_usart_rx_irq(&hil_port);
}

static void gps_sink(void *ctx, uint8_t byte)
{
    oa_app_isr_uart_rx((oa_app_t *)ctx, byte);
}

static void hil_sink(void *ctx, uint8_t byte)
{
    (void)ctx;
    (void)oa_ring_push(&hil_ring, &byte); /* full: dropped and counted in its overruns */
}

/* --- the app's HAL callbacks --- */

static void hal_serial_write(void *ctx, const uint8_t *data, size_t len)
{
    (void)ctx;
    stm32_usart_write(&out_port, data, len);
}

static void hal_gps_write(void *ctx, const uint8_t *data, size_t len)
{
    (void)ctx;
    stm32_usart_write(&gps_port, data, len);
}

static int hal_can_send(void *ctx, const oa_can_frame_t *frame)
{
    (void)ctx;
    int err = stm32_bxcan_send(&can_port, frame);
    if (err != OA_OK) {
        can_failures++;
    }
    return err;
}

static void hal_set_led(void *ctx, int on)
{
    (void)ctx;
    board_set_led(on != 0);
}

/* --- status lines on USART3 --- */

static char *put_str(char *out, const char *text)
{
    for (uint32_t i = 0; i < 32u && *text != '\0'; i++) {
        *out++ = *text++;
    }
    return out;
}

static char *put_u64(char *out, uint64_t value)
{
    char digits[20];
    uint32_t n = 0;
    do {
        digits[n++] = (char)('0' + (uint32_t)(value % 10u));
        value /= 10u;
    } while (value != 0u && n < 20u);
    while (n > 0u) {
        *out++ = digits[--n];
    }
    return out;
}

static void hil_line(const char *text)
{
    stm32_usart_puts(&hil_port, text);
}

static uint32_t loss_count(void)
{
    const oa_app_counters_t *c = oa_app_counters(&app);
    return gps_port.rx_overruns + hil_port.rx_overruns + oa_ring_overruns(&hil_ring) + hil.rejected +
           out_port.tx_timeouts + gps_port.tx_timeouts + stm32_stray_irqs + c->uart_overruns + c->adc_overruns;
}

/* The #END fields in order (qemu_run.py and the docs read them by name), one name per
 * space-separated word: the line is built by one loop over this and the values array below
 * instead of a call per field. */
static const char end_names[] =
    "samples ticks emu_ns gps_rx out_tx hil_records hil_rejected overruns tx_timeouts adc_missed "
    "can_failures stray_irqs app_samples app_epochs app_uart_overruns app_adc_overruns "
    "app_lines_rejected stack_used stack_size poll_cost_max poll_cost_total poll_work_calls "
    "sample_cost_max sample_cost_total emulator";
#define END_FIELDS 25u

/* Not inlined: its status-line buffer must not sit in main's frame for the whole run. */
__attribute__((noinline)) static void report_and_stop(void)
{
    const oa_app_counters_t *counters = oa_app_counters(&app);
    const uint64_t values[END_FIELDS] = {
        adc_samples, tick_count, emu_time_cycles, gps_port.rx_bytes, out_port.tx_bytes, hil.records,
        hil.rejected, gps_port.rx_overruns + hil_port.rx_overruns + oa_ring_overruns(&hil_ring),
        out_port.tx_timeouts + gps_port.tx_timeouts, adc_port.missed, can_failures, stm32_stray_irqs,
        counters->samples, counters->epochs, counters->uart_overruns, counters->adc_overruns,
        counters->lines_rejected, board_stack_high_water(), board_stack_size(), poll_cost_max,
        poll_cost_total, poll_work_calls, sample_cost_max, sample_cost_total, board.emulator ? 1u : 0u};
    char line[STM32_USART_PUTS_MAX];
    char *p = put_str(line, "#END");
    const char *name = end_names;
    for (uint32_t i = 0; i < END_FIELDS; i++) {
        *p++ = ' ';
        while (*name != ' ' && *name != '\0') { /* one word: at most 18 characters */
            *p++ = *name++;
        }
        name += *name == ' ' ? 1 : 0;
        *p++ = '=';
        p = put_u64(p, values[i]);
    }
    *p++ = '\n';
    *p = '\0';
    hil_line(line);
    board_fault_stop(loss_count() == 0u ? 0u : 1u);
}

/* One poll, timed with TIM5 when it did work. */
static uint32_t poll_once(void)
{
    uint32_t start = stm32_tim_count(STM32_TIM5);
    uint32_t work = oa_app_poll(&app);
    if (work > 0u) {
        poll_cost_last = stm32_tim_count(STM32_TIM5) - start;
        poll_cost_total += poll_cost_last;
        poll_work_calls++;
        if (poll_cost_last > poll_cost_max) {
            poll_cost_max = poll_cost_last;
        }
    }
    return work;
}

/* Poll until idle (bounded); returns the TIM5 counts the working polls took. */
static uint32_t poll_until_idle(void)
{
    uint32_t cost = 0u;
    for (uint32_t i = 0; i < 64u && poll_once() > 0u; i++) {
        cost += poll_cost_last;
    }
    return cost;
}

/* The HIL sample waiting for its preceding GPS bytes, if any. */
static bool hil_pending;
static hil_feed_record_t hil_record;

#if OA_BOARD_HIL
static char *put_hex64(char *out, uint64_t value)
{
    static const char hex[] = "0123456789abcdef";
    for (unsigned i = 0; i < 16u; i++) { /* top nibble first; constant shifts, not variable ones */
        *out++ = hex[(uint32_t)(value >> 60)];
        value <<= 4;
    }
    return out;
}

/* "A <index> <cost> <tick> <speed> <distance> <bias> <bias_rate> <speed_sigma>
 * <distance_sigma> <status>": the solution after the sample at full precision (Q32 as 16
 * hex digits), for the host to compare with its own run of the same log. */
static void hil_ack(uint32_t index, uint32_t cost)
{
    const oa_solution_t *sol = oa_app_solution(&app);
    char line[200];
    char *p = put_str(line, "A ");
    p = put_u64(p, index);
    *p++ = ' ';
    p = put_u64(p, cost);
    *p++ = ' ';
    p = put_u64(p, sol->tick);
    const oa_q32_t values[] = {sol->speed_mps,       sol->distance_m,      sol->bias_mps2,
                               sol->bias_rate_mps3,  sol->speed_sigma_mps, sol->distance_sigma_m};
    for (size_t i = 0; i < sizeof(values) / sizeof(values[0]); i++) {
        *p++ = ' ';
        p = put_hex64(p, (uint64_t)values[i]);
    }
    *p++ = ' ';
    p = put_u64(p, sol->status);
    *p++ = '\n';
    *p = '\0';
    hil_line(line);
}
#endif

/* Drain USART3 records; in the HIL image, release a sample once the GPS UART has
 * received every byte that precedes it in the log, then process it and acknowledge. */
static bool hil_service(void)
{
    bool busy = false;
    uint8_t byte;
    while (!hil_pending && oa_ring_pop(&hil_ring, &byte) == OA_OK) {
        busy = true;
        hil_feed_kind_t kind = hil_feed_push(&hil, byte, &hil_record);
        if (kind == HIL_FEED_END) {
            poll_until_idle();
            report_and_stop();
        }
        if (kind == HIL_FEED_SAMPLE) {
#if OA_BOARD_HIL
            hil_pending = true;
#else
            hil.rejected++; /* the ADC image takes no recorded samples */
#endif
        }
    }
#if OA_BOARD_HIL
    if (hil_pending && gps_port.rx_bytes >= hil_record.gps_bytes) {
        (void)poll_until_idle(); /* every byte before the sample is processed before it */
        uint32_t index = adc_samples;
        oa_app_isr_adc(&app, hil_record.code, index);
        adc_samples = index + 1u;
        /* The host's next records would interrupt the timed step: hold USART3 off for it
         * (under QEMU the bytes wait in the socket; on hardware the step, ~0.1 ms, is
         * shorter than two characters at 115200 baud, and an overrun would be counted). */
        STM32_NVIC_ICER[STM32_IRQ_USART3 >> 5] = 1u << (STM32_IRQ_USART3 & 31u);
        uint32_t cost = poll_until_idle();
        STM32_NVIC_ISER[STM32_IRQ_USART3 >> 5] = 1u << (STM32_IRQ_USART3 & 31u);
        sample_cost_total += cost;
        if (cost > sample_cost_max) {
            sample_cost_max = cost;
        }
        hil_pending = false;
        hil_ack(index, cost);
        busy = true;
    }
#endif
    return busy;
}

int main(void)
{
    board_init(&board);
    stm32_tim_start_free(STM32_TIM5);
    tim5_last = stm32_tim_count(STM32_TIM5);

    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.hal.ctx = &app;
    cfg.hal.serial_write = hal_serial_write;
    cfg.hal.gps_write = hal_gps_write;
    cfg.hal.can_send = board.emulator ? NULL : hal_can_send; /* no bxCAN model in QEMU */
    cfg.hal.set_led = hal_set_led;
    if (oa_app_init(&app, &cfg) != OA_OK) {
        board_fault_stop(2u);
    }
    hil_feed_config_t hcfg;
    hil_feed_default_config(&hcfg);
    (void)hil_feed_init(&hil, &hcfg);
    (void)oa_ring_init(&hil_ring, &hil_ring_cfg); /* constant and valid (256: a power of two) */

    stm32_usart_config_t ucfg;
    stm32_usart_default_config(&ucfg);
    ucfg.pclk_hz = board.apb1_hz;
    ucfg.baud = BOARD_OUT_BAUD;
    stm32_usart_init(&out_port, STM32_USART2, &ucfg);
    ucfg.baud = BOARD_HIL_BAUD;
    ucfg.irq = STM32_IRQ_USART3;
    ucfg.irq_priority = BOARD_PRIO_USART_HIL;
    ucfg.sink = hil_sink;
    ucfg.sink_ctx = NULL;
    stm32_usart_init(&hil_port, STM32_USART3, &ucfg);
    ucfg.pclk_hz = board.apb2_hz;
    ucfg.baud = BOARD_GPS_BAUD;
    ucfg.irq = STM32_IRQ_USART1;
    ucfg.irq_priority = BOARD_PRIO_USART_GPS;
    ucfg.sink = gps_sink;
    ucfg.sink_ctx = &app;
    stm32_usart_init(&gps_port, STM32_USART1, &ucfg);

    if (!board.emulator) {
        bxcan_timing_config_t ccfg;
        bxcan_timing_default_config(&ccfg);
        ccfg.clock_hz = board.apb1_hz;
        ccfg.bitrate = BOARD_CAN_BITRATE;
        (void)stm32_bxcan_init(&can_port, &ccfg); /* not ready: sends fail and are counted */
        stm32_iwdg_start();
    }
#if !OA_BOARD_HIL
    stm32_adc_config_t acfg;
    stm32_adc_default_config(&acfg);
    stm32_adc_init(&adc_port, &acfg, board.emulator);
#endif
    oa_app_start(&app);

    stm32_tim_config_t tcfg;
    stm32_tim_default_config(&tcfg);
    tcfg.timer_hz = board.apb1_timer_hz;
    tcfg.rate_hz = OA_SAMPLE_RATE_HZ;
    tcfg.emulator = board.emulator;
#if !OA_BOARD_HIL
    (void)stm32_tim_start_periodic(STM32_TIM2, &tcfg);
#else
    (void)tcfg; /* the HIL feed is the sample clock */
#endif

    hil_line(OA_BOARD_HIL ? "#HIL READY\n" : "#ADC READY\n");

    for (;;) {
        uint32_t events_seen = irq_events;
        bool busy = hil_service();
        if (poll_once() > 0u) {
            busy = true;
        }
        if (!board.emulator) {
            stm32_iwdg_kick();
        }
        if (!busy) {
            /* Mask, re-check, sleep: an interrupt between the check and WFI still wakes it. */
            __asm volatile("cpsid i" ::: "memory");
            if (irq_events == events_seen) {
                __asm volatile("wfi");
            }
            __asm volatile("cpsie i" ::: "memory");
        }
    }
}
