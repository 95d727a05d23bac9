/*
 * board.h - everything specific to the oneaxis STM32F205RF board, in one place.
 *
 * Crystal, clock tree, pin-out, baud rates, interrupt priorities and watchdog period. The
 * peripheral drivers of hal/stm32f2 take their numbers from here and nowhere else, so a
 * re-spin of the board changes this file only.
 */
#ifndef BOARD_H
#define BOARD_H

/* 8 MHz HSE crystal -> PLL (M=8, N=240, P=2, Q=5) -> 120 MHz SYSCLK, 48 MHz USB clock. */
#define BOARD_HSE_HZ 8000000u
#define BOARD_PLL_M 8u
#define BOARD_PLL_N 240u
#define BOARD_PLL_P 2u
#define BOARD_PLL_Q 5u
#define BOARD_SYSCLK_HZ 120000000u
/* AHB /1, APB1 /4 (30 MHz, its timers x2 = 60 MHz), APB2 /2 (60 MHz). */
#define BOARD_APB1_HZ 30000000u
#define BOARD_APB2_HZ 60000000u
#define BOARD_APB1_TIMER_HZ 60000000u
/* The 16 MHz HSI the chip starts on, kept (all buses /1) if HSE or the PLL fails. */
#define BOARD_HSI_HZ 16000000u
/* 120 MHz at 2.7-3.6 V needs 3 flash wait states (RM0033 table 3). */
#define BOARD_FLASH_WAIT_STATES 3u
/* Upper bound on polling a ready flag: QEMU has no RCC model and never sets one. */
#define BOARD_READY_TIMEOUT_LOOPS 100000u

/* Timers under QEMU count at a fixed 1 GHz whatever the clock tree, and a non-zero
 * prescaler livelocks its model: the emulator branch uses PSC = 0 and this rate. */
#define BOARD_EMU_TIMER_HZ 1000000000u

/* Pin-out (AF numbers from the STM32F205 datasheet, table 9). */
#define BOARD_GPS_USART_AF 7u   /* USART1: PA9 TX, PA10 RX -> GPS receiver */
#define BOARD_OUT_USART_AF 7u   /* USART2: PA2 TX, PA3 RX  -> output sentences */
#define BOARD_HIL_USART_AF 7u   /* USART3: PB10 TX, PB11 RX -> HIL sample feed / bench */
#define BOARD_CAN_AF 9u         /* CAN1: PB8 RX, PB9 TX -> transceiver */
#define BOARD_ACCEL_ADC_CHANNEL 0u /* PA0 = ADC123_IN0: accelerometer output */
#define BOARD_LED_PIN 13u       /* PC13, active high */

/* Baud rates: the Garmin receiver ships at 4800 and is switched by its set-up sentences. */
#ifndef BOARD_GPS_BAUD
#define BOARD_GPS_BAUD 4800u
#endif
#define BOARD_OUT_BAUD 115200u
#define BOARD_HIL_BAUD 115200u
#define BOARD_CAN_BITRATE 500000u

/* NVIC priorities (0 = most urgent; the M3 implements the top 4 bits). UART RX ranks
 * above the timer: a GPS byte is lost after one character time at 9600 baud (1 ms) while
 * a sample start may wait that long without harm. */
#define BOARD_PRIO_USART_GPS 0x40u
#define BOARD_PRIO_USART_HIL 0x50u
#define BOARD_PRIO_TIM2 0x60u

/* Independent watchdog: LSI ~32 kHz / 32 = 1 kHz, reload 1000 -> ~1 s (the main loop
 * runs every 100 ms; the GPS set-up at 4800 baud takes < 300 ms). */
#define BOARD_IWDG_PRESCALER_CODE 3u /* /32 */
#define BOARD_IWDG_RELOAD 1000u

/* Polled transmit: give up on a byte after this many TXE polls and count it. */
#define BOARD_TX_TIMEOUT_LOOPS 200000u

#endif /* BOARD_H */
