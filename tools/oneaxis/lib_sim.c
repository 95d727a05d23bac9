/*
 * lib_sim.c - drive scenarios after the thesis (thesis-notes.md, docs/thesis-reproduction.md)
 * and the sensor models that turn their truth into ADC codes and NMEA lines.
 *
 * Truth is integrated at 1 kHz from a target acceleration smoothed by a first-order lag
 * (a car cannot change its acceleration at once); the accelerometer is sampled
 * instantaneously at 10 Hz with no anti-alias filter (like the thesis' DAQCard), so engine
 * vibration aliases into the band, as it does on the real board.
 */
#include "lib_sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "lib_log.h"
#include "oa_checksum.h"

#define SIM_G 9.80665
#define SIM_PI 3.14159265358979323846
#define SIM_RATE_HZ 10
#define SIM_SUBSTEPS 100 /* truth steps per sample: 1 kHz */
#define SIM_LATENCY_MAX_S 60.0 /* the longest receiver latency a log can say (M gps_latency_ms 0..60000) */
#define SIM_FIXES_IN_FLIGHT 64 /* fixes made but not yet received: one a second for the latency, and spare */

const char *const oa_sim_scenarios[] = {"car-level", "car-tilt", "car-highway", "car-hilly", "ultralight", NULL};

/* ---- PRNG: xoshiro256** seeded by splitmix64 (no libc rand: same stream everywhere) ---- */
typedef oa_sim_rng_t sim_rng_t;

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

uint64_t oa_sim_rng_next(oa_sim_rng_t *r)
{
    uint64_t result = rotl(r->s[1] * 5u, 7) * 9u;
    uint64_t t = r->s[1] << 17;
    r->s[2] ^= r->s[0];
    r->s[3] ^= r->s[1];
    r->s[1] ^= r->s[2];
    r->s[0] ^= r->s[3];
    r->s[2] ^= t;
    r->s[3] = rotl(r->s[3], 45);
    return result;
}

void oa_sim_rng_seed(oa_sim_rng_t *r, uint64_t seed)
{
    for (int i = 0; i < 4; i++) {
        r->s[i] = splitmix64(&seed);
    }
    r->have_spare = 0;
}

/* uniform in (0, 1) */
static double rng_uniform(sim_rng_t *r)
{
    return ((double)(oa_sim_rng_next(r) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double oa_sim_rng_gauss(oa_sim_rng_t *r)
{
    if (r->have_spare) {
        r->have_spare = 0;
        return r->spare;
    }
    double u1 = rng_uniform(r), u2 = rng_uniform(r);
    double m = sqrt(-2.0 * log(u1));
    r->spare = m * sin(2.0 * SIM_PI * u2);
    r->have_spare = 1;
    return m * cos(2.0 * SIM_PI * u2);
}

/* ---- scenarios ---- */
typedef struct {
    double from_s, to_s, accel_mps2;
} accel_seg_t;

typedef struct {
    const char *name;
    double seconds;
    double v0_mps;
    const accel_seg_t *segs;
    int nsegs;
    double periodic_amp_mps2; /* beyond the last segment: a gentle sine, period 60 s */
    double lat_deg, lon_deg, alt_m, course_deg;
    int airborne;
} scenario_t;

/* Stationary in neutral, N->D at 12 s, then a town drive (thesis 4.4: 86 s). */
static const accel_seg_t car_segs[] = {
    {14, 24, 1.2}, {40, 46, 0.8}, {62, 72, -0.9}, {78, 84, 0.5},
};
/* Highway: away from rest after the gear change, speed changes of a few m/s. */
static const accel_seg_t highway_segs[] = {
    {14, 34, 1.25}, {60, 70, 0.3}, {110, 120, -0.4}, {150, 158, 0.5},
    {200, 210, -0.3}, {250, 260, 0.4}, {320, 330, -0.5}, {370, 385, -1.0},
};

static const scenario_t scenarios[] = {
    {"car-level", 86, 0, car_segs, 4, 0.3, 22.996667, 120.218333, 40, 63.0, 0},
    {"car-tilt", 86, 0, car_segs, 4, 0.3, 22.996667, 120.218333, 40, 63.0, 0},
    {"car-highway", 400, 0, highway_segs, 8, 0.3, 22.996667, 120.218333, 40, 63.0, 0},
    {"car-hilly", 400, 0, highway_segs, 8, 0.3, 22.996667, 120.218333, 40, 63.0, 0},
    {"ultralight", 120, 22, NULL, 0, 0, 23.095000, 120.207000, 300, 270.0, 1},
};

static const scenario_t *find_scenario(const char *name)
{
    for (size_t i = 0; i < sizeof scenarios / sizeof scenarios[0]; i++) {
        if (strcmp(scenarios[i].name, name) == 0) {
            return &scenarios[i];
        }
    }
    return NULL;
}

static double target_accel(const scenario_t *sc, double t)
{
    if (sc->nsegs == 0) {
        return 0.0;
    }
    for (int i = 0; i < sc->nsegs; i++) {
        if (t >= sc->segs[i].from_s && t < sc->segs[i].to_s) {
            return sc->segs[i].accel_mps2;
        }
    }
    if (t > sc->segs[sc->nsegs - 1].to_s + 10.0) {
        return sc->periodic_amp_mps2 * sin(2.0 * SIM_PI * (t - sc->segs[sc->nsegs - 1].to_s - 10.0) / 60.0);
    }
    return 0.0;
}

/* Electrical bias plus tilt, m/s^2 (measured = true * cos(tilt) + g sin(tilt) + bias). */
static double sensor_bias(const scenario_t *sc, const oa_sim_options_t *opt, double t)
{
    if (strcmp(sc->name, "ultralight") == 0) {
        /* Table 4.4: slope about -0.008 m/s^3 around the flight's mean of -5.04 */
        return -5.04 - 0.008 * (t - opt->seconds / 2.0);
    }
    double engine = t < 12.0 ? -0.10 : -0.20; /* N->D at 12 s shifts the bias (thesis 4.4) */
    if (strcmp(sc->name, "car-tilt") == 0) {
        /* electrical part chosen so the total is Table 4.3's 2.74 with the 15 deg tilt */
        return t < 12.0 ? 0.10 : 0.20;
    }
    return engine;
}

static double tilt_rad(const scenario_t *sc, double t)
{
    if (strcmp(sc->name, "car-tilt") == 0) {
        return 15.0 * SIM_PI / 180.0;
    }
    if (strcmp(sc->name, "car-highway") == 0 && ((t >= 90 && t < 170) || (t >= 220 && t < 300))) {
        return 15.0 * SIM_PI / 180.0;
    }
    return 0.0;
}

/* Road grade, rad, positive uphill (car-hilly: rolling hills of 3 degrees, 90 s apart,
 * from 20 s on). The car climbs along the road: the sensor reads a + g sin(grade) and the
 * GPS sees v cos(grade) horizontally and v sin(grade) up. */
static double grade_rad(const scenario_t *sc, double t)
{
    if (strcmp(sc->name, "car-hilly") == 0 && t >= 20.0) {
        return 3.0 * SIM_PI / 180.0 * sin(2.0 * SIM_PI * (t - 20.0) / 90.0);
    }
    return 0.0;
}

/* Vibration seen by the sensor at time t, m/s^2: engine order plus broadband. */
static double vibration(const scenario_t *sc, sim_rng_t *rng, double t, double speed)
{
    if (sc->airborne) {
        /* two-stroke at ~5500 rpm through the airframe: 26.3 Hz aliases to 3.7 Hz */
        return 0.6 * sin(2.0 * SIM_PI * 26.3 * t) + 0.25 * oa_sim_rng_gauss(rng);
    }
    double engine_hz = t < 12.0 ? 25.0 : 28.0 + speed * 0.9;
    double amp = t < 12.0 ? 0.03 : 0.08;
    return amp * sin(2.0 * SIM_PI * engine_hz * t) + (t < 12.0 ? 0.02 : 0.06) * oa_sim_rng_gauss(rng);
}

int oa_sim_default_options(oa_sim_options_t *opt, const char *scenario)
{
    const scenario_t *sc = find_scenario(scenario);
    memset(opt, 0, sizeof *opt);
    if (sc == NULL) {
        return -1;
    }
    opt->scenario = sc->name;
    opt->seconds = sc->seconds;
    opt->seed = 1;
    opt->accel_noise_mps2 = 0.02;
    opt->gps_vel_noise_mps = 0.03;
    opt->gps_latency_s = 2.0;
    opt->asf_true = 3.92;
    opt->write_truth = 1;
    opt->gyro_noise_dps = 0.025;
    opt->bias_wander_mps2 = sc->airborne ? 0.15 : 0.10;
    opt->bias_wander_tau_s = sc->airborne ? 10.0 : 15.0;
    opt->start_utc_s = 3.0 * 3600.0 + 20.0 * 60.0; /* 03:20:00 UTC */
    return 0;
}

/* ---- NMEA ---- */
/* a sentence of s[k] ends in "*HH" from the base's one sentence finisher (oa_checksum.h);
 * OA_SIM_SENTENCE_MAX holds the longest with room to spare */
static void finish(char *sentence, size_t cap)
{
    (void)oa_checksum_finish(sentence, strlen(sentence), cap, false);
}

static void fmt_latlon(char *buf, size_t cap, double deg, int lon)
{
    double a = fabs(deg);
    int d = (int)a;
    double m = (a - d) * 60.0;
    if (m >= 59.99995) { /* rounding must not print 60.0000 minutes */
        d++;
        m = 0.0;
    }
    snprintf(buf, cap, lon ? "%03d%07.4f,%c" : "%02d%07.4f,%c", d, m, lon ? (deg < 0 ? 'W' : 'E') : (deg < 0 ? 'S' : 'N'));
}

typedef struct {
    double t, speed, dist, accel;
} truth_t;

static int in_outage(const oa_sim_options_t *opt, double t)
{
    t -= opt->skip_s; /* intervals are in log time */
    for (int i = 0; i < opt->n_outages; i++) {
        if (t >= opt->outages[i].from_s && t < opt->outages[i].to_s) {
            return 1;
        }
    }
    return 0;
}

/* The RMC date DDMMYY `days` after the simulated drive's first day, 14 May 2002 (Gregorian
 * leap years; the drive is at most two days long, the loop is bounded by that). */
static void sim_date_ddmmyy(char *out, size_t cap, long days)
{
    static const int month_days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    int d = 14, m = 5, y = 2002;
    for (long k = 0; k < days && k < 36600; k++) {
        int leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
        int len = month_days[m - 1] + (m == 2 && leap);
        if (++d > len) {
            d = 1;
            if (++m > 12) {
                m = 1;
                y++;
            }
        }
    }
    /* d 1..31, m 1..12, y % 100 0..99: six digits; unsigned and bounded so the compiler sees it */
    snprintf(out, cap, "%02u%02u%02u", (unsigned)d % 100u, (unsigned)m % 100u, (unsigned)(y % 100));
}

static int write_epoch(const scenario_t *sc, const oa_sim_options_t *opt, sim_rng_t *rng, FILE *out,
                       double fix_t, const truth_t *tr, double rx_t)
{
    if (rx_t < opt->skip_s) {
        /* before the log starts: the receiver's noise stream still advances, so a cut log
         * carries the same sentences as the whole one */
        for (int k = 0; k < 5; k++) {
            (void)oa_sim_rng_gauss(rng);
        }
        (void)oa_sim_rng_next(rng);
        return 0;
    }
    int valid = !in_outage(opt, rx_t);
    /* UTC of the fix: seconds of day, wrapped at midnight, and the date of its day (a
     * receiver never says 24:00:00; a day-long drive crosses midnight) */
    double utc = opt->start_utc_s + fix_t;
    double days = floor(utc / 86400.0);
    utc -= days * 86400.0;
    char date[8];
    sim_date_ddmmyy(date, sizeof date, (long)days);
    double course = sc->course_deg * SIM_PI / 180.0;
    double north_m = tr->dist * cos(course), east_m = tr->dist * sin(course);
    double latd = sc->lat_deg + north_m / 111132.0;
    double lond = sc->lon_deg + east_m / (111320.0 * cos(sc->lat_deg * SIM_PI / 180.0));
    double horiz = tr->speed * cos(grade_rad(sc, fix_t));
    double ve = horiz * sin(course) + opt->gps_vel_noise_mps * oa_sim_rng_gauss(rng);
    double vn = horiz * cos(course) + opt->gps_vel_noise_mps * oa_sim_rng_gauss(rng);
    double vu = tr->speed * sin(grade_rad(sc, fix_t)) + opt->gps_vel_noise_mps * 1.5 * oa_sim_rng_gauss(rng);
    double pos_noise_m = 2.0 * oa_sim_rng_gauss(rng);
    long fix_index = lround(fix_t);
    if (opt->gps_spike_every > 0 && fix_t >= 20.0 && fix_index % opt->gps_spike_every == 0) {
        /* a multipath velocity spike: the horizontal speed 20 m/s too high, course kept
         * (no extra random draws, so the rest of the log is the spike-free one) */
        double hs = sqrt(ve * ve + vn * vn);
        if (hs > 0.5) {
            ve *= (hs + 20.0) / hs;
            vn *= (hs + 20.0) / hs;
        } else {
            ve += 20.0 * sin(course);
            vn += 20.0 * cos(course);
        }
    }
    latd += pos_noise_m / 111132.0;
    double alt = sc->alt_m + 1.5 * oa_sim_rng_gauss(rng);
    oa_sim_fix_t fix = {utc, valid, latd, lond, alt, 0, ve, vn, vu, date};
    if (valid) {
        fix.sats = 7 + (int)(oa_sim_rng_next(rng) % 3u);
    }
    char s[3][OA_SIM_SENTENCE_MAX];
    int n = oa_sim_fix_sentences(&fix, s);
    uint64_t t_us = (uint64_t)llround((rx_t - opt->skip_s) * 1e6);
    char line[OA_LOG_LINE_MAX];
    int bad = 0;
    for (int k = 0; k < n; k++) {
        bad |= oa_log_put(out, line, oa_log_nmea(line, t_us + oa_sim_fix_offsets_us[k], s[k]), "oneaxis simulate");
    }
    return bad;
}

/* a Garmin GPS 25 sends GGA, RMC, then PGRMV, a few ms apart at 38400 baud */
const uint32_t oa_sim_fix_offsets_us[3] = {0u, 8000u, 14000u};

int oa_sim_fix_sentences(const oa_sim_fix_t *fix, char s[3][OA_SIM_SENTENCE_MAX])
{
    char lat[24], lon[24];
    const size_t cap = OA_SIM_SENTENCE_MAX;
    double utc = fix->utc_s;
    int hh = (int)(utc / 3600.0), mm = (int)(fmod(utc, 3600.0) / 60.0), ss = (int)fmod(utc, 60.0);
    double gspeed = sqrt(fix->ve_mps * fix->ve_mps + fix->vn_mps * fix->vn_mps);
    double gcourse = fmod(atan2(fix->ve_mps, fix->vn_mps) * 180.0 / SIM_PI + 360.0, 360.0);
    fmt_latlon(lat, sizeof lat, fix->lat_deg, 0);
    fmt_latlon(lon, sizeof lon, fix->lon_deg, 1);
    if (fix->valid) {
        snprintf(s[0], cap, "$GPGGA,%02d%02d%02d,%s,%s,1,%02d,1.1,%.1f,M,18.3,M,,", hh, mm, ss, lat, lon, fix->sats,
                 fix->alt_m);
    } else {
        snprintf(s[0], cap, "$GPGGA,%02d%02d%02d,,,,,0,00,,,M,,M,,", hh, mm, ss);
    }
    finish(s[0], cap);
    if (fix->valid) {
        snprintf(s[1], cap, "$GPRMC,%02d%02d%02d,A,%s,%s,%05.1f,%05.1f,%s,003.1,W", hh, mm, ss, lat, lon,
                 gspeed / 0.514444, gcourse, fix->date_ddmmyy);
    } else {
        snprintf(s[1], cap, "$GPRMC,%02d%02d%02d,V,,,,,,,%s,003.1,W", hh, mm, ss, fix->date_ddmmyy);
    }
    finish(s[1], cap);
    if (!fix->valid) {
        return 2;
    }
    snprintf(s[2], cap, "$PGRMV,%.1f,%.1f,%.1f", fix->ve_mps, fix->vn_mps, fix->vu_mps);
    finish(s[2], cap);
    return 3;
}

int oa_sim_write(const oa_sim_options_t *opt, FILE *out)
{
    const scenario_t *sc = find_scenario(opt->scenario);
    if (sc == NULL || opt->seconds <= 0.0 || !(opt->gps_latency_s >= 0.0 && opt->gps_latency_s <= SIM_LATENCY_MAX_S)) {
        return -1;
    }
    sim_rng_t rng, gps_rng, gyro_rng, bias_rng;
    oa_sim_rng_seed(&bias_rng, opt->seed ^ 0x3c6ef372fe94f82bull);
    double wander = 0.0;
    const double wander_sigma = opt->bias_wander_mps2, wander_tau_s = opt->bias_wander_tau_s > 0.0 ? opt->bias_wander_tau_s : 1.0;
    oa_sim_rng_seed(&rng, opt->seed);
    oa_sim_rng_seed(&gyro_rng, opt->seed ^ 0xbb67ae8584caa73bull); /* the A records do not depend on --gyro */
    oa_sim_rng_seed(&gps_rng, opt->seed ^ 0x6a09e667f3bcc908ull); /* GPS noise independent of sample count */
    const double dt = 1.0 / SIM_RATE_HZ, h = dt / SIM_SUBSTEPS;
    const uint32_t skip_n = (uint32_t)llround(opt->skip_s * SIM_RATE_HZ);
    const uint32_t nsamples = skip_n + (uint32_t)llround(opt->seconds * SIM_RATE_HZ);
    double d_skip = 0.0; /* truth distance at the log's start */
    const double tau_s = sc->airborne ? 2.0 : 0.6;

    /* every line through the one writer (lib_log, oa_record); a refused one is said on stderr
     * and fails the write */
    char line[OA_LOG_LINE_MAX];
    const char *who = "oneaxis simulate";
    int bad = 0;
    bad |= oa_log_put(out, line, oa_log_header(line, "simulated by oneaxis simulate (tools/oneaxis/lib_sim.c)"), who);
    bad |= oa_log_put(out, line, oa_log_meta(line, 0, "scenario %s", sc->name), who);
    bad |= oa_log_put(out, line, oa_log_meta(line, 0, "seed %llu", (unsigned long long)opt->seed), who);
    bad |= oa_log_put(out, line, oa_log_meta(line, 0, "seconds %g", opt->seconds), who);
    bad |= oa_log_put(out, line, oa_log_meta(line, 0, "skip_s %g", opt->skip_s), who);
    bad |= oa_log_put(out, line, oa_log_meta(line, 0, "sample_rate_hz %d", SIM_RATE_HZ), who);
    bad |= oa_log_put(out, line, oa_log_meta(line, 0, "gps_latency_ms %ld", lround(opt->gps_latency_s * 1000.0)), who);
    bad |= oa_log_put(out, line, oa_log_meta(line, 0, "accel adc_bits=12 vref_v=5 zero_g_v=2.5 asf=%.4f", opt->asf_true),
                      who);
    bad |= oa_log_put(out, line, oa_log_meta(line, 0, "bias_wander %.4f %.1f", opt->bias_wander_mps2,
                                             opt->bias_wander_tau_s), who);
    /* where the drive starts and its (constant) course: truth positions for oa_dr's check */
    bad |= oa_log_put(out, line, oa_log_meta(line, 0, "origin %.6f %.6f %.1f", sc->lat_deg, sc->lon_deg,
                                             sc->course_deg), who);
    for (int i = 0; i < opt->n_outages; i++) {
        bad |= oa_log_put(out, line, oa_log_meta(line, 0, "outage %llu %llu",
                                                 (unsigned long long)llround(opt->outages[i].from_s * 1e6),
                                                 (unsigned long long)llround(opt->outages[i].to_s * 1e6)), who);
    }

    double v = sc->v0_mps, d = 0.0, a = 0.0, gust = 0.0;
    /* the receiver's fixes, pending until their sentences are received latency later */
    int next_fix = 0;
    int pending = 0;
    truth_t fixes[SIM_FIXES_IN_FLIGHT];
    for (uint32_t i = 0; i < nsamples; i++) {
        double t = i * dt;
        /* a fix's sentences arrive latency after it, just before the sample of that time */
        while (pending > 0 && fixes[0].t + opt->gps_latency_s - 0.05 <= t) {
            bad |= write_epoch(sc, opt, &gps_rng, out, fixes[0].t, &fixes[0], fixes[0].t + opt->gps_latency_s - 0.05);
            memmove(fixes, fixes + 1, (size_t)(pending - 1) * sizeof fixes[0]);
            pending--;
        }
        if (next_fix == (int)i / SIM_RATE_HZ && i % SIM_RATE_HZ == 0 && pending < SIM_FIXES_IN_FLIGHT) {
            fixes[pending].t = t;
            fixes[pending].speed = v;
            fixes[pending].dist = d;
            fixes[pending].accel = a;
            pending++;
            next_fix++;
        }
        double tilt = tilt_rad(sc, t);
        /* vibration rectification: with the engine in gear the bias wanders (first-order
         * Gauss-Markov), which is what makes the thesis' window estimates scatter (Table 4.3
         * RMS 0.16-0.24) and its open-loop runs drift (4.4: 0.82 then 2.14 m/s) */
        if (t >= 12.0 || sc->airborne) {
            wander += -wander * dt / wander_tau_s + wander_sigma * sqrt(2.0 * dt / wander_tau_s) * oa_sim_rng_gauss(&bias_rng);
        }
        double electrical = sensor_bias(sc, opt, t) + wander;
        double bias = electrical + SIM_G * sin(tilt);
        double meas = a * cos(tilt) + SIM_G * sin(tilt) + SIM_G * sin(grade_rad(sc, t)) + electrical +
                      vibration(sc, &rng, t, v) + opt->accel_noise_mps2 * oa_sim_rng_gauss(&rng);
        double volts = meas / opt->asf_true + 2.5;
        double codef = floor(volts / 5.0 * 4096.0 + 0.5);
        unsigned code = codef < 0 ? 0u : codef > 4095 ? 4095u : (unsigned)codef;
        if (i == skip_n) {
            d_skip = d;
        }
        const int logged = i >= skip_n;
        const uint32_t li = i - (logged ? skip_n : 0u);
        uint64_t t_us = (uint64_t)li * (1000000u / SIM_RATE_HZ);
        if (opt->write_pps && logged && i % SIM_RATE_HZ == 0 && !in_outage(opt, t)) {
            /* the pulse of second t, just after the sentences of the fix 2 s before it and
             * just before the sample of t; a receiver without a fix sends none */
            bad |= oa_log_put(out, line, oa_log_pps(line, t_us), who);
        }
        if (opt->write_gyro) {
            /* the thesis' Andrew gyro, read before each sample: int16 big-endian pitch rate in
             * 0.01 deg/s, a status byte (0 = ok), an XOR check of the three bytes before it */
            /* the record before sample i holds the rate over the interval that ends at it,
             * so the pitch integrated through it is the pitch sample i is taken at */
            double pitch_step = tilt - tilt_rad(sc, t - dt) + grade_rad(sc, t) - grade_rad(sc, t - dt);
            double rate_dps = pitch_step * 180.0 / SIM_PI / dt + opt->gyro_bias_dps + opt->gyro_noise_dps * oa_sim_rng_gauss(&gyro_rng);
            long raw = lround(rate_dps * 100.0);
            raw = raw > 32767 ? 32767 : raw < -32768 ? -32768 : raw;
            unsigned u = (unsigned)(raw & 0xffff);
            const uint8_t rec[OA_RECORD_GYRO_BYTES] = {(uint8_t)(u >> 8), (uint8_t)(u & 0xffu), 0u,
                                                       (uint8_t)((u >> 8) ^ (u & 0xffu))};
            if (logged) {
                bad |= oa_log_put(out, line, oa_log_gyro(line, t_us, li, rec, OA_RECORD_HEX_UPPER), who);
            }
        }
        if (logged) {
            bad |= oa_log_put(out, line, oa_log_adc(line, t_us, li, code), who);
            if (opt->write_truth) {
                bad |= oa_log_put(out, line, oa_log_truth(line, t_us, v, d - d_skip, bias), who);
            }
        }
        /* truth to the next sample */
        for (int k = 0; k < SIM_SUBSTEPS; k++) {
            double tk = t + k * h;
            double target = target_accel(sc, tk);
            if (sc->airborne) {
                /* gusts: an Ornstein-Uhlenbeck acceleration, airspeed held by the pilot */
                gust += -gust / 3.0 * h + 0.25 * sqrt(2.0 / 3.0) * sqrt(h) * oa_sim_rng_gauss(&rng);
                target = gust - 0.05 * (v - sc->v0_mps);
            }
            a += (target - a) * (h / tau_s);
            if (v <= 0.0 && a < 0.0) {
                a = 0.0; /* a car at rest does not roll back */
            }
            d += v * h + 0.5 * a * h * h;
            v += a * h;
            if (v < 0.0) {
                v = 0.0;
            }
        }
    }
    return bad || ferror(out) ? -1 : 0;
}
