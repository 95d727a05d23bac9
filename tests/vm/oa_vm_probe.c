/*
 * oa_vm_probe - drives hal/linux against a real kernel inside the test VM.
 *
 *   oa_vm_probe can-send IFACE N ID          send N frames (payload: index LE32, ~index LE32)
 *   oa_vm_probe can-stream IFACE N PERIOD_MS  same, one every PERIOD_MS, logging each failure
 *                                             (the VM takes the link down and up meanwhile)
 *   oa_vm_probe can-errors IFACE WANT SECONDS read error frames until WANT arrived
 *   oa_vm_probe can-open IFACE               open only (absent interface: message + rc)
 *   oa_vm_probe can-play IFACE LOG GAP_US     send every frame of a candump -L log through the
 *                                             HAL, pausing GAP_US whenever the time stamp moves
 *   oa_vm_probe gpio-pps CHIP:LINE PULL N     inject N edges by writing gpio-sim's pull file,
 *                                             check each event's kernel timestamp lies between
 *                                             the clock read before and after the write
 *   oa_vm_probe gpio-led CHIP:LINE VALUE      set the LED on/off, read gpio-sim's value file back
 *
 * Every result is a "key=value" line the host-side check parses; exit 0 means the probe's own
 * checks passed.
 */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "oa_linux_can.h"
#include "oa_linux_gpio.h"

static uint64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static void sleep_ms(unsigned ms)
{
    struct timespec ts = {.tv_sec = ms / 1000, .tv_nsec = (long)(ms % 1000) * 1000000L};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
}

static void fill_frame(oa_can_frame_t *f, uint32_t id, uint32_t index)
{
    memset(f, 0, sizeof *f);
    f->id = id;
    f->extended = id > 0x7ffu;
    f->dlc = 8;
    for (int b = 0; b < 4; b++) {
        f->data[b] = (uint8_t)(index >> (8 * b));
        f->data[4 + b] = (uint8_t)(~index >> (8 * b));
    }
}

static void print_can_counters(const oa_linux_can_t *can)
{
    printf("sent=%u enobufs_backoffs=%u failures=%u error_frames=%u bus_off=%u reopens=%u down_events=%u\n",
           can->count.sent, can->count.enobufs_backoffs, can->count.failures, can->count.error_frames,
           can->count.bus_off, can->count.reopens, can->count.down_events);
    printf("last_error=%s\n", can->last_error);
}

static int cmd_can_send(const char *ifname, uint32_t n, uint32_t id, uint32_t period_ms)
{
    oa_linux_can_t can;
    char err[160];
    oa_err_t open_rc = oa_linux_can_open(&can, ifname, err, sizeof err);
    if (open_rc != OA_OK) {
        /* An absent interface is not fatal: the HAL re-opens it by name once it appears. */
        printf("open_error=%s\n", err);
        if (open_rc != OA_ERR_IO || period_ms == 0) {
            return 1;
        }
    }
    uint32_t first_fail = 0, last_fail = 0, fails = 0, resumed = 0;
    for (uint32_t i = 0; i < n; i++) {
        oa_can_frame_t f;
        fill_frame(&f, id, i);
        int rc = oa_linux_can_send(&can, &f);
        if (rc != OA_OK) {
            if (fails++ == 0) {
                first_fail = i;
            }
            last_fail = i;
        } else if (fails > 0 && resumed == 0) {
            resumed = i;
        }
        if (period_ms > 0) {
            sleep_ms(period_ms);
        }
    }
    print_can_counters(&can);
    printf("first_fail=%u last_fail=%u resumed_at=%u\n", first_fail, last_fail, resumed);
    oa_linux_can_close(&can);
    return period_ms > 0 ? 0 : (can.count.sent == n ? 0 : 1);
}

static int cmd_can_errors(const char *ifname, uint32_t want, uint32_t seconds)
{
    oa_linux_can_t can;
    char err[160];
    if (oa_linux_can_open(&can, ifname, err, sizeof err) != OA_OK) {
        printf("open_error=%s\n", err);
        return 1;
    }
    /* Tell the VM script the socket is listening, so it injects only now. */
    printf("listening\n");
    fflush(stdout);
    uint64_t end = mono_ns() + (uint64_t)seconds * 1000000000u;
    while (can.count.error_frames < want && mono_ns() < end) {
        struct pollfd pfd = {.fd = oa_linux_can_fd(&can), .events = POLLIN, .revents = 0};
        if (poll(&pfd, 1, 100) > 0) {
            oa_linux_can_poll(&can);
        }
    }
    print_can_counters(&can);
    oa_linux_can_close(&can);
    return can.count.error_frames == want ? 0 : 1;
}

static int cmd_can_open(const char *ifname)
{
    oa_linux_can_t can;
    char err[160];
    int rc = oa_linux_can_open(&can, ifname, err, sizeof err);
    printf("open_rc=%d\nopen_error=%s\n", rc, err);
    oa_can_frame_t f;
    fill_frame(&f, 0x123, 0);
    int send_rc = oa_linux_can_send(&can, &f);
    printf("send_rc=%d\n", send_rc);
    print_can_counters(&can);
    oa_linux_can_close(&can);
    return 0;
}

/* One candump -L line: "(sec.usec) iface ID#HEX". */
static int parse_candump(const char *line, char *stamp, size_t stamplen, oa_can_frame_t *f)
{
    const char *close_paren = strchr(line, ')');
    const char *space = close_paren ? strchr(close_paren + 2, ' ') : NULL;
    const char *hash = space ? strchr(space, '#') : NULL;
    if (line[0] != '(' || close_paren == NULL || space == NULL || hash == NULL) {
        return -1;
    }
    snprintf(stamp, stamplen, "%.*s", (int)(close_paren - line), line);
    memset(f, 0, sizeof *f);
    f->id = (uint32_t)strtoul(space + 1, NULL, 16);
    f->extended = (hash - space - 1) == 8;
    const char *p = hash + 1;
    while (f->dlc < 8 && p[0] && p[1] && p[0] != '\n') {
        char byte[3] = {p[0], p[1], 0};
        f->data[f->dlc++] = (uint8_t)strtoul(byte, NULL, 16);
        p += 2;
    }
    return 0;
}

static int cmd_can_play(const char *ifname, const char *log_path, uint32_t gap_us)
{
    FILE *in = fopen(log_path, "r");
    if (in == NULL) {
        printf("error=cannot read %s\n", log_path);
        return 1;
    }
    oa_linux_can_t can;
    char err[160];
    if (oa_linux_can_open(&can, ifname, err, sizeof err) != OA_OK) {
        printf("open_error=%s\n", err);
        fclose(in);
        return 1;
    }
    char line[128], stamp[40], prev[40] = "";
    uint32_t frames = 0, bad = 0;
    while (fgets(line, sizeof line, in) != NULL) {
        oa_can_frame_t f;
        if (parse_candump(line, stamp, sizeof stamp, &f) != 0) {
            bad++;
            continue;
        }
        if (prev[0] && strcmp(prev, stamp) != 0 && gap_us > 0) {
            struct timespec ts = {.tv_sec = 0, .tv_nsec = (long)gap_us * 1000L};
            nanosleep(&ts, NULL);
        }
        memcpy(prev, stamp, sizeof prev);
        frames++;
        oa_linux_can_send(&can, &f);
    }
    fclose(in);
    printf("log_frames=%u bad_lines=%u\n", frames, bad);
    print_can_counters(&can);
    oa_linux_can_close(&can);
    return can.count.sent == frames && bad == 0 ? 0 : 1;
}

static int write_text(const char *path, const char *text)
{
    int fd = open(path, O_WRONLY);
    if (fd < 0) {
        return -1;
    }
    ssize_t n = write(fd, text, strlen(text));
    close(fd);
    return n == (ssize_t)strlen(text) ? 0 : -1;
}

static int read_text(const char *path, char *buf, size_t cap)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0) {
        return -1;
    }
    ssize_t n = read(fd, buf, cap - 1);
    close(fd);
    if (n < 0) {
        return -1;
    }
    buf[n] = '\0';
    buf[strcspn(buf, "\n")] = '\0';
    return 0;
}

static int cmd_gpio_pps(const char *spec, const char *pull_path, uint32_t n)
{
    oa_linux_gpio_t pps;
    oa_linux_gpio_config_t cfg;
    oa_linux_gpio_default_config(&cfg);
    cfg.consumer = "oa-pps";
    char err[160];
    if (write_text(pull_path, "pull-down") != 0) {
        printf("error=cannot write %s (%s)\n", pull_path, strerror(errno));
        return 1;
    }
    if (oa_linux_gpio_open_pps(&pps, spec, &cfg, err, sizeof err) != OA_OK) {
        printf("open_error=%s\n", err);
        return 1;
    }
    uint32_t ok = 0;
    uint64_t prev_ts = 0;
    for (uint32_t i = 0; i < n; i++) {
        uint64_t t0 = mono_ns();
        write_text(pull_path, "pull-up");
        uint64_t t1 = mono_ns();
        struct pollfd pfd = {.fd = oa_linux_gpio_fd(&pps), .events = POLLIN, .revents = 0};
        uint64_t ts = 0;
        int got = 0;
        if (poll(&pfd, 1, 1000) > 0) {
            got = oa_linux_gpio_read_edge(&pps, &ts);
        }
        int in_window = got == 1 && ts >= t0 && ts <= t1;
        printf("edge=%u got=%d ts_ns=%llu before_ns=%llu after_ns=%llu since_prev_ms=%.3f in_window=%d\n", i, got,
               (unsigned long long)ts, (unsigned long long)t0, (unsigned long long)t1,
               prev_ts ? (double)(ts - prev_ts) / 1e6 : 0.0, in_window);
        ok += (uint32_t)in_window;
        prev_ts = ts;
        sleep_ms(100);
        write_text(pull_path, "pull-down");
        sleep_ms(100);
        /* The falling edge must not appear: only rising edges were requested. */
        uint64_t extra = 0;
        if (oa_linux_gpio_read_edge(&pps, &extra) != 0) {
            printf("unexpected_event_after_fall=%u\n", i);
            ok = 0;
        }
    }
    printf("rising_edges=%u other_events=%u read_failures=%u in_window=%u of=%u\n", pps.count.rising_edges,
           pps.count.other_events, pps.count.read_failures, ok, n);
    oa_linux_gpio_close(&pps);
    return ok == n && pps.count.rising_edges == n ? 0 : 1;
}

static int cmd_gpio_led(const char *spec, const char *value_path)
{
    oa_linux_gpio_t led;
    oa_linux_gpio_config_t cfg;
    oa_linux_gpio_default_config(&cfg);
    cfg.consumer = "oa-led";
    char err[160];
    if (oa_linux_gpio_open_led(&led, spec, &cfg, err, sizeof err) != OA_OK) {
        printf("open_error=%s\n", err);
        return 1;
    }
    int good = 0;
    const int pattern[4] = {1, 0, 1, 0};
    for (int i = 0; i < 4; i++) {
        oa_linux_gpio_set(&led, pattern[i]);
        char v[16] = "";
        read_text(value_path, v, sizeof v);
        printf("led_set=%d sim_value=%s\n", pattern[i], v);
        good += (atoi(v) == pattern[i]);
    }
    printf("matches=%d of=4 set_failures=%u\n", good, led.count.set_failures);
    oa_linux_gpio_close(&led);
    return good == 4 ? 0 : 1;
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (argc >= 5 && strcmp(argv[1], "can-send") == 0) {
        return cmd_can_send(argv[2], (uint32_t)strtoul(argv[3], NULL, 0), (uint32_t)strtoul(argv[4], NULL, 16), 0);
    }
    if (argc >= 5 && strcmp(argv[1], "can-stream") == 0) {
        return cmd_can_send(argv[2], (uint32_t)strtoul(argv[3], NULL, 0), 0x321, (uint32_t)strtoul(argv[4], NULL, 0));
    }
    if (argc >= 5 && strcmp(argv[1], "can-errors") == 0) {
        return cmd_can_errors(argv[2], (uint32_t)strtoul(argv[3], NULL, 0), (uint32_t)strtoul(argv[4], NULL, 0));
    }
    if (argc >= 3 && strcmp(argv[1], "can-open") == 0) {
        return cmd_can_open(argv[2]);
    }
    if (argc >= 5 && strcmp(argv[1], "can-play") == 0) {
        return cmd_can_play(argv[2], argv[3], (uint32_t)strtoul(argv[4], NULL, 0));
    }
    if (argc >= 5 && strcmp(argv[1], "gpio-pps") == 0) {
        return cmd_gpio_pps(argv[2], argv[3], (uint32_t)strtoul(argv[4], NULL, 0));
    }
    if (argc >= 4 && strcmp(argv[1], "gpio-led") == 0) {
        return cmd_gpio_led(argv[2], argv[3]);
    }
    fprintf(stderr, "usage: see the comment at the top of oa_vm_probe.c\n");
    return 2;
}
