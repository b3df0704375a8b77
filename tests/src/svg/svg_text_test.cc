// The ticks of every picture's axes: round values, at most the number asked for, whatever
// the range (a horizon of 1e9, a span of 5e-324, an infinite span).

#include "src/svg/svg_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace lc::cli {
namespace {

TEST(SvgText, AxisTicksAreRoundAndFew) {
  EXPECT_EQ(axisTicks(0, 1, 11).size(), 11u);                     // 0, 0.1, ..., 1
  EXPECT_DOUBLE_EQ(axisTicks(0, 1, 11)[3], 0.30000000000000004);  // 3 * 0.1, as printed %.2f
  EXPECT_EQ(axisTicks(0, 1, 9), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  // Degrees: a full turn every 90, a cell-edge range (-22.5 .. 157.5) at round angles.
  EXPECT_EQ(axisTicks(-180, 180, 7, true), (std::vector<double>{-180, -90, 0, 90, 180}));
  EXPECT_EQ(axisTicks(-22.5, 157.5, 7, true), (std::vector<double>{0, 30, 60, 90, 120, 150}));
  for (const double hi : {1e6, 1e9, 1e300, 5e-324, 1e-300}) {
    const std::vector<double> t = axisTicks(0, hi, 9);
    EXPECT_GE(t.size(), 2u) << hi;
    EXPECT_LE(t.size(), 9u) << hi;
    for (std::size_t i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]) << hi;
  }
  EXPECT_EQ(axisTicks(0, 1e9, 9), (std::vector<double>{0, 2e8, 4e8, 6e8, 8e8, 1e9}));
  // A span that overflows, a point, no range at all: the finite ends.
  EXPECT_EQ(axisTicks(-1e308, 1e308, 9), (std::vector<double>{-1e308, 1e308}));
  EXPECT_EQ(axisTicks(3, 3, 9), (std::vector<double>{3}));
  EXPECT_TRUE(axisTicks(NAN, NAN, 9).empty());
  // A span of a few ulps far from 0: no more ticks than asked for.
  EXPECT_LE(axisTicks(1e17, 1e17 + 64, 9).size(), 9u);
}

}  // namespace
}  // namespace lc::cli
