// Trajectories through cell paths (runtime/paths/trajectory.h): on random face-neighbour walks
// (some across the seam of a continuous joint, some with held joints) every point lies in the
// closed box of a cell of the walk, no joint is faster than the bound between consecutive
// points, times increase in whole nanoseconds, the ends are the given start and end, and held
// joints never move.
#include "runtime/paths/trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "ir/units.h"
#include "tests/runtime/recovery_fixtures.h"

namespace lc::runtime {
namespace {

using testing::boxLattice;

/// A random walk of `steps` face steps from a random cell, never along a held joint.
std::vector<CellId> randomWalk(const Lattice& lat, int steps, const std::vector<int>& held,
                               std::mt19937* rng) {
  std::uniform_int_distribution<CellId> any(0, lat.cellCount() - 1);
  std::uniform_int_distribution<int> joint(0, lat.dims() - 1), dir(0, 1);
  std::vector<CellId> walk = {any(*rng)};
  while (static_cast<int>(walk.size()) <= steps) {
    const int j = joint(*rng);
    if (std::find(held.begin(), held.end(), j) != held.end()) continue;
    const CellId next = lat.neighbour(walk.back(), j, dir(*rng) ? 1 : -1);
    if (next != kNoCell) walk.push_back(next);
  }
  return walk;
}

/// A uniformly random point of cell c's closed box (radians).
std::vector<double> pointIn(const Lattice& lat, CellId c, std::mt19937* rng) {
  std::vector<Interval> box(static_cast<std::size_t>(lat.dims()));
  lat.box(c, box);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> q;
  for (const Interval& b : box) q.push_back(b.lo + (b.hi - b.lo) * u(*rng));
  return q;
}

/// q (reduced modulo the turn on a wrapping axis) lies in c's closed box within `slack` rad.
bool inBox(const Lattice& lat, CellId c, const std::vector<double>& q, double slack) {
  std::vector<Interval> box(static_cast<std::size_t>(lat.dims()));
  lat.box(c, box);
  for (int j = 0; j < lat.dims(); ++j) {
    const double x = lat.nearestImage(j, q[j], 0.5 * (box[j].lo + box[j].hi));
    if (x < box[j].lo - slack || x > box[j].hi + slack) return false;
  }
  return true;
}

void expectSound(const Lattice& lat, const std::vector<CellId>& walk,
                 const std::vector<double>& start, const std::vector<double>& end,
                 const std::vector<int>& held, const Trajectory& t) {
  const double v = t.options.max_speed;
  ASSERT_FALSE(t.points.empty());
  EXPECT_EQ(t.points.front().q, start);
  EXPECT_EQ(t.points.front().t_ns, 0);
  EXPECT_EQ(t.points.front().waypoint, 0);
  EXPECT_EQ(t.points.back().waypoint, static_cast<int>(t.waypoints.size()) - 1);
  EXPECT_DOUBLE_EQ(t.points.back().t, t.duration);
  for (std::size_t j = 0; j < end.size(); ++j) {
    if (std::find(held.begin(), held.end(), static_cast<int>(j)) != held.end()) continue;
    EXPECT_NEAR(lat.nearestImage(static_cast<int>(j), t.points.back().q[j], end[j]), end[j], 1e-12);
  }
  const double period_ns = 1e9 / t.options.sample_rate;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const TrajectoryPoint& p = t.points[i];
    SCOPED_TRACE("point " + std::to_string(i));
    EXPECT_NE(std::find(walk.begin(), walk.end(), p.cell), walk.end());
    EXPECT_TRUE(inBox(lat, p.cell, p.q, 2e-12));
    EXPECT_DOUBLE_EQ(p.t, static_cast<double>(p.t_ns) / 1e9);
    if (p.waypoint < 0) {  // a rate sample: at a multiple of the period
      const double k = std::round(static_cast<double>(p.t_ns) / period_ns);
      EXPECT_EQ(std::llround(k * period_ns), p.t_ns);
    } else {
      EXPECT_EQ(t.waypoints[static_cast<std::size_t>(p.waypoint)], p.q);
    }
    for (int j : held)
      EXPECT_EQ(p.q[static_cast<std::size_t>(j)], start[static_cast<std::size_t>(j)]);
    if (i == 0) continue;
    const TrajectoryPoint& a = t.points[i - 1];
    ASSERT_GE(p.t_ns - a.t_ns, 1000);  // no two points closer than a microsecond
    // The bound holds exactly for the numbers as written: radians over seconds from whole
    // nanoseconds or from the written seconds, and degrees over degrees per second.
    const double dt = p.t - a.t, dt_ns = static_cast<double>(p.t_ns - a.t_ns) / 1e9;
    const double v_deg = v * kRadToDeg;
    for (std::size_t j = 0; j < p.q.size(); ++j) {
      const double dq = std::abs(p.q[j] - a.q[j]);
      EXPECT_LE(dq, v * dt) << "joint " << j + 1;
      EXPECT_LE(dq / dt_ns, v) << "joint " << j + 1;
      EXPECT_LE(std::abs(p.q[j] * kRadToDeg - a.q[j] * kRadToDeg) / dt, v_deg) << "joint " << j + 1;
      EXPECT_LT(dq, kPi / 2);  // unwrapped: no jump at the seam
    }
  }
  // Every rate sample between 0 and the duration is there.
  const int64_t samples = std::count_if(t.points.begin(), t.points.end(),
                                        [](const TrajectoryPoint& p) { return p.waypoint < 0; });
  const int64_t expected =
      static_cast<int64_t>(std::floor(t.duration * t.options.sample_rate + 1e-9));
  EXPECT_LE(samples, expected);
  EXPECT_GE(samples, expected - static_cast<int64_t>(t.waypoints.size()));
}

TEST(Trajectory, RandomWalksStayInTheirCellsAndUnderTheSpeedBound) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const bool wraps = trial % 3 == 0;
    const Lattice lat = wraps ? boxLattice({12, 5, 4}, 12, {0}) : boxLattice({6, 5, 4}, 12);
    std::vector<int> held;
    if (trial % 4 == 1) held = {1};
    if (trial % 8 == 3) held = {0, 2};
    const std::vector<CellId> walk = randomWalk(lat, 1 + trial % 15, held, &rng);
    std::vector<double> start = pointIn(lat, walk.front(), &rng);
    std::vector<double> end = pointIn(lat, walk.back(), &rng);
    if (wraps && trial % 2 == 0) start[0] += 2 * kPi;  // the same configuration a turn away
    Trajectory t;
    const TrajectoryOptions opt{(10 + trial % 90) * kDegToRad, 1.0 + trial % 50};
    ASSERT_TRUE(buildTrajectory(lat, walk, start, end, held, opt, &t).ok());
    expectSound(lat, walk, start, end, held, t);
  }
}

TEST(Trajectory, SegmentTimeIsTheLargestJointStepOverTheBound) {
  // Two cells of 30 deg along joint 1; start at the first centre, end at the second's: the face
  // point is 15 deg away on joint 1 and 0 on joint 2, so each segment takes 15 / 45 s.
  const Lattice lat = boxLattice({2, 1}, 12);
  const CellId a = lat.id(std::vector<int32_t>{0, 0}), b = lat.id(std::vector<int32_t>{1, 0});
  std::vector<double> ca(2), cb(2);
  lat.centre(a, ca);
  lat.centre(b, cb);
  Trajectory t;
  const std::vector<CellId> walk = {a, b};
  ASSERT_TRUE(buildTrajectory(lat, walk, ca, cb, {}, {45 * kDegToRad, 4}, &t).ok());
  ASSERT_EQ(t.waypoints.size(), 3u);
  EXPECT_NEAR(t.waypoints[1][0], -150 * kDegToRad, 1e-12);  // the shared plane
  EXPECT_NEAR(t.waypoints[1][1], ca[1], 1e-15);
  // A part per million slower than the bound, rounded up to whole nanoseconds.
  EXPECT_NEAR(t.waypoint_t[1], 1.0 / 3 * (1 + 1e-6), 1e-9);
  EXPECT_NEAR(t.duration, 2.0 / 3 * (1 + 1e-6), 3e-9);
  // Samples at 0.25 and 0.5 s, waypoints at 0, 1/3 and 2/3 s.
  ASSERT_EQ(t.points.size(), 5u);
  EXPECT_EQ(t.points[1].t_ns, 250000000);
  EXPECT_EQ(t.points[3].t_ns, 500000000);
  EXPECT_EQ(t.points[1].cell, a);
  EXPECT_EQ(t.points[3].cell, b);
}

TEST(Trajectory, NoTwoPointsAreCloserThanAMicrosecond) {
  // A start a few nanoradians before the face (a start typed near it) and a rate sample that
  // falls just after the first waypoint's time: the segment lasts a microsecond, the sample
  // within a microsecond of a waypoint is left out.
  const Lattice lat = boxLattice({2, 1}, 12);
  const CellId a = lat.id(std::vector<int32_t>{0, 0}), b = lat.id(std::vector<int32_t>{1, 0});
  std::vector<double> cb(2);
  lat.centre(b, cb);
  const std::vector<double> near_face = {-150 * kDegToRad - 2e-9, cb[1]};
  Trajectory t;
  const std::vector<CellId> walk = {a, b};
  ASSERT_TRUE(buildTrajectory(lat, walk, near_face, cb, {}, {45 * kDegToRad, 10}, &t).ok());
  ASSERT_EQ(t.waypoints.size(), 3u);
  EXPECT_EQ(t.points[1].t_ns, 1000);  // the face, a microsecond after the start
  for (std::size_t i = 1; i < t.points.size(); ++i) {
    EXPECT_GE(t.points[i].t_ns - t.points[i - 1].t_ns, 1000) << "point " << i;
  }
  // At 150 deg/s each 15 deg segment takes 0.1 s and 100 ns: the samples at 0.1 s and 0.2 s
  // fall 100 and 200 ns before a waypoint and are left out.
  std::vector<double> ca(2);
  lat.centre(a, ca);
  ASSERT_TRUE(buildTrajectory(lat, walk, ca, cb, {}, {150 * kDegToRad, 10}, &t).ok());
  ASSERT_EQ(t.points.size(), 3u);
  EXPECT_NEAR(t.points[1].t_ns, 100000100, 2);
  EXPECT_NEAR(t.points[2].t_ns, 200000200, 4);
}

TEST(Trajectory, AStartOnTheFaceCentreIsNotRepeated) {
  const Lattice lat = boxLattice({2, 1}, 12);
  const CellId a = lat.id(std::vector<int32_t>{0, 0}), b = lat.id(std::vector<int32_t>{1, 0});
  std::vector<double> cb(2);
  lat.centre(b, cb);
  const std::vector<double> face = {-150 * kDegToRad, cb[1]};
  Trajectory t;
  const std::vector<CellId> walk = {a, b};
  ASSERT_TRUE(buildTrajectory(lat, walk, face, cb, {}, {45 * kDegToRad, 10}, &t).ok());
  ASSERT_EQ(t.waypoints.size(), 2u);  // start (= the face point), end
  for (std::size_t i = 1; i < t.points.size(); ++i)
    EXPECT_GT(t.points[i].t_ns, t.points[i - 1].t_ns);
  EXPECT_EQ(t.segment_cell, std::vector<CellId>{b});
}

TEST(Trajectory, AnEndOnTheLastFaceCentreReplacesIt) {
  const Lattice lat = boxLattice({2, 1}, 12);
  const CellId a = lat.id(std::vector<int32_t>{0, 0}), b = lat.id(std::vector<int32_t>{1, 0});
  std::vector<double> ca(2);
  lat.centre(a, ca);
  const std::vector<double> face = {-150 * kDegToRad, ca[1]};
  Trajectory t;
  const std::vector<CellId> walk = {a, b};
  ASSERT_TRUE(buildTrajectory(lat, walk, ca, face, {}, {45 * kDegToRad, 10}, &t).ok());
  ASSERT_EQ(t.waypoints.size(), 2u);  // start, end (= the face point)
  EXPECT_EQ(t.waypoints.back(), face);
  EXPECT_EQ(t.segment_cell, std::vector<CellId>{a});
}

TEST(Trajectory, RefusesWhatItCannotBuild) {
  const Lattice lat = boxLattice({3, 3}, 12);
  const CellId a = lat.id(std::vector<int32_t>{0, 0}), c = lat.id(std::vector<int32_t>{1, 1});
  const CellId b = lat.id(std::vector<int32_t>{0, 1});
  std::vector<double> ca(2), cb(2), cc(2);
  lat.centre(a, ca);
  lat.centre(b, cb);
  lat.centre(c, cc);
  Trajectory t;
  const std::vector<CellId> diagonal = {a, c}, step = {a, b};
  StageResult r = buildTrajectory(lat, diagonal, ca, cc, {}, {1, 10}, &t);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("not face neighbours"), std::string::npos) << r.message;
  const std::vector<int> held = {1};
  r = buildTrajectory(lat, step, ca, cb, held, {1, 10}, &t);
  EXPECT_NE(r.message.find("steps along joint 2, which the trajectory holds"), std::string::npos)
      << r.message;
  r = buildTrajectory(lat, step, cc, cb, {}, {1, 10}, &t);  // start outside the first cell
  EXPECT_NE(r.message.find("outside its first or last cell"), std::string::npos) << r.message;
  r = buildTrajectory(lat, step, ca, cb, {}, {0, 10}, &t);
  EXPECT_NE(r.message.find("positive number of deg per second"), std::string::npos) << r.message;
  r = buildTrajectory(lat, step, ca, cb, {}, {1, -1}, &t);
  EXPECT_NE(r.message.find("sample rate"), std::string::npos) << r.message;
  // 30 deg at 1e-6 rad/s is 5e5 s: at 10 Hz far more points than allowed.
  r = buildTrajectory(lat, step, ca, cb, {}, {1e-6, 10}, &t);
  EXPECT_NE(r.message.find("more than 200000"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace lc::runtime
