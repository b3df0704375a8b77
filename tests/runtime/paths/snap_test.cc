// Snapping configurations to inside cells (docs/semantics.md 6) and the JI target search
// (docs/semantics.md 7) on synthetic inputs.
#include "runtime/paths/snap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ir/units.h"
#include "runtime/optim/ji_target.h"

namespace lc::runtime {
namespace {

/// 2 joints, limits [-90, 90] deg, n_d = 8 (45 deg cells): a 4 x 4 lattice.
CellTable table2d() {
  CellTable t;
  std::vector<JointSpec> joints = {{"a", 0, -90 * kDegToRad, 90 * kDegToRad},
                                   {"b", 1, -90 * kDegToRad, 90 * kDegToRad}};
  t.lattice = Lattice(joints, 8, -kPi);
  const CellId n = t.lattice.cellCount();
  t.status.assign(n, CellStatus::kInside);
  t.util_lo.assign(n, 0.5);
  t.util_hi.assign(n, 0.6);
  return t;
}

TEST(Snap, ContainedStartDoesNotSnap) {
  const CellTable t = table2d();
  const double q[2] = {10 * kDegToRad, -50 * kDegToRad};
  const SnapResult s = snapToInside(t, q, 2.0, "start");
  ASSERT_TRUE(s.ok);
  EXPECT_TRUE(s.contained);
  EXPECT_EQ(s.cell, t.lattice.containing(q));
  EXPECT_TRUE(s.message.empty());
}

TEST(Snap, StartOnALatticePlaneTakesTheHoldingInsideCellOfBestPerf) {
  CellTable t = table2d();
  // The corner (0, 0) deg of four cells, computed as the lattice computes its planes.
  std::vector<Interval> box(2);
  const CellId upper = t.lattice.id(std::vector<int32_t>{2, 2});
  t.lattice.box(upper, box);
  const double q[2] = {box[0].lo, box[1].lo};
  t.status[upper] = CellStatus::kOutside;  // Lattice::containing's pick is not inside
  std::vector<double> perf(t.lattice.cellCount(), 0.5);
  const CellId a = t.lattice.id(std::vector<int32_t>{1, 2});
  const CellId b = t.lattice.id(std::vector<int32_t>{2, 1});
  perf[a] = perf[b] = 0.9;  // a tie between two holding cells: the smaller id
  const SnapResult s = snapToInside(t, q, 2.0, "start", perf);
  ASSERT_TRUE(s.ok);
  EXPECT_TRUE(s.contained) << s.message;
  EXPECT_EQ(s.cell, std::min(a, b));
  EXPECT_TRUE(s.message.empty());
  // Without perf: the smallest id among the inside holding cells.
  const SnapResult by_id = snapToInside(t, q, 2.0, "start");
  EXPECT_TRUE(by_id.contained);
  EXPECT_EQ(by_id.cell, t.lattice.id(std::vector<int32_t>{1, 1}));
}

TEST(Snap, NearestPointInCellClampsToTheBox) {
  const CellTable t = table2d();
  const CellId c = t.lattice.id(std::vector<int32_t>{3, 0});  // [45, 90] x [-90, -45]
  const double q[2] = {110 * kDegToRad, -60 * kDegToRad};
  const std::vector<double> p = nearestPointInCell(t.lattice, c, q);
  EXPECT_NEAR(p[0], 90 * kDegToRad, 1e-12);
  EXPECT_EQ(p[1], q[1]);
}

TEST(Snap, OutsideTheLatticeSnapsToNearestCentreWithAWarning) {
  const CellTable t = table2d();
  // 20 deg beyond joint a's upper edge (90): nearest centre is (67.5, 22.5).
  const double q[2] = {110 * kDegToRad, 20 * kDegToRad};
  const SnapResult s = snapToInside(t, q, 2.0, "start");
  ASSERT_TRUE(s.ok);
  EXPECT_FALSE(s.contained);
  std::vector<int32_t> x(2);
  t.lattice.coords(s.cell, x);
  EXPECT_EQ(x[0], 3);
  EXPECT_EQ(x[1], 2);
  EXPECT_NEAR(s.centre_distance, std::hypot(42.5, 2.5) * kDegToRad, 1e-12);
  EXPECT_NEAR(s.box_distance_cells, 20.0 / 45.0, 1e-12);
  EXPECT_NE(s.message.find("snapped"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("deg"), std::string::npos) << s.message;
}

TEST(Snap, OutsideCellsAreSkippedAndTooFarIsAnError) {
  CellTable t = table2d();
  const double q[2] = {10 * kDegToRad, 10 * kDegToRad};
  const CellId home = t.lattice.containing(q);
  t.status[home] = CellStatus::kOutside;
  const SnapResult near = snapToInside(t, q, 2.0, "start");
  ASSERT_TRUE(near.ok);
  EXPECT_NE(near.cell, home);
  EXPECT_FALSE(near.contained);
  // 100 deg beyond the lattice along joint b = 2.2 cell widths: farther than snap_max = 2.
  const double far[2] = {0, 190 * kDegToRad};
  const SnapResult bad = snapToInside(t, far, 2.0, "start");
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.cell, kNoCell);
  EXPECT_NE(bad.message.find("snap_max"), std::string::npos) << bad.message;
  EXPECT_TRUE(snapToInside(t, far, 2.5, "start").ok);
}

TEST(Snap, NoInsideCellsIsAnError) {
  CellTable t = table2d();
  t.status.assign(t.status.size(), CellStatus::kOutside);
  const double q[2] = {0, 0};
  EXPECT_FALSE(snapToInside(t, q, 2.0, "start").ok);
}

// util = 1 - |q - g| / 4 clipped to [0, 1], a reachable goal g inside the limits.
double coneUtil(const double* q, double* grad, const double* g, double scale) {
  const double d = std::hypot(q[0] - g[0], q[1] - g[1]);
  const double u = 1 - d / scale;
  if (grad) {
    for (int i = 0; i < 2; ++i) grad[i] = (u >= 1 || d == 0) ? 0 : -(q[i] - g[i]) / (d * scale);
  }
  return std::clamp(u, 0.0, 1.0);
}

TEST(JiTarget, ReachableGoalGivesTheNearestGoalConfiguration) {
  // util >= 1 - 1e-6 only within 4e-6 of g: the target is g (up to that radius).
  const double g[2] = {0.3, -0.2};
  UtilFn util = [&](const double* q, double* grad) { return coneUtil(q, grad, g, 4.0); };
  const double lo[2] = {-1, -1}, hi[2] = {1, 1};
  const double start[2] = {-0.9, 0.8};
  const JiTarget t = findJiTarget(util, lo, hi, start, {}, {});
  ASSERT_TRUE(t.ok);
  EXPECT_TRUE(t.goal_reached);
  EXPECT_GE(t.util, 1 - 1e-6);
  EXPECT_NEAR(t.q[0], 0.3, 1e-4);
  EXPECT_NEAR(t.q[1], -0.2, 1e-4);
}

TEST(JiTarget, PlateauGoalGivesItsNearestPointNotItsCentre) {
  // The goal region is a disc of radius 0.5 around g (util = 1 there): nearest point to the
  // start is on the disc's rim, along the line to g.
  const double g[2] = {0.0, 0.0};
  UtilFn util = [&](const double* q, double* grad) {
    const double d = std::hypot(q[0] - g[0], q[1] - g[1]);
    const double u = std::min(1.0, 1.5 - d);
    if (grad) {
      for (int i = 0; i < 2; ++i) grad[i] = (u >= 1 || d == 0) ? 0 : -(q[i] - g[i]) / d;
    }
    return u;
  };
  const double lo[2] = {-2, -2}, hi[2] = {2, 2};
  const double start[2] = {1.5, 0.0};
  const JiTarget t = findJiTarget(util, lo, hi, start, {}, {});
  ASSERT_TRUE(t.ok);
  EXPECT_TRUE(t.goal_reached);
  EXPECT_NEAR(t.distance, 1.0, 1e-5);
  EXPECT_NEAR(t.q[0], 0.5, 1e-5);
}

TEST(JiTarget, UnreachableGoalGivesNearestOfMaximalUtilityAndTheGap) {
  // The goal g = (2, 0) lies outside the limits [-1, 1]^2: the best utility is at (1, 0).
  const double g[2] = {2.0, 0.0};
  UtilFn util = [&](const double* q, double* grad) { return coneUtil(q, grad, g, 4.0); };
  const double lo[2] = {-1, -1}, hi[2] = {1, 1};
  const double start[2] = {-1.5, 0.5};  // itself outside the limits, as the paper's start
  const JiTarget t = findJiTarget(util, lo, hi, start, {}, {});
  ASSERT_TRUE(t.ok);
  EXPECT_FALSE(t.goal_reached);
  EXPECT_NEAR(t.max_util, 0.75, 1e-6);
  EXPECT_GE(t.util, t.threshold);
  EXPECT_NEAR(t.q[0], 1.0, 1e-4);
  EXPECT_NEAR(t.q[1], 0.0, 1e-3);
}

TEST(JiTarget, UndefinedEverywhereIsReported) {
  UtilFn util = [](const double*, double*) { return kNaN; };
  const double lo[1] = {-1}, hi[1] = {1}, start[1] = {0};
  const JiTarget t = findJiTarget(util, lo, hi, start, {}, {});
  EXPECT_FALSE(t.ok);
  EXPECT_FALSE(t.message.empty());
}

/// A continuous joint a (8 cells of 45 deg, wrapping) and b limited to [-90, 90] (4 cells).
/// Distances go the shortest way round (docs/semantics.md 3).
TEST(Snap, ContinuousJointSnapsAndHoldsAcrossTheSeam) {
  CellTable t;
  std::vector<JointSpec> joints = {{"a", 0, -kPi, kPi, true},
                                   {"b", 1, -90 * kDegToRad, 90 * kDegToRad}};
  t.lattice = Lattice(joints, 8, -kPi);
  ASSERT_EQ(t.lattice.cellCount(), 32u);
  const CellId n = t.lattice.cellCount();
  t.status.assign(n, CellStatus::kInside);
  t.util_lo.assign(n, 0.5);
  t.util_hi.assign(n, 0.6);
  std::vector<double> perf(n, 1.0);
  // On the seam plane (180 = -180 deg) the cells 7 and 0 both hold the start: the better wins.
  const CellId c7 = t.lattice.id(std::vector<int32_t>{7, 2});
  const CellId c0 = t.lattice.id(std::vector<int32_t>{0, 2});
  perf[c7] = 2.0;
  const double on_seam[2] = {180 * kDegToRad, 10 * kDegToRad};
  SnapResult s = snapToInside(t, on_seam, 2.0, "start", perf);
  ASSERT_TRUE(s.ok);
  EXPECT_TRUE(s.contained);
  EXPECT_EQ(s.cell, c7);
  perf[c7] = 1.0;
  perf[c0] = 2.0;
  const double on_seam_below[2] = {-180 * kDegToRad, 10 * kDegToRad};
  EXPECT_EQ(snapToInside(t, on_seam_below, 2.0, "start", perf).cell, c0);
  // Column x_a = 0 outside: a start at -170 deg snaps to cell 7 (centre 157.5 deg, 32.5 deg
  // away round the seam), not to cell 1 (centre -112.5 deg, 57.5 deg away).
  std::vector<int32_t> x(2);
  for (CellId c = 0; c < n; ++c) {
    t.lattice.coords(c, x);
    if (x[0] == 0) t.status[c] = CellStatus::kOutside;
  }
  const double q[2] = {-170 * kDegToRad, 10 * kDegToRad};
  s = snapToInside(t, q, 2.0, "start");
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_FALSE(s.contained);
  EXPECT_EQ(s.cell, c7);
  EXPECT_NEAR(s.centre_distance / kDegToRad, std::hypot(32.5, 12.5), 1e-9);
  EXPECT_NEAR(s.box_distance_cells, 10.0 / 45.0, 1e-9);
  // The nearest point of cell 7's box to -170 deg is its edge at 180 deg (= -180).
  const std::vector<double> p = nearestPointInCell(t.lattice, c7, q);
  EXPECT_NEAR(p[0] / kDegToRad, 180.0, 1e-9);
  EXPECT_NEAR(p[1] / kDegToRad, 10.0, 1e-9);
}

}  // namespace
}  // namespace lc::runtime
