/*
 * The CAN frame's one out-of-line helper (abs/can_frame.h): the worst-case
 * length of a classic frame, used for the bus-load budget (docs/messages.md).
 */
#include "abs/can_frame.h"

uint16_t abs_can_frame_bits_worst(uint16_t dlc)
{
    /* Classic base frame: 47 fixed bits (SOF, 11-bit ID, RTR, IDE, r0, DLC,
     * 15-bit CRC, delimiters, ACK, EOF, 3-bit IFS). Of these, the 34 bits from
     * SOF to the end of the CRC plus the data are stuffed: at worst one stuff
     * bit after the first 5 and then after every 4 more. DLC 9..15 still
     * carry 8 data bytes. */
    uint16_t bytes = (dlc > 8u) ? 8u : dlc;
    uint32_t data_bits = 8u * (uint32_t)bytes;
    uint32_t stuffed = 34u + data_bits;

    return (uint16_t)(data_bits + 47u + ((stuffed - 1u) / 4u));
}
