/*
 * stm32_board.h - board bring-up: clock tree, pins, LED, emulator probe, semihosting exit
 * and the stack high-water mark. Numbers come from board.h.
 */
#ifndef STM32_BOARD_H
#define STM32_BOARD_H

#include <stdbool.h>
#include <stdint.h>

/* What board_init found and did; printed in the board's status line. */
typedef struct {
    bool emulator;          /* no RCC model answered: running under QEMU netduino2 */
    bool hse_ready;         /* HSE oscillator came up within the timeout */
    bool pll_locked;        /* PLL locked and selected as SYSCLK */
    bool watchdog_reset;    /* the last reset came from the independent watchdog */
    uint32_t apb1_hz;       /* USART2/3 and bxCAN clock */
    uint32_t apb2_hz;       /* USART1 and ADC1 clock */
    uint32_t apb1_timer_hz; /* what TIM2/TIM5 count at (1 GHz under the emulator) */
} board_status_t;

/* Probe for the emulator, then (hardware only) bring HSE -> PLL -> 120 MHz up with bounded
 * waits, set the flash wait states, enable the clocks of every peripheral used and route
 * their pins. Falls back to the 16 MHz HSI if HSE or the PLL does not come up. */
void board_init(board_status_t *status);

/* Status LED (PC13); nothing under the emulator, which has no GPIO model. */
void board_set_led(bool on);

/* End the program: under the emulator through semihosting SYS_EXIT_EXTENDED with this
 * status (QEMU exits with it); on hardware, mask interrupts and spin so the watchdog resets. */
void board_fault_stop(uint32_t code) __attribute__((noreturn));

/* Bytes of the main stack (link-time OA_STACK_SIZE). */
uint32_t board_stack_size(void);

/* Deepest stack use so far, bytes: the painted words that are no longer the pattern. */
uint32_t board_stack_high_water(void);

/* Interrupts that reached the default handler (none should). */
extern volatile uint32_t stm32_stray_irqs;

#endif /* STM32_BOARD_H */
