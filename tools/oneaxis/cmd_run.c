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
#include "lib_log.h"
#include "lib_opts.h"
#include "lib_replay.h"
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

static const char run_usage[] = "oneaxis run --uart DEV --adc IIO_PATH [OPTIONS]   (oneaxis run --help: one line per option)";

/* The receiver profiles (--receiver): what a board's receiver is like. The velocity sentences
 * are what the core's aligner takes, best first (firmware/oa_align.h: $PGRMV, else RMC, else
 * VTG); only a Garmin sends $PGRMV, so --close-on-velocity is a Garmin's alone, and only a
 * Garmin is sent the set-up ($PGRMO/$PGRMC1, drivers/oa_garmin) at start: another receiver
 * would take $PGRM sentences as noise at best. The latencies: the Garmin's is the thesis' and
 * the image's (OA_GPS_LATENCY_MS); the u-blox M8's 150 ms is what comma2k19's recording shows
 * (docs/log-format.md, import comma2k19); 400 ms is a consumer receiver's (docs/log-format.md). */
typedef struct {
    const char *name;
    uint32_t latency_ms;
    uint32_t baud;           /* its factory rate */
    int setup;               /* send the Garmin set-up sentences at start */
    const char *velocity;    /* the sentences that carry its velocity, in the aligner's order */
} run_receiver_t;

static const run_receiver_t run_receivers[] = {
    {"garmin", OA_GPS_LATENCY_MS, 4800, 1, "$PGRMV (east/north/up), else RMC, else VTG"},
    {"ublox", 150, 9600, 0, "RMC, else VTG (no $PGRMV)"},
    {"generic", 400, 4800, 0, "RMC, else VTG"},
};

/* run's own keys (the core's are below 100, lib_runopts.c) */
enum {
    K_CONFIG = 100, K_PRINT_CONFIG, K_UART, K_BAUD, K_RECEIVER, K_LATENCY_S, K_ADC, K_ADC_BITS, K_ADC_SCALE_MV,
    K_ADC_OFFSET_V, K_CAN, K_PPS, K_LED, K_GPS_PTY, K_RECORD, K_RECORD_MAX_MB, K_RECORD_ROTATE_S, K_NMEA_OUT,
    K_SECONDS, K_HELP, K_H, K_MAX
};

#define RC (OA_IN_RUN | OA_IN_CONFIG) /* run's, and a key of its --config file */
#define STR_(x) #x
#define STR(x) STR_(x)
/* run's options, then the core's (oa_core_opts, shared with replay and score) */
const oa_optdef_t oa_opts_run[] = {
    {"--config", OA_OPTK_TEXT, "FILE", "", 0, 0, 0, NULL, NULL,
     "key = value lines, the keys these long options without --; '#' comments; the command line overrides it",
     K_CONFIG, OA_IN_RUN, NULL},
    {"--print-config", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL,
     "print the configuration in force, each key with where it came from, as --config reads it; and exit",
     K_PRINT_CONFIG, OA_IN_RUN, NULL},
    {"--uart", OA_OPTK_TEXT, "DEV", "", 0, 0, 0, NULL, NULL, "GPS receiver's serial port (raw 8N1; required)", K_UART,
     RC, NULL},
    {"--baud", OA_OPTK_CUSTOM, "N", "", 0, 0, 0, NULL, "the receiver's: garmin 4800, ublox 9600, generic 4800",
     "its rate, a standard one 1200..921600", K_BAUD, RC, NULL},
    {"--receiver", OA_OPTK_CHOICE, "garmin|ublox|generic", "", 0, 0, 0, "garmin|ublox|generic", "garmin",
     "the receiver: its latency, velocity sentences, rate; only garmin is sent the set-up $PGRMO/$PGRMC1",
     K_RECEIVER, RC, NULL},
    {"--latency-s", OA_OPTK_NUMBER, "S", "s", 0, 4, 0, NULL,
     "the receiver's: garmin " STR(OA_GPS_LATENCY_MS) " ms (OA_GPS_LATENCY_MS), ublox 0.15, generic 0.4",
     "the receiver's velocity latency", K_LATENCY_S, RC, NULL},
    {"--adc", OA_OPTK_TEXT, "IIO_PATH", "", 0, 0, 0, NULL, NULL,
     "the accelerometer channel, e.g. /sys/bus/iio/devices/iio:device0/in_voltage0_raw (required)", K_ADC, RC, NULL},
    {"--adc-bits", OA_OPTK_NUMBER, "N", "bits", 8, 16, 0, NULL, "12, the image's (oa_accel)",
     "the ADC's resolution: values above 2^N-1 are rejected", K_ADC_BITS, RC, NULL},
    {"--adc-scale-mv", OA_OPTK_NUMBER, "MV", "mV per code", 0, 1000, 1, NULL,
     "the channel's in_voltageN_scale, else 5 V / 2^bits, the image's", "the ADC's scale", K_ADC_SCALE_MV, RC, NULL},
    {"--adc-offset-v", OA_OPTK_NUMBER, "V", "V", 0, 10, 0, NULL, "2.5 V, the image's (oa_accel)",
     "the accelerometer's output at 0 g", K_ADC_OFFSET_V, RC, NULL},
    {"--can", OA_OPTK_TEXT, "IFACE", "", 0, 0, 0, NULL, NULL,
     "send the CAN frames on this SocketCAN interface (absent/down: counted, retried)", K_CAN, RC, NULL},
    {"--pps", OA_OPTK_TEXT, "CHIP:LINE", "", 0, 0, 0, NULL, NULL, "GPS PPS as a GPIO input (rising edges, kernel-timestamped)",
     K_PPS, RC, NULL},
    {"--led", OA_OPTK_TEXT, "CHIP:LINE", "", 0, 0, 0, NULL, NULL,
     "status LED as a GPIO output: solid = GPS-aided, blinking = coasting", K_LED, RC, NULL},
    {"--gps-pty", OA_OPTK_TEXT, "PATH", "", 0, 0, 0, NULL, NULL,
     "a pty for gpsd: every receiver line, and the corrected solution as $INRMC/$INVTG", K_GPS_PTY, RC, NULL},
    {"--record", OA_OPTK_TEXT, "FILE", "", 0, 0, 0, NULL, NULL,
     "raw record of every input (replayable); an old FILE is renamed aside", K_RECORD, RC, NULL},
    {"--record-max-mb", OA_OPTK_NUMBER, "MB", "MB", 0.001, 1e6, 0, NULL, "no size rotation",
     "rotate the record before it exceeds MB megabytes (1e6 bytes)", K_RECORD_MAX_MB, RC, NULL},
    {"--record-rotate-s", OA_OPTK_NUMBER, "S", "s", 1, 1e6, 0, NULL, "no age rotation", "rotate the record every S seconds",
     K_RECORD_ROTATE_S, RC, NULL},
    {"--nmea-out", OA_OPTK_TEXT, "FILE", "", 0, 0, 0, NULL, NULL,
     "the core's serial output (default and '-': standard output)", K_NMEA_OUT, RC, NULL},
    {"--seconds", OA_OPTK_NUMBER, "S", "s", 0, 1e9, 1, NULL, "until SIGINT/SIGTERM", "stop after S seconds", K_SECONDS,
     RC, NULL},
    {NULL, OA_OPTK_FLAG, NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, oa_core_opts},
    {"--help", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "this help", K_HELP, OA_IN_RUN, NULL},
    {"-h", OA_OPTK_FLAG, NULL, "", 0, 0, 0, NULL, NULL, "this help", K_H, OA_IN_RUN | OA_IN_UNLISTED, NULL},
    {NULL, OA_OPTK_FLAG, NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, NULL},
};
#undef RC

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

/* Where each option's value came from (--print-config), by key. */
typedef struct {
    int set;
    oa_optsrc_t src;
    unsigned line;         /* its line in the --config file */
    char value[256];       /* as given */
} run_seen_t;

typedef struct {
    const char *uart_path;
    uint32_t baud;           /* 0: the receiver's */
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
    const run_receiver_t *receiver;
    double latency_s;        /* < 0: the receiver's */
    uint32_t latency_ms;     /* in force: --latency-s, else the receiver's */
    unsigned adc_bits;
    double adc_scale_mv;     /* 0: the channel's scale, else the image's 5 V / 2^bits */
    double adc_offset_v;     /* < 0: the image's (oa_accel) */
    oa_run_opts_t core;      /* the core's options, as replay takes them */
    const char *config_path;
    int print_config, help;
    run_seen_t seen[K_MAX];
    unsigned cfg_line;       /* the --config line being applied */
    char strings[K_MAX][256]; /* the values the options point into (a file's lines do not stay) */
} run_opts_t;

/* Everything the loop owns, so the HAL callbacks reach it through one ctx. */
typedef struct {
    oa_linux_uart_t uart;
    oa_linux_iio_t iio;
    uint32_t latency_ms;       /* the receiver's velocity latency the core is given */
    oa_accel_config_t accel;   /* the ADC and accelerometer as the options and the channel say */
    int accel_scale_from;      /* 0 the image's, 1 the channel's _scale, 2 --adc-scale-mv */
    uint32_t adc_over_max;     /* values above the ADC's 2^bits-1 (in iio's rejected) */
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

/* The first pass: only --config and --help (every option is checked, nothing applied). */
static int run_pass1(void *ctx, const oa_optdef_t *d, const char *v, double num, oa_optsrc_t src, char *err,
                     size_t errcap)
{
    run_opts_t *o = ctx;
    (void)num, (void)src, (void)err, (void)errcap;
    if (d->key == K_CONFIG) {
        o->config_path = v;
    } else if (d->key == K_HELP || d->key == K_H) {
        o->help = 1;
    }
    return 0;
}

/* A checked value from the --config file, then from the command line (which so overrides it). */
static int run_apply(void *ctx, const oa_optdef_t *d, const char *value, double num, oa_optsrc_t src, char *err,
                     size_t errcap)
{
    run_opts_t *o = ctx;
    if (d->key == K_CONFIG || d->key == K_HELP || d->key == K_H) {
        return 0; /* the first pass took them */
    }
    if (d->key <= 0 || d->key >= K_MAX || strlen(value) >= sizeof o->strings[0]) {
        snprintf(err, errcap, "a value over %zu characters", sizeof o->strings[0] - 1);
        return -1;
    }
    /* the value as kept: a file's line buffer is reused, and text options point at it */
    char *v = o->strings[d->key]; /* one slot per key: a later key never overwrites another's */
    snprintf(v, sizeof o->strings[0], "%s", value);
    run_seen_t *seen = &o->seen[d->key];
    seen->set = 1;
    seen->src = src;
    seen->line = src == OA_SRC_FILE ? o->cfg_line : 0u;
    snprintf(seen->value, sizeof seen->value, "%s", value);
    switch (d->key) {
    case K_PRINT_CONFIG:
        o->print_config = num != 0.0;
        return 0;
    case K_UART:
        o->uart_path = v;
        return 0;
    case K_BAUD: {
        char *end = NULL;
        unsigned long b = strtoul(v, &end, 10);
        if (v[0] < '0' || v[0] > '9' || *end != '\0' || b > 4000000ul || oa_linux_uart_speed((uint32_t)b) == 0) {
            snprintf(err, errcap, "not a standard rate (1200..921600)");
            return -1;
        }
        o->baud = (uint32_t)b;
        return 0;
    }
    case K_RECEIVER:
        for (size_t i = 0; i < sizeof run_receivers / sizeof run_receivers[0]; i++) {
            if (strcmp(v, run_receivers[i].name) == 0) {
                o->receiver = &run_receivers[i];
            }
        }
        return 0;
    case K_LATENCY_S:
        o->latency_s = num;
        return 0;
    case K_ADC:
        o->adc_path = v;
        return 0;
    case K_ADC_BITS:
        if (num != (double)(unsigned)num) {
            snprintf(err, errcap, "a whole number of bits 8..16");
            return -1;
        }
        o->adc_bits = (unsigned)num;
        return 0;
    case K_ADC_SCALE_MV:
        o->adc_scale_mv = num;
        return 0;
    case K_ADC_OFFSET_V:
        o->adc_offset_v = num;
        return 0;
    case K_CAN:
        o->can_ifname = v;
        return 0;
    case K_PPS:
        o->pps_spec = v;
        return 0;
    case K_LED:
        o->led_spec = v;
        return 0;
    case K_GPS_PTY:
        o->gps_pty_path = v;
        return 0;
    case K_RECORD:
        o->record_path = v;
        return 0;
    case K_RECORD_MAX_MB:
        o->record_max_mb = num;
        return 0;
    case K_RECORD_ROTATE_S:
        o->record_rotate_s = num;
        return 0;
    case K_NMEA_OUT:
        o->nmea_out_path = v;
        return 0;
    case K_SECONDS:
        o->seconds = num;
        return 0;
    default:
        return oa_run_apply_core(&o->core, d, v, num, err, errcap) < 0 ? -1 : 0;
    }
}

/* --print-config: one "key = value" line per option run takes, and where it came from; a key
 * not given is a comment with its default, so the output read back by --config is the same
 * configuration (an explicit default could differ: --window 3 selects the thesis' window LS). */
typedef struct {
    const run_opts_t *o;
    FILE *out;
} print_ctx_t;

static void print_key(void *vctx, const oa_optdef_t *d)
{
    print_ctx_t *p = vctx;
    const run_opts_t *o = p->o;
    if ((d->where & OA_IN_CONFIG) == 0u || d->name[1] != '-') {
        return;
    }
    const char *key = d->name + 2;
    char line[400], where[320];
    const run_seen_t *seen = d->key > 0 && d->key < K_MAX ? &o->seen[d->key] : NULL;
    if (seen != NULL && seen->set) {
        snprintf(line, sizeof line, "%s = %s", key, seen->value);
        if (seen->src == OA_SRC_FILE) {
            snprintf(where, sizeof where, "file %s:%u", o->config_path, seen->line);
        } else {
            snprintf(where, sizeof where, "command line");
        }
    } else {
        /* what is in force without it */
        char val[64] = "";
        if (d->key == K_RECEIVER) {
            snprintf(val, sizeof val, "%s", o->receiver->name);
        } else if (d->key == K_LATENCY_S) {
            snprintf(val, sizeof val, "%g", (double)o->receiver->latency_ms / 1000.0);
        } else if (d->key == K_BAUD) {
            snprintf(val, sizeof val, "%u", (unsigned)o->receiver->baud);
        } else if (d->key == K_ADC_BITS) {
            snprintf(val, sizeof val, "%u", o->adc_bits);
        }
        if (d->kind == OA_OPTK_FLAG) {
            snprintf(val, sizeof val, "no");
        }
        snprintf(line, sizeof line, "# %s = %s", key, val);
        if (d->key == K_LATENCY_S || d->key == K_BAUD) {
            snprintf(where, sizeof where, "default: receiver %s", o->receiver->name);
        } else if (d->key == K_UART || d->key == K_ADC) {
            snprintf(where, sizeof where, "not set (required)");
        } else if (d->dflt != NULL) {
            snprintf(where, sizeof where, "default: %s", d->dflt);
        } else {
            snprintf(where, sizeof where, d->kind == OA_OPTK_FLAG || d->kind == OA_OPTK_CHOICE ? "default" : "not set");
        }
    }
    fprintf(p->out, "%-44s # %s\n", line, where);
}

static void print_config(const run_opts_t *o, FILE *out)
{
    fprintf(out, "# oneaxis run: the configuration in force (oneaxis run --config FILE reads this back).\n"
                 "# key = value; a commented key was not given and has the default shown. Receiver %s: velocity "
                 "from %s;\n# Garmin set-up ($PGRMO/$PGRMC1) %s.\n",
            o->receiver->name, o->receiver->velocity, o->receiver->setup ? "sent at start" : "not sent");
    print_ctx_t p = {o, out};
    oa_opts_each(oa_opts_run, OA_IN_RUN, print_key, &p);
}

/* 0: run; 1: done (--help, --print-config), exit 0; -1: refused (the message is out), exit 2;
 * -2: the --config file cannot be read, exit 1. */
static int parse_opts(int argc, char **argv, run_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->receiver = &run_receivers[0];
    o->latency_s = -1.0;
    o->adc_bits = 12;
    o->adc_offset_v = -1.0;
    oa_run_default_opts(&o->core);
    const char *operands[4];
    size_t n_operands = 0;
    if (oa_opts_parse("run", run_usage, oa_opts_run, OA_IN_RUN, argc, argv, run_pass1, o, operands, 4,
                      &n_operands) != 0) {
        return -1;
    }
    if (o->help) {
        oa_opts_help(stdout, "oneaxis run --uart DEV --adc IIO_PATH [OPTIONS]   (or with --config FILE)", oa_opts_run,
                     OA_IN_RUN);
        return 1;
    }
    if (n_operands > 0) {
        fprintf(stderr, "oneaxis run: '%s': run takes options only\nusage: %s\n", operands[0], run_usage);
        return -1;
    }
    if (o->config_path != NULL) {
        int rc = oa_opts_config("run", o->config_path, oa_opts_run, OA_IN_RUN, run_apply, o, &o->cfg_line);
        if (rc != 0) {
            return rc == 1 ? -2 : -1; /* 1: the file cannot be read (exit 1), 2: a bad line (exit 2) */
        }
    }
    if (oa_opts_parse("run", run_usage, oa_opts_run, OA_IN_RUN, argc, argv, run_apply, o, operands, 4,
                      &n_operands) != 0) {
        return -1;
    }
    if (o->core.close_on_velocity && strcmp(o->receiver->name, "garmin") != 0) {
        fprintf(stderr, "oneaxis run: --close-on-velocity closes an epoch on its $PGRMV, which a %s receiver does "
                "not send (its velocity: %s)\n", o->receiver->name, o->receiver->velocity);
        return -1;
    }
    {
        /* the core's options together (--vehicle with --strategy, ...), refused before anything opens */
        static oa_app_config_t probe;
        char err[256];
        if (oa_run_core_config(&o->core, &probe, err, sizeof err) != OA_RUN_OK) {
            fprintf(stderr, "oneaxis run: %s\nusage: %s\n", err, run_usage);
            return -1;
        }
    }
    if (o->print_config) {
        print_config(o, stdout);
        return 1;
    }
    if (o->uart_path == NULL || o->adc_path == NULL) {
        fprintf(stderr, "oneaxis run: --uart and --adc are required (on the command line or in --config)\nusage: %s\n",
                run_usage);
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
    if (o->baud == 0u) {
        o->baud = o->receiver->baud;
    }
    o->latency_ms = o->latency_s >= 0.0 ? (uint32_t)(o->latency_s * 1000.0 + 0.5) : o->receiver->latency_ms;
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
    /* a receiver latency other than the image's (--receiver, --latency-s) goes into every file
     * at time 0, where the replay takes it as the board's configuration (docs/log-format.md),
     * so a record replays with the latency it ran with; the default adds nothing. Both lines
     * from the one log writer (lib_log). */
    char line[OA_LOG_LINE_MAX];
    size_t m = 0;
    if (c->latency_ms != OA_GPS_LATENCY_MS) {
        m = oa_log_meta(line, 0, "gps_latency_ms %u", (unsigned)c->latency_ms);
        if (m == 0 || m > cap - hlen) {
            return 0;
        }
        memcpy(buf + hlen, line, m);
    }
    /* likewise a converter other than the image's (--adc-bits, the scale, --adc-offset-v) */
    oa_accel_config_t img;
    oa_accel_default_config(&img);
    if (c->accel.adc_bits != img.adc_bits || c->accel.vref_uv != img.vref_uv || c->accel.zero_g_uv != img.zero_g_uv) {
        static const char *const keys[3] = {"adc_bits", "adc_vref_uv", "adc_zero_g_uv"};
        const long values[3] = {(long)c->accel.adc_bits, (long)c->accel.vref_uv, (long)c->accel.zero_g_uv};
        for (int i = 0; i < 3; i++) {
            size_t k = oa_log_meta(line, 0, "%s %ld", keys[i], values[i]);
            if (k == 0 || k > cap - hlen - m) {
                return 0;
            }
            memcpy(buf + hlen + m, line, k);
            m += k;
        }
    }
    size_t n = oa_log_meta(line, first_t_us < t_us ? first_t_us : t_us, "source oneaxis-run");
    if (n == 0 || n > cap - hlen - m) {
        return hlen + m;
    }
    memcpy(buf + hlen + m, line, n);
    return hlen + m + n;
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

/* The accelerometer's converter for the core: --adc-bits, the scale (--adc-scale-mv, else the
 * channel's own in_voltageN_scale, else the image's 5 V full scale) and --adc-offset-v. A
 * channel scale that is the image's full scale within the file's decimal rounding (one
 * nanovolt per code, as scale_nv holds it) keeps the image's exact figure, so a board with the default part gives
 * the same numbers as a replay of its record. */
static int run_accel_config(run_ctx_t *c, const run_opts_t *o)
{
    oa_accel_config_t *a = &c->accel;
    oa_accel_default_config(a);
    a->adc_bits = (uint8_t)o->adc_bits;
    const double codes = (double)(1u << o->adc_bits);
    if (o->adc_scale_mv > 0.0) {
        a->vref_uv = (int32_t)(o->adc_scale_mv * codes * 1000.0 + 0.5);
        c->accel_scale_from = 2;
    } else if (c->iio.scale_nv > 0) {
        double fs_uv = (double)c->iio.scale_nv * codes / 1000.0;
        double slack_uv = codes / 1000.0 + 1.0; /* scale_nv is whole nanovolts: up to 1 nV per code off */
        if (fs_uv - (double)a->vref_uv > slack_uv || (double)a->vref_uv - fs_uv > slack_uv) {
            a->vref_uv = (int32_t)(fs_uv + 0.5);
        }
        c->accel_scale_from = 1;
    }
    if (o->adc_offset_v >= 0.0) {
        a->zero_g_uv = (int32_t)(o->adc_offset_v * 1e6 + 0.5);
    }
    if (o->core.have_asf) {
        a->asf_umps2_per_v = (int32_t)(o->core.asf * 1e6 + 0.5);
    }
    if (a->vref_uv <= 0 || a->vref_uv > 100000000 || a->zero_g_uv >= a->vref_uv) {
        /* a channel's scale that gives the image's full scale at another resolution: say which */
        char hint[96] = "";
        oa_accel_config_t img;
        oa_accel_default_config(&img);
        for (unsigned b = 8; b <= 16 && c->accel_scale_from == 1; b++) {
            double fs = (double)c->iio.scale_nv * (double)(1u << b) / 1000.0;
            if (b != o->adc_bits && fs > (double)img.vref_uv * 0.99 && fs < (double)img.vref_uv * 1.01) {
                snprintf(hint, sizeof hint, "; the channel's scale gives %.1f V at %u bits: --adc-bits %u?", fs / 1e6, b,
                         b);
            }
        }
        fprintf(stderr, "oneaxis run: --adc %s: full scale %.6f V (%s, %u bits) with 0 g at %.6f V: the 0 g output "
                "must be inside the ADC's range (--adc-bits, --adc-scale-mv, --adc-offset-v)%s\n", o->adc_path,
                (double)a->vref_uv / 1e6, c->accel_scale_from == 2 ? "--adc-scale-mv" :
                c->accel_scale_from == 1 ? "the channel's scale" : "the image's", o->adc_bits,
                (double)a->zero_g_uv / 1e6, hint);
        return -1;
    }
    return 0;
}

static int open_all(run_ctx_t *c, const run_opts_t *o)
{
    c->latency_ms = o->latency_ms;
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
    icfg.code_max = (1u << o->adc_bits) - 1u;
    if (oa_linux_iio_open(&c->iio, o->adc_path, &icfg, err, sizeof err) != OA_OK) {
        fprintf(stderr, "oneaxis run: %s\n", err);
        return -1;
    }
    if (run_accel_config(c, o) != 0) {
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
    fprintf(stderr, "run: adc path=%s reads=%u read_failures=%u rejected=%u over_max=%u scale_nv=%lld bits=%u "
            "full_scale_uv=%ld scale_from=%s zero_g_uv=%ld\n", c->iio.path, c->iio.count.reads,
            c->iio.count.read_failures, c->iio.count.rejected, c->adc_over_max, (long long)c->iio.scale_nv,
            (unsigned)c->accel.adc_bits, (long)c->accel.vref_uv,
            c->accel_scale_from == 2 ? "option" : c->accel_scale_from == 1 ? "channel" : "image",
            (long)c->accel.zero_g_uv);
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
    char err[256];
    /* the core as a replay configures it for the same options (lib_replay.c), then the board's parts */
    if (oa_run_core_config(&o->core, &cfg, err, sizeof err) != OA_RUN_OK) {
        fprintf(stderr, "oneaxis run: %s\n", err);
        return 2;
    }
    cfg.align.latency_ms = o->latency_ms;
    cfg.receiver_setup = o->receiver->setup ? 1u : 0u;
    cfg.accel = c->accel;
    cfg.hal.ctx = c;
    cfg.hal.serial_write = run_serial_write;
    cfg.hal.gps_write = run_gps_write;
    cfg.hal.can_send = c->have_can ? run_can_send : NULL;
    cfg.hal.set_led = c->have_led ? run_set_led : NULL;
    if (c->have_gpspty) {
        cfg.hal.on_solution = run_on_solution;
        if (!o->core.dead_reckon) {
            cfg.dr_output = OA_DR_OUTPUT_SILENT; /* the reckoner runs for $INRMC, the serial output stays as it was */
        }
    }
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
                oa_err_t e = oa_linux_iio_read(&c->iio, &code);
                if (e == OA_OK) {
                    oa_app_isr_adc(app, code, c->samples);
                    record_adc(c, c->samples, code);
                    c->samples++;
                } else {
                    c->adc_failures++;
                    if (e == OA_ERR_RANGE && c->adc_over_max++ == 0u) {
                        /* said once, as it happens; counted in the summary's rejected */
                        fprintf(stderr, "oneaxis run: %s: a value outside 0..%u (%u-bit ADC, --adc-bits): rejected "
                                "and counted\n", c->iio.path, (unsigned)c->iio.cfg.code_max, (unsigned)o->adc_bits);
                    }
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
                "or outside the ADC's 0..%u; %u reads failed)%s\n", c->iio.path, c->iio.count.rejected,
                (unsigned)c->iio.cfg.code_max, c->iio.count.read_failures,
                c->adc_over_max > 0u ? "; a wider ADC than --adc-bits says? (e.g. --adc-bits 16)" : "");
        rc = 1;
    }
    c->app = NULL;
    free(app);
    return rc;
}

int oa_cmd_run(int argc, char **argv)
{
    static run_opts_t o; /* about 70 KB with the values as given (print-config) */
    int p = parse_opts(argc, argv, &o);
    if (p != 0) {
        return p > 0 ? 0 : p == -2 ? 1 : 2;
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
