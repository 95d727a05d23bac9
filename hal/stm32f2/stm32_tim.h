/*
 * stm32_tim.h - the general-purpose 32-bit timers TIM2 (sample clock) and TIM5 (free-running
 * cycle counter for cost measurement).
 */
#ifndef STM32_TIM_H
#define STM32_TIM_H

#include <stdbool.h>
#include <stdint.h>

#include "stm32f2_regs.h"

typedef struct {
    uint32_t timer_hz;    /* the timer's input clock */
    uint32_t rate_hz;     /* update interrupts per second */
    bool emulator;        /* QEMU: PSC must stay 0 (a non-zero prescaler livelocks it) */
    uint8_t irq;          /* NVIC interrupt number */
    uint8_t irq_priority; /* NVIC priority byte */
} stm32_tim_config_t;

/* 10 Hz from the 60 MHz APB1 timer clock, hardware prescaler. */
void stm32_tim_default_config(stm32_tim_config_t *cfg);

/* Start a periodic update interrupt at cfg->rate_hz. On hardware PSC divides down to
 * 10 kHz and ARR counts the rest; under the emulator PSC = 0 and ARR = timer_hz/rate - 1
 * (fits the 32-bit TIM2/TIM5). Returns the ARR programmed. */
uint32_t stm32_tim_start_periodic(stm32_tim_t *tim, const stm32_tim_config_t *cfg);

/* Start a free-running up-counter over the full 32 bits, PSC = 0, no interrupt. Under
 * QEMU with -icount shift=0 it counts emulated nanoseconds = instructions, repeatably. */
void stm32_tim_start_free(stm32_tim_t *tim);

/* Acknowledge the update interrupt; true when it was pending. */
bool stm32_tim_ack_update(stm32_tim_t *tim);

/* The counter (wraps modulo 2^32: subtract two readings as uint32_t). */
uint32_t stm32_tim_count(const stm32_tim_t *tim);

#endif /* STM32_TIM_H */
