// Resolution, shapes, units, defs, params and --set: the compiler's messages, checked exactly
// (line:col: message, notes indented).

#include <gtest/gtest.h>

#include "lang/builtins.h"
#include "lang/param_override.h"
#include "tests/lang/compile_helpers.h"

namespace lc::lang {
namespace {

using testing::compile;
using testing::evalOutput;
using testing::firstError;
using testing::joined;
using testing::kPumaHeader;
using testing::messages;

constexpr double kDeg = std::numbers::pi / 180;

// A spec whose line 3 onward is `body` (lines 1-2: robot, joints).
CompileResult puma(const std::string& body, std::vector<std::string> sets = {}) {
  return compile(kPumaHeader + body, std::move(sets));
}

TEST(Resolve, UnknownNameSuggestsAndPointsAtDefinition) {
  const CompileResult r = puma("let prox = 1 - q[1] / 1deg\ntask {\n  prx >= t\n}\n");
  EXPECT_EQ(messages(r), (std::vector<std::string>{"5:3: unknown name 'prx'; did you mean 'prox'?",
                                                   "  note 3:5: 'prox' defined here"}));
}

TEST(Resolve, UnknownNameWithoutSuggestion) {
  const CompileResult r = puma("task { zebra <= 1 }\n");
  EXPECT_EQ(messages(r), (std::vector<std::string>{"3:8: unknown name 'zebra'"}));
}

TEST(Resolve, RedefinitionHasNoteAtFirst) {
  const CompileResult r = puma("let a = 1\nparam a = 2\ntask { q[1] <= a }\n");
  EXPECT_EQ(messages(r), (std::vector<std::string>{"4:7: redefinition of 'a'",
                                                   "  note 3:5: 'a' first defined here"}));
}

TEST(Resolve, ReservedAndBuiltinNames) {
  EXPECT_EQ(firstError(puma("let q = 1\ntask { q[1] <= 1 }\n")),
            "'q' is reserved: it is the joint vector");
  EXPECT_EQ(firstError(puma("def sin(x) = x\ntask { q[1] <= 1 }\n")),
            "'sin' is a built-in function and cannot be redefined");
  EXPECT_EQ(firstError(puma("task { sin <= 1 }\n")),
            "'sin' is a built-in function; call it as sin(...)");
}

TEST(Resolve, FunctionsAndArity) {
  EXPECT_EQ(firstError(puma("task { sine(q[1]) <= 1 }\n")),
            "unknown function 'sine'; did you mean 'sin'?");
  EXPECT_EQ(firstError(puma("task { atan2(q[1]) <= 1 }\n")), "atan2 expects 2 arguments, got 1");
  EXPECT_EQ(firstError(puma("task { min(q[1]) <= 1 }\n")),
            "min expects at least 2 arguments, got 1");
  const CompileResult r = puma("def f(x, y) = x + y\ntask { f(q[1]) <= 1 }\n");
  EXPECT_EQ(messages(r), (std::vector<std::string>{"4:8: 'f' expects 2 arguments, got 1",
                                                   "  note 3:5: 'f' defined here"}));
  EXPECT_EQ(firstError(puma("let p = 1\ntask { p(q) <= 1 }\n")), "'p' is not a function");
  EXPECT_EQ(firstError(puma("def f(x) = x\ntask { f <= 1 }\n")),
            "'f' is a function; call it as f(...)");
}

TEST(Resolve, RecursionReportsTheCycle) {
  const CompileResult r = puma("def f(x) = g(x) + 1\ndef g(x) = f(x) * 2\ntask { f(q[1]) <= 1 }\n");
  EXPECT_EQ(messages(r),
            (std::vector<std::string>{
                "4:12: recursive call of 'f' (f -> g -> f); defs are expanded where they are "
                "called and cannot recurse",
                "  note 3:5: 'f' defined here"}));
  const CompileResult s = puma("let a = b + 1\nlet b = a\ntask { q[1] <= a }\n");
  EXPECT_EQ(messages(s),
            (std::vector<std::string>{"4:9: 'a' is defined in terms of itself (a -> b -> a)",
                                      "  note 3:5: 'a' defined here"}));
}

TEST(Resolve, DefParametersAreLocal) {
  const CompileResult r = puma("def f(x) = x + y\ntask { f(q[1]) <= 1 }\n");
  EXPECT_EQ(firstError(r), "unknown name 'y'");
  EXPECT_EQ(firstError(puma("def f(x, x) = x\ntask { f(1, 2) <= q[1] }\n")),
            "duplicate parameter 'x' in def 'f'");
}

TEST(Shapes, VectorArithmetic) {
  EXPECT_EQ(firstError(puma("let v = [1, 2, 3] + [1, 2]\ntask { q[1] <= 1 }\n")),
            "cannot add a vector of 3 and a vector of 2");
  EXPECT_EQ(firstError(puma("let v = [1, 2, 3] + 1\ntask { q[1] <= 1 }\n")),
            "cannot add a vector of 3 and a scalar");
  EXPECT_EQ(firstError(puma("let v = [1, 2] * [3, 4]\ntask { q[1] <= 1 }\n")),
            "cannot multiply two vectors; use dot(a, b) or cross(a, b)");
  EXPECT_EQ(firstError(puma("let v = 1 / [1, 2]\ntask { q[1] <= 1 }\n")),
            "cannot divide by a vector of 2");
  EXPECT_EQ(firstError(puma("task { position(q) <= 1 }\n")).substr(0, 41),
            "cannot compare a vector of 3 and a scalar");
}

TEST(Shapes, Indexing) {
  EXPECT_EQ(firstError(puma("let v = [1, 2, 3]\ntask { q[1] <= v[4] }\n")),
            "index 4 is out of range for a vector of 3 (elements are numbered 1..3)");
  EXPECT_EQ(firstError(puma("let v = [1, 2, 3]\ntask { q[1] <= v[0] }\n")),
            "index 0 is out of range for a vector of 3 (elements are numbered 1..3)");
  EXPECT_EQ(firstError(puma("task { q[q[1] / 1deg] <= 1 }\n")),
            "an index must be a constant integer, got an expression that depends on the joints");
  EXPECT_EQ(firstError(puma("task { q[1.5] <= 1 }\n")),
            "an index must be a constant integer, got 1.5");
  EXPECT_EQ(firstError(puma("let s = 2\ntask { q[1] <= s[1] }\n")), "a scalar cannot be indexed");
}

TEST(Shapes, MatricesAndFrames) {
  const CompileResult r = puma(
      "let m = [[1, 2], [3, 4]]\n"
      "let v = m * [1, 1]\n"
      "task { q[1] / 1deg <= v[2] + m[1, 2] + z_of(frame(q, 6)) / 1000 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(firstError(puma("let m = [[1, 2], [3]]\ntask { q[1] <= 1 }\n")),
            "row 2 is a vector of 1 but row 1 is a vector of 2; the rows of a matrix have one "
            "length");
  EXPECT_EQ(firstError(puma("task { q[1] <= x_of(frame(q, 7)) }\n")),
            "frame 7 does not exist: the robot's frames are 0 (base) to 6");
  EXPECT_EQ(firstError(puma("task { norm(q[1]) <= 1 }\n")), "norm expects a vector, got a scalar");
  EXPECT_EQ(firstError(puma("task { norm(cross([1, 2], [3, 4])) <= 1 }\n")),
            "cross expects two vectors of 3, got a vector of 2 and a vector of 2");
}

TEST(Units, BareNumberNextToAnAngleIsDegrees) {
  const CompileResult r = puma("param lim = 30\ntask { q[1] <= lim + 15 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_NEAR(evalOutput(r, "task[1]", {0, 0, 0, 0, 0}), -45 * kDeg, 1e-12);
  const CompileResult s = puma("task { q[1] <= 0.5rad and sin(q[2]) <= sin(30) }\n");
  ASSERT_TRUE(s.ok()) << joined(s);
  EXPECT_NEAR(evalOutput(s, "task[1]", {0, 0, 0, 0, 0}), -0.5, 1e-12);
  EXPECT_NEAR(evalOutput(s, "task[2]", {90, 90, 0, 0, 0}), 0.5, 1e-12);
}

TEST(Units, InverseTrigGivesAngles) {
  const CompileResult r = puma("task { q[1] <= asin(0.5) + 10 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_NEAR(evalOutput(r, "task[1]", {0, 0, 0, 0, 0}), -40 * kDeg, 1e-12);
}

TEST(Units, Mismatches) {
  EXPECT_EQ(firstError(puma("task { q[1] + x_of(position(q)) <= 1 }\n")),
            "cannot add an angle and a length");
  EXPECT_EQ(firstError(puma("task { z_of(position(q)) <= 100deg }\n")),
            "cannot compare a length and an angle");
  EXPECT_EQ(firstError(puma("let r = x_of(position(q)) / z_of(position(q))\n"
                            "task { q[1] <= r }\n")),
            "cannot compare an angle and a plain number; multiply the plain number by 1deg or "
            "1rad to say it is an angle");
  EXPECT_EQ(firstError(puma("task { sin(x_of(position(q))) <= 1 }\n")),
            "sin expects an angle, got a length");
  EXPECT_EQ(firstError(puma("task { sin(x_of(position(q)) / z_of(position(q))) <= 1 }\n")),
            "sin expects an angle, got a plain number; multiply it by 1rad if it is in radians");
  EXPECT_EQ(firstError(puma("task { q[1] * q[2] <= 1 }\n")),
            "cannot multiply two angles; divide the angle by 1deg or 1rad to make it a number");
  EXPECT_EQ(firstError(puma("task { sqrt(q[1]) <= 1 }\n")),
            "sqrt expects a number, not an angle; divide the angle by 1deg or 1rad to make it a "
            "number");
  EXPECT_EQ(firstError(puma("task { q[1] ^ 2 <= 1 }\n")),
            "cannot raise an angle to a power; divide the angle by 1deg or 1rad to make it a "
            "number");
  EXPECT_EQ(firstError(puma("task { asin(q[1]) <= 1 }\n")),
            "asin expects a number, not an angle; divide the angle by 1deg or 1rad to make it a "
            "number");
}

TEST(Constants, DomainErrorsAreLocated) {
  EXPECT_EQ(messages(puma("param a = sqrt(-1)\ntask { q[1] <= a }\n"))[0],
            "3:11: sqrt of a negative number (-1)");
  EXPECT_EQ(firstError(puma("param a = 1 / 0\ntask { q[1] <= a }\n")), "division by zero");
  EXPECT_EQ(firstError(puma("param a = log(0)\ntask { q[1] <= a }\n")), "log of a number <= 0 (0)");
  EXPECT_EQ(firstError(puma("param a = asin(2)\ntask { q[1] <= a }\n")),
            "asin of a number outside [-1, 1] (2)");
  EXPECT_EQ(firstError(puma("param a = exp(1000)\ntask { q[1] <= a }\n")),
            "this constant expression is not a finite number (it overflows)");
  EXPECT_EQ(firstError(puma("task { q[1] / 0 <= 1 }\n")), "division by zero");
}

TEST(Constraints, EqualityOnlyInFaults) {
  EXPECT_EQ(firstError(puma("task { q[1] == 10 }\n")),
            "'==' is only allowed in faults; a task or condition is made of inequalities (<=, "
            ">=)");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\nfault f { not (q[1] == 10) }\n")),
            "cannot negate '==' (a != b is not a closed set)");
  EXPECT_EQ(firstError(puma("task { q[1] / 1deg }\n")),
            "expected a constraint (such as 'prox >= t'), got a number");
  EXPECT_EQ(firstError(puma("let c = q[1] <= 1\ntask { q[1] <= 1 }\n")),
            "'<=' makes a constraint, which cannot be used as a number (constraints belong in "
            "task, fault and if conditions)");
}

TEST(Params, MustBeConstant) {
  EXPECT_EQ(firstError(puma("param a = q[1]\ntask { q[1] <= a }\n")),
            "'q' cannot be used in a param (it must not depend on the joints)");
  EXPECT_EQ(firstError(puma("let p = q[1]\nparam a = p\ntask { q[1] <= a }\n")),
            "the value of param 'a' must be a constant; it depends on the joints or time (use a "
            "let)");
}

TEST(Overrides, ScalarVectorAndAngle) {
  const CompileResult r = puma("param lim = 30deg\nparam v = [1, 2]\ntask { q[1] <= lim + v[2] }\n",
                               {"lim=0.5rad", "v=[5, -7]"});
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_NEAR(evalOutput(r, "task[1]", {0, 0, 0, 0, 0}), -(0.5 - 7 * kDeg), 1e-12);
  const CompileResult s = puma("param lim = 30deg\ntask { q[1] <= lim }\n", {"lim=45"});
  ASSERT_TRUE(s.ok()) << joined(s);
  EXPECT_NEAR(evalOutput(s, "task[1]", {0, 0, 0, 0, 0}), -45 * kDeg, 1e-12);
  ASSERT_EQ(s.spec.params.size(), 1u);
  EXPECT_TRUE(s.spec.params[0].overridden);
  EXPECT_NEAR(s.spec.params[0].value[0], 45, 1e-12);  // reported in degrees
}

TEST(Overrides, Errors) {
  const std::string body = "param goal = [1, 2, 3]\ntask { q[1] <= goal[1] }\n";
  EXPECT_EQ(messages(puma(body, {"gola=[1,2,3]"})),
            (std::vector<std::string>{"1:1: unknown param 'gola'; did you mean 'goal'?",
                                      "  note 3:7: 'goal' defined here"}));
  EXPECT_EQ(messages(puma(body, {"goal=[1,2]"})),
            (std::vector<std::string>{"1:6: 'goal' is a vector of 3, but --set gives a vector of 2",
                                      "  note 3:7: 'goal' defined here"}));
  EXPECT_EQ(messages(puma(body, {"goal=[1,,3]"})),
            (std::vector<std::string>{"1:9: expected a number"}));
  EXPECT_EQ(messages(puma(body, {"goal"})),
            (std::vector<std::string>{
                "1:1: expected NAME=VALUE (e.g. --set n_d=14 or --set goal=[1,2,3])"}));
  EXPECT_EQ(messages(puma(body, {"goal=[1,2,3mm]"})),
            (std::vector<std::string>{"1:12: unknown unit 'mm' (only deg and rad)"}));
  EXPECT_EQ(firstError(puma("let p = 1\n" + body, {"p=2"})),
            "'p' is a let, not a param; only params can be set with --set");
  EXPECT_EQ(firstError(puma(body, {"goal=[1,2,3]", "goal=[4,5,6]"})),
            "'goal' is set twice on the command line");
}

TEST(Overrides, Parser) {
  SourceFile f("--set", "m = [[1, 2.5e1], [-3deg, 4rad]]");
  DiagnosticEngine d;
  ParsedOverride po;
  ASSERT_TRUE(parseOverride(f, d, &po));
  EXPECT_EQ(po.name, "m");
  EXPECT_EQ(po.kind, Value::Kind::kMatrix);
  EXPECT_EQ(po.rows, 2u);
  EXPECT_EQ(po.cols, 2u);
  EXPECT_EQ(po.numbers, (std::vector<double>{1, 25, -3, 4}));
  EXPECT_EQ(po.units[2], Unit::kDeg);
  EXPECT_EQ(po.units[3], Unit::kRad);
  SourceFile g("--set", "x=inf");
  EXPECT_FALSE(parseOverride(g, d, &po));
}

TEST(Blocks, GridValidation) {
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\ngrid { n_d = 0 }\n")),
            "'n_d' must be an integer from 1 to 100000 (cells per 360 deg), got 0");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\ngrid { n_d = 2.5 }\n")),
            "'n_d' must be an integer from 1 to 100000 (cells per 360 deg), got 2.5");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\ngrid { containment = fst }\n")),
            "containment must be 'fast' or 'certified'; did you mean 'fast'?");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\ngrid { nd = 3 }\n")),
            "unknown grid setting 'nd'; did you mean 'n_d'?");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\ngrid { split_depth = -1 }\n")),
            "'split_depth' must be an integer from 0 to 30 (bisection depth), got -1");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\ngrid { n_d = q[1] }\n")),
            "'q' cannot be used in a grid setting (it must not depend on the joints)");
}

TEST(Blocks, PathValidation) {
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\npath ft from [1, 2, 3]\n")),
            "the start of path 'ft' must be a constant vector of 5 angles, one per task joint "
            "(1, 2, 3, 4, 5), got a vector of 3");
  const CompileResult r =
      puma("task { q[1] <= 1 }\npath ft from [1rad, 2, 3, 4, 5] snap_max = 3\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_DOUBLE_EQ(r.spec.paths[0].start[0], 1.0);
  EXPECT_NEAR(r.spec.paths[0].start[1], 2 * kDeg, 1e-15);
  EXPECT_EQ(r.spec.paths[0].snap_max_cells, 3.0);
}

TEST(Blocks, MissingRobotForPosition) {
  EXPECT_EQ(firstError(compile("joints 1..3\ntask { z_of(position(q)) >= 0 }\n")),
            "position(...) needs a robot model; add `robot NAME = \"file.yaml\"` to the spec");
  const CompileResult r = compile("joints 1..3\ntask { q[1] + q[2] <= 10 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(r.spec.joints.size(), 3u);
  EXPECT_EQ(r.spec.joints[2].name, "q[3]");
}

TEST(Blocks, FaultErrors) {
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\nfault frozen(j) for j in 1..6\n")),
            "frozen(6): joint 6 is not a task joint (the task joints are 1, 2, 3, 4, 5)");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\nfault frozen(2, 2)\n")),
            "frozen(2,2) freezes joint 2 twice");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\nfault frozen(1)\nfault frozen(1)\n")),
            "fault 'frozen(1)' is declared twice");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\nfault stuck(1)\n")),
            "unknown fault 'stuck': write frozen(j) for a frozen joint, or stuck { constraints } "
            "for a static fault");
}

// Issue 16: chains of names were resolved and lowered by recursion, one call level per link,
// and 10,000 of them overflowed the stack (SIGSEGV). Both orders of declaration compile.
TEST(Chains, TenThousandLetsAndParamsCompile) {
  constexpr int kN = 10000;
  std::string backward, forward = "let a0 = q[1] / 1deg\n", params;
  for (int i = 0; i < kN; ++i) {
    backward += "let a" + std::to_string(i) + " = a" + std::to_string(i + 1) + " + 1\n";
    forward += "let a" + std::to_string(i + 1) + " = a" + std::to_string(i) + " + 1\n";
    params += "param p" + std::to_string(i) + " = p" + std::to_string(i + 1) + " + 1\n";
  }
  backward += "let a" + std::to_string(kN) + " = q[1] / 1deg\ntask { a0 <= 10010 }\n";
  forward += "task { a" + std::to_string(kN) + " <= 10010 }\n";
  params += "param p" + std::to_string(kN) + " = 0\ntask { q[1] / 1deg + 9990 <= p0 }\n";
  for (const std::string& body : {backward, forward, params}) {
    const CompileResult r = puma(body);
    ASSERT_TRUE(r.ok()) << joined(r).substr(0, 2000);
    // util = T where the task holds: q1 <= 10 deg.
    EXPECT_EQ(evalOutput(r, "phi", {9, 0, 0, 0, 0}) <= 0, true);
    EXPECT_EQ(evalOutput(r, "phi", {11, 0, 0, 0, 0}) <= 0, false);
  }
}

// A cycle of 10,000 lets: one error, its path cut to the ends, no stack overflow.
TEST(Chains, LongCycleIsOneShortError) {
  constexpr int kN = 10000;
  std::string body;
  for (int i = 0; i < kN; ++i) {
    body += "let c" + std::to_string(i) + " = c" + std::to_string((i + 1) % kN) + " + 1\n";
  }
  const CompileResult r = puma(body + "task { q[1] <= c0 }\n");
  ASSERT_EQ(r.diags.errorCount(), 1) << joined(r).substr(0, 2000);
  EXPECT_EQ(firstError(r), "'c0' is defined in terms of itself (c0 -> c1 -> c2 -> c3 -> ... (" +
                               std::to_string(kN - 8) +
                               " more) -> c9996 -> c9997 -> c9998 -> "
                               "c9999 -> c0)");
}

// `def f_k(x) = f_(k-1)(f_(k-1)(x))` expanded 2^k copies (k = 26: 60 s, 1.4 GB). The budget
// stops it with one error at the call that set off the expansion.
TEST(Chains, ExponentialDefExpansionIsCutOff) {
  std::string body = "def f0(x) = x + 1deg\n";
  for (int k = 1; k <= 26; ++k) {
    body += "def f" + std::to_string(k) + "(x) = f" + std::to_string(k - 1) + "(f" +
            std::to_string(k - 1) + "(x))\n";
  }
  const CompileResult r = puma(body + "task { f26(q[1]) <= 10deg }\n");
  EXPECT_EQ(messages(r), (std::vector<std::string>{
                             "30:8: expanding this call of 'f26' takes more than 1000000 steps (a "
                             "def is copied wherever it is called, so a def that calls another "
                             "twice doubles the work at every level)"}));
  // Twelve levels (4096 copies) are fine.
  const CompileResult ok = puma(body + "task { f12(q[1]) <= 10deg }\n");
  EXPECT_TRUE(ok.ok()) << joined(ok);
}

// Few steps, many operations: 4x4 products of symbolic frames (about 220 new nodes per let).
TEST(Chains, OperationBudgetStopsAGrowingSpec) {
  std::string body = "let m0 = frame(q, 5)\n";
  for (int i = 0; i < 6000; ++i) {
    const std::string m = "m" + std::to_string(i);
    body += "let m" + std::to_string(i + 1) + " = " + m + " * " + m + " * m0\n";
  }
  const CompileResult r = puma(body + "task { m6000[1, 4] <= 1 }\n");
  ASSERT_EQ(r.diags.errorCount(), 1) << joined(r).substr(0, 2000);
  EXPECT_EQ(firstError(r), "the compiled spec grows to more than 1000000 operations here");
}

TEST(Faults, FrozenTakesJointNames) {
  const CompileResult r = puma(
      "task { q[1] <= 1 }\nfault frozen(elbow)\n"
      "fault frozen(waist, wrist2)\nfault frozen(j) for j in 2..2\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  ASSERT_EQ(r.spec.faults.size(), 3u);
  EXPECT_EQ(r.spec.faults[0].name, "frozen(3)");
  EXPECT_EQ(r.spec.faults[1].name, "frozen(1,5)");
  EXPECT_EQ(r.spec.faults[2].name, "frozen(2)");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\nfault frozen(flange)\n")),
            "frozen(6): joint 6 is not a task joint (the task joints are 1, 2, 3, 4, 5)");
  EXPECT_EQ(firstError(puma("task { q[1] <= 1 }\nfault frozen(jj) for j in 1..2\n")),
            "unknown joint or name 'jj'; did you mean 'j'?");
  EXPECT_EQ(firstError(compile("joints 1..2\ntask { q[1] <= 1 }\nfault frozen(elbow)\n")),
            "unknown name 'elbow'");
}

TEST(Shapes, ComparisonsTakeScalars) {
  EXPECT_EQ(firstError(puma("param goal = [55, -430, 1472]\ntask { position(q) <= goal }\n")),
            "cannot compare a vector of 3 and a vector of 3; a constraint compares numbers: "
            "compare one coordinate, e.g. x_of(a) <= x_of(b), or a distance, e.g. "
            "norm(a - b) <= r");
  EXPECT_EQ(firstError(puma("task { frame(q, 5) >= frame(q, 4) }\n")),
            "cannot compare a 4x4 matrix and a 4x4 matrix; a constraint compares numbers: compare "
            "single elements, e.g. m[1, 4] <= x");
}

TEST(Builtins, TableIsConsistent) {
  for (const Builtin& b : builtins()) {
    EXPECT_EQ(findBuiltin(b.name), &b);
    EXPECT_GE(b.min_args, 1);
    EXPECT_TRUE(b.max_args < 0 || b.max_args >= b.min_args);
    EXPECT_NE(std::string(b.doc), "");
  }
  EXPECT_EQ(arityPhrase(*findBuiltin("min")), "at least 2 arguments");
  EXPECT_EQ(arityPhrase(*findBuiltin("sin")), "1 argument");
}

}  // namespace
}  // namespace lc::lang
