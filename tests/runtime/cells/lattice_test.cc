#include "runtime/cells/lattice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lc::runtime {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<JointSpec> pumaJoints() {
  const double lim[5][2] = {{-160, 160}, {-225, 45}, {-45, 225}, {-110, 170}, {-100, 100}};
  std::vector<JointSpec> joints;
  for (int j = 0; j < 5; ++j) joints.push_back({"q", j, lim[j][0] * kDeg, lim[j][1] * kDeg});
  return joints;
}

TEST(Lattice, PumaAtTwentyCellsHasThePapersCount) {
  Lattice lat(pumaJoints(), 20, -M_PI);
  const int expected[5] = {16, 14, 14, 15, 10};
  for (int j = 0; j < 5; ++j) EXPECT_EQ(lat.axis(j).count, expected[j]) << "joint " << j + 1;
  EXPECT_EQ(lat.cellCount64(), 470400u);
  EXPECT_NEAR(lat.axis(0).lo / kDeg, -144.0, 1e-9);
  EXPECT_NEAR(lat.axis(1).lo / kDeg, -216.0, 1e-9);
}

TEST(Lattice, CentresInDegreesStayRound) {
  // n_d = 24 (15 deg cells): the radian centre times 180/pi gives 164.99999999999997 for the
  // cell [150, 180]; centreDeg computes it from the index.
  std::vector<JointSpec> joints = {{"a", 0, -M_PI, M_PI}};
  Lattice lat(joints, 24, -M_PI);
  std::vector<double> deg(1);
  for (CellId c = 0; c < lat.cellCount(); ++c) {
    lat.centreDeg(c, deg);
    EXPECT_EQ(deg[0], -172.5 + 15.0 * c) << c;
  }
  EXPECT_EQ(lat.planeDeg(lat.axis(0).k0 + 12), 0.0);
  EXPECT_EQ(lat.originDeg(), -180.0);
}

TEST(Lattice, LimitsOnLatticePointsKeepTheirCells) {
  std::vector<JointSpec> joints = {{"a", 0, -M_PI, M_PI}, {"b", 1, -90 * kDeg, 90 * kDeg}};
  Lattice lat(joints, 20, -M_PI);
  EXPECT_EQ(lat.axis(0).count, 20);
  EXPECT_EQ(lat.axis(1).count, 10);
}

TEST(Lattice, IdsCoordsAndNeighboursAgree) {
  Lattice lat(pumaJoints(), 20, -M_PI);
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
  Lattice lat(pumaJoints(), 20, -M_PI);
  std::vector<double> q = {10 * kDeg, -100 * kDeg, 50 * kDeg, 0.0, 80 * kDeg};
  const CellId c = lat.containing(q);
  ASSERT_NE(c, kNoCell);
  std::vector<Interval> box(5);
  lat.box(c, box);
  for (int j = 0; j < 5; ++j) EXPECT_TRUE(box[j].contains(q[j])) << j;
  q[0] = -171 * kDeg;  // outside joint 1's cells (they start at -144)
  EXPECT_EQ(lat.containing(q), kNoCell);
}

}  // namespace
}  // namespace lc::runtime
