/*
 * stm32_adc.c - ADC1 single conversions started from the tick.
 */
#include "stm32_adc.h"

#include "board.h"
#include "stm32f2_regs.h"

void stm32_adc_default_config(stm32_adc_config_t *cfg)
{
    cfg->channel = BOARD_ACCEL_ADC_CHANNEL;
    cfg->sample_time = 7u;
}

void stm32_adc_init(stm32_adc_port_t *port, const stm32_adc_config_t *cfg, bool emulator)
{
    port->started = false;
    port->conversions = 0u;
    port->missed = 0u;
    port->emulator = emulator;
    stm32_adc_t *adc = STM32_ADC1;
    STM32_ADC_CCR = ADC_CCR_ADCPRE_DIV4;
    adc->CR1 = 0u; /* 12-bit, no scan, no interrupt */
    uint32_t ch = cfg->channel;
    if (ch < 10u) {
        adc->SMPR2 = (uint32_t)cfg->sample_time << (ch * 3u);
    } else {
        adc->SMPR1 = (uint32_t)cfg->sample_time << ((ch - 10u) * 3u);
    }
    adc->SQR1 = 0u; /* one conversion */
    adc->SQR3 = ch;
    adc->CR2 = ADC_CR2_ADON;
}

bool stm32_adc_tick(stm32_adc_port_t *port, uint16_t *code)
{
    stm32_adc_t *adc = STM32_ADC1;
    bool have = false;
    if (port->started) {
        /* The emulator never sets EOC; hardware always has after 100 ms. */
        if (port->emulator || (adc->SR & ADC_SR_EOC) != 0u) {
            *code = (uint16_t)(adc->DR & 0x0FFFu);
            port->conversions++;
            have = true;
        } else {
            port->missed++;
        }
    }
    adc->CR2 = ADC_CR2_ADON | ADC_CR2_SWSTART;
    port->started = true;
    return have;
}
