/*
 * stm32_iwdg.c - independent watchdog.
 */
#include "stm32_iwdg.h"

#include "board.h"
#include "stm32f2_regs.h"

void stm32_iwdg_start(void)
{
    STM32_IWDG->KR = IWDG_KEY_START;
    STM32_IWDG->KR = IWDG_KEY_UNLOCK;
    STM32_IWDG->PR = BOARD_IWDG_PRESCALER_CODE;
    STM32_IWDG->RLR = BOARD_IWDG_RELOAD;
    STM32_IWDG->KR = IWDG_KEY_RELOAD;
}

void stm32_iwdg_kick(void)
{
    STM32_IWDG->KR = IWDG_KEY_RELOAD;
}
