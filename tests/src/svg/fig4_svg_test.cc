// fig4.svg's legend: two entries (L_w, utility) per path drawn, and for a path with no curve,
// in their place, why it is missing; a JI step evaluated in another cell than its sample's
// gets a ring at the sample's own utility, and the legend says what the rings are.
#include "src/svg/fig4_svg.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace lc::cli {
namespace {

std::vector<runtime::PathStep> steps(int n) {
  std::vector<runtime::PathStep> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    p[static_cast<std::size_t>(i)].util_lo = 0.1 * i;
    p[static_cast<std::size_t>(i)].Lw = 0.05 * i;
  }
  return p;
}

TEST(Fig4Svg, LegendNamesOnlyThePathsDrawn) {
  const std::string both = fig4Svg(steps(5), steps(5), "t", "s");
  for (const char* entry :
       {">FT  worst-case L_w<", ">FT  utility<", ">JI  worst-case L_w<", ">JI  utility<"}) {
    EXPECT_NE(both.find(entry), std::string::npos) << entry;
  }
  EXPECT_EQ(both.find("class=\"missing\""), std::string::npos);

  const std::string no_ji = fig4Svg(steps(5), {}, "t", "s", {"", "the spec has no baseline"});
  EXPECT_NE(no_ji.find(">FT  worst-case L_w<"), std::string::npos);
  EXPECT_EQ(no_ji.find(">JI  worst-case L_w<"), std::string::npos);
  EXPECT_EQ(no_ji.find(">JI  utility<"), std::string::npos);
  EXPECT_NE(no_ji.find("class=\"missing\">no JI baseline: the spec has<"), std::string::npos)
      << no_ji;

  const std::string neither = fig4Svg({}, {}, "t", "s");  // no reasons given: "none"
  EXPECT_NE(neither.find(">no FT path: none<"), std::string::npos) << neither;
  EXPECT_NE(neither.find(">no JI baseline: none<"), std::string::npos) << neither;
}

TEST(Fig4Svg, SnappedStepsShowTheSamplesOwnUtility) {
  const std::string plain = fig4Svg(steps(5), steps(5), "t", "s");
  EXPECT_EQ(plain.find("<g class=\"ji own\">"), std::string::npos);

  std::vector<runtime::PathStep> ji = steps(5);
  ji[2].in_cell = false;  // evaluated in the nearest inside cell: util 0.2 there, 0.9 itself
  ji[2].sample_util = 0.9;
  ji[3].in_cell = false;  // a violating sample counts 0 and gets no ring
  ji[3].violates = true;
  ji[3].sample_util = 0.95;
  const std::string svg = fig4Svg(steps(5), ji, "t", "s");
  const std::size_t group = svg.find("<g class=\"ji own\">");
  ASSERT_NE(group, std::string::npos) << svg;
  const std::string rings = svg.substr(group, svg.find("</g>", group) - group);
  EXPECT_EQ(std::count(rings.begin(), rings.end(), '\n') - 1, 2) << rings;  // a line and a ring
  EXPECT_NE(svg.find(">JI sample's own<"), std::string::npos) << svg;
}

}  // namespace
}  // namespace lc::cli
