/* The SLCAN line codec (hal_common/slcan_codec.h). */
#include "hal_common/slcan_codec.h"

int abs_hex_digit(char c)
{
    int v = -1;
    if ((c >= '0') && (c <= '9')) {
        v = c - '0';
    } else if ((c >= 'a') && (c <= 'f')) {
        v = (c - 'a') + 10;
    } else if ((c >= 'A') && (c <= 'F')) {
        v = (c - 'A') + 10;
    } else {
        /* not a hex digit */
    }
    return v;
}

/* the data bytes of a line whose header parsed: false on a non-hex digit */
static bool parse_data(const char *line, abs_can_frame_t *f)
{
    uint16_t k;
    bool ok = true;
    for (k = 0u; k < 8u; k++) {
        f->data[k] = 0u;
    }
    for (k = 0u; (k < f->dlc) && ok; k++) {
        int hi = abs_hex_digit(line[5u + (2u * k)]);
        int lo = abs_hex_digit(line[6u + (2u * k)]);
        ok = (hi >= 0) && (lo >= 0);
        if (ok) {
            f->data[k] = (uint_least8_t)(((uint16_t)hi << 4) | (uint16_t)lo);
        }
    }
    return ok;
}

bool abs_slcan_parse(const char *line, uint16_t len, abs_can_frame_t *f)
{
    bool ok = (len >= 5u) && (line[0] == 't');
    uint32_t id = 0u;
    uint16_t k;
    int v;
    for (k = 1u; (k <= 3u) && ok; k++) {
        v = abs_hex_digit(line[k]);
        ok = v >= 0;
        if (ok) {
            id = (id << 4) | (uint32_t)v;
        }
    }
    if (ok) {
        v = abs_hex_digit(line[4]);
        ok = (v >= 0) && (v <= 8) && (len == (uint16_t)(5u + (2u * (uint16_t)v)));
        if (ok) {
            f->id = id;
            f->dlc = (uint16_t)v;
            ok = parse_data(line, f);
        }
    }
    return ok;
}

uint16_t abs_slcan_format(const abs_can_frame_t *f, char *line)
{
    static const char hex[] = "0123456789ABCDEF";
    uint16_t n = 0u;
    uint16_t k;
    line[n++] = 't';
    line[n++] = hex[(f->id >> 8) & 0xFu];
    line[n++] = hex[(f->id >> 4) & 0xFu];
    line[n++] = hex[f->id & 0xFu];
    line[n++] = hex[f->dlc & 0xFu];
    for (k = 0u; (k < f->dlc) && (k < 8u); k++) {
        line[n++] = hex[(f->data[k] >> 4) & 0xFu];
        line[n++] = hex[f->data[k] & 0xFu];
    }
    line[n++] = '\r';
    line[n] = '\0';
    return n;
}
