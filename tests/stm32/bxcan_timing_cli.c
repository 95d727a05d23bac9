/*
 * bxcan_timing_cli.c - print hal/stm32f2's bxCAN bit timing for a clock and bit rate, for
 * check_can_timing.py to hold against can-calc-bit-timing.
 * Usage: bxcan_timing_cli CLOCK_HZ BITRATE [SAMPLE_POINT_PERMILLE]
 * Output: "brp=.. ts1=.. ts2=.. sjw=.. sp=.. btr=0x........" or "none".
 */
#include <stdio.h>
#include <stdlib.h>

#include "bxcan_timing.h"

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bxcan_timing_cli CLOCK_HZ BITRATE [SP_PERMILLE]\n");
        return 2;
    }
    bxcan_timing_config_t cfg;
    bxcan_timing_default_config(&cfg);
    cfg.clock_hz = (uint32_t)strtoul(argv[1], NULL, 10);
    cfg.bitrate = (uint32_t)strtoul(argv[2], NULL, 10);
    if (argc > 3) {
        cfg.sample_point_permille = (uint16_t)strtoul(argv[3], NULL, 10);
    }
    bxcan_timing_t t;
    if (bxcan_timing_compute(&cfg, &t) != OA_OK) {
        printf("none\n");
        return 0;
    }
    printf("brp=%u ts1=%u ts2=%u sjw=%u sp=%u btr=0x%08x\n", t.brp, t.ts1, t.ts2, t.sjw, t.sample_point_permille,
           (unsigned)t.btr);
    return 0;
}
