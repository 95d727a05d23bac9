/*
 * oa_app.h - the firmware application: one caller-owned handle that ties the data path
 * together, top-down as the data flows:
 *
 *   interrupt entry points -> rings -> sampler / line reader -> parsers -> alignment
 *   -> estimator + navigation (oa_nav) -> outputs (serial sentence, CAN frames, raw record)
 *
 * A board (hal/stm32f2), the Linux program (hal/linux) and the replay harness (hal/replay)
 * all drive the same three kinds of call:
 *   - oa_app_isr_*: from interrupt context (or the replay's virtual clock); they only move
 *     data into a ring and count overruns, nothing else;
 *   - oa_app_poll: from the main loop; bounded work per call (at most OA_UART_RING_SIZE
 *     bytes and one sample, see oa_app_poll below);
 *   - the oa_app_hal_t callbacks: how the core reaches the outside (write bytes, send a frame).
 *
 * Timing rule (docs/timing.md): the core's clock is the sample index. An NMEA line is
 * stamped, when its LF is processed, with the number of samples processed before it; the
 * poll loop drains every received byte before it takes the next sample, so a replay that
 * calls the entry points in timestamp order, and a HIL bench that feeds in lockstep,
 * compute exactly what the board computes.
 */
#ifndef OA_APP_H
#define OA_APP_H

#include <stddef.h>
#include <stdint.h>

#include "oa_accel.h"
#include "oa_align.h"
#include "oa_asf.h"
#include "oa_can.h"
#include "oa_config.h"
#include "oa_dr.h"
#include "oa_err.h"
#include "oa_garmin.h"
#include "oa_grade.h"
#include "oa_gyro.h"
#include "oa_latency.h"
#include "oa_line.h"
#include "oa_nav.h"
#include "oa_nmea.h"
#include "oa_record.h"
#include "oa_ring.h"
#include "oa_sampler.h"
#include "oa_sentence.h"
#include "oa_solution.h"

/* Tuning of this module (moved here from oa_config.h, issue 17): each has a default that a
 * -D or the board's options header (OA_OPTIONS_FILE, read by oa_config.h above) overrides. */
/* Longest sample gap the app fills by holding the last acceleration, samples (10 s). */
#ifndef OA_APP_GAP_FILL_MAX
#define OA_APP_GAP_FILL_MAX 100
#endif
/* The scratch buffer takes each raw record line the app writes (oa_record_nmea: an NMEA line
 * with its prefix); a smaller one would drop every recorded line as too long, silently. */
_Static_assert(OA_APP_OUT_BUF_SIZE >= OA_RECORD_LINE_MAX,
               "OA_APP_OUT_BUF_SIZE must hold OA_RECORD_LINE_MAX (24 + OA_NMEA_LINE_MAX + 1) bytes");

struct oa_gps_obs; /* oa_align.h: one GPS epoch's velocity observation */

/* One gyro record as its interrupt received it, with the sample index it belongs to. */
typedef struct {
    uint32_t index;
    uint8_t bytes[OA_GYRO_RECORD_BYTES];
} oa_gyro_record_t;


/* How the core reaches the outside. Any callback may be NULL (that output is off). */
typedef struct {
    void *ctx;
    /* output sentences and raw records (USART2 on the board, a tty or file on Linux) */
    void (*serial_write)(void *ctx, const uint8_t *data, size_t len);
    /* bytes to the GPS receiver (its set-up sentences; USART1 TX on the board) */
    void (*gps_write)(void *ctx, const uint8_t *data, size_t len);
    /* one CAN frame; returns OA_OK or a negative oa_err_t (the core counts failures) */
    int (*can_send)(void *ctx, const oa_can_frame_t *frame);
    /* status LED on/off */
    void (*set_led)(void *ctx, int on);
    /* every solution, once per processed sample (host tools and tests; NULL on a board).
     * gps is the GPS observation applied at this sample, or NULL. */
    void (*on_solution)(void *ctx, const oa_solution_t *sol, const struct oa_gps_obs *gps);
} oa_app_hal_t;



/* The estimator profiles (oa_app_vehicle_config): the vehicle filter tuned for a car (the
 * default) or an ultralight, or the thesis' baseline (window LS, no grade, linear sigma). */
typedef enum {
    OA_VEHICLE_CAR,
    OA_VEHICLE_ULTRALIGHT,
    OA_VEHICLE_THESIS
} oa_vehicle_t;

/* The modes of the app's optional estimators and outputs (oa_app_config_t). The numbers are
 * the ones the fields had as plain 0/1/2 (a log, a test or a script may still hold them). Plain
 * on/off switches stay uint8_t 0/1: a bool would turn a bad 2 into true, hiding it from
 * oa_app_init's range check. */
typedef enum {
    OA_LATENCY_EST_OFF = 0,    /* the GPS latency is not estimated (default) */
    OA_LATENCY_EST_REPORT = 1, /* estimated (oa_latency) and reported */
    OA_LATENCY_EST_USE = 2     /* and, once frozen, used for the epochs after */
} oa_latency_est_t;

typedef enum {
    OA_ASF_EST_OFF = 0,    /* the scale-factor error is not estimated (default) */
    OA_ASF_EST_REPORT = 1, /* k estimated (oa_asf) and reported */
    OA_ASF_EST_USE = 2     /* and every sample corrected (oa_asf_correct) once k is reportable */
} oa_asf_est_t;

typedef enum {
    OA_GYRO_OFF = 0,  /* the gyro's records are drained and not used (default) */
    OA_GYRO_PITCH = 1 /* its pitch integrated, g sin(pitch) taken out of every sample */
} oa_gyro_mode_t;

typedef enum {
    OA_DR_OUTPUT_OFF = 0,   /* no dead reckoning (default) */
    OA_DR_OUTPUT_NMEA = 1,  /* coasting, $INGGA (quality 6) and $INGST once a second on serial_write */
    OA_DR_OUTPUT_SILENT = 2 /* the dead reckoner runs (app->dr) and prints nothing: a host formats
                             * the position itself (oneaxis run --gps-pty) */
} oa_dr_output_t;

/* Everything configurable at run time, with defaults from oa_app_default_config. */
typedef struct {
    oa_app_hal_t hal;
    oa_nav_config_t nav;        /* strategy, window, limit, gain, ... */
    oa_accel_config_t accel;    /* ADC and accelerometer part */
    oa_sampler_config_t sampler; /* stuck-at-rail policy (the converter is the app's accel) */
    oa_line_config_t line;      /* max line length, checksum policy (buffer is the app's own) */
    oa_nmea_config_t nmea;
    oa_align_config_t align;    /* receiver latency */
    oa_sentence_config_t sentence; /* serial output rate */
    oa_can_config_t can;        /* base id, J1939 */
    oa_garmin_config_t garmin;  /* receiver set-up sentences */
    oa_grade_config_t grade;    /* road grade from GPS (source OFF by default: the thesis' path) */
    oa_gyro_config_t gyro;      /* the pitch-rate gyro part */
    oa_latency_config_t latency;
    oa_dr_config_t dr;          /* dead-reckoned position (used with dr_output) */
    /* The enums in pairs and the 0/1 switches in fours: 8 bytes each, no padding added to the
     * uint8_t fields they replaced. */
    oa_latency_est_t latency_est; /* OA_LATENCY_EST_*; not OFF needs OA_WITH_LATENCY_EST */
    oa_asf_est_t asf_est;       /* OA_ASF_EST_*; not OFF needs OA_WITH_ASF_EST (oa_app_init
                                 * refuses REPORT and USE without it) */
#if OA_WITH_ASF_EST
    oa_asf_config_t asf;        /* its settings (sample rate from nav) */
#endif
    oa_gyro_mode_t gyro_pitch;  /* OA_GYRO_PITCH: integrate the gyro's pitch and take g sin(pitch)
                                 * out of every sample (replaces the GPS grade while on) */
    oa_dr_output_t dr_output;   /* OA_DR_OUTPUT_*; not OFF needs OA_WITH_DR */
    oa_q32_t gyro_deadband_rad_s; /* rates within +-this integrate as zero, so the pitch does not
                                 * random-walk on the gyro's noise on a level road; 0: off (default) */
    oa_q32_t coast_grade_decay_ticks; /* vehicle: the grade term decays to level through an outage
                                 * with this time constant, in ticks (Q32; 0: held) */
    oa_vehicle_t vehicle;       /* the profile last applied by oa_app_vehicle_config */
    uint8_t serial_enabled;     /* 1: send the $POAX sentence (default 1) */
    uint8_t can_enabled;        /* 1: send CAN frames (default 1) */
    uint8_t record_raw;         /* 1: stream raw input records on serial_write (default 0) */
    uint8_t receiver_setup;     /* 1: oa_app_start sends the Garmin set-up sentences (default 1) */
} oa_app_config_t;

/* What the app itself reads after oa_app_init: the HAL and its own switches, copied from
 * oa_app_config_t. The modules' settings stay only in the modules (app->nav.cfg,
 * app->grade.cfg, app->can.cfg, ...): the handle used to hold a second full copy of
 * oa_app_config_t (464 B with the board's options, 608 B with every feature). */
typedef struct {
    oa_app_hal_t hal;
    oa_q32_t gyro_deadband_rad_s;      /* as oa_app_config_t */
    oa_q32_t coast_grade_decay_ticks;  /* as oa_app_config_t */
    oa_garmin_config_t garmin;         /* for oa_app_start */
    uint8_t latency_est;
    uint8_t asf_est;
    uint8_t gyro_pitch;
    uint8_t vehicle;
    uint8_t serial_enabled;
    uint8_t can_enabled;
    uint8_t record_raw;
    uint8_t receiver_setup;
    uint8_t dr_output;
} oa_app_settings_t;

/* What the app counted: input it refused and outputs that failed. Never reset. */
typedef struct {
    uint32_t uart_overruns;     /* bytes dropped: byte ring full, or a UART hardware overrun */
    uint32_t adc_overruns;      /* samples dropped: sample ring full */
    uint32_t lines_rejected;    /* lines the line reader discarded (all reasons, AIS excluded) */
    uint32_t sentences_rejected;/* checked lines the parser refused (unsupported types excluded) */
    uint32_t sentences_ignored; /* well-formed sentences of a type the core does not use */
    uint32_t epochs;            /* GPS epochs closed */
    uint32_t epochs_no_fix;     /* epochs without a valid fix or a speed: not used */
    uint32_t gps_rejected;      /* GPS speeds the navigator refused (the aligner's own refusals of
                                 * implausible times and speeds are its counters: oa_align.h) */
    uint32_t gyro_missing;      /* samples with no good gyro record (gyro_pitch on): rate held */
    uint32_t gyro_deadband;     /* samples whose gyro rate fell inside the deadband (integrated as 0) */
    uint32_t gyro_stale;        /* gyro records for a sample already taken: dropped */
    uint32_t pitch_unbuffered;  /* vehicle filter with a gyro: an obs tick older than the sample
                                 * buffer, so its gyro angle was taken as the current one */
    uint32_t grade_gated;       /* vehicle filter with a gyro: GPS grades its gate refused */
    uint32_t pps_marks;         /* PPS edges seen */
    uint32_t samples;           /* samples processed */
    uint32_t can_send_failures; /* can_send calls that failed (frame dropped, never re-sent) */
    uint32_t record_failures;   /* raw records that could not be encoded */
    uint32_t dr_sentences;      /* dead-reckoned position sentences sent ($INGGA and $INGST) */
} oa_app_counters_t;

/* The application. Caller-owned; every buffer is inside, nothing is allocated. */
typedef struct {
    oa_app_settings_t cfg;      /* the app's own settings (the modules keep theirs) */
    /* interrupt side: rings and a PPS count, nothing else is touched from an ISR */
    oa_ring_t uart_ring;
    oa_ring_t adc_ring;
    volatile uint32_t uart_hw_overruns;
    volatile uint32_t pps_count;
    uint8_t uart_buf[OA_UART_RING_SIZE];
    oa_adc_record_t adc_buf[OA_ADC_RING_SIZE];
    /* main-loop side */
    uint32_t pps_seen;
    char line_buf[OA_NMEA_LINE_MAX + 1];
    oa_line_t line;
    oa_nmea_t nmea;
    oa_align_t align;
    oa_accel_t accel;
    oa_sampler_t sampler;
    oa_nav_t nav;
    oa_grade_t grade;
#if OA_WITH_LATENCY_EST
    oa_latency_t latency;
    uint8_t latency_applied;    /* the frozen estimate was handed to the aligner */
#endif
#if OA_WITH_ASF_EST
    oa_asf_t asf;               /* scale-factor error (asf_est; idle while off) */
#endif
    oa_gyro_t gyro;
    oa_ring_t gyro_ring;
    oa_gyro_record_t gyro_buf[OA_GYRO_RING_SIZE];
    oa_gyro_record_t gyro_next; /* a record popped ahead of its sample */
    uint8_t have_gyro_next;
    uint32_t gps_refused_seen;  /* oa_align's epochs_time_refused + speed_over_max + accel_over_max
                                 * at the last solution (wraps: only compared); here, in padding */
    oa_q32_t gyro_rate_rad_s;   /* the last good rate (held over a missing or bad record) */
    oa_q32_t pitch_rad;         /* pitch, positive nose up: integrated since start (the thesis'
                                 * gyro path) or the vehicle filter's carried forward (pitch_mode) */
#if OA_WITH_VKF
    oa_q32_t coast_grade_mps2;  /* the vehicle filter's GPS grade term, decaying through an outage */
    uint8_t pitch_mode;         /* the vehicle filter with a gyro: its pitch states (oa_vkf.h) */
#endif
#if OA_WITH_VKF_PITCH
    oa_q32_t gyro_angle_rad;    /* the raw gyro rate integrated since start */
    oa_q32_t gyro_angle_hist_rad[OA_DELAY_BUFFER_SAMPLES]; /* ... at each buffered tick */
#endif
    oa_sentence_t sentence;
    oa_can_t can;
    oa_record_t record;
    oa_q32_t last_accel_mps2;   /* held through a sample gap */
    oa_gps_obs_t last_obs;      /* the last epoch closed (for the time of day) */
    uint8_t have_obs;
    uint8_t obs_pending;        /* an epoch was applied since the last sample's solution */
    uint8_t led_state;          /* what set_led was last told: 0 off, 1 on, 2 not yet */
    oa_solution_t solution;     /* the last sample's solution */
#if OA_WITH_DR
    oa_dr_t dr;                 /* the dead reckoner (dr_output) */
    oa_q32_t dr_alt_m;          /* altitude and satellites of the fix it reckons from */
    uint8_t dr_have_alt;
    uint8_t dr_satellites;
#endif
    oa_app_counters_t counters;
    uint32_t input_faults_seen; /* sum of the input counters at the last solution (wraps: only compared) */
    char out_buf[OA_APP_OUT_BUF_SIZE];
    const char *init_refused;   /* after a failed oa_app_init, the setting it refused and why, when
                                 * the app itself checked it (NULL: a module's own refusal) */
} oa_app_t;

/* Defaults: the thesis' baseline (oa_app_vehicle_config OA_VEHICLE_THESIS: window LS every
 * 3 s), 2 s latency, 10 Hz output. */
void oa_app_default_config(oa_app_config_t *cfg);

/* Apply an estimator profile to cfg's navigator, grade and sigma settings (the rest stays):
 * CAR and ULTRALIGHT select the vehicle filter (oa_vkf) with the GPS grade (oa_grade auto,
 * decaying to level through an outage) and the sigma model; THESIS the thesis' baseline
 * (window LS every 3 s, no grade, the linear sigma), which a --strategy starts from. */
void oa_app_vehicle_config(oa_app_config_t *cfg, oa_vehicle_t vehicle);

/* Check cfg and initialise every module. Returns the first module's error (OA_ERR_INVAL).
 * The app checks that the navigator's delay history (OA_DELAY_BUFFER_SAMPLES ticks) reaches
 * back to every GPS speed before it is applied: latency + one epoch (an epoch closes when the
 * next one opens), and with latency_est the estimator's widest lag + two epochs (its pair and
 * the wait); a configuration beyond it would have every epoch rejected_old. It is refused with
 * OA_ERR_INVAL and app->init_refused naming the setting. */
oa_err_t oa_app_init(oa_app_t *app, const oa_app_config_t *cfg);

#if OA_WITH_INIT_DETAIL
/* oa_app_init, and on a refusal why says which module and field refused, with the value and
 * the limit where they are numbers (oa_init_error_t, oa_err.h): e.g. oa_nav.window_s 25 above
 * OA_LS_WINDOW_MAX_S 20. why is cleared first; on OA_OK its module stays NULL. */
oa_err_t oa_app_init_detail(oa_app_t *app, const oa_app_config_t *cfg, oa_init_error_t *why);
#endif

/* Start-up output: the receiver set-up sentences (gps_write), the ready sentence
 * ($POAXR,READY, serial_write) and, with record_raw, the log header after it. Call once the
 * UARTs are on. */
void oa_app_start(oa_app_t *app);

/* ISR: an ADC conversion finished (or a HIL record arrived); index is the sample index the
 * board's timer assigned. Pushes into the sample ring; a full ring counts an overrun. */
void oa_app_isr_adc(oa_app_t *app, uint16_t code, uint32_t index);

/* ISR: one byte from the GPS UART. Pushes into the byte ring; a full ring counts an overrun. */
void oa_app_isr_uart_rx(oa_app_t *app, uint8_t byte);

/* ISR: the UART hardware reported an overrun (bytes lost before they reached the ring). */
void oa_app_isr_uart_overrun(oa_app_t *app);

/* ISR: a PPS edge (the GPS epoch mark, where the board has one). */
void oa_app_isr_pps(oa_app_t *app);

/* Gyro record interrupt: the part's 4-byte record read before sample `index` (ring only;
 * a full ring counts its own overrun). */
void oa_app_isr_gyro(oa_app_t *app, const uint8_t rec[OA_GYRO_RECORD_BYTES], uint32_t index);

/* Main loop step: drain every received byte (lines -> sentences -> epochs -> GPS updates),
 * then take at most one sample (navigation and outputs). Bounded work: at most
 * OA_UART_RING_SIZE bytes and one sample. Returns the number of bytes and samples
 * processed (0: idle, the board may sleep until the next interrupt). */
uint32_t oa_app_poll(oa_app_t *app);

/* End of input (a replay's last record): close the open GPS epoch and apply it. */
void oa_app_flush(oa_app_t *app);

/* The last sample's solution. */
const oa_solution_t *oa_app_solution(const oa_app_t *app);

/* The app's counters (the modules' own counters stay in their handles). */
const oa_app_counters_t *oa_app_counters(const oa_app_t *app);

#endif /* OA_APP_H */
