/*
 * bench_main.c - oneaxis-bench.elf: the Cortex-M3 cost of the core, section by section,
 * measured on QEMU netduino2 under -icount shift=0 (TIM5 then counts one per executed
 * instruction, repeatably).
 *
 * Input: a feed file read through semihosting (SYS_OPEN/SYS_READ, "bench.feed" in QEMU's
 * working directory), written by tools/bench/feed.py from a oneaxis log, in log order:
 *   'A' u32 index, u16 code        one ADC sample
 *   'N' u8 len, len bytes          one NMEA line (CR LF appended here, as a receiver sends it)
 *   'U' u8 len, len bytes          raw UART bytes
 *   'Z'                            end
 * optionally preceded by 'P' u8 profile (an oa_vehicle_t applied with oa_app_vehicle_config to
 * both handles; without it they run oa_app_default_config), so one image benches the default
 * filter and the thesis' window LS.
 * Two oa_app handles with the same configuration see the same input:
 *   app   through its own entry points and oa_app_poll (what a board runs): the totals;
 *   split through its module handles, one timed call per section, in oa_app.c's order: the
 *         split of an epoch (line assembly, each sentence parse, alignment, estimator
 *         update) and of a sample step (sampler + navigation, output packing).
 * Their solutions are compared at every sample (a mismatch means the split does not
 * mirror the app, and is counted in the last line).
 * Output, one line per event, through semihosting SYS_WRITE0 (QEMU's stdout):
 *   #BENCH calib=<n> sizeof_app=<bytes> ...          TIM5 read-to-read cost, handle sizes
 *   S <tick> <app_poll> <nav> <outputs>             one sample step
 *   E <tick> <lines> <app_poll> <line_asm> <align> <estimator> <TYPE>=<parse> ...
 *   #END samples=.. epochs=.. mismatches=.. stack_used=.. stack_size=..
 * Every figure has the calibration (the cost of an empty section) subtracted.
 * Only a bench image: never flashed, no interrupts enabled.
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "stm32_board.h"
#include "stm32_tim.h"

#include "oa_app.h"

#define FEED_CHUNK 512u
#define LINE_OUT_MAX 256u
#define MAX_LINES_PER_EPOCH 16u

static oa_app_t app;
static oa_app_t split;
static board_status_t board;

static uint32_t calib;
static uint32_t frames_sent;
static uint32_t serial_bytes;

/* ---- semihosting ---- */

static uint32_t semihost(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static void out_str(const char *text)
{
    (void)semihost(0x04u, text); /* SYS_WRITE0 */
}

static int32_t feed_handle = -1;
static uint8_t feed_buf[FEED_CHUNK];
static uint32_t feed_len, feed_pos;
static bool feed_eof;

static int32_t feed_pushback = -1; /* a first byte read ahead that was not a 'P' record */

static bool feed_open(void)
{
    static const char name[] = "bench.feed";
    const uint32_t block[3] = {(uint32_t)(uintptr_t)name, 1u /* "rb" */, sizeof name - 1u};
    feed_handle = (int32_t)semihost(0x01u, block); /* SYS_OPEN */
    return feed_handle >= 0;
}

/* Next byte of the feed; false at its end (a truncated feed ends the run too). */
static bool feed_byte(uint8_t *byte)
{
    if (feed_pushback >= 0) {
        *byte = (uint8_t)feed_pushback;
        feed_pushback = -1;
        return true;
    }
    if (feed_pos == feed_len) {
        if (feed_eof) {
            return false;
        }
        const uint32_t block[3] = {(uint32_t)feed_handle, (uint32_t)(uintptr_t)feed_buf, FEED_CHUNK};
        uint32_t not_read = semihost(0x06u, block); /* SYS_READ: returns bytes NOT read */
        feed_len = not_read <= FEED_CHUNK ? FEED_CHUNK - not_read : 0u;
        feed_pos = 0;
        if (feed_len < FEED_CHUNK) {
            feed_eof = true;
        }
        if (feed_len == 0u) {
            return false;
        }
    }
    *byte = feed_buf[feed_pos++];
    return true;
}

/* ---- text output ---- */

typedef struct {
    char text[LINE_OUT_MAX];
    uint32_t len;
} line_out_t;

static void put_str(line_out_t *o, const char *s)
{
    for (uint32_t i = 0; i < 64u && s[i] != '\0' && o->len < LINE_OUT_MAX - 2u; i++) {
        o->text[o->len++] = s[i];
    }
}

static void put_u32(line_out_t *o, uint32_t value)
{
    char digits[10];
    uint32_t n = 0;
    do {
        digits[n++] = (char)('0' + value % 10u);
        value /= 10u;
    } while (value != 0u && n < 10u);
    while (n > 0u && o->len < LINE_OUT_MAX - 2u) {
        o->text[o->len++] = digits[--n];
    }
}

static void put_field(line_out_t *o, const char *name, uint32_t value)
{
    put_str(o, " ");
    put_str(o, name);
    put_str(o, "=");
    put_u32(o, value);
}

static void put_num(line_out_t *o, uint32_t value)
{
    put_str(o, " ");
    put_u32(o, value);
}

static void line_end(line_out_t *o)
{
    o->text[o->len++] = '\n';
    o->text[o->len] = '\0';
    out_str(o->text);
    o->len = 0;
}

/* ---- timing ---- */

static inline uint32_t now(void)
{
    return stm32_tim_count(STM32_TIM5);
}

static inline uint32_t since(uint32_t start)
{
    uint32_t d = now() - start;
    return d > calib ? d - calib : 0u;
}

/* ---- HAL callbacks: count, keep nothing ---- */

static void hal_serial_write(void *ctx, const uint8_t *data, size_t len)
{
    (void)ctx;
    (void)data;
    serial_bytes += (uint32_t)len;
}

static int hal_can_send(void *ctx, const oa_can_frame_t *frame)
{
    (void)ctx;
    (void)frame;
    frames_sent++;
    return OA_OK;
}

/* ---- the split: oa_app.c's data path, one timed section per step ---- */

typedef struct {
    uint32_t lines;
    uint32_t line_asm;
    uint32_t align;
    uint32_t estimator;
    uint8_t types[MAX_LINES_PER_EPOCH];
    uint32_t parse[MAX_LINES_PER_EPOCH];
} epoch_cost_t;

static epoch_cost_t epoch;

static void split_sentence(const char *text, size_t len)
{
    oa_nmea_sentence_t sentence;
    uint32_t t0 = now();
    oa_err_t err = oa_nmea_parse(&split.nmea, text, len, &sentence);
    uint32_t parse = since(t0);
    if (epoch.lines < MAX_LINES_PER_EPOCH) {
        epoch.types[epoch.lines] = err == OA_OK ? (uint8_t)sentence.type : (uint8_t)OA_NMEA_NONE;
        epoch.parse[epoch.lines] = parse;
    }
    epoch.lines++;
    if (err != OA_OK) {
        return;
    }
    oa_gps_obs_t closed;
    t0 = now();
    int got = oa_align_sentence(&split.align, &sentence, split.counters.samples, &closed);
    epoch.align += since(t0);
    if (got != 1) {
        return;
    }
    split.counters.epochs++;
    split.last_obs = closed;
    split.have_obs = 1;
    if (closed.fix_valid == 0u || (closed.have & OA_OBS_HAVE_SPEED) == 0u) {
        return;
    }
    /* as oa_app.c's apply_epoch: the GPS grade (the default vehicle filter's) around the
     * navigator's update, timed with it */
    const bool grade_on = OA_WITH_GRADE && split.grade.cfg.source != OA_GRADE_OFF;
    t0 = now();
    oa_q32_t speed_mps = closed.speed_mps;
    if (grade_on) {
        speed_mps = oa_grade_speed_3d(&split.grade, &closed, &split.grade.flags);
    }
    if (oa_nav_gps(&split.nav, speed_mps, closed.obs_tick) == OA_OK && grade_on &&
        oa_grade_epoch(&split.grade, &closed) == OA_OK) {
        oa_nav_grade(&split.nav, oa_grade_accel_mps2(&split.grade, &split.grade.flags), closed.obs_tick);
    }
    epoch.estimator += since(t0);
}

/* Line assembly is timed byte by byte around oa_line_feed only, so a sentence completed by
 * its LF is parsed outside the assembly figure. */
static void split_bytes(const uint8_t *bytes, uint32_t len)
{
    for (uint32_t i = 0; i < len; i++) {
        uint32_t t0 = now();
        oa_line_event_t ev = oa_line_feed(&split.line, bytes[i]);
        epoch.line_asm += since(t0);
        if (ev == OA_LINE_SENTENCE) {
            size_t slen = 0;
            const char *text = oa_line_sentence(&split.line, &slen);
            split_sentence(text, slen);
        }
    }
}

static uint32_t utc_of_tick(const oa_app_t *a, uint32_t tick)
{
    if (a->have_obs == 0u || a->last_obs.utc_ms >= 86400000u) {
        return UINT32_MAX;
    }
    uint32_t ms_per_tick = 1000u / a->nav.cfg.sample_rate_hz;
    uint32_t ticks = tick >= a->last_obs.receive_tick ? tick - a->last_obs.receive_tick : 0u;
    return (uint32_t)(((uint64_t)a->last_obs.utc_ms + (uint64_t)ticks * ms_per_tick) % 86400000u);
}

static void pack(oa_err_t packed, const oa_can_frame_t *frame)
{
    if (packed == OA_OK) {
        (void)hal_can_send(NULL, frame);
    }
}

/* One sample through the split handle: sampler + navigation, then output packing. */
static void split_sample(uint16_t code, uint32_t index, uint32_t *nav_cost, uint32_t *out_cost,
                         uint32_t *poax_cost)
{
    oa_adc_record_t rec;
    rec.index = index;
    rec.code = code;
    uint32_t t0 = now();
    oa_sample_t sample;
    if (oa_sampler_take(&split.sampler, &rec, &sample) != OA_OK) {
        *nav_cost = since(t0);
        *out_cost = 0;
        *poax_cost = 0;
        return;
    }
    uint32_t tick = split.counters.samples;
    oa_nav_sample(&split.nav, sample.accel_mps2);
    split.counters.samples++;
    oa_nav_solution(&split.nav, &split.solution);
    split.solution.utc_ms = utc_of_tick(&split, tick);
    if (sample.flags != 0u) {
        split.solution.status |= OA_STATUS_INPUT_FAULT;
    }
    if (split.grade.flags != 0u) { /* as oa_app.c's step: reported once */
        split.solution.status |= OA_STATUS_SATURATED;
        split.grade.flags = 0;
    }
    *nav_cost = since(t0);

    t0 = now();
    const oa_solution_t *sol = &split.solution;
    if (oa_sentence_due(&split.sentence, tick)) {
        uint32_t clamped = split.sentence.clamped_fields;
        size_t len = oa_sentence_encode(&split.sentence, sol, split.out_buf, sizeof split.out_buf);
        hal_serial_write(NULL, (const uint8_t *)split.out_buf, len);
        if (split.sentence.clamped_fields != clamped) { /* as oa_app.c's send_outputs */
            split.solution.status |= OA_STATUS_SATURATED;
        }
    }
    /* the sentence's share, read on the way (the timer read adds the same few instructions to
     * the total as every since() does; the calibration takes one of them off) */
    *poax_cost = since(t0);
    oa_can_frame_t frame;
    pack(oa_can_pack_motion(&split.can, sol, &frame), &frame);
    pack(oa_can_pack_distance(&split.can, sol, &frame), &frame);
    if (split.can.cfg.j1939) {
        pack(oa_can_pack_j1939_vds(&split.can, sol, &frame), &frame);
    }
    if (tick % split.nav.cfg.sample_rate_hz == 0u) {
        oa_can_diag_t diag;
        memset(&diag, 0, sizeof diag);
        diag.sample_gaps = oa_sampler_counters(&split.sampler)->missing;
        pack(oa_can_pack_estimator(&split.can, sol, &frame), &frame);
        pack(oa_can_pack_aiding(&split.can, sol, &frame), &frame);
        pack(oa_can_pack_diag(&split.can, &diag, &frame), &frame);
    }
    oa_nav_clear_flags(&split.nav);
    *out_cost = since(t0);
}

/* ---- the app: entry points + poll, as a board drives it ---- */

static uint32_t app_poll_all(void)
{
    uint32_t total = 0;
    for (uint32_t i = 0; i < 64u; i++) {
        uint32_t t0 = now();
        uint32_t work = oa_app_poll(&app);
        uint32_t cost = since(t0);
        if (work == 0u) {
            break;
        }
        total += cost;
    }
    return total;
}

/* ---- the run ---- */

static uint32_t samples_done, epochs_done, mismatches;
static uint8_t pending[OA_UART_RING_SIZE];
static uint32_t pending_len;

static bool same_solution(const oa_solution_t *a, const oa_solution_t *b)
{
    return a->speed_mps == b->speed_mps && a->distance_m == b->distance_m && a->bias_mps2 == b->bias_mps2 &&
           a->status == b->status;
}

/* The bytes received since the last sample: one epoch's lines (or noise). */
static void flush_epoch(void)
{
    if (pending_len == 0u) {
        return;
    }
    for (uint32_t i = 0; i < pending_len; i++) {
        oa_app_isr_uart_rx(&app, pending[i]);
    }
    uint32_t app_cost = app_poll_all();
    memset(&epoch, 0, sizeof epoch);
    split_bytes(pending, pending_len);
    pending_len = 0;
    line_out_t o = {.len = 0};
    put_str(&o, "E");
    put_num(&o, samples_done);
    put_num(&o, epoch.lines);
    put_num(&o, app_cost);
    put_num(&o, epoch.line_asm);
    put_num(&o, epoch.align);
    put_num(&o, epoch.estimator);
    for (uint32_t i = 0; i < epoch.lines && i < MAX_LINES_PER_EPOCH; i++) {
        put_str(&o, " ");
        put_str(&o, oa_nmea_type_name((oa_nmea_type_t)epoch.types[i]));
        put_str(&o, "=");
        put_u32(&o, epoch.parse[i]);
    }
    line_end(&o);
    epochs_done++;
}

/* Queue bytes for the next flush; a burst larger than the app's byte ring is processed
 * in ring-sized parts so the app never drops one (it would count an overrun). */
static void queue_bytes(const uint8_t *bytes, uint32_t len)
{
    for (uint32_t i = 0; i < len; i++) {
        if (pending_len == sizeof pending) {
            flush_epoch();
        }
        pending[pending_len++] = bytes[i];
    }
}

static void run_sample(uint16_t code, uint32_t index)
{
    flush_epoch();
    oa_app_isr_adc(&app, code, index);
    uint32_t app_cost = app_poll_all();
    uint32_t nav_cost = 0, out_cost = 0, poax_cost = 0;
    split_sample(code, index, &nav_cost, &out_cost, &poax_cost);
    if (!same_solution(oa_app_solution(&app), &split.solution)) {
        mismatches++;
    }
    line_out_t o = {.len = 0};
    put_str(&o, "S");
    put_num(&o, samples_done);
    put_num(&o, app_cost);
    put_num(&o, nav_cost);
    put_num(&o, out_cost);
    put_num(&o, poax_cost);
    line_end(&o);
    samples_done++;
}

static bool read_record(void)
{
    uint8_t kind = 0, b = 0;
    if (!feed_byte(&kind)) {
        return false;
    }
    if (kind == 'A') {
        uint8_t raw[6];
        for (uint32_t i = 0; i < 6u; i++) {
            if (!feed_byte(&raw[i])) {
                return false;
            }
        }
        uint32_t index = (uint32_t)raw[0] | (uint32_t)raw[1] << 8 | (uint32_t)raw[2] << 16 | (uint32_t)raw[3] << 24;
        uint16_t code = (uint16_t)((uint32_t)raw[4] | (uint32_t)raw[5] << 8);
        run_sample(code, index);
        return true;
    }
    if (kind == 'N' || kind == 'U') {
        if (!feed_byte(&b)) {
            return false;
        }
        uint8_t data[257];
        uint32_t len = b;
        for (uint32_t i = 0; i < len; i++) {
            if (!feed_byte(&data[i])) {
                return false;
            }
        }
        if (kind == 'N') {
            data[len++] = '\r';
            data[len++] = '\n';
        }
        queue_bytes(data, len);
        return true;
    }
    return false; /* 'Z' or anything unknown ends the run */
}

static oa_err_t init_apps(void)
{
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    uint8_t kind = 0, profile = 0;
    if (feed_byte(&kind)) {
        if (kind == 'P' && feed_byte(&profile)) {
            oa_app_vehicle_config(&cfg, (oa_vehicle_t)profile);
        } else {
            feed_pushback = kind;
        }
    }
    cfg.hal.serial_write = hal_serial_write;
    cfg.hal.can_send = hal_can_send;
    oa_err_t err = oa_app_init(&app, &cfg);
    if (err == OA_OK) {
        err = oa_app_init(&split, &cfg);
    }
    return err;
}

int main(void)
{
    board_init(&board);
    stm32_tim_start_free(STM32_TIM5);
    /* An empty section: two back-to-back reads, subtracted from every figure. */
    uint32_t t0 = now();
    calib = now() - t0;

    if (!feed_open() || init_apps() != OA_OK) {
        out_str("#ERROR init or bench.feed\n");
        board_fault_stop(2u);
    }
    line_out_t o = {.len = 0};
    put_str(&o, "#BENCH");
    put_field(&o, "calib", calib);
    put_field(&o, "sizeof_app", (uint32_t)sizeof(oa_app_t));
    put_field(&o, "sizeof_nav", (uint32_t)sizeof(oa_nav_t));
    put_field(&o, "sizeof_line", (uint32_t)sizeof(oa_line_t));
    put_field(&o, "sizeof_nmea", (uint32_t)sizeof(oa_nmea_t));
    put_field(&o, "sizeof_align", (uint32_t)sizeof(oa_align_t));
    put_field(&o, "uart_ring", (uint32_t)OA_UART_RING_SIZE);
    put_field(&o, "emulator", board.emulator ? 1u : 0u);
    line_end(&o);

    /* bounded: a one-day drive is 864000 samples plus its lines */
    for (uint32_t records = 0; records < 8000000u && read_record(); records++) {
    }
    flush_epoch();

    put_str(&o, "#END");
    put_field(&o, "samples", samples_done);
    put_field(&o, "epochs", epochs_done);
    put_field(&o, "mismatches", mismatches);
    put_field(&o, "app_epochs", oa_app_counters(&app)->epochs);
    put_field(&o, "app_lines_rejected", oa_app_counters(&app)->lines_rejected);
    put_field(&o, "app_uart_overruns", oa_app_counters(&app)->uart_overruns);
    put_field(&o, "frames", frames_sent);
    put_field(&o, "serial_bytes", serial_bytes);
    put_field(&o, "stack_used", board_stack_high_water());
    put_field(&o, "stack_size", board_stack_size());
    line_end(&o);
    board_fault_stop(mismatches == 0u ? 0u : 1u);
}
