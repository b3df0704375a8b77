// The time-free reduction (docs/semantics.md 2): util and phi against hand computation, and the
// uses of t that are rejected.

#include "lang/time_reduction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/lang/compile_helpers.h"

namespace lc::lang {
namespace {

using testing::compile;
using testing::evalOutput;
using testing::firstError;
using testing::joined;
using testing::kPumaHeader;

constexpr double kDeg = std::numbers::pi / 180;

TEST(TimeReduction, ProgressLiteralGivesFOverA) {
  // 2t <= q1/1deg / 100  <=>  t <= q1[deg] / 200; T = 1.
  const CompileResult r = compile(kPumaHeader + "task { 2 * t <= q[1] / 1deg / 100 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_NEAR(evalOutput(r, "util", {50, 0, 0, 0, 0}), 0.25, 1e-12);
  EXPECT_NEAR(evalOutput(r, "util", {150, 0, 0, 0, 0}), 0.75, 1e-12);
  EXPECT_NEAR(evalOutput(r, "util", {250, 0, 0, 0, 0}), 1.0, 1e-12);  // clipped to T
  // Negative: the literal fails at t = 0 (outside FCT).
  EXPECT_LT(evalOutput(r, "util", {-10, 0, 0, 0, 0}), 0);
  // phi is h(q, 0) = -q1[deg] / 100.
  EXPECT_NEAR(evalOutput(r, "phi", {50, 0, 0, 0, 0}), -0.5, 1e-12);
}

TEST(TimeReduction, LiteralWithoutTimeGivesHorizonOrMinusInfinity) {
  const CompileResult r = compile(kPumaHeader +
                                  "settings { horizon = 3 }\n"
                                  "task { q[1] <= 10 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(evalOutput(r, "util", {0, 0, 0, 0, 0}), 3.0);
  EXPECT_EQ(evalOutput(r, "util", {20, 0, 0, 0, 0}), -std::numeric_limits<double>::infinity());
  EXPECT_NEAR(evalOutput(r, "phi", {20, 0, 0, 0, 0}), 10 * kDeg, 1e-12);
}

TEST(TimeReduction, AndIsMinOrIsMax) {
  // util = min(max(q1/100, q2/50), T) over the literals (degrees as plain numbers).
  const CompileResult r = compile(kPumaHeader +
                                  "let a = q[1] / 1deg / 100\n"
                                  "let b = q[2] / 1deg / 50\n"
                                  "task {\n"
                                  "  a >= t or b >= t\n"
                                  "  q[3] <= 90\n"
                                  "}\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_NEAR(evalOutput(r, "util", {30, 20, 0, 0, 0}), 0.4, 1e-12);
  EXPECT_NEAR(evalOutput(r, "util", {60, 20, 0, 0, 0}), 0.6, 1e-12);
  EXPECT_EQ(evalOutput(r, "util", {60, 20, 100, 0, 0}), -std::numeric_limits<double>::infinity());
  // phi = max(min(-a, -b), q3 - 90deg)
  EXPECT_NEAR(evalOutput(r, "phi", {30, 20, 0, 0, 0}), std::max(std::min(-0.3, -0.4), -90 * kDeg),
              1e-12);
}

TEST(TimeReduction, HorizonScalesTheClip) {
  const CompileResult r = compile(kPumaHeader +
                                  "settings { horizon = 0.5 }\n"
                                  "task { q[1] / 1deg / 100 >= t }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_NEAR(evalOutput(r, "util", {30, 0, 0, 0, 0}), 0.3, 1e-12);
  EXPECT_NEAR(evalOutput(r, "util", {80, 0, 0, 0, 0}), 0.5, 1e-12);
}

// docs/semantics.md 9 "When": any use of t other than a progress literal makes the spec
// time-extended; the tape then has t as its last variable and each literal says how it uses t.
TEST(TimeMode, NonlinearTimeMakesTheSpecTimeExtended) {
  const CompileResult r = compile(kPumaHeader + "task { q[1] / 1deg >= t * t }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_TRUE(r.spec.time.extended);
  EXPECT_EQ(r.spec.time.reason,
            "the task's 'q[1] / 1deg >= t * t' uses t other than as a progress constraint");
  EXPECT_EQ(r.spec.tape.n_vars, 6u);
  EXPECT_EQ(r.spec.time.n_t, r.spec.grid.n_d);  // the default: n_t = n_d
  const auto& lit = r.spec.task.nodes[r.spec.task.root];
  EXPECT_EQ(lit.time, runtime::Formula::TimeUse::kVarying);
}

// Decision (docs/semantics.md 9): with one n_d per joint, n_t defaults to the largest.
TEST(TimeMode, NtDefaultsToTheLargestPerJointNd) {
  CompileResult r = compile(kPumaHeader +
                            "task { q[1] / 1deg >= t * t }\n"
                            "grid { n_d = [8, 14, 10, 6, 6] }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_TRUE(r.spec.time.extended);
  EXPECT_EQ(r.spec.time.n_t, 14);
  r = compile(kPumaHeader +
              "task { q[1] / 1deg >= t * t }\n"
              "grid { n_d = [8, 14, 10, 6, 6]  n_t = 5 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(r.spec.time.n_t, 5);
}

TEST(TimeMode, LowerBoundOnTimeMakesTheSpecTimeExtended) {
  const CompileResult r = compile(kPumaHeader + "task { q[1] / 1deg <= t }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(r.spec.time.reason, "the task's 'q[1] / 1deg <= t' bounds t from below");
  // not (prox >= t) is prox < t: a lower bound too.
  const CompileResult s = compile(kPumaHeader + "task { not (q[1] / 1deg >= t) }\n");
  ASSERT_TRUE(s.ok()) << joined(s);
  EXPECT_TRUE(s.spec.time.extended);
}

TEST(TimeMode, TimeInAFaultMakesTheSpecTimeExtended) {
  const CompileResult r = compile(kPumaHeader +
                                  "task { q[1] <= 10 }\n"
                                  "fault late { q[2] / 1deg <= t }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_EQ(r.spec.time.reason, "fault late's 'q[2] / 1deg <= t' uses t");
}

TEST(TimeMode, ProgressOnlyIsTimeFreeUnlessNtIsSet) {
  const std::string task = "task { q[1] / 1deg / 100 >= t }\n";
  const CompileResult r = compile(kPumaHeader + task);
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_FALSE(r.spec.time.extended);
  EXPECT_EQ(r.spec.tape.n_vars, 5u);
  const CompileResult g = compile(kPumaHeader + task + "grid { n_d = 12  n_t = 7 }\n");
  ASSERT_TRUE(g.ok()) << joined(g);
  EXPECT_TRUE(g.spec.time.extended);
  EXPECT_EQ(g.spec.time.n_t, 7);
  EXPECT_EQ(g.spec.time.reason, "the grid sets n_t = 7");
  const auto& lit = g.spec.task.nodes[g.spec.task.root];
  EXPECT_EQ(lit.time, runtime::Formula::TimeUse::kProgress);
  EXPECT_DOUBLE_EQ(lit.slope, 1.0);
  const CompileResult s = compile(kPumaHeader + task, {"n_t=4"});
  ASSERT_TRUE(s.ok()) << joined(s);
  EXPECT_EQ(s.spec.time.n_t, 4);
  EXPECT_EQ(s.spec.time.reason, "--set n_t=4");
}

TEST(TimeReduction, ConstantConstraintWarns) {
  const CompileResult r = compile(kPumaHeader + "task { 1 <= 2\n q[1] <= 10 }\n");
  ASSERT_TRUE(r.ok()) << joined(r);
  ASSERT_FALSE(r.diags.all().empty());
  EXPECT_EQ(r.diags.all()[0].severity, Severity::kWarning);
  EXPECT_EQ(r.diags.all()[0].message,
            "this constraint does not depend on q or t: it is always true");
  EXPECT_EQ(r.spec.task.nodes[r.spec.task.root].kind, runtime::Formula::Kind::kLiteral);
}

TEST(TimeReduction, LinearDecomposition) {
  Dag dag;
  const NodeId t = dag.variable(2), x = dag.variable(0);
  // 3 * (t - x) / 2 + x  =  1.5 t - 0.5 x
  const NodeId h = dag.binary(runtime::Op::kAdd,
                              dag.binary(runtime::Op::kDiv,
                                         dag.binary(runtime::Op::kMul, dag.constant(3),
                                                    dag.binary(runtime::Op::kSub, t, x)),
                                         dag.constant(2)),
                              x);
  const auto lin = linearInTime(dag, h, 2);
  ASSERT_TRUE(lin.has_value());
  EXPECT_DOUBLE_EQ(lin->slope, 1.5);
  EXPECT_FALSE(dag.dependsOn(lin->rest, 2));
  EXPECT_FALSE(linearInTime(dag, dag.unary(runtime::Op::kSin, t), 2).has_value());
}

// Issue 16: linearInTime recursed once per node, so a chain of 100,000 lets adding to t
// overflowed the stack; and a node used twice (a2 = a1 + a1) was decomposed twice per level,
// 2^depth work. A million-node chain and a 200-level doubling both decompose.
TEST(TimeReduction, LinearDecompositionOfDeepAndSharedChains) {
  Dag dag;
  const NodeId t = dag.variable(2), x = dag.variable(0);
  NodeId h = t;
  for (int i = 0; i < 1000000; ++i) h = dag.binary(runtime::Op::kAdd, h, x);  // t + 10^6 x
  const auto lin = linearInTime(dag, h, 2);
  ASSERT_TRUE(lin.has_value());
  EXPECT_EQ(lin->slope, 1.0);
  EXPECT_FALSE(dag.dependsOn(lin->rest, 2));
  NodeId d = dag.binary(runtime::Op::kSub, t, x);
  for (int i = 0; i < 200; ++i) d = dag.binary(runtime::Op::kAdd, d, d);  // 2^200 (t - x)
  const auto twice = linearInTime(dag, d, 2);
  ASSERT_TRUE(twice.has_value());
  EXPECT_EQ(twice->slope, std::ldexp(1.0, 200));
}

}  // namespace
}  // namespace lc::lang
