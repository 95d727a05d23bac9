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
    cfg->speed_max_mps = oa_q32_from_decimal(OA_GPS_SPEED_MAX_MMPS, 3, NULL);
    cfg->accel_max_mps2 = oa_q32_from_decimal(OA_GPS_ACCEL_MAX_MMPS2, 3, NULL);
}

oa_err_t oa_align_init(oa_align_t *align, const oa_align_config_t *cfg)
{
    /* the limits' ranges keep the acceleration test's products inside 128 bits and refuse a
     * zero that would refuse every speed */
    if (align == NULL || cfg == NULL || cfg->sample_rate_hz < 1u || cfg->sample_rate_hz > 1000u ||
        cfg->latency_ms > 60000u || cfg->utc_slack_s < 1u || cfg->utc_slack_s > 3600u ||
        cfg->speed_max_mps < OA_Q32_ONE || cfg->speed_max_mps > OA_Q32_FROM_INT(1000) ||
        cfg->accel_max_mps2 < OA_Q32_ONE || cfg->accel_max_mps2 > OA_Q32_FROM_INT(1000)) {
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

/* Could the speed have changed from ref (at ref_utc_ms) to speed (at utc_ms) within the
 * acceleration limit? |dv| * 1000 <= accel_max * dt_ms, in 128 bits: |dv| < 2^44 (speeds are
 * at most 1000 m/s) and accel_max * dt_ms < 2^42 * 2^27. */
static bool accel_plausible(const oa_align_t *al, oa_q32_t ref_mps, uint32_t ref_utc_ms, oa_q32_t speed_mps,
                            uint32_t utc_ms)
{
    uint32_t dt_ms = (utc_ms % MS_PER_DAY + MS_PER_DAY - ref_utc_ms % MS_PER_DAY) % MS_PER_DAY;
    if (dt_ms == 0u) {
        dt_ms = 1u; /* two epochs never share a millisecond; if they do, nearly no change is plausible */
    }
    oa_q32_t dv = oa_q32_abs(oa_q32_sub(speed_mps, ref_mps, NULL));
    return oa_i128_cmp(oa_i128_mul64(dv, 1000), oa_i128_mul64(al->accel_max_mps2, (int64_t)dt_ms)) <= 0;
}

/* The acceleration limit on an epoch about to be handed out (valid fix, a speed): taken, or
 * refused unless the epoch refused just before agrees with it. */
static void check_accel(oa_align_t *al, oa_gps_obs_t *o)
{
    if (o->fix_valid == 0u || (o->have & OA_OBS_HAVE_SPEED) == 0u) {
        return; /* nothing the navigator would use: the reference stays */
    }
    bool take = !al->have_ref || accel_plausible(al, al->ref_speed_mps, al->ref_utc_ms, o->speed_mps, o->utc_ms);
    if (!take && al->have_alt && accel_plausible(al, al->alt_speed_mps, al->alt_utc_ms, o->speed_mps, o->utc_ms)) {
        count(&al->counters.accel_resyncs); /* two epochs agree: the old reference was the odd one */
        take = true;
    }
    if (!take) {
        count(&al->counters.accel_over_max);
        al->have_alt = true;
        al->alt_speed_mps = o->speed_mps;
        al->alt_utc_ms = o->utc_ms;
        o->have = (uint16_t)((o->have & ~(OA_OBS_HAVE_SPEED | OA_OBS_SPEED_PGRMV | OA_OBS_SPEED_RMC)) |
                             OA_OBS_SPEED_REFUSED);
        o->speed_mps = 0;
        return;
    }
    al->have_ref = true;
    al->ref_speed_mps = o->speed_mps;
    al->ref_utc_ms = o->utc_ms;
    al->have_alt = false;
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

static void set_speed(oa_align_t *al, oa_q32_t speed, uint8_t rank, uint8_t source_bit)
{
    if (rank < al->speed_rank) {
        return;
    }
    al->speed_rank = rank;
    al->cur.speed_mps = speed;
    al->cur.have = (uint16_t)((al->cur.have & ~(OA_OBS_SPEED_PGRMV | OA_OBS_SPEED_RMC)) | OA_OBS_HAVE_SPEED | source_bit);
}

/* A speed within speed_max_mps, or counted (a saturated conversion is above it too). */
static bool speed_ok(oa_align_t *al, oa_q32_t speed_mps)
{
    if (oa_q32_abs(speed_mps) <= al->speed_max_mps) {
        return true;
    }
    count(&al->counters.speed_over_max);
    al->speed_refused = true;
    return false;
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
            if (g->quality > 0) {
                al->any_said_valid = true;
            } else {
                al->gga_said_invalid = true;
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
            uint32_t conv = 0;
            oa_q32_t speed = oa_nmea_knots_to_mps_q32(r->speed_kn, &conv);
            if (speed_ok(al, speed)) {
                *flags |= conv;
                set_speed(al, speed, 2, OA_OBS_SPEED_RMC);
            }
        }
        if (r->course_deg.present) {
            o->course_deg = oa_nmea_dec_q32(r->course_deg, flags);
            o->have |= OA_OBS_HAVE_COURSE;
        }
        if (r->status != 0) {
            o->have |= OA_OBS_HAVE_FIX;
            if (r->status == 'A') {
                al->any_said_valid = true;
            } else {
                al->rmc_said_invalid = true;
            }
        }
        break;
    }
    case OA_NMEA_VTG: {
        const oa_nmea_vtg_t *v = &s->u.vtg;
        if (v->speed_kn.present || v->speed_kmh.present) {
            uint32_t conv = 0;
            oa_q32_t speed = v->speed_kn.present ? oa_nmea_knots_to_mps_q32(v->speed_kn, &conv)
                                                 : oa_nmea_kmh_to_mps_q32(v->speed_kmh, &conv);
            if (speed_ok(al, speed)) {
                *flags |= conv;
                set_speed(al, speed, 1, 0);
            }
        }
        if ((o->have & OA_OBS_HAVE_COURSE) == 0u && v->course_true_deg.present) {
            o->course_deg = oa_nmea_dec_q32(v->course_true_deg, flags);
            o->have |= OA_OBS_HAVE_COURSE;
        }
        break;
    }
    case OA_NMEA_PGRMV: {
        const oa_nmea_pgrmv_t *v = &s->u.pgrmv;
        /* one velocity vector: a component out of range makes the whole sentence suspect, so
         * neither its speed nor its up velocity (the grade's) is used */
        uint32_t conv = 0;
        const bool have_en = v->east_mps.present && v->north_mps.present;
        oa_q32_t speed = have_en ? oa_nmea_pgrmv_speed_q32(v, &conv) : 0;
        oa_q32_t up = v->up_mps.present ? oa_nmea_dec_q32(v->up_mps, &conv) : 0;
        if (!speed_ok(al, speed) || !speed_ok(al, up)) {
            break;
        }
        if (have_en) {
            set_speed(al, speed, 3, OA_OBS_SPEED_PGRMV);
            o->vel_east_mps = oa_nmea_dec_q32(v->east_mps, &conv);
            o->vel_north_mps = oa_nmea_dec_q32(v->north_mps, &conv);
            o->have |= OA_OBS_HAVE_VEL_EN;
        }
        if (v->up_mps.present) {
            o->vel_up_mps = up;
            o->have |= OA_OBS_HAVE_VEL_UP;
        }
        *flags |= conv;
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
    return (to + SECONDS_PER_DAY - from) % SECONDS_PER_DAY;
}

/* Is `second` (its first sentence at `tick`) time moving on from `from_second` (at
 * `from_tick`)? Forward by at most the sample clock's seconds since (rounded up) plus the
 * slack; under half a day, so a step back is never read as almost a day ahead. */
static bool step_plausible(const oa_align_t *al, uint32_t from_second, uint32_t from_tick, uint32_t second,
                           uint32_t tick)
{
    uint32_t ahead = ahead_s(from_second, second);
    if (ahead == 0u || ahead > SECONDS_PER_DAY / 2u) {
        return false;
    }
    uint32_t ticks = tick >= from_tick ? tick - from_tick : 0u;
    uint64_t elapsed_s = (uint64_t)(ticks / al->sample_rate_hz) + (ticks % al->sample_rate_hz != 0u ? 1u : 0u);
    return (uint64_t)ahead <= elapsed_s + al->utc_slack_s;
}

/* Hold a timed sentence the time line cannot take: counted, and remembered as the candidate
 * a next second may confirm. Its untimed followers are dropped with it (held). */
static int hold(oa_align_t *al, uint32_t second, uint32_t tick)
{
    count(ahead_s(al->last_second, second) > SECONDS_PER_DAY / 2u ? &al->counters.time_backwards
                                                                  : &al->counters.time_jumps);
    if (!al->have_refused || second != al->refused_second) {
        count(&al->counters.epochs_time_refused);
    }
    al->have_refused = true;
    al->refused_second = second;
    if (!al->have_cand || second != al->cand_second) {
        al->have_cand = true;
        al->cand_second = second;
        al->cand_tick = tick;
    }
    al->held = true;
    return OA_ERR_RANGE;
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
    bool resync = false;
    if (al->have_last) {
        if (!step_plausible(al, al->last_second, al->last_tick, second, tick)) {
            /* one bad time must cost one epoch, not the drive: a step the sample clock did not
             * see is taken only when the next second moves on from it */
            if (!al->have_cand || second == al->cand_second ||
                !step_plausible(al, al->cand_second, al->cand_tick, second, tick)) {
                return hold(al, second, tick);
            }
            count(&al->counters.time_resyncs);
            resync = true;
        }
        /* forward through midnight when the second number fell (a confirmed step back is not) */
        if (second < al->last_second && ahead_s(al->last_second, second) <= SECONDS_PER_DAY / 2u) {
            count(&al->counters.midnights);
        }
    }
    al->have_cand = false;
    al->held = false;
    int result = close_epoch(al, closed);
    if (resync) {
        al->have_ref = false; /* the acceleration test's time base moved with the time line */
        al->have_alt = false;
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
