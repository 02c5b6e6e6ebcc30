// The SLCAN line codec of hal/common (hal_common/slcan_codec.h), shared by the
// Linux SLCAN transport and the Cortex-M4F PIL image.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "hal_common/slcan_codec.h"

namespace {

bool parse(const std::string& s, abs_can_frame_t* f) {
  return abs_slcan_parse(s.c_str(), static_cast<uint16_t>(s.size()), f);
}

}  // namespace

TEST(SlcanCodec, HexDigitsOfEitherCaseAndNothingElse) {
  EXPECT_EQ(abs_hex_digit('0'), 0);
  EXPECT_EQ(abs_hex_digit('9'), 9);
  EXPECT_EQ(abs_hex_digit('a'), 10);
  EXPECT_EQ(abs_hex_digit('F'), 15);
  for (char c : std::string("gG/:@`xX \r")) EXPECT_EQ(abs_hex_digit(c), -1) << c;
}

TEST(SlcanCodec, AFrameGoesOutAndComesBackTheSame) {
  abs_can_frame_t f{};
  f.id = 0x7F1u;
  f.dlc = 8u;
  for (uint16_t k = 0; k < 8; ++k) f.data[k] = static_cast<uint_least8_t>(0x10u * k + 0x0Fu - k);
  char line[ABS_SLCAN_LINE_MAX];
  const uint16_t n = abs_slcan_format(&f, line);
  EXPECT_EQ(std::string(line), "t7F18" "0F1E2D3C4B5A6978\r");
  EXPECT_EQ(n, 22u);
  abs_can_frame_t g;
  std::memset(&g, 0xA5, sizeof g);
  ASSERT_TRUE(abs_slcan_parse(line, static_cast<uint16_t>(n - 1u), &g));  // without the CR
  EXPECT_EQ(g.id, f.id);
  EXPECT_EQ(g.dlc, f.dlc);
  for (uint16_t k = 0; k < 8; ++k) EXPECT_EQ(g.data[k], f.data[k]) << k;
}

TEST(SlcanCodec, AShortFrameHasItsUnusedBytesZero) {
  abs_can_frame_t g;
  std::memset(&g, 0xA5, sizeof g);
  ASSERT_TRUE(parse("t1002abcd", &g));
  EXPECT_EQ(g.id, 0x100u);
  EXPECT_EQ(g.dlc, 2u);
  EXPECT_EQ(g.data[0], 0xABu);
  EXPECT_EQ(g.data[1], 0xCDu);
  for (uint16_t k = 2; k < 8; ++k) EXPECT_EQ(g.data[k], 0u) << k;
  ASSERT_TRUE(parse("t7F00", &g));
  EXPECT_EQ(g.dlc, 0u);
}

TEST(SlcanCodec, MalformedLinesAreRefused) {
  abs_can_frame_t g;
  for (const char* bad : {"", "t10", "t100", "T1000", "r1000", "tx001", "t10g0", "t1009" "000000000000000000",
                          "t1002ab", "t1002abcdef", "t1002abcg", "t100Aab"}) {
    EXPECT_FALSE(parse(bad, &g)) << '"' << bad << '"';
  }
}

TEST(SlcanCodec, FormatWritesAtMostEightBytes) {
  abs_can_frame_t f{};
  f.id = 0x123u;
  f.dlc = 15u;  // not a classic frame: the line carries the nibble, never more than 8 bytes
  char line[ABS_SLCAN_LINE_MAX + 8];
  std::memset(line, 'Z', sizeof line);
  const uint16_t n = abs_slcan_format(&f, line);
  EXPECT_EQ(n, 5u + 16u + 1u);
  EXPECT_EQ(line[n], '\0');
  EXPECT_EQ(line[n + 1], 'Z');
}
