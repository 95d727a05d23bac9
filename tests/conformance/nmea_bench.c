/*
 * nmea_bench.c - printed benchmark of the NMEA input path on a real drive: the whole file
 * in memory, fed byte by byte through oa_line -> oa_nmea -> oa_align, repeated; prints
 * host ns per byte and per sentence and the RAM each handle takes. No timed asserts: the
 * figures are for docs/nmea.md. Fails only if the file cannot be read or yields nothing.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "oa_align.h"
#include "oa_input.h"
#include "oa_line.h"
#include "oa_nmea.h"
#include "oa_ring.h"

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: nmea_bench FILE\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "rb");
    if (f == NULL) {
        perror(argv[1]);
        return 1;
    }
    static unsigned char data[4 << 20];
    size_t n = fread(data, 1, sizeof data, f);
    fclose(f);
    const int reps = 5;
    static char buf[OA_NMEA_LINE_MAX + 1];
    unsigned long sentences = 0, epochs = 0;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (int r = 0; r < reps; r++) {
        oa_line_t reader;
        oa_nmea_t parser;
        oa_align_t align;
        const oa_input_t chain = {&reader, buf, sizeof buf, &parser, &align}; /* the core's set-up */
        if (oa_input_init(&chain, NULL, NULL, NULL, 0) != OA_OK) {
            return 1;
        }
        oa_gps_obs_t obs;
        for (size_t i = 0; i < n; i++) {
            if (oa_line_feed(&reader, data[i]) == OA_LINE_SENTENCE) {
                size_t len;
                const char *s = oa_line_sentence(&reader, &len);
                oa_nmea_sentence_t out;
                sentences++;
                if (oa_nmea_parse(&parser, s, len, &out) == OA_OK && oa_align_sentence(&align, &out, 0, &obs) == 1) {
                    epochs++;
                }
            }
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double ns = (double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec);
    if (sentences == 0) {
        fprintf(stderr, "no sentences in %s\n", argv[1]);
        return 1;
    }
    printf("nmea_bench: %zu bytes x %d reps, %lu sentences, %lu epochs per rep\n", n, reps, sentences / reps,
           epochs / reps);
    printf("nmea_bench: host %.1f ns/byte, %.0f ns/sentence (line + parse + align; clock_gettime, this machine)\n",
           ns / ((double)n * reps), ns / (double)sentences);
    printf("nmea_bench: RAM sizeof oa_line_t=%zu (+ line buffer %d) oa_nmea_t=%zu oa_align_t=%zu "
           "oa_nmea_sentence_t=%zu oa_gps_obs_t=%zu oa_ring_t=%zu (host, LP64)\n",
           sizeof(oa_line_t), OA_NMEA_LINE_MAX + 1, sizeof(oa_nmea_t), sizeof(oa_align_t), sizeof(oa_nmea_sentence_t),
           sizeof(oa_gps_obs_t), sizeof(oa_ring_t));
    return 0;
}
