/*
 * cmd_nmea.c - `oneaxis nmea FILE [--json] [--epochs]`: what the firmware makes of an NMEA file.
 *
 * The file goes byte by byte through the firmware's own line reader (oa_line), parsers
 * (oa_nmea) and, with --epochs, the epoch alignment (oa_align), with the firmware's default
 * configuration. Every sentence is printed as parsed (or with the reason it was rejected),
 * then the counters. Lines starting with '#' are comments of the gpsd capture format, not
 * receiver bytes: they are skipped before the reader and counted as comment_lines; a
 * "# Delay-Cookie: C" header (gpsd's marker of TCP write boundaries) makes C a boundary
 * marker that is removed from the stream (counted as delay_cookies).
 * Numbers are printed from the integers the firmware holds (no float in between): degrees
 * with 9 decimals from nano-degrees, Q32 values with 6 decimals.
 */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lib_args.h"
#include "oa_align.h"
#include "oa_input.h"
#include "oa_line.h"
#include "oa_nmea.h"

int oa_cmd_nmea(int argc, char **argv);

typedef struct {
    int json;
    int epochs;
    FILE *out;
    int first; /* no field printed yet on this output line */
    unsigned long line_no;
} printer_t;

const oa_opt_t oa_opts_nmea[] = {
    {"--json", NULL, "one JSON object per line (class sentence|reject|epoch|counters)", NULL},
    {"--epochs", NULL, "also print the GPS epochs the alignment closes (no sample clock: ticks are 0)", NULL},
    {"--help", NULL, "this help", NULL},
    {NULL, NULL, NULL, NULL},
};

static void usage(FILE *f)
{
    if (f == stdout) {
        oa_args_help(f, "oneaxis nmea FILE [--json] [--epochs]\n"
                        "  print every NMEA sentence of FILE ('-': standard input) as the firmware parses it, then its "
                        "counters", oa_opts_nmea);
        return;
    }
    fprintf(f, "usage: oneaxis nmea FILE [--json] [--epochs]   (oneaxis nmea --help: the options)\n");
}

static void begin(printer_t *p, const char *cls)
{
    p->first = 1;
    if (p->json) {
        fprintf(p->out, "{\"class\":\"%s\"", cls);
        p->first = 0;
    } else {
        fprintf(p->out, "%-8s", cls);
    }
}

static void end(printer_t *p)
{
    fputs(p->json ? "}\n" : "\n", p->out);
}

/* A key with a preformatted value; quoted says whether JSON needs it as a string. */
static void kv(printer_t *p, const char *key, const char *value, int quoted)
{
    if (p->json) {
        fprintf(p->out, ",\"%s\":", key);
        if (quoted) {
            fputc('"', p->out);
            for (const char *c = value; *c != '\0'; c++) {
                if (*c == '"' || *c == '\\') {
                    fputc('\\', p->out);
                }
                fputc(*c, p->out);
            }
            fputc('"', p->out);
        } else {
            fputs(value, p->out);
        }
    } else {
        fprintf(p->out, " %s=%s", key, value);
    }
}

static void kv_u(printer_t *p, const char *key, uint64_t v)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%" PRIu64, v);
    kv(p, key, buf, 0);
}

static void kv_s(printer_t *p, const char *key, const char *v)
{
    kv(p, key, v, 1);
}

/* value / 10^scale exactly, as the sentence wrote it. */
static void fmt_scaled(char *buf, size_t n, int64_t value, unsigned scale)
{
    uint64_t mag = value < 0 ? (uint64_t)0 - (uint64_t)value : (uint64_t)value;
    uint64_t unit = 1;
    if (scale > 18u) {
        scale = 18u; /* the parsers never make more than 15 fraction digits */
    }
    for (unsigned i = 0; i < scale; i++) {
        unit *= 10u;
    }
    if (scale == 0) {
        snprintf(buf, n, "%s%" PRIu64, value < 0 ? "-" : "", mag);
    } else {
        snprintf(buf, n, "%s%" PRIu64 ".%0*" PRIu64, value < 0 ? "-" : "", mag / unit, (int)scale, mag % unit);
    }
}

static void kv_dec(printer_t *p, const char *key, oa_nmea_dec_t d)
{
    if (!d.present) {
        return; /* absent stays absent */
    }
    char buf[48];
    fmt_scaled(buf, sizeof buf, d.value, d.scale);
    kv(p, key, buf, 0);
}

static void kv_q32(printer_t *p, const char *key, oa_q32_t q)
{
    uint32_t flags = 0;
    char buf[48];
    fmt_scaled(buf, sizeof buf, oa_q32_to_decimal(q, 6, &flags), 6);
    kv(p, key, buf, 0);
}

static void kv_angle(printer_t *p, const char *key, oa_nmea_angle_t a)
{
    if (!a.present) {
        return;
    }
    char buf[48];
    fmt_scaled(buf, sizeof buf, a.ndeg, 9);
    kv(p, key, buf, 0);
}

static void kv_time(printer_t *p, oa_nmea_time_t t)
{
    if (!t.present) {
        return;
    }
    char buf[32];
    kv_u(p, "utc_ms", t.ms);
    if (t.ms >= 86400000u) { /* the leap second: the parser accepts second 60 at 23:59 only */
        snprintf(buf, sizeof buf, "23:59:60.%03u", t.ms % 1000u);
    } else {
        snprintf(buf, sizeof buf, "%02u:%02u:%02u.%03u", t.ms / 3600000u, t.ms / 60000u % 60u, t.ms / 1000u % 60u,
                 t.ms % 1000u);
    }
    kv_s(p, "utc", buf);
}

static void kv_char(printer_t *p, const char *key, char c)
{
    if (c != 0) {
        char buf[2] = {c, '\0'};
        kv_s(p, key, buf);
    }
}

static void kv_int(printer_t *p, const char *key, int v)
{
    if (v >= 0) {
        kv_u(p, key, (uint64_t)v);
    }
}

static void print_sentence(printer_t *p, const oa_nmea_sentence_t *s)
{
    uint32_t flags = 0;
    switch (s->type) {
    case OA_NMEA_GGA: {
        const oa_nmea_gga_t *g = &s->u.gga;
        kv_time(p, g->time);
        kv_angle(p, "lat_deg", g->lat);
        kv_angle(p, "lon_deg", g->lon);
        kv_int(p, "quality", g->quality);
        kv_int(p, "satellites", g->satellites);
        kv_dec(p, "hdop", g->hdop);
        kv_dec(p, "alt_m", g->alt_m);
        kv_dec(p, "geoid_sep_m", g->geoid_sep_m);
        break;
    }
    case OA_NMEA_RMC: {
        const oa_nmea_rmc_t *r = &s->u.rmc;
        kv_time(p, r->time);
        kv_char(p, "status", r->status);
        kv_angle(p, "lat_deg", r->lat);
        kv_angle(p, "lon_deg", r->lon);
        kv_dec(p, "speed_kn", r->speed_kn);
        if (r->speed_kn.present) {
            kv_q32(p, "speed_mps", oa_nmea_knots_to_mps_q32(r->speed_kn, &flags));
        }
        kv_dec(p, "course_deg", r->course_deg);
        if (r->date.present) {
            char buf[16];
            snprintf(buf, sizeof buf, "%04u-%02u-%02u", r->date.year, r->date.month, r->date.day);
            kv_s(p, "date", buf);
        }
        kv_dec(p, "magvar_deg", r->magvar_deg);
        kv_char(p, "mode", r->mode);
        break;
    }
    case OA_NMEA_VTG: {
        const oa_nmea_vtg_t *v = &s->u.vtg;
        kv_dec(p, "course_true_deg", v->course_true_deg);
        kv_dec(p, "course_mag_deg", v->course_mag_deg);
        kv_dec(p, "speed_kn", v->speed_kn);
        kv_dec(p, "speed_kmh", v->speed_kmh);
        if (v->speed_kn.present) {
            kv_q32(p, "speed_mps", oa_nmea_knots_to_mps_q32(v->speed_kn, &flags));
        } else if (v->speed_kmh.present) {
            kv_q32(p, "speed_mps", oa_nmea_kmh_to_mps_q32(v->speed_kmh, &flags));
        }
        kv_char(p, "mode", v->mode);
        break;
    }
    case OA_NMEA_GSA: {
        const oa_nmea_gsa_t *g = &s->u.gsa;
        kv_char(p, "selection", g->selection);
        kv_int(p, "fix_mode", g->fix_mode);
        kv_u(p, "satellites", g->satellites);
        kv_dec(p, "pdop", g->pdop);
        kv_dec(p, "hdop", g->hdop);
        kv_dec(p, "vdop", g->vdop);
        break;
    }
    case OA_NMEA_PGRMV: {
        const oa_nmea_pgrmv_t *v = &s->u.pgrmv;
        kv_dec(p, "east_mps", v->east_mps);
        kv_dec(p, "north_mps", v->north_mps);
        kv_dec(p, "up_mps", v->up_mps);
        if (v->east_mps.present && v->north_mps.present) {
            kv_q32(p, "speed_mps", oa_nmea_pgrmv_speed_q32(v, &flags));
        }
        break;
    }
    case OA_NMEA_PGRME: {
        const oa_nmea_pgrme_t *e = &s->u.pgrme;
        kv_dec(p, "hpe_m", e->hpe_m);
        kv_dec(p, "vpe_m", e->vpe_m);
        kv_dec(p, "epe_m", e->epe_m);
        break;
    }
    default:
        break;
    }
    if (flags != 0) {
        kv_u(p, "fix_flags", flags);
    }
}

static void print_epoch(printer_t *p, const oa_gps_obs_t *o)
{
    begin(p, "epoch");
    kv_u(p, "epoch", o->epoch);
    kv_u(p, "utc_ms", o->utc_ms);
    kv_u(p, "receive_tick", o->receive_tick);
    kv_u(p, "obs_tick", o->obs_tick);
    kv_u(p, "fix_valid", o->fix_valid);
    kv_u(p, "have", o->have);
    if (o->have & OA_OBS_HAVE_SPEED) {
        kv_q32(p, "speed_mps", o->speed_mps);
        kv_s(p, "speed_from", (o->have & OA_OBS_SPEED_PGRMV) ? "PGRMV" : (o->have & OA_OBS_SPEED_RMC) ? "RMC" : "VTG");
    }
    if (o->have & OA_OBS_HAVE_VEL_UP) {
        kv_q32(p, "vel_up_mps", o->vel_up_mps);
    }
    if (o->have & OA_OBS_HAVE_COURSE) {
        kv_q32(p, "course_deg", o->course_deg);
    }
    if (o->have & OA_OBS_HAVE_POS) {
        oa_nmea_angle_t a = {o->lat_ndeg, true};
        kv_angle(p, "lat_deg", a);
        a.ndeg = o->lon_ndeg;
        kv_angle(p, "lon_deg", a);
    }
    if (o->have & OA_OBS_HAVE_ALT) {
        kv_q32(p, "alt_m", o->alt_m);
    }
    end(p);
}

static void kv_group_begin(printer_t *p, const char *key)
{
    if (p->json) {
        fprintf(p->out, ",\"%s\":{", key);
    } else {
        fprintf(p->out, "\n  %s:", key);
    }
    p->first = 1;
}

static void kv_group_item(printer_t *p, const char *key, uint64_t v)
{
    if (p->json) {
        fprintf(p->out, "%s\"%s\":%" PRIu64, p->first ? "" : ",", key, v);
    } else {
        fprintf(p->out, " %s=%" PRIu64, key, v);
    }
    p->first = 0;
}

static void kv_group_end(printer_t *p)
{
    if (p->json) {
        fputc('}', p->out);
    }
}

int oa_cmd_nmea(int argc, char **argv)
{
    printer_t p = {0, 0, stdout, 1, 1};
    const char *path = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--json") == 0) {
            p.json = 1;
        } else if (strcmp(argv[i], "--epochs") == 0) {
            p.epochs = 1;
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            fprintf(stderr, "oneaxis nmea: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        } else if (path == NULL) {
            path = argv[i];
        } else {
            fprintf(stderr, "oneaxis nmea: more than one FILE ('%s')\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (path == NULL) {
        fprintf(stderr, "oneaxis nmea: no FILE given\n");
        usage(stderr);
        return 2;
    }
    FILE *in = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
    if (in == NULL) {
        fprintf(stderr, "oneaxis nmea: cannot open '%s': %s\n", path, strerror(errno));
        usage(stderr);
        return 2;
    }

    static char line_buf[OA_NMEA_LINE_MAX + 1];
    oa_line_t reader;
    oa_nmea_t parser;
    oa_align_t align;
    /* the board's chain with the board's defaults (oa_input: as the core sets it up) */
    const oa_input_t chain = {&reader, line_buf, sizeof line_buf, &parser, &align};
    if (oa_input_init(&chain, NULL, NULL, NULL, 0) != OA_OK) {
        fprintf(stderr, "oneaxis nmea: firmware configuration rejected\n");
        return 1;
    }

    unsigned long comment_lines = 0, delay_cookies = 0;
    int at_line_start = 1, in_comment = 0, c, cookie = -1;
    char comment[128];
    size_t comment_len = 0;
    oa_gps_obs_t obs;
    while ((c = fgetc(in)) != EOF) {
        if (at_line_start && c == '#') {
            in_comment = 1;
            comment_len = 0;
            comment_lines++;
        }
        at_line_start = c == '\n';
        if (in_comment) {
            if (c != '\n') {
                if (comment_len + 1 < sizeof comment) {
                    comment[comment_len++] = (char)c;
                }
                continue;
            }
            comment[comment_len] = '\0';
            if (strncmp(comment, "# Delay-Cookie: ", 16) == 0 && comment_len > 16) {
                cookie = (unsigned char)comment[16];
            }
            in_comment = 0;
            p.line_no++;
            continue;
        }
        if (c == cookie) {
            delay_cookies++;
            continue;
        }
        oa_line_event_t ev = oa_line_feed(&reader, (uint8_t)c);
        if (ev == OA_LINE_REJECTED) {
            begin(&p, "reject");
            kv_u(&p, "line", p.line_no);
            kv_s(&p, "reason", oa_line_reject_name(oa_line_last_reject(&reader)));
            end(&p);
        } else if (ev == OA_LINE_SENTENCE) {
            size_t len = 0;
            const char *text = oa_line_sentence(&reader, &len);
            oa_nmea_sentence_t s;
            oa_err_t err = oa_nmea_parse(&parser, text, len, &s);
            begin(&p, "sentence");
            kv_u(&p, "line", p.line_no);
            kv_s(&p, "raw", text);
            if (err == OA_OK) {
                kv_s(&p, "type", oa_nmea_type_name(s.type));
                kv_s(&p, "talker", s.talker);
                print_sentence(&p, &s);
            } else {
                uint8_t field = 0;
                oa_nmea_reject_t why = oa_nmea_last_reject(&parser, &field);
                kv_s(&p, "error", oa_nmea_reject_name(why));
                if (why != OA_NMEA_REJ_UNSUPPORTED) {
                    kv_u(&p, "field", field);
                }
            }
            end(&p);
            if (err == OA_OK && oa_align_sentence(&align, &s, 0, &obs) == 1 && p.epochs) {
                print_epoch(&p, &obs);
            }
        }
        if (c == '\n') {
            p.line_no++;
        }
    }
    if (in != stdin) {
        fclose(in);
    }
    /* a last line without its LF (a CR-only line end, or none) is discarded and counted */
    if (oa_line_end(&reader) == OA_LINE_REJECTED) {
        begin(&p, "reject");
        kv_u(&p, "line", p.line_no);
        kv_s(&p, "reason", oa_line_reject_name(oa_line_last_reject(&reader)));
        end(&p);
    }
    if (oa_align_flush(&align, &obs) == 1 && p.epochs) {
        print_epoch(&p, &obs);
    }

    const oa_line_counters_t *lc = oa_line_counters(&reader);
    const oa_nmea_counters_t *nc = oa_nmea_counters(&parser);
    const oa_align_counters_t *ac = oa_align_counters(&align);
    uint64_t rejected = 0;
    for (int r = 1; r < OA_LINE_REJ_COUNT; r++) {
        rejected += lc->rejected[r];
    }
    begin(&p, "counters");
    kv_u(&p, "bytes", lc->bytes);
    kv_u(&p, "comment_lines", comment_lines);
    kv_u(&p, "delay_cookies", delay_cookies);
    kv_u(&p, "lines", lc->sentences + rejected);
    kv_u(&p, "sentences", lc->sentences);
    kv_u(&p, "no_checksum_accepted", lc->no_checksum_accepted);
    kv_group_begin(&p, "line_rejected");
    for (int r = 1; r < OA_LINE_REJ_COUNT; r++) {
        kv_group_item(&p, oa_line_reject_name((oa_line_reject_t)r), lc->rejected[r]);
    }
    kv_group_end(&p);
    kv_group_begin(&p, "parsed");
    for (int t = 1; t < OA_NMEA_TYPE_COUNT; t++) {
        kv_group_item(&p, oa_nmea_type_name((oa_nmea_type_t)t), nc->parsed[t]);
    }
    kv_group_end(&p);
    kv_group_begin(&p, "parse_rejected");
    for (int r = 1; r < OA_NMEA_REJ_COUNT; r++) {
        kv_group_item(&p, oa_nmea_reject_name((oa_nmea_reject_t)r), nc->rejected[r]);
    }
    kv_group_end(&p);
    if (!p.json) {
        fputs("\n ", p.out);
    }
    kv_u(&p, "lenient_fields", nc->lenient_fields);
    kv_group_begin(&p, "align");
    kv_group_item(&p, "epochs", ac->epochs);
    kv_group_item(&p, "sentences", ac->sentences);
    kv_group_item(&p, "time_backwards", ac->time_backwards);
    kv_group_item(&p, "orphans", ac->orphans);
    kv_group_item(&p, "late_after_pps", ac->late_after_pps);
    kv_group_item(&p, "midnights", ac->midnights);
    kv_group_item(&p, "time_jumps", ac->time_jumps);
    kv_group_item(&p, "epochs_time_refused", ac->epochs_time_refused);
    kv_group_item(&p, "after_time_refused", ac->after_time_refused);
    kv_group_item(&p, "time_resyncs", ac->time_resyncs);
    kv_group_item(&p, "speed_over_max", ac->speed_over_max);
    kv_group_item(&p, "accel_over_max", ac->accel_over_max);
    kv_group_item(&p, "accel_resyncs", ac->accel_resyncs);
    kv_group_item(&p, "fix_not_gnss", ac->fix_not_gnss);
    kv_group_end(&p);
    end(&p);
    return 0;
}
