/*
 * stm32_usart.c - USART1/2/3 of the STM32F2.
 */
#include "stm32_usart.h"

#include "board.h"

void stm32_usart_default_config(stm32_usart_config_t *cfg)
{
    cfg->pclk_hz = BOARD_APB1_HZ;
    cfg->baud = 115200u;
    cfg->irq = 0u;
    cfg->irq_priority = 0x80u;
    cfg->sink = NULL;
    cfg->sink_ctx = NULL;
}

void stm32_usart_init(stm32_usart_port_t *port, stm32_usart_t *regs, const stm32_usart_config_t *cfg)
{
    port->regs = regs;
    port->sink = cfg->sink;
    port->sink_ctx = cfg->sink_ctx;
    port->rx_bytes = 0u;
    port->rx_overruns = 0u;
    port->tx_bytes = 0u;
    port->tx_timeouts = 0u;
    regs->CR1 = 0u;
    /* With 16x oversampling BRR = mantissa<<4 | fraction is simply pclk/baud, rounded. */
    regs->BRR = (cfg->pclk_hz + cfg->baud / 2u) / cfg->baud;
    uint32_t cr1 = USART_CR1_UE | USART_CR1_TE;
    if (cfg->sink != NULL) {
        cr1 |= USART_CR1_RE | USART_CR1_RXNEIE;
        STM32_NVIC_IPR[cfg->irq] = cfg->irq_priority;
        STM32_NVIC_ISER[cfg->irq >> 5] = 1u << (cfg->irq & 31u);
    }
    regs->CR1 = cr1;
}

void stm32_usart_write(stm32_usart_port_t *port, const uint8_t *data, size_t len)
{
    stm32_usart_t *regs = port->regs;
    for (size_t i = 0; i < len; i++) {
        uint32_t wait = 0u;
        while ((regs->SR & USART_SR_TXE) == 0u && wait < BOARD_TX_TIMEOUT_LOOPS) {
            wait++;
        }
        if (wait >= BOARD_TX_TIMEOUT_LOOPS) {
            port->tx_timeouts++;
            continue;
        }
        regs->DR = data[i];
        port->tx_bytes++;
    }
}

void stm32_usart_puts(stm32_usart_port_t *port, const char *text)
{
    size_t len = 0u;
    while (len < STM32_USART_PUTS_MAX && text[len] != '\0') {
        len++;
    }
    stm32_usart_write(port, (const uint8_t *)text, len);
}

void stm32_usart_rx_irq(stm32_usart_port_t *port)
{
    stm32_usart_t *regs = port->regs;
    uint32_t sr = regs->SR;
    if ((sr & USART_SR_ORE) != 0u) {
        port->rx_overruns++; /* SR then DR read clears it */
    }
    if ((sr & (USART_SR_RXNE | USART_SR_ORE)) != 0u) {
        uint8_t byte = (uint8_t)(regs->DR & 0xFFu);
        port->rx_bytes++;
        if (port->sink != NULL) {
            port->sink(port->sink_ctx, byte);
        }
    }
}
