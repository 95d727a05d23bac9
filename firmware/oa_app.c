/*
 * oa_app.c - the data path, top-down: ISR entry points -> rings -> poll loop -> modules ->
 * HAL callbacks. See oa_app.h for the timing rule that makes replay and board agree.
 */
#include "oa_app.h"

#include <string.h>

#include "oa_input.h"

/* ---- private helpers ---- */

#if OA_WITH_VKF_PITCH
static void vehicle_pitch_before_epoch(oa_app_t *app, uint32_t obs_tick);
static void vehicle_pitch_after_epoch(oa_app_t *app, uint32_t obs_tick, bool have_grade);
#endif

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
        if (obs->fix_valid == 0u || (obs->have & OA_OBS_SPEED_REFUSED) == 0u) {
            app->counters.epochs_no_fix++; /* a refused speed is counted by the aligner */
        }
        return;
    }
#if OA_WITH_LATENCY_EST
    if (app->cfg.latency_est != OA_LATENCY_EST_OFF) {
        bool done = false;
        (void)oa_latency_epoch(&app->latency, &app->nav, obs->receive_tick, obs->speed_mps);
        uint8_t ticks = oa_latency_ticks(&app->latency, &done);
        if (done && app->cfg.latency_est == OA_LATENCY_EST_USE && app->latency_applied == 0u) {
            oa_align_set_latency_ticks(&app->align, ticks); /* from the next epoch on */
            app->latency_applied = 1;
        }
    }
#endif
    oa_q32_t speed_mps = obs->speed_mps;
    /* the thesis' gyro path replaces the GPS grade; the vehicle filter keeps it while GPS is up */
    const bool grade_on = OA_WITH_GRADE && app->grade.cfg.source != OA_GRADE_OFF &&
                          (app->cfg.gyro_pitch == OA_GYRO_OFF || app->nav.cfg.strategy == OA_STRATEGY_VEHICLE);
    if (grade_on) {
        speed_mps = oa_grade_speed_3d(&app->grade, obs, &app->grade.flags);
    }
#if OA_WITH_VKF_PITCH
    if (app->pitch_mode != 0u) {
        vehicle_pitch_before_epoch(app, obs->obs_tick);
    }
#endif
    if (oa_nav_gps(&app->nav, speed_mps, obs->obs_tick) != OA_OK) {
        app->counters.gps_rejected++;
        return;
    }
#if OA_WITH_ASF_EST
    if (app->cfg.asf_est != OA_ASF_EST_OFF) {
        (void)oa_asf_epoch(&app->asf, obs->obs_tick, speed_mps); /* refusals are counted in it */
    }
#endif
    /* the grade only from an epoch the navigator took (a gated spike must not tilt the
     * road); this epoch's LS sum ends before obs_tick, so doing it after is the same */
    const bool have_grade = grade_on && oa_grade_epoch(&app->grade, obs) == OA_OK;
#if OA_WITH_VKF_PITCH
    if (app->pitch_mode != 0u) {
        vehicle_pitch_after_epoch(app, obs->obs_tick, have_grade); /* the grade measures the pitch */
    } else
#endif
        if (have_grade) {
        oa_nav_grade(&app->nav, oa_grade_accel_mps2(&app->grade, &app->grade.flags), obs->obs_tick);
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
    /* the bytes in place, a contiguous span at a time (issue 16: no copy or call per byte),
     * each run up to the next line event; bounded by the ring size: what the ISR adds
     * meanwhile waits for the next poll */
    while (bytes < OA_UART_RING_SIZE) {
        const void *span = NULL;
        uint32_t avail = oa_ring_peek(&app->uart_ring, &span);
        if (avail == 0u) {
            break;
        }
        if (avail > OA_UART_RING_SIZE - bytes) {
            avail = OA_UART_RING_SIZE - bytes;
        }
        oa_line_event_t ev = OA_LINE_MORE;
        size_t used = oa_line_feed_bytes(&app->line, (const uint8_t *)span, avail, &ev);
        /* handed back before the sentence is worked on: the line reader holds its own copy,
         * and the ISR gets the slots for what arrives meanwhile */
        oa_ring_release(&app->uart_ring, (uint32_t)used);
        bytes += (uint32_t)used;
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
        if (app->cfg.record_raw != 0u) {
            size_t out_len = 0;
            if (oa_record_pps(&app->record, app->counters.samples, app->out_buf, sizeof app->out_buf, &out_len) ==
                OA_OK) {
                serial_out(app, app->out_buf, out_len);
            } else {
                app->counters.record_failures++;
            }
        }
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
    /* the fix's time belongs to its obs_tick (receive_tick less the receiver's latency), not
     * to the tick its sentence arrived at, which is the latency later */
    uint32_t ms_per_tick = 1000u / app->nav.cfg.sample_rate_hz;
    uint32_t since = tick >= app->last_obs.obs_tick ? tick - app->last_obs.obs_tick : 0u;
    uint32_t ms = (uint32_t)(((uint64_t)app->last_obs.utc_ms + (uint64_t)since * ms_per_tick) % 86400000u);
    return ms;
}

static void send_outputs(oa_app_t *app, uint32_t tick)
{
    const oa_solution_t *sol = &app->solution;
    if (app->cfg.serial_enabled != 0u && oa_sentence_due(&app->sentence, tick)) {
        uint32_t clamped = app->sentence.clamped_fields;
        size_t len = oa_sentence_encode(&app->sentence, sol, app->out_buf, sizeof app->out_buf);
        serial_out(app, app->out_buf, len);
        if (app->sentence.clamped_fields != clamped) {
            /* the sentence clamped a field: the tick's CAN status (and the solution the host
             * sees) say SATURATED as the sentence does (issue 14 item 3) */
            app->solution.status |= OA_STATUS_SATURATED;
        }
    }
    if (app->cfg.can_enabled != 0u && app->cfg.hal.can_send != NULL) {
        oa_can_frame_t frame;
        can_out(app, oa_can_pack_motion(&app->can, sol, &frame), &frame);
        can_out(app, oa_can_pack_distance(&app->can, sol, &frame), &frame);
        if (app->can.cfg.j1939) {
            can_out(app, oa_can_pack_j1939_vds(&app->can, sol, &frame), &frame);
        }
        if (tick % app->nav.cfg.sample_rate_hz == 0u) {
            oa_can_diag_t diag;
            diag.rejected_lines = app->counters.lines_rejected + app->counters.sentences_rejected;
            diag.ring_overruns = app->counters.uart_overruns + app->counters.adc_overruns;
            diag.sample_gaps = oa_sampler_counters(&app->sampler)->missing;
            diag.can_send_failures = app->counters.can_send_failures;
            diag.gps_rejected = app->counters.gps_rejected + app->gps_refused_seen; /* step() set it */
            can_out(app, oa_can_pack_estimator(&app->can, sol, &frame), &frame);
            can_out(app, oa_can_pack_aiding(&app->can, sol, &frame), &frame);
            can_out(app, oa_can_pack_diag(&app->can, &diag, &frame), &frame);
        }
    }
}

/* The status LED: off before the first GPS epoch, solid while GPS-aided, blinking at 1 Hz
 * (half a second on) while coasting. set_led is called only when the state changes. */
static void led_step(oa_app_t *app, uint32_t tick)
{
    const oa_solution_t *sol = &app->solution;
    uint32_t half_s = app->nav.cfg.sample_rate_hz > 1u ? app->nav.cfg.sample_rate_hz / 2u : 1u;
    uint8_t on = 0;
    if (sol->epochs == 0u) {
        on = 0;
    } else if ((sol->status & OA_STATUS_GPS_VALID) != 0u) {
        on = 1;
    } else {
        on = (tick / half_s) % 2u == 0u ? 1u : 0u;
    }
    if (on != app->led_state) {
        app->led_state = on;
        app->cfg.hal.set_led(app->cfg.hal.ctx, on);
    }
}

#if OA_WITH_DR
/* The dead-reckoned position: each epoch the navigator took becomes the fix (tied to the INS
 * distance at its obs_tick); every sample advances it; while coasting, once a second, it goes
 * out as $INGGA / $INGST for a navigation display (docs/output.md). */
static void dr_step(oa_app_t *app, uint32_t tick)
{
    const oa_solution_t *sol = &app->solution;
    if (app->obs_pending != 0u) {
        const oa_gps_obs_t *obs = &app->last_obs;
        if (oa_dr_fix(&app->dr, obs, oa_nav_distance_at(&app->nav, obs->obs_tick), sol->distance_sigma_m) == OA_OK) {
            app->dr_have_alt = (obs->have & OA_OBS_HAVE_ALT) != 0u ? 1u : 0u;
            app->dr_alt_m = obs->alt_m;
            app->dr_satellites = obs->satellites;
        }
    }
    if (oa_dr_update(&app->dr, sol->distance_m, sol->distance_sigma_m) != OA_OK || app->cfg.dr_output != OA_DR_OUTPUT_NMEA ||
        app->cfg.serial_enabled == 0u || (sol->status & OA_STATUS_COASTING) == 0u ||
        tick % app->nav.cfg.sample_rate_hz != 0u) {
        return;
    }
    oa_sentence_dr_t pos;
    pos.utc_ms = sol->utc_ms;
    pos.lat_ndeg = app->dr.lat_ndeg;
    pos.lon_ndeg = app->dr.lon_ndeg;
    pos.sigma_m = app->dr.sigma_m;
    pos.alt_m = app->dr_alt_m;
    pos.have_alt = app->dr_have_alt != 0u;
    pos.satellites = app->dr_satellites;
    size_t len = oa_sentence_encode_dr_gga(&app->sentence, &pos, app->out_buf, sizeof app->out_buf);
    serial_out(app, app->out_buf, len);
    app->counters.dr_sentences += len > 0u ? 1u : 0u;
    len = oa_sentence_encode_dr_gst(&app->sentence, &pos, app->out_buf, sizeof app->out_buf);
    serial_out(app, app->out_buf, len);
    app->counters.dr_sentences += len > 0u ? 1u : 0u;
}
#endif

/* sin(x) ~ x - x^3/6 for the small pitch angles of a road vehicle: the error is below
 * x^5/120, 1.0e-5 at 15 deg (0.0001 m/s^2 after times g). */
static oa_q32_t small_sin(oa_q32_t x, uint32_t *flags)
{
    oa_q32_t x3 = oa_q32_mul(oa_q32_mul(x, x, flags), x, flags);
    return oa_q32_sub(x, oa_q32_div_int(x3, 6, flags), flags);
}

/* g sin(the app's pitch) handed to the navigator as the grade term from from_tick on. */
static void grade_from_pitch(oa_app_t *app, uint32_t from_tick, uint32_t *fl)
{
    const oa_q32_t g = oa_q32_from_decimal(OA_GRAVITY_UMPS2, 6, fl);
    oa_nav_grade(&app->nav, oa_q32_mul(g, small_sin(app->pitch_rad, fl), fl), from_tick);
}

#if OA_WITH_VKF
/* The vehicle filter is coasting: no GPS speed for two epochs. */
static bool vehicle_coasting(const oa_app_t *app)
{
    return oa_nav_gps_lost(&app->nav);
}

#if OA_WITH_VKF_PITCH
/* The vehicle filter with a gyro (pitch_mode): the filter estimates the pitch at each epoch's
 * obs tick and the gyro's bias (oa_vkf.h); between epochs the pitch is the filter's, carried
 * forward by the bias-corrected rate, and g sin(pitch) leaves every sample. The raw angle of each
 * buffered tick lets the filter propagate its pitch to an epoch's (past) obs tick. */
static void vehicle_pitch_sample(oa_app_t *app, oa_q32_t rate_rad_s, uint32_t *fl)
{
    const int64_t rate_hz = app->nav.cfg.sample_rate_hz;
    const uint32_t tick = oa_nav_tick(&app->nav);
    app->gyro_angle_hist_rad[tick % OA_DELAY_BUFFER_SAMPLES] = app->gyro_angle_rad; /* before this sample */
    grade_from_pitch(app, tick, fl);
    oa_q32_t pitch0, gyro_bias;
    (void)oa_nav_vehicle_pitch(&app->nav, &pitch0, &gyro_bias);
    app->gyro_angle_rad = oa_q32_add(app->gyro_angle_rad, oa_q32_div_int(rate_rad_s, rate_hz, fl), fl);
    app->pitch_rad = oa_q32_add(app->pitch_rad, oa_q32_div_int(oa_q32_sub(rate_rad_s, gyro_bias, fl), rate_hz, fl), fl);
}

/* The raw gyro angle at obs_tick: from the buffer, or (an obs tick no longer buffered, counted)
 * the current one. */
static oa_q32_t gyro_angle_at(oa_app_t *app, uint32_t obs_tick)
{
    const uint32_t tick = oa_nav_tick(&app->nav);
    if (obs_tick <= tick && tick - obs_tick < OA_DELAY_BUFFER_SAMPLES) {
        return obs_tick == tick ? app->gyro_angle_rad : app->gyro_angle_hist_rad[obs_tick % OA_DELAY_BUFFER_SAMPLES];
    }
    app->counters.pitch_unbuffered++;
    return app->gyro_angle_rad;
}

static void vehicle_pitch_before_epoch(oa_app_t *app, uint32_t obs_tick)
{
    oa_nav_vehicle_gyro_angle(&app->nav, gyro_angle_at(app, obs_tick));
}

/* After the filter took the epoch: the grade measures its pitch, then the pitch of now is the
 * filter's at obs_tick carried forward, and the buffered samples since obs_tick are re-corrected. */
static void vehicle_pitch_after_epoch(oa_app_t *app, uint32_t obs_tick, bool have_grade)
{
    uint32_t *fl = &app->grade.flags;
    if (have_grade) {
        oa_q32_t sin_grade, speed_mps;
        bool from_alt;
        oa_grade_epoch_measure(&app->grade, &sin_grade, &speed_mps, &from_alt);
        if (oa_nav_vehicle_grade(&app->nav, sin_grade, speed_mps, from_alt) != OA_OK) {
            app->counters.grade_gated++;
        }
    }
    oa_q32_t pitch0, gyro_bias;
    const uint32_t filter_tick = oa_nav_vehicle_pitch(&app->nav, &pitch0, &gyro_bias);
    const uint32_t tick = oa_nav_tick(&app->nav);
    if (filter_tick != obs_tick || obs_tick > tick) {
        return;
    }
    const oa_q32_t turned = oa_q32_sub(app->gyro_angle_rad, gyro_angle_at(app, obs_tick), fl);
    const oa_q32_t drift = oa_q32_div_int(oa_q32_mul_int(gyro_bias, tick - obs_tick, fl), app->nav.cfg.sample_rate_hz, fl);
    app->pitch_rad = oa_q32_sub(oa_q32_add(pitch0, turned, fl), drift, fl);
    grade_from_pitch(app, obs_tick, fl);
}
#endif /* OA_WITH_VKF_PITCH */

/* The vehicle filter through an outage: the GPS grade of the last epoch decays to a level road
 * (on a hill, holding the last grade is worse than assuming level: docs/estimation.md), plus the
 * gyro's pitch change (vehicle_gyro) when it is on. */
static void coast_grade(oa_app_t *app)
{
    oa_nav_t *nav = &app->nav;
    if (app->nav.cfg.strategy != OA_STRATEGY_VEHICLE || app->pitch_mode != 0u) {
        return; /* with a gyro the filter's own pitch is the grade (vehicle_pitch_sample) */
    }
    if (!vehicle_coasting(app)) {
        app->coast_grade_mps2 = oa_nav_grade_accel(nav); /* the GPS grade, set at each epoch */
        return;
    }
    uint32_t *fl = &app->grade.flags;
    if (app->cfg.coast_grade_decay_ticks > 0 && app->coast_grade_mps2 != 0) {
        oa_q32_t decay = oa_q32_div(app->coast_grade_mps2, app->cfg.coast_grade_decay_ticks, fl);
        app->coast_grade_mps2 = decay != 0 ? oa_q32_sub(app->coast_grade_mps2, decay, fl) : 0;
    }
    const oa_q32_t term = app->coast_grade_mps2;
    if (term != oa_nav_grade_accel(nav)) {
        oa_nav_grade(nav, term, oa_nav_tick(nav));
    }
}

#endif /* OA_WITH_VKF */

/* The gyro record of sample `index` (drop older ones; the newer stay for their sample),
 * integrated into the pitch, and g sin(pitch) handed to the navigator for this sample on. */
static void gyro_step(oa_app_t *app, uint32_t index)
{
    uint32_t *fl = &app->grade.flags;
    bool have = false;
    /* one record of look-ahead: a record for a later sample waits in gyro_next */
    for (uint32_t n = 0; n <= OA_GYRO_RING_SIZE; n++) {
        if (app->have_gyro_next == 0u) {
            if (oa_ring_pop(&app->gyro_ring, &app->gyro_next) != OA_OK) {
                break;
            }
            app->have_gyro_next = 1;
        }
        if (app->gyro_next.index > index) {
            break;
        }
        app->have_gyro_next = 0;
        if (app->gyro_next.index < index) {
            app->counters.gyro_stale++;
            continue;
        }
        oa_q32_t rate;
        if (oa_gyro_decode(&app->gyro, app->gyro_next.bytes, &rate, fl) == OA_OK) {
            app->gyro_rate_rad_s = rate;
            have = true;
        }
    }
    if (app->cfg.gyro_pitch == OA_GYRO_OFF) {
        return; /* records drained so the ring never overruns, nothing else */
    }
    if (!have) {
        app->counters.gyro_missing++;
    }
    oa_q32_t rate = app->gyro_rate_rad_s;
    if (oa_q32_abs(rate) <= app->cfg.gyro_deadband_rad_s) {
        rate = 0;
        app->counters.gyro_deadband++;
    }
#if OA_WITH_VKF_PITCH
    if (app->pitch_mode != 0u) {
        vehicle_pitch_sample(app, rate, fl);
        return;
    }
#endif
    app->pitch_rad = oa_q32_add(app->pitch_rad, oa_q32_div_int(rate, app->nav.cfg.sample_rate_hz, fl), fl);
    grade_from_pitch(app, oa_nav_tick(&app->nav), fl);
}

/* Integrate one sample and emit its outputs. */
static void step(oa_app_t *app, oa_q32_t accel_mps2, uint8_t sample_flags)
{
    uint32_t tick = app->counters.samples;
#if OA_WITH_ASF_EST
    if (app->cfg.asf_est != OA_ASF_EST_OFF) {
        /* the estimator sums the raw sample, so its own correction never feeds back */
        oa_asf_sample(&app->asf, accel_mps2);
        if (app->cfg.asf_est == OA_ASF_EST_USE) {
            accel_mps2 = oa_asf_correct(&app->asf, accel_mps2, &app->asf.flags);
        }
    }
#endif
#if OA_WITH_VKF
    coast_grade(app);
#endif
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
    /* a GPS time or speed the aligner refused is a GPS velocity rejected: flag, never hide */
    const oa_align_counters_t *ac = oa_align_counters(&app->align);
    uint32_t gps_refused = ac->epochs_time_refused + ac->speed_over_max + ac->accel_over_max;
    if (gps_refused != app->gps_refused_seen) {
        app->solution.status |= OA_STATUS_GPS_REJECTED;
    }
    app->gps_refused_seen = gps_refused;

    if (app->grade.flags != 0u) {
        app->solution.status |= OA_STATUS_SATURATED; /* flag, never hide: reported once */
        app->grade.flags = 0;
    }
#if OA_WITH_ASF_EST
    if (app->asf.flags != 0u) {
        app->solution.status |= OA_STATUS_SATURATED;
        app->asf.flags = 0;
    }
#endif
#if OA_WITH_DR
    if (app->dr.flags != 0u) { /* raised by the last sample's dead reckoning: this one says it */
        app->solution.status |= OA_STATUS_SATURATED;
        app->dr.flags = 0;
    }
#endif
    send_outputs(app, tick);
    if (app->cfg.hal.set_led != NULL) {
        led_step(app, tick);
    }
#if OA_WITH_DR
    if (app->cfg.dr_output != OA_DR_OUTPUT_OFF) {
        dr_step(app, tick);
    }
#endif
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
    /* A code at a rail is a clipped or stuck sensor: it says nothing of the acceleration, so
     * hold the last good one (as through a gap) and let INPUT_FAULT say so. */
    oa_q32_t accel_mps2 = app->last_accel_mps2;
    if ((sample.flags & OA_SAMPLE_AT_RAIL) == 0u) {
        accel_mps2 = sample.accel_mps2;
        app->last_accel_mps2 = accel_mps2;
    }
    gyro_step(app, rec.index);
    step(app, accel_mps2, sample.flags);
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

/* The sampler's settings: the app's, with the accelerometer as its converter. */
static void sampler_config(oa_app_t *app, const oa_app_config_t *app_cfg, oa_sampler_config_t *cfg)
{
    *cfg = app_cfg->sampler;
    cfg->part = &app->accel;
    cfg->to_mps2 = accel_to_mps2;
    cfg->at_rail = accel_at_rail;
}

static oa_err_t init_sampler(oa_app_t *app, const oa_app_config_t *app_cfg)
{
    oa_sampler_config_t cfg;
    sampler_config(app, app_cfg, &cfg);
    return oa_sampler_init(&app->sampler, &cfg);
}

#if OA_WITH_INIT_DETAIL
static oa_err_t check_sampler(oa_app_t *app, const oa_app_config_t *app_cfg, oa_init_error_t *why)
{
    oa_sampler_config_t cfg;
    sampler_config(app, app_cfg, &cfg);
    return oa_sampler_check_config(&cfg, why);
}

static oa_err_t check_grade(const oa_app_config_t *cfg, oa_init_error_t *why)
{
#if OA_WITH_GRADE
    return oa_grade_check_config(&cfg->grade, why);
#else
    if (cfg->grade.source != OA_GRADE_OFF) {
        OA_REFUSE(why, "oa_grade", "source", "built out", "OA_WITH_GRADE 0", cfg->grade.source, 0,
                  OA_INIT_VALUE_NONE);
    }
    return OA_OK;
#endif
}

/* The input chain's modules, checked on the settings oa_input_init gives them. */
static oa_err_t check_input(oa_app_t *app, const oa_app_config_t *cfg, oa_init_error_t *why)
{
    oa_line_config_t line = cfg->line;
    line.buffer = app->line_buf;
    line.buffer_size = sizeof app->line_buf;
    oa_align_config_t align = cfg->align;
    align.sample_rate_hz = cfg->nav.sample_rate_hz;
    oa_err_t err = oa_line_check_config(&line, why);
    if (err == OA_OK) {
        err = oa_nmea_check_config(&cfg->nmea, why);
    }
    if (err == OA_OK) {
        err = oa_align_check_config(&align, why);
    }
    return err;
}
#endif

static oa_err_t init_grade(oa_app_t *app, const oa_app_config_t *cfg)
{
#if OA_WITH_GRADE
    return oa_grade_init(&app->grade, &cfg->grade);
#else
    /* built without the GPS grade (OA_WITH_GRADE 0): only its flag word is used (by the gyro) */
    (void)app;
    return cfg->grade.source == OA_GRADE_OFF ? OA_OK : OA_ERR_INVAL;
#endif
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
    oa_grade_default_config(&cfg->grade);
    oa_gyro_default_config(&cfg->gyro);
    oa_latency_default_config(&cfg->latency);
    oa_dr_default_config(&cfg->dr);

    cfg->latency_est = OA_LATENCY_EST_OFF;
    cfg->asf_est = OA_ASF_EST_OFF;
#if OA_WITH_ASF_EST
    oa_asf_default_config(&cfg->asf);
#endif
    cfg->gyro_pitch = OA_GYRO_OFF;
    cfg->gyro_deadband_rad_s = 0;
    cfg->serial_enabled = 1;
    cfg->can_enabled = 1;
    cfg->record_raw = 0;
    cfg->receiver_setup = 1;
    cfg->dr_output = OA_DR_OUTPUT_OFF;
    oa_app_vehicle_config(cfg, (OA_WITH_VKF && OA_WITH_GRADE) ? OA_VEHICLE_CAR : OA_VEHICLE_THESIS);
}

void oa_app_vehicle_config(oa_app_config_t *cfg, oa_vehicle_t vehicle)
{
    uint32_t flags = 0;
    oa_nav_config_t thesis;
    oa_nav_default_config(&thesis);
    cfg->vehicle = vehicle;
    cfg->nav.strategy = thesis.strategy;
    cfg->nav.accel_noise_mps2 = thesis.accel_noise_mps2;
    cfg->grade.source = OA_GRADE_OFF;
    cfg->coast_grade_decay_ticks = 0;
#if OA_WITH_VKF
    cfg->nav.vkf = thesis.vkf;
    if (vehicle == OA_VEHICLE_THESIS) {
        return;
    }
    cfg->nav.strategy = OA_STRATEGY_VEHICLE;
    cfg->nav.accel_noise_mps2 = cfg->nav.vkf.accel_noise_mps2; /* the sigma model coasts on it */
    cfg->grade.source = OA_GRADE_AUTO;
    cfg->coast_grade_decay_ticks =
        oa_q32_div_int(OA_Q32_FROM_INT((int64_t)OA_VKF_GRADE_DECAY_DS * cfg->nav.sample_rate_hz), 10, &flags);
    if (vehicle == OA_VEHICLE_ULTRALIGHT) {
        /* the thesis' ultralight reads -5 m/s^2 of bias (a steeply mounted sensor, Table 4.4):
         * a wider bound and prior; the rest is the car's tuning (docs/estimation.md) */
        cfg->nav.vkf.bias_max_mps2 = oa_q32_from_decimal(OA_VKF_ULTRALIGHT_BIAS_MAX_MMPS2, 3, &flags);
        cfg->nav.vkf.init_bias_sigma_mps2 = oa_q32_from_decimal(OA_VKF_ULTRALIGHT_INIT_BIAS_SIGMA_MMPS2, 3, &flags);
        cfg->nav.vkf.bias_walk_mps2 = oa_q32_from_decimal(OA_VKF_ULTRALIGHT_BIAS_WALK_UMPS2, 6, &flags);
    }
#else
    (void)flags; /* built out: every profile is the thesis' (oa_nav_init refuses the strategy) */
#endif
}

#if OA_WITH_INIT_DETAIL
/* A module's init refused its settings: its check on the same settings names the field; where
 * the check finds nothing (a reason only the init sees, e.g. a value that rounds to 0 in its
 * fixed point) at least the module is named. */
static oa_err_t explain(oa_err_t err, oa_err_t checked, oa_init_error_t *why, const char *module)
{
    if (checked == OA_OK) {
        (void)oa_init_refuse(why, module, NULL, "refused", NULL, err, 0, OA_INIT_VALUE_NONE);
    }
    return err;
}
/* Init one module; on a refusal, with why, run its check for the detail. */
#define INIT_MODULE(call, check_call, module)                                                     \
    do {                                                                                          \
        if ((err = (call)) != OA_OK) {                                                            \
            return why != NULL ? explain(err, (check_call), why, (module)) : err;                 \
        }                                                                                         \
    } while (0)
#else
#define INIT_MODULE(call, check_call, module)                                                     \
    do {                                                                                          \
        if ((err = (call)) != OA_OK) {                                                            \
            return err;                                                                           \
        }                                                                                         \
    } while (0)
#endif

/* oa_app_init with the detail of a refusal in why (NULL: none wanted). */
static oa_err_t app_init(oa_app_t *app, const oa_app_config_t *cfg, oa_init_error_t *why)
{
    memset(app, 0, sizeof *app);
    oa_app_settings_t *own = &app->cfg;
    own->hal = cfg->hal;
    own->gyro_deadband_rad_s = cfg->gyro_deadband_rad_s;
    own->coast_grade_decay_ticks = cfg->coast_grade_decay_ticks;
    own->garmin = cfg->garmin;
    own->latency_est = (uint8_t)cfg->latency_est;
    own->asf_est = (uint8_t)cfg->asf_est;
    own->gyro_pitch = (uint8_t)cfg->gyro_pitch;
    own->vehicle = (uint8_t)cfg->vehicle;
    own->serial_enabled = cfg->serial_enabled;
    own->can_enabled = cfg->can_enabled;
    own->record_raw = cfg->record_raw;
    own->receiver_setup = cfg->receiver_setup;
    own->dr_output = (uint8_t)cfg->dr_output;
    /* the navigator's settings as given, but for what a gyro on the vehicle filter changes */
    oa_nav_config_t nav = cfg->nav;
    app->led_state = 2u; /* the first solution sets the LED, whatever it was left at */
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
    ring.buffer = app->gyro_buf;
    ring.elem_size = sizeof app->gyro_buf[0];
    ring.capacity = OA_GYRO_RING_SIZE;
    if ((err = oa_ring_init(&app->gyro_ring, &ring)) != OA_OK) {
        return err;
    }
    INIT_MODULE(oa_gyro_init(&app->gyro, &cfg->gyro), oa_gyro_check_config(&cfg->gyro, why), "oa_gyro");
    OA_CHECK_MAX(why, "oa_app", cfg, latency_est, OA_LATENCY_EST_USE, "OA_LATENCY_EST_USE", OA_INIT_VALUE_INT);
    /* the app's own modes and switches: a 2 in a 0/1 switch is refused, not taken as on */
    OA_CHECK_MAX(why, "oa_app", cfg, dr_output, OA_DR_OUTPUT_SILENT, "OA_DR_OUTPUT_SILENT", OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_app", cfg, gyro_pitch, OA_GYRO_PITCH, "OA_GYRO_PITCH", OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_app", cfg, serial_enabled, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_app", cfg, can_enabled, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_app", cfg, record_raw, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_app", cfg, receiver_setup, 1u, NULL, OA_INIT_VALUE_INT);
#if OA_WITH_ASF_EST
    OA_CHECK_MAX(why, "oa_app", cfg, asf_est, OA_ASF_EST_USE, "OA_ASF_EST_USE", OA_INIT_VALUE_INT);
#else
    if (cfg->asf_est != OA_ASF_EST_OFF) {
        OA_REFUSE(why, "oa_app", "asf_est", "built out", "OA_WITH_ASF_EST 0", cfg->asf_est, 0, OA_INIT_VALUE_NONE);
    }
#endif
#if OA_WITH_LATENCY_EST
    INIT_MODULE(oa_latency_init(&app->latency, &cfg->latency), oa_latency_check_config(&cfg->latency, why),
                "oa_latency");
#else
    if (cfg->latency_est != OA_LATENCY_EST_OFF) {
        OA_REFUSE(why, "oa_app", "latency_est", "built out", "OA_WITH_LATENCY_EST 0", cfg->latency_est, 0,
                  OA_INIT_VALUE_NONE);
    }
#endif
#if OA_WITH_DR
    INIT_MODULE(oa_dr_init(&app->dr, &cfg->dr), oa_dr_check_config(&cfg->dr, why), "oa_dr");
#else
    if (cfg->dr_output != OA_DR_OUTPUT_OFF) {
        OA_REFUSE(why, "oa_app", "dr_output", "built out", "OA_WITH_DR 0", cfg->dr_output, 0, OA_INIT_VALUE_NONE);
    }
#endif
#if OA_WITH_ASF_EST
    oa_asf_config_t asf = cfg->asf;
    asf.sample_rate_hz = cfg->nav.sample_rate_hz;
    INIT_MODULE(oa_asf_init(&app->asf, &asf), oa_asf_check_config(&asf, why), "oa_asf");
#endif

#if OA_WITH_VKF
    /* the vehicle filter with a gyro estimates its pitch and the gyro's bias (oa_vkf.h) */
    if (cfg->nav.strategy == OA_STRATEGY_VEHICLE && cfg->gyro_pitch != OA_GYRO_OFF) {
        if (!OA_WITH_VKF_PITCH) {
            OA_REFUSE(why, "oa_app", "gyro_pitch", "built out with the vehicle filter", "OA_WITH_VKF_PITCH 0",
                      cfg->gyro_pitch, 0, OA_INIT_VALUE_NONE);
        }
        app->pitch_mode = 1;
        nav.vkf.pitch_on = 1;
        uint32_t flags = 0;
        nav.coast_grade_sigma_mps2 = oa_q32_from_decimal(OA_VKF_GYRO_UNSEEN_MMPS2, 3, &flags);
    }
#endif

    oa_record_config_t rec;
    oa_record_default_config(&rec);
    rec.sample_rate_hz = cfg->nav.sample_rate_hz;
    /* the input chain as every tool sets it up (oa_input); a max_len beyond the app's line
     * buffer (OA_NMEA_LINE_MAX + 1) is refused by the reader's own check */
    const oa_input_t input = {&app->line, app->line_buf, sizeof app->line_buf, &app->nmea, &app->align};
    INIT_MODULE(oa_input_init(&input, &cfg->line, &cfg->nmea, &cfg->align, cfg->nav.sample_rate_hz),
                check_input(app, cfg, why), "oa_input");
    INIT_MODULE(oa_accel_init(&app->accel, &cfg->accel), oa_accel_check_config(&cfg->accel, why), "oa_accel");
    INIT_MODULE(init_sampler(app, cfg), check_sampler(app, cfg, why), "oa_sampler");
    INIT_MODULE(oa_nav_init(&app->nav, &nav), oa_nav_check_config(&nav, why), "oa_nav");
    INIT_MODULE(init_grade(app, cfg), check_grade(cfg, why), "oa_grade");
    INIT_MODULE(oa_sentence_init(&app->sentence, &cfg->sentence), oa_sentence_check_config(&cfg->sentence, why),
                "oa_sentence");
    INIT_MODULE(oa_can_init(&app->can, &cfg->can), oa_can_check_config(&cfg->can, why), "oa_can");
    if ((err = oa_record_init(&app->record, &rec)) != OA_OK) {
        return err; /* unreachable: its rate is the navigator's, checked above */
    }
    /* the delay history (oa_nav.h; the gyro angle and scale-factor histories are as long) must
     * hold an epoch's velocity tick until the epoch is applied, one epoch after it opened */
    const uint32_t epoch_ticks = (uint32_t)nav.sample_rate_hz / nav.gps_rate_hz;
    if (app->align.latency_ticks + epoch_ticks >= OA_DELAY_BUFFER_SAMPLES) {
        /* short: the board's flash holds every byte of it */
        app->init_refused = "align.latency_ms: + 1 epoch > OA_DELAY_BUFFER_SAMPLES";
        OA_REFUSE(why, "oa_align", "latency_ms", "in ticks + 1 epoch not below", "OA_DELAY_BUFFER_SAMPLES",
                  app->align.latency_ticks + epoch_ticks, OA_DELAY_BUFFER_SAMPLES, OA_INIT_VALUE_INT);
    }
#if OA_WITH_LATENCY_EST
    if (cfg->latency_est != OA_LATENCY_EST_OFF && cfg->latency.max_lag_ticks + 2u * epoch_ticks >= OA_DELAY_BUFFER_SAMPLES) {
        app->init_refused = "latency.max_lag_ticks: + 2 epochs > OA_DELAY_BUFFER_SAMPLES";
        OA_REFUSE(why, "oa_latency", "max_lag_ticks", "+ 2 epochs not below", "OA_DELAY_BUFFER_SAMPLES",
                  cfg->latency.max_lag_ticks + 2u * epoch_ticks, OA_DELAY_BUFFER_SAMPLES, OA_INIT_VALUE_INT);
    }
#endif
    oa_nav_solution(&app->nav, &app->solution);
    app->solution.utc_ms = UINT32_MAX;
    return OA_OK;
}

oa_err_t oa_app_init(oa_app_t *app, const oa_app_config_t *cfg)
{
    return app_init(app, cfg, NULL);
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_app_init_detail(oa_app_t *app, const oa_app_config_t *cfg, oa_init_error_t *why)
{
    if (why != NULL) {
        *why = (oa_init_error_t){0};
    }
    return app_init(app, cfg, why);
}
#endif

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

void oa_app_isr_gyro(oa_app_t *app, const uint8_t rec[OA_GYRO_RECORD_BYTES], uint32_t index)
{
    oa_gyro_record_t r;
    r.index = index;
    memcpy(r.bytes, rec, sizeof r.bytes);
    (void)oa_ring_push(&app->gyro_ring, &r);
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
