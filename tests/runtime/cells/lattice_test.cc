#include "runtime/cells/lattice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ir/units.h"

namespace lc::runtime {
namespace {

std::vector<JointSpec> pumaJoints() {
  const double lim[5][2] = {{-160, 160}, {-225, 45}, {-45, 225}, {-110, 170}, {-100, 100}};
  std::vector<JointSpec> joints;
  for (int j = 0; j < 5; ++j)
    joints.push_back({"q", j, lim[j][0] * kDegToRad, lim[j][1] * kDegToRad});
  return joints;
}

TEST(Lattice, PumaAtTwentyCellsHasThePapersCount) {
  Lattice lat(pumaJoints(), 20, -kPi);
  const int expected[5] = {16, 14, 14, 15, 10};
  for (int j = 0; j < 5; ++j) EXPECT_EQ(lat.axis(j).count, expected[j]) << "joint " << j + 1;
  EXPECT_EQ(lat.cellCount64(), 470400u);
  EXPECT_NEAR(lat.axis(0).lo / kDegToRad, -144.0, 1e-9);
  EXPECT_NEAR(lat.axis(1).lo / kDegToRad, -216.0, 1e-9);
}

TEST(Lattice, CentresInDegreesStayRound) {
  // n_d = 24 (15 deg cells): the radian centre times 180/pi gives 164.99999999999997 for the
  // cell [150, 180]; centreDeg computes it from the index.
  std::vector<JointSpec> joints = {{"a", 0, -kPi, kPi}};
  Lattice lat(joints, 24, -kPi);
  std::vector<double> deg(1);
  for (CellId c = 0; c < lat.cellCount(); ++c) {
    lat.centreDeg(c, deg);
    EXPECT_EQ(deg[0], -172.5 + 15.0 * c) << c;
  }
  EXPECT_EQ(lat.planeDeg(0, lat.axis(0).k0 + 12), 0.0);
  EXPECT_EQ(lat.originDeg(), -180.0);
}

TEST(Lattice, LimitsOnLatticePointsKeepTheirCells) {
  std::vector<JointSpec> joints = {{"a", 0, -kPi, kPi}, {"b", 1, -90 * kDegToRad, 90 * kDegToRad}};
  Lattice lat(joints, 20, -kPi);
  EXPECT_EQ(lat.axis(0).count, 20);
  EXPECT_EQ(lat.axis(1).count, 10);
}

TEST(Lattice, IdsCoordsAndNeighboursAgree) {
  Lattice lat(pumaJoints(), 20, -kPi);
  std::vector<int32_t> x(5), y(5);
  for (CellId c = 0; c < lat.cellCount(); c += 997) {
    lat.coords(c, x);
    EXPECT_EQ(lat.id(x), c);
    for (int j = 0; j < 5; ++j) {
      for (int dir : {-1, 1}) {
        const CellId n = lat.neighbour(c, j, dir);
        const int32_t xj = x[j] + dir;
        if (xj < 0 || xj >= lat.axis(j).count) {
          EXPECT_EQ(n, kNoCell);
        } else {
          lat.coords(n, y);
          for (int k = 0; k < 5; ++k) EXPECT_EQ(y[k], k == j ? xj : x[k]);
        }
      }
    }
  }
}

TEST(Lattice, ContainingFindsTheCellWhoseBoxHoldsThePoint) {
  Lattice lat(pumaJoints(), 20, -kPi);
  std::vector<double> q = {10 * kDegToRad, -100 * kDegToRad, 50 * kDegToRad, 0.0, 80 * kDegToRad};
  const CellId c = lat.containing(q);
  ASSERT_NE(c, kNoCell);
  std::vector<Interval> box(5);
  lat.box(c, box);
  for (int j = 0; j < 5; ++j) EXPECT_TRUE(box[j].contains(q[j])) << j;
  q[0] = -171 * kDegToRad;  // outside joint 1's cells (they start at -144)
  EXPECT_EQ(lat.containing(q), kNoCell);
}

/// A continuous joint (docs/semantics.md 3, full turns): n_d cells of one turn whatever its
/// lo/hi say, the last and the first cells face neighbours, points taken modulo the turn.
TEST(Lattice, ContinuousJointWrapsAroundOneTurn) {
  // Joint 1 continuous (its lo/hi are not limits: even a narrow pair gives the whole turn),
  // joint 2 an ordinary joint of 3 cells.
  std::vector<JointSpec> joints = {{"base", 0, -10 * kDegToRad, 10 * kDegToRad, true},
                                   {"arm", 1, -90 * kDegToRad, 0.0}};
  Lattice lat(joints, 12, -kPi);  // 30 deg cells
  ASSERT_EQ(lat.axis(0).count, 12);
  EXPECT_TRUE(lat.axis(0).wraps);
  EXPECT_FALSE(lat.axis(1).wraps);
  EXPECT_NEAR(lat.axis(0).lo, -kPi, 1e-15);
  ASSERT_EQ(lat.axis(1).count, 3);
  for (int32_t x1 = 0; x1 < 3; ++x1) {
    const CellId first = lat.id(std::vector<int32_t>{0, x1});
    const CellId last = lat.id(std::vector<int32_t>{11, x1});
    EXPECT_EQ(lat.neighbour(first, 0, -1), last);  // across the seam at 180 = -180 deg
    EXPECT_EQ(lat.neighbour(last, 0, +1), first);
    EXPECT_EQ(lat.neighbour(first, 0, +1), lat.id(std::vector<int32_t>{1, x1}));
    EXPECT_TRUE(lat.crossesSeam(0, 0, -1) && lat.crossesSeam(0, 11, +1));
    EXPECT_FALSE(lat.crossesSeam(0, 0, +1) || lat.crossesSeam(1, 0, -1));
  }
  // The ordinary joint keeps its borders.
  EXPECT_EQ(lat.neighbour(lat.id(std::vector<int32_t>{5, 0}), 1, -1), kNoCell);
  EXPECT_EQ(lat.neighbour(lat.id(std::vector<int32_t>{5, 2}), 1, +1), kNoCell);
  // Every point of the turn and beyond lies in a cell: 190 deg is -170 deg (cell 0), -190 deg
  // is 170 deg (cell 11), 180 deg itself is the seam plane, given to the cell above (cell 0).
  const auto cellOfBase = [&](double deg) {
    const std::vector<double> q = {deg * kDegToRad, -45 * kDegToRad};
    const CellId c = lat.containing(q);
    return c == kNoCell ? -1 : lat.coord(c, 0);
  };
  EXPECT_EQ(cellOfBase(190), 0);
  EXPECT_EQ(cellOfBase(-190), 11);
  EXPECT_EQ(cellOfBase(180), 0);
  EXPECT_EQ(cellOfBase(-180), 0);
  EXPECT_EQ(cellOfBase(175 + 720), 11);
  EXPECT_EQ(cellOfBase(15), 6);
  EXPECT_EQ(lat.containing(std::vector<double>{kNaN, -45 * kDegToRad}), kNoCell);
  // Shortest way round: 170 deg seen from -170 deg is -190 deg.
  EXPECT_NEAR(lat.nearestImage(0, 170 * kDegToRad, -170 * kDegToRad) / kDegToRad, -190, 1e-12);
  EXPECT_NEAR(lat.nearestImage(1, 170 * kDegToRad, -170 * kDegToRad) / kDegToRad, 170, 1e-12);
}

TEST(Lattice, ContinuousJointCellsFollowTheOriginAndSmallTurns) {
  // Origin -175 deg, n_d = 12: the turn starts at the first lattice point at or above -180,
  // -175 deg itself, and still holds 12 cells (a limited joint over -180..180 would hold 11).
  std::vector<JointSpec> joints = {{"base", 0, -kPi, kPi, true}};
  Lattice lat(joints, 12, -175 * kDegToRad);
  EXPECT_EQ(lat.axis(0).count, 12);
  EXPECT_NEAR(lat.axis(0).lo / kDegToRad, -175, 1e-9);
  EXPECT_EQ(lat.coord(lat.containing(std::vector<double>{-178 * kDegToRad}), 0), 11);
  std::vector<JointSpec> limited = {{"base", 0, -kPi, kPi}};
  EXPECT_EQ(Lattice(limited, 12, -175 * kDegToRad).axis(0).count, 11);
  // Two cells: each is the other's neighbour both ways; one cell has no neighbour.
  Lattice two(joints, 2, -kPi);
  EXPECT_EQ(two.neighbour(0, 0, -1), 1u);
  EXPECT_EQ(two.neighbour(0, 0, +1), 1u);
  EXPECT_EQ(two.neighbour(1, 0, +1), 0u);
  Lattice one(joints, 1, -kPi);
  EXPECT_EQ(one.axis(0).count, 1);
  EXPECT_EQ(one.neighbour(0, 0, -1), kNoCell);
  EXPECT_EQ(one.neighbour(0, 0, +1), kNoCell);
}

// grid { n_d = [..] } (docs/semantics.md 3): each joint has its own planes origin + k*360/n_d_j.
TEST(Lattice, OneNdPerJoint) {
  // Planar 2R over two full turns of limits: n_d = [4, 6] gives 4 x 6 = 24 cells of 90 x 60 deg.
  const std::vector<JointSpec> turn = {{"a", 0, -kPi, kPi}, {"b", 1, -kPi, kPi}};
  Lattice lat(turn, std::vector<int>{4, 6}, -kPi);
  EXPECT_EQ(lat.axis(0).count, 4);
  EXPECT_EQ(lat.axis(1).count, 6);
  EXPECT_EQ(lat.cellCount64(), 24u);
  EXPECT_EQ(lat.axis(0).n_d, 4);
  EXPECT_EQ(lat.axis(1).n_d, 6);
  std::vector<double> deg(2);
  lat.centreDeg(lat.id(std::vector<int32_t>{1, 4}), deg);
  EXPECT_EQ(deg[0], -45.0);  // [-90, 0]
  EXPECT_EQ(deg[1], 90.0);   // [60, 120]
  EXPECT_EQ(lat.planeDeg(0, 1), -90.0);
  EXPECT_EQ(lat.planeDeg(1, 1), -120.0);
  EXPECT_EQ(lat.containing(std::vector<double>{10 * kDegToRad, -130 * kDegToRad}),
            lat.id(std::vector<int32_t>{2, 0}));
  // Limits cut each axis by its own width: [-100, 100] deg holds 2 cells of 90 deg ([-90, 0],
  // [0, 90]), 2 of 60 deg ([-60, 0], [0, 60]) and 6 of 30 deg ([-90, 90]): 24 cells.
  const std::vector<JointSpec> cut = {{"a", 0, -100 * kDegToRad, 100 * kDegToRad},
                                      {"b", 1, -100 * kDegToRad, 100 * kDegToRad},
                                      {"c", 2, -100 * kDegToRad, 100 * kDegToRad}};
  Lattice small(cut, std::vector<int>{4, 6, 12}, -kPi);
  EXPECT_EQ(small.axis(0).count, 2);
  EXPECT_EQ(small.axis(1).count, 2);
  EXPECT_EQ(small.axis(2).count, 6);  // 30 deg cells in [-90, 90]
  EXPECT_EQ(small.cellCount64(), 24u);
  EXPECT_NEAR(small.axis(2).lo / kDegToRad, -90, 1e-9);
  // A continuous joint holds its own n_d cells of one turn and wraps; with the origin moved
  // to -175 deg every joint's planes pass through it.
  const std::vector<JointSpec> wrap = {{"base", 0, -kPi, kPi, true}, {"b", 1, -kPi, kPi}};
  Lattice w(wrap, std::vector<int>{8, 3}, -175 * kDegToRad);
  EXPECT_EQ(w.axis(0).count, 8);
  EXPECT_TRUE(w.axis(0).wraps);
  EXPECT_NEAR(w.axis(0).lo / kDegToRad, -175, 1e-9);
  EXPECT_EQ(w.axis(1).count, 2);  // [-175, -55], [-55, 65]; [65, 185] passes the limit
  EXPECT_EQ(w.neighbour(w.id(std::vector<int32_t>{7, 1}), 0, +1), w.id(std::vector<int32_t>{0, 1}));
  // The same lattice as one n_d when every joint has it.
  Lattice same(turn, std::vector<int>{6, 6}, -kPi), one(turn, 6, -kPi);
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(same.axis(j).width, one.axis(j).width);
    EXPECT_EQ(same.axis(j).lo, one.axis(j).lo);
    EXPECT_EQ(same.axis(j).count, one.axis(j).count);
  }
}

}  // namespace
}  // namespace lc::runtime
