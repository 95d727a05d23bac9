/*
 * stm32f2_regs.h - the few STM32F205 registers this board uses, written from RM0033.
 *
 * Only what hal/stm32f2 touches: RCC, FLASH, GPIO, USART1/2/3, TIM2/TIM5, ADC1, bxCAN1,
 * IWDG, NVIC and SCB. Each peripheral is a struct of volatile words at its base address;
 * bit names follow the reference manual so a reader can check them against it.
 */
#ifndef STM32F2_REGS_H
#define STM32F2_REGS_H

#include <stdint.h>

#define STM32_REG volatile uint32_t

typedef struct {
    STM32_REG CR, PLLCFGR, CFGR, CIR, AHB1RSTR, AHB2RSTR, AHB3RSTR, RES0, APB1RSTR, APB2RSTR,
        RES1[2], AHB1ENR, AHB2ENR, AHB3ENR, RES2, APB1ENR, APB2ENR, RES3[2], AHB1LPENR,
        AHB2LPENR, AHB3LPENR, RES4, APB1LPENR, APB2LPENR, RES5[2], BDCR, CSR;
} stm32_rcc_t;
#define STM32_RCC ((stm32_rcc_t *)0x40023800u)
#define RCC_CR_HSION (1u << 0)
#define RCC_CR_HSIRDY (1u << 1)
#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_PLLCFGR_SRC_HSE (1u << 22)
#define RCC_PLLCFGR_RESERVED 0xF0BC8000u /* bits 31:28, 23, 21:18, 15 */
#define RCC_CFGR_SW_PLL 2u
#define RCC_CFGR_SWS_MASK (3u << 2)
#define RCC_CFGR_SWS_PLL (2u << 2)
#define RCC_CFGR_PPRE1_DIV4 (5u << 10)
#define RCC_CFGR_PPRE2_DIV2 (4u << 13)
#define RCC_CSR_IWDGRSTF (1u << 29)
#define RCC_CSR_RMVF (1u << 24)
#define RCC_AHB1ENR_GPIOA (1u << 0)
#define RCC_AHB1ENR_GPIOB (1u << 1)
#define RCC_AHB1ENR_GPIOC (1u << 2)
#define RCC_APB1ENR_TIM2 (1u << 0)
#define RCC_APB1ENR_TIM5 (1u << 3)
#define RCC_APB1ENR_USART2 (1u << 17)
#define RCC_APB1ENR_USART3 (1u << 18)
#define RCC_APB1ENR_CAN1 (1u << 25)
#define RCC_APB2ENR_USART1 (1u << 4)
#define RCC_APB2ENR_ADC1 (1u << 8)

typedef struct {
    STM32_REG ACR, KEYR, OPTKEYR, SR, CR, OPTCR;
} stm32_flash_t;
#define STM32_FLASH ((stm32_flash_t *)0x40023C00u)
#define FLASH_ACR_PRFTEN (1u << 8)
#define FLASH_ACR_ICEN (1u << 9)
#define FLASH_ACR_DCEN (1u << 10)

typedef struct {
    STM32_REG MODER, OTYPER, OSPEEDR, PUPDR, IDR, ODR, BSRR, LCKR, AFR[2];
} stm32_gpio_t;
#define STM32_GPIOA ((stm32_gpio_t *)0x40020000u)
#define STM32_GPIOB ((stm32_gpio_t *)0x40020400u)
#define STM32_GPIOC ((stm32_gpio_t *)0x40020800u)
#define GPIO_MODE_OUT 1u
#define GPIO_MODE_AF 2u
#define GPIO_MODE_ANALOG 3u

typedef struct {
    STM32_REG SR, DR, BRR, CR1, CR2, CR3, GTPR;
} stm32_usart_t;
#define STM32_USART1 ((stm32_usart_t *)0x40011000u)
#define STM32_USART2 ((stm32_usart_t *)0x40004400u)
#define STM32_USART3 ((stm32_usart_t *)0x40004800u)
#define USART_SR_ORE (1u << 3)
#define USART_SR_RXNE (1u << 5)
#define USART_SR_TC (1u << 6)
#define USART_SR_TXE (1u << 7)
#define USART_CR1_RE (1u << 2)
#define USART_CR1_TE (1u << 3)
#define USART_CR1_RXNEIE (1u << 5)
#define USART_CR1_UE (1u << 13)

typedef struct {
    STM32_REG CR1, CR2, SMCR, DIER, SR, EGR, CCMR1, CCMR2, CCER, CNT, PSC, ARR;
} stm32_tim_t;
#define STM32_TIM2 ((stm32_tim_t *)0x40000000u)
#define STM32_TIM5 ((stm32_tim_t *)0x40000C00u)
#define TIM_CR1_CEN (1u << 0)
#define TIM_CR1_URS (1u << 2)
#define TIM_DIER_UIE (1u << 0)
#define TIM_SR_UIF (1u << 0)
#define TIM_EGR_UG (1u << 0)

typedef struct {
    STM32_REG SR, CR1, CR2, SMPR1, SMPR2, JOFR[4], HTR, LTR, SQR1, SQR2, SQR3, JSQR, JDR[4], DR;
} stm32_adc_t;
#define STM32_ADC1 ((stm32_adc_t *)0x40012000u)
#define STM32_ADC_CCR (*(STM32_REG *)0x40012304u)
#define ADC_SR_EOC (1u << 1)
#define ADC_CR2_ADON (1u << 0)
#define ADC_CR2_SWSTART (1u << 30)
#define ADC_CCR_ADCPRE_DIV4 (1u << 16)

typedef struct {
    STM32_REG TIR, TDTR, TDLR, TDHR;
} stm32_can_txmb_t;
typedef struct {
    STM32_REG MCR, MSR, TSR, RF0R, RF1R, IER, ESR, BTR;
    uint32_t RES0[88];
    stm32_can_txmb_t TX[3];
} stm32_can_t;
#define STM32_CAN1 ((stm32_can_t *)0x40006400u)
#define CAN_MCR_INRQ (1u << 0)
#define CAN_MCR_SLEEP (1u << 1)
#define CAN_MCR_TXFP (1u << 2)
#define CAN_MCR_ABOM (1u << 6)
#define CAN_MSR_INAK (1u << 0)

typedef struct {
    STM32_REG KR, PR, RLR, SR;
} stm32_iwdg_t;
#define STM32_IWDG ((stm32_iwdg_t *)0x40003000u)
#define IWDG_KEY_RELOAD 0xAAAAu
#define IWDG_KEY_UNLOCK 0x5555u
#define IWDG_KEY_START 0xCCCCu

/* Cortex-M3 core: NVIC set-enable and priority registers, SCB. */
#define STM32_NVIC_ISER ((STM32_REG *)0xE000E100u)
#define STM32_NVIC_ICER ((STM32_REG *)0xE000E180u)
#define STM32_NVIC_IPR ((volatile uint8_t *)0xE000E400u)
#define STM32_SCB_VTOR (*(STM32_REG *)0xE000ED08u)
#define STM32_SCB_AIRCR (*(STM32_REG *)0xE000ED0Cu)
#define STM32_SCB_SHCSR (*(STM32_REG *)0xE000ED24u)

/* Device interrupt numbers (vector index - 16). */
enum {
    STM32_IRQ_ADC = 18,
    STM32_IRQ_CAN1_TX = 19,
    STM32_IRQ_CAN1_SCE = 22,
    STM32_IRQ_TIM2 = 28,
    STM32_IRQ_USART1 = 37,
    STM32_IRQ_USART2 = 38,
    STM32_IRQ_USART3 = 39,
    STM32_IRQ_TIM5 = 50,
    STM32_IRQ_COUNT = 81
};

#endif /* STM32F2_REGS_H */
