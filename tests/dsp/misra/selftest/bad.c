/*
 * Deliberate MISRA C:2012 findings for ctest cppcheck_misra_detects (never
 * compiled): the 15.5 below is covered by selftest/deviations.txt, the 12.1 is
 * not, and that file also holds an entry that matches nothing. The check must
 * report the 12.1 and the stale entry.
 */
#include <stdint.h>

uint16_t misra_selftest(uint16_t a, uint16_t b);

uint16_t misra_selftest(uint16_t a, uint16_t b)
{
    if (a == 0u) {
        return b;
    }
    return (uint16_t)(a + b * 2u);
}
