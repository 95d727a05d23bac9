/*
 * oa_align.c - sentences to GPS epochs.
 */
#include "oa_align.h"

#include <string.h>

#define SECONDS_PER_DAY 86400u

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
}

oa_err_t oa_align_init(oa_align_t *align, const oa_align_config_t *cfg)
{
    if (align == NULL || cfg == NULL || cfg->sample_rate_hz < 1u || cfg->sample_rate_hz > 1000u ||
        cfg->latency_ms > 60000u) {
        return OA_ERR_INVAL;
    }
    memset(align, 0, sizeof *align);
    /* ms * Hz / 1000 rounded to nearest tick; at most 60 000 * 1000, fits uint32 */
    align->latency_ticks = (cfg->latency_ms * cfg->sample_rate_hz + 500u) / 1000u;
    align->close_on_velocity = cfg->close_on_velocity != 0u;
    return OA_OK;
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
            set_speed(al, oa_nmea_knots_to_mps_q32(r->speed_kn, flags), 2, OA_OBS_SPEED_RMC);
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
        if (v->speed_kn.present) {
            set_speed(al, oa_nmea_knots_to_mps_q32(v->speed_kn, flags), 1, 0);
        } else if (v->speed_kmh.present) {
            set_speed(al, oa_nmea_kmh_to_mps_q32(v->speed_kmh, flags), 1, 0);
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
            set_speed(al, oa_nmea_pgrmv_speed_q32(v, flags), 3, OA_OBS_SPEED_PGRMV);
            o->vel_east_mps = oa_nmea_dec_q32(v->east_mps, flags);
            o->vel_north_mps = oa_nmea_dec_q32(v->north_mps, flags);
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

int oa_align_sentence(oa_align_t *al, const oa_nmea_sentence_t *s, uint32_t tick, oa_gps_obs_t *closed)
{
    uint32_t utc_ms = 0;
    if (!sentence_time(s, &utc_ms)) {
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
        if (!al->open) {
            count(al->closed_by_velocity ? &al->counters.late_after_close : &al->counters.late_after_pps);
            return 0;
        }
        merge(al, s);
        return 0;
    }
    if (al->have_last) {
        /* the step forward on the 24 h clock: under half a day is time moving on (through
         * midnight when the second number fell), more is a step back */
        uint32_t ahead = (second + SECONDS_PER_DAY - al->last_second) % SECONDS_PER_DAY;
        if (ahead > SECONDS_PER_DAY / 2u) {
            count(&al->counters.time_backwards);
            return OA_ERR_RANGE;
        }
        if (second < al->last_second) {
            count(&al->counters.midnights);
        }
    }
    int result = close_epoch(al, closed);
    al->closed_by_velocity = false;
    open_epoch(al, utc_ms, tick);
    al->last_second = second;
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
