/*
 * stm32_tim.c - TIM2/TIM5 periodic and free-running modes.
 */
#include "stm32_tim.h"

#include "board.h"

#define TIM_HW_TICK_HZ 10000u

void stm32_tim_default_config(stm32_tim_config_t *cfg)
{
    cfg->timer_hz = BOARD_APB1_TIMER_HZ;
    cfg->rate_hz = 10u;
    cfg->emulator = false;
    cfg->irq = STM32_IRQ_TIM2;
    cfg->irq_priority = BOARD_PRIO_TIM2;
}

uint32_t stm32_tim_start_periodic(stm32_tim_t *tim, const stm32_tim_config_t *cfg)
{
    uint32_t psc = 0u;
    uint32_t arr = cfg->timer_hz / cfg->rate_hz - 1u;
    if (!cfg->emulator && cfg->timer_hz % TIM_HW_TICK_HZ == 0u) {
        psc = cfg->timer_hz / TIM_HW_TICK_HZ - 1u;
        arr = TIM_HW_TICK_HZ / cfg->rate_hz - 1u;
    }
    tim->CR1 = 0u;
    tim->PSC = psc;
    tim->ARR = arr;
    tim->CNT = 0u;
    tim->CR1 = TIM_CR1_URS; /* UG below reloads PSC without raising an update IRQ */
    tim->EGR = TIM_EGR_UG;
    tim->SR = 0u;
    tim->DIER = TIM_DIER_UIE;
    STM32_NVIC_IPR[cfg->irq] = cfg->irq_priority;
    STM32_NVIC_ISER[cfg->irq >> 5] = 1u << (cfg->irq & 31u);
    tim->CR1 = TIM_CR1_URS | TIM_CR1_CEN;
    return arr;
}

void stm32_tim_start_free(stm32_tim_t *tim)
{
    tim->CR1 = 0u;
    tim->PSC = 0u;
    tim->ARR = 0xFFFFFFFFu;
    tim->CNT = 0u;
    tim->DIER = 0u;
    tim->CR1 = TIM_CR1_CEN;
}

bool stm32_tim_ack_update(stm32_tim_t *tim)
{
    bool pending = (tim->SR & TIM_SR_UIF) != 0u;
    tim->SR = 0u; /* rc_w0: writing 0 clears UIF */
    return pending;
}

uint32_t stm32_tim_count(const stm32_tim_t *tim)
{
    return tim->CNT;
}
