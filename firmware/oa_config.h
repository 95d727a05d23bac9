/*
 * oa_config.h - every build-time option of the oneaxis core, with its default.
 *
 * Override any of them with -D on the compiler line (or a board header included
 * first); nothing else in firmware/ defines a tunable constant. Run-time settings
 * (strategy, window, limit, gain, latency) live in the config structs of their
 * modules and take their defaults from here.
 */
#ifndef OA_CONFIG_H
#define OA_CONFIG_H

/* Accelerometer sample rate, Hz. The thesis samples at 10 Hz (DAQCard-500). */
#ifndef OA_SAMPLE_RATE_HZ
#define OA_SAMPLE_RATE_HZ 10
#endif

/* GPS epoch rate, Hz (NMEA output once a second). */
#ifndef OA_GPS_RATE_HZ
#define OA_GPS_RATE_HZ 1
#endif

/* Accelerometer scale factor Asf, micro-(m/s^2 per volt): 3.92 m/s^2/V (2.5 V/g). */
#ifndef OA_ASF_UMPS2_PER_V
#define OA_ASF_UMPS2_PER_V 3920000
#endif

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

/* Longest NMEA line accepted, bytes including '$' and "*hh" (NMEA's 82 is too short for some receivers). */
#ifndef OA_NMEA_LINE_MAX
#define OA_NMEA_LINE_MAX 96
#endif

/* Accept sentences without "*hh" checksum (0: reject and count). */
#ifndef OA_NMEA_ALLOW_NO_CHECKSUM
#define OA_NMEA_ALLOW_NO_CHECKSUM 0
#endif

/* Longest numeric NMEA field, digits including leading zeros (10^15 fits int64 with room). */
#ifndef OA_NMEA_FIELD_DIGITS_MAX
#define OA_NMEA_FIELD_DIGITS_MAX 15
#endif

/* Consecutive ADC codes at a rail (0 or full scale) before the sampler calls the sensor stuck. */
#ifndef OA_SAMPLER_STUCK_SAMPLES
#define OA_SAMPLER_STUCK_SAMPLES 10
#endif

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

/* Default batch-LS window, s (thesis 4.3 picks 3 s). */
#ifndef OA_LS_WINDOW_DEFAULT_S
#define OA_LS_WINDOW_DEFAULT_S 3
#endif

/* INS history kept for delayed GPS observations, samples (covers latency + one epoch). */
#ifndef OA_DELAY_BUFFER_SAMPLES
#define OA_DELAY_BUFFER_SAMPLES 64
#endif

/* Batch LS: observations kept (a window of N s holds N*rate + 1 epochs, both ends). */
#ifndef OA_LS_EPOCHS_MAX
#define OA_LS_EPOCHS_MAX (OA_LS_WINDOW_MAX_S * OA_GPS_RATE_HZ + 1)
#endif

/* Batch LS: longest span of one solve, ticks; older observations are left out. Bounds the
 * integer moments (sum of k^4 < 2^46) so every product of the solver fits in 128 bits. */
#ifndef OA_LS_SPAN_MAX_TICKS
#define OA_LS_SPAN_MAX_TICKS 1023
#endif

/* Batch LS: iteration bound and convergence threshold |x_hat| <= eps, Q32 LSBs (thesis 3.1.2). */
#ifndef OA_LS_MAX_ITERATIONS
#define OA_LS_MAX_ITERATIONS 8
#endif
#ifndef OA_LS_EPSILON_Q32
#define OA_LS_EPSILON_Q32 4
#endif

/* RLS: forgetting factor lambda, parts per million (0.8: a memory of ~5 epochs, so a 2.5 m/s^2 tilt step is tracked within seconds; docs/estimation.md compares 0.5-0.99). */
#ifndef OA_RLS_LAMBDA_PPM
#define OA_RLS_LAMBDA_PPM 800000
#endif

/* RLS: GPS velocity 1 sigma, mm/s (r = sigma^2, default (0.05 m/s)^2). */
#ifndef OA_RLS_GPS_SIGMA_MMPS
#define OA_RLS_GPS_SIGMA_MMPS 50
#endif

/* RLS: initial 1 sigma of speed (mm/s) and bias (mm/s^2). */
#ifndef OA_RLS_INIT_SPEED_SIGMA_MMPS
#define OA_RLS_INIT_SPEED_SIGMA_MMPS 1000
#endif
#ifndef OA_RLS_INIT_BIAS_SIGMA_MMPS2
#define OA_RLS_INIT_BIAS_SIGMA_MMPS2 1000
#endif

/* Navigation defaults: velocity-difference limit (mm/s) and bias nudge gain (per mille, 1/s). */
#ifndef OA_NAV_LIMIT_MMPS
#define OA_NAV_LIMIT_MMPS 1000
#endif
#ifndef OA_NAV_NUDGE_GAIN_PERMILLE
#define OA_NAV_NUDGE_GAIN_PERMILLE 150
#endif

/* Navigation: bias 1 sigma above which BIAS_UNCONVERGED stays set, mm/s^2. */
#ifndef OA_NAV_BIAS_SIGMA_MAX_MMPS2
#define OA_NAV_BIAS_SIGMA_MAX_MMPS2 100
#endif

/* Output sentence ($POAX) rate, Hz, 1..OA_SAMPLE_RATE_HZ (docs/output.md). */
#ifndef OA_SENTENCE_RATE_HZ
#define OA_SENTENCE_RATE_HZ 10
#endif

/* Decimals of the sentence's distance field, 1..3 (2: centimetres). */
#ifndef OA_SENTENCE_DISTANCE_DECIMALS
#define OA_SENTENCE_DISTANCE_DECIMALS 2
#endif

/* First 11-bit CAN identifier of the output messages; they use base .. base+4. */
#ifndef OA_CAN_BASE_ID
#define OA_CAN_BASE_ID 0x300
#endif

/* Send J1939 PGN 65256 (Vehicle Direction/Speed) as well (0: off). */
#ifndef OA_CAN_J1939_ENABLE
#define OA_CAN_J1939_ENABLE 0
#endif

/* J1939 source address of this node (0..253) and the priority of its PGN 65256 frame. */
#ifndef OA_CAN_J1939_SOURCE_ADDRESS
#define OA_CAN_J1939_SOURCE_ADDRESS 0x80
#endif
#ifndef OA_CAN_J1939_PRIORITY
#define OA_CAN_J1939_PRIORITY 6
#endif

/* The CAN frames' CRC-8 table: 16 entries (two lookups per byte, 16 B of flash) or 256 (one
 * lookup, 256 B). The same CRC either way; 16 by default because flash, not the ~35
 * instructions a frame it costs, is what the board runs short of (docs/performance.md). */
#ifndef OA_CAN_CRC8_TABLE_ENTRIES
#define OA_CAN_CRC8_TABLE_ENTRIES 16
#endif
#if OA_CAN_CRC8_TABLE_ENTRIES != 16 && OA_CAN_CRC8_TABLE_ENTRIES != 256
#error "OA_CAN_CRC8_TABLE_ENTRIES must be 16 or 256"
#endif

/* The app's output scratch buffer, bytes: one $POAX sentence or one raw record line. */
#ifndef OA_APP_OUT_BUF_SIZE
#define OA_APP_OUT_BUF_SIZE 192
#endif

/* Longest sample gap the app fills by holding the last acceleration, samples (10 s). */
#ifndef OA_APP_GAP_FILL_MAX
#define OA_APP_GAP_FILL_MAX 100
#endif

/* Road grade from GPS (oa_grade): standard gravity in micro-m/s^2, the smoother's shift
 * (gain 2^-shift per epoch), the 3-D speed below which the grade is held (mm/s), the
 * steepest plausible grade as sin x 1000, and the longest epoch gap for an altitude rate. */
#ifndef OA_GRAVITY_UMPS2
#define OA_GRAVITY_UMPS2 9806650
#endif
#ifndef OA_GRADE_SMOOTHING_SHIFT
#define OA_GRADE_SMOOTHING_SHIFT 2
#endif
#ifndef OA_GRADE_MIN_SPEED_MMPS
#define OA_GRADE_MIN_SPEED_MMPS 2000
#endif
#ifndef OA_GRADE_MAX_SIN_PERMILLE
#define OA_GRADE_MAX_SIN_PERMILLE 300
#endif
#ifndef OA_GRADE_MAX_ALT_GAP_MS
#define OA_GRADE_MAX_ALT_GAP_MS 2500
#endif

/* The vehicle filter (oa_vkf), the default estimator: GPS speed sigma (mm/s), initial
 * sigmas of speed (mm/s), bias (mm/s^2) and scale error (ppm), the white acceleration noise of
 * a sample (mm/s^2: vibration and the GPS grade's error), the random walks of bias
 * (um/s^2 per sqrt(s)) and scale error (ppm per sqrt(s)), and the physical bounds of bias
 * (mm/s^2: a MEMS offset plus a mount pitched 10 degrees) and scale error (ppm). Tuned on the
 * real drives (docs/estimation.md). */
#ifndef OA_VKF_GPS_SIGMA_MMPS
#define OA_VKF_GPS_SIGMA_MMPS 200
#endif
#ifndef OA_VKF_INIT_SPEED_SIGMA_MMPS
#define OA_VKF_INIT_SPEED_SIGMA_MMPS 1000
#endif
#ifndef OA_VKF_INIT_BIAS_SIGMA_MMPS2
#define OA_VKF_INIT_BIAS_SIGMA_MMPS2 1000
#endif
#ifndef OA_VKF_INIT_SCALE_SIGMA_PPM
#define OA_VKF_INIT_SCALE_SIGMA_PPM 50000
#endif
#ifndef OA_VKF_ACCEL_NOISE_MMPS2
#define OA_VKF_ACCEL_NOISE_MMPS2 950
#endif
#ifndef OA_VKF_BIAS_WALK_UMPS2
#define OA_VKF_BIAS_WALK_UMPS2 3000
#endif
#ifndef OA_VKF_SCALE_WALK_PPM
#define OA_VKF_SCALE_WALK_PPM 1000
#endif
#ifndef OA_VKF_BIAS_MAX_MMPS2
#define OA_VKF_BIAS_MAX_MMPS2 3000
#endif
/* The ultralight profile: bias bound and initial sigma (mm/s^2), and a faster bias walk (um/s^2
 * per sqrt(s)): the thesis' flight showed its bias drifting 0.008 m/s^3 (Table 4.4). */
#ifndef OA_VKF_ULTRALIGHT_BIAS_MAX_MMPS2
#define OA_VKF_ULTRALIGHT_BIAS_MAX_MMPS2 8000
#endif
#ifndef OA_VKF_ULTRALIGHT_INIT_BIAS_SIGMA_MMPS2
#define OA_VKF_ULTRALIGHT_INIT_BIAS_SIGMA_MMPS2 4000
#endif
#ifndef OA_VKF_ULTRALIGHT_BIAS_WALK_UMPS2
#define OA_VKF_ULTRALIGHT_BIAS_WALK_UMPS2 30000
#endif
#ifndef OA_VKF_JUMP_SIGMAS
#define OA_VKF_JUMP_SIGMAS 3
#endif
#ifndef OA_VKF_SCALE_MAX_PPM
#define OA_VKF_SCALE_MAX_PPM 300000
#endif
/* Through an outage the vehicle filter's grade term decays to a level road with this time
 * constant (s x 10; holding a hill's grade is worse than assuming level), and the speed sigma
 * grows with this unknown grade (g sin(grade) 1 sigma, mm/s^2). */
#ifndef OA_VKF_GRADE_DECAY_DS
#define OA_VKF_GRADE_DECAY_DS 50
#endif
#ifndef OA_VKF_COAST_GRADE_SIGMA_MMPS2
#define OA_VKF_COAST_GRADE_SIGMA_MMPS2 300
#endif
/* The vehicle filter's gyro: its bias from the pitch change against the GPS grade's over windows
 * of this length (s), and the pitch change it integrates through an outage leaks away with this
 * time constant (s x 10). */
#ifndef OA_VKF_GYRO_BIAS_WINDOW_S
#define OA_VKF_GYRO_BIAS_WINDOW_S 20
#endif
#ifndef OA_VKF_GYRO_LEAK_DS
#define OA_VKF_GYRO_LEAK_DS 100
#endif
#if OA_VKF_GYRO_BIAS_WINDOW_S < 1 || OA_VKF_GYRO_LEAK_DS < 10
#error "OA_VKF_GYRO_BIAS_WINDOW_S must be at least 1 s and OA_VKF_GYRO_LEAK_DS at least 10 (1 s)"
#endif
#if OA_VKF_GRADE_DECAY_DS < 1
#error "OA_VKF_GRADE_DECAY_DS must be at least 1 (0.1 s)"
#endif

/* The vehicle filter's pitch states (a pitch-rate gyro, gyro_pitch on): the pitch and the gyro's
 * bias join the filter (oa_vkf.h), the gyro propagates the pitch and the GPS grade measures it.
 * Initial sigmas of pitch (urad) and gyro bias (urad/s), their random walks (urad per sqrt(s):
 * the gyro's angle noise and the body pitching it sees; urad/s per sqrt(s): the bias wander),
 * the gyro bias bound (urad/s), the vertical velocity's 1 sigma for PGRMV up and for the GGA
 * altitude rate (mm/s; the grade's sigma is it over the speed, at least 10 m/s), and the gate on
 * a grade innovation (sigmas). Tuned on the real drives (docs/estimation.md). */
#ifndef OA_WITH_VKF_PITCH
#define OA_WITH_VKF_PITCH 1
#endif
#ifndef OA_VKF_INIT_PITCH_SIGMA_URAD
#define OA_VKF_INIT_PITCH_SIGMA_URAD 50000
#endif
#ifndef OA_VKF_INIT_GYRO_BIAS_SIGMA_URADPS
#define OA_VKF_INIT_GYRO_BIAS_SIGMA_URADPS 5000
#endif
#ifndef OA_VKF_PITCH_WALK_URAD
#define OA_VKF_PITCH_WALK_URAD 10000
#endif
#ifndef OA_VKF_GYRO_BIAS_WALK_URADPS
#define OA_VKF_GYRO_BIAS_WALK_URADPS 200
#endif
#ifndef OA_VKF_GYRO_BIAS_MAX_URADPS
#define OA_VKF_GYRO_BIAS_MAX_URADPS 20000
#endif
#ifndef OA_VKF_GRADE_UP_SIGMA_MMPS
#define OA_VKF_GRADE_UP_SIGMA_MMPS 50
#endif
#ifndef OA_VKF_GRADE_ALT_SIGMA_MMPS
#define OA_VKF_GRADE_ALT_SIGMA_MMPS 1000
#endif
/* Standing still (the GPS speed below OA_VKF_STILL_SPEED_MMPS at both ends of an epoch): the
 * pitch did not change, so the gyro's raw rate over the epoch is its bias, 1 sigma
 * OA_VKF_STILL_RATE_SIGMA_URADPS (an idling engine's shake; a zero-rate update). */
#ifndef OA_VKF_STILL_SPEED_MMPS
#define OA_VKF_STILL_SPEED_MMPS 200
#endif
#ifndef OA_VKF_STILL_RATE_SIGMA_URADPS
#define OA_VKF_STILL_RATE_SIGMA_URADPS 5000
#endif
/* With a gyro, the speed sigma through an outage still grows by an acceleration the gyro cannot
 * see (mm/s^2, 1 sigma, in place of OA_VKF_COAST_GRADE_SIGMA_MMPS2): a turn's yaw leaking into a
 * pitch axis mounted a degree off (rtklib-car's gyro: 2.5 %, so 90 degrees of turn tilt it 2.3
 * degrees, 0.38 m/s^2) and the body's squat that the GPS grade never measured. */
#ifndef OA_VKF_GYRO_UNSEEN_MMPS2
#define OA_VKF_GYRO_UNSEEN_MMPS2 400
#endif
#ifndef OA_VKF_GRADE_GATE_SIGMAS
#define OA_VKF_GRADE_GATE_SIGMAS 5
#endif

/* Innovation gate (oa_nav, off by default): a GPS speed whose difference from the INS speed
 * at its tick passes gate_sigmas x sqrt(speed sigma^2 + GPS sigma^2), and the floor (mm/s),
 * is rejected; after OA_NAV_GATE_MAX_REJECTS in a row the next one is taken, so a real
 * change the estimator missed cannot lock GPS out. */
#ifndef OA_NAV_GATE_FLOOR_MMPS
#define OA_NAV_GATE_FLOOR_MMPS 2000
#endif
#ifndef OA_NAV_GATE_MAX_REJECTS
#define OA_NAV_GATE_MAX_REJECTS 1
#endif

/* Road grade from GPS (oa_grade inside oa_app, grade.source != OA_GRADE_OFF): compiled in by
 * default; a board that runs the default configuration (source OFF) builds it out (hal/stm32f2:
 * 0, about 0.8 KiB of flash, the room issue 14's GPS plausibility checks needed) and then
 * oa_app_init refuses a grade source. */
#ifndef OA_WITH_GRADE
#define OA_WITH_GRADE 1
#endif

/* Gyro records waiting for their sample (one per sample; a few samples of slack). */
#ifndef OA_GYRO_RING_SIZE
#define OA_GYRO_RING_SIZE 8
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
/* The vehicle filter (oa_vkf, strategy vehicle): compiled in by default; a board that runs
 * the thesis' default builds it out (hal/stm32f2, until the lean core of issue 16 makes room)
 * and oa_nav_init then refuses the strategy. */
#ifndef OA_WITH_VKF
#define OA_WITH_VKF 1
#endif
#if OA_WITH_VKF_PITCH && !OA_WITH_VKF
#error "OA_WITH_VKF_PITCH needs OA_WITH_VKF"
#endif

/* The thesis' RLS strategy (oa_rls, strategy rls): compiled in by default; the board image,
 * whose default is the vehicle filter, builds it out for the flash budget (hal/stm32f2) and
 * oa_nav_init then refuses the strategy. The other thesis strategies stay on the board. */
#ifndef OA_WITH_RLS
#define OA_WITH_RLS 1
#endif

#ifndef OA_WITH_DR
#define OA_WITH_DR 1
#endif

/* Zero-velocity updates (oa_nav, off by default): stationary when the samples of the last
 * second spread by at most this much (mm/s^2, 1 sigma) and the last GPS speed (or, coasting,
 * the INS speed) is at most OA_NAV_ZUPT_SPEED_MMPS; the speed is then 0 with this sigma. */
#ifndef OA_NAV_ZUPT_ACCEL_SIGMA_MMPS2
#define OA_NAV_ZUPT_ACCEL_SIGMA_MMPS2 50
#endif
#ifndef OA_NAV_ZUPT_SPEED_MMPS
#define OA_NAV_ZUPT_SPEED_MMPS 300
#endif
#ifndef OA_NAV_ZUPT_SIGMA_MMPS
#define OA_NAV_ZUPT_SIGMA_MMPS 20
#endif

/* Scale-factor estimation (oa_asf, issue 9 item 5; off at run time by default). Compiled in
 * only where OA_WITH_ASF_EST is 1: the STM32 board image sets 0 (its 32 KiB flash and 8 KiB
 * RAM are full), the host keeps it. */
#ifndef OA_WITH_ASF_EST
#define OA_WITH_ASF_EST 1
#endif
/* Running sums kept for delayed GPS epochs, ticks (as the navigator's delay buffer). */
#ifndef OA_ASF_HISTORY_TICKS
#define OA_ASF_HISTORY_TICKS OA_DELAY_BUFFER_SAMPLES
#endif
/* Memory of k, epochs (P / lambda with lambda = 1 - 1/memory). */
#ifndef OA_ASF_MEMORY_EPOCHS
#define OA_ASF_MEMORY_EPOCHS 300
#endif
/* 1 sigma of the per-epoch residual dz - u, mm/s (GPS speed noise of two epochs plus one
 * second of sample noise; docs/estimation.md). */
#ifndef OA_ASF_RESID_SIGMA_MMPS
#define OA_ASF_RESID_SIGMA_MMPS 50
#endif
/* Prior 1 sigma of k (per mille) and of the bias (mm/s^2); bias random walk per epoch (mm/s^2). */
#ifndef OA_ASF_INIT_SIGMA_K_PERMILLE
#define OA_ASF_INIT_SIGMA_K_PERMILLE 100
#endif
#ifndef OA_ASF_INIT_SIGMA_BIAS_MMPS2
#define OA_ASF_INIT_SIGMA_BIAS_MMPS2 1000
#endif
#ifndef OA_ASF_BIAS_WALK_MMPS2
#define OA_ASF_BIAS_WALK_MMPS2 20
#endif
/* GPS speed change per second below which an epoch says nothing of k, mm/s^2. */
#ifndef OA_ASF_EXCITATION_MIN_MMPS2
#define OA_ASF_EXCITATION_MIN_MMPS2 200
#endif
/* Bias-jump gate, innovation sigmas; excited epochs and sigma of k (per mille) to report k;
 * epochs farther apart than this (ticks) start a new pair. */
#ifndef OA_ASF_GATE_SIGMAS
#define OA_ASF_GATE_SIGMAS 5
#endif
#ifndef OA_ASF_MIN_UPDATES
#define OA_ASF_MIN_UPDATES 20
#endif
#ifndef OA_ASF_REPORT_SIGMA_MAX_PERMILLE
#define OA_ASF_REPORT_SIGMA_MAX_PERMILLE 50
#endif
#ifndef OA_ASF_MAX_GAP_TICKS
#define OA_ASF_MAX_GAP_TICKS 30
#endif

#endif /* OA_CONFIG_H */
