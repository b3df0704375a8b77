// ir/units.h: the constants, and the two roundings of each degree conversion pinned to the bit
// (outputs depend on which one a place uses, so neither may be "simplified" into the other).

#include "ir/units.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lc {
namespace {

TEST(Units, ConstantsAreTheDoublesTheyName) {
  EXPECT_EQ(kPi, M_PI);
  EXPECT_TRUE(std::isinf(kInf) && kInf > 0);
  EXPECT_TRUE(std::isnan(kNaN));
  EXPECT_EQ(kDegToRad, 0x1.1df46a2529d39p-6);
  EXPECT_EQ(kRadToDeg, 0x1.ca5dc1a63c1f8p+5);
}

TEST(Units, HalfTurnsAndRightAnglesAreExact) {
  for (double d : {180.0, -180.0, 360.0, 90.0}) {
    EXPECT_EQ(radians(d), d / 180 * kPi) << d;
    EXPECT_EQ(radiansMulFirst(d), d / 180 * kPi) << d;
  }
  EXPECT_EQ(degrees(kPi), 180.0);
  EXPECT_EQ(degreesMulFirst(kPi), 180.0);
  EXPECT_EQ(degrees(radians(0.0)), 0.0);
}

TEST(Units, RadiansRoundsAfterTheRoundedFactorRadiansMulFirstAfterTheProduct) {
  EXPECT_EQ(radians(3), 0x1.acee9f37bebd6p-5);
  EXPECT_EQ(radiansMulFirst(3), 0x1.acee9f37bebd5p-5);
  EXPECT_EQ(radians(-12), -0x1.acee9f37bebd6p-3);
  EXPECT_EQ(radiansMulFirst(-12), -0x1.acee9f37bebd5p-3);
}

TEST(Units, DegreesRoundsAfterTheRoundedFactorDegreesMulFirstAfterTheProduct) {
  EXPECT_EQ(degrees(radians(3)), 0x1.8000000000001p+1);  // 3.0000000000000004
  EXPECT_EQ(degreesMulFirst(radians(3)), 3.0);
  EXPECT_EQ(degrees(radians(11)), 11.0);
  EXPECT_EQ(degreesMulFirst(radians(11)), 0x1.5ffffffffffffp+3);  // 10.999999999999998
}

TEST(Units, ConversionsAreConstantExpressions) {
  static_assert(radians(180) == kPi);
  static_assert(degrees(kPi) == 180);
  static_assert(radiansMulFirst(90) == kPi / 2);
}

}  // namespace
}  // namespace lc
