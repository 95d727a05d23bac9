/*
 * oa_config.h - the options header of the oneaxis core (lwgps' lwgps_opt.h): the compile-time
 * sizes, the rates every module shares and the OA_WITH_* feature switches, each with its
 * default, then the checks that refuse a bad value or combination at compile time.
 *
 * Precedence: a -D on the compiler line, then the board's options header, then the defaults
 * here. The board header is named by OA_OPTIONS_FILE (a quoted path; CMake sets it from the
 * cache variable ONEAXIS_OPTIONS_HEADER, which the cortex-m3 build points at
 * hal/stm32f2/oa_board_options.h) and is read first, so its values win over every #ifndef.
 *
 * Tuning constants used by one module only (sigmas, gates, limits, the CAN identifiers...)
 * live in that module's header, with the same #ifndef pattern; they include this header first,
 * so the board header can set them too. Run-time settings (strategy, window, limit, gain,
 * latency) live in the config structs of their modules, filled by each module's
 * oa_*_default_config().
 *
 * The name stays oa_config.h (not oa_options.h): 31 files across firmware/, drivers/, hal/,
 * tools/ and tests/ include it, and six parallel branches edit them; a rename would touch them
 * all for no gain in meaning.
 */
#ifndef OA_CONFIG_H
#define OA_CONFIG_H

/* The board's options, first (lwgps: lwgps_opts.h). Quoted so that a path with a directory in
 * it works: -DOA_OPTIONS_FILE="\"/path/oa_board_options.h\"". */
#ifdef OA_OPTIONS_FILE
/* cppcheck tries OA_OPTIONS_FILE defined with no value ("no header"); CMake always gives it a
 * path (firmware/CMakeLists.txt), and a compiler fails loudly on an empty one. */
/* cppcheck-suppress preprocessorErrorDirective */
#include OA_OPTIONS_FILE
#endif

/* ---- Rates and shared constants --------------------------------------------------------- */

/* Accelerometer sample rate, Hz. The thesis samples at 10 Hz (DAQCard-500). */
#ifndef OA_SAMPLE_RATE_HZ
#define OA_SAMPLE_RATE_HZ 10
#endif

/* GPS epoch rate, Hz (NMEA output once a second). */
#ifndef OA_GPS_RATE_HZ
#define OA_GPS_RATE_HZ 1
#endif

/* Longest NMEA line accepted, bytes including '$' and "*hh" (NMEA's 82 is too short for some receivers). */
#ifndef OA_NMEA_LINE_MAX
#define OA_NMEA_LINE_MAX 96
#endif

/* Standard gravity, micro-m/s^2 (the grade, the vehicle filter and the gyro's g sin(pitch)). */
#ifndef OA_GRAVITY_UMPS2
#define OA_GRAVITY_UMPS2 9806650
#endif

/* ---- Sizes of the static buffers (RAM) -------------------------------------------------- */

/* ISR-to-main ring sizes, elements; powers of two. */
#ifndef OA_UART_RING_SIZE
#define OA_UART_RING_SIZE 1024
#endif
#ifndef OA_ADC_RING_SIZE
#define OA_ADC_RING_SIZE 32
#endif

/* Longest batch-LS window, s (issue range 1-60 s). */
#ifndef OA_LS_WINDOW_MAX_S
#define OA_LS_WINDOW_MAX_S 60
#endif

/* INS history kept for delayed GPS observations, samples (covers latency + one epoch). */
#ifndef OA_DELAY_BUFFER_SAMPLES
#define OA_DELAY_BUFFER_SAMPLES 64
#endif

/* Batch LS: observations kept (a window of N s holds N*rate + 1 epochs, both ends). */
#ifndef OA_LS_EPOCHS_MAX
#define OA_LS_EPOCHS_MAX (OA_LS_WINDOW_MAX_S * OA_GPS_RATE_HZ + 1)
#endif

/* Gyro records waiting for their sample (one per sample; a few samples of slack). */
#ifndef OA_GYRO_RING_SIZE
#define OA_GYRO_RING_SIZE 8
#endif

/* Scale-factor estimator (oa_asf): running sums kept for delayed GPS epochs, ticks (as the
 * navigator's delay buffer). */
#ifndef OA_ASF_HISTORY_TICKS
#define OA_ASF_HISTORY_TICKS OA_DELAY_BUFFER_SAMPLES
#endif

/* The app's output scratch buffer, bytes: one $POAX sentence or one raw record line. */
#ifndef OA_APP_OUT_BUF_SIZE
#define OA_APP_OUT_BUF_SIZE 192
#endif

/* ---- Features compiled in (OA_WITH_*, each 0 or 1) -------------------------------------- */

/* The vehicle filter (oa_vkf, strategy vehicle): compiled in by default; a board short of
 * flash builds it out and oa_nav_init then refuses the strategy. */
#ifndef OA_WITH_VKF
#define OA_WITH_VKF 1
#endif

/* The vehicle filter's pitch states (a pitch-rate gyro, gyro_pitch on; oa_vkf.h): compiled in
 * by default; without them oa_app_init refuses gyro_pitch with the vehicle filter. */
#ifndef OA_WITH_VKF_PITCH
#define OA_WITH_VKF_PITCH 1
#endif

/* Road grade from GPS (oa_grade inside oa_app, grade.source != OA_GRADE_OFF): compiled in by
 * default; a board that runs the default configuration (source OFF) builds it out (hal/stm32f2:
 * 0, about 0.8 KiB of flash, the room issue 14's GPS plausibility checks needed) and then
 * oa_app_init refuses a grade source. */
#ifndef OA_WITH_GRADE
#define OA_WITH_GRADE 1
#endif

/* The thesis' RLS strategy (oa_rls, strategy rls): compiled in by default; the board image,
 * whose default is the vehicle filter, builds it out for the flash budget (hal/stm32f2) and
 * oa_nav_init then refuses the strategy. The LS strategies have their own switch (OA_WITH_LS_STRATEGIES). */
#ifndef OA_WITH_RLS
#define OA_WITH_RLS 1
#endif

/* The thesis' LS strategies (window, open-loop, limit, limit-nudge, limit-relearn: the LS solve
 * of oa_ls and oa_nav_window/open_loop/limit): compiled in by default; the board image, whose
 * default is the vehicle filter, builds them out for the flash budget (their solve is ~3 KB)
 * and oa_nav_init then refuses those strategies. The LS epoch ring stays: every strategy feeds
 * it, so what the navigator accepts is the same with or without them. */
#ifndef OA_WITH_LS_STRATEGIES
#define OA_WITH_LS_STRATEGIES 1
#endif

/* GPS latency estimation (oa_latency inside oa_app, latency_est): compiled in by default; a
 * board that runs the default configuration builds it out (hal/stm32f2: 0: 598 B of flash,
 * 340 B of RAM) and oa_app_init then refuses latency_est != 0. */
#ifndef OA_WITH_LATENCY_EST
#define OA_WITH_LATENCY_EST 1
#endif

/* Dead-reckoned position output (oa_dr inside oa_app, $INGGA/$INGST while coasting): compiled
 * in by default; a board short of flash builds it out (hal/stm32f2: 0) and then
 * oa_app_init refuses dr_output = 1. */
#ifndef OA_WITH_DR
#define OA_WITH_DR 1
#endif

/* Scale-factor estimation (oa_asf, issue 9 item 5; off at run time by default): compiled in
 * by default; without it oa_app_init refuses asf_est != 0. */
#ifndef OA_WITH_ASF_EST
#define OA_WITH_ASF_EST 1
#endif

/* Init errors that name the module and field (oa_init_error_t, oa_err.h; oa_app_init_detail):
 * compiled in by default; a board with no console to print them builds them out (the field
 * names and the code that fills the detail: 4.9 KB of the STM32 image, measured) and its inits
 * return the bare OA_ERR_INVAL. */
#ifndef OA_WITH_INIT_DETAIL
#define OA_WITH_INIT_DETAIL 1
#endif

/* ---- Checks: a bad value or combination stops the build, naming the option -------------- */

#if OA_SAMPLE_RATE_HZ < 1 || OA_SAMPLE_RATE_HZ > 100
#error "OA_SAMPLE_RATE_HZ must be 1..100 (oa_nav_config_t.sample_rate_hz's range)"
#endif
#if OA_GPS_RATE_HZ < 1 || OA_GPS_RATE_HZ > OA_SAMPLE_RATE_HZ
#error "OA_GPS_RATE_HZ must be 1..OA_SAMPLE_RATE_HZ (an epoch is at least one sample)"
#endif
#if OA_NMEA_LINE_MAX < 82
#error "OA_NMEA_LINE_MAX below 82 (NMEA 0183's longest sentence) would refuse standard lines"
#endif
#if OA_UART_RING_SIZE < 2 || (OA_UART_RING_SIZE & (OA_UART_RING_SIZE - 1)) != 0
#error "OA_UART_RING_SIZE must be a power of two >= 2 (oa_ring masks its indices)"
#endif
#if OA_ADC_RING_SIZE < 2 || (OA_ADC_RING_SIZE & (OA_ADC_RING_SIZE - 1)) != 0
#error "OA_ADC_RING_SIZE must be a power of two >= 2 (oa_ring masks its indices)"
#endif
#if OA_GYRO_RING_SIZE < 2 || (OA_GYRO_RING_SIZE & (OA_GYRO_RING_SIZE - 1)) != 0
#error "OA_GYRO_RING_SIZE must be a power of two >= 2 (oa_ring masks its indices)"
#endif
#if OA_LS_WINDOW_MAX_S < 1 || OA_LS_WINDOW_MAX_S > 255
#error "OA_LS_WINDOW_MAX_S must be 1..255 (oa_nav_config_t.window_s is a uint8_t)"
#endif
#if OA_LS_EPOCHS_MAX < OA_LS_WINDOW_MAX_S * OA_GPS_RATE_HZ + 1
#error "OA_LS_EPOCHS_MAX is shorter than the longest window (OA_LS_WINDOW_MAX_S * OA_GPS_RATE_HZ + 1 epochs)"
#endif
#if OA_DELAY_BUFFER_SAMPLES < OA_SAMPLE_RATE_HZ / OA_GPS_RATE_HZ
#error "OA_DELAY_BUFFER_SAMPLES must cover one epoch's samples (an epoch is applied when the next one opens)"
#endif
#if OA_ASF_HISTORY_TICKS < 1
#error "OA_ASF_HISTORY_TICKS must be at least 1"
#endif
#if (OA_WITH_VKF != 0 && OA_WITH_VKF != 1) || (OA_WITH_VKF_PITCH != 0 && OA_WITH_VKF_PITCH != 1) || \
    (OA_WITH_GRADE != 0 && OA_WITH_GRADE != 1) || (OA_WITH_RLS != 0 && OA_WITH_RLS != 1) || \
    (OA_WITH_LATENCY_EST != 0 && OA_WITH_LATENCY_EST != 1) || (OA_WITH_DR != 0 && OA_WITH_DR != 1) || \
    (OA_WITH_ASF_EST != 0 && OA_WITH_ASF_EST != 1) || (OA_WITH_INIT_DETAIL != 0 && OA_WITH_INIT_DETAIL != 1) || \
    (OA_WITH_LS_STRATEGIES != 0 && OA_WITH_LS_STRATEGIES != 1)
#error "every OA_WITH_* is 0 or 1"
#endif
#if !OA_WITH_LS_STRATEGIES && !OA_WITH_VKF && !OA_WITH_RLS
#error "OA_WITH_LS_STRATEGIES 0 needs OA_WITH_VKF or OA_WITH_RLS (no strategy would be left)"
#endif
#if OA_WITH_VKF_PITCH && !OA_WITH_VKF
#error "OA_WITH_VKF_PITCH needs OA_WITH_VKF (the pitch states are the vehicle filter's)"
#endif

#endif /* OA_CONFIG_H */
