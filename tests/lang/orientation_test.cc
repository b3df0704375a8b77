// The orientation built-ins rotation(F), axis(F, i), angle_between(u, v) on a URDF robot (the
// Panda): values against the double forward kinematics, interval enclosures against dense
// sampling, gradients against finite differences, and the shape and unit errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "compile_helpers.h"
#include "lang/kinematics.h"
#include "lang/urdf_model.h"
#include "runtime/eval/tape_eval.h"

namespace lc::lang {
namespace {

using testing::compile;
using testing::firstError;
using testing::joined;

constexpr double kPi = std::numbers::pi;

// Three constraints whose h (lhs - rhs) are: the angle between the tool's z axis and straight
// down (rad), axis(F, 1)[2] (through rotation), and the angle between position(q) and the x axis.
const std::string kSpec =
    "robot panda = \"robots/panda.urdf\"\n"
    "joints 1..7\n"
    "let F = frame(q, 7)\n"
    "task {\n"
    "  angle_between(axis(F, 3), [0, 0, -1]) <= 0deg\n"
    "  axis(rotation(F), 1)[2] <= 0\n"
    "  angle_between(position(q), [1, 0, 0]) <= 0deg\n"
    "}\n";

int marginIndex(const runtime::Tape& tape, int k) {
  return tape.outputIndex("task[" + std::to_string(k + 1) + "]");
}

RobotModel panda() {
  DiagnosticEngine diags;
  SourceFile src("", "");
  RobotModel m;
  EXPECT_TRUE(
      loadUrdfModel(std::string(LC_SOURCE_DIR) + "/specs/robots/panda.urdf", {}, &src, diags, &m));
  return m;
}

double angleBetween(const double u[3], const double v[3]) {
  const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                       u[0] * v[1] - u[1] * v[0]};
  return std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
}

/// The three h values by hand from frameOf / positionOf.
std::array<double, 3> expected(const RobotModel& m, const std::vector<double>& q) {
  const auto f = frameOf(m, q, 7);
  const auto p = positionOf(m, q);
  const double z[3] = {f[2], f[6], f[10]}, down[3] = {0, 0, -1};
  const double pos[3] = {p[0], p[1], p[2]}, x[3] = {1, 0, 0};
  return {angleBetween(z, down), f[4], angleBetween(pos, x)};
}

std::vector<double> randomQ(const RobotModel& m, std::mt19937_64& rng) {
  std::vector<double> q;
  for (const RobotJoint& j : m.joints)
    q.push_back(std::uniform_real_distribution(j.min, j.max)(rng));
  return q;
}

TEST(Orientation, ValuesMatchTheForwardKinematics) {
  const CompileResult r = compile(kSpec);
  ASSERT_TRUE(r.ok()) << joined(r);
  const RobotModel m = panda();
  runtime::ValueEvaluator ev(r.spec.tape);
  std::vector<double> out(r.spec.tape.outputs.size());
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 300; ++trial) {
    const std::vector<double> q = randomQ(m, rng);
    ASSERT_TRUE(ev.eval(q, out).ok);
    const auto e = expected(m, q);
    for (int k = 0; k < 3; ++k) {
      const int idx = marginIndex(r.spec.tape, k);
      ASSERT_GE(idx, 0);
      EXPECT_NEAR(out[static_cast<std::size_t>(idx)], e[k], 1e-12) << k;
    }
  }
  // At q = 0 the Panda's hand points straight down.
  ASSERT_TRUE(ev.eval(std::vector<double>(7, 0.0), out).ok);
  EXPECT_NEAR(out[static_cast<std::size_t>(marginIndex(r.spec.tape, 0))], 0, 1e-12);
}

TEST(Orientation, IntervalEnclosuresContainDenseSamples) {
  const CompileResult r = compile(kSpec);
  ASSERT_TRUE(r.ok()) << joined(r);
  const RobotModel m = panda();
  runtime::IntervalEvaluator iv(r.spec.tape);
  runtime::ValueEvaluator ev(r.spec.tape);
  std::vector<double> out(r.spec.tape.outputs.size());
  std::vector<runtime::Interval> iout(r.spec.tape.outputs.size());
  std::mt19937_64 rng(9);
  for (int box = 0; box < 40; ++box) {
    const std::vector<double> c = randomQ(m, rng);
    const double w = box < 20 ? 0.05 : 0.4;  // small boxes and wide ones
    std::vector<runtime::Interval> x;
    for (double v : c) x.push_back({v - w, v + w});
    iv.eval(x, iout);
    std::vector<runtime::Interval> tight(3);
    for (uint32_t k = 0; k < 3; ++k) {
      const auto idx = static_cast<uint32_t>(marginIndex(r.spec.tape, static_cast<int>(k)));
      tight[k] = iv.enclose(x, idx);
    }
    for (int s = 0; s < 400; ++s) {
      std::vector<double> q;
      for (const auto& xi : x) q.push_back(std::uniform_real_distribution(xi.lo, xi.hi)(rng));
      ev.eval(q, out);
      for (int k = 0; k < 3; ++k) {
        const auto idx = static_cast<std::size_t>(marginIndex(r.spec.tape, k));
        EXPECT_TRUE(iout[idx].contains(out[idx])) << "box " << box << " output " << k;
        EXPECT_TRUE(tight[k].contains(out[idx])) << "box " << box << " output " << k;
      }
    }
    // The angle is in [0, pi]; on a small box its enclosure is not the whole range.
    const auto a = tight[0];
    EXPECT_GE(a.lo, -1e-12);
    EXPECT_LE(a.hi, kPi + 1e-12);
    if (box < 20) {
      EXPECT_LT(a.width(), 1.0) << "box " << box;
    }
  }
}

// angle_between(u, v) <= c and >= c get an equivalent form over u . v (task[k].alt, under an
// or with the constraint as written): it holds at the same points.
TEST(Orientation, AngleConstraintsGetAnEquivalentForm) {
  const CompileResult r = compile(
      "robot panda = \"robots/panda.urdf\"\n"
      "joints 1..7\n"
      "let F = frame(q, 7)\n"
      "task {\n"
      "  angle_between(axis(F, 3), [0, 0, -1]) <= 30deg\n"
      "  not (angle_between(position(q), [1, 0, 0]) < 60deg)\n"
      "}\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  const runtime::Tape& tape = r.spec.tape;
  runtime::ValueEvaluator ev(tape);
  std::vector<double> out(tape.outputs.size());
  const RobotModel m = panda();
  std::mt19937_64 rng(28);
  int holds = 0, fails = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::vector<double> q = randomQ(m, rng);
    ASSERT_TRUE(ev.eval(q, out).ok);
    for (int k = 0; k < 2; ++k) {
      const int alt = tape.outputIndex("task[" + std::to_string(k + 1) + "].alt");
      ASSERT_GE(alt, 0);
      const double written = out[static_cast<std::size_t>(marginIndex(tape, k))];
      if (std::fabs(written) < 1e-9) continue;
      EXPECT_EQ(out[static_cast<std::size_t>(alt)] <= 0, written <= 0) << trial << " " << k;
      (written <= 0 ? holds : fails) += 1;
    }
  }
  EXPECT_GT(holds, 100);
  EXPECT_GT(fails, 100);
}

TEST(Orientation, GradientsMatchFiniteDifferences) {
  const CompileResult r = compile(kSpec);
  ASSERT_TRUE(r.ok()) << joined(r);
  const RobotModel m = panda();
  runtime::GradientEvaluator g(r.spec.tape);
  runtime::ValueEvaluator ev(r.spec.tape);
  std::vector<double> out(r.spec.tape.outputs.size());
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 100; ++trial) {
    const std::vector<double> q = randomQ(m, rng);
    for (uint32_t k = 0; k < 3; ++k) {
      const auto idx = static_cast<uint32_t>(marginIndex(r.spec.tape, static_cast<int>(k)));
      double value = 0;
      std::vector<double> grad(7);
      ASSERT_TRUE(g.eval(q, idx, &value, grad).ok);
      for (int i = 0; i < 7; ++i) {
        const double h = 1e-6;
        std::vector<double> a = q, b = q;
        a[i] += h;
        b[i] -= h;
        ev.eval(a, out);
        const double fa = out[idx];
        ev.eval(b, out);
        const double fb = out[idx];
        EXPECT_NEAR(grad[i], (fa - fb) / (2 * h), 1e-6 * std::max(1.0, std::fabs(grad[i])))
            << "output " << k << " joint " << i;
      }
    }
  }
}

TEST(Orientation, ShapeAndUnitErrors) {
  const std::string h = "robot panda = \"robots/panda.urdf\"\njoints 1..7\n";
  EXPECT_EQ(firstError(compile(h + "task { rotation(position(q))[1, 1] <= 0 }\n")),
            "rotation expects a 4x4 frame, as frame(q, k), got a vector of 3");
  EXPECT_EQ(firstError(compile(h + "task { axis(frame(q, 7), 4)[1] <= 0 }\n")),
            "axis 4 does not exist: the axes are 1 (x), 2 (y) and 3 (z)");
  EXPECT_EQ(firstError(compile(h + "task { axis(position(q), 1)[1] <= 0 }\n")),
            "axis expects a 4x4 frame or a 3x3 rotation, got a vector of 3");
  EXPECT_EQ(firstError(compile(h + "task { angle_between([1, 0], [0, 1]) <= 0deg }\n")),
            "angle_between expects two vectors of 3, got a vector of 2");
  EXPECT_EQ(firstError(compile(h + "task { angle_between([q[1], q[2], q[3]], [0, 0, 1]) <= "
                                   "0deg }\n")),
            "angle_between expects directions (lengths or plain numbers), not angles");
  EXPECT_NE(firstError(compile(h + "task { angle_between(position(q), [1, 0, 0]) <= 5 * 1mm "
                                   "}\n")),
            "");  // an angle compared with a length
  // axis of a 3x3 rotation and angle_between of a length and a plain direction compile.
  EXPECT_TRUE(compile(h + "task { angle_between(axis(rotation(frame(q, 3)), 2), position(q)) "
                          "<= 90deg }\n")
                  .ok());
}

}  // namespace
}  // namespace lc::lang
