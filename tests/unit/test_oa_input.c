/* Unit tests for oa_input: the chain's set-up gives exactly the handles the three modules'
 * own defaults and inits give (what the core and the tools used to write out each), honours a
 * caller's configuration and the core's sample rate, skips the parts a caller does not run,
 * and passes on the first module's refusal. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "oa_input.h"

static char buf_a[OA_NMEA_LINE_MAX + 1], buf_b[OA_NMEA_LINE_MAX + 1];

/* The hand-written set-up the callers had, with the rate and reader options given. */
static void by_hand(oa_line_t *line, oa_nmea_t *nmea, oa_align_t *align, const oa_line_config_t *lcfg_in,
                    uint32_t rate_hz)
{
    oa_line_config_t lcfg;
    if (lcfg_in != NULL) {
        lcfg = *lcfg_in;
    } else {
        oa_line_default_config(&lcfg);
    }
    lcfg.buffer = buf_a;
    lcfg.buffer_size = sizeof buf_a;
    oa_nmea_config_t ncfg;
    oa_nmea_default_config(&ncfg);
    oa_align_config_t acfg;
    oa_align_default_config(&acfg);
    if (rate_hz != 0u) {
        acfg.sample_rate_hz = rate_hz;
    }
    assert_int_equal(oa_line_init(line, &lcfg), OA_OK);
    assert_int_equal(oa_nmea_init(nmea, &ncfg), OA_OK);
    assert_int_equal(oa_align_init(align, &acfg), OA_OK);
}

static void test_defaults_are_the_modules(void **state)
{
    (void)state;
    static oa_line_t l1, l2;
    static oa_nmea_t n1, n2;
    static oa_align_t a1, a2;
    /* the same bytes under any padding the inits leave alone */
    memset(&l1, 0xa5, sizeof l1), memset(&l2, 0xa5, sizeof l2);
    memset(&n1, 0xa5, sizeof n1), memset(&n2, 0xa5, sizeof n2);
    memset(&a1, 0xa5, sizeof a1), memset(&a2, 0xa5, sizeof a2);
    by_hand(&l1, &n1, &a1, NULL, 0);
    const oa_input_t chain = {&l2, buf_a, sizeof buf_a, &n2, &a2};
    assert_int_equal(oa_input_init(&chain, NULL, NULL, NULL, 0), OA_OK);
    assert_memory_equal(&l1, &l2, sizeof l1);
    assert_memory_equal(&n1, &n2, sizeof n1);
    assert_memory_equal(&a1, &a2, sizeof a1);

    /* a caller's reader options and the core's rate (oa_app: cfg->nav.sample_rate_hz) */
    oa_line_config_t lcfg;
    oa_line_default_config(&lcfg);
    lcfg.max_len = 40;
    lcfg.allow_no_checksum = true;
    lcfg.buffer = buf_b; /* ignored: the chain's buffer is used */
    memset(&l1, 0x5a, sizeof l1), memset(&l2, 0x5a, sizeof l2);
    memset(&a1, 0x5a, sizeof a1), memset(&a2, 0x5a, sizeof a2);
    by_hand(&l1, &n1, &a1, &lcfg, 20);
    assert_int_equal(oa_input_init(&chain, &lcfg, NULL, NULL, 20), OA_OK);
    assert_memory_equal(&l1, &l2, sizeof l1);
    assert_memory_equal(&a1, &a2, sizeof a1);
}

static void test_parts_and_refusals(void **state)
{
    (void)state;
    static oa_line_t line;
    static oa_nmea_t nmea;
    static oa_align_t align;
    assert_int_equal(oa_input_init(NULL, NULL, NULL, NULL, 0), OA_ERR_INVAL);
    /* the reader alone (the importer's line check): nothing else touched */
    memset(&nmea, 0x77, sizeof nmea);
    const oa_input_t front = {&line, buf_a, sizeof buf_a, NULL, NULL};
    assert_int_equal(oa_input_init(&front, NULL, NULL, NULL, 0), OA_OK);
    assert_int_equal(((const uint8_t *)&nmea)[0], 0x77);
    /* a line buffer shorter than max_len + 1 */
    const oa_input_t short_buf = {&line, buf_a, OA_NMEA_LINE_MAX, &nmea, &align};
    assert_int_equal(oa_input_init(&short_buf, NULL, NULL, NULL, 0), OA_ERR_INVAL);
    /* an alignment rate out of its range (1..1000): the alignment's refusal, the rest set up */
    const oa_input_t all = {&line, buf_a, sizeof buf_a, &nmea, &align};
    assert_int_equal(oa_input_init(&all, NULL, NULL, NULL, 1001), OA_ERR_INVAL);
    assert_int_equal(oa_line_feed(&line, (uint8_t)'$'), OA_LINE_MORE); /* the reader runs */
    oa_align_config_t acfg;
    oa_align_default_config(&acfg);
    acfg.sample_rate_hz = 0; /* the rate argument 0 keeps the configuration's, which is refused */
    assert_int_equal(oa_input_init(&all, NULL, NULL, &acfg, 0), OA_ERR_INVAL);
    assert_int_equal(oa_input_init(&all, NULL, NULL, &acfg, 10), OA_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_are_the_modules),
        cmocka_unit_test(test_parts_and_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
