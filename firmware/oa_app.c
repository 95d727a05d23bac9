/*
 * oa_app.c - the data path, top-down: ISR entry points -> rings -> poll loop -> modules ->
 * HAL callbacks. See oa_app.h for the timing rule that makes replay and board agree.
 */
#include "oa_app.h"

#include <string.h>

/* ---- private helpers ---- */

static void serial_out(oa_app_t *app, const char *data, size_t len)
{
    if (app->cfg.hal.serial_write != NULL && len > 0u) {
        app->cfg.hal.serial_write(app->cfg.hal.ctx, (const uint8_t *)data, len);
    }
}

static void can_out(oa_app_t *app, oa_err_t packed, const oa_can_frame_t *frame)
{
    if (packed != OA_OK) {
        return;
    }
    /* a failed send drops the frame: the next period packs a fresh one (oa_can.h) */
    if (app->cfg.hal.can_send(app->cfg.hal.ctx, frame) != OA_OK) {
        app->counters.can_send_failures++;
    }
}

static void record_nmea(oa_app_t *app, const char *line, size_t len)
{
    size_t out_len = 0;
    if (oa_record_nmea(&app->record, app->counters.samples, line, len, app->out_buf, sizeof app->out_buf,
                       &out_len) == OA_OK) {
        serial_out(app, app->out_buf, out_len);
    } else {
        app->counters.record_failures++;
    }
}

static void record_adc(oa_app_t *app, const oa_adc_record_t *rec)
{
    size_t out_len = 0;
    if (oa_record_adc(&app->record, rec->index, rec->code, app->out_buf, sizeof app->out_buf, &out_len) == OA_OK) {
        serial_out(app, app->out_buf, out_len);
    } else {
        app->counters.record_failures++;
    }
}

/* A closed epoch: remember its time of day, and hand its speed to the navigator if the
 * receiver said the fix was good. */
static void apply_epoch(oa_app_t *app, const oa_gps_obs_t *obs)
{
    app->counters.epochs++;
    app->last_obs = *obs;
    app->have_obs = 1;
    if (obs->fix_valid == 0u || (obs->have & OA_OBS_HAVE_SPEED) == 0u) {
        app->counters.epochs_no_fix++;
        return;
    }
    if (oa_nav_gps(&app->nav, obs->speed_mps, obs->obs_tick) != OA_OK) {
        app->counters.gps_rejected++;
        return;
    }
    app->obs_pending = 1;
}

static void take_sentence(oa_app_t *app, const char *line, size_t len)
{
    if (app->cfg.record_raw != 0u) {
        record_nmea(app, line, len);
    }
    oa_nmea_sentence_t sentence;
    if (oa_nmea_parse(&app->nmea, line, len, &sentence) != OA_OK) {
        if (oa_nmea_last_reject(&app->nmea, NULL) == OA_NMEA_REJ_UNSUPPORTED) {
            app->counters.sentences_ignored++;
        } else {
            app->counters.sentences_rejected++;
        }
        return;
    }
    oa_gps_obs_t closed;
    if (oa_align_sentence(&app->align, &sentence, app->counters.samples, &closed) == 1) {
        apply_epoch(app, &closed);
    }
}

static uint32_t drain_uart(oa_app_t *app)
{
    uint32_t bytes = 0;
    uint8_t byte;
    /* bounded by the ring size: what the ISR adds meanwhile waits for the next poll */
    while (bytes < OA_UART_RING_SIZE && oa_ring_pop(&app->uart_ring, &byte) == OA_OK) {
        bytes++;
        oa_line_event_t ev = oa_line_feed(&app->line, byte);
        if (ev == OA_LINE_SENTENCE) {
            size_t len = 0;
            const char *line = oa_line_sentence(&app->line, &len);
            take_sentence(app, line, len);
        } else if (ev == OA_LINE_REJECTED && oa_line_last_reject(&app->line) != OA_LINE_REJ_AIS) {
            app->counters.lines_rejected++;
        }
    }
    return bytes;
}

static void drain_pps(oa_app_t *app)
{
    uint32_t marks = app->pps_count;
    while (app->pps_seen != marks) { /* at most 2^32 - 1 apart; in practice one */
        app->pps_seen++;
        app->counters.pps_marks++;
        oa_gps_obs_t closed;
        if (oa_align_pps(&app->align, app->counters.samples, &closed) == 1) {
            apply_epoch(app, &closed);
        }
    }
}

static uint32_t utc_of_tick(const oa_app_t *app, uint32_t tick)
{
    if (app->have_obs == 0u || app->last_obs.utc_ms >= 86400000u) {
        return UINT32_MAX;
    }
    uint32_t ms_per_tick = 1000u / app->cfg.nav.sample_rate_hz;
    uint32_t since = tick >= app->last_obs.receive_tick ? tick - app->last_obs.receive_tick : 0u;
    uint32_t ms = (uint32_t)(((uint64_t)app->last_obs.utc_ms + (uint64_t)since * ms_per_tick) % 86400000u);
    return ms;
}

static void send_outputs(oa_app_t *app, uint32_t tick)
{
    const oa_solution_t *sol = &app->solution;
    if (app->cfg.serial_enabled != 0u && oa_sentence_due(&app->sentence, tick)) {
        size_t len = oa_sentence_encode(&app->sentence, sol, app->out_buf, sizeof app->out_buf);
        serial_out(app, app->out_buf, len);
    }
    if (app->cfg.can_enabled != 0u && app->cfg.hal.can_send != NULL) {
        oa_can_frame_t frame;
        can_out(app, oa_can_pack_motion(&app->can, sol, &frame), &frame);
        can_out(app, oa_can_pack_distance(&app->can, sol, &frame), &frame);
        if (app->cfg.can.j1939) {
            can_out(app, oa_can_pack_j1939_vds(&app->can, sol, &frame), &frame);
        }
        if (tick % app->cfg.nav.sample_rate_hz == 0u) {
            oa_can_diag_t diag;
            diag.rejected_lines = app->counters.lines_rejected + app->counters.sentences_rejected;
            diag.ring_overruns = app->counters.uart_overruns + app->counters.adc_overruns;
            diag.sample_gaps = oa_sampler_counters(&app->sampler)->missing;
            diag.can_send_failures = app->counters.can_send_failures;
            diag.gps_rejected = app->counters.gps_rejected;
            can_out(app, oa_can_pack_estimator(&app->can, sol, &frame), &frame);
            can_out(app, oa_can_pack_aiding(&app->can, sol, &frame), &frame);
            can_out(app, oa_can_pack_diag(&app->can, &diag, &frame), &frame);
        }
    }
}

/* Integrate one sample and emit its outputs. */
static void step(oa_app_t *app, oa_q32_t accel_mps2, uint8_t sample_flags)
{
    uint32_t tick = app->counters.samples;
    oa_nav_sample(&app->nav, accel_mps2);
    app->counters.samples++;
    oa_nav_solution(&app->nav, &app->solution);
    app->solution.utc_ms = utc_of_tick(app, tick);
    /* oa_solution.h: INPUT_FAULT also when an input counter rose since the last solution
     * (rejected lines or sentences, ring overruns, duplicate samples) */
    uint32_t input_faults = app->counters.lines_rejected + app->counters.sentences_rejected +
                            app->counters.uart_overruns + app->counters.adc_overruns +
                            oa_sampler_counters(&app->sampler)->duplicates;
    if (sample_flags != 0u || input_faults != app->input_faults_seen) {
        app->solution.status |= OA_STATUS_INPUT_FAULT;
    }
    app->input_faults_seen = input_faults;
    send_outputs(app, tick);
    oa_nav_clear_flags(&app->nav);
    if (app->cfg.hal.on_solution != NULL) {
        app->cfg.hal.on_solution(app->cfg.hal.ctx, &app->solution, app->obs_pending ? &app->last_obs : NULL);
    }
    app->obs_pending = 0;
}

static uint32_t take_sample(oa_app_t *app)
{
    oa_adc_record_t rec;
    if (oa_ring_pop(&app->adc_ring, &rec) != OA_OK) {
        return 0;
    }
    if (app->cfg.record_raw != 0u) {
        record_adc(app, &rec);
    }
    oa_sample_t sample;
    if (oa_sampler_take(&app->sampler, &rec, &sample) != OA_OK) {
        return 1; /* a duplicate: dropped and counted by the sampler */
    }
    /* Missing samples are held at the last good acceleration so the time line stays
     * continuous (the GPS stamps count samples); a longer gap than OA_APP_GAP_FILL_MAX is
     * counted but not filled, so one poll stays bounded. */
    uint32_t fill = sample.missing < OA_APP_GAP_FILL_MAX ? sample.missing : OA_APP_GAP_FILL_MAX;
    /* cppcheck-suppress knownConditionTrueFalse ; sample.missing is set by oa_sampler_take
     * (another unit), which cppcheck does not follow: it is > 0 after every gap */
    for (uint32_t i = 0; i < fill; i++) {
        step(app, app->last_accel_mps2, OA_SAMPLE_GAP);
    }
    app->last_accel_mps2 = sample.accel_mps2;
    step(app, sample.accel_mps2, sample.flags);
    return 1;
}

static oa_q32_t accel_to_mps2(const void *part, uint16_t code, uint32_t *flags)
{
    return oa_accel_mps2((const oa_accel_t *)part, code, flags);
}

static int accel_at_rail(const void *part, uint16_t code)
{
    return oa_accel_at_rail((const oa_accel_t *)part, code);
}

static oa_err_t init_sampler(oa_app_t *app)
{
    oa_sampler_config_t cfg = app->cfg.sampler;
    cfg.part = &app->accel;
    cfg.to_mps2 = accel_to_mps2;
    cfg.at_rail = accel_at_rail;
    return oa_sampler_init(&app->sampler, &cfg);
}

/* ---- public ---- */

void oa_app_default_config(oa_app_config_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    oa_nav_default_config(&cfg->nav);
    oa_accel_default_config(&cfg->accel);
    oa_sampler_default_config(&cfg->sampler);
    oa_line_default_config(&cfg->line);
    oa_nmea_default_config(&cfg->nmea);
    oa_align_default_config(&cfg->align);
    oa_sentence_default_config(&cfg->sentence);
    oa_can_default_config(&cfg->can);
    oa_garmin_default_config(&cfg->garmin);
    cfg->serial_enabled = 1;
    cfg->can_enabled = 1;
    cfg->record_raw = 0;
    cfg->receiver_setup = 1;
}

oa_err_t oa_app_init(oa_app_t *app, const oa_app_config_t *cfg)
{
    memset(app, 0, sizeof *app);
    app->cfg = *cfg;
    oa_err_t err;
    oa_ring_config_t ring;
    ring.buffer = app->uart_buf;
    ring.elem_size = 1;
    ring.capacity = OA_UART_RING_SIZE;
    if ((err = oa_ring_init(&app->uart_ring, &ring)) != OA_OK) {
        return err;
    }
    ring.buffer = app->adc_buf;
    ring.elem_size = sizeof app->adc_buf[0];
    ring.capacity = OA_ADC_RING_SIZE;
    if ((err = oa_ring_init(&app->adc_ring, &ring)) != OA_OK) {
        return err;
    }
    oa_line_config_t line = cfg->line;
    line.buffer = app->line_buf;
    line.buffer_size = sizeof app->line_buf;
    if (line.max_len > OA_NMEA_LINE_MAX) {
        return OA_ERR_INVAL;
    }
    oa_record_config_t rec;
    oa_record_default_config(&rec);
    rec.sample_rate_hz = cfg->nav.sample_rate_hz;
    oa_align_config_t align = cfg->align;
    align.sample_rate_hz = cfg->nav.sample_rate_hz;
    if ((err = oa_line_init(&app->line, &line)) != OA_OK || (err = oa_nmea_init(&app->nmea, &cfg->nmea)) != OA_OK ||
        (err = oa_align_init(&app->align, &align)) != OA_OK || (err = oa_accel_init(&app->accel, &cfg->accel)) != OA_OK ||
        (err = init_sampler(app)) != OA_OK ||
        (err = oa_nav_init(&app->nav, &cfg->nav)) != OA_OK ||
        (err = oa_sentence_init(&app->sentence, &cfg->sentence)) != OA_OK ||
        (err = oa_can_init(&app->can, &cfg->can)) != OA_OK || (err = oa_record_init(&app->record, &rec)) != OA_OK) {
        return err;
    }
    oa_nav_solution(&app->nav, &app->solution);
    app->solution.utc_ms = UINT32_MAX;
    return OA_OK;
}

void oa_app_start(oa_app_t *app)
{
    size_t len = 0;
    if (app->cfg.receiver_setup != 0u && app->cfg.hal.gps_write != NULL &&
        oa_garmin_setup(&app->cfg.garmin, app->out_buf, sizeof app->out_buf, &len) == OA_OK) {
        app->cfg.hal.gps_write(app->cfg.hal.ctx, (const uint8_t *)app->out_buf, len);
    }
    /* the ready line tells a bench (or QEMU's harness) that the UARTs are live */
    if (oa_garmin_sentence("POAXR,READY,1", app->out_buf, sizeof app->out_buf, &len) == OA_OK) {
        serial_out(app, app->out_buf, len);
    }
    if (app->cfg.record_raw != 0u && oa_record_header(&app->record, app->out_buf, sizeof app->out_buf, &len) == OA_OK) {
        serial_out(app, app->out_buf, len);
    }
}

void oa_app_isr_adc(oa_app_t *app, uint16_t code, uint32_t index)
{
    oa_adc_record_t rec;
    rec.index = index;
    rec.code = code;
    (void)oa_ring_push(&app->adc_ring, &rec); /* a full ring counts its own overrun */
}

void oa_app_isr_uart_rx(oa_app_t *app, uint8_t byte)
{
    (void)oa_ring_push(&app->uart_ring, &byte);
}

void oa_app_isr_uart_overrun(oa_app_t *app)
{
    app->uart_hw_overruns++;
}

void oa_app_isr_pps(oa_app_t *app)
{
    app->pps_count++;
}

uint32_t oa_app_poll(oa_app_t *app)
{
    uint32_t work = drain_uart(app);
    drain_pps(app);
    app->counters.uart_overruns = oa_ring_overruns(&app->uart_ring) + app->uart_hw_overruns;
    app->counters.adc_overruns = oa_ring_overruns(&app->adc_ring);
    if (work == 0u || oa_ring_count(&app->uart_ring) == 0u) {
        work += take_sample(app);
    }
    return work;
}

void oa_app_flush(oa_app_t *app)
{
    oa_gps_obs_t closed;
    if (oa_align_flush(&app->align, &closed) == 1) {
        apply_epoch(app, &closed);
    }
}

const oa_solution_t *oa_app_solution(const oa_app_t *app)
{
    return &app->solution;
}

const oa_app_counters_t *oa_app_counters(const oa_app_t *app)
{
    return &app->counters;
}
