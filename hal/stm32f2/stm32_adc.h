/*
 * stm32_adc.h - ADC1, one regular channel, software-started single conversions.
 *
 * The sample clock (TIM2) starts a conversion each tick and reads the one it started the
 * tick before: a 12-bit conversion takes ~1 us, a tick is 100 ms, so the result is always
 * there, no EOC interrupt is needed, and it also works in QEMU, whose ADC model never sets
 * EOC and returns a counter (+7 per read) only while SWSTART is set.
 */
#ifndef STM32_ADC_H
#define STM32_ADC_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint8_t channel;      /* ADC123_INx */
    uint8_t sample_time;  /* SMPR code 0..7 (7 = 480 cycles: the sensor output is slow) */
} stm32_adc_config_t;

/* Caller-owned handle. */
typedef struct {
    bool started;          /* a conversion was started and not yet read */
    uint32_t conversions;  /* results read */
    uint32_t missed;       /* ticks whose previous conversion had not finished (EOC clear on hardware) */
    bool emulator;
} stm32_adc_port_t;

/* Board channel, longest sample time. */
void stm32_adc_default_config(stm32_adc_config_t *cfg);

/* Power ADC1 up (12 bits, right-aligned, ADCCLK = APB2/4) on cfg->channel. */
void stm32_adc_init(stm32_adc_port_t *port, const stm32_adc_config_t *cfg, bool emulator);

/* From the tick interrupt: if a conversion is done, put its code in *code and return
 * true; then start the next one. */
bool stm32_adc_tick(stm32_adc_port_t *port, uint16_t *code);

#endif /* STM32_ADC_H */
