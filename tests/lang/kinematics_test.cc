#include "lang/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "runtime/eval/tape_eval.h"

namespace lc::lang {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

RobotModel loadSpecRobot(const std::string& name) {
  DiagnosticEngine diags;
  SourceFile src("", "");
  RobotModel m;
  const bool ok = loadRobotModel(std::string(LC_SOURCE_DIR) + "/specs/robots/" + name + ".yaml",
                                 &src, diags, &m);
  EXPECT_TRUE(ok) << renderAll(diags);
  return m;
}

std::vector<double> degrees(std::initializer_list<double> q) {
  std::vector<double> out;
  for (double v : q) out.push_back(v * kDeg);
  return out;
}

RobotJoint joint(const char* name, double d, double a, double alpha_deg, double offset_deg = 0) {
  RobotJoint j;
  j.name = name;
  j.d = d;
  j.a = a;
  j.alpha = alpha_deg * kDeg;
  j.theta_offset = offset_deg * kDeg;
  j.min = -std::numbers::pi;
  j.max = std::numbers::pi;
  return j;
}

/// The same chain in modified DH (Craig): standard link i is Rz(t_i) Tz(d_i) Tx(a_i) Rx(al_i);
/// regrouped, modified joint i carries (al_{i-1}, a_{i-1}, d_i) and one extra joint at the
/// tip carries (al_n, a_n); Tx and Rx commute, so the last origin is the same point.
RobotModel toModified(const RobotModel& std_dh) {
  RobotModel m = std_dh;
  m.convention = DhConvention::kModified;
  m.joints.clear();
  double prev_a = 0, prev_alpha = 0;
  for (const RobotJoint& j : std_dh.joints) {
    RobotJoint k = j;
    k.a = prev_a;
    k.alpha = prev_alpha;
    m.joints.push_back(k);
    prev_a = j.a;
    prev_alpha = j.alpha;
  }
  RobotJoint tip = joint("tip", 0, 0, 0);
  tip.a = prev_a;
  tip.alpha = prev_alpha;
  m.joints.push_back(tip);
  return m;
}

TEST(Kinematics, PaperStartPosition) {
  // Ralph & Pai (1999) section 5: the start q = (-171, -171, 27, 153, -27) deg, flange at 0.
  const RobotModel puma = loadSpecRobot("puma560");
  const auto p = positionOf(puma, degrees({-171, -171, 27, 153, -27, 0}));
  EXPECT_NEAR(p[0], 101.6, 0.05);
  EXPECT_NEAR(p[1], 155.7, 0.05);
  EXPECT_NEAR(p[2], 216.0, 0.05);
}

TEST(Kinematics, PaperMirroredStartPosition) {
  const RobotModel puma = loadSpecRobot("puma560");
  const auto p = positionOf(puma, degrees({171, -171, 27, 153, -27, 0}));
  EXPECT_NEAR(p[0], 144.7, 0.05);
  EXPECT_NEAR(p[1], 116.7, 0.05);
  EXPECT_NEAR(p[2], 216.0, 0.05);
}

// Independently published values, modified DH: the Franka Emika Panda as modelled in Peter
// Corke's Robotics Toolbox for Python (roboticstoolbox/models/DH/Panda.py, parameters from
// https://frankaemika.github.io/docs/control_parameters.html), whose test suite states
// fkine([1, 2, 3, 4, 5, 6, 7]) to 4 decimals (tests/test_DHRobot.py, test_fkine_panda).
// The model's tool transform transl(0, 0, 0.103) * trotz(-pi/4) is joint 8 here: in modified
// DH with alpha = a = 0 a joint is Rz(theta) Tz(d), so q8 = 0 with offset -45 deg and d = 103.
TEST(Kinematics, FrankaPandaMatchesRoboticsToolbox) {
  RobotModel panda;
  panda.convention = DhConvention::kModified;
  panda.joints = {joint("j1", 333, 0, 0),   joint("j2", 0, 0, -90),       joint("j3", 316, 0, 90),
                  joint("j4", 0, 82.5, 90), joint("j5", 384, -82.5, -90), joint("j6", 0, 0, 90),
                  joint("j7", 107, 88, 90), joint("tool", 103, 0, 0, -45)};
  const std::vector<double> q = {1, 2, 3, 4, 5, 6, 7, 0};
  const double expected[3][4] = {{-0.8583, 0.1178, 0.4994, 137.2},
                                 {0.1980, 0.9739, 0.1106, 324.6},
                                 {-0.4734, 0.1938, -0.8593, 443.6}};
  const auto t = frameOf(panda, q, 8);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(t[i * 4 + j], expected[i][j], 5e-5) << i << j;
    EXPECT_NEAR(t[i * 4 + 3], expected[i][3], 0.05) << i;  // 4 decimals of a metre
  }
  const auto p = positionOf(panda, q);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], t[i * 4 + 3], 1e-9);
}

// Independently published values, standard DH: Corke's Puma 560 (mdl_puma560: a2 = 0.4318,
// a3 = 0.0203, d3 = 0.15005, d4 = 0.4318 m) is at (0.4521, -0.15005, 0.4318) m for q = 0
// (Corke, "Robotics, Vision and Control", fkine(qz)), and at (0.4115, 0.15005, 0.4318) m with
// every joint at pi (stated in mr_calibration's tests, test_dh_forward_kinematics).
TEST(Kinematics, CorkePumaMatchesPublishedPoses) {
  RobotModel puma;
  puma.joints = {joint("j1", 0, 0, 90),          joint("j2", 0, 431.8, 0),
                 joint("j3", 150.05, 20.3, -90), joint("j4", 431.8, 0, 90),
                 joint("j5", 0, 0, -90),         joint("j6", 0, 0, 0)};
  const auto p0 = positionOf(puma, std::vector<double>(6, 0.0));
  EXPECT_NEAR(p0[0], 452.1, 1e-9);
  EXPECT_NEAR(p0[1], -150.05, 1e-9);
  EXPECT_NEAR(p0[2], 431.8, 1e-9);
  const auto pi = positionOf(puma, std::vector<double>(6, std::numbers::pi));
  EXPECT_NEAR(pi[0], 411.5, 1e-9);
  EXPECT_NEAR(pi[1], 150.05, 1e-9);
  EXPECT_NEAR(pi[2], 431.8, 1e-9);
}

TEST(Kinematics, PlanarArmsByHand) {
  const RobotModel arm = loadSpecRobot("planar3r");
  const double q1 = 0.3, q2 = -1.1, q3 = 2.0;
  const auto p = positionOf(arm, std::vector<double>{q1, q2, q3});
  EXPECT_NEAR(p[0], 1000 * std::cos(q1) + 800 * std::cos(q1 + q2) + 600 * std::cos(q1 + q2 + q3),
              1e-9);
  EXPECT_NEAR(p[1], 1000 * std::sin(q1) + 800 * std::sin(q1 + q2) + 600 * std::sin(q1 + q2 + q3),
              1e-9);
  EXPECT_EQ(p[2], 0);
  const auto p2 = positionOf(loadSpecRobot("planar2r"), std::vector<double>{0, 0});
  EXPECT_EQ(p2[0], 1800);
  EXPECT_EQ(p2[1], 0);
}

TEST(Kinematics, StandardAndModifiedDescriptionsAgree) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
  for (const char* name : {"puma560", "planar3r"}) {
    const RobotModel std_dh = loadSpecRobot(name);
    const RobotModel mod_dh = toModified(std_dh);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> q(std_dh.joints.size());
      for (double& v : q) v = u(rng);
      std::vector<double> q_mod = q;
      q_mod.push_back(u(rng));  // the tip joint turns about its own origin: no effect
      const auto a = positionOf(std_dh, q);
      const auto b = positionOf(mod_dh, q_mod);
      const auto fa = frameOf(std_dh, q, static_cast<int>(q.size()));
      const auto fb = frameOf(mod_dh, q_mod, static_cast<int>(q_mod.size()));
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(a[i], b[i], 1e-9) << name;
        EXPECT_NEAR(fa[i * 4 + 3], a[i], 1e-9) << name;
        EXPECT_NEAR(fb[i * 4 + 3], a[i], 1e-9) << name;
      }
    }
  }
}

TEST(Kinematics, FramesAreRigidAndStartAtTheBase) {
  const RobotModel puma = loadSpecRobot("puma560");
  const auto q = degrees({10, -20, 30, -40, 50, -60});
  const auto base = frameOf(puma, q, 0);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(base[i], (i % 5 == 0) ? 1.0 : 0.0);
  for (int k = 1; k <= 6; ++k) {
    const auto t = frameOf(puma, q, k);
    for (int r = 0; r < 3; ++r) {
      for (int s = 0; s < 3; ++s) {
        double dot = 0;
        for (int c = 0; c < 3; ++c) dot += t[r * 4 + c] * t[s * 4 + c];
        EXPECT_NEAR(dot, r == s ? 1 : 0, 1e-12);
      }
    }
    EXPECT_EQ(t[12], 0);
    EXPECT_EQ(t[15], 1);
  }
  // Frame 1 of the Puma is Rz(q1) Tz(660.4) Rx(90 deg).
  const auto f1 = frameOf(puma, q, 1);
  EXPECT_NEAR(f1[3], 0, 1e-12);
  EXPECT_NEAR(f1[11], 660.4, 1e-12);
  EXPECT_NEAR(f1[2], std::sin(q[0]), 1e-15);  // row 0, col 2: sin(theta) sin(alpha)
}

TEST(Kinematics, OffsetsAddToTheJointAngle) {
  RobotModel a, b;
  a.joints = {joint("j1", 10, 100, 30, 25), joint("j2", 0, 50, 0, -10)};
  b.joints = {joint("j1", 10, 100, 30), joint("j2", 0, 50, 0)};
  const auto pa = positionOf(a, degrees({5, 15}));
  const auto pb = positionOf(b, degrees({30, 5}));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(pa[i], pb[i], 1e-12);
}

TEST(Kinematics, BadArgumentsAreInvariantViolations) {
  const RobotModel arm = loadSpecRobot("planar2r");
  EXPECT_THROW(positionOf(arm, std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(frameOf(arm, std::vector<double>{1.0, 2.0}, 3), std::invalid_argument);
  EXPECT_THROW(frameOf(arm, std::vector<double>{1.0, 2.0}, -1), std::invalid_argument);
}

/// Puma position and every frame lowered into one tape; joint 6 fixed at a constant 0 as the
/// compiler does for joints outside the task.
struct LoweredPuma {
  RobotModel robot = loadSpecRobot("puma560");
  Dag dag;
  runtime::Tape tape;
  LoweredPuma() {
    std::vector<NodeId> q;
    for (uint32_t i = 0; i < 5; ++i) q.push_back(dag.variable(i));
    q.push_back(dag.constant(0));
    std::vector<NodeId> outputs;
    std::vector<std::string> names;
    const auto p = lowerPosition(dag, robot, q);
    outputs.assign(p.begin(), p.end());
    for (int k = 0; k <= 6; ++k) {
      const auto f = lowerFrame(dag, robot, q, k);
      outputs.insert(outputs.end(), f.begin(), f.end());
    }
    for (std::size_t i = 0; i < outputs.size(); ++i) names.push_back("o" + std::to_string(i));
    const std::vector<std::string> vars = {"q[1]", "q[2]", "q[3]", "q[4]", "q[5]"};
    tape = dag.emit(outputs, names, 5, vars);
  }
};

TEST(Kinematics, LoweredFkEqualsDoubleFkAtRandomPoints) {
  LoweredPuma lp;
  runtime::ValueEvaluator eval(lp.tape);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-4, 4);
  std::vector<double> out(lp.tape.outputs.size());
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<double> q(6, 0.0);
    for (int i = 0; i < 5; ++i) q[i] = u(rng);
    ASSERT_TRUE(eval.eval(std::span<const double>(q.data(), 5), out).ok);
    const auto p = positionOf(lp.robot, q);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(out[i], p[i], 1e-9);
    for (int k = 0; k <= 6; ++k) {
      const auto f = frameOf(lp.robot, q, k);
      for (int e = 0; e < 16; ++e) EXPECT_NEAR(out[3 + k * 16 + e], f[e], 1e-9) << k << " " << e;
    }
  }
}

TEST(Kinematics, LoweredPositionIsSmall) {
  // The Puma position with the flange fixed: 5 sin/cos pairs, rotations about x at 0 and
  // +-90 deg free, and no operation on the fixed joint: 27 add/sub/mul/neg when written. The
  // count is pinned so that a change that loses the constant folding shows up here.
  RobotModel robot = loadSpecRobot("puma560");
  Dag dag;
  std::vector<NodeId> q;
  for (uint32_t i = 0; i < 5; ++i) q.push_back(dag.variable(i));
  q.push_back(dag.constant(0));
  const auto p = lowerPosition(dag, robot, q);
  const std::vector<std::string> names = {"x", "y", "z"};
  const std::vector<std::string> vars = {"q[1]", "q[2]", "q[3]", "q[4]", "q[5]"};
  const runtime::Tape tape = dag.emit(p, names, 5, vars);
  int trig = 0, arith = 0;
  for (const auto& ins : tape.code) {
    if (ins.op == runtime::Op::kSin || ins.op == runtime::Op::kCos) ++trig;
    if (ins.op == runtime::Op::kMul || ins.op == runtime::Op::kAdd || ins.op == runtime::Op::kSub ||
        ins.op == runtime::Op::kNeg) {
      ++arith;
    }
  }
  EXPECT_EQ(trig, 10);
  EXPECT_LE(arith, 27) << "instructions: " << tape.code.size();
}

}  // namespace
}  // namespace lc::lang
