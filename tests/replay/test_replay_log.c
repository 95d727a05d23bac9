/*
 * test_replay_log.c - the log reader and virtual clock of hal/replay on bad and good input,
 * and the firmware/oa_record encoder read back by the reader (the field-recording path).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "oa_record.h"
#include "oa_replay.h"
#include "oa_replay_log.h"

/* Read all records of text; returns the count or -1 at the first error. */
static int read_all(const char *text, int lenient, oa_replay_log_t *log)
{
    if (oa_replay_log_open_mem(log, "mem.log", text, strlen(text), lenient) != 0) {
        return -1;
    }
    oa_replay_rec_t rec;
    int n = 0, rc;
    while ((rc = oa_replay_log_next(log, &rec)) == 1) {
        n++;
    }
    return rc < 0 ? -1 : n;
}

static void expect_error(const char *text, const char *where, const char *what)
{
    oa_replay_log_t log;
    assert_int_equal(read_all(text, 0, &log), -1);
    if (strstr(log.error, where) == NULL || strstr(log.error, what) == NULL) {
        fail_msg("error '%s' lacks '%s' or '%s'", log.error, where, what);
    }
    oa_replay_log_close(&log);
}

static void test_header_required(void **state)
{
    (void)state;
    expect_error("0 A 0 2048\n", "mem.log:1:", "first line must be '#oneaxis-log 1'");
    expect_error("#oneaxis-log 2\n0 A 0 1\n", "mem.log:1:", "version 2");
}

static void test_each_record_type(void **state)
{
    (void)state;
    const char *text = "#oneaxis-log 1\n# comment\n0 M scenario car-level\n0 A 0 2048\n0 G 0 0102a0ff\n"
                       "0 T 1.5 0.25 -0.2\n5 R 1.4\n10 N $GPGGA,1*00\n10 U 24470d0a\n20 P\n";
    oa_replay_log_t log;
    oa_replay_rec_t rec;
    assert_int_equal(oa_replay_log_open_mem(&log, "mem.log", text, strlen(text), 0), 0);
    assert_int_equal(oa_replay_log_next(&log, &rec), 1);
    assert_int_equal(rec.type, OA_REC_META);
    assert_int_equal(rec.text_len, 8);
    assert_memory_equal(rec.text, "scenario", 8);
    assert_string_equal(rec.value, "car-level");
    assert_int_equal(oa_replay_log_next(&log, &rec), 1);
    assert_int_equal(rec.type, OA_REC_ADC);
    assert_int_equal(rec.code, 2048);
    assert_int_equal(oa_replay_log_next(&log, &rec), 1);
    assert_int_equal(rec.type, OA_REC_GYRO);
    assert_int_equal(rec.nbytes, 4);
    assert_int_equal(rec.bytes[3], 0xff);
    assert_int_equal(oa_replay_log_next(&log, &rec), 1);
    assert_int_equal(rec.type, OA_REC_TRUTH);
    assert_true(rec.speed_mps == 1.5 && rec.distance_m == 0.25 && rec.bias_mps2 == -0.2);
    assert_int_equal(oa_replay_log_next(&log, &rec), 1);
    assert_int_equal(rec.type, OA_REC_REF);
    assert_int_equal(rec.t_us, 5);
    assert_int_equal(oa_replay_log_next(&log, &rec), 1);
    assert_int_equal(rec.type, OA_REC_NMEA);
    assert_int_equal(rec.line, 8);
    assert_int_equal(rec.text_len, strlen("$GPGGA,1*00"));
    assert_int_equal(oa_replay_log_next(&log, &rec), 1);
    assert_int_equal(rec.type, OA_REC_UART);
    assert_int_equal(rec.nbytes, 4);
    assert_int_equal(rec.bytes[0], '$');
    assert_int_equal(oa_replay_log_next(&log, &rec), 1);
    assert_int_equal(rec.type, OA_REC_PPS);
    assert_int_equal(rec.t_us, 20);
    assert_int_equal(oa_replay_log_next(&log, &rec), 0);
    oa_replay_log_close(&log);
}

static void test_bad_records_named_by_line(void **state)
{
    (void)state;
    expect_error("#oneaxis-log 1\n0 A 0 2048\n100 A 1 99999\n", "mem.log:3:", "malformed A record");
    expect_error("#oneaxis-log 1\n0 A 0\n", "mem.log:2:", "malformed A record");
    expect_error("#oneaxis-log 1\nabc A 0 1\n", "mem.log:2:", "malformed record");
    expect_error("#oneaxis-log 1\n0 G 0 0102\n", "mem.log:2:", "malformed G record");
    expect_error("#oneaxis-log 1\n0 T 1.0 nope 0\n", "mem.log:2:", "malformed T record");
    expect_error("#oneaxis-log 1\n0 U 2\n", "mem.log:2:", "malformed U record");
    expect_error("#oneaxis-log 1\n0 P 1\n", "mem.log:2:", "malformed P record");
    expect_error("#oneaxis-log 1\n0 N $GP\tGGA\n", "mem.log:2:", "not printable");
    expect_error("#oneaxis-log 1\n0 A 0 1\n0 Q whatever\n", "mem.log:3:", "unknown record type 'Q'");
    expect_error("#oneaxis-log 1\n200 A 0 1\n100 A 1 1\n", "mem.log:3:", "time goes backwards");
    expect_error("#oneaxis-log 1\n0 A 0 1\n100 A 1 1", "mem.log:3:", "truncated last line");
}

/* Issue 14 item 6: what the reader once let through */
static void test_issue14_bad_input(void **state)
{
    (void)state;
    expect_error("#oneaxis-log 1xyz\n0 A 0 1\n", "mem.log:1:", "bad header line");
    expect_error("#oneaxis-log 1\r0 A 0 1\r100 A 1 1\r", "mem.log:1:", "CR inside it");
    expect_error("#oneaxis-log 1\n0 A 0 1\r100 A 1 1\n", "mem.log:2:", "a CR inside the line");
    expect_error("#oneaxis-log 1\n0 T inf 0 0\n", "mem.log:2:", "malformed T record");
    expect_error("#oneaxis-log 1\n0 T 1 nan 0\n", "mem.log:2:", "malformed T record");
    expect_error("#oneaxis-log 1\n0 R 1e300\n", "mem.log:2:", "malformed R record");
    expect_error("#oneaxis-log 1\n0 T  1 2 3\n", "mem.log:2:", "malformed T record");
    /* the repeat attack: hex read by strtod, a version with leading zeros */
    expect_error("#oneaxis-log 1\n0 T 0x10 0 0\n", "mem.log:2:", "malformed T record");
    expect_error("#oneaxis-log 1\n0 R 0x10\n", "mem.log:2:", "malformed R record");
    expect_error("#oneaxis-log 01\n0 A 0 1\n", "mem.log:1:", "bad version");
    /* a NUL inside a record (strlen-based parsing once stopped there and took "0 A 0 1") */
    static const char nul[] = "#oneaxis-log 1\n0 A 0 1\0garbage\n";
    oa_replay_log_t log;
    oa_replay_rec_t rec;
    assert_int_equal(oa_replay_log_open_mem(&log, "mem.log", nul, sizeof nul - 1, 0), 0);
    assert_int_equal(oa_replay_log_next(&log, &rec), -1);
    assert_non_null(strstr(log.error, "mem.log:2: malformed record: byte 0x00 at column 8"));
    oa_replay_log_close(&log);
    assert_int_equal(oa_replay_log_open_mem(&log, "mem.log", nul, sizeof nul - 1, 1), 0);
    assert_int_equal(oa_replay_log_next(&log, &rec), 0);
    assert_int_equal(log.rejects.malformed, 1);
    oa_replay_log_close(&log);
}

/* Issue 14 item 8: a log of zeros is refused from its first bytes, a record over 4 KB is
 * malformed, a line over 1 MiB without LF ends even a lenient read */
static void test_issue14_long_lines(void **state)
{
    (void)state;
    const size_t big = 2u * OA_REPLAY_SKIP_MAX;
    char *buf = calloc(1, big + 64);
    assert_non_null(buf);
    oa_replay_log_t log;
    oa_replay_rec_t rec;
    assert_int_equal(oa_replay_log_open_mem(&log, "zero.log", buf, big, 1), -1);
    assert_non_null(strstr(log.error, "zero.log:1: not a oneaxis log"));
    oa_replay_log_close(&log);
    memcpy(buf, "#oneaxis-log 1\n", 15);
    assert_int_equal(oa_replay_log_open_mem(&log, "zero.log", buf, big, 1), 0);
    assert_int_equal(oa_replay_log_next(&log, &rec), -1);
    assert_non_null(strstr(log.error, "zero.log:2: a line longer than 1048576 bytes"));
    oa_replay_log_close(&log);
    /* a 5000-byte record, then a good one: strict stops, lenient counts it and reads on */
    memset(buf + 15, 'x', 5000);
    memcpy(buf + 15, "0 M note ", 9);
    memcpy(buf + 5015, "\n0 A 0 7\n", 9);
    assert_int_equal(oa_replay_log_open_mem(&log, "long.log", buf, 5024, 0), 0);
    assert_int_equal(oa_replay_log_next(&log, &rec), -1);
    assert_non_null(strstr(log.error, "long.log:2: malformed record: longer than 4096 bytes"));
    oa_replay_log_close(&log);
    assert_int_equal(oa_replay_log_open_mem(&log, "long.log", buf, 5024, 1), 0);
    assert_int_equal(oa_replay_log_next(&log, &rec), 1);
    assert_int_equal(rec.type, OA_REC_ADC);
    assert_int_equal(rec.code, 7);
    assert_int_equal(rec.line, 3);
    assert_int_equal(log.rejects.malformed, 1);
    oa_replay_log_close(&log);
    /* a comment of 100 000 bytes is still a comment */
    memset(buf + 15, 'c', 100000);
    buf[15] = '#';
    memcpy(buf + 100015, "\n0 A 0 9\n", 9);
    assert_int_equal(oa_replay_log_open_mem(&log, "comment.log", buf, 100024, 0), 0);
    assert_int_equal(oa_replay_log_next(&log, &rec), 1);
    assert_int_equal(rec.code, 9);
    oa_replay_log_close(&log);
    free(buf);
}

static void test_lenient_counts_and_keeps_the_rest(void **state)
{
    (void)state;
    const char *text = "#oneaxis-log 1\n0 A 0 1\n100 A 1 x\n200 Q z\n300 A 2 3\n250 A 3 3\n400 A 4 5\n500 A 5";
    oa_replay_log_t log;
    assert_int_equal(read_all(text, 1, &log), 3);
    assert_int_equal(log.rejects.malformed, 1);
    assert_int_equal(log.rejects.unknown_type, 1);
    assert_int_equal(log.rejects.time_backwards, 1);
    assert_int_equal(log.rejects.truncated, 1);
    assert_int_equal(oa_replay_log_rejected(&log), 4);
    oa_replay_log_close(&log);
}

/* A live record (oneaxis run --record says "M source oneaxis-run") cut mid-line by kill -9 or
 * the ignition: strict mode keeps every whole record, counts the cut one, and ends without an
 * error. Other logs still stop there (test_errors_name_the_line). */
static void test_live_record_cut_tail_is_counted(void **state)
{
    (void)state;
    oa_replay_log_t log;
    const char *cut = "#oneaxis-log 1\n0 M source oneaxis-run\n0 A 0 1\n100000 A 1 2\n200000 A 2";
    assert_int_equal(read_all(cut, 0, &log), 3);
    assert_int_equal(log.rejects.truncated, 1);
    assert_int_equal(oa_replay_log_rejected(&log), 1);
    oa_replay_log_close(&log);
    /* only the last line: a bad record inside a live record is still an error */
    expect_error("#oneaxis-log 1\n0 M source oneaxis-run\n0 A 0\n100000 A 1 2\n", "mem.log:3:", "malformed A");
    /* another source is not a live record */
    expect_error("#oneaxis-log 1\n0 M source nmea-csv x\n0 A 0 1\n100 A 1", "mem.log:4:", "truncated last line");
}

static void test_missing_file(void **state)
{
    (void)state;
    oa_replay_log_t log;
    assert_int_equal(oa_replay_log_open(&log, "/nonexistent/x.log", 0), -1);
    assert_non_null(strstr(log.error, "/nonexistent/x.log: No such file"));
    oa_replay_log_close(&log);
}

/* ---- the clock: order of events and outages ---- */
typedef struct {
    char trace[512];
    size_t n;
    uint32_t pending;
} trace_t;

static void t_adc(void *ctx, uint16_t code, uint32_t index)
{
    trace_t *t = ctx;
    (void)code;
    t->n += (size_t)snprintf(t->trace + t->n, sizeof t->trace - t->n, "A%u ", (unsigned)index);
    t->pending = 2;
}

static void t_uart(void *ctx, uint8_t b)
{
    trace_t *t = ctx;
    if (b == '\n') {
        t->n += (size_t)snprintf(t->trace + t->n, sizeof t->trace - t->n, "LF ");
    }
    t->pending = 1;
}

static uint32_t t_poll(void *ctx)
{
    trace_t *t = ctx;
    if (t->pending > 0) {
        t->pending--;
        return 1;
    }
    return 0;
}

static void test_clock_order_and_outage(void **state)
{
    (void)state;
    const char *text = "#oneaxis-log 1\n0 A 0 1\n0 T 0 0 0\n50 N $A\n100 A 1 1\n150 N $B\n200 A 2 1\n250 U 0a\n";
    oa_replay_log_t log;
    trace_t tr = {{0}, 0, 0};
    oa_replay_sink_t sink = {&tr, t_adc, t_uart, t_poll, NULL, NULL, NULL};
    oa_replay_config_t cfg;
    oa_replay_stats_t st;
    oa_replay_interval_t out = {120, 180};
    oa_replay_default_config(&cfg);
    cfg.outages = &out;
    cfg.n_outages = 1;
    assert_int_equal(oa_replay_log_open_mem(&log, "mem.log", text, strlen(text), 0), 0);
    assert_int_equal(oa_replay_run(&log, &cfg, &sink, &st), 0);
    assert_string_equal(tr.trace, "A0 LF A1 A2 LF ");
    assert_int_equal(st.adc_samples, 3);
    assert_int_equal(st.nmea_lines, 2);
    assert_int_equal(st.nmea_dropped, 1);
    assert_int_equal(st.truth_records, 1);
    /* every event drained: A -> 2 busy polls + 1 idle; lines and U -> 1 busy + 1 idle */
    assert_int_equal(st.polls, 3 * 3 + 2 * 2);
    assert_int_equal(st.poll_limit_hits, 0);
    oa_replay_log_close(&log);
}

/* ---- firmware/oa_record output read back by the reader ---- */
static void test_record_roundtrip(void **state)
{
    (void)state;
    oa_record_t rec;
    oa_record_config_t cfg;
    char buf[4096], line[OA_RECORD_LINE_MAX];
    size_t len = 0, n;
    oa_record_default_config(&cfg);
    assert_int_equal(oa_record_init(&rec, &cfg), OA_OK);
    assert_int_equal(oa_record_header(&rec, line, sizeof line, &n), OA_OK);
    memcpy(buf + len, line, n), len += n;
    const char *gga = "$GPGGA,032000,2259.8008,N,12013.1000,E,1,08,1.1,39.7,M,18.3,M,,*70";
    for (uint32_t i = 0; i < 30; i++) {
        if (i == 20) { /* a line whose LF came after 20 samples */
            assert_int_equal(oa_record_nmea(&rec, 20, gga, strlen(gga), line, sizeof line, &n), OA_OK);
            memcpy(buf + len, line, n), len += n;
        }
        assert_int_equal(oa_record_adc(&rec, i, (uint16_t)(2000 + i), line, sizeof line, &n), OA_OK);
        memcpy(buf + len, line, n), len += n;
    }
    oa_replay_log_t log;
    oa_replay_rec_t r;
    assert_int_equal(oa_replay_log_open_mem(&log, "rec.log", buf, len, 0), 0);
    uint32_t adc = 0;
    int seen_nmea = 0;
    while (oa_replay_log_next(&log, &r) == 1) {
        if (r.type == OA_REC_ADC) {
            assert_int_equal(r.index, adc);
            assert_int_equal(r.code, 2000 + adc);
            assert_int_equal(r.t_us, (uint64_t)adc * (1000000u / OA_SAMPLE_RATE_HZ));
            adc++;
        } else {
            assert_int_equal(r.type, OA_REC_NMEA);
            assert_int_equal(adc, 20); /* before sample 20, after sample 19: the same receive tick */
            assert_int_equal(r.text_len, strlen(gga));
            assert_memory_equal(r.text, gga, r.text_len);
            seen_nmea = 1;
        }
    }
    assert_int_equal(adc, 30);
    assert_true(seen_nmea);
    assert_int_equal(oa_replay_log_rejected(&log), 0);
    oa_replay_log_close(&log);
}

/* The reader's fast decimal path (digits -> integer / 10^k) against strtod, bit for bit, on
 * every form a T or R value takes: the simulator's %.4f, few and many digits (16 and more go
 * to strtod), signs, -0, leading zeros, "5." and ".5", exponents; and what strtod refuses
 * stays refused. The values are the same doubles, so every figure of a replay is too. */
static void test_decimal_fast_path_is_strtod(void **state)
{
    (void)state;
    static const char *const fixed[] = {"0", "-0", "+0", "-0.0000", "0.0000", "5.", ".5", "-.5", "+.5", "007.250",
                                        "123456789012345", "1234567890123456", "0.1", "0.3", "2.675", "1e3",
                                        "-1.5E-3", "999999999.9999", "1000000000", "-1000000000", "0.000000000000001",
                                        "0.0000000000000001", "33.3333", "1.0000000000000002"};
    char text[256];
    uint64_t rng = 0x2545F4914F6CDD1Dull;
    for (unsigned i = 0; i < 20000u + sizeof fixed / sizeof fixed[0]; i++) {
        char num[64];
        if (i < sizeof fixed / sizeof fixed[0]) {
            snprintf(num, sizeof num, "%s", fixed[i]);
        } else {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            /* 1..18 digits with the point anywhere (or none), either sign */
            unsigned nd = 1u + (unsigned)(rng % 18u), point = (unsigned)((rng >> 8) % (nd + 2u));
            size_t k = 0;
            if ((rng >> 16) & 1u) {
                num[k++] = '-';
            }
            uint64_t d = rng >> 20;
            for (unsigned j = 0; j < nd; j++) {
                if (j == point) {
                    num[k++] = '.';
                }
                num[k++] = (char)('0' + (int)(d % 10u));
                d = d / 10u + (uint64_t)j * 7u;
            }
            num[k] = '\0';
        }
        char *end;
        double want = strtod(num, &end);
        int ok = *end == '\0' && end != num && want <= 1e9 && want >= -1e9;
        snprintf(text, sizeof text, "#oneaxis-log 1\n0 T %s 0 %s\n0 R %s\n", num, num, num);
        oa_replay_log_t log;
        oa_replay_rec_t rec;
        assert_int_equal(oa_replay_log_open_mem(&log, "mem.log", text, strlen(text), 0), 0);
        int rc = oa_replay_log_next(&log, &rec);
        if (!ok) {
            if (rc != -1) {
                fail_msg("'%s' read as %.17g, strtod refuses it or it is beyond 1e9", num, rec.speed_mps);
            }
            oa_replay_log_close(&log);
            continue;
        }
        assert_int_equal(rc, 1);
        if (memcmp(&rec.speed_mps, &want, sizeof want) != 0 || memcmp(&rec.bias_mps2, &want, sizeof want) != 0) {
            fail_msg("'%s': the reader %.17g, strtod %.17g", num, rec.speed_mps, want);
        }
        assert_int_equal(oa_replay_log_next(&log, &rec), 1);
        if (memcmp(&rec.speed_mps, &want, sizeof want) != 0) {
            fail_msg("R '%s': the reader %.17g, strtod %.17g", num, rec.speed_mps, want);
        }
        oa_replay_log_close(&log);
    }
}

/* keep_comments (the fault injector's mode): comments come out as records, in file order, and
 * every record carries its whole line as read (CR LF stripped) for a writer that passes it on;
 * a comment too long to keep whole is an error, not a cut comment. */
static void test_keep_comments_and_whole_lines(void **state)
{
    (void)state;
    const char *text = "#oneaxis-log 1\n# made by hand\r\n0 M accel adc_bits=10\n\n5 A 0 17\r\n# after\n7 P\n";
    oa_replay_log_t log;
    oa_replay_rec_t rec;
    assert_int_equal(oa_replay_log_open_mem(&log, "mem.log", text, strlen(text), 0), 0);
    log.keep_comments = 1;
    static const struct {
        int type;
        const char *line;
    } want[] = {{OA_REC_COMMENT, "# made by hand"}, {OA_REC_META, "0 M accel adc_bits=10"},
                {OA_REC_ADC, "5 A 0 17"},         {OA_REC_COMMENT, "# after"},
                {OA_REC_PPS, "7 P"}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        assert_int_equal(oa_replay_log_next(&log, &rec), 1);
        assert_int_equal(rec.type, want[i].type);
        assert_int_equal(rec.record_len, strlen(want[i].line));
        assert_memory_equal(rec.record, want[i].line, rec.record_len);
    }
    assert_int_equal(oa_replay_log_next(&log, &rec), 0);
    assert_int_equal(log.records, 3); /* comments are not records of the log */
    oa_replay_log_close(&log);

    /* without it (a replay) the same log has no comment records */
    assert_int_equal(read_all(text, 0, &log), 3);
    oa_replay_log_close(&log);

    static char big[OA_REPLAY_LINE_MAX + 64];
    memset(big, 'c', sizeof big);
    memcpy(big, "#oneaxis-log 1\n#", 16);
    memcpy(big + sizeof big - 10, "\n0 A 0 1\n", 10); /* the NUL included */
    assert_int_equal(read_all(big, 0, &log), 1);      /* skipped when comments are not kept */
    oa_replay_log_close(&log);
    assert_int_equal(oa_replay_log_open_mem(&log, "mem.log", big, strlen(big), 0), 0);
    log.keep_comments = 1;
    assert_int_equal(oa_replay_log_next(&log, &rec), -1);
    assert_non_null(strstr(log.error, "mem.log:2: a comment line longer than 4096 bytes"));
    oa_replay_log_close(&log);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_header_required),
        cmocka_unit_test(test_each_record_type),
        cmocka_unit_test(test_bad_records_named_by_line),
        cmocka_unit_test(test_lenient_counts_and_keeps_the_rest),
        cmocka_unit_test(test_issue14_bad_input),
        cmocka_unit_test(test_issue14_long_lines),
        cmocka_unit_test(test_live_record_cut_tail_is_counted),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_clock_order_and_outage),
        cmocka_unit_test(test_record_roundtrip),
        cmocka_unit_test(test_decimal_fast_path_is_strtod),
        cmocka_unit_test(test_keep_comments_and_whole_lines),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
