// slice.svg: the slice spans the two joints along which L_w changes the most through the start
// cell (then the path's extent), and draws one rectangle per slice cell in the right colour.

#include "src/svg/slice_svg.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>

namespace lc::cli {
namespace {

using runtime::CellId;
using runtime::CellStatus;
using runtime::CellTable;
using runtime::JointSpec;
using runtime::Lattice;
using runtime::PathStep;

std::size_t countOf(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

struct Fixture {
  runtime::CompiledSpec spec;
  CellTable table;
  std::vector<double> Lw;
  std::vector<PathStep> ft;
  /// 3 joints, 6 cells each (n_d = 6 over +-180); L_w = f(x) over the coordinates.
  template <typename F>
  explicit Fixture(F lw) {
    for (int j = 0; j < 3; ++j)
      spec.joints.push_back(JointSpec{"j" + std::to_string(j + 1), j, -M_PI, M_PI});
    spec.name = "synthetic";
    table.lattice = Lattice(spec.joints, 6, -M_PI);
    const CellId n = table.lattice.cellCount();
    table.status.assign(n, CellStatus::kInside);
    table.util_lo.assign(n, 0.5);
    table.util_hi.assign(n, 0.6);
    Lw.resize(n);
    std::vector<int32_t> x(3);
    for (CellId c = 0; c < n; ++c) {
      table.lattice.coords(c, x);
      Lw[c] = lw(x);
    }
    PathStep s;
    s.cell = table.lattice.id(std::vector<int32_t>{1, 1, 1});
    ft.push_back(s);
  }
};

TEST(SliceSvg, AxesFollowTheVariationOfLw) {
  // L_w varies along joints 1 and 3 only.
  Fixture f([](const std::vector<int32_t>& x) { return 0.1 * x[0] + 0.05 * x[2]; });
  EXPECT_EQ(sliceAxes(f.table, f.Lw, f.ft), (std::pair<int, int>{0, 2}));
  // Along joint 2 only, much: joint 2 first, then the lower of the flat ones by the path's
  // extent (none: ties keep joint order).
  Fixture g([](const std::vector<int32_t>& x) { return 0.15 * x[1]; });
  EXPECT_EQ(sliceAxes(g.table, g.Lw, g.ft), (std::pair<int, int>{0, 1}));
  // Flat L_w: the joints the path moves along decide.
  Fixture h([](const std::vector<int32_t>&) { return 0.7; });
  PathStep s;
  s.cell = h.table.lattice.id(std::vector<int32_t>{1, 1, 4});
  h.ft.push_back(s);
  s.cell = h.table.lattice.id(std::vector<int32_t>{1, 3, 4});
  h.ft.push_back(s);
  EXPECT_EQ(sliceAxes(h.table, h.Lw, h.ft), (std::pair<int, int>{1, 2}));
}

TEST(SliceSvg, OneRectanglePerSliceCellAndThePath) {
  // Varies along joints 1 and 3 through the start (1, 1, 1): the slice is joints 1 x 3 at
  // joint 2's coordinate 1 (centre -90 deg).
  Fixture f([](const std::vector<int32_t>& x) { return x[0] == 0 ? 1.0 : 0.02 * x[2]; });
  f.table.status[f.table.lattice.id(std::vector<int32_t>{5, 1, 5})] = CellStatus::kOutside;
  f.Lw[f.table.lattice.id(std::vector<int32_t>{4, 1, 5})] = NAN;  // no fault applies there
  const std::string svg =
      sliceSvg(f.spec, f.table, f.Lw, f.ft, sliceAxes(f.table, f.Lw, f.ft), "joints by L_w");
  // 36 slice cells + 11 ramp + 4 swatches + background + end marker + its legend entry.
  EXPECT_EQ(countOf(svg, "<rect"), 36u + 11u + 4u + 1u + 1u + 1u);
  EXPECT_NE(svg.find(">FT start</text>"), std::string::npos);
  EXPECT_NE(svg.find(">FT end</text>"), std::string::npos);
  EXPECT_EQ(svg.find("off this slice"), std::string::npos);  // every step lies on it
  EXPECT_EQ(countOf(svg, "fill=\"#27ae60\""), 6u + 1u);      // L_w = 1 column + ramp top
  EXPECT_EQ(countOf(svg, "fill=\"#dddddd\""), 1u + 1u);      // the outside cell + its swatch
  EXPECT_EQ(countOf(svg, "fill=\"#e8c9a0\""), 1u);           // mixed: its swatch only
  EXPECT_NE(svg.find(">mixed</text>"), std::string::npos);
  EXPECT_EQ(countOf(svg, "fill=\"#8fb8de\""), 1u + 1u);
  EXPECT_EQ(countOf(svg, "<polyline"), 1u);
  EXPECT_NE(svg.find("other joints at the start cell's: j2 = -90 deg"), std::string::npos) << svg;
}

TEST(SliceSvg, ColoursScaleWithTheHorizon) {
  // T = 2: L_w = 1 is the middle of the scale (yellow), L_w = 2 its top (green).
  Fixture f([](const std::vector<int32_t>& x) { return x[0] == 0 ? 1.0 : 2.0; });
  f.spec.horizon = 2;
  const std::string svg =
      sliceSvg(f.spec, f.table, f.Lw, f.ft, sliceAxes(f.table, f.Lw, f.ft), "joints by L_w");
  EXPECT_EQ(countOf(svg, "fill=\"#f1c40f\""), 6u + 1u);   // the L_w = 1 column + ramp middle
  EXPECT_EQ(countOf(svg, "fill=\"#27ae60\""), 30u + 1u);  // the rest + ramp top
  EXPECT_NE(svg.find(">L_w = 2</text>"), std::string::npos);
  EXPECT_NE(svg.find(">1</text>"), std::string::npos);
}

TEST(SliceSvg, TickLabelsAreRoundDegrees) {
  // n_d = 6 over +-180: planes at -180, -120, ..., 180; the ticks at round angles, every 90
  // deg (-180, -90, 0, 90, 180), the one at 0 reading "0"; -120 (a plane) is no tick.
  Fixture f([](const std::vector<int32_t>& x) { return 0.1 * x[0] + 0.05 * x[2]; });
  f.spec.grid.n_d = 6;
  const std::string svg =
      sliceSvg(f.spec, f.table, f.Lw, f.ft, sliceAxes(f.table, f.Lw, f.ft), "joints by L_w");
  for (const char* noise : {"e-1", "e-0", "e+"})
    EXPECT_EQ(svg.find(noise), std::string::npos) << svg;
  EXPECT_NE(svg.find("\">0</text>"), std::string::npos) << svg;
  EXPECT_NE(svg.find("\">-90</text>"), std::string::npos) << svg;
  EXPECT_EQ(svg.find("\">-120</text>"), std::string::npos) << svg;
  // -90 deg lies half way between the planes of cells 1 and 2: x = 80 + 1.5 * 80.
  EXPECT_NE(svg.find("x=\"200.0\" y=\"556.0\" text-anchor=\"middle\">-90</text>"),
            std::string::npos)
      << svg;
}

/// A continuous joint 1 (docs/semantics.md 3): a path step from its last cell to its first
/// leaves the picture at the right border and comes back at the left one, in two polylines,
/// never a line across the grid; the axis label says the ends meet.
TEST(SliceSvg, PathAcrossTheSeamOfAContinuousJointIsCutAtTheBorders) {
  Fixture f([](const std::vector<int32_t>& x) { return 0.1 * x[0] + 0.05 * x[2]; });
  f.spec.joints[0].continuous = true;
  f.table.lattice = Lattice(f.spec.joints, 6, -M_PI);  // still 6 cells, now wrapping
  ASSERT_TRUE(f.table.lattice.axis(0).wraps);
  f.ft.clear();
  for (const std::vector<int32_t>& x : {std::vector<int32_t>{5, 1, 1}, {0, 1, 1}, {0, 1, 2}}) {
    PathStep s;
    s.cell = f.table.lattice.id(x);
    f.ft.push_back(s);
  }
  ASSERT_EQ(sliceAxes(f.table, f.Lw, f.ft), (std::pair<int, int>{0, 2}));
  const std::string svg =
      sliceSvg(f.spec, f.table, f.Lw, f.ft, sliceAxes(f.table, f.Lw, f.ft), "joints by L_w");
  // 80 px cells from x = 80: cell 5's centre at 520, the right border at 560, the left at 80.
  EXPECT_EQ(countOf(svg, "<polyline"), 2u);
  EXPECT_NE(svg.find("points=\"520.00,420.00 560.00,420.00\"/>"), std::string::npos) << svg;
  EXPECT_NE(svg.find("points=\"80.00,420.00 120.00,420.00 120.00,340.00 \"/>"), std::string::npos);
  EXPECT_NE(svg.find("j1 (deg, continuous: the ends meet)"), std::string::npos);
  EXPECT_NE(svg.find("j3 (deg)"), std::string::npos);
}

/// A path that leaves the slice along a fixed joint: the steps off it are ringed (class "off")
/// and the legend says what the ring means.
TEST(SliceSvg, StepsOffTheSliceAreMarked) {
  Fixture f([](const std::vector<int32_t>& x) { return 0.1 * x[0] + 0.05 * x[2]; });
  for (const std::vector<int32_t>& x : {std::vector<int32_t>{1, 2, 1}, {2, 2, 1}, {2, 1, 1}}) {
    PathStep s;
    s.cell = f.table.lattice.id(x);
    f.ft.push_back(s);
  }
  ASSERT_EQ(sliceAxes(f.table, f.Lw, f.ft), (std::pair<int, int>{0, 2}));
  const std::string svg = sliceSvg(f.spec, f.table, f.Lw, f.ft, {0, 2}, "joints by L_w");
  EXPECT_EQ(countOf(svg, "class=\"off\""), 2u + 1u);  // two steps at j2 = 2, the legend's ring
  EXPECT_NE(svg.find(">FT step off this slice</text>"), std::string::npos);
}

/// A long subtitle (many fixed joints) is wrapped within the picture, and the grid moves down.
TEST(SliceSvg, LongSubtitlesAreWrapped) {
  Fixture f([](const std::vector<int32_t>& x) { return 0.1 * x[0] + 0.05 * x[2]; });
  const std::string chosen(150, 'x');
  const std::string svg = sliceSvg(f.spec, f.table, f.Lw, f.ft, {0, 2}, chosen);
  EXPECT_NE(svg.find("<text x=\"12\" y=\"52.0\">"), std::string::npos) << svg;
  EXPECT_NE(svg.find("y=\"74.00\" width=\"80.00\""), std::string::npos) << svg;  // top 60 + 14
}

/// A stop requested while the cells are drawn gives no picture.
TEST(SliceSvg, StopsWhenAsked) {
  Fixture f([](const std::vector<int32_t>& x) { return 0.1 * x[0]; });
  std::atomic<bool> stop{true};
  runtime::RunControl control;
  control.cancel = &stop;
  EXPECT_EQ(sliceSvg(f.spec, f.table, f.Lw, f.ft, {0, 2}, "joints by L_w", &control), "");
  stop = false;
  EXPECT_NE(sliceSvg(f.spec, f.table, f.Lw, f.ft, {0, 2}, "joints by L_w", &control), "");
}

}  // namespace
}  // namespace lc::cli
