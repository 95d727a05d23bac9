/*
 * oa_align.c - sentences to GPS epochs.
 */
#include "oa_align.h"

#include <string.h>

#define SECONDS_PER_DAY 86400u
#define MS_PER_DAY 86400000u

static void count(uint32_t *counter)
{
    if (*counter != UINT32_MAX) {
        (*counter)++;
    }
}

void oa_align_default_config(oa_align_config_t *cfg)
{
    cfg->latency_ms = OA_GPS_LATENCY_MS;
    cfg->sample_rate_hz = OA_SAMPLE_RATE_HZ;
    cfg->close_on_velocity = 0;
    cfg->utc_slack_s = OA_GPS_UTC_SLACK_S;
    cfg->speed_max_mps = OA_Q32_FROM_INT(OA_GPS_SPEED_MAX_MMPS) / 1000;
    cfg->accel_max_mps2 = OA_Q32_FROM_INT(OA_GPS_ACCEL_MAX_MMPS2) / 1000;
}

/* The limits' ranges keep the acceleration test's products inside 64 bits and refuse a zero
 * that would refuse every speed. */
static oa_err_t check(const oa_align_config_t *cfg, oa_init_error_t *why)
{
    OA_CHECK_MIN(why, "oa_align", cfg, sample_rate_hz, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_align", cfg, sample_rate_hz, 1000u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_align", cfg, latency_ms, 60000u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_align", cfg, utc_slack_s, 1u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MAX(why, "oa_align", cfg, utc_slack_s, 3600u, NULL, OA_INIT_VALUE_INT);
    OA_CHECK_MIN(why, "oa_align", cfg, speed_max_mps, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_align", cfg, speed_max_mps, OA_Q32_FROM_INT(1000), NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MIN(why, "oa_align", cfg, accel_max_mps2, OA_Q32_ONE, NULL, OA_INIT_VALUE_Q32);
    OA_CHECK_MAX(why, "oa_align", cfg, accel_max_mps2, OA_Q32_FROM_INT(1000), NULL, OA_INIT_VALUE_Q32);
    return OA_OK;
}

#if OA_WITH_INIT_DETAIL
oa_err_t oa_align_check_config(const oa_align_config_t *cfg, oa_init_error_t *why)
{
    return check(cfg, why);
}
#endif

oa_err_t oa_align_init(oa_align_t *align, const oa_align_config_t *cfg)
{
    if (align == NULL || cfg == NULL || check(cfg, NULL) != OA_OK) {
        return OA_ERR_INVAL;
    }
    memset(align, 0, sizeof *align);
    /* ms * Hz / 1000 rounded to nearest tick; at most 60 000 * 1000, fits uint32 */
    align->latency_ticks = (cfg->latency_ms * cfg->sample_rate_hz + 500u) / 1000u;
    align->sample_rate_hz = cfg->sample_rate_hz;
    align->utc_slack_s = cfg->utc_slack_s;
    align->speed_max_mps = cfg->speed_max_mps;
    align->accel_max_mps2 = cfg->accel_max_mps2;
    align->close_on_velocity = cfg->close_on_velocity != 0u;
    return OA_OK;
}

/* Could the speed have changed from `from` to this epoch's within the acceleration limit?
 * |dv| * 1000 <= accel_max * dt_ms. Both speeds passed speed_max_mps (at most 1000 m/s), so
 * |dv| * 1000 < 2^54; dt_ms is held at 2^20 ms (17 min, after which any speed the limits let
 * through is plausible), so accel_max (< 2^42) * dt_ms < 2^62: no product wraps. */
static bool accel_ok(const oa_align_t *al, const oa_align_speed_t *from, const oa_gps_obs_t *o)
{
    /* from the leap second 23:59:60.x to 00:00:00.y is as far as from 23:59:59.x */
    uint32_t from_ms = from->utc_ms >= MS_PER_DAY ? from->utc_ms - 1000u : from->utc_ms;
    uint32_t dt_ms = (o->utc_ms + MS_PER_DAY - from_ms) % MS_PER_DAY;
    dt_ms = dt_ms < (1u << 20) ? dt_ms : (1u << 20);
    uint64_t dv = (uint64_t)oa_q32_abs(o->speed_mps - from->speed_mps);
    return dv * 1000u <= (uint64_t)al->accel_max_mps2 * dt_ms;
}

/* The acceleration limit on an epoch about to be handed out (valid fix, a speed): taken, or
 * refused unless the epoch refused just before agrees with it. */
static void check_accel(oa_align_t *al, oa_gps_obs_t *o)
{
    if (o->fix_valid == 0u || (o->have & OA_OBS_HAVE_SPEED) == 0u) {
        return; /* nothing the navigator would use: the reference stays */
    }
    if (al->ref.valid && !accel_ok(al, &al->ref, o)) {
        if (!al->alt.valid || !accel_ok(al, &al->alt, o)) {
            count(&al->counters.accel_over_max);
            al->alt.speed_mps = o->speed_mps;
            al->alt.utc_ms = o->utc_ms;
            al->alt.valid = true;
            o->have = (uint16_t)((o->have & ~(OA_OBS_HAVE_SPEED | OA_OBS_SPEED_PGRMV | OA_OBS_SPEED_RMC)) |
                                 OA_OBS_SPEED_REFUSED);
            return;
        }
        count(&al->counters.accel_resyncs); /* two epochs agree: the old reference was the odd one */
    }
    al->ref.speed_mps = o->speed_mps;
    al->ref.utc_ms = o->utc_ms;
    al->ref.valid = true;
    al->alt.valid = false;
}

/* Hand the open epoch out and mark nothing open. */
static int close_epoch(oa_align_t *al, oa_gps_obs_t *closed)
{
    if (!al->open) {
        return 0;
    }
    oa_gps_obs_t *o = &al->cur;
    o->fix_valid = (uint8_t)(al->any_said_valid && !al->gga_said_invalid && !al->rmc_said_invalid);
    o->obs_tick = o->receive_tick >= al->latency_ticks ? o->receive_tick - al->latency_ticks : 0u;
    if ((o->have & OA_OBS_HAVE_SPEED) == 0u && al->speed_refused) {
        o->have |= OA_OBS_SPEED_REFUSED;
    }
    check_accel(al, o);
    o->epoch = al->counters.epochs;
    *closed = *o;
    count(&al->counters.epochs);
    al->open = false;
    return 1;
}

static void open_epoch(oa_align_t *al, uint32_t utc_ms, uint32_t tick)
{
    memset(&al->cur, 0, sizeof al->cur);
    al->cur.utc_ms = utc_ms;
    al->cur.receive_tick = tick;
    al->speed_rank = 0;
    al->gga_said_invalid = false;
    al->rmc_said_invalid = false;
    al->any_said_valid = false;
    al->speed_refused = false;
    al->open = true;
}

/* The epoch's speed from the highest-ranked source; false (counted) if above speed_max_mps. */
static bool set_speed(oa_align_t *al, oa_q32_t speed, uint8_t rank, uint8_t source_bit)
{
    if (oa_q32_abs(speed) > al->speed_max_mps) { /* a saturated conversion is above it too */
        count(&al->counters.speed_over_max);
        al->speed_refused = true;
        return false;
    }
    if (rank >= al->speed_rank) {
        al->speed_rank = rank;
        al->cur.speed_mps = speed;
        al->cur.have = (uint16_t)((al->cur.have & ~(OA_OBS_SPEED_PGRMV | OA_OBS_SPEED_RMC)) | OA_OBS_HAVE_SPEED |
                                  source_bit);
    }
    return true;
}

/* An NMEA 2.3+ mode letter that says the fix is not from GNSS: E estimated (dead reckoning),
 * M manual input, N no fix, S simulator, V invalid (gpsd: DR, manual, simulated, no fix). */
static bool not_gnss_mode(char mode)
{
    return mode == 'E' || mode == 'M' || mode == 'N' || mode == 'S' || mode == 'V';
}

static void merge(oa_align_t *al, const oa_nmea_sentence_t *s)
{
    oa_gps_obs_t *o = &al->cur;
    uint32_t *flags = &o->flags;
    switch (s->type) {
    case OA_NMEA_GGA: {
        const oa_nmea_gga_t *g = &s->u.gga;
        if (g->lat.present && g->lon.present) {
            o->lat_ndeg = g->lat.ndeg;
            o->lon_ndeg = g->lon.ndeg;
            o->have |= OA_OBS_HAVE_POS;
        }
        if (g->satellites >= 0) {
            o->satellites = (uint8_t)(g->satellites > 99 ? 99 : g->satellites);
        }
        if (g->alt_m.present) {
            o->alt_m = oa_nmea_dec_q32(g->alt_m, flags);
            o->have |= OA_OBS_HAVE_ALT;
        }
        if (g->quality >= 0) {
            o->have |= OA_OBS_HAVE_FIX;
            if (g->quality >= 1 && g->quality <= 5) { /* GPS, DGPS, PPS, RTK fixed, RTK with floating ambiguities */
                al->any_said_valid = true;
            } else {
                /* 6 dead reckoning, 7 manual, 8 simulator, 9 (gpsd: no fix): a position, not a
                 * GNSS fix (issue 14 item 4) */
                al->gga_said_invalid = true;
                if (g->quality > 5) {
                    count(&al->counters.fix_not_gnss);
                }
            }
        }
        break;
    }
    case OA_NMEA_RMC: {
        const oa_nmea_rmc_t *r = &s->u.rmc;
        if ((o->have & OA_OBS_HAVE_POS) == 0u && r->lat.present && r->lon.present) {
            o->lat_ndeg = r->lat.ndeg;
            o->lon_ndeg = r->lon.ndeg;
            o->have |= OA_OBS_HAVE_POS;
        }
        if (r->speed_kn.present) {
            (void)set_speed(al, oa_nmea_knots_to_mps_q32(r->speed_kn, flags), 2, OA_OBS_SPEED_RMC);
        }
        if (r->course_deg.present) {
            o->course_deg = oa_nmea_dec_q32(r->course_deg, flags);
            o->have |= OA_OBS_HAVE_COURSE;
        }
        if (r->status != 0) {
            o->have |= OA_OBS_HAVE_FIX;
            /* NMEA 4.1's navigational status V: the receiver says the fix is not valid */
            bool not_gnss = not_gnss_mode(r->mode) || r->nav_status == 'V';
            if (r->status == 'A' && !not_gnss) {
                al->any_said_valid = true;
            } else {
                al->rmc_said_invalid = true;
                if (r->status == 'A') {
                    count(&al->counters.fix_not_gnss); /* 'A' with mode E, M, N, S or V, or status V */
                }
            }
        }
        break;
    }
    case OA_NMEA_VTG: {
        const oa_nmea_vtg_t *v = &s->u.vtg;
        if (v->speed_kn.present) {
            (void)set_speed(al, oa_nmea_knots_to_mps_q32(v->speed_kn, flags), 1, 0);
        } else if (v->speed_kmh.present) {
            (void)set_speed(al, oa_nmea_kmh_to_mps_q32(v->speed_kmh, flags), 1, 0);
        }
        if ((o->have & OA_OBS_HAVE_COURSE) == 0u && v->course_true_deg.present) {
            o->course_deg = oa_nmea_dec_q32(v->course_true_deg, flags);
            o->have |= OA_OBS_HAVE_COURSE;
        }
        break;
    }
    case OA_NMEA_PGRMV: {
        const oa_nmea_pgrmv_t *v = &s->u.pgrmv;
        if (v->east_mps.present && v->north_mps.present) {
            /* each component converted once, for the speed and the vector */
            const oa_q32_t east = oa_nmea_dec_q32(v->east_mps, flags);
            const oa_q32_t north = oa_nmea_dec_q32(v->north_mps, flags);
            if (!set_speed(al, oa_nmea_horizontal_speed_q32(east, north, flags), 3, OA_OBS_SPEED_PGRMV)) {
                break; /* one vector: with an implausible speed none of it (the grade's up) is used */
            }
            o->vel_east_mps = east;
            o->vel_north_mps = north;
            o->have |= OA_OBS_HAVE_VEL_EN;
        }
        if (v->up_mps.present) {
            o->vel_up_mps = oa_nmea_dec_q32(v->up_mps, flags);
            o->have |= OA_OBS_HAVE_VEL_UP;
        }
        break;
    }
    default:
        break; /* GSA, PGRME: nothing the observation carries */
    }
    count(&al->counters.sentences);
}

static bool sentence_time(const oa_nmea_sentence_t *s, uint32_t *utc_ms)
{
    const oa_nmea_time_t *t = NULL;
    if (s->type == OA_NMEA_GGA) {
        t = &s->u.gga.time;
    } else if (s->type == OA_NMEA_RMC) {
        t = &s->u.rmc.time;
    }
    if (t == NULL || !t->present) {
        return false;
    }
    *utc_ms = t->ms;
    return true;
}

/* Seconds from `from` to `to` forward on the 24 h clock (0..86399). */
static uint32_t ahead_s(uint32_t from, uint32_t to)
{
    if (from >= SECONDS_PER_DAY) {
        return (to + 1u) % SECONDS_PER_DAY; /* from the leap second 23:59:60: 00:00:00 is 1 s on */
    }
    return (to + SECONDS_PER_DAY - from) % SECONDS_PER_DAY;
}

/* Is a second `ahead` seconds on from another, whose first sentence was `ticks` samples ago,
 * time moving on? Forward (under half a day, so a step back is never read as almost a day
 * ahead) by at most the seconds the samples span, rounded up, plus the slack:
 * ahead - slack <= ceil(ticks / rate) is (ahead - slack - 1) * rate < ticks, a product under
 * 43 200 * 1000 (no division, nothing wraps). Ticks never decrease (the sample count). */
static bool moves_on(const oa_align_t *al, uint32_t ahead, uint32_t ticks)
{
    return ahead != 0u && ahead <= SECONDS_PER_DAY / 2u &&
           (ahead <= al->utc_slack_s || (ahead - al->utc_slack_s - 1u) * al->sample_rate_hz < ticks);
}

int oa_align_sentence(oa_align_t *al, const oa_nmea_sentence_t *s, uint32_t tick, oa_gps_obs_t *closed)
{
    uint32_t utc_ms = 0;
    if (!sentence_time(s, &utc_ms)) {
        if (al->held) {
            /* the VTG/PGRMV of a held second: merged into the open epoch it would give that
             * second's speed (or close it, close_on_velocity) */
            count(&al->counters.after_time_refused);
            return 0;
        }
        if (!al->open) {
            if (al->closed_by_velocity) {
                count(&al->counters.late_after_close);
                return 0;
            }
            count(&al->counters.orphans);
            return OA_ERR_EMPTY;
        }
        merge(al, s);
        if (al->close_on_velocity && s->type == OA_NMEA_PGRMV && s->u.pgrmv.east_mps.present &&
            s->u.pgrmv.north_mps.present) {
            al->closed_by_velocity = true;
            return close_epoch(al, closed);
        }
        return 0;
    }
    uint32_t second = utc_ms / 1000u;
    if (al->have_last && second == al->last_second) {
        al->held = false; /* what follows belongs to this second again */
        if (!al->open) {
            count(al->closed_by_velocity ? &al->counters.late_after_close : &al->counters.late_after_pps);
            return 0;
        }
        merge(al, s);
        return 0;
    }
    uint32_t ahead = ahead_s(al->last_second, second);
    bool resync = false;
    if (al->have_last && !moves_on(al, ahead, tick - al->last_tick)) {
        /* one bad time must cost one epoch, not the drive: a step the sample clock did not see
         * is held, and taken only when the next second moves on from it */
        if (!al->have_cand || second == al->cand_second ||
            !moves_on(al, ahead_s(al->cand_second, second), tick - al->cand_tick)) {
            count(ahead > SECONDS_PER_DAY / 2u ? &al->counters.time_backwards : &al->counters.time_jumps);
            if (!al->have_cand || second != al->cand_second) {
                count(&al->counters.epochs_time_refused);
                al->have_cand = true;
                al->cand_second = second;
                al->cand_tick = tick;
            }
            al->held = true; /* its untimed followers are held with it */
            return OA_ERR_RANGE;
        }
        count(&al->counters.time_resyncs);
        resync = true;
    }
    /* forward through midnight when the second number fell (a confirmed step back is not) */
    if (al->have_last && second < al->last_second && ahead <= SECONDS_PER_DAY / 2u) {
        count(&al->counters.midnights);
    }
    al->have_cand = false;
    al->held = false;
    int result = close_epoch(al, closed);
    if (resync) {
        al->ref.valid = false; /* the acceleration test's time base moved with the time line */
        al->alt.valid = false;
    }
    al->closed_by_velocity = false;
    open_epoch(al, utc_ms, tick);
    al->last_second = second;
    al->last_tick = tick;
    al->have_last = true;
    merge(al, s);
    return result;
}

int oa_align_pps(oa_align_t *al, uint32_t tick, oa_gps_obs_t *closed)
{
    (void)tick; /* the epoch's own stamp is its first sentence; the edge only ends it */
    count(&al->counters.pps);
    al->closed_by_velocity = false;
    return close_epoch(al, closed);
}

int oa_align_flush(oa_align_t *al, oa_gps_obs_t *closed)
{
    return close_epoch(al, closed);
}

const oa_align_counters_t *oa_align_counters(const oa_align_t *align)
{
    return &align->counters;
}

void oa_align_set_latency_ticks(oa_align_t *align, uint32_t latency_ticks)
{
    align->latency_ticks = latency_ticks;
}
