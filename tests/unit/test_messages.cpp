// Unit tests of the BCU message codec and E2E primitives
// (firmware/src/messages.c, firmware/src/e2e.c; layout in docs/messages.md).
// Verifies: MSG-1, MSG-2, MSG-3 (docs/requirements.md)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

extern "C" {
#include "abs/messages.h"
}

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

uint16_t u16le(const abs_can_frame_t& f, int k)
{
    return static_cast<uint16_t>((f.data[k] & 0xFFu) | ((f.data[k + 1] & 0xFFu) << 8));
}

// Recompute byte 0 after a test has edited the payload on purpose, so that the
// decoder gets past the CRC check and reaches the range checks.
void reseal(abs_can_frame_t& f)
{
    uint_least8_t buf[10];
    uint16_t n = 0;
    buf[n++] = static_cast<uint_least8_t>(f.id & 0xFFu);
    buf[n++] = static_cast<uint_least8_t>((f.id >> 8) & 0xFFu);
    for (uint16_t k = 1; k < f.dlc; ++k) {
        buf[n++] = f.data[k];
    }
    f.data[0] = static_cast<uint_least8_t>(abs_crc8_j1850(buf, n));
}

abs_can_frame_t sentinel_frame()
{
    abs_can_frame_t f;
    f.id = 0x7FFu;
    f.dlc = 15u;
    for (auto& b : f.data) {
        b = 0xA5u;
    }
    return f;
}

bool same_frame(const abs_can_frame_t& a, const abs_can_frame_t& b)
{
    if (a.id != b.id || a.dlc != b.dlc) {
        return false;
    }
    for (int k = 0; k < 8; ++k) {
        if (a.data[k] != b.data[k]) {
            return false;
        }
    }
    return true;
}

// One valid frame of each message plus a decoder that reports only the status.
struct MessageCase {
    std::string name;
    abs_can_frame_t frame;
    std::function<abs_msg_status_t(const abs_can_frame_t&)> decode;
};

std::vector<MessageCase> all_message_cases()
{
    std::vector<MessageCase> cases;
    for (uint16_t bank = 0; bank < 2; ++bank) {
        abs_rdu_sensor_t m{{123.45f, 0.01f}, 87.65f, true};
        MessageCase c;
        c.name = std::string("RDU_SENSOR_") + static_cast<char>('A' + bank);
        EXPECT_EQ(abs_encode_rdu_sensor(&m, bank, 7u, &c.frame), ABS_MSG_OK);
        c.decode = [bank](const abs_can_frame_t& f) {
            abs_rdu_sensor_t o;
            uint16_t ctr;
            return abs_decode_rdu_sensor(&f, bank, &o, &ctr);
        };
        cases.push_back(c);
    }
    for (uint16_t i = 0; i < ABS_MAX_WHEELS; ++i) {
        abs_emac_fb_t m{3.2e6f, false, true};
        MessageCase c;
        c.name = "EMAC_FB_" + std::to_string(i);
        EXPECT_EQ(abs_encode_emac_fb(&m, i, 3u, &c.frame), ABS_MSG_OK);
        c.decode = [i](const abs_can_frame_t& f) {
            abs_emac_fb_t o;
            uint16_t ctr;
            return abs_decode_emac_fb(&f, i, &o, &ctr);
        };
        cases.push_back(c);
    }
    {
        abs_pilot_demand_t m{5.0e6f, true};
        MessageCase c;
        c.name = "PILOT_DEMAND";
        EXPECT_EQ(abs_encode_pilot_demand(&m, 12u, &c.frame), ABS_MSG_OK);
        c.decode = [](const abs_can_frame_t& f) {
            abs_pilot_demand_t o;
            uint16_t ctr;
            return abs_decode_pilot_demand(&f, &o, &ctr);
        };
        cases.push_back(c);
    }
    for (uint16_t bank = 0; bank < 2; ++bank) {
        abs_bcu_cmd_t m{{-250.5f, 1499.95f}, 9u};
        MessageCase c;
        c.name = std::string("BCU_CMD_") + static_cast<char>('A' + bank);
        EXPECT_EQ(abs_encode_bcu_cmd(&m, bank, 15u, &c.frame), ABS_MSG_OK);
        c.decode = [bank](const abs_can_frame_t& f) {
            abs_bcu_cmd_t o;
            uint16_t ctr;
            return abs_decode_bcu_cmd(&f, bank, &o, &ctr);
        };
        cases.push_back(c);
    }
    {
        abs_bcu_status_t m{0x1234u, 0x8001u, 0xE4u, 17u};
        MessageCase c;
        c.name = "BCU_STATUS";
        EXPECT_EQ(abs_encode_bcu_status(&m, 0u, &c.frame), ABS_MSG_OK);
        c.decode = [](const abs_can_frame_t& f) {
            abs_bcu_status_t o;
            uint16_t ctr;
            return abs_decode_bcu_status(&f, &o, &ctr);
        };
        cases.push_back(c);
    }
    return cases;
}

}  // namespace

// ------------------------------------------------------------------ CRC-8

TEST(Crc8J1850, CheckValue123456789)
{
    const char* s = "123456789";
    uint_least8_t buf[9];
    for (int k = 0; k < 9; ++k) {
        buf[k] = static_cast<uint_least8_t>(s[k]);
    }
    EXPECT_EQ(abs_crc8_j1850(buf, 9u), 0x4Bu);
}

// Check values of the AUTOSAR "Specification of CRC Routines" (SWS_CRCLibrary),
// CRC-8 SAE J1850 table.
TEST(Crc8J1850, AutosarCheckValues)
{
    struct Vec {
        std::vector<uint_least8_t> in;
        uint16_t crc;
    };
    const std::vector<Vec> vecs = {
        {{0x00, 0x00, 0x00, 0x00}, 0x59u},
        {{0xF2, 0x01, 0x83}, 0x37u},
        {{0x0F, 0xAA, 0x00, 0x55}, 0x79u},
        {{0x00, 0xFF, 0x55, 0x11}, 0xB8u},
        {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 0xCBu},
        {{0x92, 0x6B, 0x55}, 0x8Cu},
        {{0xFF, 0xFF, 0xFF, 0xFF}, 0x74u},
    };
    for (const auto& v : vecs) {
        EXPECT_EQ(abs_crc8_j1850(v.in.data(), static_cast<uint16_t>(v.in.size())), v.crc);
    }
}

TEST(Crc8J1850, EmptyInputIsInitXorOut)
{
    EXPECT_EQ(abs_crc8_j1850(nullptr, 0u), 0x00u);
}

// -------------------------------------------------------- golden frame

// Pins layout and CRC coverage; tests/unit/check_dbc.py builds the same frame
// from docs/abs.dbc with cantools and expects the same bytes.
TEST(Messages, GoldenEmacFb1Frame)
{
    abs_emac_fb_t m{3.2e6f, true, false, 42u};
    abs_can_frame_t f;
    ASSERT_EQ(abs_encode_emac_fb(&m, 1u, 5u, &f), ABS_MSG_OK);
    EXPECT_EQ(f.id, 0x111u);
    EXPECT_EQ(f.dlc, 5u);
    // 3.2 MPa / 200 Pa = 16000 = 0x3E80; b1 = counter 5 | fault (bit 4); b4 = command stamp 42.
    EXPECT_EQ(f.data[1], 0x15u);
    EXPECT_EQ(f.data[2], 0x80u);
    EXPECT_EQ(f.data[3], 0x3Eu);
    EXPECT_EQ(f.data[4], 0x2Au);
    const uint_least8_t crc_in[] = {0x11, 0x01, 0x15, 0x80, 0x3E, 0x2A};
    EXPECT_EQ(f.data[0], abs_crc8_j1850(crc_in, 6u));
    EXPECT_EQ(f.data[0], 0x83u);  // same literal as check_dbc.py
}

// ----------------------------------------------------------- round trips

TEST(Messages, RduSensorRoundTripLimitsAndStep)
{
    struct Case {
        float w0, w1, vg;
        bool wow;
        uint16_t raw_w0, raw_w1, raw_vg;
    };
    const Case cases[] = {
        {0.0f, 0.0f, 0.0f, false, 0u, 0u, 0u},
        {600.0f, 600.0f, 150.0f, true, 60000u, 60000u, 15000u},
        {0.01f, 0.01f, 0.01f, false, 1u, 1u, 1u},
        {599.99f, 0.02f, 149.99f, true, 59999u, 2u, 14999u},
    };
    for (uint16_t bank = 0; bank < 2; ++bank) {
        for (const auto& c : cases) {
            for (uint16_t ctr : {0u, 1u, 15u, 16u, 31u}) {
                abs_rdu_sensor_t in{{c.w0, c.w1}, c.vg, c.wow};
                abs_can_frame_t f;
                ASSERT_EQ(abs_encode_rdu_sensor(&in, bank, ctr, &f), ABS_MSG_OK);
                EXPECT_EQ(f.id, bank == 0 ? ABS_ID_RDU_SENSOR_A : ABS_ID_RDU_SENSOR_B);
                EXPECT_EQ(f.dlc, ABS_DLC_RDU_SENSOR);
                EXPECT_EQ(f.data[1] & 0x0Fu, ctr & 0x0Fu);
                EXPECT_EQ((f.data[1] >> 4) & 1u, c.wow ? 1u : 0u);
                EXPECT_EQ(f.data[1] & 0xE0u, 0u);
                EXPECT_EQ(u16le(f, 2), c.raw_w0);
                EXPECT_EQ(u16le(f, 4), c.raw_w1);
                EXPECT_EQ(u16le(f, 6), c.raw_vg);

                abs_rdu_sensor_t out{};
                uint16_t ctr_out = 99u;
                ASSERT_EQ(abs_decode_rdu_sensor(&f, bank, &out, &ctr_out), ABS_MSG_OK);
                EXPECT_EQ(ctr_out, ctr & 0x0Fu);
                EXPECT_FLOAT_EQ(out.wheel_speed_radps[0], c.w0);
                EXPECT_FLOAT_EQ(out.wheel_speed_radps[1], c.w1);
                EXPECT_FLOAT_EQ(out.ground_speed_mps, c.vg);
                EXPECT_EQ(out.weight_on_wheels, c.wow);
            }
        }
    }
}

TEST(Messages, EmacFbRoundTripLimitsAndStep)
{
    struct Case {
        float p;
        bool fault, sat;
        uint16_t raw;
    };
    const Case cases[] = {
        {0.0f, false, false, 0u},
        {12.0e6f, true, true, 60000u},
        {200.0f, true, false, 1u},
        {11.9998e6f, false, true, 59999u},
    };
    for (uint16_t i = 0; i < ABS_MAX_WHEELS; ++i) {
        for (const auto& c : cases) {
            abs_emac_fb_t in{c.p, c.fault, c.sat};
            abs_can_frame_t f;
            ASSERT_EQ(abs_encode_emac_fb(&in, i, 9u, &f), ABS_MSG_OK);
            EXPECT_EQ(f.id, ABS_ID_EMAC_FB_BASE + i);
            EXPECT_EQ(f.dlc, ABS_DLC_EMAC_FB);
            EXPECT_EQ(f.data[1], 9u | (c.fault ? 0x10u : 0u) | (c.sat ? 0x20u : 0u));
            EXPECT_EQ(u16le(f, 2), c.raw);
            for (int k = 4; k < 8; ++k) {
                EXPECT_EQ(f.data[k], 0u);
            }
            abs_emac_fb_t out{};
            uint16_t ctr = 0u;
            ASSERT_EQ(abs_decode_emac_fb(&f, i, &out, &ctr), ABS_MSG_OK);
            EXPECT_EQ(ctr, 9u);
            EXPECT_FLOAT_EQ(out.pressure_pa, c.p);
            EXPECT_EQ(out.emac_fault, c.fault);
            EXPECT_EQ(out.emac_saturated, c.sat);
        }
    }
}

TEST(Messages, PilotDemandRoundTripLimitsAndStep)
{
    struct Case {
        float p;
        bool parking;
        uint16_t raw;
        bool echo_valid;
        uint16_t echo;
    };
    const Case cases[] = {
        {0.0f, false, 0u, false, 0u},
        {12.0e6f, true, 60000u, true, 255u},
        {200.0f, false, 1u, true, 0u},
        {400.0f, true, 2u, true, 77u},
    };
    for (const auto& c : cases) {
        abs_pilot_demand_t in{c.p, c.parking, c.echo_valid, c.echo};
        abs_can_frame_t f;
        ASSERT_EQ(abs_encode_pilot_demand(&in, 14u, &f), ABS_MSG_OK);
        EXPECT_EQ(f.id, ABS_ID_PILOT_DEMAND);
        EXPECT_EQ(f.dlc, ABS_DLC_PILOT_DEMAND);
        EXPECT_EQ(f.dlc, 5u);
        EXPECT_EQ(f.data[1], 14u | (c.parking ? 0x10u : 0u) | (c.echo_valid ? 0x20u : 0u));
        EXPECT_EQ(u16le(f, 2), c.raw);
        EXPECT_EQ(f.data[4], c.echo);
        abs_pilot_demand_t out{};
        uint16_t ctr = 0u;
        ASSERT_EQ(abs_decode_pilot_demand(&f, &out, &ctr), ABS_MSG_OK);
        EXPECT_EQ(ctr, 14u);
        EXPECT_FLOAT_EQ(out.demand_pa, c.p);
        EXPECT_EQ(out.parking, c.parking);
        EXPECT_EQ(out.echo_valid, c.echo_valid);
        EXPECT_EQ(out.cmd_echo, c.echo);
    }
    // an echo byte without EchoValid, a reserved bit, an echo beyond 8 bits: refused
    abs_pilot_demand_t in{1.0e6f, false, false, 0u};
    abs_can_frame_t f;
    ASSERT_EQ(abs_encode_pilot_demand(&in, 3u, &f), ABS_MSG_OK);
    abs_can_frame_t g = f;
    g.data[4] = 9u;
    abs_frame_seal(&g);
    abs_pilot_demand_t out{};
    uint16_t ctr = 0u;
    EXPECT_EQ(abs_decode_pilot_demand(&g, &out, &ctr), ABS_MSG_ERR_RANGE);
    g = f;
    g.data[1] = static_cast<uint8_t>(g.data[1] | 0x40u);
    abs_frame_seal(&g);
    EXPECT_EQ(abs_decode_pilot_demand(&g, &out, &ctr), ABS_MSG_ERR_RANGE);
    abs_pilot_demand_t wide{1.0e6f, false, true, 256u};
    EXPECT_EQ(abs_encode_pilot_demand(&wide, 3u, &f), ABS_MSG_ERR_RANGE);
}

TEST(Messages, BcuCmdRoundTripLimitsAndStepTwosComplement)
{
    struct Case {
        float s0, s1;
        uint16_t raw0, raw1;
    };
    const Case cases[] = {
        {0.0f, 0.0f, 0x0000u, 0x0000u},
        {-1500.0f, 1500.0f, 0x8AD0u, 0x7530u},  // -30000, +30000
        {1500.0f, -1500.0f, 0x7530u, 0x8AD0u},
        {0.05f, -0.05f, 0x0001u, 0xFFFFu},
        {-0.1f, 1499.95f, 0xFFFEu, 29999u},
    };
    for (uint16_t bank = 0; bank < 2; ++bank) {
        for (const auto& c : cases) {
            for (uint16_t echo = 0; echo < 16; echo = static_cast<uint16_t>(echo + 5)) {
                abs_bcu_cmd_t in{{c.s0, c.s1}, echo};
                abs_can_frame_t f;
                ASSERT_EQ(abs_encode_bcu_cmd(&in, bank, 6u, &f), ABS_MSG_OK);
                EXPECT_EQ(f.id, bank == 0 ? ABS_ID_BCU_CMD_A : ABS_ID_BCU_CMD_B);
                EXPECT_EQ(f.dlc, ABS_DLC_BCU_CMD);
                EXPECT_EQ(f.data[1], 6u | (echo << 4));
                EXPECT_EQ(u16le(f, 2), c.raw0);
                EXPECT_EQ(u16le(f, 4), c.raw1);
                abs_bcu_cmd_t out{};
                uint16_t ctr = 0u;
                ASSERT_EQ(abs_decode_bcu_cmd(&f, bank, &out, &ctr), ABS_MSG_OK);
                EXPECT_EQ(ctr, 6u);
                EXPECT_EQ(out.echo, echo);
                EXPECT_FLOAT_EQ(out.motor_speed_radps[0], c.s0);
                EXPECT_FLOAT_EQ(out.motor_speed_radps[1], c.s1);
            }
        }
    }
}

TEST(Messages, BcuStatusRoundTripAndBusErrorSaturation)
{
    struct Case {
        abs_bcu_status_t in;
        uint16_t bus_errors_on_wire;
    };
    const Case cases[] = {
        {{0x0000u, 0x0000u, 0x00u, 0u}, 0u},
        {{0xFFFFu, 0xFFFFu, 0xFFu, 255u}, 255u},
        {{0x0001u, 0x8000u, 0x01u, 1u}, 1u},
        {{0xA55Au, 0x5AA5u, 0xE4u, 256u}, 255u},
        {{0x1234u, 0x4321u, 0x80u, 0xFFFFu}, 255u},
    };
    for (const auto& c : cases) {
        abs_can_frame_t f;
        ASSERT_EQ(abs_encode_bcu_status(&c.in, 11u, &f), ABS_MSG_OK);
        EXPECT_EQ(f.id, ABS_ID_BCU_STATUS);
        EXPECT_EQ(f.dlc, ABS_DLC_BCU_STATUS);
        EXPECT_EQ(f.data[1], 11u);
        EXPECT_EQ(u16le(f, 2), c.in.status_word);
        EXPECT_EQ(u16le(f, 4), c.in.fault_word);
        EXPECT_EQ(f.data[6], c.in.wheel_modes);
        EXPECT_EQ(f.data[7], c.bus_errors_on_wire);
        abs_bcu_status_t out{};
        uint16_t ctr = 0u;
        ASSERT_EQ(abs_decode_bcu_status(&f, &out, &ctr), ABS_MSG_OK);
        EXPECT_EQ(ctr, 11u);
        EXPECT_EQ(out.status_word, c.in.status_word);
        EXPECT_EQ(out.fault_word, c.in.fault_word);
        EXPECT_EQ(out.wheel_modes, c.in.wheel_modes);
        EXPECT_EQ(out.bus_errors, c.bus_errors_on_wire);
    }
}

TEST(Messages, EncodersRoundToNearestRawValue)
{
    abs_can_frame_t f;
    abs_rdu_sensor_t r{{0.004f, 0.006f}, 149.996f, false};
    ASSERT_EQ(abs_encode_rdu_sensor(&r, 0u, 0u, &f), ABS_MSG_OK);
    EXPECT_EQ(u16le(f, 2), 0u);
    EXPECT_EQ(u16le(f, 4), 1u);
    EXPECT_EQ(u16le(f, 6), 15000u);

    abs_bcu_cmd_t c{{-0.026f, 0.074f}, 0u};  // -0.52 -> -1, 1.48 -> 1
    ASSERT_EQ(abs_encode_bcu_cmd(&c, 0u, 0u, &f), ABS_MSG_OK);
    EXPECT_EQ(u16le(f, 2), 0xFFFFu);
    EXPECT_EQ(u16le(f, 4), 1u);

    abs_emac_fb_t e{299.0f, false, false};  // 1.495 -> 1
    ASSERT_EQ(abs_encode_emac_fb(&e, 0u, 0u, &f), ABS_MSG_OK);
    EXPECT_EQ(u16le(f, 2), 1u);
    e.pressure_pa = 301.0f;  // 1.505 -> 2
    ASSERT_EQ(abs_encode_emac_fb(&e, 0u, 0u, &f), ABS_MSG_OK);
    EXPECT_EQ(u16le(f, 2), 2u);
}

TEST(Messages, EncoderFillsUnusedBytesWithZero)
{
    abs_can_frame_t f = sentinel_frame();
    abs_bcu_cmd_t c{{1.0f, 2.0f}, 0u};
    ASSERT_EQ(abs_encode_bcu_cmd(&c, 1u, 0u, &f), ABS_MSG_OK);
    EXPECT_EQ(f.data[6], 0u);
    EXPECT_EQ(f.data[7], 0u);
}

// ------------------------------------------------------ corruption, ID, DLC

TEST(Messages, EverySingleBitFlipIsDetected)
{
    for (const auto& c : all_message_cases()) {
        ASSERT_EQ(c.decode(c.frame), ABS_MSG_OK) << c.name;
        for (uint16_t k = 0; k < c.frame.dlc; ++k) {
            for (unsigned bit = 0; bit < 8; ++bit) {
                abs_can_frame_t g = c.frame;
                g.data[k] = static_cast<uint_least8_t>(g.data[k] ^ (1u << bit));
                EXPECT_NE(c.decode(g), ABS_MSG_OK) << c.name << " byte " << k << " bit " << bit;
            }
        }
    }
}

TEST(Messages, WrongIdIsRejectedFirst)
{
    for (const auto& c : all_message_cases()) {
        for (uint32_t id : {0x000u, 0x0A2u, 0x102u, 0x114u, 0x181u, 0x201u, 0x7FFu}) {
            abs_can_frame_t g = c.frame;
            g.id = id;
            g.dlc = 0u;  // ID is checked before DLC
            EXPECT_EQ(c.decode(g), ABS_MSG_ERR_ID) << c.name << " id " << id;
        }
    }
    // Asking for the wrong bank or EMAC index is an ID mismatch too.
    abs_can_frame_t f;
    abs_rdu_sensor_t r{{1.0f, 2.0f}, 3.0f, false};
    ASSERT_EQ(abs_encode_rdu_sensor(&r, 0u, 0u, &f), ABS_MSG_OK);
    abs_rdu_sensor_t ro;
    uint16_t ctr;
    EXPECT_EQ(abs_decode_rdu_sensor(&f, 1u, &ro, &ctr), ABS_MSG_ERR_ID);
    EXPECT_EQ(abs_decode_rdu_sensor(&f, 2u, &ro, &ctr), ABS_MSG_ERR_ID);

    abs_emac_fb_t e{1000.0f, false, false};
    ASSERT_EQ(abs_encode_emac_fb(&e, 2u, 0u, &f), ABS_MSG_OK);
    abs_emac_fb_t eo;
    EXPECT_EQ(abs_decode_emac_fb(&f, 1u, &eo, &ctr), ABS_MSG_ERR_ID);
    EXPECT_EQ(abs_decode_emac_fb(&f, 4u, &eo, &ctr), ABS_MSG_ERR_ID);
    EXPECT_EQ(abs_decode_emac_fb(&f, 2u, &eo, &ctr), ABS_MSG_OK);

    abs_bcu_cmd_t b{{1.0f, 2.0f}, 0u};
    ASSERT_EQ(abs_encode_bcu_cmd(&b, 1u, 0u, &f), ABS_MSG_OK);
    abs_bcu_cmd_t bo;
    EXPECT_EQ(abs_decode_bcu_cmd(&f, 0u, &bo, &ctr), ABS_MSG_ERR_ID);
}

TEST(Messages, InvalidBankOrIndexRefusedByEncoders)
{
    abs_can_frame_t f = sentinel_frame();
    const abs_can_frame_t before = f;
    abs_rdu_sensor_t r{{1.0f, 2.0f}, 3.0f, false};
    abs_emac_fb_t e{1000.0f, false, false};
    abs_bcu_cmd_t b{{1.0f, 2.0f}, 0u};
    EXPECT_EQ(abs_encode_rdu_sensor(&r, 2u, 0u, &f), ABS_MSG_ERR_ID);
    EXPECT_EQ(abs_encode_emac_fb(&e, 4u, 0u, &f), ABS_MSG_ERR_ID);
    EXPECT_EQ(abs_encode_bcu_cmd(&b, 2u, 0u, &f), ABS_MSG_ERR_ID);
    EXPECT_TRUE(same_frame(f, before));
}

TEST(Messages, CrcCoversTheCanId)
{
    // Same payload, neighbouring ID: the ID check passes (we ask for index 1)
    // but the CRC, which includes the ID, does not.
    abs_emac_fb_t e{1.0e6f, false, false};
    abs_can_frame_t f;
    ASSERT_EQ(abs_encode_emac_fb(&e, 0u, 4u, &f), ABS_MSG_OK);
    f.id = ABS_ID_EMAC_FB_BASE + 1u;
    abs_emac_fb_t eo;
    uint16_t ctr;
    EXPECT_EQ(abs_decode_emac_fb(&f, 1u, &eo, &ctr), ABS_MSG_ERR_CRC);

    // The high byte of the ID counts too: BCU_STATUS (0x200) vs an 0x000 low byte.
    abs_bcu_status_t s{0u, 0u, 0u, 0u};
    ASSERT_EQ(abs_encode_bcu_status(&s, 0u, &f), ABS_MSG_OK);
    // CRC input: ID low, ID high, then bytes 1..7 (9 octets in all).
    uint_least8_t low_only[] = {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
    EXPECT_NE(f.data[0], abs_crc8_j1850(low_only, 9u));
    uint_least8_t with_high[] = {0x00, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
    EXPECT_EQ(f.data[0], abs_crc8_j1850(with_high, 9u));
}

TEST(Messages, WrongDlcIsRejectedBeforeCrc)
{
    for (const auto& c : all_message_cases()) {
        for (uint16_t dlc = 0; dlc <= 15; ++dlc) {
            if (dlc == c.frame.dlc) {
                continue;
            }
            abs_can_frame_t g = c.frame;
            g.dlc = dlc;
            g.data[0] = static_cast<uint_least8_t>(g.data[0] ^ 0xFFu);  // bad CRC as well
            EXPECT_EQ(c.decode(g), ABS_MSG_ERR_DLC) << c.name << " dlc " << dlc;
        }
    }
}

TEST(Messages, DecodeFailureLeavesOutputsUntouched)
{
    abs_rdu_sensor_t r{{1.0f, 2.0f}, 3.0f, true};
    abs_can_frame_t f;
    ASSERT_EQ(abs_encode_rdu_sensor(&r, 0u, 5u, &f), ABS_MSG_OK);
    f.data[3] = static_cast<uint_least8_t>(f.data[3] ^ 0x01u);
    abs_rdu_sensor_t out{{-1.0f, -2.0f}, -3.0f, false};
    uint16_t ctr = 77u;
    EXPECT_EQ(abs_decode_rdu_sensor(&f, 0u, &out, &ctr), ABS_MSG_ERR_CRC);
    EXPECT_EQ(out.wheel_speed_radps[0], -1.0f);
    EXPECT_EQ(out.ground_speed_mps, -3.0f);
    EXPECT_EQ(ctr, 77u);
}

// ------------------------------------------------------ range on decode

TEST(Messages, RawAboveRangeIsRejectedOnDecode)
{
    abs_can_frame_t f;
    abs_rdu_sensor_t ro;
    abs_emac_fb_t eo;
    abs_pilot_demand_t po;
    abs_bcu_cmd_t bo;
    uint16_t ctr;

    abs_rdu_sensor_t r{{0.0f, 0.0f}, 0.0f, false};
    for (int k : {2, 4}) {  // wheel speeds: 60001 = 0xEA61
        ASSERT_EQ(abs_encode_rdu_sensor(&r, 0u, 0u, &f), ABS_MSG_OK);
        f.data[k] = 0x61u;
        f.data[k + 1] = 0xEAu;
        reseal(f);
        EXPECT_EQ(abs_decode_rdu_sensor(&f, 0u, &ro, &ctr), ABS_MSG_ERR_RANGE) << k;
        f.data[k] = 0x60u;  // 60000 is the maximum itself
        reseal(f);
        EXPECT_EQ(abs_decode_rdu_sensor(&f, 0u, &ro, &ctr), ABS_MSG_OK) << k;
    }
    ASSERT_EQ(abs_encode_rdu_sensor(&r, 0u, 0u, &f), ABS_MSG_OK);
    f.data[6] = 0x99u;  // ground speed 15001 = 0x3A99
    f.data[7] = 0x3Au;
    reseal(f);
    EXPECT_EQ(abs_decode_rdu_sensor(&f, 0u, &ro, &ctr), ABS_MSG_ERR_RANGE);

    abs_emac_fb_t e{0.0f, false, false};
    ASSERT_EQ(abs_encode_emac_fb(&e, 3u, 0u, &f), ABS_MSG_OK);
    f.data[2] = 0x61u;
    f.data[3] = 0xEAu;
    reseal(f);
    EXPECT_EQ(abs_decode_emac_fb(&f, 3u, &eo, &ctr), ABS_MSG_ERR_RANGE);

    abs_pilot_demand_t p{0.0f, false};
    ASSERT_EQ(abs_encode_pilot_demand(&p, 0u, &f), ABS_MSG_OK);
    f.data[2] = 0xFFu;
    f.data[3] = 0xFFu;
    reseal(f);
    EXPECT_EQ(abs_decode_pilot_demand(&f, &po, &ctr), ABS_MSG_ERR_RANGE);

    abs_bcu_cmd_t b{{0.0f, 0.0f}, 0u};
    // +30001 = 0x7531, -30001 = 0x8ACF, and the int16 extremes.
    for (uint16_t raw : {0x7531u, 0x8ACFu, 0x7FFFu, 0x8000u}) {
        for (int k : {2, 4}) {
            ASSERT_EQ(abs_encode_bcu_cmd(&b, 0u, 0u, &f), ABS_MSG_OK);
            f.data[k] = static_cast<uint_least8_t>(raw & 0xFFu);
            f.data[k + 1] = static_cast<uint_least8_t>(raw >> 8);
            reseal(f);
            EXPECT_EQ(abs_decode_bcu_cmd(&f, 0u, &bo, &ctr), ABS_MSG_ERR_RANGE) << raw;
        }
    }
}

TEST(Messages, AnInvalidRduSignalIsFlaggedInALiveFrame)
{
    abs_can_frame_t f;
    uint16_t ctr = 99u;
    for (unsigned sig = 0u; sig < 3u; ++sig) {
        abs_rdu_sensor_t r{{123.0f, 45.0f}, 67.0f, true};
        // the lost signal carries a value out of range: not encoded, sent as 0
        if (sig < 2u) {
            r.wheel_invalid[sig] = true;
            r.wheel_speed_radps[sig] = -1.0f;
        } else {
            r.ground_invalid = true;
            r.ground_speed_mps = 1.0e9f;
        }
        ASSERT_EQ(abs_encode_rdu_sensor(&r, 0u, 3u, &f), ABS_MSG_OK) << sig;
        EXPECT_EQ(f.data[1] & 0xE0u, 0x20u << sig) << sig;
        EXPECT_EQ(u16le(f, 2u + 2u * sig), 0u) << sig;
        abs_rdu_sensor_t o{};
        ASSERT_EQ(abs_decode_rdu_sensor(&f, 0u, &o, &ctr), ABS_MSG_OK) << sig;
        EXPECT_EQ(ctr, 3u);
        EXPECT_EQ(o.wheel_invalid[0], sig == 0u);
        EXPECT_EQ(o.wheel_invalid[1], sig == 1u);
        EXPECT_EQ(o.ground_invalid, sig == 2u);
        // the signals still valid are decoded
        EXPECT_FLOAT_EQ(o.wheel_speed_radps[0], sig == 0u ? 0.0f : 123.0f);
        EXPECT_FLOAT_EQ(o.wheel_speed_radps[1], sig == 1u ? 0.0f : 45.0f);
        EXPECT_FLOAT_EQ(o.ground_speed_mps, sig == 2u ? 0.0f : 67.0f);
        EXPECT_TRUE(o.weight_on_wheels);
        // an invalid signal with a value other than 0 is a corrupt frame
        f.data[2u + 2u * sig] = 1u;
        reseal(f);
        EXPECT_EQ(abs_decode_rdu_sensor(&f, 0u, &o, &ctr), ABS_MSG_ERR_RANGE) << sig;
    }
}

TEST(Messages, ReservedBitsMustBeZero)
{
    abs_can_frame_t f;
    uint16_t ctr;

    // RDU_SENSOR byte 1 bits 7:5 are the per-signal invalid flags
    // (Messages.AnInvalidRduSignalIsFlaggedInALiveFrame), no reserved bit
    abs_emac_fb_t e{0.0f, false, false};
    abs_emac_fb_t eo;
    for (unsigned bit : {6u, 7u}) {
        ASSERT_EQ(abs_encode_emac_fb(&e, 0u, 0u, &f), ABS_MSG_OK);
        f.data[1] = static_cast<uint_least8_t>(f.data[1] | (1u << bit));
        reseal(f);
        EXPECT_EQ(abs_decode_emac_fb(&f, 0u, &eo, &ctr), ABS_MSG_ERR_RANGE) << bit;
    }
    abs_pilot_demand_t p{0.0f, false};
    abs_pilot_demand_t po;
    // byte 1 bit 5 is EchoValid (an echo of 0 with it is valid), bits 7:6 reserved
    for (unsigned bit : {6u, 7u}) {
        ASSERT_EQ(abs_encode_pilot_demand(&p, 0u, &f), ABS_MSG_OK);
        f.data[1] = static_cast<uint_least8_t>(f.data[1] | (1u << bit));
        reseal(f);
        EXPECT_EQ(abs_decode_pilot_demand(&f, &po, &ctr), ABS_MSG_ERR_RANGE) << bit;
    }
    // BCU_STATUS byte 1 bits 7:4 are the EMACs' follow-pedal bits, no reserved bit
    abs_bcu_status_t s{0u, 0u, 0u, 0u, 0u};
    abs_bcu_status_t so;
    for (unsigned bit : {4u, 5u, 6u, 7u}) {
        ASSERT_EQ(abs_encode_bcu_status(&s, 0u, &f), ABS_MSG_OK);
        f.data[1] = static_cast<uint_least8_t>(f.data[1] | (1u << bit));
        reseal(f);
        EXPECT_EQ(abs_decode_bcu_status(&f, &so, &ctr), ABS_MSG_OK) << bit;
        EXPECT_EQ(so.follow_pedal, 1u << (bit - 4u)) << bit;
    }
    s.follow_pedal = 0x10u;  // five wheels' bits do not fit
    EXPECT_EQ(abs_encode_bcu_status(&s, 0u, &f), ABS_MSG_ERR_RANGE);
}

// ------------------------------------------------------ range on encode

TEST(Messages, EncodersRefuseNanInfAndOutOfRange)
{
    const abs_can_frame_t before = sentinel_frame();

    const float bad_unsigned_wheel[] = {kNaN, kInf, -kInf, -0.001f, 600.01f, 1.0e9f};
    for (float bad : bad_unsigned_wheel) {
        for (int field = 0; field < 2; ++field) {
            abs_rdu_sensor_t r{{1.0f, 1.0f}, 1.0f, false};
            r.wheel_speed_radps[field] = bad;
            abs_can_frame_t f = before;
            EXPECT_EQ(abs_encode_rdu_sensor(&r, 0u, 0u, &f), ABS_MSG_ERR_RANGE) << bad;
            EXPECT_TRUE(same_frame(f, before));
        }
    }
    for (float bad : {kNaN, kInf, -kInf, -0.001f, 150.01f}) {
        abs_rdu_sensor_t r{{1.0f, 1.0f}, bad, false};
        abs_can_frame_t f = before;
        EXPECT_EQ(abs_encode_rdu_sensor(&r, 1u, 0u, &f), ABS_MSG_ERR_RANGE) << bad;
        EXPECT_TRUE(same_frame(f, before));
    }
    for (float bad : {kNaN, kInf, -kInf, -1.0f, 12.0002e6f}) {
        abs_emac_fb_t e{bad, false, false};
        abs_can_frame_t f = before;
        EXPECT_EQ(abs_encode_emac_fb(&e, 0u, 0u, &f), ABS_MSG_ERR_RANGE) << bad;
        EXPECT_TRUE(same_frame(f, before));
        abs_pilot_demand_t p{bad, false};
        EXPECT_EQ(abs_encode_pilot_demand(&p, 0u, &f), ABS_MSG_ERR_RANGE) << bad;
        EXPECT_TRUE(same_frame(f, before));
    }
    for (float bad : {kNaN, kInf, -kInf, -1500.01f, 1500.01f}) {
        for (int field = 0; field < 2; ++field) {
            abs_bcu_cmd_t b{{0.0f, 0.0f}, 0u};
            b.motor_speed_radps[field] = bad;
            abs_can_frame_t f = before;
            EXPECT_EQ(abs_encode_bcu_cmd(&b, 0u, 0u, &f), ABS_MSG_ERR_RANGE) << bad;
            EXPECT_TRUE(same_frame(f, before));
        }
    }
    abs_bcu_status_t s{0u, 0u, 0x100u, 0u};  // wheel_modes is an 8-bit field
    abs_can_frame_t f = before;
    EXPECT_EQ(abs_encode_bcu_status(&s, 0u, &f), ABS_MSG_ERR_RANGE);
    EXPECT_TRUE(same_frame(f, before));
}

// ------------------------------------------------------ alive counter

TEST(E2eRx, AcceptsSteadySequenceIncludingWrap)
{
    abs_e2e_rx_t rx;
    abs_e2e_rx_init(&rx, 1u);
    EXPECT_FALSE(rx.valid);
    // Start at 13 so that 15 -> 0 is crossed twice.
    uint16_t c = 13u;
    for (int n = 0; n < 40; ++n) {
        EXPECT_EQ(abs_e2e_rx_check(&rx, c), ABS_MSG_OK) << n;
        c = static_cast<uint16_t>((c + 1u) & 0x0Fu);
    }
    EXPECT_TRUE(rx.valid);
}

TEST(E2eRx, FirstFrameAfterResetIsAccepted)
{
    abs_e2e_rx_t rx;
    abs_e2e_rx_init(&rx, 1u);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 9u), ABS_MSG_OK);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 10u), ABS_MSG_OK);
    abs_e2e_rx_reset(&rx);
    EXPECT_FALSE(rx.valid);
    EXPECT_EQ(rx.max_delta, 1u);  // reset keeps the configuration
    EXPECT_EQ(abs_e2e_rx_check(&rx, 3u), ABS_MSG_OK);
}

TEST(E2eRx, RepeatIsDetected)
{
    abs_e2e_rx_t rx;
    abs_e2e_rx_init(&rx, 1u);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 15u), ABS_MSG_OK);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 15u), ABS_MSG_ERR_REPEAT);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 15u), ABS_MSG_ERR_REPEAT);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 0u), ABS_MSG_OK);  // wrap after a repeat
    EXPECT_EQ(abs_e2e_rx_check(&rx, 0u), ABS_MSG_ERR_REPEAT);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 16u), ABS_MSG_ERR_REPEAT);  // taken mod 16
}

TEST(E2eRx, JumpIsDetectedOnceThenResynchronised)
{
    abs_e2e_rx_t rx;
    abs_e2e_rx_init(&rx, 1u);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 14u), ABS_MSG_OK);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 0u), ABS_MSG_ERR_COUNTER);  // 15 lost, across the wrap
    EXPECT_EQ(abs_e2e_rx_check(&rx, 1u), ABS_MSG_OK);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 5u), ABS_MSG_ERR_COUNTER);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 6u), ABS_MSG_OK);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 5u), ABS_MSG_ERR_COUNTER);  // step back = delta 15
    EXPECT_EQ(abs_e2e_rx_check(&rx, 6u), ABS_MSG_OK);
}

TEST(E2eRx, MaxDeltaToleratesConfiguredLoss)
{
    abs_e2e_rx_t rx;
    abs_e2e_rx_init(&rx, 2u);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 15u), ABS_MSG_OK);
    EXPECT_EQ(abs_e2e_rx_check(&rx, 1u), ABS_MSG_OK);  // one lost (0), delta 2
    EXPECT_EQ(abs_e2e_rx_check(&rx, 4u), ABS_MSG_ERR_COUNTER);  // delta 3
    EXPECT_EQ(abs_e2e_rx_check(&rx, 5u), ABS_MSG_OK);
}

TEST(E2eRx, MaxDeltaIsHeldInOneToFourteen)
{
    abs_e2e_rx_t rx;
    abs_e2e_rx_init(&rx, 0u);
    EXPECT_EQ(rx.max_delta, 1u);
    abs_e2e_rx_init(&rx, 200u);
    EXPECT_EQ(rx.max_delta, 14u);
}

TEST(E2eRx, WorksOnDecodedCounters)
{
    abs_e2e_rx_t rx;
    abs_e2e_rx_init(&rx, 1u);
    abs_emac_fb_t e{1.0e6f, false, false};
    for (uint16_t tx = 0; tx < 40; ++tx) {
        if (tx == 20u) {
            continue;  // lose one frame
        }
        abs_can_frame_t f;
        ASSERT_EQ(abs_encode_emac_fb(&e, 0u, tx, &f), ABS_MSG_OK);
        abs_emac_fb_t out;
        uint16_t ctr;
        ASSERT_EQ(abs_decode_emac_fb(&f, 0u, &out, &ctr), ABS_MSG_OK);
        EXPECT_EQ(abs_e2e_rx_check(&rx, ctr), tx == 21u ? ABS_MSG_ERR_COUNTER : ABS_MSG_OK) << tx;
    }
}

// ------------------------------------------------------ bus load

TEST(BusLoad, WorstCaseFrameBits)
{
    EXPECT_EQ(abs_can_frame_bits_worst(0u), 55u);
    EXPECT_EQ(abs_can_frame_bits_worst(4u), 95u);
    EXPECT_EQ(abs_can_frame_bits_worst(5u), 105u);
    EXPECT_EQ(abs_can_frame_bits_worst(6u), 115u);
    EXPECT_EQ(abs_can_frame_bits_worst(8u), 135u);
    EXPECT_EQ(abs_can_frame_bits_worst(15u), 135u);  // DLC 9..15 carry 8 bytes
}

TEST(BusLoad, NominalTrafficFitsHalfOfOneMegabit)
{
    // Per millisecond: 1 kHz RDU_SENSOR_A, EMAC_FB 0 and 1, BCU_CMD_A;
    // 100 Hz PILOT_DEMAND and BCU_STATUS count one tenth each.
    const uint32_t per_ms_x10 =
        10u * (abs_can_frame_bits_worst(ABS_DLC_RDU_SENSOR) + 2u * abs_can_frame_bits_worst(ABS_DLC_EMAC_FB) +
               abs_can_frame_bits_worst(ABS_DLC_BCU_CMD)) +
        abs_can_frame_bits_worst(ABS_DLC_PILOT_DEMAND) + abs_can_frame_bits_worst(ABS_DLC_BCU_STATUS);
    const double bits_per_ms = per_ms_x10 / 10.0;
    const double load = bits_per_ms / 1000.0;  // 1 Mbit/s = 1000 bits per ms
    // 135 + 2*105 + 125 + (105 + 135)/10 = 494 bits per ms (docs/messages.md).
    EXPECT_EQ(per_ms_x10, 4940u);
    EXPECT_NEAR(load, 0.494, 1e-9);
    EXPECT_LE(load, 0.50);
}

// The firmware's table-driven CRC against the bitwise definition (MSB first,
// poly 0x1D, init 0xFF, xorout 0xFF) over every single byte and random strings.
static uint16_t crc8_bitwise(const uint_least8_t* b, uint16_t n) {
    uint16_t crc = 0xFFu;
    for (uint16_t i = 0; i < n; ++i) {
        crc = static_cast<uint16_t>((crc ^ b[i]) & 0xFFu);
        for (int k = 0; k < 8; ++k)
            crc = static_cast<uint16_t>(((crc & 0x80u) ? ((crc << 1) ^ 0x1Du) : (crc << 1)) & 0xFFu);
    }
    return static_cast<uint16_t>(crc ^ 0xFFu);
}

TEST(Crc8, TableMatchesBitwiseDefinition) {
    for (unsigned v = 0; v < 256; ++v) {
        uint_least8_t b = static_cast<uint_least8_t>(v);
        ASSERT_EQ(abs_crc8_j1850(&b, 1u), crc8_bitwise(&b, 1u)) << v;
    }
    uint32_t seed = 12345u;
    for (int trial = 0; trial < 1000; ++trial) {
        uint_least8_t buf[10];
        uint16_t n = static_cast<uint16_t>(trial % 11);
        for (uint16_t i = 0; i < n; ++i) {
            seed = seed * 1103515245u + 12345u;
            buf[i] = static_cast<uint_least8_t>((seed >> 16) & 0xFFu);
        }
        ASSERT_EQ(abs_crc8_j1850(buf, n), crc8_bitwise(buf, n));
    }
}
