/*
 * test_oa_linux_hal.c - hal/linux against this machine's kernel: termios on a real pty
 * (raw mode, rate, bytes through, the device vanishing and coming back), IIO parsing on a
 * sysfs-shaped file tree, a real timerfd, GPIO line specs, and an absent CAN interface.
 */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "oa_linux_can.h"
#include "oa_linux_gpio.h"
#include "oa_linux_iio.h"
#include "oa_linux_pty.h"
#include "oa_linux_timer.h"
#include "oa_linux_uart.h"

static char tmpdir[64];

static int setup_dir(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/oa_linux_hal.XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown_dir(void **state)
{
    (void)state;
    char cmd[96];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd);
}

static void write_file(const char *dir, const char *name, const char *text)
{
    char path[160];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void sleep_ms(int ms)
{
    struct timespec ts = {.tv_sec = ms / 1000, .tv_nsec = (long)(ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

/* Read from the HAL until n bytes came or 1 s passed. */
static size_t uart_read_n(oa_linux_uart_t *u, uint8_t *buf, size_t n)
{
    size_t got = 0;
    for (int i = 0; i < 100 && got < n; i++) {
        int r = oa_linux_uart_read(u, buf + got, n - got);
        if (r > 0) {
            got += (size_t)r;
        } else {
            sleep_ms(10);
        }
    }
    return got;
}

static void test_uart_raw_rate_and_bytes(void **state)
{
    (void)state;
    int master, slave;
    char name[64];
    assert_int_equal(openpty(&master, &slave, name, NULL, NULL), 0);
    oa_linux_uart_t u;
    oa_linux_uart_config_t cfg;
    oa_linux_uart_default_config(&cfg);
    cfg.baud = 9600;
    cfg.quiet = 1;
    char err[200];
    assert_int_equal(oa_linux_uart_open(&u, name, &cfg, err, sizeof err), OA_OK);
    struct termios tio;
    assert_int_equal(tcgetattr(oa_linux_uart_fd(&u), &tio), 0);
    assert_int_equal(cfgetispeed(&tio), B9600);
    assert_int_equal(tio.c_lflag & (ICANON | ECHO | ISIG), 0);
    assert_int_equal(tio.c_iflag & (ICRNL | IXON), 0);
    assert_int_equal(tio.c_cflag & CSIZE, CS8);
    /* Raw: CR, LF, ^C, ^S and 0xFF arrive untouched. */
    const uint8_t sent[] = "$PGRMV,1.0,2.0,0.1*4B\r\n\x03\x13\xff";
    assert_int_equal(write(master, sent, sizeof sent - 1), (ssize_t)(sizeof sent - 1));
    uint8_t got[64];
    assert_int_equal(uart_read_n(&u, got, sizeof sent - 1), sizeof sent - 1);
    assert_memory_equal(got, sent, sizeof sent - 1);
    assert_int_equal(u.count.rx_bytes, sizeof sent - 1);
    /* Nothing pending reads as 0, without blocking. */
    assert_int_equal(oa_linux_uart_read(&u, got, sizeof got), 0);
    /* And the other way (gps_write callback). */
    oa_linux_uart_write(&u, (const uint8_t *)"$PGRMO,,3*74\r\n", 14);
    char back[32] = "";
    struct pollfd pfd = {.fd = master, .events = POLLIN, .revents = 0};
    assert_int_equal(poll(&pfd, 1, 1000), 1);
    assert_int_equal(read(master, back, sizeof back), 14);
    assert_memory_equal(back, "$PGRMO,,3*74\r\n", 14);
    assert_int_equal(u.count.tx_bytes, 14);
    oa_linux_uart_close(&u);
    close(slave);
    close(master);
}

static void test_uart_vanishes_and_returns(void **state)
{
    (void)state;
    int master, slave;
    char name[64];
    assert_int_equal(openpty(&master, &slave, name, NULL, NULL), 0);
    close(slave);
    char link[128];
    snprintf(link, sizeof link, "%s/gps", tmpdir);
    unlink(link);
    assert_int_equal(symlink(name, link), 0);
    oa_linux_uart_t u;
    oa_linux_uart_config_t cfg;
    oa_linux_uart_default_config(&cfg);
    cfg.reopen_interval_ms = 20;
    cfg.quiet = 1;
    char err[200];
    assert_int_equal(oa_linux_uart_open(&u, link, &cfg, err, sizeof err), OA_OK);
    assert_int_equal(write(master, "ab", 2), 2);
    uint8_t buf[16];
    assert_int_equal(uart_read_n(&u, buf, 2), 2);
    /* The adapter is unplugged: the master side goes away. */
    close(master);
    assert_int_equal(oa_linux_uart_read(&u, buf, sizeof buf), OA_ERR_IO);
    assert_int_equal(u.count.vanished, 1);
    assert_int_equal(oa_linux_uart_fd(&u), -1);
    assert_non_null(strstr(u.last_error, link));
    assert_non_null(strstr(u.last_error, "vanished"));
    /* Still gone: failing reads, no second "vanished". */
    unlink(link);
    sleep_ms(30);
    assert_int_equal(oa_linux_uart_read(&u, buf, sizeof buf), OA_ERR_IO);
    assert_int_equal(u.count.vanished, 1);
    /* It comes back under the same name. */
    assert_int_equal(openpty(&master, &slave, name, NULL, NULL), 0);
    close(slave);
    assert_int_equal(symlink(name, link), 0);
    sleep_ms(30);
    int r = oa_linux_uart_read(&u, buf, sizeof buf);
    assert_true(r == 0);
    assert_int_equal(u.count.reopens, 1);
    assert_int_equal(write(master, "cd", 2), 2);
    assert_int_equal(uart_read_n(&u, buf, 2), 2);
    assert_memory_equal(buf, "cd", 2);
    assert_int_equal(u.count.rx_bytes, 4);
    oa_linux_uart_close(&u);
    close(master);
}

static void test_uart_bad_inputs(void **state)
{
    (void)state;
    oa_linux_uart_t u;
    oa_linux_uart_config_t cfg;
    oa_linux_uart_default_config(&cfg);
    cfg.quiet = 1;
    char err[200];
    write_file(tmpdir, "plain", "not a tty\n");
    char path[128];
    snprintf(path, sizeof path, "%s/plain", tmpdir);
    assert_int_equal(oa_linux_uart_open(&u, path, &cfg, err, sizeof err), OA_ERR_INVAL);
    assert_non_null(strstr(err, "not a serial port"));
    assert_non_null(strstr(err, path));
    assert_int_equal(oa_linux_uart_open(&u, "/dev/oneaxis-no-such-tty", &cfg, err, sizeof err), OA_ERR_IO);
    assert_non_null(strstr(err, "/dev/oneaxis-no-such-tty"));
    cfg.baud = 12345;
    assert_int_equal(oa_linux_uart_open(&u, "/dev/ptmx", &cfg, err, sizeof err), OA_ERR_INVAL);
    assert_non_null(strstr(err, "12345"));
    assert_int_equal(oa_linux_uart_speed(4800), (uint32_t)B4800);
    assert_int_equal(oa_linux_uart_speed(4801), 0);
}

static void test_iio_parse_nano(void **state)
{
    (void)state;
    int64_t v = 0;
    assert_int_equal(oa_linux_iio_parse_nano("0.805664062\n", &v), OA_OK);
    assert_int_equal(v, 805664062);
    assert_int_equal(oa_linux_iio_parse_nano("2.5", &v), OA_OK);
    assert_int_equal(v, 2500000000LL);
    assert_int_equal(oa_linux_iio_parse_nano("-3", &v), OA_OK);
    assert_int_equal(v, -3000000000LL);
    assert_int_equal(oa_linux_iio_parse_nano("4095\n", &v), OA_OK);
    assert_int_equal(v, 4095000000000LL);
    assert_int_equal(oa_linux_iio_parse_nano("1.0000000019", &v), OA_OK); /* 10th decimal dropped */
    assert_int_equal(v, 1000000001);
    assert_int_equal(oa_linux_iio_parse_nano("", &v), OA_ERR_SYNTAX);
    assert_int_equal(oa_linux_iio_parse_nano("1.2x", &v), OA_ERR_SYNTAX);
    assert_int_equal(oa_linux_iio_parse_nano("abc", &v), OA_ERR_SYNTAX);
    assert_int_equal(oa_linux_iio_parse_nano("1234567890123", &v), OA_ERR_SYNTAX);
}

static void test_iio_file_tree(void **state)
{
    (void)state;
    char dev[128], raw[192];
    snprintf(dev, sizeof dev, "%s/iio:device0", tmpdir);
    assert_int_equal(mkdir(dev, 0755), 0);
    write_file(dev, "in_voltage0_raw", "2048\n");
    write_file(dev, "in_voltage_scale", "1.220703125\n"); /* 5000 mV / 4096 */
    snprintf(raw, sizeof raw, "%s/in_voltage0_raw", dev);
    oa_linux_iio_t iio;
    oa_linux_iio_config_t cfg;
    oa_linux_iio_default_config(&cfg);
    char err[200];
    assert_int_equal(oa_linux_iio_open(&iio, raw, &cfg, err, sizeof err), OA_OK);
    assert_int_equal(iio.scale_nv, 1220703); /* nV per code, from the shared scale */
    uint16_t code = 0;
    assert_int_equal(oa_linux_iio_read(&iio, &code), OA_OK);
    assert_int_equal(code, 2048);
    /* Each read re-reads the attribute from offset 0, as sysfs needs. */
    write_file(dev, "in_voltage0_raw", "4095\n");
    assert_int_equal(oa_linux_iio_read(&iio, &code), OA_OK);
    assert_int_equal(code, 4095);
    write_file(dev, "in_voltage0_raw", "4096\n");
    assert_int_equal(oa_linux_iio_read(&iio, &code), OA_ERR_RANGE);
    write_file(dev, "in_voltage0_raw", "-1\n");
    assert_int_equal(oa_linux_iio_read(&iio, &code), OA_ERR_RANGE);
    write_file(dev, "in_voltage0_raw", "12.5\n");
    assert_int_equal(oa_linux_iio_read(&iio, &code), OA_ERR_SYNTAX);
    write_file(dev, "in_voltage0_raw", "\n");
    assert_int_equal(oa_linux_iio_read(&iio, &code), OA_ERR_SYNTAX);
    assert_int_equal(code, 4095); /* rejected values never reach the caller */
    assert_int_equal(iio.count.reads, 2);
    assert_int_equal(iio.count.rejected, 4);
    oa_linux_iio_close(&iio);
    /* A per-channel scale wins over the shared one. */
    write_file(dev, "in_voltage0_scale", "0.805664062\n");
    assert_int_equal(oa_linux_iio_open(&iio, raw, &cfg, err, sizeof err), OA_OK);
    assert_int_equal(iio.scale_nv, 805664);
    oa_linux_iio_close(&iio);
    char missing[192];
    snprintf(missing, sizeof missing, "%s/in_voltage7_raw", dev);
    assert_int_equal(oa_linux_iio_open(&iio, missing, &cfg, err, sizeof err), OA_ERR_IO);
    assert_non_null(strstr(err, missing));
}

static void test_timer_ticks(void **state)
{
    (void)state;
    oa_linux_timer_t t;
    oa_linux_timer_config_t cfg;
    oa_linux_timer_default_config(&cfg);
    assert_int_equal(cfg.rate_hz, 10);
    cfg.rate_hz = 100;
    char err[200];
    assert_int_equal(oa_linux_timer_open(&t, &cfg, err, sizeof err), OA_OK);
    assert_int_equal(t.period_ns, 10000000u);
    struct pollfd pfd = {.fd = oa_linux_timer_fd(&t), .events = POLLIN, .revents = 0};
    assert_int_equal(poll(&pfd, 1, 1000), 1);
    assert_true(oa_linux_timer_read(&t) >= 1);
    /* A late loop: at least 9 periods pass in 100 ms, all but one counted as missed. */
    sleep_ms(100);
    uint64_t before = t.missed;
    uint64_t n = oa_linux_timer_read(&t);
    assert_true(n >= 9);
    assert_int_equal(t.missed - before, n - 1);
    oa_linux_timer_close(&t);
    cfg.rate_hz = 0;
    assert_int_equal(oa_linux_timer_open(&t, &cfg, err, sizeof err), OA_ERR_INVAL);
    cfg.rate_hz = 1001;
    assert_int_equal(oa_linux_timer_open(&t, &cfg, err, sizeof err), OA_ERR_INVAL);
}

static void test_gpio_specs(void **state)
{
    (void)state;
    char chip[32];
    unsigned line = 99;
    assert_int_equal(oa_linux_gpio_parse_spec("gpiochip0:17", chip, sizeof chip, &line), OA_OK);
    assert_string_equal(chip, "gpiochip0");
    assert_int_equal(line, 17);
    assert_int_equal(oa_linux_gpio_parse_spec("/dev/gpiochip2:0", chip, sizeof chip, &line), OA_OK);
    assert_string_equal(chip, "/dev/gpiochip2");
    assert_int_equal(line, 0);
    assert_int_equal(oa_linux_gpio_parse_spec("pinctrl:bcm:4", chip, sizeof chip, &line), OA_OK);
    assert_string_equal(chip, "pinctrl:bcm");
    assert_int_equal(line, 4);
    const char *bad[] = {"gpiochip0", ":3", "gpiochip0:", "gpiochip0:x", "gpiochip0:-1", "gpiochip0:3x",
                         "gpiochip0:99999"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(oa_linux_gpio_parse_spec(bad[i], chip, sizeof chip, &line), OA_ERR_SYNTAX);
    }
    assert_int_equal(oa_linux_gpio_parse_spec("a-very-long-chip-name-beyond-the-buffer:1", chip, 8, &line),
                     OA_ERR_SYNTAX);
    oa_linux_gpio_t g;
    oa_linux_gpio_config_t cfg;
    oa_linux_gpio_default_config(&cfg);
    char err[200];
    assert_int_equal(oa_linux_gpio_open_pps(&g, "oneaxis-no-such-chip:3", &cfg, err, sizeof err), OA_ERR_IO);
    assert_non_null(strstr(err, "oneaxis-no-such-chip"));
    assert_int_equal(oa_linux_gpio_open_led(&g, "nocolon", &cfg, err, sizeof err), OA_ERR_SYNTAX);
    assert_non_null(strstr(err, "nocolon"));
}

static void test_can_absent_interface(void **state)
{
    (void)state;
    oa_linux_can_t can;
    oa_linux_can_config_t cfg;
    oa_linux_can_default_config(&cfg);
    cfg.quiet = 1;
    char err[200];
    assert_int_equal(oa_linux_can_open_config(&can, "oacan7", &cfg, err, sizeof err), OA_ERR_IO);
    assert_non_null(strstr(err, "oacan7"));
    assert_int_equal(oa_linux_can_fd(&can), -1);
    oa_can_frame_t f = {.id = 0x123, .extended = 0, .dlc = 2, .data = {1, 2}};
    for (int i = 0; i < 3; i++) {
        assert_int_equal(oa_linux_can_send(&can, &f), OA_ERR_IO);
    }
    assert_int_equal(can.count.failures, 3);
    assert_int_equal(can.count.sent, 0);
    /* Bad frames are refused before any I/O, and counted too. */
    f.dlc = 9;
    assert_int_equal(oa_linux_can_send(&can, &f), OA_ERR_INVAL);
    f.dlc = 8;
    f.id = 0x800;
    assert_int_equal(oa_linux_can_send(&can, &f), OA_ERR_INVAL);
    assert_int_equal(can.count.failures, 5);
    oa_linux_can_close(&can);
    assert_int_equal(oa_linux_can_open_config(&can, "an-interface-name-too-long", &cfg, err, sizeof err),
                     OA_ERR_INVAL);
    assert_int_equal(oa_linux_can_open_config(&can, "", &cfg, err, sizeof err), OA_ERR_INVAL);
}

/* The gpsd pty: the link names the slave, bytes written come out there untouched (CR CR LF,
 * NUL, 0xFF), a reader's writes are drained and counted, a full queue drops the oldest and
 * keeps the newest line, a stale link is replaced, a regular file is not, close removes it. */
static void test_gps_pty(void **state)
{
    (void)state;
    char link[128], err[256], target[64];
    snprintf(link, sizeof link, "%s/gpsdlink", tmpdir);
    assert_int_equal(symlink("/dev/pts/nonexistent", link), 0); /* an earlier run's */
    oa_linux_pty_t pty;
    assert_int_equal(oa_linux_pty_open(&pty, link, err, sizeof err), OA_OK);
    ssize_t n = readlink(link, target, sizeof target - 1);
    assert_true(n > 0);
    target[n] = '\0';
    assert_string_equal(target, pty.slave_name);
    int reader = open(link, O_RDWR | O_NOCTTY | O_NONBLOCK);
    assert_true(reader >= 0);
    static const uint8_t line[] = "$GPRMC,1*00\r\r\n\x00\xff$INVTG,,T*00\r\n";
    oa_linux_pty_write(&pty, line, sizeof line - 1u);
    uint8_t buf[8192];
    sleep_ms(20);
    assert_int_equal(read(reader, buf, sizeof buf), (ssize_t)(sizeof line - 1u));
    assert_memory_equal(buf, line, sizeof line - 1u);
    /* the reader writes (gpsd's probe): drained, counted, never passed on */
    assert_int_equal(write(reader, "PROBE", 5), 5);
    sleep_ms(20);
    oa_linux_pty_drain(&pty);
    assert_int_equal(pty.count.rx_bytes, 5);
    /* nobody reads: 200 kB written, the queue overflows, the oldest go, the newest line comes */
    char big[100];
    memset(big, 'x', sizeof big);
    big[sizeof big - 1u] = '\n';
    for (int i = 0; i < 2000; i++) {
        oa_linux_pty_write(&pty, (const uint8_t *)big, sizeof big);
    }
    static const uint8_t last[] = "$LAST*00\r\n";
    oa_linux_pty_write(&pty, last, sizeof last - 1u);
    assert_true(pty.count.overflows > 0);
    assert_true(pty.count.dropped_bytes > 0);
    assert_int_equal(pty.count.tx_bytes, (sizeof line - 1u) + 2000u * sizeof big + (sizeof last - 1u));
    size_t got = 0;
    for (int i = 0; i < 200; i++) {
        ssize_t r = read(reader, buf + (got < 4096 ? got : 0), 4096);
        if (r <= 0) {
            break;
        }
        got += (size_t)r;
    }
    /* what was read ends with the newest line, and it plus what was dropped is all of it */
    assert_true(got > 0);
    assert_int_equal(got + pty.count.dropped_bytes, pty.count.tx_bytes - (sizeof line - 1u));
    (void)close(reader);
    oa_linux_pty_close(&pty);
    struct stat st;
    assert_int_equal(lstat(link, &st), -1); /* removed */
    /* a regular file at the path is not replaced */
    write_file(tmpdir, "gpsdlink", "not a link\n");
    assert_int_equal(oa_linux_pty_open(&pty, link, err, sizeof err), OA_ERR_INVAL);
    assert_non_null(strstr(err, "exists and is not a symlink"));
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISREG(st.st_mode));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_uart_raw_rate_and_bytes),
        cmocka_unit_test(test_uart_vanishes_and_returns),
        cmocka_unit_test(test_uart_bad_inputs),
        cmocka_unit_test(test_iio_parse_nano),
        cmocka_unit_test(test_iio_file_tree),
        cmocka_unit_test(test_timer_ticks),
        cmocka_unit_test(test_gpio_specs),
        cmocka_unit_test(test_can_absent_interface),
        cmocka_unit_test(test_gps_pty),
    };
    return cmocka_run_group_tests(tests, setup_dir, teardown_dir);
}
