// URDF robots (lang/urdf_model.h): loading, the shipped robots against an independent forward
// kinematics (orocos KDL, built here straight from liburdfdom's parse, not from our model) and
// against published values, the Puma's URDF against its YAML, and bad inputs.
#include "lang/urdf_model.h"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdio>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/frames.hpp>
#include <numbers>
#include <random>

#include "ir/compiled_spec.h"
#include "lang/kinematics.h"
#include "lang/robot_model.h"

namespace lc::lang {
namespace {

const std::string kRobots = std::string(LC_SOURCE_DIR) + "/specs/robots/";

RobotModel loadUrdf(const std::string& file, UrdfChainOptions options = {}) {
  DiagnosticEngine diags;
  SourceFile src("", "");
  RobotModel m;
  EXPECT_TRUE(loadUrdfModel(kRobots + file, options, &src, diags, &m)) << renderAll(diags);
  return m;
}

RobotModel loadYaml(const std::string& file) {
  DiagnosticEngine diags;
  SourceFile src("", "");
  RobotModel m;
  EXPECT_TRUE(loadRobotModel(kRobots + file, &src, diags, &m)) << renderAll(diags);
  return m;
}

/// A KDL chain from liburdfdom's model of `file`, base to tip, as kdl_parser builds it: one
/// segment per joint, its frame the joint origin, a revolute joint about origin.M * axis.
/// Lengths in mm. `moving_segment[k]` is the segment count after the k-th revolute joint.
KDL::Chain kdlChain(const std::string& file, const std::string& base, const std::string& tip,
                    std::vector<unsigned>* moving_segment) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(kRobots + file);
  EXPECT_TRUE(model);
  std::vector<urdf::JointConstSharedPtr> joints;
  for (std::string at = tip; at != base;) {
    const auto link = model->getLink(at);
    joints.push_back(link->parent_joint);
    at = link->parent_joint->parent_link_name;
  }
  KDL::Chain chain;
  for (auto it = joints.rbegin(); it != joints.rend(); ++it) {
    const urdf::Joint& j = **it;
    const urdf::Pose& p = j.parent_to_joint_origin_transform;
    double x, y, z, w;
    p.rotation.getQuaternion(x, y, z, w);
    const KDL::Frame origin(KDL::Rotation::Quaternion(x, y, z, w),
                            KDL::Vector(p.position.x, p.position.y, p.position.z) * 1000.0);
    if (j.type == urdf::Joint::REVOLUTE) {
      const KDL::Vector axis = origin.M * KDL::Vector(j.axis.x, j.axis.y, j.axis.z);
      chain.addSegment(KDL::Segment(
          j.child_link_name, KDL::Joint(j.name, origin.p, axis, KDL::Joint::RotAxis), origin));
      moving_segment->push_back(chain.getNrOfSegments());
    } else {
      chain.addSegment(KDL::Segment(j.child_link_name, KDL::Joint(KDL::Joint::None), origin));
    }
  }
  return chain;
}

/// The UR5's DH table as KDL segments (KDL::Frame::DH is Rz(theta) Tz(d) Tx(a) Rx(alpha)).
KDL::Chain kdlDhChain(const RobotModel& m) {
  KDL::Chain chain;
  for (const RobotJoint& j : m.joints) {
    chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(j.a, j.alpha, j.d, 0)));
  }
  return chain;
}

std::vector<double> randomInLimits(const RobotModel& m, std::mt19937_64& rng) {
  std::vector<double> q;
  for (const RobotJoint& j : m.joints)
    q.push_back(std::uniform_real_distribution(j.min, j.max)(rng));
  return q;
}

/// |a - b| <= 1e-9 relative to the robot's size (positions) or to 1 (rotation entries).
void expectFrameNear(const std::array<double, 16>& f, const KDL::Frame& k, double reach) {
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(f[r * 4 + 3], k.p(r), 1e-9 * reach) << "row " << r;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[r * 4 + c], k.M(r, c), 1e-9) << r << c;
  }
}

void compareWithKdl(const RobotModel& m, KDL::Chain chain, const std::vector<unsigned>& segment,
                    double reach) {
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::mt19937_64 rng(2026);
  for (int trial = 0; trial < 1000; ++trial) {
    const std::vector<double> q = randomInLimits(m, rng);
    KDL::JntArray jq(static_cast<unsigned>(q.size()));
    for (std::size_t i = 0; i < q.size(); ++i) jq(static_cast<unsigned>(i)) = q[i];
    for (std::size_t k = 1; k <= q.size(); ++k) {
      KDL::Frame out;
      const bool tip = k == q.size();
      ASSERT_GE(fk.JntToCart(jq, out, tip ? -1 : static_cast<int>(segment[k - 1])), 0);
      expectFrameNear(frameOf(m, q, static_cast<int>(k)), out, reach);
      if (tip) {
        const auto p = positionOf(m, q);
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(p[r], out.p(r), 1e-9 * reach);
      }
    }
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(UrdfModel, LoadsThePanda) {
  const RobotModel m = loadUrdf("panda.urdf");
  EXPECT_EQ(m.name, "panda");
  EXPECT_EQ(m.convention, DhConvention::kUrdf);
  EXPECT_EQ(m.base_link, "panda_link0");
  EXPECT_EQ(m.tip_link, "panda_hand_tcp");
  ASSERT_EQ(m.joints.size(), 7u);
  EXPECT_EQ(m.joints[0].name, "panda_joint1");
  EXPECT_EQ(m.joints[6].name, "panda_joint7");
  EXPECT_DOUBLE_EQ(m.joints[3].min, -3.0718);
  EXPECT_DOUBLE_EQ(m.joints[3].max, -0.0698);
  EXPECT_DOUBLE_EQ(m.joints[2].origin.t[1], -316.0);  // metres to mm
  // The fixed flange, hand and TCP joints fold into the tip: 107 + 103.4 mm along z.
  EXPECT_NEAR(m.tip.t[2], 210.4, 1e-12);
  // rpy in quarter turns gives exact zeros and ones.
  for (double v : m.joints[1].origin.r) EXPECT_TRUE(v == 0 || v == 1 || v == -1) << v;
}

TEST(UrdfModel, EveryShippedUrdfMatchesKdl) {
  {
    const RobotModel m = loadUrdf("panda.urdf");
    std::vector<unsigned> seg;
    KDL::Chain c = kdlChain("panda.urdf", "panda_link0", "panda_hand_tcp", &seg);
    compareWithKdl(m, c, seg, 1200);
  }
  {
    const RobotModel m = loadUrdf("puma560.urdf");
    std::vector<unsigned> seg;
    KDL::Chain c = kdlChain("puma560.urdf", "base", "flange", &seg);
    compareWithKdl(m, c, seg, 1800);
  }
}

TEST(UrdfModel, Ur5DhTableMatchesKdl) {
  const RobotModel m = loadYaml("ur5.yaml");
  std::vector<unsigned> seg = {1, 2, 3, 4, 5, 6};
  compareWithKdl(m, kdlDhChain(m), seg, 1000);
}

// Published values. Panda: Corke's Robotics Toolbox for Python states fkine([1, ..., 7]) of its
// Panda model (Franka's DH table, tool transl(0, 0, 0.103) trotz(-pi/4)) to 4 decimals
// (tests/test_DHRobot.py, test_fkine_panda); our URDF's flange (panda_link8) with that tool.
TEST(UrdfModel, PandaMatchesRoboticsToolbox) {
  UrdfChainOptions o;
  o.tip = "panda_link8";
  const RobotModel m = loadUrdf("panda.urdf", o);
  const std::vector<double> q = {1, 2, 3, 4, 5, 6, 7};
  const auto f = frameOf(m, q, 7);
  const double c = std::cos(-std::numbers::pi / 4), s = std::sin(-std::numbers::pi / 4);
  const double tool[3][4] = {{c, -s, 0, 0}, {s, c, 0, 0}, {0, 0, 1, 103}};
  const double expected[3][4] = {{-0.8583, 0.1178, 0.4994, 137.2},
                                 {0.1980, 0.9739, 0.1106, 324.6},
                                 {-0.4734, 0.1938, -0.8593, 443.6}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      double v = j == 3 ? f[i * 4 + 3] : 0;
      for (int k = 0; k < 3; ++k) v += f[i * 4 + k] * tool[k][j];
      EXPECT_NEAR(v, expected[i][j], j == 3 ? 0.05 : 5e-5) << i << j;
    }
  }
}

// Franka's documentation: at q = 0 the flange is at d1 + d3 + d5 - d_F... along z and a6 along
// x: (88, 0, 333 + 316 + 384 - 107) mm, pointing down (z axis (0, 0, -1)).
TEST(UrdfModel, PandaZeroPoseFromTheDhTable) {
  UrdfChainOptions o;
  o.tip = "panda_link8";
  const RobotModel m = loadUrdf("panda.urdf", o);
  const auto f = frameOf(m, std::vector<double>(7, 0.0), 7);
  EXPECT_NEAR(f[3], 88, 1e-9);
  EXPECT_NEAR(f[7], 0, 1e-9);
  EXPECT_NEAR(f[11], 926, 1e-9);
  EXPECT_NEAR(f[10], -1, 1e-15);
}

// Universal Robots' DH table: at q = 0 the UR5 flange is at (a2 + a3, -(d4 + d6), d1 - d5).
TEST(UrdfModel, Ur5ZeroPose) {
  const RobotModel m = loadYaml("ur5.yaml");
  const auto p = positionOf(m, std::vector<double>(6, 0.0));
  EXPECT_NEAR(p[0], -817.25, 1e-9);
  EXPECT_NEAR(p[1], -191.45, 1e-9);
  EXPECT_NEAR(p[2], -5.491, 1e-9);
}

TEST(UrdfModel, PumaUrdfAndYamlGiveTheSamePositions) {
  const RobotModel urdf = loadUrdf("puma560.urdf");
  const RobotModel yaml = loadYaml("puma560.yaml");
  ASSERT_EQ(urdf.joints.size(), yaml.joints.size());
  for (std::size_t i = 0; i < urdf.joints.size(); ++i) {
    EXPECT_EQ(urdf.joints[i].name, yaml.joints[i].name);
    EXPECT_NEAR(urdf.joints[i].min, yaml.joints[i].min, 1e-15);
    EXPECT_NEAR(urdf.joints[i].max, yaml.joints[i].max, 1e-15);
  }
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 1000; ++trial) {
    const std::vector<double> q = randomInLimits(yaml, rng);
    const auto a = positionOf(urdf, q), b = positionOf(yaml, q);
    const auto fa = frameOf(urdf, q, 6), fb = frameOf(yaml, q, 6);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], 1e-9 * 1800);
    for (int e = 0; e < 12; ++e) EXPECT_NEAR(fa[e], fb[e], 1e-9 * (e % 4 == 3 ? 1800 : 1));
  }
  // The paper's start (Ralph & Pai, section 5) through the URDF too.
  const double deg = std::numbers::pi / 180;
  const auto p = positionOf(
      urdf, std::vector<double>{-171 * deg, -171 * deg, 27 * deg, 153 * deg, -27 * deg, 0});
  EXPECT_NEAR(p[0], 101.6, 0.05);
  EXPECT_NEAR(p[1], 155.7, 0.05);
  EXPECT_NEAR(p[2], 216.0, 0.05);
}

TEST(UrdfModel, LoweredPandaCostsAboutWhatDhCosts) {
  // All axes along z and every rpy a quarter turn: per joint one sin/cos pair and a rotation
  // about z (4 mul, 2 add) plus a signed permutation (free) and translations.
  const RobotModel m = loadUrdf("panda.urdf");
  Dag dag;
  std::vector<NodeId> q;
  for (uint32_t i = 0; i < 7; ++i) q.push_back(dag.variable(i));
  const auto p = lowerPosition(dag, m, q);
  const std::vector<std::string> names = {"x", "y", "z"};
  std::vector<std::string> vars;
  for (int i = 1; i <= 7; ++i) vars.push_back("q[" + std::to_string(i) + "]");
  const runtime::Tape tape = dag.emit(p, names, 7, vars);
  int trig = 0, arith = 0;
  for (const auto& ins : tape.code) {
    if (ins.op == runtime::Op::kSin || ins.op == runtime::Op::kCos) ++trig;
    if (ins.op == runtime::Op::kMul || ins.op == runtime::Op::kAdd || ins.op == runtime::Op::kSub ||
        ins.op == runtime::Op::kNeg) {
      ++arith;
    }
  }
  EXPECT_EQ(trig, 12);  // the tool point lies on joint 7's axis: joint 7 folds away
  // 38 when written (the Puma DH: 27 for 5 joints): pinned so that lost folding shows here.
  EXPECT_LE(arith, 38) << "instructions: " << tape.code.size();
  std::printf("panda position: %d trig, %d arith, %zu instructions\n", trig, arith,
              tape.code.size());
}

TEST(UrdfModel, GeneralAxisAndOriginAgreeWithRodrigues) {
  // One joint about a skew axis with a general rpy origin: position = origin.t + R Rot(a, q) p
  // with the tip p, written out by hand.
  const std::string text =
      "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>"
      "<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
      "<origin xyz='0.1 0.2 0.3' rpy='0.3 -0.2 0.7'/><axis xyz='1 2 2'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
      "<joint name='t' type='fixed'><parent link='b'/><child link='c'/>"
      "<origin xyz='0.05 -0.04 0.5'/></joint></robot>";
  DiagnosticEngine diags;
  RobotModel m;
  ASSERT_TRUE(loadUrdfModelText(SourceFile("x.urdf", text), {}, diags, &m)) << renderAll(diags);
  const double q = 0.4;
  const KDL::Frame origin(KDL::Rotation::RPY(0.3, -0.2, 0.7), KDL::Vector(100, 200, 300));
  const KDL::Frame rot(KDL::Rotation::Rot(KDL::Vector(1, 2, 2), q));
  const KDL::Vector expected = origin * (rot * KDL::Vector(50, -40, 500));
  const auto p = positionOf(m, std::vector<double>{q});
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], expected(i), 1e-9);
  const auto f = frameOf(m, std::vector<double>{q}, 1);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[i * 4 + 3], expected(i), 1e-9);
}

struct BadUrdf {
  const char* name;
  std::string text;
  UrdfChainOptions options;
  const char* message;  ///< a part of the first error
  int line;             ///< its line (0: anywhere)
};

std::string robotWith(const std::string& body) {
  return "<robot name='r'>\n<link name='a'/>\n<link name='b'/>\n" + body + "</robot>\n";
}

const std::string kLimit = "<limit lower='-1' upper='1' effort='1' velocity='1'/>";

UrdfChainOptions chain(const char* base, const char* tip) {
  UrdfChainOptions o;
  o.base = base;
  o.tip = tip;
  return o;
}

std::vector<BadUrdf> badCases() {
  return {
      {"malformed", "<robot name='r'>\n<link name='a'>\n</robot>\n", {}, "invalid XML", 3},
      {"not_robot", "<model/>\n", {}, "top element must be <robot>", 1},
      {"missing_link",
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child link='zz'/>" + kLimit +
                 "</joint>\n"),
       {},
       "child link [zz] of joint [j] not found",
       4},
      {"unknown_type",
       robotWith("<joint name='j' type='hinge'><parent link='a'/><child link='b'/></joint>\n"),
       {},
       "no known type [hinge]",
       4},
      {"no_limits",
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
                 "</joint>\n"),
       {},
       "does not specify limits",
       4},
      {"reversed_limits",
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
                 "<limit lower='1' upper='-1' effort='1' velocity='1'/></joint>\n"),
       {},
       "lower (1) is greater than upper (-1)",
       4},
      {"two_parents",
       "<robot name='r'>\n<link name='a'/>\n<link name='b'/>\n<link name='c'/>\n"
       "<joint name='j1' type='fixed'><parent link='a'/><child link='c'/></joint>\n"
       "<joint name='j2' type='fixed'><parent link='b'/><child link='c'/></joint>\n</robot>\n",
       {},
       "closed chain",
       6},
      {"loop",
       "<robot name='r'>\n<link name='a'/>\n<link name='b'/>\n<link name='c'/>\n"
       "<joint name='j1' type='fixed'><parent link='b'/><child link='c'/></joint>\n"
       "<joint name='j2' type='fixed'><parent link='c'/><child link='b'/></joint>\n</robot>\n",
       {},
       "a loop",
       5},
      {"self_loop_seen_by_liburdfdom_only",  // robot_urdf fuzzer: the walk to the leaves hung
                                             // Our TinyXML parse (UTF-8) steps over "\xdf<" as one
                                             // sequence and reads j0 as x -> y; liburdfdom's
                                             // (legacy encoding) sees the comment and reads j0 as b
                                             // -> b. Text that is not UTF-8 is now refused before
                                             // either parse (checkTree still guards the model).
       "<robot name='r'>\n<link name='a'/>\n<link name='b'/>\n"
       "<joint name='j0' type='fixed'>\xdf<!-- <parent link='x'/><child link='y'/> -->"
       "<parent link='b'/><child link='b'/></joint>\n"
       "<joint name='j1' type='fixed'><parent link='a'/><child link='b'/></joint>\n</robot>\n",
       {},
       "is not a URDF: it is not a text file (a byte that is not UTF-8 text at line 4, "
       "column 31)",
       0},
      {"continuous_zero_axis",
       robotWith("<joint name='j' type='continuous'><parent link='a'/><child link='b'/>"
                 "<axis xyz='0 0 0'/></joint>\n"),
       {},
       "axis of joint 'j' must be a nonzero finite vector",
       4},
      {"percent_in_a_number",  // liburdfdom would printf its message with this as the format
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child link='b'/>" + kLimit +
                 "<origin xyz='0 0 0' rpy='0 %s%n 0'/></joint>\n"),
       {},
       "attribute 'rpy' of <origin> contains '%'",
       4},
      {"prismatic",
       robotWith("<joint name='j' type='prismatic'><parent link='a'/><child link='b'/>" + kLimit +
                 "</joint>\n"),
       {},
       "is prismatic",
       4},
      {"mimic",
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child link='b'/>" + kLimit +
                 "<mimic joint='k'/></joint>\n"),
       {},
       "mimic joints are not supported",
       4},
      {"zero_axis",
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child link='b'/>" + kLimit +
                 "<axis xyz='0 0 0'/></joint>\n"),
       {},
       "nonzero finite vector",
       4},
      {"tip_not_below_base",
       "<robot name='r'>\n<link name='a'/>\n<link name='b'/>\n<link name='c'/>\n"
       "<joint name='j1' type='revolute'><parent link='a'/><child link='b'/>" +
           kLimit +
           "</joint>\n<joint name='j2' type='revolute'><parent link='a'/><child link='c'/>" +
           kLimit + "</joint>\n</robot>\n",
       chain("b", "c"), "tip link 'c' is not below base link 'b'", 0},
      {"several_leaves",
       "<robot name='r'>\n<link name='a'/>\n<link name='b'/>\n<link name='c'/>\n"
       "<joint name='j1' type='revolute'><parent link='a'/><child link='b'/>" +
           kLimit +
           "</joint>\n<joint name='j2' type='revolute'><parent link='a'/><child link='c'/>" +
           kLimit + "</joint>\n</robot>\n",
       {},
       "2 leaf links below 'a': 'b' and 'c'",
       0},
      {"unknown_tip",
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child "
                 "link='b'/>" +
                 kLimit + "</joint>\n"),
       chain("", "bb"), "tip link 'bb' is not a link of x.urdf; did you mean 'b'?", 0},
      {"no_revolute",
       robotWith("<joint name='j' type='fixed'><parent link='a'/><child link='b'/></joint>\n"),
       {},
       "has no revolute or continuous joint",
       0},
      {"empty", "", {}, "invalid XML", 1},
      {"limits_too_wide",
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
                 "<limit lower='-1e308' upper='1e308' effort='1' velocity='1'/></joint>\n"),
       {},
       "the limits of joint 'j' (-1e+308 .. 1e+308 rad) are too wide",
       4},
      {"limits_nine_hundred_million",
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
                 "<limit lower='-9e8' upper='9e8' effort='1' velocity='1'/></joint>\n"),
       {},
       "are too wide: lcrun takes joint limits within +-100 turns",
       4},
      {"number_not_a_float",  // liburdfdom names the value only: found in the text
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
                 "<limit lower='abc' upper='1' effort='1' velocity='1'/></joint>\n"),
       {},
       "lower value (abc) is not a valid float",
       4},
      {"xacro_expression_left",
       robotWith("<joint name='j' type='revolute'><parent link='a'/><child link='b'/>\n"
                 "<limit lower='${-pi}' upper='1' effort='1' velocity='1'/></joint>\n"),
       {},
       "attribute 'lower' of <limit> holds the xacro expression '${-pi}': run xacro first",
       5},
      {"xacro_namespace",
       "<?xml version='1.0'?>\n<robot name='r' xmlns:xacro='http://www.ros.org/wiki/xacro'>\n"
       "<link name='a'/>\n</robot>\n",
       {},
       "is a xacro file: run xacro first",
       2},
      {"doctype",
       "<?xml version='1.0'?>\n<!DOCTYPE robot [ <!ENTITY l '1'> ]>\n<robot name='r'/>\n",
       {},
       "a DOCTYPE is not supported in a URDF",
       2},
  };
}

TEST(UrdfModel, BadInputsGiveLocatedErrors) {
  for (const BadUrdf& c : badCases()) {
    SCOPED_TRACE(c.name);
    const SourceFile src("x.urdf", c.text);
    DiagnosticEngine diags;
    RobotModel m;
    EXPECT_FALSE(loadUrdfModelText(src, c.options, diags, &m));
    ASSERT_TRUE(diags.hasErrors());
    const Diagnostic& d = diags.all()[0];
    EXPECT_NE(d.message.find(c.message), std::string::npos) << d.message;
    if (c.line > 0) {
      ASSERT_EQ(d.file, &src);
      EXPECT_EQ(src.lineCol(d.range.begin).line, static_cast<uint32_t>(c.line)) << d.message;
    }
  }
}

/// A continuous joint (docs/semantics.md 3): one turn, no limits; lower/upper in its <limit>
/// are ignored, as the URDF specification says. Its kinematics are a revolute joint's.
TEST(UrdfModel, ContinuousJointsSpanOneTurn) {
  const SourceFile src("x.urdf", robotWith("<joint name='j' type='continuous'><parent link='a'/>"
                                           "<child link='b'/><axis xyz='0 0 2'/>"
                                           "<limit lower='-0.5' upper='0.5' effort='1' "
                                           "velocity='1'/></joint>\n"));
  DiagnosticEngine diags;
  RobotModel m;
  ASSERT_TRUE(loadUrdfModelText(src, {}, diags, &m)) << renderAll(diags);
  ASSERT_EQ(m.joints.size(), 1u);
  EXPECT_TRUE(m.joints[0].continuous);
  EXPECT_EQ(m.joints[0].name, "j");
  EXPECT_DOUBLE_EQ(m.joints[0].min, -std::numbers::pi);
  EXPECT_DOUBLE_EQ(m.joints[0].max, std::numbers::pi);
  EXPECT_EQ(m.joints[0].axis, (std::array<double, 3>{0, 0, 1}));
  const SourceFile rev("x.urdf", robotWith("<joint name='j' type='revolute'><parent link='a'/>"
                                           "<child link='b'/>" +
                                           kLimit + "</joint>\n"));
  RobotModel r;
  ASSERT_TRUE(loadUrdfModelText(rev, {}, diags, &r));
  EXPECT_FALSE(r.joints[0].continuous);
}

TEST(UrdfModel, UrdfPathsByExtension) {
  EXPECT_TRUE(isUrdfPath("robots/panda.urdf"));
  EXPECT_TRUE(isUrdfPath("X.URDF"));
  EXPECT_FALSE(isUrdfPath("robots/puma560.yaml"));
  EXPECT_FALSE(isUrdfPath("urdf"));
}

}  // namespace
}  // namespace lc::lang

namespace lc::lang {
namespace {

/// The loader asks the compile's guard as it walks the document (--time-limit, SIGTERM): a
/// guard that says stop stops the load with an error at the robot item.
TEST(UrdfModel, TheLoadStopsWhenTheGuardSaysSo) {
  std::string text = "<robot name='r'>\n<link name='l0'/>\n";
  for (int i = 1; i <= 3 * static_cast<int>(kGuardEvery); ++i) {
    const std::string n = std::to_string(i);
    text += "<link name='l" + n + "'/><joint name='j" + n + "' type='fixed'><parent link='l" +
            std::to_string(i - 1) + "'/><child link='l" + n + "'/></joint>\n";
  }
  text += "</robot>\n";
  const SourceFile src("x.urdf", text);
  const SourceFile spec("s.lc", "robot r = \"x.urdf\"\n");
  int asked = 0;
  const CompileGuard guard = [&](uint64_t) -> std::optional<std::string> {
    ++asked;
    return std::string("the time limit of 1 s (--time-limit) is reached");
  };
  UrdfChainOptions options;
  options.spec = &spec;
  options.at = {10, 18};
  options.guard = &guard;
  DiagnosticEngine diags;
  RobotModel m;
  EXPECT_FALSE(loadUrdfModelText(src, options, diags, &m));
  EXPECT_EQ(asked, 1);
  ASSERT_EQ(diags.all().size(), 1u) << renderAll(diags);
  EXPECT_EQ(diags.all()[0].file, &spec);
  EXPECT_NE(diags.all()[0].message.find("the compile stopped here, loading x.urdf: the time "
                                        "limit of 1 s (--time-limit) is reached"),
            std::string::npos)
      << diags.all()[0].message;
}

}  // namespace
}  // namespace lc::lang

namespace lc::lang {
namespace {

/// A chain l0 - j1 - l1 - ... - j<n> - l<n> of revolute joints, one per line from line 3.
std::string revoluteChain(int n) {
  std::string s = "<robot name='r'>\n<link name='l0'/>\n";
  for (int i = 1; i <= n; ++i) {
    const std::string k = std::to_string(i);
    s += "<link name='l" + k + "'/><joint name='j" + k + "' type='revolute'><parent link='l" +
         std::to_string(i - 1) + "'/><child link='l" + k + "'/>" + kLimit + "</joint>\n";
  }
  return s + "</robot>\n";
}

/// One limit for robot YAMLs and URDFs (runtime::kMaxJoints): a URDF of 127 joints once ran
/// and wrote a recovery.lcrec that lcrun then called corrupted.
TEST(UrdfModel, MoreJointsThanTheLimitAreRefusedAtTheFirstOnePast) {
  const SourceFile src("x.urdf", revoluteChain(127));
  DiagnosticEngine diags;
  RobotModel m;
  EXPECT_FALSE(loadUrdfModelText(src, {}, diags, &m));
  ASSERT_EQ(diags.all().size(), 1u) << renderAll(diags);
  const Diagnostic& d = diags.all()[0];
  EXPECT_EQ(d.message,
            "the chain from 'l0' to 'l127' has 127 joints; lcrun handles at most 64 (joint 'j65' "
            "is moving joint 65)");
  ASSERT_EQ(d.file, &src);
  EXPECT_EQ(src.lineCol(d.range.begin).line, 3u + 64u);  // j65's line
  const SourceFile ok("x.urdf", revoluteChain(runtime::kMaxJoints));
  DiagnosticEngine ok_diags;
  EXPECT_TRUE(loadUrdfModelText(ok, {}, ok_diags, &m)) << renderAll(ok_diags);
}

/// "which tip?" names the deepest leaf (most moving joints above it), not the first by name
/// (a frame fixed to the base), and lists a few of 100 leaves, not all.
TEST(UrdfModel, WhichTipSuggestsTheDeepestLeafAndListsAFew) {
  std::string text = "<robot name='r'>\n<link name='base'/>\n";
  for (int i = 0; i < 100; ++i) {
    const std::string k = std::to_string(i);
    text += "<link name='aux" + k + "'/><joint name='f" + k + "' type='fixed'><parent " +
            "link='base'/><child link='aux" + k + "'/></joint>\n";
  }
  text +=
      "<link name='l1'/><joint name='j1' type='revolute'><parent link='base'/><child "
      "link='l1'/>" +
      kLimit +
      "</joint>\n"
      "<link name='tool0'/><joint name='t' type='fixed'><parent link='l1'/><child "
      "link='tool0'/></joint>\n</robot>\n";
  const SourceFile src("x.urdf", text);
  DiagnosticEngine diags;
  RobotModel m;
  EXPECT_FALSE(loadUrdfModelText(src, {}, diags, &m));
  ASSERT_FALSE(diags.all().empty());
  EXPECT_EQ(diags.all()[0].message,
            "which tip? x.urdf has 101 leaf links below 'base': 'tool0', 'aux0', 'aux1', "
            "'aux10', 'aux11' and 96 more; choose one with { tip = \"tool0\" } (the deepest, 1 "
            "moving joint below the base)");
}

}  // namespace
}  // namespace lc::lang
