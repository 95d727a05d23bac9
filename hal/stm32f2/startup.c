/*
 * startup.c - reset handler, vector table and run-time set-up of the STM32F205 image.
 *
 * Written in C (the M3 loads SP from the first vector, so no assembly is needed): copy
 * .data, clear .bss, paint the unused stack with a pattern so board_stack_high_water()
 * can report the deepest use, then call main(). Every interrupt that the board does not
 * handle lands in one default handler that counts it and returns, so a stray IRQ cannot
 * wedge the loop silently (the count is part of the board's status line).
 */
#include <stdint.h>

#include "stm32_board.h"
#include "stm32f2_regs.h"

/* the names the linker script (stm32f205rf.ld) defines: reserved on purpose */
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _sstack, _estack; // NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp)

int main(void);
void stm32_reset_handler(void);
void stm32_default_handler(void);
void stm32_fault_handler(void);

/* Board interrupt handlers (stm32_board.c); weak so a test image may leave one out. */
void stm32_tim2_irq(void) __attribute__((weak, alias("stm32_default_handler")));
void stm32_usart1_irq(void) __attribute__((weak, alias("stm32_default_handler")));
void stm32_usart3_irq(void) __attribute__((weak, alias("stm32_default_handler")));

#define STACK_PAINT 0xC0FFEE55u
/* Keep the words the painting loop itself is using. */
#define STACK_PAINT_MARGIN_WORDS 16u

volatile uint32_t stm32_stray_irqs;

void stm32_default_handler(void)
{
    stm32_stray_irqs++;
}

/* A fault is a bug: on hardware, stop and let the watchdog reset the board; under the
 * emulator, end the run with a failure status so the test sees it. */
void stm32_fault_handler(void)
{
    board_fault_stop(0xFA);
}

void stm32_reset_handler(void)
{
    const uint32_t *src = &_sidata;
    /* cppcheck-suppress comparePointers ; _sdata.._edata bound one section (the linker
     * script), the one object this loop walks */
    for (uint32_t *dst = &_sdata; dst < &_edata;) {
        *dst++ = *src++;
    }
    /* cppcheck-suppress comparePointers ; _sbss.._ebss: one section, as above */
    for (uint32_t *dst = &_sbss; dst < &_ebss;) {
        *dst++ = 0u;
    }
    uint32_t sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    uint32_t *paint_end = (uint32_t *)(uintptr_t)sp - STACK_PAINT_MARGIN_WORDS;
    for (uint32_t *word = &_sstack; word < paint_end;) {
        *word++ = STACK_PAINT;
    }
    STM32_SCB_VTOR = 0x08000000u;
    (void)main();
    board_fault_stop(0xEE);
}

uint32_t board_stack_size(void)
{
    return (uint32_t)((uintptr_t)&_estack - (uintptr_t)&_sstack);
}

uint32_t board_stack_high_water(void)
{
    const uint32_t *word = &_sstack;
    /* cppcheck-suppress comparePointers ; _sstack.._estack: the stack region, as above */
    while (word < &_estack && *word == STACK_PAINT) {
        word++;
    }
    return (uint32_t)((uintptr_t)&_estack - (uintptr_t)word);
}

typedef void (*stm32_vector_t)(void);

#define V_DEF stm32_default_handler

/* Index 0 is the initial MSP, 1..15 the core exceptions, 16.. the device IRQs. */
__attribute__((section(".isr_vector"), used)) const stm32_vector_t stm32_vectors[16 + STM32_IRQ_COUNT] = {
    [0] = (stm32_vector_t)(void *)&_estack,
    [1] = stm32_reset_handler,
    [2] = V_DEF,                /* NMI */
    [3] = stm32_fault_handler,  /* HardFault */
    [4] = stm32_fault_handler,  /* MemManage */
    [5] = stm32_fault_handler,  /* BusFault */
    [6] = stm32_fault_handler,  /* UsageFault */
    [11] = V_DEF,               /* SVCall */
    [12] = V_DEF,               /* DebugMon */
    [14] = V_DEF,               /* PendSV */
    [15] = V_DEF,               /* SysTick */
    [16 + STM32_IRQ_ADC] = V_DEF,
    [16 + STM32_IRQ_TIM2] = stm32_tim2_irq,
    [16 + STM32_IRQ_USART1] = stm32_usart1_irq,
    [16 + STM32_IRQ_USART2] = V_DEF,
    [16 + STM32_IRQ_USART3] = stm32_usart3_irq,
    [16 + STM32_IRQ_TIM5] = V_DEF,
};
