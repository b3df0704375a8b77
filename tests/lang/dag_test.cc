// The expression DAG: sharing, folding, identities, emission order and dead code,
// substitution and dependency queries.

#include "lang/dag.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "ir/scalar_ops.h"
#include "runtime/eval/tape_eval.h"

namespace lc::lang {
namespace {

using runtime::Op;

TEST(Dag, StructurallyEqualNodesAreShared) {
  Dag d;
  const NodeId x = d.variable(0), y = d.variable(1);
  EXPECT_EQ(d.variable(0), x);
  EXPECT_EQ(d.constant(2.5), d.constant(2.5));
  EXPECT_NE(d.constant(0.0), d.constant(-0.0));  // distinct bit patterns stay distinct
  const NodeId s1 = d.unary(Op::kSin, x);
  EXPECT_EQ(d.unary(Op::kSin, x), s1);
  EXPECT_EQ(d.binary(Op::kAdd, x, y), d.binary(Op::kAdd, y, x));  // commutative: canonical order
  EXPECT_EQ(d.binary(Op::kMul, s1, y), d.binary(Op::kMul, y, s1));
  EXPECT_EQ(d.binary(Op::kMin, x, y), d.binary(Op::kMin, y, x));
  EXPECT_EQ(d.binary(Op::kMax, x, y), d.binary(Op::kMax, y, x));
  EXPECT_NE(d.binary(Op::kSub, x, y), d.binary(Op::kSub, y, x));
  EXPECT_NE(d.binary(Op::kAtan2, x, y), d.binary(Op::kAtan2, y, x));
  EXPECT_EQ(d.powInt(x, 3), d.powInt(x, 3));
  EXPECT_NE(d.powInt(x, 3), d.powInt(x, 4));
}

TEST(Dag, ConstantsFoldOnlyToFiniteValues) {
  Dag d;
  double v = 0;
  EXPECT_TRUE(d.isConstant(d.binary(Op::kAdd, d.constant(2), d.constant(3)), &v));
  EXPECT_EQ(v, 5);
  EXPECT_TRUE(d.isConstant(d.unary(Op::kCos, d.constant(0)), &v));
  EXPECT_EQ(v, 1);
  EXPECT_TRUE(d.isConstant(d.powInt(d.constant(2), -2), &v));
  EXPECT_EQ(v, 0.25);
  EXPECT_TRUE(d.isConstant(d.binary(Op::kAtan2, d.constant(1), d.constant(1)), &v));
  EXPECT_EQ(v, std::atan2(1.0, 1.0));
  // sqrt(-1), log(0), 1/0: kept as nodes so the compiler can report them.
  const NodeId bad_sqrt = d.unary(Op::kSqrt, d.constant(-1));
  EXPECT_FALSE(d.isConstant(bad_sqrt));
  EXPECT_EQ(d.op(bad_sqrt), Op::kSqrt);
  EXPECT_FALSE(d.isConstant(d.unary(Op::kLog, d.constant(0))));
  EXPECT_FALSE(d.isConstant(d.binary(Op::kDiv, d.constant(1), d.constant(0))));
  // A failed gate is -inf: not folded either.
  EXPECT_FALSE(d.isConstant(d.binary(Op::kGate, d.constant(1), d.constant(2))));
}

TEST(Dag, TrivialIdentitiesSimplify) {
  Dag d;
  const NodeId x = d.variable(0);
  const NodeId zero = d.constant(0), one = d.constant(1);
  EXPECT_EQ(d.binary(Op::kAdd, x, zero), x);
  EXPECT_EQ(d.binary(Op::kAdd, zero, x), x);
  EXPECT_EQ(d.binary(Op::kSub, x, zero), x);
  EXPECT_EQ(d.binary(Op::kMul, one, x), x);
  EXPECT_EQ(d.binary(Op::kDiv, x, one), x);
  EXPECT_EQ(d.unary(Op::kNeg, d.unary(Op::kNeg, x)), x);
  EXPECT_EQ(d.powInt(x, 1), x);
  EXPECT_TRUE(d.isConstant(d.powInt(x, 0)));
  EXPECT_EQ(d.op(d.binary(Op::kSub, zero, x)), Op::kNeg);
  // x * 0 -> 0 only when x is known finite: sin(x) is, 1/x and log(x) are not.
  const NodeId s = d.unary(Op::kSin, x);
  double v = -1;
  EXPECT_TRUE(d.isConstant(d.binary(Op::kMul, s, zero), &v));
  EXPECT_EQ(v, 0);
  EXPECT_TRUE(d.isConstant(d.binary(Op::kMul, zero, d.binary(Op::kMul, s, d.constant(432)))));
  EXPECT_TRUE(d.isConstant(d.binary(Op::kMul, x, zero)));  // variables are finite reals
  EXPECT_FALSE(d.isConstant(d.binary(Op::kMul, d.binary(Op::kDiv, one, x), zero)));
  EXPECT_FALSE(d.isConstant(d.binary(Op::kMul, d.unary(Op::kLog, x), zero)));
  // Constant exponents of pow become integer powers.
  EXPECT_EQ(d.binary(Op::kPow, x, d.constant(3)), d.powInt(x, 3));
  EXPECT_EQ(d.binary(Op::kPow, x, one), x);
}

TEST(Dag, NegationsMoveOutOfProductsAndIntoDifferences) {
  Dag d;
  const NodeId x = d.variable(0), y = d.variable(1);
  const NodeId nx = d.unary(Op::kNeg, x), ny = d.unary(Op::kNeg, y);
  EXPECT_EQ(d.binary(Op::kMul, nx, y), d.unary(Op::kNeg, d.binary(Op::kMul, x, y)));
  EXPECT_EQ(d.binary(Op::kMul, nx, ny), d.binary(Op::kMul, x, y));
  EXPECT_EQ(d.binary(Op::kDiv, x, ny), d.unary(Op::kNeg, d.binary(Op::kDiv, x, y)));
  EXPECT_EQ(d.binary(Op::kAdd, x, ny), d.binary(Op::kSub, x, y));
  EXPECT_EQ(d.binary(Op::kAdd, nx, y), d.binary(Op::kSub, y, x));
  EXPECT_EQ(d.binary(Op::kSub, x, ny), d.binary(Op::kAdd, x, y));
  EXPECT_EQ(d.op(d.binary(Op::kSub, nx, y)), Op::kSub);  // -x - y: kept (sign of zero)
  // Values agree bit for bit with the unrewritten expression.
  const NodeId f = d.binary(Op::kAdd, d.binary(Op::kMul, nx, y), d.binary(Op::kDiv, ny, x));
  const std::vector<NodeId> outs = {f};
  const std::vector<std::string> names = {"f"}, vars = {"x", "y"};
  const runtime::Tape t = d.emit(outs, names, 2, vars);
  runtime::ValueEvaluator ve(t);
  for (double a : {0.3, -2.0, 5.5}) {
    for (double b : {1.7, -0.25}) {
      double v;
      ve.eval(std::vector<double>{a, b}, {&v, 1});
      EXPECT_EQ(v, (-a) * b + (-b) / a);
    }
  }
}

TEST(Dag, SelectWithAConstantConditionPicksItsBranch) {
  Dag d;
  const NodeId x = d.variable(0), y = d.variable(1);
  EXPECT_EQ(d.select(d.constant(-1), x, y), x);
  EXPECT_EQ(d.select(d.constant(0), x, y), x);
  EXPECT_EQ(d.select(d.constant(2), x, y), y);
  EXPECT_EQ(d.select(x, y, y), y);
  EXPECT_EQ(d.op(d.select(x, x, y)), Op::kSelect);
  EXPECT_EQ(d.binary(Op::kGate, d.constant(-3), y), y);
}

TEST(Dag, EmitKeepsReachableNodesInDependencyOrderWithPooledConstants) {
  Dag d;
  const NodeId x = d.variable(0), y = d.variable(1);
  const uint32_t o = d.addOrigin({"specs/a.lc:2:3", "sin(q[1])"});
  const NodeId dead = d.unary(Op::kExp, y);
  const NodeId s = d.unary(Op::kSin, x, o);
  const NodeId k = d.constant(3);
  const NodeId f = d.binary(Op::kMul, d.binary(Op::kAdd, s, k), d.binary(Op::kSub, s, k));
  (void)dead;
  const std::vector<NodeId> outs = {f, s};
  const std::vector<std::string> names = {"f", "s"};
  const std::vector<std::string> vars = {"q[1]", "q[2]"};
  const runtime::Tape t = d.emit(outs, names, 2, vars);
  EXPECT_EQ(t.code.size(), 6u);  // x, sin, 3, add, sub, mul (no y, no exp)
  EXPECT_EQ(t.constants.size(), 1u);
  for (uint32_t i = 0; i < t.code.size(); ++i) {
    EXPECT_EQ(t.code[i].out, i);
    const int n = runtime::operandCount(t.code[i].op);
    if (n > 0) {
      EXPECT_LT(t.code[i].a, i);
    }
    if (n > 1) {
      EXPECT_LT(t.code[i].b, i);
    }
  }
  ASSERT_EQ(t.origins.size(), 1u);
  EXPECT_EQ(t.origins[0].where, "specs/a.lc:2:3");
  EXPECT_EQ(t.origin[t.outputs[1]], 0u);
  runtime::ValueEvaluator ve(t);
  double out[2];
  ve.eval(std::vector<double>{0.4, 9.0}, out);
  EXPECT_DOUBLE_EQ(out[0], (std::sin(0.4) + 3) * (std::sin(0.4) - 3));
  EXPECT_EQ(out[1], std::sin(0.4));
}

TEST(Dag, SubstituteReplacesAVariableAndRefolds) {
  Dag d;
  const NodeId q = d.variable(0), t = d.variable(1);
  const NodeId f = d.binary(Op::kSub, d.binary(Op::kMul, d.constant(2), t), d.unary(Op::kCos, q));
  const NodeId only_t = d.binary(Op::kAdd, d.unary(Op::kSin, t), d.constant(1));
  EXPECT_TRUE(d.dependsOn(f, 0));
  EXPECT_TRUE(d.dependsOn(f, 1));
  EXPECT_FALSE(d.dependsOn(only_t, 0));
  const NodeId g = d.substitute(f, 1, 0.0);  // 2*0 - cos q = -cos q
  EXPECT_FALSE(d.dependsOn(g, 1));
  EXPECT_EQ(d.op(g), Op::kNeg);
  EXPECT_EQ(d.operands(g)[0], d.unary(Op::kCos, q));
  double v;
  EXPECT_TRUE(d.isConstant(d.substitute(only_t, 1, 0.0), &v));
  EXPECT_EQ(v, 1);
  EXPECT_EQ(d.substitute(d.unary(Op::kCos, q), 1, 5.0), d.unary(Op::kCos, q));  // unchanged: shared
  // Selects re-decide with a constant condition.
  const NodeId sel = d.select(d.binary(Op::kSub, t, d.constant(0.5)), q, d.unary(Op::kSin, q));
  EXPECT_EQ(d.substitute(sel, 1, 0.0), q);
}

TEST(Dag, DependsOnHandlesManyVariables) {
  Dag d;
  NodeId sum = d.variable(70);
  sum = d.binary(Op::kAdd, sum, d.variable(63));
  EXPECT_TRUE(d.dependsOn(sum, 70));
  EXPECT_TRUE(d.dependsOn(sum, 63));
  EXPECT_FALSE(d.dependsOn(sum, 64));
  EXPECT_FALSE(d.dependsOn(sum, 5));
}

}  // namespace
}  // namespace lc::lang

namespace lc::lang {
namespace {

/// A random expression tree evaluated two ways: directly in doubles with the evaluator's scalar
/// semantics, and through the DAG (sharing, folding, identities, negation pushing), emit and
/// the value evaluator. Every rewrite must preserve values exactly. (x + 0 -> x, 0 - x -> -x
/// and x * 0 -> 0 may flip the sign of a zero, which atan2 and 1/x can see: the leaves avoid
/// exact zeros, the identities have their own test above.)
struct RandomExpr {
  std::mt19937_64 rng;
  Dag dag;
  std::vector<double> x;

  struct Built {
    NodeId node;
    double value;
  };

  Built leaf() {
    const int k = std::uniform_int_distribution<int>(0, 5)(rng);
    if (k < 3) return {dag.variable(static_cast<uint32_t>(k)), x[k]};
    static constexpr double kConsts[] = {0.5, 1.0, -1.0, 2.5};
    const double c = kConsts[std::uniform_int_distribution<int>(0, 3)(rng)];
    return {dag.constant(c), c};
  }

  Built build(int depth) {
    if (depth == 0 || std::uniform_int_distribution<int>(0, 4)(rng) == 0) return leaf();
    static constexpr Op kUnary[] = {Op::kNeg, Op::kSqr, Op::kSqrt, Op::kExp,  Op::kLog,  Op::kSin,
                                    Op::kCos, Op::kTan, Op::kAsin, Op::kAcos, Op::kAtan, Op::kAbs};
    static constexpr Op kBinary[] = {Op::kAdd,   Op::kSub, Op::kMul, Op::kDiv,
                                     Op::kAtan2, Op::kMin, Op::kMax, Op::kGate};
    const int kind = std::uniform_int_distribution<int>(0, 9)(rng);
    if (kind < 3) {
      const Op op = kUnary[std::uniform_int_distribution<int>(0, 11)(rng)];
      const Built a = build(depth - 1);
      return {dag.unary(op, a.node), runtime::applyOp(op, a.value, 0, 0, 0)};
    }
    if (kind < 8) {
      const Op op = kBinary[std::uniform_int_distribution<int>(0, 7)(rng)];
      const Built a = build(depth - 1), b = build(depth - 1);
      return {dag.binary(op, a.node, b.node), runtime::applyOp(op, a.value, b.value, 0, 0)};
    }
    if (kind == 8) {
      const int n = std::uniform_int_distribution<int>(-3, 4)(rng);
      const Built a = build(depth - 1);
      return {dag.powInt(a.node, n), runtime::powIntValue(a.value, n)};
    }
    const Built c = build(depth - 1), t = build(depth - 1), e = build(depth - 1);
    return {dag.select(c.node, t.node, e.node), c.value <= 0 ? t.value : e.value};
  }
};

TEST(Dag, SimplifiedTapesComputeExactlyWhatTheExpressionsSay) {
  int compared = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    RandomExpr r{std::mt19937_64(trial), Dag(), {}};
    std::uniform_real_distribution<double> u(-3, 3);
    r.x = {u(r.rng), u(r.rng), trial % 5 == 0 ? 1.0 : u(r.rng)};
    const RandomExpr::Built e = r.build(6);
    const std::vector<NodeId> outs = {e.node};
    const std::vector<std::string> names = {"f"}, vars = {"a", "b", "c"};
    const runtime::Tape t = r.dag.emit(outs, names, 3, vars);
    runtime::ValueEvaluator ve(t);
    double v;
    ve.eval(r.x, {&v, 1});
    if (std::isnan(e.value)) {
      EXPECT_TRUE(std::isnan(v)) << "trial " << trial << "\n" << t.dump();
    } else {
      EXPECT_EQ(v, e.value) << "trial " << trial << "\n" << t.dump();
    }
    ++compared;
  }
  EXPECT_EQ(compared, 3000);
}

}  // namespace
}  // namespace lc::lang
