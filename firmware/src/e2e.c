/*
 * E2E protection primitives of the BCU message set (AUTOSAR profile 11 style):
 * CRC-8 SAE J1850, receiver-side alive-counter supervision, and the worst-case
 * frame length used for the bus-load budget (docs/messages.md).
 *
 * No state outside the caller's abs_e2e_rx_t. Octets arrive in uint_least8_t,
 * which is 16 bits wide on the C28x, so every byte is masked with 0xFF.
 */
#include "abs/messages.h"

#define ABS_CRC8_J1850_POLY   0x1Du
#define ABS_CRC8_J1850_INIT   0xFFu
#define ABS_CRC8_J1850_XOROUT 0xFFu

#define ABS_E2E_COUNTER_MASK  0x0Fu

uint16_t abs_crc8_j1850(const uint_least8_t *bytes, uint16_t n)
{
    uint16_t crc = ABS_CRC8_J1850_INIT;
    uint16_t i;

    for (i = 0u; i < n; ++i) {
        uint16_t bit;
        crc = (uint16_t)((crc ^ ((uint16_t)bytes[i] & 0xFFu)) & 0xFFu);
        /* MSB first, no reflection (SAE J1850 / AUTOSAR Crc_CalculateCRC8). */
        for (bit = 0u; bit < 8u; ++bit) {
            if ((crc & 0x80u) != 0u) {
                crc = (uint16_t)(((uint16_t)(crc << 1) ^ ABS_CRC8_J1850_POLY) & 0xFFu);
            } else {
                crc = (uint16_t)((uint16_t)(crc << 1) & 0xFFu);
            }
        }
    }
    return (uint16_t)((crc ^ ABS_CRC8_J1850_XOROUT) & 0xFFu);
}

void abs_e2e_rx_init(abs_e2e_rx_t *rx, uint16_t max_delta)
{
    /* 0 would reject every frame; 15 and more would make a lost frame
     * indistinguishable from a repeat one step back: keep 1..14. */
    if (max_delta < 1u) {
        max_delta = 1u;
    }
    if (max_delta > 14u) {
        max_delta = 14u;
    }
    rx->max_delta = max_delta;
    abs_e2e_rx_reset(rx);
}

void abs_e2e_rx_reset(abs_e2e_rx_t *rx)
{
    rx->last = 0u;
    rx->valid = false;
}

abs_msg_status_t abs_e2e_rx_check(abs_e2e_rx_t *rx, uint16_t counter)
{
    uint16_t c = (uint16_t)(counter & ABS_E2E_COUNTER_MASK);
    uint16_t delta;

    if (!rx->valid) {
        /* First frame after reset (or start-up): nothing to compare with. */
        rx->last = c;
        rx->valid = true;
        return ABS_MSG_OK;
    }

    delta = (uint16_t)((uint16_t)(c + 16u - rx->last) & ABS_E2E_COUNTER_MASK);
    if (delta == 0u) {
        /* Stale frame: keep the reference so the next fresh one passes. */
        return ABS_MSG_ERR_REPEAT;
    }
    rx->last = c;
    if (delta > rx->max_delta) {
        /* Re-synchronised above, so one loss costs one error, not a stream. */
        return ABS_MSG_ERR_COUNTER;
    }
    return ABS_MSG_OK;
}

uint16_t abs_can_frame_bits_worst(uint16_t dlc)
{
    /* Classic base frame: 47 fixed bits (SOF, 11-bit ID, RTR, IDE, r0, DLC,
     * 15-bit CRC, delimiters, ACK, EOF, 3-bit IFS). Of these, the 34 bits from
     * SOF to the end of the CRC plus the data are stuffed: at worst one stuff
     * bit after the first 5 and then after every 4 more. DLC 9..15 still
     * carry 8 data bytes. */
    uint32_t data_bits;
    uint32_t stuffed;

    if (dlc > 8u) {
        dlc = 8u;
    }
    data_bits = 8u * (uint32_t)dlc;
    stuffed = 34u + data_bits;
    return (uint16_t)(data_bits + 47u + (stuffed - 1u) / 4u);
}
