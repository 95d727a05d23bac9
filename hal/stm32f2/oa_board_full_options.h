/*
 * oa_board_full_options.h - the STM32F205RF board with every feature the host runs (issue 16
 * item 1): the board's buffer sizes (oa_board_options.h) with the dead reckoner, the latency
 * and scale-factor estimators, the vehicle filter's pitch states and the RLS strategy built in.
 *
 * Not the reference image yet: it does not fit the 32 768 B flash / 8 192 B RAM budget (44 488 B /
 * 9 688 B measured for oneaxis-hil.elf, and a worst-case stack of 2 768 B over the 2 560 B
 * reserved; docs/firmware.md "Footprint"), so qemu.footprint fails with it. It links and
 * runs (the STM32F205RF has 768 KB of flash and 128 KB of RAM; the budget is the project's), so
 * the QEMU tests can run against it:
 *   cmake --preset cortex-m3 -B build/cortex-m3-full \
 *         -DONEAXIS_OPTIONS_HEADER=$PWD/hal/stm32f2/oa_board_full_options.h
 */
#ifndef OA_BOARD_FULL_OPTIONS_H
#define OA_BOARD_FULL_OPTIONS_H

#define OA_WITH_DR 1
#define OA_WITH_LATENCY_EST 1
#define OA_WITH_ASF_EST 1
#define OA_WITH_VKF_PITCH 1
#define OA_WITH_RLS 1
#define OA_WITH_LS_STRATEGIES 1
#include "oa_board_options.h"

#endif /* OA_BOARD_FULL_OPTIONS_H */
