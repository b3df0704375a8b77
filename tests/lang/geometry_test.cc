// The link geometry built-ins segment_distance(a, b, p) and segments_distance(a, b, c, d) on
// the Puma 560's links: values against a brute-force minimum over the segments' parameters
// (a dense grid, which the value may never exceed, and a nested ternary search of the convex
// squared distance), including degenerate (a == b) and parallel segments; interval and affine
// enclosures against dense sampling; gradients against finite differences; the shape and unit
// errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "compile_helpers.h"
#include "lang/kinematics.h"
#include "lang/robot_model.h"
#include "runtime/eval/affine_eval.h"
#include "runtime/eval/tape_eval.h"

namespace lc::lang {
namespace {

using testing::compile;
using testing::firstError;
using testing::joined;
using P3 = std::array<double, 3>;

// E: the elbow (origin of frame 2), E3: origin of frame 3, the same point (the Puma's joint 3
// has d = a = 0), W: the wrist centre (frame 4), T: position(q). Every constraint is
// `distance <= 0`, so its tape output h is the distance.
const std::string kSpec =
    "robot puma = \"robots/puma560.yaml\"\n"
    "joints 1..5\n"
    "param p0 = [300, -200, 900]\n"
    "param c0 = [400, 100, 0]\n"
    "param c1 = [400, 100, 2000]\n"
    "param off = [30, -20, 50]\n"
    "def origin(F) = [x_of(F), y_of(F), z_of(F)]\n"
    "let E = origin(frame(q, 2))\n"
    "let E3 = origin(frame(q, 3))\n"
    "let W = origin(frame(q, 4))\n"
    "let T = position(q)\n"
    "task {\n"
    "  segment_distance(E, W, p0) <= 0\n"
    "  segment_distance(E, E3, T) <= 0\n"  // degenerate segment
    "  segments_distance(E, W, c0, c1) <= 0\n"
    "  segments_distance(E, W, T, p0) <= 0\n"
    "  segments_distance(E, W, E + off, W + off) <= 0\n"  // parallel, side by side
    "  segments_distance(E, W, E + 0.7 * (W - E) + off, W + 0.7 * (W - E) + off) <= 0\n"
    "  segments_distance(E, E3, p0, p0) <= 0\n"  // two points
    "  segments_distance(T, p0, E, E3) <= 0\n"   // second segment a point
    "  segments_distance(E, W, W, T) <= 0\n"     // links that touch: 0
    "}\n";
constexpr int kOutputs = 9;

RobotModel puma() {
  DiagnosticEngine diags;
  SourceFile src("", "");
  RobotModel m;
  EXPECT_TRUE(
      loadRobotModel(std::string(LC_SOURCE_DIR) + "/specs/robots/puma560.yaml", &src, diags, &m));
  return m;
}

P3 sub(P3 a, P3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
P3 add(P3 a, P3 b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
P3 scale(double k, P3 a) { return {k * a[0], k * a[1], k * a[2]}; }
P3 lerp(P3 a, P3 b, double s) { return add(a, scale(s, sub(b, a))); }
double dist(P3 a, P3 b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

/// argmin over [0, 1] of a convex function, by ternary search.
template <class F>
double ternaryMin(F f) {
  double lo = 0, hi = 1;
  for (int i = 0; i < 60; ++i) {  // (2/3)^60 < 3e-11
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (f(m1) <= f(m2))
      hi = m2;
    else
      lo = m1;
  }
  return f((lo + hi) / 2);
}

/// The distance between segments a-b and c-d by brute force: the nested ternary search of the
/// convex |P(s) - Q(t)| (min over t of a convex function of (s, t) is convex in s), and the
/// smallest value on a 61 x 61 grid, which the built-in may never exceed.
struct Brute {
  double min = 0;
  double grid_min = 0;
};
Brute bruteSegments(P3 a, P3 b, P3 c, P3 d) {
  Brute r;
  r.min = ternaryMin([&](double s) {
    return ternaryMin([&](double t) { return dist(lerp(a, b, s), lerp(c, d, t)); });
  });
  r.grid_min = INFINITY;
  for (int i = 0; i <= 60; ++i) {
    for (int j = 0; j <= 60; ++j) {
      r.grid_min = std::min(r.grid_min, dist(lerp(a, b, i / 60.0), lerp(c, d, j / 60.0)));
    }
  }
  r.min = std::min(r.min, r.grid_min);
  return r;
}

struct Points {
  P3 E, E3, W, T;
};
Points pointsAt(const RobotModel& m, const std::vector<double>& q5) {
  std::vector<double> q = q5;
  q.push_back(0);  // joint 6, not a task joint
  auto origin = [&](int k) {
    const auto f = frameOf(m, q, k);
    return P3{f[3], f[7], f[11]};
  };
  const auto t = positionOf(m, q);
  return {origin(2), origin(3), origin(4), {t[0], t[1], t[2]}};
}

/// The nine outputs' brute-force values.
std::array<Brute, kOutputs> expected(const Points& p, P3 p0, P3 c0, P3 c1, P3 off) {
  const P3 step = scale(0.7, sub(p.W, p.E));
  return {bruteSegments(p.E, p.W, p0, p0),
          bruteSegments(p.E, p.E3, p.T, p.T),
          bruteSegments(p.E, p.W, c0, c1),
          bruteSegments(p.E, p.W, p.T, p0),
          bruteSegments(p.E, p.W, add(p.E, off), add(p.W, off)),
          bruteSegments(p.E, p.W, add(add(p.E, step), off), add(add(p.W, step), off)),
          bruteSegments(p.E, p.E3, p0, p0),
          bruteSegments(p.T, p0, p.E, p.E3),
          bruteSegments(p.E, p.W, p.W, p.T)};
}

std::vector<double> randomQ(const RobotModel& m, std::mt19937_64& rng) {
  std::vector<double> q;
  for (int k = 0; k < 5; ++k) {
    const RobotJoint& j = m.joints[static_cast<std::size_t>(k)];
    q.push_back(std::uniform_real_distribution(j.min, j.max)(rng));
  }
  return q;
}

std::string vec(P3 v) {
  return "[" + std::to_string(v[0]) + "," + std::to_string(v[1]) + "," + std::to_string(v[2]) + "]";
}

uint32_t output(const CompileResult& r, int k) {
  const int idx = r.spec.tape.outputIndex("task[" + std::to_string(k + 1) + "]");
  EXPECT_GE(idx, 0);
  return static_cast<uint32_t>(idx);
}

TEST(Geometry, ValuesMatchABruteForceMinimum) {
  const RobotModel m = puma();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(-900, 900);
  for (int round = 0; round < 4; ++round) {
    const P3 p0{coord(rng), coord(rng), coord(rng) + 700}, c0{coord(rng), coord(rng), 0};
    const P3 c1{c0[0] + coord(rng) / 9, c0[1], 2000};  // a nearly vertical pillar
    const P3 off = round == 3 ? P3{0, 0, 0} : P3{coord(rng) / 10, coord(rng) / 10, coord(rng) / 10};
    const CompileResult r =
        compile(kSpec, {"p0=" + vec(p0), "c0=" + vec(c0), "c1=" + vec(c1), "off=" + vec(off)});
    ASSERT_TRUE(r.ok()) << joined(r);
    runtime::ValueEvaluator ev(r.spec.tape);
    std::vector<double> out(r.spec.tape.outputs.size());
    for (int trial = 0; trial < 25; ++trial) {
      const std::vector<double> q = randomQ(m, rng);
      ASSERT_TRUE(ev.eval(q, out).ok);
      const auto want = expected(pointsAt(m, q), p0, c0, c1, off);
      for (int k = 0; k < kOutputs; ++k) {
        const double got = out[output(r, k)];
        EXPECT_NEAR(got, want[static_cast<std::size_t>(k)].min, 1e-6)
            << "round " << round << " output " << k;
        // Never above a sampled pair's distance (up to rounding: the tape's kinematics round
        // differently from frameOf's).
        EXPECT_LE(got, want[static_cast<std::size_t>(k)].grid_min + 1e-9 * std::max(1.0, got))
            << "output " << k;
      }
      EXPECT_NEAR(out[output(r, 8)], 0, 1e-9);  // the forearm and the wrist link share W
    }
  }
}

TEST(Geometry, ConstantSegmentsFoldToTheirDistance) {
  // Crossing at right angles 5 apart (interior closest points), parallel and overlapping,
  // collinear and apart, and a point on the segment.
  const std::string h = "robot puma = \"robots/puma560.yaml\"\njoints 1..5\n";
  const std::vector<std::pair<std::string, double>> cases = {
      {"segments_distance([-1, 0, 0], [1, 0, 0], [0, -1, 5], [0, 1, 5])", 5},
      {"segments_distance([0, 0, 0], [10, 0, 0], [3, 4, 0], [20, 4, 0])", 4},
      {"segments_distance([0, 0, 0], [10, 0, 0], [13, 0, 0], [20, 0, 0])", 3},
      {"segment_distance([0, 0, 0], [10, 0, 0], [4, 0, 0])", 0},
      {"segment_distance([0, 0, 0], [0, 0, 0], [3, 4, 0])", 5},
      {"segment_distance([0, 0, 0], [10, 0, 0], [-3, 4, 0])", 5},
  };
  for (const auto& [expr, want] : cases) {
    // d is a constant; read it back through two q-dependent constraints, h1 - h2 = -d.
    const CompileResult r =
        compile(h + "param d = " + expr +
                "\ntask {\n  x_of(position(q)) <= d\n  x_of(position(q)) <= 0\n}\n");
    ASSERT_TRUE(r.ok()) << expr << "\n" << joined(r);
    const std::vector<double> q0(5, 0.0);
    EXPECT_NEAR(testing::evalOutput(r, "task[2]", q0) - testing::evalOutput(r, "task[1]", q0), want,
                1e-9)
        << expr;
  }
}

TEST(Geometry, EnclosuresContainDenseSamples) {
  const CompileResult r = compile(kSpec);
  ASSERT_TRUE(r.ok()) << joined(r);
  const RobotModel m = puma();
  runtime::IntervalEvaluator iv(r.spec.tape);
  runtime::AffineEvaluator af(r.spec.tape);
  runtime::ValueEvaluator ev(r.spec.tape);
  std::vector<double> out(r.spec.tape.outputs.size());
  std::vector<runtime::Interval> iout(out.size()), aout(out.size());
  std::mt19937_64 rng(5);
  std::vector<double> small_widths;  // the forearm-pillar enclosure's width on the small boxes
  for (int box = 0; box < 40; ++box) {
    const std::vector<double> c = randomQ(m, rng);
    const double w = box < 20 ? 0.02 : 0.3;  // small boxes and wide ones (rad)
    std::vector<runtime::Interval> x;
    for (double v : c) x.push_back({v - w, v + w});
    ASSERT_TRUE(iv.eval(x, iout));
    ASSERT_TRUE(af.eval(x, aout));
    std::array<runtime::Interval, kOutputs> tight;
    for (int k = 0; k < kOutputs; ++k)
      tight[static_cast<std::size_t>(k)] = iv.enclose(x, output(r, k));
    for (int s = 0; s < 300; ++s) {
      std::vector<double> q;
      for (const auto& xi : x) q.push_back(std::uniform_real_distribution(xi.lo, xi.hi)(rng));
      ev.eval(q, out);
      for (int k = 0; k < kOutputs; ++k) {
        const uint32_t idx = output(r, k);
        EXPECT_TRUE(iout[idx].contains(out[idx])) << "box " << box << " output " << k;
        EXPECT_TRUE(aout[idx].contains(out[idx])) << "box " << box << " output " << k;
        EXPECT_TRUE(tight[static_cast<std::size_t>(k)].contains(out[idx]))
            << "box " << box << " output " << k;
      }
    }
    if (box < 20) small_widths.push_back(tight[2].hi - tight[2].lo);
  }
  // Tightness, a regression guard: the enclosure is that of the expression (the dependency
  // effect makes it 1.2 to 46 times the sampled range on these boxes, median 58 mm, where the
  // forearm moves about 10 mm), not a hand-made one; it must stay useful for splitting.
  std::nth_element(small_widths.begin(), small_widths.begin() + 10, small_widths.end());
  EXPECT_LT(small_widths[10], 100.0);
}

TEST(Geometry, GradientsMatchFiniteDifferences) {
  const CompileResult r = compile(kSpec);
  ASSERT_TRUE(r.ok()) << joined(r);
  const RobotModel m = puma();
  runtime::GradientEvaluator g(r.spec.tape);
  runtime::ValueEvaluator ev(r.spec.tape);
  std::vector<double> out(r.spec.tape.outputs.size());
  std::mt19937_64 rng(8);
  auto at = [&](std::vector<double> q, uint32_t idx) {
    ev.eval(q, out);
    return out[idx];
  };
  int compared = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const std::vector<double> q = randomQ(m, rng);
    for (int k = 0; k < kOutputs - 1; ++k) {  // the last is 0 everywhere: a kink
      const uint32_t idx = output(r, k);
      double value = 0;
      std::vector<double> grad(5);
      ASSERT_TRUE(g.eval(q, idx, &value, grad).ok);
      if (value < 1.0) continue;  // sqrt at 0
      for (std::size_t i = 0; i < 5; ++i) {
        auto fd = [&](double h) {
          std::vector<double> a = q, b = q;
          a[i] += h;
          b[i] -= h;
          return (at(a, idx) - at(b, idx)) / (2 * h);
        };
        const double d1 = fd(1e-6), d2 = fd(2e-6);
        if (std::fabs(d1 - d2) > 1e-4 * std::max(1.0, std::fabs(d1))) continue;  // a kink near
        EXPECT_NEAR(grad[i], d1, 1e-5 * std::max(1.0, std::fabs(grad[i])))
            << "output " << k << " joint " << i;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 2000);
}

// A plain number among a point's coordinates is mm, as in norm(p - c) and p - c: one rule for
// every place lengths meet numbers, so a point may move with the joints or with time.
TEST(Geometry, PlainNumbersInPointsAreMillimetresAsInNorm) {
  const std::string h = "robot puma = \"robots/puma560.yaml\"\njoints 1..5\n";
  const CompileResult r = compile(h +
                                  "task {\n"
                                  "  segment_distance(position(q), position(q), "
                                  "[1000 * cos(q[2]), 800, 0]) <= 0\n"
                                  "  norm(position(q) - [1000 * cos(q[2]), 800, 0]) <= 0\n"
                                  "}\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  const runtime::Formula& task = r.spec.task;
  ASSERT_EQ(task.nodes.size(), 3u);
  const uint32_t seg = task.nodes[task.nodes[task.root].children[0]].output;
  const uint32_t nrm = task.nodes[task.nodes[task.root].children[1]].output;
  runtime::ValueEvaluator ev(r.spec.tape);
  std::vector<double> out(r.spec.tape.outputs.size());
  for (const std::vector<double>& q :
       {std::vector<double>{0, -90, 0, 0, 0}, std::vector<double>{20, -45, 30, 10, -5}}) {
    ev.eval(testing::radians(q), out);
    const double a = out[seg], b = out[nrm];
    EXPECT_GT(a, 100);
    EXPECT_NEAR(a, b, 1e-9 * b);
  }
  const CompileResult moving = compile(
      h + "task { segment_distance(position(q), [0, 0, 0], [-1800 + 3600 * t, 800, 0]) >= 100 }\n");
  EXPECT_TRUE(moving.ok()) << joined(moving);
}

TEST(Geometry, ShapeAndUnitErrors) {
  const std::string h = "robot puma = \"robots/puma560.yaml\"\njoints 1..5\n";
  EXPECT_EQ(
      firstError(compile(h + "task { segment_distance([0, 0], position(q), [0, 0, 0]) >= 1 }\n")),
      "segment_distance expects points, vectors of 3 lengths (mm), got a vector of 2");
  EXPECT_EQ(firstError(compile(h + "task { segments_distance(frame(q, 2), position(q), [0, 0, 0], "
                                   "[0, 0, 1]) >= 1 }\n")),
            "segments_distance expects points, vectors of 3 lengths (mm), got a 4x4 matrix; a "
            "frame's origin is [x_of(F), y_of(F), z_of(F)]");
  EXPECT_EQ(firstError(compile(h + "task { segment_distance([q[1], q[2], q[3]], position(q), "
                                   "[0, 0, 0]) >= 1 }\n")),
            "segment_distance expects points in mm, but element 1 is an angle; a point is 3 "
            "lengths, such as the origin [x_of(F), y_of(F), z_of(F)] of a frame F, or numbers in "
            "mm, such as [-1800 + 3600 * t, 800, 0] for one moving in time");
  EXPECT_NE(firstError(compile(h + "task { segment_distance(position(q), [0, 0, 0], [1, 0, 0]) "
                                   ">= 10deg }\n")),
            "");  // a length compared with an angle
}

}  // namespace
}  // namespace lc::lang
