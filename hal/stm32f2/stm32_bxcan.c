/*
 * stm32_bxcan.c - bxCAN1 registers; the arithmetic is in bxcan_timing.c.
 */
#include "stm32_bxcan.h"

#include <stdbool.h>

#include "board.h"
#include "stm32f2_regs.h"

static bool stm32_bxcan_wait_inak(uint32_t want)
{
    for (uint32_t i = 0; i < BOARD_READY_TIMEOUT_LOOPS; i++) {
        if ((STM32_CAN1->MSR & CAN_MSR_INAK) == want) {
            return true;
        }
    }
    return false;
}

oa_err_t stm32_bxcan_init(stm32_bxcan_port_t *port, const bxcan_timing_config_t *cfg)
{
    port->ready = 0;
    port->tx_requested = 0u;
    port->tx_full = 0u;
    port->tx_invalid = 0u;
    port->bus_off_seen = 0u;
    oa_err_t err = bxcan_timing_compute(cfg, &port->timing);
    if (err != OA_OK) {
        return err;
    }
    stm32_can_t *can = STM32_CAN1;
    can->MCR = CAN_MCR_INRQ; /* leave sleep, enter initialisation */
    if (!stm32_bxcan_wait_inak(CAN_MSR_INAK)) {
        return OA_ERR_IO;
    }
    can->BTR = port->timing.btr;
    can->MCR = CAN_MCR_ABOM | CAN_MCR_TXFP; /* INRQ cleared: join the bus after 11 recessive bits */
    if (!stm32_bxcan_wait_inak(0u)) {
        return OA_ERR_IO;
    }
    port->ready = 1;
    return OA_OK;
}

int stm32_bxcan_send(stm32_bxcan_port_t *port, const oa_can_frame_t *frame)
{
    if (port->ready == 0) {
        return OA_ERR_IO;
    }
    stm32_can_t *can = STM32_CAN1;
    if (bxcan_esr_state(can->ESR) == 3) {
        port->bus_off_seen++;
    }
    bxcan_mbox_words_t words;
    if (bxcan_mbox_encode(frame, &words) != OA_OK) {
        port->tx_invalid++;
        return OA_ERR_INVAL;
    }
    int box = bxcan_mbox_pick(can->TSR);
    if (box < 0) {
        port->tx_full++;
        return OA_ERR_FULL;
    }
    stm32_can_txmb_t *mb = &can->TX[box];
    mb->TDTR = words.tdtr;
    mb->TDLR = words.tdlr;
    mb->TDHR = words.tdhr;
    mb->TIR = words.tir | 1u; /* TXRQ last: the mailbox is complete when it is requested */
    port->tx_requested++;
    return OA_OK;
}
