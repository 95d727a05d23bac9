/*
 * test_lib_fault.c - the fault injector (tools/oneaxis/lib_fault.h) through its public functions:
 * each kind applied to a small simulated log (40 s of car-level, lib_sim's public writer), the
 * output compared record by record with the input: exactly the lines the kind should change
 * (worked out here from the input, with the test's own NMEA field and checksum code), the
 * counts it reports, and the random kinds reproducible for a seed. Defaults against the table
 * of docs/reliability.md.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "lib_fault.h"
#include "lib_sim.h"

/* ---- the test's own view of a log: records split into stamp, type and body ---- */

typedef struct {
    uint64_t t_us;
    char type; /* 0: header or comment line */
    char body[600];
} rec_t;

typedef struct {
    rec_t *r;
    size_t n;
} recs_t;

static recs_t split(const char *text, size_t len)
{
    recs_t out = {calloc(len / 8 + 16, sizeof(rec_t)), 0};
    assert_non_null(out.r);
    const char *p = text, *end = text + len;
    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        assert_non_null(nl); /* every line ends in LF */
        size_t l = (size_t)(nl - p);
        rec_t *r = &out.r[out.n++];
        assert_true(l < sizeof r->body);
        if (p[0] == '#') {
            r->type = 0;
            memcpy(r->body, p, l);
        } else {
            char *after;
            r->t_us = strtoull(p, &after, 10);
            assert_true(after[0] == ' ' && (after[2] == ' ' || after + 2 == nl));
            r->type = after[1];
            size_t off = (size_t)(after + 3 - p);
            if (off < l) {
                memcpy(r->body, after + 3, l - off);
            }
        }
        p = nl + 1;
    }
    return out;
}

static int same(const rec_t *a, const rec_t *b)
{
    return a->t_us == b->t_us && a->type == b->type && strcmp(a->body, b->body) == 0;
}

/* NMEA: field k of "$...*hh" (0 = the address), and the checksum check, written here. */
static void field(const char *s, int k, char *out, size_t cap)
{
    const char *p = s + 1;
    for (int i = 0; i < k; i++) {
        p = strpbrk(p, ",*");
        assert_non_null(p);
        assert_true(*p == ',');
        p++;
    }
    size_t l = strcspn(p, ",*");
    assert_true(l < cap);
    memcpy(out, p, l);
    out[l] = '\0';
}

static int nfields(const char *s)
{
    int n = 1;
    for (const char *p = s; *p && *p != '*'; p++) {
        n += *p == ',';
    }
    return n;
}

static int checksum_ok(const char *s)
{
    if (s[0] != '$') {
        return 0;
    }
    unsigned x = 0;
    const char *p = s + 1;
    for (; *p && *p != '*'; p++) {
        x ^= (unsigned char)*p;
    }
    unsigned want;
    return *p == '*' && strlen(p) == 3 && sscanf(p + 1, "%2X", &want) == 1 && want == x;
}

static int is(const rec_t *r, const char *type3)
{
    return r->type == 'N' && strlen(r->body) > 6 && strncmp(r->body + 3, type3, 3) == 0;
}

static int is_rmv(const rec_t *r)
{
    return r->type == 'N' && strncmp(r->body, "$PGRMV,", 7) == 0;
}

static long utc_of(const rec_t *r)
{
    char f[32];
    field(r->body, 1, f, sizeof f);
    return ((f[0] - '0') * 10 + (f[1] - '0')) * 3600L + ((f[2] - '0') * 10 + (f[3] - '0')) * 60L + (f[4] - '0') * 10 +
           (f[5] - '0');
}

/* ---- the input log and the injector run on it ---- */

static char *base_text;
static size_t base_len;
static recs_t base;
#define LOG_S 40.0

static int setup(void **state)
{
    (void)state;
    oa_sim_options_t o;
    assert_int_equal(oa_sim_default_options(&o, "car-level"), 0);
    o.seconds = LOG_S;
    FILE *m = open_memstream(&base_text, &base_len);
    assert_non_null(m);
    assert_int_equal(oa_sim_write(&o, m), 0);
    assert_int_equal(fclose(m), 0);
    base = split(base_text, base_len);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(base.r);
    free(base_text);
    return 0;
}

static recs_t inject(const char *spec, uint64_t seed, oa_fault_stats_t *st)
{
    oa_fault_t f;
    assert_int_equal(oa_fault_parse(spec, &f), 0);
    oa_fault_log_t *log = oa_fault_log_parse(base_text, base_len, "base");
    assert_non_null(log);
    memset(st, 0, sizeof *st);
    oa_fault_apply(log, &f, seed, st);
    size_t len;
    char *text = oa_fault_log_text(log, &len);
    assert_non_null(text);
    oa_fault_stats_t w;
    memset(&w, 0, sizeof w);
    char *buf = NULL;
    size_t blen = 0;
    FILE *m = open_memstream(&buf, &blen);
    assert_int_equal(oa_fault_log_write(log, m, &w), 0);
    fclose(m);
    /* the writer and the text are the same log */
    assert_int_equal(blen, len);
    assert_memory_equal(buf, text, len);
    free(buf);
    oa_fault_log_free(log);
    recs_t r = split(text, len);
    assert_int_equal(w.records_out, r.n);
    free(text);
    return r;
}

static int in_win(uint64_t t_us, double from_s, double s)
{
    return (double)t_us >= from_s * 1e6 && (double)t_us < (from_s + s) * 1e6;
}

/* The input's leading header and comments, then one "M outage" record, then the input's
 * records: the fault kinds that note their interval. Returns the index after the M record. */
static size_t expect_outage_meta(const recs_t *out, uint64_t from_us, uint64_t to_us)
{
    size_t i = 0;
    while (base.r[i].type == 0) {
        assert_true(same(&out->r[i], &base.r[i]));
        i++;
    }
    char want[80];
    snprintf(want, sizeof want, "outage %llu %llu", (unsigned long long)from_us, (unsigned long long)to_us);
    assert_int_equal(out->r[i].type, 'M');
    assert_string_equal(out->r[i].body, want);
    assert_int_equal(out->r[i].t_us, base.r[i].t_us);
    return i + 1;
}

static size_t count_base(int (*pred)(const rec_t *, double, double), double a, double b)
{
    size_t n = 0;
    for (size_t i = 0; i < base.n; i++) {
        n += (size_t)pred(&base.r[i], a, b);
    }
    return n;
}

static int uart_in(const rec_t *r, double a, double s)
{
    return (r->type == 'N' || r->type == 'U') && in_win(r->t_us, a, s);
}

static int adc_in(const rec_t *r, double a, double s)
{
    return r->type == 'A' && in_win(r->t_us, a, s);
}

/* ---- the kinds ---- */

static void outage(void **state)
{
    (void)state;
    oa_fault_stats_t st;
    recs_t out = inject("outage:10:5", 1, &st);
    size_t j = expect_outage_meta(&out, 10000000u, 15000000u), dropped = 0;
    for (size_t i = j - 1; i < base.n; i++) {
        if (uart_in(&base.r[i], 10.0, 5.0)) {
            dropped++;
            continue;
        }
        assert_true(j < out.n && same(&out.r[j], &base.r[i]));
        j++;
    }
    assert_int_equal(j, out.n);
    /* five epochs of GGA, RMC and PGRMV */
    assert_int_equal(dropped, 15);
    assert_int_equal(st.nmea_dropped, dropped);
    assert_int_equal(st.nmea_rewritten + st.uart_bytes_hit + st.adc_dropped + st.adc_duplicated + st.adc_railed, 0);
    free(out.r);
}

/* GGA quality 0 and RMC status V in the window, everything else as it was (PGRMV too). */
static void check_no_fix(const rec_t *in, const rec_t *out)
{
    char a[32], b[32];
    assert_int_equal(out->t_us, in->t_us);
    assert_true(checksum_ok(out->body));
    int changed_field = is(in, "GGA") ? 6 : 2;
    assert_int_equal(nfields(out->body), nfields(in->body));
    for (int k = 0; k < nfields(in->body); k++) {
        field(in->body, k, a, sizeof a);
        field(out->body, k, b, sizeof b);
        if (k == changed_field) {
            assert_string_equal(b, is(in, "GGA") ? "0" : "V");
        } else {
            assert_string_equal(a, b);
        }
    }
}

static void fix_lost(void **state)
{
    (void)state;
    oa_fault_stats_t st;
    recs_t out = inject("fix-lost:10:5", 1, &st);
    size_t j = expect_outage_meta(&out, 10000000u, 15000000u), rewritten = 0;
    assert_int_equal(out.n, base.n + 1);
    for (size_t i = j - 1; i < base.n; i++, j++) {
        const rec_t *in = &base.r[i], *o = &out.r[j];
        if ((is(in, "GGA") || is(in, "RMC")) && in_win(in->t_us, 10.0, 5.0)) {
            check_no_fix(in, o);
            rewritten++;
        } else {
            assert_true(same(o, in));
        }
    }
    assert_int_equal(rewritten, 10);
    assert_int_equal(st.nmea_rewritten, 10);
    assert_int_equal(st.nmea_dropped, 0);
    free(out.r);
}

static void receiver_reset(void **state)
{
    (void)state;
    oa_fault_stats_t st;
    recs_t out = inject("receiver-reset:10:5", 1, &st);
    /* the outage noted: 5 s silent and the 10 s without a fix */
    size_t j = expect_outage_meta(&out, 10000000u, 25000000u), dropped = 0, nofix = 0;
    for (size_t i = j - 1; i < base.n; i++) {
        const rec_t *in = &base.r[i];
        if (uart_in(in, 10.0, 5.0)) {
            dropped++;
            continue;
        }
        if ((is(in, "GGA") || is(in, "RMC")) && in_win(in->t_us, 15.0, 10.0)) {
            check_no_fix(in, &out.r[j]);
            nofix++;
        } else {
            assert_true(same(&out.r[j], in));
        }
        j++;
    }
    assert_int_equal(j, out.n);
    assert_int_equal(dropped, 15);
    assert_int_equal(nofix, 20);
    assert_int_equal(st.nmea_dropped, 15);
    assert_int_equal(st.nmea_rewritten, 20);
    free(out.r);
}

static void spike(void **state)
{
    (void)state;
    oa_fault_stats_t st;
    recs_t out = inject("spike:20", 1, &st);
    assert_int_equal(out.n, base.n);
    /* the first epoch at or after 20 s: its first GGA/RMC's stamp */
    double epoch_s = -1.0;
    for (size_t i = 0; i < base.n && epoch_s < 0; i++) {
        if ((is(&base.r[i], "GGA") || is(&base.r[i], "RMC")) && base.r[i].t_us >= 20000000u) {
            epoch_s = (double)base.r[i].t_us / 1e6;
        }
    }
    int changed = 0;
    for (size_t i = 0; i < base.n; i++) {
        const rec_t *in = &base.r[i], *o = &out.r[i];
        if (same(in, o)) {
            continue;
        }
        changed++;
        assert_true(in_win(in->t_us, epoch_s, 1.0));
        assert_true(checksum_ok(o->body));
        char a[32], b[32], c[32], d[32];
        if (is_rmv(in)) {
            field(in->body, 1, a, sizeof a);
            field(in->body, 2, b, sizeof b);
            field(o->body, 1, c, sizeof c);
            field(o->body, 2, d, sizeof d);
            double h0 = hypot(atof(a), atof(b)), h1 = hypot(atof(c), atof(d));
            print_message("spike: PGRMV horizontal %.2f -> %.2f m/s\n", h0, h1);
            assert_true(fabs(h1 - h0 - 20.0) < 0.15); /* printed to 0.1 m/s per axis */
            assert_true(fabs(atan2(atof(a), atof(b)) - atan2(atof(c), atof(d))) < 0.02); /* course kept */
            field(in->body, 3, a, sizeof a);
            field(o->body, 3, c, sizeof c);
            assert_string_equal(a, c); /* up untouched */
        } else {
            assert_true(is(in, "RMC"));
            field(in->body, 7, a, sizeof a);
            field(o->body, 7, c, sizeof c);
            print_message("spike: RMC %s -> %s kn\n", a, c);
            assert_true(fabs(atof(c) - atof(a) - 20.0 * 3600.0 / 1852.0) < 0.06);
        }
    }
    assert_int_equal(changed, 2);
    assert_int_equal(st.nmea_rewritten, 2);
    free(out.r);
}

static void time_back(void **state)
{
    (void)state;
    oa_fault_stats_t st;
    recs_t out = inject("time-back:20:5", 1, &st);
    assert_int_equal(out.n, base.n);
    size_t shifted = 0;
    for (size_t i = 0; i < base.n; i++) {
        const rec_t *in = &base.r[i], *o = &out.r[i];
        if ((is(in, "GGA") || is(in, "RMC")) && in->t_us >= 20000000u) {
            assert_true(checksum_ok(o->body));
            assert_int_equal(utc_of(o), utc_of(in) - 5);
            char a[32], b[32];
            assert_int_equal(nfields(o->body), nfields(in->body));
            for (int k = 2; k < nfields(in->body); k++) { /* the rest of the sentence untouched */
                field(in->body, k, a, sizeof a);
                field(o->body, k, b, sizeof b);
                assert_string_equal(a, b);
            }
            shifted++;
        } else {
            assert_true(same(o, in));
        }
    }
    assert_true(shifted >= 2 * 18);
    assert_int_equal(st.nmea_rewritten, shifted);
    free(out.r);
}

static void midnight(void **state)
{
    (void)state;
    oa_fault_stats_t st;
    recs_t out = inject("midnight:20", 1, &st);
    assert_int_equal(out.n, base.n);
    long delta = -1;
    char date0[16] = "";
    size_t shifted = 0;
    for (size_t i = 0; i < base.n; i++) {
        const rec_t *in = &base.r[i], *o = &out.r[i];
        if (!is(in, "GGA") && !is(in, "RMC")) {
            assert_true(same(o, in));
            continue;
        }
        assert_true(checksum_ok(o->body));
        long u_in = utc_of(in), u_out = utc_of(o);
        if (delta < 0 && in->t_us >= 20000000u) {
            assert_int_equal(u_out, 0); /* the epoch at AT reads 00:00:00 */
            delta = 86400 - u_in;
        }
        shifted++;
        if (is(in, "RMC")) {
            char din[16], dout[16];
            field(in->body, 9, din, sizeof din);
            field(o->body, 9, dout, sizeof dout);
            if (date0[0] == '\0') {
                strcpy(date0, din);
            }
            assert_string_equal(din, date0);
            /* the simulated drive is on 14 May 2002: the day after the shifted midnight is 15 May */
            assert_string_equal(dout, delta >= 0 ? "150502" : "140502");
        }
    }
    assert_true(delta > 0);
    /* every GGA/RMC moved by the same delta (mod a day) */
    for (size_t i = 0; i < base.n; i++) {
        if (is(&base.r[i], "GGA") || is(&base.r[i], "RMC")) {
            assert_int_equal((utc_of(&base.r[i]) + delta) % 86400, utc_of(&out.r[i]));
        }
    }
    assert_string_equal(date0, "140502");
    assert_int_equal(st.nmea_rewritten, shifted);
    free(out.r);
}

static void adc_gap_dup_rail(void **state)
{
    (void)state;
    oa_fault_stats_t st;
    recs_t out = inject("adc-gap:10:2", 1, &st);
    size_t j = 0;
    for (size_t i = 0; i < base.n; i++) {
        if (adc_in(&base.r[i], 10.0, 2.0)) {
            continue;
        }
        assert_true(same(&out.r[j], &base.r[i]));
        j++;
    }
    assert_int_equal(j, out.n);
    assert_int_equal(count_base(adc_in, 10.0, 2.0), 20);
    assert_int_equal(st.adc_dropped, 20);
    free(out.r);

    out = inject("adc-dup:10:2", 1, &st);
    j = 0;
    for (size_t i = 0; i < base.n; i++) {
        if (adc_in(&base.r[i], 10.0, 2.0)) {
            assert_true(same(&out.r[j], &base.r[i]));
            j++;
        }
        assert_true(same(&out.r[j], &base.r[i]));
        j++;
    }
    assert_int_equal(j, out.n);
    assert_int_equal(st.adc_duplicated, 20);
    free(out.r);

    out = inject("adc-rail:10:5", 1, &st);
    assert_int_equal(out.n, base.n);
    size_t railed = 0;
    for (size_t i = 0; i < base.n; i++) {
        if (adc_in(&base.r[i], 10.0, 5.0)) {
            unsigned idx_in, idx_out, code_in, code_out;
            assert_int_equal(sscanf(base.r[i].body, "%u %u", &idx_in, &code_in), 2);
            assert_int_equal(sscanf(out.r[i].body, "%u %u", &idx_out, &code_out), 2);
            assert_int_equal(idx_out, idx_in);
            assert_int_equal(code_out, 4095); /* 2^12 - 1: the log says adc_bits=12 */
            assert_true(code_in < 4095);
            railed++;
        } else {
            assert_true(same(&out.r[i], &base.r[i]));
        }
    }
    assert_int_equal(railed, 50);
    assert_int_equal(st.adc_railed, 50);
    free(out.r);
}

/* The UART byte stream of a log: each N record as line + CR LF, each U record's bytes. */
static size_t wire(const recs_t *r, unsigned char *buf, size_t cap, double from_s, double to_s)
{
    size_t n = 0;
    for (size_t i = 0; i < r->n; i++) {
        const rec_t *x = &r->r[i];
        if ((double)x->t_us < from_s * 1e6 || (double)x->t_us >= to_s * 1e6) {
            continue;
        }
        if (x->type == 'N') {
            size_t l = strlen(x->body);
            assert_true(n + l + 2 <= cap);
            memcpy(buf + n, x->body, l);
            n += l;
            buf[n++] = '\r';
            buf[n++] = '\n';
        } else if (x->type == 'U') {
            for (const char *p = x->body; p[0] && p[1]; p += 2) {
                unsigned v;
                assert_int_equal(sscanf(p, "%2X", &v), 1);
                assert_true(n < cap);
                buf[n++] = (unsigned char)v;
            }
        }
    }
    return n;
}

/* The records that are not UART data, in order, equal. */
static void non_uart_same(const recs_t *out)
{
    size_t j = 0;
    for (size_t i = 0; i < base.n; i++) {
        if (base.r[i].type == 'N' || base.r[i].type == 'U') {
            continue;
        }
        while (j < out->n && (out->r[j].type == 'N' || out->r[j].type == 'U')) {
            j++;
        }
        assert_true(j < out->n && same(&out->r[j], &base.r[i]));
        j++;
    }
}

static unsigned char wire_in[200000], wire_out[200000];

static void corrupt(void **state)
{
    (void)state;
    oa_fault_stats_t st, st2;
    recs_t out = inject("corrupt", 7, &st);
    non_uart_same(&out);
    size_t n_in = wire(&base, wire_in, sizeof wire_in, 0, 1e9), n_out = wire(&out, wire_out, sizeof wire_out, 0, 1e9);
    assert_int_equal(n_in, n_out); /* replaced, not lost */
    size_t diff = 0;
    for (size_t i = 0; i < n_in; i++) {
        diff += wire_in[i] != wire_out[i];
    }
    /* 1 % of the bytes, binomial: within 5 sigma of n p */
    double np = 0.01 * (double)n_in, sd = sqrt(np * 0.99);
    print_message("corrupt: %zu of %zu bytes replaced (expected %.1f +- %.1f)\n", diff, n_in, np, sd);
    assert_int_equal(st.uart_bytes_hit, diff);
    assert_true(fabs((double)diff - np) < 5.0 * sd);
    /* an untouched line stays a readable N record; a hit one is a U record, stamped as it was */
    for (size_t i = 0; i < out.n; i++) {
        if (out.r[i].type == 'N') {
            assert_true(checksum_ok(out.r[i].body));
        }
    }
    /* the seed: the same bytes again, other bytes for another */
    recs_t again = inject("corrupt", 7, &st2);
    assert_int_equal(again.n, out.n);
    for (size_t i = 0; i < out.n; i++) {
        assert_true(same(&again.r[i], &out.r[i]));
    }
    free(again.r);
    again = inject("corrupt", 8, &st2);
    size_t n2 = wire(&again, wire_out, sizeof wire_out, 0, 1e9), d2 = 0;
    assert_int_equal(n2, n_in);
    int differs = st2.uart_bytes_hit != st.uart_bytes_hit;
    for (size_t i = 0; i < out.n && i < again.n && !differs; i++) {
        differs = !same(&again.r[i], &out.r[i]);
    }
    for (size_t i = 0; i < n_in; i++) {
        d2 += wire_in[i] != wire_out[i];
    }
    assert_int_equal(st2.uart_bytes_hit, d2);
    assert_true(differs);
    free(again.r);
    free(out.r);
}

static void drop_lf(void **state)
{
    (void)state;
    oa_fault_stats_t st;
    recs_t out = inject("drop-lf:0:40", 3, &st);
    non_uart_same(&out);
    /* line by line: each N record either kept or a U record of its bytes without CR LF */
    size_t lines = 0, lost = 0, j = 0;
    for (size_t i = 0; i < base.n; i++) {
        if (base.r[i].type != 'N') {
            continue;
        }
        while (out.r[j].type != 'N' && out.r[j].type != 'U') {
            j++;
        }
        lines++;
        const rec_t *o = &out.r[j++];
        assert_int_equal(o->t_us, base.r[i].t_us);
        if (o->type == 'N') {
            assert_string_equal(o->body, base.r[i].body);
        } else {
            char hex[400];
            size_t k = 0;
            for (const char *p = base.r[i].body; *p; p++, k += 2) {
                snprintf(hex + k, 3, "%02X", (unsigned char)*p);
            }
            assert_string_equal(o->body, hex);
            lost++;
        }
    }
    double np = 0.1 * (double)lines, sd = sqrt(np * 0.9);
    print_message("drop-lf: %zu of %zu lines lost their CR LF (expected %.1f +- %.1f)\n", lost, lines, np, sd);
    assert_true(lost > 0 && fabs((double)lost - np) < 5.0 * sd);
    assert_int_equal(st.uart_bytes_hit, 2 * lost);
    /* the seed picks the lines: the same again for seed 3, others for seed 4 */
    oa_fault_stats_t st2;
    recs_t again = inject("drop-lf:0:40", 3, &st2), other = inject("drop-lf:0:40", 4, &st2);
    assert_int_equal(again.n, out.n);
    for (size_t i = 0; i < out.n; i++) {
        assert_true(same(&again.r[i], &out.r[i]));
    }
    int differs = other.n != out.n;
    for (size_t i = 0; i < out.n && !differs; i++) {
        differs = !same(&other.r[i], &out.r[i]);
    }
    assert_true(differs);
    free(again.r);
    free(other.r);
    free(out.r);
}

static void overrun(void **state)
{
    (void)state;
    oa_fault_stats_t st;
    recs_t out = inject("overrun:10:0.2", 1, &st);
    non_uart_same(&out);
    /* 0.2 s at 480 B/s: 96 bytes gone, from 7 bytes into the first line at or after 10 s */
    const size_t before = wire(&base, wire_in, sizeof wire_in, 0, 10.0); /* the bytes before 10 s */
    const size_t n_in = wire(&base, wire_in, sizeof wire_in, 0, 1e9);
    const size_t n_out = wire(&out, wire_out, sizeof wire_out, 0, 1e9);
    assert_int_equal(n_in - n_out, 96);
    assert_int_equal(st.uart_bytes_hit, 96);
    const size_t cut = before + 7;
    assert_memory_equal(wire_out, wire_in, cut);
    assert_memory_equal(wire_out + cut, wire_in + cut + 96, n_out - cut);
    free(out.r);
}

/* ---- the spec, the defaults, the reader, the filter ---- */

static void parse_and_defaults(void **state)
{
    (void)state;
    oa_fault_t f;
    assert_int_equal(oa_fault_parse("outage:60:30", &f), 0);
    assert_int_equal(f.kind, OA_FAULT_OUTAGE);
    assert_true(f.at_s == 60.0 && f.seconds == 30.0);
    assert_int_equal(oa_fault_parse("adc-rail:12.5", &f), 0);
    assert_int_equal(f.kind, OA_FAULT_ADC_RAIL);
    assert_true(f.at_s == 12.5 && f.seconds < 0.0);
    static const char *const bad[] = {"", "nope", "outage:", "outage:-1", "outage:5:0", "outage:5:x", "outage:5:3:1",
                                      "outage:x", "outage5", "Outage"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(oa_fault_parse(bad[i], &f), -1);
    }
    /* every kind by its name, and the defaults of docs/reliability.md's table for a 100 s log */
    static const struct {
        const char *name;
        double at, seconds;
    } table[OA_FAULT_KIND_COUNT] = {
        {"outage", 60, 30},   {"fix-lost", 60, 30}, {"corrupt", 0, 101},  {"drop-lf", 60, 30},
        {"overrun", 60, 0.2}, {"adc-gap", 60, 2},   {"adc-dup", 60, 2},   {"adc-rail", 60, 5},
        {"spike", 60, 1},     {"time-back", 60, 10}, {"midnight", 50, -1}, {"receiver-reset", 60, 5},
    };
    for (int k = 0; k < OA_FAULT_KIND_COUNT; k++) {
        assert_string_equal(oa_fault_kind_name((oa_fault_kind_t)k), table[k].name);
        assert_int_equal(oa_fault_parse(table[k].name, &f), 0);
        assert_int_equal(f.kind, k);
        oa_fault_resolve(&f, 100.0);
        assert_true(fabs(f.at_s - table[k].at) < 1e-12);
        if (table[k].seconds >= 0) {
            assert_true(fabs(f.seconds - table[k].seconds) < 1e-12);
        }
    }
    assert_null(oa_fault_kind_name(OA_FAULT_KIND_COUNT));
    /* a given AT and SECONDS stay */
    assert_int_equal(oa_fault_parse("spike:5:3", &f), 0);
    oa_fault_resolve(&f, 100.0);
    assert_true(f.at_s == 5.0 && f.seconds == 3.0);
}

static void reader(void **state)
{
    (void)state;
    static const char *const bad[] = {"", "#oneaxis-log 2\n", "#oneaxis-log 1 x\n", "hello\n",
                                      "#oneaxis-log 1\nabc A 1 2\n", "#oneaxis-log 1\n100 AB 1\n"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_null(oa_fault_log_parse(bad[i], strlen(bad[i]), "bad"));
    }
    /* a log goes through unchanged: text, seconds, CR LF tolerated, blank lines dropped */
    const char *ok = "#oneaxis-log 1\r\n# c\n0 M seed 1\n\n0 A 0 2048\n1500000 N $GPGGA,000000,,,,,0,00,,,M,,M,,*66\n";
    oa_fault_log_t *log = oa_fault_log_parse(ok, strlen(ok), "ok");
    assert_non_null(log);
    assert_true(fabs(oa_fault_log_seconds(log) - 1.5) < 1e-12);
    size_t len;
    char *text = oa_fault_log_text(log, &len);
    const char *want = "#oneaxis-log 1\n# c\n0 M seed 1\n0 A 0 2048\n1500000 N $GPGGA,000000,,,,,0,00,,,M,,M,,*66\n";
    assert_int_equal(len, strlen(want));
    assert_memory_equal(text, want, len);
    free(text);
    oa_fault_log_free(log);
    /* the whole simulated log too, byte for byte */
    log = oa_fault_log_parse(base_text, base_len, "base");
    text = oa_fault_log_text(log, &len);
    assert_int_equal(len, base_len);
    assert_memory_equal(text, base_text, len);
    free(text);
    FILE *in = fmemopen(base_text, base_len, "r");
    oa_fault_log_t *log2 = oa_fault_log_read(in, "base");
    fclose(in);
    assert_non_null(log2);
    assert_true(oa_fault_log_seconds(log2) == oa_fault_log_seconds(log));
    assert_true(fabs(oa_fault_log_seconds(log) - (LOG_S - 0.1)) < 0.1);
    oa_fault_log_free(log2);
    oa_fault_log_free(log);
}

/* A log of a 16-bit part: the rail is 2^16 - 1 (M accel adc_bits=16). A drive that starts just
 * after midnight: time-back moves its UTC before midnight and its RMC date a day back. */
static void rail_bits_and_day_back(void **state)
{
    (void)state;
    const char *text = "#oneaxis-log 1\n0 M accel adc_bits=16 vref_v=5 zero_g_v=2.5 asf=3.9200\n"
                       "0 A 0 30000\n100000 A 1 30001\n200000 A 2 30002\n";
    oa_fault_log_t *log = oa_fault_log_parse(text, strlen(text), "16bit");
    assert_non_null(log);
    oa_fault_t f = {OA_FAULT_ADC_RAIL, 0.1, 0.1};
    oa_fault_stats_t st;
    memset(&st, 0, sizeof st);
    oa_fault_apply(log, &f, 1, &st);
    size_t len;
    char *out = oa_fault_log_text(log, &len);
    const char *want = "#oneaxis-log 1\n0 M accel adc_bits=16 vref_v=5 zero_g_v=2.5 asf=3.9200\n"
                       "0 A 0 30000\n100000 A 1 65535\n200000 A 2 30002\n";
    assert_int_equal(len, strlen(want));
    assert_memory_equal(out, want, len);
    assert_int_equal(st.adc_railed, 1);
    free(out);
    oa_fault_log_free(log);

    oa_sim_options_t o;
    assert_int_equal(oa_sim_default_options(&o, "car-level"), 0);
    o.seconds = 20;
    o.start_utc_s = 3.0; /* 00:00:03 on 14 May 2002 */
    char *buf = NULL;
    size_t blen = 0;
    FILE *m = open_memstream(&buf, &blen);
    assert_int_equal(oa_sim_write(&o, m), 0);
    fclose(m);
    recs_t in = split(buf, blen);
    log = oa_fault_log_parse(buf, blen, "midnight");
    assert_int_equal(oa_fault_parse("time-back:0:10", &f), 0);
    memset(&st, 0, sizeof st);
    oa_fault_apply(log, &f, 1, &st);
    out = oa_fault_log_text(log, &len);
    recs_t res = split(out, len);
    assert_int_equal(res.n, in.n);
    size_t before_midnight = 0;
    for (size_t i = 0; i < in.n; i++) {
        if (!is(&in.r[i], "RMC")) {
            continue;
        }
        char din[16], dout[16];
        field(in.r[i].body, 9, din, sizeof din);
        field(res.r[i].body, 9, dout, sizeof dout);
        assert_true(checksum_ok(res.r[i].body));
        long u = utc_of(&in.r[i]);
        assert_int_equal(utc_of(&res.r[i]), (u - 10 + 86400) % 86400);
        assert_string_equal(din, "140502");
        assert_string_equal(dout, u < 10 ? "130502" : "140502");
        before_midnight += u < 10;
    }
    assert_true(before_midnight > 0);
    free(res.r);
    free(in.r);
    free(out);
    free(buf);
    oa_fault_log_free(log);
}

/* Proprietary sentences are not the standard ones their last letters spell: Garmin's $PGRMC
 * (configuration) is no RMC, so fix-lost, spike and time-back leave it alone. */
static void proprietary_kept(void **state)
{
    (void)state;
    const char *text = "#oneaxis-log 1\n0 A 0 2048\n"
                       "1000000 N $PGRMC,A,218.8,100,6378137.000,298.257223563,0.000,0.000,0.000,A,3,1,1,4,30*4D\n"
                       "1008000 N $GPRMC,000001,A,2259.8000,N,12013.1000,E,010.0,063.0,140502,003.1,W*64\n";
    const char *kinds[] = {"fix-lost:0:5", "spike:0", "time-back:0:1"};
    for (size_t k = 0; k < 3; k++) {
        oa_fault_log_t *log = oa_fault_log_parse(text, strlen(text), "pgrmc");
        assert_non_null(log);
        oa_fault_t f;
        assert_int_equal(oa_fault_parse(kinds[k], &f), 0);
        oa_fault_stats_t st;
        memset(&st, 0, sizeof st);
        oa_fault_apply(log, &f, 1, &st);
        size_t len;
        char *out = oa_fault_log_text(log, &len);
        assert_non_null(strstr(out, "1000000 N $PGRMC,A,218.8,100,6378137.000,298.257223563,0.000,0.000,0.000,A,3,1,1,4,30*4D\n"));
        assert_int_equal(st.nmea_rewritten, 1); /* the RMC only */
        assert_null(strstr(out, "$GPRMC,000001,A,2259.8000,N,12013.1000,E,010.0,063.0,140502,003.1,W*64"));
        free(out);
        oa_fault_log_free(log);
    }
}

static int write_base(void *ctx, FILE *f)
{
    (void)ctx;
    return fwrite(base_text, 1, base_len, f) == base_len ? 0 : -1;
}

static void filter(void **state)
{
    (void)state;
    oa_fault_t faults[2];
    assert_int_equal(oa_fault_parse("corrupt:0:20", &faults[0]), 0);
    assert_int_equal(oa_fault_parse("drop-lf:20:20", &faults[1]), 0);
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    assert_int_equal(oa_fault_filter(write_base, NULL, faults, 2, 11, m), 0);
    fclose(m);
    /* the same as applying them by hand with seeds 11 and 12 */
    oa_fault_log_t *log = oa_fault_log_parse(base_text, base_len, "base");
    oa_fault_stats_t st;
    memset(&st, 0, sizeof st);
    oa_fault_apply(log, &faults[0], 11, &st);
    oa_fault_apply(log, &faults[1], 12, &st);
    size_t l2;
    char *t2 = oa_fault_log_text(log, &l2);
    assert_int_equal(len, l2);
    assert_memory_equal(buf, t2, len);
    assert_true(st.uart_bytes_hit > 0);
    assert_true(len != base_len || memcmp(buf, base_text, len) != 0);
    free(t2);
    free(buf);
    oa_fault_log_free(log);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(outage),       cmocka_unit_test(fix_lost), cmocka_unit_test(receiver_reset),
        cmocka_unit_test(spike),        cmocka_unit_test(time_back), cmocka_unit_test(midnight),
        cmocka_unit_test(adc_gap_dup_rail), cmocka_unit_test(corrupt), cmocka_unit_test(drop_lf),
        cmocka_unit_test(overrun),      cmocka_unit_test(parse_and_defaults), cmocka_unit_test(reader),
        cmocka_unit_test(filter),       cmocka_unit_test(rail_bits_and_day_back),
        cmocka_unit_test(proprietary_kept),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
