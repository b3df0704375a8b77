// The compiler end to end on the paper's Puma 560 spec: joints, faults, util = prox at
// points computed by hand (independent standard-DH forward kinematics below), formula trees,
// params, perf, paths.

#include "lang/compiler.h"

#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "tests/lang/compile_helpers.h"

namespace lc::lang {
namespace {

using testing::compile;
using testing::evalOutput;
using testing::firstError;
using testing::joined;
using testing::kPumaHeader;

constexpr double kPi = std::numbers::pi;

// Standard DH (Rz(theta) Tz(d) Tx(a) Rx(alpha)) for the paper's Puma table, joint 6 at 0.
std::array<double, 3> pumaPosition(const std::vector<double>& q_deg) {
  const double d[6] = {660.4, 149.5, 0, 432, 0, 56.5};
  const double a[6] = {0, 432, 0, 0, 0, 0};
  const double alpha[6] = {90, 0, -90, 90, -90, 0};
  double m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  for (int i = 0; i < 6; ++i) {
    const double th = (i < static_cast<int>(q_deg.size()) ? q_deg[i] : 0) * kPi / 180;
    const double al = alpha[i] * kPi / 180;
    const double ct = std::cos(th), st = std::sin(th), ca = std::cos(al), sa = std::sin(al);
    const double t[4][4] = {{ct, -st * ca, st * sa, a[i] * ct},
                            {st, ct * ca, -ct * sa, a[i] * st},
                            {0, sa, ca, d[i]},
                            {0, 0, 0, 1}};
    double r[4][4] = {};
    for (int x = 0; x < 4; ++x)
      for (int y = 0; y < 4; ++y)
        for (int k = 0; k < 4; ++k) r[x][y] += m[x][k] * t[k][y];
    std::copy(&r[0][0], &r[0][0] + 16, &m[0][0]);
  }
  return {m[0][3], m[1][3], m[2][3]};
}

double prox(const std::vector<double>& q_deg, std::array<double, 3> goal, double d_max) {
  const auto p = pumaPosition(q_deg);
  const double dist = std::hypot(p[0] - goal[0], p[1] - goal[1], p[2] - goal[2]);
  return (d_max - dist) / d_max;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Compiler, PumaSpecCompiles) {
  const CompileResult r =
      compileSpecFile(std::string(LC_SOURCE_DIR) + "/specs/puma560.lc", CompileOptions{});
  ASSERT_TRUE(r.ok()) << joined(r);
  const runtime::CompiledSpec& s = r.spec;
  EXPECT_EQ(s.name, "puma560");
  EXPECT_EQ(s.robot_name, "puma560");
  ASSERT_EQ(s.joints.size(), 5u);
  EXPECT_EQ(s.joints[0].name, "waist");
  EXPECT_NEAR(s.joints[0].lo, -160 * kPi / 180, 1e-12);
  EXPECT_NEAR(s.joints[2].hi, 225 * kPi / 180, 1e-12);
  EXPECT_EQ(s.grid.n_d, 20);
  ASSERT_EQ(s.faults.size(), 5u);
  for (int j = 0; j < 5; ++j) {
    EXPECT_EQ(s.faults[j].name, "frozen(" + std::to_string(j + 1) + ")");
    EXPECT_EQ(s.faults[j].kind, runtime::FaultSpec::Kind::kFrozen);
    EXPECT_EQ(s.faults[j].frozen, std::vector<int>{j});
  }
  ASSERT_EQ(s.paths.size(), 1u);
  EXPECT_EQ(s.paths[0].name, "ft");
  EXPECT_NEAR(s.paths[0].start[0], -171 * kPi / 180, 1e-12);
  EXPECT_NEAR(s.paths[0].start[3], 153 * kPi / 180, 1e-12);
  EXPECT_TRUE(s.baseline.joint_interpolated);
  EXPECT_TRUE(s.perf.is_default);
  ASSERT_TRUE(s.position_output.has_value());
  EXPECT_EQ(s.tape.output_names[s.util_output], "util");
  EXPECT_EQ(s.tape.output_names[s.phi_output], "phi");
  EXPECT_EQ(s.tape.n_vars, 5u);
  ASSERT_EQ(s.task.nodes.size(), 1u);
  EXPECT_EQ(s.task.nodes[s.task.root].kind, runtime::Formula::Kind::kLiteral);
  EXPECT_EQ(s.task.nodes[s.task.root].text, "prox >= t");
  EXPECT_EQ(s.params.size(), 3u);
}

TEST(Compiler, PaperStartPosition) {
  const CompileResult r =
      compileSpecFile(std::string(LC_SOURCE_DIR) + "/specs/puma560.lc", CompileOptions{});
  ASSERT_TRUE(r.ok()) << joined(r);
  const std::vector<double> start = {-171, -171, 27, 153, -27};
  EXPECT_NEAR(evalOutput(r, "position.x", start), 101.6, 0.1);
  EXPECT_NEAR(evalOutput(r, "position.y", start), 155.7, 0.1);
  EXPECT_NEAR(evalOutput(r, "position.z", start), 216.0, 0.1);
}

TEST(Compiler, UtilIsProximityAtRandomPoints) {
  const CompileResult r =
      compileSpecFile(std::string(LC_SOURCE_DIR) + "/specs/puma560.lc", CompileOptions{});
  ASSERT_TRUE(r.ok()) << joined(r);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-150, 150);
  for (int i = 0; i < 50; ++i) {
    const std::vector<double> q = {u(rng), u(rng), u(rng), u(rng), u(rng)};
    const double expected = prox(q, {55, -430, 1472}, 1826);
    EXPECT_NEAR(evalOutput(r, "util", q), std::min(expected, 1.0), 1e-12);
    // phi = h(q, 0) = 0 - prox: inside FCT iff prox >= 0.
    EXPECT_NEAR(evalOutput(r, "phi", q), -expected, 1e-12);
    EXPECT_NEAR(evalOutput(r, "task[1]", q), -expected, 1e-12);
  }
}

TEST(Compiler, ReachableSpecGoalOverride) {
  const std::string text = readFile(std::string(LC_SOURCE_DIR) + "/specs/puma560.lc");
  const CompileResult r = compile(text, {"goal=[55, -430, 1372]", "n_d=14"});
  ASSERT_TRUE(r.ok()) << joined(r);
  const std::vector<double> q = {10, -20, 30, 40, 50};
  EXPECT_NEAR(evalOutput(r, "util", q), prox(q, {55, -430, 1372}, 1826), 1e-12);
  EXPECT_EQ(r.spec.grid.n_d, 14);
  int overridden = 0;
  for (const runtime::ParamValue& p : r.spec.params) overridden += p.overridden;
  EXPECT_EQ(overridden, 2);
}

TEST(Compiler, HashDependsOnTextAndOverrides) {
  const std::string text = readFile(std::string(LC_SOURCE_DIR) + "/specs/puma560.lc");
  const uint64_t a = compile(text).spec.hash;
  EXPECT_EQ(a, compile(text).spec.hash);
  EXPECT_NE(a, compile(text, {"n_d=14"}).spec.hash);
  EXPECT_NE(a, compile(text + "\n# comment\n").spec.hash);
}

TEST(Compiler, JointSubsetFixesOthersAtZero) {
  const CompileResult r = compile(
      "robot puma = \"robots/puma560.yaml\"\njoints 2, 3\n"
      "task { z_of(position(q)) >= 0 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  ASSERT_EQ(r.spec.joints.size(), 2u);
  EXPECT_EQ(r.spec.joints[0].name, "shoulder");
  EXPECT_EQ(r.spec.joints[0].robot_index, 1);
  const auto p = pumaPosition({0, 30, -40, 0, 0});
  EXPECT_NEAR(evalOutput(r, "position.z", {30, -40}), p[2], 1e-9);
  EXPECT_NEAR(evalOutput(r, "position.x", {30, -40}), p[0], 1e-9);
}

TEST(Compiler, UsingAFixedJointIsAnError) {
  const CompileResult r =
      compile("robot puma = \"robots/puma560.yaml\"\njoints 1..5\ntask { q[6] <= 10 }\n");
  EXPECT_EQ(firstError(r),
            "joint 6 is not a task joint (it is fixed at 0); list it in 'joints' to use it");
}

TEST(Compiler, JointsByName) {
  const CompileResult r =
      compile("robot puma = \"robots/puma560.yaml\"\njoints waist, elbow\ntask { q[1] <= 10 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  ASSERT_EQ(r.spec.joints.size(), 2u);
  EXPECT_EQ(r.spec.joints[1].robot_index, 2);
  const CompileResult bad =
      compile("robot puma = \"robots/puma560.yaml\"\njoints wiast\ntask { q[1] <= 10 }\n");
  EXPECT_EQ(firstError(bad), "the robot has no joint 'wiast'; did you mean 'waist'?");
}

TEST(Compiler, FormulaTreeKeepsNesting) {
  const CompileResult r = compile(kPumaHeader +
                                  "task {\n"
                                  "  q[1] <= 10 and (q[2] >= 0 or q[3] <= -5)\n"
                                  "  q[4] <= 90\n"
                                  "}\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  const runtime::Formula& f = r.spec.task;
  const auto& root = f.nodes[f.root];
  ASSERT_EQ(root.kind, runtime::Formula::Kind::kAnd);
  ASSERT_EQ(root.children.size(), 3u);  // q1 <= 10, (or ...), q4 <= 90 flattened
  EXPECT_EQ(f.nodes[root.children[1]].kind, runtime::Formula::Kind::kOr);
  EXPECT_EQ(f.nodes[root.children[1]].children.size(), 2u);
  // phi = max(q1 - 10, min(-q2, q3 + 5), q4 - 90) in radians.
  const std::vector<double> q = {5, -3, 2, 20, 0};
  const double d = kPi / 180;
  EXPECT_NEAR(evalOutput(r, "phi", q), std::max({-5 * d, std::min(3 * d, 7 * d), -70 * d}), 1e-12);
}

TEST(Compiler, NotIsPushedToLiterals) {
  const CompileResult r = compile(kPumaHeader + "task { not (q[1] <= 10 and q[2] > 20) }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  const runtime::Formula& f = r.spec.task;
  ASSERT_EQ(f.nodes[f.root].kind, runtime::Formula::Kind::kOr);
  const std::vector<double> q = {30, 5, 0, 0, 0};
  const double d = kPi / 180;
  // not (a and b) = (q1 >= 10) or (q2 <= 20): literals 10 - q1 and q2 - 20.
  EXPECT_NEAR(evalOutput(r, "task[1]", q), (10 - 30) * d, 1e-12);
  EXPECT_NEAR(evalOutput(r, "task[2]", q), (5 - 20) * d, 1e-12);
}

TEST(Compiler, DefsAreInlined) {
  const CompileResult r = compile(kPumaHeader +
                                  "def sq(x) = x * x\n"
                                  "def dist(a, b) = sqrt(sq(a) + sq(b))\n"
                                  "task { dist(x_of(position(q)), y_of(position(q))) <= 800 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  const std::vector<double> q = {10, -60, 20, 0, 0};
  const auto p = pumaPosition(q);
  EXPECT_NEAR(evalOutput(r, "task[1]", q), std::hypot(p[0], p[1]) - 800, 1e-9);
}

TEST(Compiler, IfThenElseSelects) {
  const CompileResult r = compile(kPumaHeader +
                                  "let lim = if q[1] <= 0 then -30deg else 40deg\n"
                                  "task { q[2] <= lim }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  const double d = kPi / 180;
  EXPECT_NEAR(evalOutput(r, "task[1]", {-5, 0, 0, 0, 0}), 30 * d, 1e-12);
  EXPECT_NEAR(evalOutput(r, "task[1]", {5, 0, 0, 0, 0}), -40 * d, 1e-12);
}

TEST(Compiler, StaticFaultAndFamilies) {
  const CompileResult r = compile(kPumaHeader +
                                  "task { q[1] <= 100 }\n"
                                  "fault frozen(j, k) for j in 1..3, k in j+1..3\n"
                                  "fault box_in_the_way {\n"
                                  "  norm(position(q) - [400, -200, 900]) >= 150\n"
                                  "}\n"
                                  "fault wrist_stuck { q[4] == 20 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  const auto& faults = r.spec.faults;
  ASSERT_EQ(faults.size(), 5u);
  EXPECT_EQ(faults[0].name, "frozen(1,2)");
  EXPECT_EQ(faults[1].name, "frozen(1,3)");
  EXPECT_EQ(faults[2].name, "frozen(2,3)");
  EXPECT_EQ(faults[2].frozen, (std::vector<int>{1, 2}));
  EXPECT_EQ(faults[3].name, "box_in_the_way");
  EXPECT_EQ(faults[3].kind, runtime::FaultSpec::Kind::kStatic);
  const std::vector<double> q = {10, -60, 20, 0, 0};
  const auto p = pumaPosition(q);
  const double dist = std::hypot(p[0] - 400, p[1] + 200, p[2] - 900);
  EXPECT_NEAR(evalOutput(r, "fault.box_in_the_way[1]", q), 150 - dist, 1e-9);
  // == is a pair of literals.
  const runtime::Formula& eq = faults[4].constraint;
  EXPECT_EQ(eq.nodes[eq.root].kind, runtime::Formula::Kind::kAnd);
  EXPECT_EQ(eq.nodes[eq.root].children.size(), 2u);
  EXPECT_NEAR(evalOutput(r, "fault.wrist_stuck[1]", {0, 0, 0, 25, 0}), 5 * kPi / 180, 1e-12);
  EXPECT_NEAR(evalOutput(r, "fault.wrist_stuck[2]", {0, 0, 0, 25, 0}), -5 * kPi / 180, 1e-12);
}

TEST(Compiler, CustomPerfTape) {
  const CompileResult r =
      compile(kPumaHeader + "task { q[1] <= 100 }\nperf { Lw + 2 * util_hi }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_FALSE(r.spec.perf.is_default);
  const runtime::Tape& t = r.spec.perf.tape;
  ASSERT_EQ(t.n_vars, 3u);
  std::vector<double> out(1);
  runtime::ValueEvaluator ev(t);
  const std::vector<double> x = {0.5, 0.1, 0.25};
  ev.eval(x, out);
  EXPECT_DOUBLE_EQ(out[0], 1.0);
}

TEST(Compiler, DefaultPerfIsEquation15) {
  const CompileResult r = compile(kPumaHeader + "task { q[1] <= 100 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  runtime::ValueEvaluator ev(r.spec.perf.tape);
  std::vector<double> out(1);
  const std::vector<double> below = {0.7, 0.3, 0.9}, at_one = {1.0, 0.3, 0.9};
  ev.eval(below, out);
  EXPECT_DOUBLE_EQ(out[0], 0.7);
  ev.eval(at_one, out);
  EXPECT_DOUBLE_EQ(out[0], 1.3);
}

TEST(Compiler, GridSettingsAndOutput) {
  const CompileResult r = compile(kPumaHeader +
                                  "task { q[1] <= 100 }\n"
                                  "grid { n_d = 36  origin = -175  containment = fast  "
                                  "split_depth = 2 }\n"
                                  "settings { horizon = 2  goal_tol = 1e-3 }\n"
                                  "output { directory = \"out/x\"  export_cells = true }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(r.spec.grid.n_d, 36);
  EXPECT_NEAR(r.spec.grid.origin, -175 * kPi / 180, 1e-12);
  EXPECT_EQ(r.spec.grid.containment, runtime::ContainmentMode::kFast);
  EXPECT_EQ(r.spec.grid.split_depth, 2);
  EXPECT_EQ(r.spec.horizon, 2);
  EXPECT_EQ(r.spec.goal_tol, 1e-3);
  EXPECT_EQ(r.spec.output.directory, "out/x");
  EXPECT_TRUE(r.spec.output.export_cells);
}

// grid { n_d = [..] }: one n_d per task joint (docs/semantics.md 3), from a literal, a vector
// param or --set; a scalar stays a scalar.
TEST(Compiler, NdPerJoint) {
  const std::string task = "task { q[1] <= 100 }\n";
  CompileResult r = compile(kPumaHeader + task + "grid { n_d = [20, 20, 20, 12, 12] }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_TRUE(r.spec.grid.byJoint());
  EXPECT_EQ(r.spec.grid.n_d_joints, (std::vector<int>{20, 20, 20, 12, 12}));
  EXPECT_EQ(r.spec.grid.n_d, 0);
  EXPECT_EQ(r.spec.grid.ndText(), "n_d = [20, 20, 20, 12, 12]");
  EXPECT_EQ(r.spec.grid.cellsPerTurn(5), (std::vector<int>{20, 20, 20, 12, 12}));
  // A vector param, set from the command line.
  const std::string with_param =
      kPumaHeader + "param n_d = [20, 20, 20, 12, 12]\n" + task + "grid { n_d = n_d }\n";
  r = compile(with_param, {"n_d=[10, 10, 8, 6, 6]"});
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(r.spec.grid.n_d_joints, (std::vector<int>{10, 10, 8, 6, 6}));
  // --set n_d on a spec without a param n_d replaces the grid's n_d, scalar or list.
  r = compile(kPumaHeader + task + "grid { n_d = 20 }\n", {"n_d=[8, 8, 8, 4, 4]"});
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(r.spec.grid.n_d_joints, (std::vector<int>{8, 8, 8, 4, 4}));
  r = compile(kPumaHeader + task + "grid { n_d = [20, 20, 20, 12, 12] }\n", {"n_d=14"});
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_FALSE(r.spec.grid.byJoint());
  EXPECT_EQ(r.spec.grid.n_d, 14);
  r = compile(kPumaHeader + task, {"n_d=[6, 6, 6, 6, 6]"});
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(r.spec.grid.n_d_joints, (std::vector<int>(5, 6)));  // a list even when all equal
  // The scalar form is untouched.
  r = compile(kPumaHeader + task + "grid { n_d = 16 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_FALSE(r.spec.grid.byJoint());
  EXPECT_EQ(r.spec.grid.n_d, 16);
  EXPECT_EQ(r.spec.grid.ndText(), "n_d = 16");
  // The spec hash follows the list.
  const CompileResult a = compile(kPumaHeader + task + "grid { n_d = [20, 20, 20, 12, 12] }\n");
  const CompileResult b = compile(kPumaHeader + task + "grid { n_d = [20, 20, 20, 12, 10] }\n");
  EXPECT_NE(a.spec.hash, b.spec.hash);
}

TEST(Compiler, OriginsNameTheSource) {
  const CompileResult r = compile(kPumaHeader + "task { sqrt(q[1] / 1deg) <= 10 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  const runtime::Tape& t = r.spec.tape;
  runtime::ValueEvaluator ev(t);
  std::vector<double> out(t.outputs.size());
  const std::vector<double> q = testing::radians({-20, 0, 0, 0, 0});
  const runtime::EvalStatus st = ev.eval(q, out);
  ASSERT_FALSE(st.ok);
  ASSERT_NE(t.origin[st.bad_instr], runtime::kNoOrigin);
  const runtime::Origin& o = t.origins[t.origin[st.bad_instr]];
  EXPECT_EQ(o.what, "sqrt(q[1] / 1deg)");
  EXPECT_NE(o.where.find("test_spec.lc:3:8"), std::string::npos) << o.where;
}

// Each literal says what its margin h measures, so reports can print an angle's in degrees.
TEST(Compiler, LiteralsCarryTheUnitOfTheirMargin) {
  const CompileResult r = compile(kPumaHeader +
                                  "param goal = [55, -430, 1472]\n"
                                  "task {\n"
                                  "  q[1] <= 30deg\n"
                                  "  q[2] >= -90\n"
                                  "  norm(position(q) - goal) <= 500\n"
                                  "  (1826 - norm(position(q) - goal)) / 1826 >= t\n"
                                  "}\n"
                                  "fault near { q[3] <= 10deg }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  using Unit = runtime::Formula::Unit;
  std::map<std::string, Unit> units;
  for (const runtime::Formula::Node& n : r.spec.task.nodes) {
    if (n.kind == runtime::Formula::Kind::kLiteral) units[n.text] = n.unit;
  }
  EXPECT_EQ(units["q[1] <= 30deg"], Unit::kAngle);
  EXPECT_EQ(units["q[2] >= -90"], Unit::kAngle);
  EXPECT_EQ(units["norm(position(q) - goal) <= 500"], Unit::kLength);
  ASSERT_EQ(r.spec.faults.size(), 1u);
  const runtime::Formula& fault = r.spec.faults[0].constraint;
  std::size_t literals = 0;
  for (const runtime::Formula::Node& n : fault.nodes) {
    if (n.kind != runtime::Formula::Kind::kLiteral) continue;
    EXPECT_EQ(n.unit, Unit::kAngle) << n.text;
    ++literals;
  }
  EXPECT_EQ(literals, 1u);
}

}  // namespace
}  // namespace lc::lang
