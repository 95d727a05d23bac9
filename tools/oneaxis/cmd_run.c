/*
 * cmd_run.c - `oneaxis run`: the firmware core live on a Linux board (hal/linux).
 *
 *   timerfd at OA_SAMPLE_RATE_HZ -> read the IIO channel -> oa_app_isr_adc
 *   UART bytes                   -> oa_app_isr_uart_rx
 *   PPS rising edges (libgpiod)  -> oa_app_isr_pps
 *   oa_app_poll in the loop; serial output to stdout or --nmea-out, CAN frames to --can,
 *   the status LED to --led, a raw record of the inputs to --record (docs/log-format.md).
 *
 * One thread, one poll(2) over every descriptor, so the order in which the core sees bytes
 * and samples is the order the kernel delivered them, as the board's interrupts would.
 * Nothing the core already accepted is lost when an interface goes away: the HAL counts and
 * retries, and the summary on exit says how much.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "lib_args.h"
#include "lib_init_error.h"
#include "oa_checksum.h"
#include "oa_config.h"
#include "oa_sentence.h"
#include "oa_linux_can.h"
#include "oa_linux_gpio.h"
#include "oa_linux_iio.h"
#include "oa_linux_pty.h"
#include "oa_linux_timer.h"
#include "oa_linux_uart.h"
#include "lib_notify.h"
#include "lib_recorder.h"

#include "oa_app.h"
#include "oa_record.h"

int oa_cmd_run(int argc, char **argv);

static const char run_usage[] =
    "usage: oneaxis run --uart DEV --adc IIO_PATH [OPTIONS]   (oneaxis run --help: one line per option)\n";

/* run's options, one line each in --help (and the --opt=value check in main.c) */
const oa_opt_t oa_opts_run[] = {
    {"--uart", "DEV", "GPS receiver's serial port (raw 8N1; required)", NULL},
    {"--baud", "N", "its rate (default 4800)", NULL},
    {"--adc", "IIO_PATH", "the accelerometer channel, e.g. /sys/bus/iio/devices/iio:device0/in_voltage0_raw", NULL},
    {"--vehicle", "car|ultralight|thesis", "the vehicle filter for a car (default) or an ultralight, or the thesis' window LS", NULL},
    {"--can", "IFACE", "send the CAN frames on this SocketCAN interface (absent/down: counted, retried)", NULL},
    {"--pps", "CHIP:LINE", "GPS PPS as a GPIO input (rising edges, kernel-timestamped)", NULL},
    {"--led", "CHIP:LINE", "status LED as a GPIO output: solid = GPS-aided, blinking = coasting", NULL},
    {"--gps-pty", "PATH", "a pty for gpsd: every receiver line, and the corrected solution as $INRMC/$INVTG", NULL},
    {"--record", "FILE", "raw record of every input (replayable); an old FILE is renamed aside", NULL},
    {"--record-max-mb", "MB", "rotate the record before it exceeds MB megabytes (1e6 bytes; 0.001 ..)", NULL},
    {"--record-rotate-s", "S", "rotate the record every S seconds (1 ..)", NULL},
    {"--nmea-out", "FILE", "the core's serial output (default and '-': standard output)", NULL},
    {"--seconds", "S", "stop after S seconds (default: run until SIGINT/SIGTERM)", NULL},
    {"--dead-reckon", NULL, "while GPS is out, the dead-reckoned position as $INGGA/$INGST on the output", NULL},
    {"--help", NULL, "this help", NULL},
    {NULL, NULL, NULL, NULL},
};

static volatile sig_atomic_t run_stop;
static volatile sig_atomic_t run_hup;

static void run_on_signal(int sig)
{
    (void)sig;
    run_stop = 1;
}

/* SIGHUP: logrotate has moved the record; the loop reopens it (the process goes on). */
static void run_on_hup(int sig)
{
    (void)sig;
    run_hup = 1;
}

typedef struct {
    const char *uart_path;
    uint32_t baud;
    const char *adc_path;
    const char *can_ifname;
    const char *pps_spec;
    const char *led_spec;
    const char *record_path;
    double record_max_mb;    /* --record-max-mb: 0 = no size rotation */
    double record_rotate_s;  /* --record-rotate-s: 0 = no age rotation */
    const char *nmea_out_path;
    const char *gps_pty_path; /* --gps-pty: the symlink gpsd opens */
    double seconds;
    int dead_reckon;
    oa_vehicle_t vehicle;   /* --vehicle: the estimator profile (default car) */
} run_opts_t;

/* Everything the loop owns, so the HAL callbacks reach it through one ctx. */
typedef struct {
    oa_linux_uart_t uart;
    oa_linux_iio_t iio;
    oa_linux_timer_t timer;
    oa_linux_can_t can;
    oa_linux_gpio_t pps;
    oa_linux_gpio_t led;
    int have_can, have_pps, have_led;
    FILE *out;
    int recording;
    oa_recorder_t recorder;
    uint32_t samples;      /* ADC samples handed to the core (its clock) */
    uint32_t adc_failures; /* timer ticks with no usable conversion (see iio counters) */
    uint32_t pps_edges;
    uint32_t serial_bytes;
    uint32_t can_frames;
    uint32_t record_failures; /* records that could not be encoded (never expected) */
    uint32_t record_n, record_u;  /* N and U records written */
    /* the bytes since the last LF, for the record: a clean line becomes an N record, anything
     * else (CR CR LF, NUL, 8-bit, no CR, longer than a U record) U records of exactly those bytes */
    uint8_t pend[OA_RECORD_UART_MAX];
    size_t pend_len;
    int pend_spilled; /* part of this line already went out (a U record, to the pty) */
    /* --gps-pty: the receiver's bytes and $INRMC/$INVTG for gpsd */
    int have_gpspty;
    oa_linux_pty_t gpspty;
    oa_sentence_t nav_enc;
    char nav_buf[4 * OA_SENTENCE_BUF_SIZE]; /* ours, waiting for the receiver's line to end */
    size_t nav_len;
    uint32_t rmc_date;     /* ddmmyy of the receiver's last valid RMC; UINT32_MAX none yet */
    uint32_t nav_sentences, nav_coasting, nav_dropped;
    uint32_t nav_last_s;   /* UTC second of the last $INRMC; UINT32_MAX none yet */
    oa_app_t *app;
    oa_record_t rec;
} run_ctx_t;

static int parse_opts(int argc, char **argv, run_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->baud = 4800;
    o->vehicle = OA_VEHICLE_CAR;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            oa_args_help(stdout, "oneaxis run --uart DEV --adc IIO_PATH [OPTIONS]", oa_opts_run);
            return 1;
        }
        if (strcmp(a, "--dead-reckon") == 0) {
            o->dead_reckon = 1;
            continue;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "oneaxis run: %s needs a value (or is unknown)\n%s", a, run_usage);
            return -1;
        }
        const char *v = argv[++i];
        if (strcmp(a, "--uart") == 0) {
            o->uart_path = v;
        } else if (strcmp(a, "--vehicle") == 0) {
            if (strcmp(v, "car") == 0) {
                o->vehicle = OA_VEHICLE_CAR;
            } else if (strcmp(v, "ultralight") == 0) {
                o->vehicle = OA_VEHICLE_ULTRALIGHT;
            } else if (strcmp(v, "thesis") == 0) {
                o->vehicle = OA_VEHICLE_THESIS;
            } else {
                fprintf(stderr, "oneaxis run: --vehicle %s: car, ultralight or thesis\n%s", v, run_usage);
                return -1;
            }
        } else if (strcmp(a, "--baud") == 0) {
            char *end = NULL;
            unsigned long b = strtoul(v, &end, 10);
            if (*end != '\0' || oa_linux_uart_speed((uint32_t)b) == 0) {
                fprintf(stderr, "oneaxis run: --baud %s is not a standard rate (1200..921600)\n", v);
                return -1;
            }
            o->baud = (uint32_t)b;
        } else if (strcmp(a, "--adc") == 0) {
            o->adc_path = v;
        } else if (strcmp(a, "--can") == 0) {
            o->can_ifname = v;
        } else if (strcmp(a, "--pps") == 0) {
            o->pps_spec = v;
        } else if (strcmp(a, "--led") == 0) {
            o->led_spec = v;
        } else if (strcmp(a, "--record") == 0) {
            o->record_path = v;
        } else if (strcmp(a, "--record-max-mb") == 0 || strcmp(a, "--record-rotate-s") == 0) {
            int mb = strcmp(a, "--record-max-mb") == 0;
            char *end = NULL;
            double x = strtod(v, &end);
            double lo = mb ? 0.001 : 1.0;
            if (*end != '\0' || !(x >= lo) || x > 1e6) {
                fprintf(stderr, "oneaxis run: %s %s must be a number from %g to 1e6\n", a, v, lo);
                return -1;
            }
            *(mb ? &o->record_max_mb : &o->record_rotate_s) = x;
        } else if (strcmp(a, "--gps-pty") == 0) {
            o->gps_pty_path = v;
        } else if (strcmp(a, "--nmea-out") == 0) {
            o->nmea_out_path = v;
        } else if (strcmp(a, "--seconds") == 0) {
            char *end = NULL;
            o->seconds = strtod(v, &end);
            if (*end != '\0' || !(o->seconds > 0.0)) {
                fprintf(stderr, "oneaxis run: --seconds %s must be a positive number\n", v);
                return -1;
            }
        } else {
            fprintf(stderr, "oneaxis run: unknown option %s\n%s", a, run_usage);
            return -1;
        }
    }
    if (o->uart_path == NULL || o->adc_path == NULL) {
        fprintf(stderr, "oneaxis run: --uart and --adc are required\n%s", run_usage);
        return -1;
    }
    if (o->record_path != NULL && strcmp(o->record_path, "-") == 0) {
        fprintf(stderr, "oneaxis run: --record -: the record is renamed aside, rotated and reopened, so it must be "
                "a file (the serial output is --nmea-out, standard output by default)\n");
        return -1;
    }
    if (o->record_path == NULL && (o->record_max_mb > 0.0 || o->record_rotate_s > 0.0)) {
        fprintf(stderr, "oneaxis run: --record-max-mb and --record-rotate-s rotate --record FILE, which is not given\n");
        return -1;
    }
    return 0;
}

static __attribute__((unused)) double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* ---- HAL callbacks the core calls ---- */
static void run_serial_write(void *vctx, const uint8_t *data, size_t len)
{
    run_ctx_t *c = vctx;
    c->serial_bytes += (uint32_t)len;
    fwrite(data, 1, len, c->out);
    fflush(c->out);
}

static void run_gps_write(void *vctx, const uint8_t *data, size_t len)
{
    run_ctx_t *c = vctx;
    oa_linux_uart_write(&c->uart, data, len);
}

static int run_can_send(void *vctx, const oa_can_frame_t *frame)
{
    run_ctx_t *c = vctx;
    c->can_frames++;
    return oa_linux_can_send(&c->can, frame);
}

static void run_set_led(void *vctx, int on)
{
    run_ctx_t *c = vctx;
    oa_linux_gpio_set(&c->led, on);
}

/* ---- the raw record: inputs exactly as received ---- */
static void record_write(run_ctx_t *c, const char *buf, size_t len)
{
    oa_recorder_add(&c->recorder, buf, len, mono_s());
}

/* The first lines of every record file: the header, and that it is a live record stamped at
 * the samples taken so far (so rotated files follow each other in time), which lets the
 * replay count a last line cut by the power going off instead of refusing the file. */
static size_t record_preamble(void *vctx, char *buf, size_t cap, uint64_t first_t_us)
{
    run_ctx_t *c = vctx;
    size_t hlen = 0;
    if (oa_record_header(&c->rec, buf, cap, &hlen) != OA_OK) {
        return 0;
    }
    uint64_t t_us = (uint64_t)c->samples * c->rec.sample_period_us;
    int n = snprintf(buf + hlen, cap - hlen, "%llu M source oneaxis-run\n",
                     (unsigned long long)(first_t_us < t_us ? first_t_us : t_us));
    return n > 0 && (size_t)n < cap - hlen ? hlen + (size_t)n : hlen;
}

static void record_adc(run_ctx_t *c, uint32_t index, uint16_t code)
{
    char buf[OA_RECORD_LINE_MAX];
    size_t len = 0;
    if (!c->recording) {
        return;
    }
    if (oa_record_adc(&c->rec, index, code, buf, sizeof buf, &len) == OA_OK) {
        record_write(c, buf, len);
    } else {
        c->record_failures++;
    }
}

/* A PPS edge, stamped with the samples taken before it (as the core's raw record does). */
static void record_pps(run_ctx_t *c)
{
    char buf[OA_RECORD_LINE_MAX];
    size_t len = 0;
    if (!c->recording) {
        return;
    }
    if (oa_record_pps(&c->rec, c->samples, buf, sizeof buf, &len) == OA_OK) {
        record_write(c, buf, len);
    } else {
        c->record_failures++;
    }
}

/* The bytes pending since the last LF as one U record, stamped with the samples taken so far:
 * the core got them before the next sample, and the replay feeds them before its A record. */
static void record_uart(run_ctx_t *c)
{
    char buf[OA_RECORD_UART_LINE_MAX];
    size_t len = 0;
    if (c->pend_len == 0 || !c->recording) {
        return;
    }
    if (oa_record_uart(&c->rec, c->samples, c->pend, c->pend_len, buf, sizeof buf, &len) == OA_OK) {
        record_write(c, buf, len);
        c->record_u++;
    } else {
        c->record_failures++;
    }
}

/* A line that replays as an N record gives the core these very bytes: printable text of
 * 1..OA_NMEA_LINE_MAX characters, then exactly CR LF (the replay adds CR LF to an N line). */
static int record_line_is_clean(const uint8_t *b, size_t n)
{
    if (n < 3 || n - 2 > OA_NMEA_LINE_MAX || b[n - 2] != '\r' || b[n - 1] != '\n') {
        return 0;
    }
    for (size_t i = 0; i + 2 < n; i++) {
        if (b[i] < 0x20u || b[i] > 0x7eu) {
            return 0;
        }
    }
    return 1;
}

/* The receiver's date (ddmmyy) from a clean RMC line with a valid checksum, for $INRMC. */
static void note_rmc_date(run_ctx_t *c, const uint8_t *b, size_t n)
{
    if (n < 12 || b[0] != '$' || memcmp(b + 3, "RMC,", 4) != 0) {
        return;
    }
    const uint8_t *star = memchr(b, '*', n);
    if (star == NULL || (size_t)(star - b) + 3u > n) {
        return;
    }
    char hex[3] = {(char)star[1], (char)star[2], '\0'};
    char *end = NULL;
    unsigned long given = strtoul(hex, &end, 16);
    if (*end != '\0' || given != oa_checksum_nmea((const char *)b + 1, (size_t)(star - b) - 1u)) {
        return;
    }
    /* field 9 (from 0 at "$..RMC") is ddmmyy */
    const uint8_t *f = b;
    for (int k = 0; k < 9 && f != NULL; k++) {
        f = memchr(f, ',', (size_t)(star - f));
        f = f != NULL ? f + 1 : NULL;
    }
    if (f == NULL || star - f < 6) {
        return;
    }
    uint32_t date = 0;
    for (int i = 0; i < 6; i++) {
        if (f[i] < '0' || f[i] > '9') {
            return;
        }
        date = date * 10u + (uint32_t)(f[i] - '0');
    }
    if (f[6] == ',' || f + 6 == star) {
        c->rmc_date = date;
    }
}

static void gps_pty_flush_nav(run_ctx_t *c);

/* The pending bytes are complete (a line up to its LF, or 256 bytes without one): into the
 * record, then to the gpsd pty, in the order received. */
static void chunk_out(run_ctx_t *c, int line_end)
{
    char buf[OA_RECORD_LINE_MAX];
    size_t out = 0;
    int clean = line_end && !c->pend_spilled && record_line_is_clean(c->pend, c->pend_len);
    if (c->recording) {
        if (clean &&
            oa_record_nmea(&c->rec, c->samples, (const char *)c->pend, c->pend_len - 2u, buf, sizeof buf, &out) ==
                OA_OK) {
            record_write(c, buf, out);
            c->record_n++;
        } else {
            record_uart(c);
        }
    }
    if (c->have_gpspty) {
        oa_linux_pty_write(&c->gpspty, c->pend, c->pend_len);
        if (clean) {
            note_rmc_date(c, c->pend, c->pend_len - 2u);
        }
    }
    c->pend_len = 0;
    c->pend_spilled = !line_end;
    if (line_end && c->have_gpspty) {
        gps_pty_flush_nav(c); /* our sentences go between the receiver's lines, never inside one */
    }
}

/* Every received byte goes into the record and to the gpsd pty, in order; the record stamps
 * it as the core stamps lines: with the number of samples taken before the LF that ends it. */
static void rx_byte(run_ctx_t *c, uint8_t byte)
{
    if (!c->recording && !c->have_gpspty) {
        return;
    }
    c->pend[c->pend_len++] = byte;
    if (byte == '\n') {
        chunk_out(c, 1);
    } else if (c->pend_len == sizeof c->pend) {
        chunk_out(c, 0); /* a long run of bytes without LF: out in pieces, nothing held back */
    }
}

/* ---- gpsd beside oneaxis: the corrected solution as $INRMC / $INVTG once a second ---- */
static void gps_pty_flush_nav(run_ctx_t *c)
{
    if (c->nav_len > 0 && !c->pend_spilled) {
        oa_linux_pty_write(&c->gpspty, (const uint8_t *)c->nav_buf, c->nav_len);
        c->nav_len = 0;
    }
}

static void run_on_solution(void *vctx, const oa_solution_t *sol, const struct oa_gps_obs *gps)
{
    run_ctx_t *c = vctx;
    (void)gps;
    if (c->app == NULL || sol->tick == 0u) {
        return;
    }
    /* Once a second: at the first sample of each new UTC second, so gpsd sees times that only
     * go forward (the core's clock can step back a few tenths when an epoch re-anchors it; a
     * step back of more than 10 s, or midnight, is a new time line). Without UTC: every 10th. */
    if (sol->utc_ms < 86400000u) {
        uint32_t sec = sol->utc_ms / 1000u;
        uint32_t last = c->nav_last_s;
        int newer = last == UINT32_MAX || sec > last || sec + 10u < last;
        if (!newer) {
            return;
        }
        c->nav_last_s = sec;
    } else if ((sol->tick - 1u) % OA_SAMPLE_RATE_HZ != 0u) {
        return;
    }
    oa_sentence_nav_t nav;
    memset(&nav, 0, sizeof nav);
    nav.utc_ms = sol->utc_ms;
    nav.date_ddmmyy = c->rmc_date;
#if OA_WITH_DR
    nav.have_pos = c->app->dr.have_fix;
    nav.lat_ndeg = c->app->dr.lat_ndeg;
    nav.lon_ndeg = c->app->dr.lon_ndeg;
    nav.have_course = c->app->dr.have_course;
    nav.course_deg = c->app->dr.course_deg;
#endif
    nav.speed_mps = sol->speed_mps;
    nav.mode = (sol->status & OA_STATUS_GPS_VALID) != 0u ? 'A' : sol->epochs > 0u ? 'E' : 'N';
    char buf[OA_SENTENCE_BUF_SIZE];
    size_t n = oa_sentence_encode_rmc(&c->nav_enc, &nav, buf, sizeof buf);
    size_t m = 0;
    if (n > 0 && n + c->nav_len <= sizeof c->nav_buf) {
        memcpy(c->nav_buf + c->nav_len, buf, n);
        c->nav_len += n;
        m++;
    }
    n = oa_sentence_encode_vtg(&c->nav_enc, &nav, buf, sizeof buf);
    if (n > 0 && n + c->nav_len <= sizeof c->nav_buf) {
        memcpy(c->nav_buf + c->nav_len, buf, n);
        c->nav_len += n;
        m++;
    }
    c->nav_sentences += (uint32_t)m;
    c->nav_coasting += nav.mode == 'E' ? (uint32_t)m : 0u;
    if (m < 2) {
        c->nav_dropped += 2u - (uint32_t)m; /* a receiver line without LF for over two seconds */
    }
    gps_pty_flush_nav(c);
}

static int open_all(run_ctx_t *c, const run_opts_t *o)
{
    char err[512];
    oa_linux_uart_config_t ucfg;
    oa_linux_uart_default_config(&ucfg);
    ucfg.baud = o->baud;
    if (oa_linux_uart_open(&c->uart, o->uart_path, &ucfg, err, sizeof err) != OA_OK) {
        fprintf(stderr, "oneaxis run: %s\n", err);
        return -1;
    }
    oa_linux_iio_config_t icfg;
    oa_linux_iio_default_config(&icfg);
    if (oa_linux_iio_open(&c->iio, o->adc_path, &icfg, err, sizeof err) != OA_OK) {
        fprintf(stderr, "oneaxis run: %s\n", err);
        return -1;
    }
    oa_linux_timer_config_t tcfg;
    oa_linux_timer_default_config(&tcfg);
    if (oa_linux_timer_open(&c->timer, &tcfg, err, sizeof err) != OA_OK) {
        fprintf(stderr, "oneaxis run: %s\n", err);
        return -1;
    }
    if (o->can_ifname != NULL) {
        oa_err_t rc = oa_linux_can_open(&c->can, o->can_ifname, err, sizeof err);
        if (rc == OA_ERR_INVAL) {
            fprintf(stderr, "oneaxis run: %s\n", err);
            return -1;
        }
        if (rc != OA_OK) {
            /* Not fatal: the core runs and counts, frames flow once the interface exists. */
            fprintf(stderr, "oneaxis: %s; running without it, retrying\n", err);
        }
        c->have_can = 1;
    }
    oa_linux_gpio_config_t gcfg;
    oa_linux_gpio_default_config(&gcfg);
    if (o->pps_spec != NULL) {
        gcfg.consumer = "oneaxis-pps";
        if (oa_linux_gpio_open_pps(&c->pps, o->pps_spec, &gcfg, err, sizeof err) != OA_OK) {
            fprintf(stderr, "oneaxis run: %s\n", err);
            return -1;
        }
        c->have_pps = 1;
    }
    if (o->led_spec != NULL) {
        gcfg.consumer = "oneaxis-led";
        if (oa_linux_gpio_open_led(&c->led, o->led_spec, &gcfg, err, sizeof err) != OA_OK) {
            fprintf(stderr, "oneaxis run: %s\n", err);
            return -1;
        }
        c->have_led = 1;
    }
    if (o->gps_pty_path != NULL) {
        if (oa_linux_pty_open(&c->gpspty, o->gps_pty_path, err, sizeof err) != OA_OK) {
            fprintf(stderr, "oneaxis run: %s\n", err);
            return -1;
        }
        c->have_gpspty = 1;
        c->rmc_date = UINT32_MAX;
        c->nav_last_s = UINT32_MAX;
        oa_sentence_config_t scfg;
        oa_sentence_default_config(&scfg);
        (void)oa_sentence_init(&c->nav_enc, &scfg);
    }
    c->out = stdout;
    if (o->nmea_out_path != NULL && (c->out = oa_open(o->nmea_out_path, "w")) == NULL) {
        fprintf(stderr, "oneaxis run: cannot write --nmea-out %s (%s)\n", o->nmea_out_path, strerror(errno));
        return -1;
    }
    if (o->record_path != NULL) {
        oa_record_config_t rcfg;
        oa_record_default_config(&rcfg);
        oa_record_init(&c->rec, &rcfg);
        oa_recorder_config_t fcfg = {
            .path = o->record_path,
            .max_bytes = (uint64_t)(o->record_max_mb * 1e6),
            .rotate_s = o->record_rotate_s,
            .preamble = record_preamble,
            .preamble_ctx = c,
        };
        if (oa_recorder_open(&c->recorder, &fcfg, mono_s(), err, sizeof err) != 0) {
            fprintf(stderr, "oneaxis run: %s\n", err);
            return -1;
        }
        c->recording = 1;
        if ((fcfg.max_bytes > 0 || fcfg.rotate_s > 0.0) && !c->recorder.regular) {
            fprintf(stderr, "oneaxis run: --record %s is not a regular file: it is not rotated\n", o->record_path);
        }
    }
    return 0;
}

/* The bytes after the last LF (the core got them too) into the record and the pty, and the
 * record flushed, synced and closed: before the summary, so it counts them. Idempotent. */
static void run_finish_streams(run_ctx_t *c)
{
    if (c->pend_len > 0) {
        chunk_out(c, 0);
    }
    if (c->recording && c->recorder.fd >= 0) {
        oa_recorder_close(&c->recorder, mono_s());
    }
}

static void close_all(run_ctx_t *c)
{
    oa_linux_uart_close(&c->uart);
    oa_linux_iio_close(&c->iio);
    oa_linux_timer_close(&c->timer);
    if (c->have_can) {
        oa_linux_can_close(&c->can);
    }
    if (c->have_pps) {
        oa_linux_gpio_close(&c->pps);
    }
    if (c->have_led) {
        oa_linux_gpio_close(&c->led);
    }
    if (c->out != NULL && c->out != stdout) {
        fclose(c->out);
    }
    run_finish_streams(c);
    if (c->have_gpspty) {
        oa_linux_pty_close(&c->gpspty);
    }
}

/* The summary on stderr: one line per interface, key=value, what scripts and the VM test read. */
static void print_summary(const run_ctx_t *c, double wall_s)
{
    fprintf(stderr, "run: wall_s=%.1f samples=%u missed_ticks=%llu adc_failures=%u serial_bytes=%u\n", wall_s,
            c->samples, (unsigned long long)c->timer.missed, c->adc_failures, c->serial_bytes);
    fprintf(stderr, "run: adc path=%s reads=%u read_failures=%u rejected=%u scale_nv=%lld\n", c->iio.path,
            c->iio.count.reads, c->iio.count.read_failures, c->iio.count.rejected, (long long)c->iio.scale_nv);
    fprintf(stderr, "run: uart path=%s rx_bytes=%u tx_bytes=%u tx_failures=%u vanished=%u reopens=%u\n",
            c->uart.path[0] ? c->uart.path : "-", c->uart.count.rx_bytes, c->uart.count.tx_bytes,
            c->uart.count.tx_failures, c->uart.count.vanished, c->uart.count.reopens);
    if (c->have_can) {
        fprintf(stderr,
                "run: can ifname=%s frames=%u sent=%u enobufs_backoffs=%u failures=%u error_frames=%u bus_off=%u "
                "down_events=%u reopens=%u\n",
                c->can.ifname, c->can_frames, c->can.count.sent, c->can.count.enobufs_backoffs,
                c->can.count.failures, c->can.count.error_frames, c->can.count.bus_off, c->can.count.down_events,
                c->can.count.reopens);
    }
    if (c->have_pps) {
        fprintf(stderr, "run: pps line=%s edges=%u other_events=%u read_failures=%u\n", c->pps.spec, c->pps_edges,
                c->pps.count.other_events, c->pps.count.read_failures);
    }
    if (c->have_led) {
        fprintf(stderr, "run: led line=%s state=%d set_failures=%u\n", c->led.spec, c->led.led_state,
                c->led.count.set_failures);
    }
    if (c->have_gpspty) {
        const oa_linux_pty_counters_t *g = &c->gpspty.count;
        fprintf(stderr,
                "run: gps_pty link=%s slave=%s tx_bytes=%u sentences=%u coasting=%u dropped_bytes=%u overflows=%u "
                "rx_bytes=%u write_failures=%u nav_dropped=%u\n",
                c->gpspty.link, c->gpspty.slave_name, g->tx_bytes, c->nav_sentences, c->nav_coasting,
                g->dropped_bytes, g->overflows, g->rx_bytes, g->write_failures, c->nav_dropped);
    }
    if (c->recording) {
        const oa_recorder_counters_t *r = &c->recorder.count;
        fprintf(stderr,
                "run: record failures=%u path=%s files=%u rotations=%u reopens=%u hups=%u kept=%u records=%u n=%u u=%u "
                "bytes=%llu dropped=%u write_failures=%u syncs=%u sync_failures=%u sync_max_ms=%u\n",
                c->record_failures + r->dropped, c->recorder.cfg.path, r->files, r->rotations, r->reopens, r->hups,
                r->kept, r->records, c->record_n, c->record_u, (unsigned long long)r->bytes, r->dropped,
                r->write_failures, r->syncs, r->sync_failures, r->sync_max_ms);
    }
}

/* Drain the core: poll until it reports no more work, bounded so a stuck core cannot hang
 * the loop (the next tick polls again). */
static void run_poll_core(oa_app_t *app)
{
    for (int i = 0; i < 256 && oa_app_poll(app) != 0; i++) {
    }
}

static int run_loop(run_ctx_t *c, const run_opts_t *o)
{
    oa_app_config_t cfg;
    oa_app_default_config(&cfg);
    cfg.hal.ctx = c;
    cfg.hal.serial_write = run_serial_write;
    cfg.hal.gps_write = run_gps_write;
    cfg.hal.can_send = c->have_can ? run_can_send : NULL;
    cfg.hal.set_led = c->have_led ? run_set_led : NULL;
    cfg.dr_output = o->dead_reckon ? OA_DR_OUTPUT_NMEA : OA_DR_OUTPUT_OFF;
    if (c->have_gpspty) {
        cfg.hal.on_solution = run_on_solution;
        if (!o->dead_reckon) {
            cfg.dr_output = OA_DR_OUTPUT_SILENT; /* the reckoner runs for $INRMC, the serial output stays as it was */
        }
    }
    oa_app_vehicle_config(&cfg, o->vehicle);
    oa_app_t *app = calloc(1, sizeof *app);
    oa_init_error_t why = {0};
#if OA_WITH_INIT_DETAIL
    const oa_err_t init_err = app == NULL ? OA_ERR_INVAL : oa_app_init_detail(app, &cfg, &why);
#else
    const oa_err_t init_err = app == NULL ? OA_ERR_INVAL : oa_app_init(app, &cfg);
#endif
    if (init_err != OA_OK) {
        char detail[160];
        fprintf(stderr, "oneaxis run: configuration refused: %s\n", oa_init_error_text(&why, detail, sizeof detail));
        free(app);
        return 1;
    }
    c->app = app;
    oa_app_start(app);
    /* Under systemd (Type=notify): READY=1 after the first pass, WATCHDOG=1 while sampling. */
    oa_notify_t notify;
    oa_notify_init(&notify);
    char status[384];
    snprintf(status, sizeof status, "running: uart %s, adc %s", o->uart_path, o->adc_path);
    double start = mono_s();
    while (!run_stop && (o->seconds <= 0.0 || mono_s() - start < o->seconds)) {
        if (run_hup) {
            run_hup = 0;
            if (c->recording) {
                oa_recorder_reopen(&c->recorder, mono_s());
            }
        }
        if (c->recording) {
            oa_recorder_tick(&c->recorder, mono_s()); /* written every 100 ms, on disk every 0.8 s */
        }
        struct pollfd pfd[5];
        int n = 0;
        pfd[n++] = (struct pollfd){.fd = oa_linux_timer_fd(&c->timer), .events = POLLIN, .revents = 0};
        int uart_slot = -1, pps_slot = -1, can_slot = -1, pty_slot = -1;
        if (oa_linux_uart_fd(&c->uart) >= 0) {
            uart_slot = n;
            pfd[n++] = (struct pollfd){.fd = oa_linux_uart_fd(&c->uart), .events = POLLIN, .revents = 0};
        }
        if (c->have_pps) {
            pps_slot = n;
            pfd[n++] = (struct pollfd){.fd = oa_linux_gpio_fd(&c->pps), .events = POLLIN, .revents = 0};
        }
        if (c->have_can && oa_linux_can_fd(&c->can) >= 0) {
            can_slot = n;
            pfd[n++] = (struct pollfd){.fd = oa_linux_can_fd(&c->can), .events = POLLIN, .revents = 0};
        }
        if (c->have_gpspty) {
            pty_slot = n;
            pfd[n++] = (struct pollfd){.fd = oa_linux_pty_fd(&c->gpspty), .events = POLLIN, .revents = 0};
        }
        /* 100 ms at most, so a vanished UART is retried even when nothing else happens. */
        int ready = poll(pfd, (nfds_t)n, 100);
        if (ready < 0) {
            continue; /* EINTR: the signal handler set run_stop */
        }
        if (uart_slot < 0 || pfd[uart_slot].revents != 0) {
            uint8_t buf[256];
            int got = oa_linux_uart_read(&c->uart, buf, sizeof buf);
            for (int i = 0; i < got; i++) {
                oa_app_isr_uart_rx(app, buf[i]);
                rx_byte(c, buf[i]);
            }
            /* Bytes before the next sample: the core's timing rule (oa_app.h). */
            run_poll_core(app);
        }
        if (pps_slot >= 0 && pfd[pps_slot].revents != 0) {
            uint64_t ts_ns = 0;
            while (oa_linux_gpio_read_edge(&c->pps, &ts_ns) == 1) {
                c->pps_edges++;
                record_pps(c);
                oa_app_isr_pps(app);
            }
        }
        if (pty_slot >= 0 && pfd[pty_slot].revents != 0) {
            oa_linux_pty_drain(&c->gpspty); /* gpsd's probes: not for the core's receiver */
        }
        if (can_slot >= 0 && pfd[can_slot].revents != 0) {
            oa_linux_can_poll(&c->can);
        }
        if (pfd[0].revents & POLLIN) {
            uint64_t ticks = oa_linux_timer_read(&c->timer);
            if (ticks > 0) {
                uint16_t code = 0;
                if (oa_linux_iio_read(&c->iio, &code) == OA_OK) {
                    oa_app_isr_adc(app, code, c->samples);
                    record_adc(c, c->samples, code);
                    c->samples++;
                } else {
                    c->adc_failures++;
                }
            }
        }
        run_poll_core(app);
        oa_notify_loop(&notify, mono_s(), (uint64_t)c->samples + c->adc_failures, status);
    }
    oa_notify_stopping(&notify);
    /* The open GPS epoch is closed and applied, as at the end of a replay. */
    oa_app_flush(app);
    run_poll_core(app);
    const oa_app_counters_t *k = oa_app_counters(app);
    fprintf(stderr,
            "run: core samples=%u epochs=%u pps_marks=%u uart_overruns=%u adc_overruns=%u lines_rejected=%u "
            "sentences_rejected=%u can_send_failures=%u\n",
            k->samples, k->epochs, k->pps_marks, k->uart_overruns, k->adc_overruns, k->lines_rejected,
            k->sentences_rejected, k->can_send_failures);
    run_finish_streams(c);
    print_summary(c, mono_s() - start);
    if (notify.active) {
        fprintf(stderr, "run: notify ready=%d watchdog_interval_ms=%llu watchdogs=%u failures=%u\n", notify.ready,
                (unsigned long long)(notify.interval_us / 1000u), notify.watchdogs, notify.failures);
    }
    int rc = 0;
    if (k->samples == 0 && c->iio.count.rejected + c->iio.count.read_failures > 0) {
        /* exit 0 only when the job was done: not when the ADC gave nothing the core could use */
        fprintf(stderr, "oneaxis run: %s: no accelerometer sample accepted (%u values rejected: not an integer "
                "or outside the ADC's 0..%u; %u reads failed)\n", c->iio.path, c->iio.count.rejected,
                (unsigned)c->iio.cfg.code_max, c->iio.count.read_failures);
        rc = 1;
    }
    c->app = NULL;
    free(app);
    return rc;
}

int oa_cmd_run(int argc, char **argv)
{
    run_opts_t o;
    int p = parse_opts(argc, argv, &o);
    if (p != 0) {
        return p > 0 ? 0 : 2;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = run_on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sa.sa_handler = run_on_hup;
    sigaction(SIGHUP, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
    static run_ctx_t c;
    memset(&c, 0, sizeof c);
    int rc = 1;
    if (open_all(&c, &o) == 0) {
        rc = run_loop(&c, &o);
    }
    close_all(&c);
    return rc;
}
