/*
 * stm32_bxcan.h - bxCAN1 transmit driver: 500 kbit/s from the APB1 clock, the three
 * transmit mailboxes in request order (TXFP), automatic bus-off recovery (ABOM).
 *
 * The core sends a handful of frames per epoch; when all three mailboxes are busy the
 * frame is refused with OA_ERR_FULL and counted here (the core counts it too), never
 * queued behind the caller's back. Not used under QEMU, whose netduino2 has no bxCAN.
 */
#ifndef STM32_BXCAN_H
#define STM32_BXCAN_H

#include <stdint.h>

#include "bxcan_timing.h"

/* Caller-owned handle. */
typedef struct {
    bxcan_timing_t timing;
    int ready;              /* 1 once the controller left initialisation mode */
    uint32_t tx_requested;  /* frames handed to a mailbox */
    uint32_t tx_full;       /* frames refused: no free mailbox */
    uint32_t tx_invalid;    /* frames refused: bad id or dlc */
    uint32_t bus_off_seen;  /* sends that found the controller bus-off (ABOM recovers it) */
} stm32_bxcan_port_t;

/* Compute the bit timing for cfg, program it, enable ABOM|TXFP and go on the bus.
 * OA_ERR_INVAL if no exact timing exists, OA_ERR_IO if the controller does not
 * acknowledge init/normal mode within the timeout (no clock, no transceiver). */
oa_err_t stm32_bxcan_init(stm32_bxcan_port_t *port, const bxcan_timing_config_t *cfg);

/* Put frame in a free mailbox and request transmission. OA_OK, OA_ERR_FULL, OA_ERR_INVAL,
 * or OA_ERR_IO before a successful init. */
int stm32_bxcan_send(stm32_bxcan_port_t *port, const oa_can_frame_t *frame);

#endif /* STM32_BXCAN_H */
