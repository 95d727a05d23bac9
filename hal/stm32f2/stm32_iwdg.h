/*
 * stm32_iwdg.h - the independent watchdog (LSI clocked; once started it cannot be stopped).
 */
#ifndef STM32_IWDG_H
#define STM32_IWDG_H

#include <stdint.h>

/* Start it with board.h's prescaler and reload (~1 s). */
void stm32_iwdg_start(void);

/* Reload the counter: once per main-loop pass that did its work. */
void stm32_iwdg_kick(void);

#endif /* STM32_IWDG_H */
