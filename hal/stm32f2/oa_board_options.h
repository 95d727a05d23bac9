/*
 * oa_board_options.h - the STM32F205RF board's core options (32 KB flash, 8 KB RAM budget).
 *
 * Read first by firmware/oa_config.h (OA_OPTIONS_FILE, set by CMake from the cache variable
 * ONEAXIS_OPTIONS_HEADER, which the cortex-m3 build defaults to this file), so every value here
 * wins over oa_config.h's and the modules' defaults; a -D on the compiler line still wins over
 * this file (each value is #ifndef'd). Anything not named here is the host's default. The
 * host-board preset builds the host unit tests with this file, so they run with these values.
 */
#ifndef OA_BOARD_OPTIONS_H
#define OA_BOARD_OPTIONS_H

/* The GPS byte ring holds 256 bytes = 267 ms at 9600 baud, far more than the main loop's
 * longest pass (an LS epoch, ~1.5 ms at 120 MHz), instead of 1024. */
#ifndef OA_UART_RING_SIZE
#define OA_UART_RING_SIZE 256
#endif

/* The sample ring holds 8 samples (0.8 s at 10 Hz) instead of 32: the main loop takes a sample
 * every pass and its longest pass is that ~1.5 ms epoch, so one slot is ever in use (the HIL
 * image pushes one and polls until idle); 192 B of RAM. */
#ifndef OA_ADC_RING_SIZE
#define OA_ADC_RING_SIZE 8
#endif

/* LS windows up to 10 s instead of 60 (thesis and board default: 3 s): the epoch ring (24 B per
 * epoch) holds 11 epochs, 1.2 KB less. A solve uses only the newest window's epochs, so results
 * equal the host's for any window the board accepts (oa_nav_init refuses a longer one:
 * OA_ERR_INVAL).
 * OA_DELAY_BUFFER_SAMPLES stays at the host's 64: an epoch is applied when the next second's
 * first sentence closes it, 10 ticks after it opened, so its GPS speed is latency (20) + 10 = 30
 * ticks old, and 40 after one skipped second; 32 would reject that one where the host accepts
 * it (docs/firmware.md). */
#ifndef OA_LS_WINDOW_MAX_S
#define OA_LS_WINDOW_MAX_S 10
#endif

/* No dead-reckoned position output (oa_dr): oa_app_init refuses dr_output on the board. */
#ifndef OA_WITH_DR
#define OA_WITH_DR 0
#endif

/* No GPS latency estimation (oa_latency: 598 B of flash, 340 B of RAM): oa_app_init refuses
 * latency_est on the board. */
#ifndef OA_WITH_LATENCY_EST
#define OA_WITH_LATENCY_EST 0
#endif

/* No scale-factor estimator (oa_asf): its history and state (680 B RAM, 2 KB flash) do not fit;
 * oa_app_init refuses asf_est on the board (docs/firmware.md). */
#ifndef OA_WITH_ASF_EST
#define OA_WITH_ASF_EST 0
#endif

/* No pitch states in the vehicle filter: the board has no gyro input (hal/stm32f2 feeds no G
 * records), and the raw-angle history is 512 B of RAM; oa_app_init refuses gyro_pitch with the
 * vehicle filter on it. */
#ifndef OA_WITH_VKF_PITCH
#define OA_WITH_VKF_PITCH 0
#endif

/* No init-error detail (oa_init_error_t): the board has no console to print it, and the module
 * and field names and their fills would not fit (measured: oneaxis.elf 36 740 B of flash with
 * them, 31 872 B without, 32 768 B budget); its inits return the bare OA_ERR_INVAL. */
#ifndef OA_WITH_INIT_DETAIL
#define OA_WITH_INIT_DETAIL 0
#endif

/* The vehicle filter and the GPS grade it needs, the board's default estimator; the thesis' RLS
 * strategy is built out to make room for them (2.5 KB; the LS strategies go too, below).
 * OA_WITH_VKF 0 (cmake -DSTM32_WITH_VKF=0, which passes -DOA_WITH_VKF=0) builds the filter and
 * the grade out and RLS back in: the thesis' baseline is then the board's default. */
#ifndef OA_WITH_VKF
#define OA_WITH_VKF 1
#endif
#ifndef OA_WITH_GRADE
#define OA_WITH_GRADE OA_WITH_VKF
#endif
#ifndef OA_WITH_RLS
#if OA_WITH_VKF
#define OA_WITH_RLS 0
#else
#define OA_WITH_RLS 1
#endif
#endif


/* The thesis' LS strategies (window, open-loop, limit*) are built out beside RLS when the
 * vehicle filter is in: the board runs the vehicle filter, and the ~3 KB of the LS solve pay
 * for the exact word-at-a-time division (oa_fix) that the vehicle filter and the alignment
 * spend most of an epoch in. The thesis is reproduced by the host's replay (every strategy). */
#ifndef OA_WITH_LS_STRATEGIES
#if OA_WITH_VKF
#define OA_WITH_LS_STRATEGIES 0
#else
#define OA_WITH_LS_STRATEGIES 1
#endif
#endif

#endif /* OA_BOARD_OPTIONS_H */
