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

#endif /* OA_CONFIG_H */
