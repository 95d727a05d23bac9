/*
 * stm32_usart.h - USART1/2/3 of the STM32F2: 8N1, receive interrupt, polled transmit.
 *
 * Receive: the interrupt handler calls stm32_usart_rx_irq(), which hands every byte to
 * the sink (the app's byte ring) and counts overruns. Transmit is polled with a bounded
 * wait per byte: the output rate (one sentence per sample at most) is far below the
 * line rate, and polling keeps the TX path free of a second ring.
 */
#ifndef STM32_USART_H
#define STM32_USART_H

#include <stddef.h>
#include <stdint.h>

#include "stm32f2_regs.h"

typedef void (*stm32_usart_sink_t)(void *ctx, uint8_t byte);

typedef struct {
    uint32_t pclk_hz;        /* clock of the bus the USART sits on */
    uint32_t baud;           /* line rate */
    uint8_t irq;             /* NVIC interrupt number (STM32_IRQ_USARTn) */
    uint8_t irq_priority;    /* NVIC priority byte */
    stm32_usart_sink_t sink; /* receive sink; NULL: receiver off */
    void *sink_ctx;
} stm32_usart_config_t;

/* Caller-owned handle of one USART. */
typedef struct {
    stm32_usart_t *regs;
    stm32_usart_sink_t sink;
    void *sink_ctx;
    uint32_t rx_bytes;     /* bytes received */
    uint32_t rx_overruns;  /* ORE seen: at least one byte lost in hardware */
    uint32_t tx_bytes;     /* bytes written */
    uint32_t tx_timeouts;  /* bytes dropped because TXE did not come within the bound */
} stm32_usart_port_t;

/* 115200 baud, receiver off; the caller sets clock, IRQ and sink. */
void stm32_usart_default_config(stm32_usart_config_t *cfg);

/* Program BRR for cfg->baud from cfg->pclk_hz (16x oversampling, rounded), enable TX
 * (and RX with its interrupt when a sink is given). */
void stm32_usart_init(stm32_usart_port_t *port, stm32_usart_t *regs, const stm32_usart_config_t *cfg);

/* Write len bytes, waiting for TXE at most BOARD_TX_TIMEOUT_LOOPS polls per byte. */
void stm32_usart_write(stm32_usart_port_t *port, const uint8_t *data, size_t len);

/* Longest string stm32_usart_puts writes (a status line). */
#define STM32_USART_PUTS_MAX 640u

/* Write a NUL-terminated string (at most STM32_USART_PUTS_MAX bytes). */
void stm32_usart_puts(stm32_usart_port_t *port, const char *text);

/* Interrupt body: move the received byte (if any) to the sink, count overruns. */
void stm32_usart_rx_irq(stm32_usart_port_t *port);

#endif /* STM32_USART_H */
