/*
 * stm32_board.c - clock tree, pins and emulator probe of the STM32F205 board.
 */
#include "stm32_board.h"

#include "board.h"
#include "stm32f2_regs.h"

static bool board_emulator;

/* At reset the real RCC reads HSION|HSIRDY in CR (the HSI runs the core); QEMU 7.2's
 * netduino2 has no RCC model and reads 0. Probed before anything writes to RCC. */
static bool board_probe_emulator(void)
{
    return (STM32_RCC->CR & RCC_CR_HSIRDY) == 0u;
}

static bool board_wait_set(const volatile uint32_t *reg, uint32_t mask, uint32_t value)
{
    for (uint32_t i = 0; i < BOARD_READY_TIMEOUT_LOOPS; i++) {
        if ((*reg & mask) == value) {
            return true;
        }
    }
    return false;
}

static void board_clock_init(board_status_t *status)
{
    stm32_rcc_t *rcc = STM32_RCC;
    rcc->CR |= RCC_CR_HSEON;
    status->hse_ready = board_wait_set(&rcc->CR, RCC_CR_HSERDY, RCC_CR_HSERDY);
    if (!status->hse_ready) {
        return; /* stay on the 16 MHz HSI: slower, but the clock the peripherals know */
    }
    /* RM0033 wants the reserved bits kept at their reset values (bit 29 resets to 1). */
    /* cppcheck-suppress badBitmaskCheck ; PLLP is 0 for /2, written out so every PLL field is visible */
    rcc->PLLCFGR = (rcc->PLLCFGR & RCC_PLLCFGR_RESERVED) | BOARD_PLL_M | (BOARD_PLL_N << 6) |
                   (((BOARD_PLL_P / 2u) - 1u) << 16) | RCC_PLLCFGR_SRC_HSE | (BOARD_PLL_Q << 24);
    rcc->CR |= RCC_CR_PLLON;
    if (!board_wait_set(&rcc->CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY)) {
        return;
    }
    /* Wait states before the clock goes up, never after. */
    STM32_FLASH->ACR = BOARD_FLASH_WAIT_STATES | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
    rcc->CFGR = RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2 | RCC_CFGR_SW_PLL;
    status->pll_locked = board_wait_set(&rcc->CFGR, RCC_CFGR_SWS_MASK, RCC_CFGR_SWS_PLL);
}

static void board_pin_mode(stm32_gpio_t *port, uint32_t pin, uint32_t mode, uint32_t af)
{
    port->MODER = (port->MODER & ~(3u << (pin * 2u))) | (mode << (pin * 2u));
    if (mode == GPIO_MODE_AF) {
        uint32_t shift = (pin & 7u) * 4u;
        port->AFR[pin >> 3] = (port->AFR[pin >> 3] & ~(15u << shift)) | (af << shift);
    }
}

/* The pins, in the order they were always set (a table and one loop: ten inlined
 * read-modify-writes took ~300 bytes of flash). */
typedef struct {
    uint8_t port; /* 0 GPIOA, 1 GPIOB, 2 GPIOC */
    uint8_t pin;
    uint8_t mode; /* GPIO_MODE_* */
    uint8_t af;
} board_pin_t;

static const board_pin_t board_pins[] = {
    {0u, 9u, GPIO_MODE_AF, BOARD_GPS_USART_AF},  {0u, 10u, GPIO_MODE_AF, BOARD_GPS_USART_AF},
    {0u, 2u, GPIO_MODE_AF, BOARD_OUT_USART_AF},  {0u, 3u, GPIO_MODE_AF, BOARD_OUT_USART_AF},
    {1u, 10u, GPIO_MODE_AF, BOARD_HIL_USART_AF}, {1u, 11u, GPIO_MODE_AF, BOARD_HIL_USART_AF},
    {1u, 8u, GPIO_MODE_AF, BOARD_CAN_AF},        {1u, 9u, GPIO_MODE_AF, BOARD_CAN_AF},
    {0u, BOARD_ACCEL_ADC_CHANNEL, GPIO_MODE_ANALOG, 0u}, {2u, BOARD_LED_PIN, GPIO_MODE_OUT, 0u},
};

static void board_pins_init(void)
{
    stm32_gpio_t *const ports[3] = {STM32_GPIOA, STM32_GPIOB, STM32_GPIOC};
    for (uint32_t i = 0; i < sizeof board_pins / sizeof board_pins[0]; i++) {
        const board_pin_t *p = &board_pins[i];
        board_pin_mode(ports[p->port], p->pin, p->mode, p->af);
    }
}

void board_init(board_status_t *status)
{
    status->emulator = board_probe_emulator();
    status->hse_ready = false;
    status->pll_locked = false;
    status->watchdog_reset = false;
    board_emulator = status->emulator;
    stm32_rcc_t *rcc = STM32_RCC;
    if (!status->emulator) {
        status->watchdog_reset = (rcc->CSR & RCC_CSR_IWDGRSTF) != 0u;
        rcc->CSR |= RCC_CSR_RMVF;
        board_clock_init(status);
    }
    /* Clock enables are harmless writes under the emulator (its RCC ignores them). */
    rcc->AHB1ENR |= RCC_AHB1ENR_GPIOA | RCC_AHB1ENR_GPIOB | RCC_AHB1ENR_GPIOC;
    rcc->APB1ENR |= RCC_APB1ENR_TIM2 | RCC_APB1ENR_TIM5 | RCC_APB1ENR_USART2 | RCC_APB1ENR_USART3 |
                    RCC_APB1ENR_CAN1;
    rcc->APB2ENR |= RCC_APB2ENR_USART1 | RCC_APB2ENR_ADC1;
    (void)rcc->APB2ENR; /* the enable takes two AHB cycles: read back before first use */
    if (status->emulator) {
        status->apb1_hz = BOARD_APB1_HZ; /* the emulated USART ignores BRR */
        status->apb2_hz = BOARD_APB2_HZ;
        status->apb1_timer_hz = BOARD_EMU_TIMER_HZ;
    } else {
        board_pins_init();
        bool fast = status->pll_locked;
        status->apb1_hz = fast ? BOARD_APB1_HZ : BOARD_HSI_HZ;
        status->apb2_hz = fast ? BOARD_APB2_HZ : BOARD_HSI_HZ;
        status->apb1_timer_hz = fast ? BOARD_APB1_TIMER_HZ : BOARD_HSI_HZ;
    }
}

void board_set_led(bool on)
{
    if (board_emulator) {
        return;
    }
    STM32_GPIOC->BSRR = on ? (1u << BOARD_LED_PIN) : (1u << (BOARD_LED_PIN + 16u));
}

/* ARM semihosting: BKPT 0xAB with the operation in r0 and its argument in r1. */
static void board_semihost(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
}

void board_fault_stop(uint32_t code)
{
    __asm volatile("cpsid i" ::: "memory");
    if (board_emulator) {
        /* SYS_EXIT_EXTENDED: {ADP_Stopped_ApplicationExit, status}. */
        const uint32_t block[2] = {0x20026u, code};
        board_semihost(0x20u, block);
    }
    for (;;) {
        __asm volatile("nop");
    }
}
