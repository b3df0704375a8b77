// ir/text.h: the number, hash and byte-count texts, as messages and reports print them.

#include "ir/text.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

#include "ir/units.h"

namespace lc {
namespace {

TEST(Text, ShortestTextIsTheFewestDigitsThatReadBack) {
  EXPECT_EQ(shortestText(0.1), "0.1");
  EXPECT_EQ(shortestText(2), "2");
  EXPECT_EQ(shortestText(-0.0), "-0");
  EXPECT_EQ(shortestText(1e300), "1e+300");
  EXPECT_EQ(shortestText(radians(3)), "0.05235987755982989");
  EXPECT_EQ(shortestText(-kInf), "-inf");
  EXPECT_EQ(shortestText(kNaN), "nan");
  for (double v : {0.1, 1.0 / 3, kPi, -std::numeric_limits<double>::denorm_min(),
                   -std::numeric_limits<double>::max(), -std::numeric_limits<double>::min()}) {
    EXPECT_EQ(std::strtod(shortestText(v).c_str(), nullptr), v) << shortestText(v);
  }
}

TEST(Text, RoundTripTextReadsBackAsTheSameDouble) {
  EXPECT_EQ(roundTripText(0.1), "0.10000000000000001");
  EXPECT_EQ(roundTripText(2), "2");
  EXPECT_EQ(roundTripText(-1e300), "-1.0000000000000001e+300");
  EXPECT_EQ(roundTripText(kInf), "inf");
  EXPECT_EQ(roundTripText(-kInf), "-inf");
  EXPECT_EQ(roundTripText(kNaN), "nan");
  for (double v : {0.1, 1.0 / 3, kPi, std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::max(), radians(3)}) {
    EXPECT_EQ(std::strtod(roundTripText(v).c_str(), nullptr), v) << roundTripText(v);
  }
}

TEST(Text, Hex64IsSixteenLowercaseDigits) {
  EXPECT_EQ(hex64(0), "0x0000000000000000");
  EXPECT_EQ(hex64(0xdeadbeef), "0x00000000deadbeef");
  EXPECT_EQ(hex64(0xFEDCBA9876543210ull), "0xfedcba9876543210");
}

TEST(Text, FormatBytesPicksTheBinaryUnitAndItsDecimals) {
  EXPECT_EQ(formatBytes(0), "0 B");
  EXPECT_EQ(formatBytes(870), "870 B");
  EXPECT_EQ(formatBytes(1023), "1023 B");
  EXPECT_EQ(formatBytes(1024), "1.0 KiB");
  EXPECT_EQ(formatBytes(1536), "1.5 KiB");
  EXPECT_EQ(formatBytes(100u << 10), "100 KiB");
  EXPECT_EQ(formatBytes(512u << 20), "512 MiB");
  EXPECT_EQ(formatBytes(uint64_t{1288490189}), "1.2 GiB");
  EXPECT_EQ(formatBytes(uint64_t{3} << 40), "3.0 TiB");
  EXPECT_EQ(formatBytes(std::numeric_limits<uint64_t>::max()), "16.0 EiB");
}

}  // namespace
}  // namespace lc
