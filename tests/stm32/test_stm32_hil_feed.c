/*
 * test_stm32_hil_feed.c - the HIL sample-feed parser of hal/stm32f2 (hil_feed.h), on the host.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hil_feed.h"

/* Push text; return the kind of the last completed record and how many samples it saw. */
static hil_feed_kind_t push_text(hil_feed_t *feed, const char *text, hil_feed_record_t *rec, int *samples)
{
    hil_feed_kind_t last = HIL_FEED_NONE;
    for (size_t i = 0; text[i] != '\0'; i++) {
        hil_feed_kind_t k = hil_feed_push(feed, (uint8_t)text[i], rec);
        if (k != HIL_FEED_NONE) {
            last = k;
            if (k == HIL_FEED_SAMPLE && samples != NULL) {
                (*samples)++;
            }
        }
    }
    return last;
}

static void setup_feed(hil_feed_t *feed)
{
    hil_feed_config_t cfg;
    hil_feed_default_config(&cfg);
    assert_int_equal(hil_feed_init(feed, &cfg), OA_OK);
}

static void test_sample_and_end(void **state)
{
    (void)state;
    hil_feed_t feed;
    hil_feed_record_t rec;
    setup_feed(&feed);
    assert_int_equal(push_text(&feed, "S 2048 0\n", &rec, NULL), HIL_FEED_SAMPLE);
    assert_int_equal(rec.code, 2048);
    assert_int_equal(rec.gps_bytes, 0u);
    assert_int_equal(push_text(&feed, "S 4095 4294967295\r\n", &rec, NULL), HIL_FEED_SAMPLE);
    assert_int_equal(rec.code, 4095);
    assert_int_equal(rec.gps_bytes, 4294967295u);
    assert_int_equal(push_text(&feed, "E\n", &rec, NULL), HIL_FEED_END);
    assert_int_equal(feed.records, 3u);
    assert_int_equal(feed.rejected, 0u);
}

static void test_rejects_are_counted_and_nothing_else_lost(void **state)
{
    (void)state;
    static const char *bad[] = {"S 4096 0\n", "S 12\n", "S  1 2\n", "X 1 2\n", "S 1 2 3\n", "S 1 99999999999\n",
                                "S -1 0\n", "E E\n", "S 1 2x\n"};
    hil_feed_t feed;
    hil_feed_record_t rec;
    setup_feed(&feed);
    int samples = 0;
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        assert_int_equal(push_text(&feed, bad[i], &rec, &samples), HIL_FEED_NONE);
        assert_int_equal(feed.rejected, i + 1u);
        /* the next good record still parses */
        assert_int_equal(push_text(&feed, "S 7 9\n", &rec, &samples), HIL_FEED_SAMPLE);
        assert_int_equal(rec.code, 7);
        assert_int_equal(rec.gps_bytes, 9u);
    }
    assert_int_equal(samples, (int)(sizeof(bad) / sizeof(bad[0])));
}

static void test_overlong_line(void **state)
{
    (void)state;
    hil_feed_t feed;
    hil_feed_record_t rec;
    setup_feed(&feed);
    char line[HIL_FEED_LINE_MAX + 8];
    memset(line, '1', sizeof(line));
    memcpy(line, "S 1 ", 4);
    line[sizeof(line) - 2] = '\n';
    line[sizeof(line) - 1] = '\0';
    assert_int_equal(push_text(&feed, line, &rec, NULL), HIL_FEED_NONE);
    assert_int_equal(feed.overlong, 1u);
    assert_int_equal(feed.rejected, 1u);
    assert_int_equal(push_text(&feed, "S 1 1\n", &rec, NULL), HIL_FEED_SAMPLE);
    /* empty lines are neither records nor rejections */
    assert_int_equal(push_text(&feed, "\n\r\n", &rec, NULL), HIL_FEED_NONE);
    assert_int_equal(feed.rejected, 1u);
}

static void test_init_null(void **state)
{
    (void)state;
    hil_feed_config_t cfg;
    hil_feed_default_config(&cfg);
    assert_int_equal(hil_feed_init(NULL, &cfg), OA_ERR_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sample_and_end),
        cmocka_unit_test(test_rejects_are_counted_and_nothing_else_lost),
        cmocka_unit_test(test_overlong_line),
        cmocka_unit_test(test_init_null),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
