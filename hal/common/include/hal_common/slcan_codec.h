/*
 * The SLCAN line codec (LAWICEL / slcand ASCII frames), one for every user:
 * the Linux SLCAN transport (hal/linux/src/slcan.c), the Cortex-M4F
 * processor-in-the-loop image (hal/arm_m4f/m4f_pil_main.c) and the hex
 * digits of abs-replay-bcu's frame lines. An 11-bit data frame is
 * "tIIIL<2L hex digits>\r": 't', three hex digits of the identifier, the DLC
 * (0-8) as one digit, then the data bytes as two hex digits each. C99 on
 * abs_can_frame_t, with no library call: it builds into the target images.
 */
#ifndef HAL_COMMON_SLCAN_CODEC_H
#define HAL_COMMON_SLCAN_CODEC_H

#include <stdint.h>
#include <stdbool.h>
#include "abs/can_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/* the longest line abs_slcan_format writes: 't', 3 + 1 + 16 digits, '\r', NUL */
#define ABS_SLCAN_LINE_MAX 23u

/* the value of one hex digit (either case), or -1 if c is none */
int abs_hex_digit(char c);

/* One 't' line without its CR, len characters: true and the frame (its unused
 * data bytes 0) if it is well formed, false if not (f then unspecified). */
bool abs_slcan_parse(const char *line, uint16_t len, abs_can_frame_t *f);

/* The frame as a 't' line with its CR and a terminating NUL into line (at
 * least ABS_SLCAN_LINE_MAX characters); returns its length without the NUL.
 * At most 8 data bytes are written, whatever f->dlc says. */
uint16_t abs_slcan_format(const abs_can_frame_t *f, char *line);

#ifdef __cplusplus
}
#endif

#endif /* HAL_COMMON_SLCAN_CODEC_H */
