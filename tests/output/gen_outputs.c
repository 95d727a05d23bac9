/*
 * gen_outputs - run the real output encoders over a deterministic sequence of solutions
 * and write what they produced next to what they were given, for decoders to compare:
 *
 *   OUTDIR/frames.log        candump -L lines: "(1700000000.000000) vcan0 300#0102..."
 *   OUTDIR/frames.jsonl      per frame: id, and the input of every data signal by DBC name
 *                            ({"q32": n} for a Q31.32 value, {"int": n} for a count)
 *   OUTDIR/sentences.nmea    $POAX sentences, CRLF-terminated
 *   OUTDIR/sentences.jsonl   per sentence: the solution fields it was made from
 *
 * The sequence: first every boundary value of every signal and field (limit, limit + 1 LSB,
 * negated, zero, +-1 Q32 LSB, the Q32 extremes, a J1939 rounding tie) held for one second
 * each, then pseudo-random seconds whose magnitudes span 2^-32 .. 2^31 (log-uniform), so
 * each signal is seen in range, at its ends and saturated, positive and negative.
 *
 * Usage: gen_outputs OUTDIR [random_seconds [base_id [j1939_source_address]]]
 * (defaults: 60 s, the oa_config.h base and address)
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "oa_can.h"
#include "oa_fix.h"
#include "oa_sentence.h"

#define BASE_TIME_S 1700000000u

static uint64_t rng_state = 0x9E3779B97F4A7C15u;

static uint64_t rng_next(void)
{
    /* xorshift64*: deterministic, no libc rand() differences between machines */
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * 0x2545F4914F6CDD1Du;
}

/* A Q32 of log-uniform magnitude (2^-32 .. 2^31) and random sign. */
static oa_q32_t rng_q32(void)
{
    unsigned shift = (unsigned)(rng_next() % 63u); /* 1 + shift <= 63 */
    int64_t mag = (int64_t)(rng_next() >> (1u + shift));
    return (rng_next() & 1u) != 0u ? -mag : mag;
}

/* A count of log-uniform magnitude 0 .. 2^32-1. */
static uint32_t rng_count(void)
{
    unsigned shift = (unsigned)(rng_next() % 33u);
    return shift >= 32u ? 0u : (uint32_t)(rng_next() >> 32) >> shift;
}

/* The boundary values, as Q32: each limit (in units of its last decimal) and one past it. */
static size_t boundary_values(oa_q32_t *out, size_t cap)
{
    static const struct {
        int64_t limit;
        uint8_t decimals;
    } limits[] = {
        {8388607, 3},    /* Motion_Speed int24 0.001 */
        {999999, 3},     /* sentence speed, sigma */
        {32767, 3},      /* Motion_Accel int16 0.001 */
        {2147483647, 2}, /* Distance_Distance int32 0.01 */
        {999999999, 2},  /* sentence distance, 2 decimals */
        {99999999, 1},   /* sentence distance, 1 decimal */
        {131070, 0},     /* Distance_DistanceSigma uint16 2 m: 131 071 rounds to raw 65 536 */
        {524287, 4},     /* Estimator_Bias int20 0.0001 */
        {999999, 4},     /* sentence bias */
        {65535, 3},      /* Estimator_SpeedSigma uint16 0.001 */
        {524287, 3},     /* Aiding_GpsSpeed int20 0.001 */
        {1023, 4},       /* Aiding_BiasRate int11 0.0001 */
        {2509961, 4},    /* 250.9961 km/h / 3.6, the J1939 SPN 517 top, near 69.72 m/s */
    };
    size_t n = 0;
    for (size_t i = 0; i < sizeof limits / sizeof limits[0]; i++) {
        for (int64_t delta = 0; delta <= 1; delta++) {
            uint32_t flags = 0;
            oa_q32_t q = oa_q32_from_decimal(limits[i].limit + delta, limits[i].decimals, &flags);
            if (n + 2u <= cap) {
                out[n++] = q;
                out[n++] = -q;
            }
        }
    }
    /* exactly 4.5 raw units of SPN 517 (5 * 2^22 * 9216 / 10 / 2^32 = 4.5): a rounding tie */
    const oa_q32_t specials[] = {0, 1, -1, OA_Q32_MAX, OA_Q32_MIN, (oa_q32_t)5 << 22, -((oa_q32_t)5 << 22)};
    for (size_t i = 0; i < sizeof specials / sizeof specials[0] && n < cap; i++) {
        out[n++] = specials[i];
    }
    return n;
}

static const uint32_t count_boundaries[] = {0u,      1u,      255u,    256u,    4095u,     4096u,
                                           65535u,  65536u,  131071u, 131072u, UINT32_MAX};

static void write_frame(FILE *log, FILE *js, uint32_t tick, const oa_can_frame_t *f)
{
    fprintf(log, "(%u.%06u) vcan0 ", BASE_TIME_S + tick / 10u, (tick % 10u) * 100000u);
    fprintf(log, f->extended ? "%08" PRIX32 "#" : "%03" PRIX32 "#", f->id);
    for (unsigned i = 0; i < f->dlc; i++) {
        fprintf(log, "%02X", f->data[i]);
    }
    fputc('\n', log);
    fprintf(js, "{\"tick\": %" PRIu32 ", \"id\": %" PRIu32 ", \"extended\": %u, \"values\": {", tick, f->id,
            (unsigned)f->extended);
}

static void js_q32(FILE *js, const char *name, oa_q32_t q, int first)
{
    fprintf(js, "%s\"%s\": {\"q32\": %" PRId64 "}", first ? "" : ", ", name, q);
}

static void js_int(FILE *js, const char *name, uint32_t v, int first)
{
    fprintf(js, "%s\"%s\": {\"int\": %" PRIu32 "}", first ? "" : ", ", name, v);
}

static int check(oa_err_t err, const char *what)
{
    if (err != OA_OK) {
        fprintf(stderr, "gen_outputs: %s failed: %d\n", what, (int)err);
        exit(1);
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: gen_outputs OUTDIR [random_seconds [base_id [j1939_source_address]]]\n");
        return 2;
    }
    unsigned random_seconds = argc > 2 ? (unsigned)strtoul(argv[2], NULL, 10) : 60u;
    char path[4096];
    FILE *files[4];
    const char *names[4] = {"frames.log", "frames.jsonl", "sentences.nmea", "sentences.jsonl"};
    for (int i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "%s/%s", argv[1], names[i]);
        files[i] = fopen(path, "wb");
        if (files[i] == NULL) {
            perror(path);
            return 1;
        }
    }
    FILE *log = files[0], *fjs = files[1], *nmea = files[2], *sjs = files[3];

    oa_can_config_t ccfg;
    oa_can_default_config(&ccfg);
    ccfg.j1939 = true;
    if (argc > 3) {
        ccfg.base_id = (uint16_t)strtoul(argv[3], NULL, 0);
    }
    if (argc > 4) {
        ccfg.j1939_source_address = (uint8_t)strtoul(argv[4], NULL, 0);
    }
    oa_can_t can;
    check(oa_can_init(&can, &ccfg), "oa_can_init");

    oa_sentence_t sent[3];
    for (uint8_t d = 1; d <= 3; d++) {
        oa_sentence_config_t scfg;
        oa_sentence_default_config(&scfg);
        scfg.distance_decimals = d;
        check(oa_sentence_init(&sent[d - 1u], &scfg), "oa_sentence_init");
    }

    oa_q32_t bvals[64];
    size_t nb = boundary_values(bvals, sizeof bvals / sizeof bvals[0]);
    size_t ncb = sizeof count_boundaries / sizeof count_boundaries[0];
    uint32_t seconds = (uint32_t)nb + random_seconds;
    uint32_t frames = 0, sentences = 0;

    for (uint32_t tick = 0; tick < seconds * 10u; tick++) {
        uint32_t second = tick / 10u;
        oa_solution_t sol;
        oa_can_diag_t diag;
        memset(&sol, 0, sizeof sol);
        sol.tick = tick;
        if (second < nb) {
            /* boundary second: every value field gets the same boundary value */
            oa_q32_t v = bvals[second];
            sol.speed_mps = sol.distance_m = sol.accel_mps2 = sol.bias_mps2 = v;
            sol.bias_rate_mps3 = sol.speed_sigma_mps = sol.distance_sigma_m = sol.gps_speed_mps = v;
            uint32_t c = count_boundaries[second % ncb];
            sol.resets = sol.epochs = c;
            diag.rejected_lines = diag.ring_overruns = diag.sample_gaps = c;
            diag.can_send_failures = diag.gps_rejected = c;
            sol.status = (uint32_t)(second % 2u == 0u ? second & 0xFFu : (second << 8) | 0x01u);
            const uint32_t utcs[] = {UINT32_MAX, 0u, 86399999u, 86400000u, 45296789u};
            sol.utc_ms = utcs[second % 5u];
        } else {
            sol.speed_mps = rng_q32();
            sol.distance_m = rng_q32();
            sol.accel_mps2 = rng_q32();
            sol.bias_mps2 = rng_q32();
            sol.bias_rate_mps3 = rng_q32();
            sol.speed_sigma_mps = rng_q32();
            sol.distance_sigma_m = rng_q32();
            sol.gps_speed_mps = rng_q32();
            sol.resets = rng_count();
            sol.epochs = (rng_next() % 8u) == 0u ? 0u : rng_count();
            sol.status = (rng_next() % 8u) == 0u ? (uint32_t)rng_next() : (uint32_t)(rng_next() & 0xFFu);
            sol.utc_ms = (rng_next() % 10u) == 0u ? UINT32_MAX : (uint32_t)(rng_next() % 86400000u);
            diag.rejected_lines = rng_count();
            diag.ring_overruns = rng_count();
            diag.sample_gaps = rng_count();
            diag.can_send_failures = rng_count();
            diag.gps_rejected = rng_count();
        }

        oa_can_frame_t f;
        check(oa_can_pack_motion(&can, &sol, &f), "pack_motion");
        write_frame(log, fjs, tick, &f);
        js_q32(fjs, "Motion_Speed", sol.speed_mps, 1);
        js_q32(fjs, "Motion_Accel", sol.accel_mps2, 0);
        js_int(fjs, "Motion_Status", sol.status, 0);
        fprintf(fjs, "}}\n");
        check(oa_can_pack_distance(&can, &sol, &f), "pack_distance");
        write_frame(log, fjs, tick, &f);
        js_q32(fjs, "Distance_Distance", sol.distance_m, 1);
        js_q32(fjs, "Distance_DistanceSigma", sol.distance_sigma_m, 0);
        fprintf(fjs, "}}\n");
        check(oa_can_pack_j1939_vds(&can, &sol, &f), "pack_j1939_vds");
        write_frame(log, fjs, tick, &f);
        js_q32(fjs, "VDS_NavigationBasedVehicleSpeed", sol.speed_mps, 1);
        fprintf(fjs, "}}\n");
        frames += 3;
        if (tick % 10u == 0u) {
            check(oa_can_pack_estimator(&can, &sol, &f), "pack_estimator");
            write_frame(log, fjs, tick, &f);
            js_q32(fjs, "Estimator_Bias", sol.bias_mps2, 1);
            js_q32(fjs, "Estimator_SpeedSigma", sol.speed_sigma_mps, 0);
            js_int(fjs, "Estimator_Resets", sol.resets, 0);
            fprintf(fjs, "}}\n");
            check(oa_can_pack_aiding(&can, &sol, &f), "pack_aiding");
            write_frame(log, fjs, tick, &f);
            js_q32(fjs, "Aiding_GpsSpeed", sol.gps_speed_mps, 1);
            js_int(fjs, "Aiding_Epochs", sol.epochs, 0);
            js_q32(fjs, "Aiding_BiasRate", sol.bias_rate_mps3, 0);
            fprintf(fjs, "}}\n");
            check(oa_can_pack_diag(&can, &diag, &f), "pack_diag");
            write_frame(log, fjs, tick, &f);
            js_int(fjs, "Diag_RejectedLines", diag.rejected_lines, 1);
            js_int(fjs, "Diag_RingOverruns", diag.ring_overruns, 0);
            js_int(fjs, "Diag_SampleGaps", diag.sample_gaps, 0);
            js_int(fjs, "Diag_CanSendFailures", diag.can_send_failures, 0);
            js_int(fjs, "Diag_GpsRejected", diag.gps_rejected, 0);
            fprintf(fjs, "}}\n");
            frames += 3;
        }

        /* one sentence per tick, cycling the distance decimals 1..3 */
        unsigned d = tick % 3u;
        char buf[OA_SENTENCE_BUF_SIZE];
        size_t len = oa_sentence_encode(&sent[d], &sol, buf, sizeof buf);
        if (len == 0u) {
            fprintf(stderr, "gen_outputs: oa_sentence_encode refused tick %" PRIu32 "\n", tick);
            return 1;
        }
        fwrite(buf, 1, len, nmea);
        fprintf(sjs,
                "{\"tick\": %" PRIu32 ", \"distance_decimals\": %u, \"utc_ms\": %" PRIu32
                ", \"speed_q32\": %" PRId64 ", \"distance_q32\": %" PRId64 ", \"bias_q32\": %" PRId64
                ", \"speed_sigma_q32\": %" PRId64 ", \"status\": %" PRIu32 ", \"resets\": %" PRIu32
                ", \"epochs\": %" PRIu32 "}\n",
                tick, d + 1u, sol.utc_ms, sol.speed_mps, sol.distance_m, sol.bias_mps2, sol.speed_sigma_mps,
                sol.status, sol.resets, sol.epochs);
        sentences++;
    }
    for (int i = 0; i < 4; i++) {
        if (fclose(files[i]) != 0) {
            perror(names[i]);
            return 1;
        }
    }
    printf("gen_outputs: ticks=%" PRIu32 " frames=%" PRIu32 " saturated_frames=%" PRIu32
           " sentences=%" PRIu32 " clamped_fields=%" PRIu32 "\n",
           seconds * 10u, frames, can.saturated_frames, sentences,
           sent[0].clamped_fields + sent[1].clamped_fields + sent[2].clamped_fields);
    return 0;
}
