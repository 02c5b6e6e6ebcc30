/* Fixture of tests/dsp/function_length.py: too_long's body is 62 lines, just_right's 60. */
#include <stdint.h>

static uint16_t too_long(uint16_t x)
{
    x = x + 1u; /* line 1 */
    x = x + 2u; /* line 2 */
    x = x + 3u; /* line 3 */
    x = x + 4u; /* line 4 */
    x = x + 5u; /* line 5 */
    x = x + 6u; /* line 6 */
    x = x + 7u; /* line 7 */
    x = x + 8u; /* line 8 */
    x = x + 9u; /* line 9 */
    x = x + 10u; /* line 10 */
    x = x + 11u; /* line 11 */
    x = x + 12u; /* line 12 */
    x = x + 13u; /* line 13 */
    x = x + 14u; /* line 14 */
    x = x + 15u; /* line 15 */
    x = x + 16u; /* line 16 */
    x = x + 17u; /* line 17 */
    x = x + 18u; /* line 18 */
    x = x + 19u; /* line 19 */
    x = x + 20u; /* line 20 */
    x = x + 21u; /* line 21 */
    x = x + 22u; /* line 22 */
    x = x + 23u; /* line 23 */
    x = x + 24u; /* line 24 */
    x = x + 25u; /* line 25 */
    x = x + 26u; /* line 26 */
    x = x + 27u; /* line 27 */
    x = x + 28u; /* line 28 */
    x = x + 29u; /* line 29 */
    x = x + 30u; /* line 30 */
    x = x + 31u; /* line 31 */
    x = x + 32u; /* line 32 */
    x = x + 33u; /* line 33 */
    x = x + 34u; /* line 34 */
    x = x + 35u; /* line 35 */
    x = x + 36u; /* line 36 */
    x = x + 37u; /* line 37 */
    x = x + 38u; /* line 38 */
    x = x + 39u; /* line 39 */
    x = x + 40u; /* line 40 */
    x = x + 41u; /* line 41 */
    x = x + 42u; /* line 42 */
    x = x + 43u; /* line 43 */
    x = x + 44u; /* line 44 */
    x = x + 45u; /* line 45 */
    x = x + 46u; /* line 46 */
    x = x + 47u; /* line 47 */
    x = x + 48u; /* line 48 */
    x = x + 49u; /* line 49 */
    x = x + 50u; /* line 50 */
    x = x + 51u; /* line 51 */
    x = x + 52u; /* line 52 */
    x = x + 53u; /* line 53 */
    x = x + 54u; /* line 54 */
    x = x + 55u; /* line 55 */
    x = x + 56u; /* line 56 */
    x = x + 57u; /* line 57 */
    x = x + 58u; /* line 58 */
    x = x + 59u; /* line 59 */
    x = x + 60u;
    /* a brace in a comment: { */
    return x;
}

uint16_t just_right(uint16_t x)
{
    x = x + 1u; /* line 1 */
    x = x + 2u; /* line 2 */
    x = x + 3u; /* line 3 */
    x = x + 4u; /* line 4 */
    x = x + 5u; /* line 5 */
    x = x + 6u; /* line 6 */
    x = x + 7u; /* line 7 */
    x = x + 8u; /* line 8 */
    x = x + 9u; /* line 9 */
    x = x + 10u; /* line 10 */
    x = x + 11u; /* line 11 */
    x = x + 12u; /* line 12 */
    x = x + 13u; /* line 13 */
    x = x + 14u; /* line 14 */
    x = x + 15u; /* line 15 */
    x = x + 16u; /* line 16 */
    x = x + 17u; /* line 17 */
    x = x + 18u; /* line 18 */
    x = x + 19u; /* line 19 */
    x = x + 20u; /* line 20 */
    x = x + 21u; /* line 21 */
    x = x + 22u; /* line 22 */
    x = x + 23u; /* line 23 */
    x = x + 24u; /* line 24 */
    x = x + 25u; /* line 25 */
    x = x + 26u; /* line 26 */
    x = x + 27u; /* line 27 */
    x = x + 28u; /* line 28 */
    x = x + 29u; /* line 29 */
    x = x + 30u; /* line 30 */
    x = x + 31u; /* line 31 */
    x = x + 32u; /* line 32 */
    x = x + 33u; /* line 33 */
    x = x + 34u; /* line 34 */
    x = x + 35u; /* line 35 */
    x = x + 36u; /* line 36 */
    x = x + 37u; /* line 37 */
    x = x + 38u; /* line 38 */
    x = x + 39u; /* line 39 */
    x = x + 40u; /* line 40 */
    x = x + 41u; /* line 41 */
    x = x + 42u; /* line 42 */
    x = x + 43u; /* line 43 */
    x = x + 44u; /* line 44 */
    x = x + 45u; /* line 45 */
    x = x + 46u; /* line 46 */
    x = x + 47u; /* line 47 */
    x = x + 48u; /* line 48 */
    x = x + 49u; /* line 49 */
    x = x + 50u; /* line 50 */
    x = x + 51u; /* line 51 */
    x = x + 52u; /* line 52 */
    x = x + 53u; /* line 53 */
    x = x + 54u; /* line 54 */
    x = x + 55u; /* line 55 */
    x = x + 56u; /* line 56 */
    x = x + 57u; /* line 57 */
    x = x + 58u; /* line 58 */
    x = x + 59u; /* line 59 */
    return too_long(x);
}
