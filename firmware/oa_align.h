/*
 * oa_align.h - GPS epochs from parsed sentences: what one UTC second of NMEA said, and the
 * sample tick at which its velocity was valid.
 *
 * An epoch opens with the first time-carrying sentence (GGA, RMC) of a new UTC second and
 * collects every sentence until the next one opens (or a PPS mark, oa_align_pps, or with
 * close_on_velocity its PGRMV, closes it);
 * untimed sentences (VTG, GSA, PGRMV, PGRME) join the open epoch. Closing hands out one
 * oa_gps_obs_t. The speed comes from PGRMV sqrt(E^2+N^2) if the epoch had one, else RMC,
 * else VTG. receive_tick is the tick stamped on the epoch's first sentence (docs/timing.md:
 * the number of samples processed before its LF); obs_tick = receive_tick - latency, the
 * sample at which the velocity was true. No integration and no INS history here: the nav's
 * delay buffer looks obs_tick up.
 * UTC is ms of day and rolls over at midnight: a second ahead of the last one (on the 24 h
 * clock, through midnight if its number is smaller; the epoch count keeps rising) by no more
 * than the sample clock says has passed since that one's first sentence, plus utc_slack_s,
 * is time moving on. Anything else (a step back, or a jump ahead the sample clock did not
 * see) is held, not taken: counted (time_backwards, time_jumps, epochs_time_refused) with the
 * untimed sentences that follow it (after_time_refused), and the last good second stays the
 * time line. A second that moves on from the held one instead of from the last good one
 * confirms the step (time_resyncs) and becomes the time line: a lone glitch costs no good
 * epoch, a real step (receiver reset, corrected clock, a day rolled over twice) costs one.
 *
 * Speed plausibility (issue 14): an RMC, VTG or PGRMV speed above speed_max_mps (PGRMV: its
 * horizontal speed; then none of its vector is used) is not used (speed_over_max; the epoch
 * takes the next source, or has no speed); an epoch with a valid fix whose speed differs from the last one
 * taken by more than accel_max_mps2 times the UTC time between them has its speed refused
 * (accel_over_max), unless the epoch refused just before agrees with it (within the same
 * limit): two epochs agreeing say the speed really is there (accel_resyncs), so a bad
 * reference costs one epoch, not the drive. An epoch whose every speed was refused has
 * OA_OBS_SPEED_REFUSED and no OA_OBS_HAVE_SPEED.
 */
#ifndef OA_ALIGN_H
#define OA_ALIGN_H

#include <stdbool.h>
#include <stdint.h>

#include "oa_config.h"
#include "oa_err.h"
#include "oa_fix.h"
#include "oa_nmea.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Receiver velocity latency, ms (thesis 4.1 reads 2 s off its plot). */
#ifndef OA_GPS_LATENCY_MS
#define OA_GPS_LATENCY_MS 2000
#endif

/* GPS plausibility (oa_align, issue 14). A UTC second more than this many seconds ahead of
 * the time the sample clock says has passed since the last epoch (or any step back) is held,
 * not taken, until the next second confirms it: one bad time costs one epoch, a real step
 * (receiver reset, a corrected clock) costs one epoch too. 2 s: the 1 Hz receiver's own
 * step plus a second of jitter in when its lines arrive. */
#ifndef OA_GPS_UTC_SLACK_S
#define OA_GPS_UTC_SLACK_S 2
#endif

/* GPS plausibility (oa_align): the largest horizontal (and PGRMV vertical) speed taken, mm/s,
 * and the largest speed change per second between two epochs taken, mm/s^2. 100 m/s is
 * 360 km/h, above any car or ultralight this board is for (an ultralight's never-exceed
 * speed is near 60 m/s); 15 m/s^2 is 1.5 g, above a car's emergency stop (~10 m/s^2) and
 * an ultralight's horizontal manoeuvres, below a 20 m/s multipath spike in one second. */
#ifndef OA_GPS_SPEED_MAX_MMPS
#define OA_GPS_SPEED_MAX_MMPS 100000
#endif
#ifndef OA_GPS_ACCEL_MAX_MMPS2
#define OA_GPS_ACCEL_MAX_MMPS2 15000
#endif

/* Bits of oa_gps_obs_t.have. */
enum {
    OA_OBS_HAVE_SPEED = 1u << 0,  /* speed_mps */
    OA_OBS_HAVE_VEL_UP = 1u << 1, /* vel_up_mps (PGRMV) */
    OA_OBS_HAVE_COURSE = 1u << 2, /* course_deg */
    OA_OBS_HAVE_POS = 1u << 3,    /* lat_ndeg, lon_ndeg */
    OA_OBS_HAVE_ALT = 1u << 4,    /* alt_m */
    OA_OBS_HAVE_FIX = 1u << 5,    /* a GGA quality or RMC status was seen (fix_valid means something) */
    OA_OBS_SPEED_PGRMV = 1u << 6, /* speed_mps came from PGRMV */
    OA_OBS_SPEED_RMC = 1u << 7,   /* speed_mps came from RMC (neither bit: from VTG) */
    OA_OBS_HAVE_VEL_EN = 1u << 8, /* vel_east_mps, vel_north_mps (PGRMV) */
    OA_OBS_SPEED_REFUSED = 1u << 9 /* the epoch had a speed, refused for speed_max or accel_max: none left */
};

/* One GPS epoch's observation (the app and the nav use this name). */
typedef struct oa_gps_obs {
    uint32_t utc_ms;        /* UTC ms of day of the fix */
    uint32_t receive_tick;  /* sample index when the epoch's first sentence completed */
    uint32_t obs_tick;      /* receive_tick - latency (in ticks, rounded), the time the velocity is valid; 0 floor */
    oa_q32_t speed_mps;     /* horizontal speed: PGRMV sqrt(E^2+N^2), else RMC, else VTG */
    oa_q32_t vel_up_mps;    /* PGRMV up, if present */
    oa_q32_t vel_east_mps, vel_north_mps; /* PGRMV east and north, if present (a course without RMC/VTG) */
    oa_q32_t course_deg;    /* RMC/VTG course, if present */
    int64_t lat_ndeg, lon_ndeg; /* nano-degrees, north/east positive (GGA, else RMC) */
    oa_q32_t alt_m;         /* GGA altitude above MSL */
    uint8_t fix_valid;      /* GGA quality > 0 and/or RMC status A (no sentence saying invalid) */
    uint8_t satellites;     /* GGA satellites in use (0 if absent; 99 at most) */
    uint16_t have;          /* OA_OBS_HAVE_* / OA_OBS_SPEED_* */
    uint32_t epoch;         /* epochs closed before this one: monotonic, across midnight */
    uint32_t flags;         /* OA_FIX_* raised while converting this epoch's numbers */
} oa_gps_obs_t;

/* Timing of the alignment. */
typedef struct {
    uint32_t latency_ms;     /* receiver velocity latency (default OA_GPS_LATENCY_MS) */
    uint32_t sample_rate_hz; /* ticks per second (default OA_SAMPLE_RATE_HZ), 1..1000 */
    uint8_t close_on_velocity; /* 1: a PGRMV with a horizontal velocity closes its epoch at once
                              * (the last sentence of the cycle oa_garmin sets up: GGA, PGRMV), a
                              * second sooner than the next second's first sentence (default 0) */
    uint32_t utc_slack_s;    /* a UTC second ahead of the last one by more than the sample clock's
                              * seconds since it plus this is a jump: held until a second epoch
                              * confirms it (default OA_GPS_UTC_SLACK_S), 1..3600 */
    oa_q32_t speed_max_mps;  /* speeds above this are refused (default OA_GPS_SPEED_MAX_MMPS),
                              * 1..1000 m/s */
    oa_q32_t accel_max_mps2; /* a speed change between epochs above this per second is refused
                              * (default OA_GPS_ACCEL_MAX_MMPS2), 1..1000 m/s^2 */
} oa_align_config_t;

/* Counters since init. */
typedef struct {
    uint32_t epochs;         /* epochs closed */
    uint32_t sentences;      /* sentences merged into an epoch */
    uint32_t time_backwards; /* timed sentences older than the time line: held, not taken */
    uint32_t orphans;        /* untimed sentences with no epoch open (start-up, after PPS): ignored */
    uint32_t late_after_pps; /* timed sentences of a second a PPS had already closed: ignored */
    uint32_t midnights;      /* UTC day rollovers */
    uint32_t pps;            /* PPS marks */
    uint32_t late_after_close; /* sentences of a second its PGRMV had already closed (close_on_velocity): ignored */
    uint32_t time_jumps;     /* timed sentences further ahead than the sample clock allows: held, not taken */
    uint32_t epochs_time_refused; /* UTC seconds held and not taken (time_backwards, time_jumps; one per second) */
    uint32_t after_time_refused; /* untimed sentences after a held timed one: ignored with it */
    uint32_t time_resyncs;   /* steps back or jumps ahead a second epoch confirmed: that time line taken */
    uint32_t speed_over_max; /* RMC, VTG, PGRMV speeds above speed_max_mps: not used */
    uint32_t accel_over_max; /* epochs whose speed change from the last one taken passed accel_max_mps2: speed not used */
    uint32_t accel_resyncs;  /* ... taken after all: the epoch refused just before agreed with it */
    uint32_t fix_not_gnss;   /* GGA quality 6..9, RMC 'A' with mode E/M/N/S/V: refused as a fix */
} oa_align_counters_t;

/* An epoch's speed and time, for the acceleration limit (private). */
typedef struct {
    oa_q32_t speed_mps;
    uint32_t utc_ms;
    bool valid;
} oa_align_speed_t;

/* The aligner: caller-owned, filled by oa_align_init. Fields are private. */
typedef struct {
    uint32_t latency_ticks;
    uint32_t sample_rate_hz;
    uint32_t utc_slack_s;
    oa_q32_t speed_max_mps;
    oa_q32_t accel_max_mps2;
    bool close_on_velocity;
    bool closed_by_velocity; /* the last epoch was closed by its PGRMV */
    bool open;
    bool have_last;          /* a second has been seen (last_second valid) */
    uint32_t last_second;    /* UTC second of day of the open / last closed epoch: the time line */
    uint32_t last_tick;      /* tick of last_second's first sentence */
    bool held;               /* the last timed sentence was held: its untimed followers are too */
    bool have_cand;          /* a held second that a next one may confirm (counted once) */
    uint32_t cand_second, cand_tick;
    bool speed_refused;      /* a speed of the open epoch was above speed_max_mps */
    oa_align_speed_t ref;    /* the last epoch speed taken */
    oa_align_speed_t alt;    /* the epoch refused for its acceleration just before */
    uint8_t speed_rank;      /* 0 none, 1 VTG, 2 RMC, 3 PGRMV */
    bool gga_said_invalid, rmc_said_invalid, any_said_valid;
    oa_gps_obs_t cur;
    oa_align_counters_t counters;
} oa_align_t;

/* Defaults: OA_GPS_LATENCY_MS, OA_SAMPLE_RATE_HZ, OA_GPS_UTC_SLACK_S, OA_GPS_SPEED_MAX_MMPS,
 * OA_GPS_ACCEL_MAX_MMPS2. */
void oa_align_default_config(oa_align_config_t *cfg);

/* Check cfg and reset. OA_ERR_INVAL: rate outside 1..1000, latency above 60 s, utc_slack_s
 * outside 1..3600, speed_max_mps outside 1..1000 m/s or accel_max_mps2 outside 1..1000 m/s^2. */
oa_err_t oa_align_init(oa_align_t *align, const oa_align_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* The checks of oa_align_init on cfg alone, naming the first field refused in why (oa_err.h). */
oa_err_t oa_align_check_config(const oa_align_config_t *cfg, oa_init_error_t *why);
#endif

/* Add one parsed sentence completed at tick (the sample count: never decreasing). Returns 1 when it closed the previous epoch
 * (written to *closed), 0 when merged or ignored-and-counted, OA_ERR_RANGE when its time
 * was held (a step back or a jump ahead, counted), OA_ERR_EMPTY for an untimed sentence with
 * no epoch open. */
int oa_align_sentence(oa_align_t *align, const oa_nmea_sentence_t *s, uint32_t tick, oa_gps_obs_t *closed);

/* A PPS edge at tick: close the open epoch now. Returns 1 with *closed, 0 if none was open. */
int oa_align_pps(oa_align_t *align, uint32_t tick, oa_gps_obs_t *closed);

/* Close the open epoch without a successor (end of a log). Returns 1 with *closed, else 0. */
int oa_align_flush(oa_align_t *align, oa_gps_obs_t *closed);

/* Use a new latency (ticks) for the epochs closed from now on (oa_latency's estimate). */
void oa_align_set_latency_ticks(oa_align_t *align, uint32_t latency_ticks);

/* The counters. */
const oa_align_counters_t *oa_align_counters(const oa_align_t *align);

#endif /* OA_ALIGN_H */
