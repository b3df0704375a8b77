#pragma once
// Scalar semantics of every tape operation in double precision: each op's value and local
// partial derivatives written once (OpRule, as CasADi's calculus.hpp writes each operation's
// fcn and der), called by the front end's constant folder (lang/dag.cc, through applyOp) and by
// every double evaluator's loop (runtime/eval/step_rules.h), so a folded constant is bit for
// bit what the evaluators compute. The ops' other facts (arity, domain, ...) are ir/op_table.h.

#include <cmath>
#include <cstdint>

#include "ir/tape.h"
#include "ir/units.h"

namespace lc::runtime {

/// x^n by binary exponentiation (the interval evaluator uses the same multiplication order,
/// so its outward-rounded enclosure contains this value). n < 0 gives 1 / x^-n; x^0 = 1.
inline double powIntValue(double x, int32_t n) {
  uint32_t m = n < 0 ? 0u - static_cast<uint32_t>(n) : static_cast<uint32_t>(n);
  double result = 1.0;
  double base = x;
  bool first = true;
  while (m != 0) {
    if (m & 1u) {
      result = first ? base : result * base;
      first = false;
    }
    m >>= 1;
    if (m != 0) base = base * base;
  }
  return n < 0 ? 1.0 / result : result;
}

/// min and max propagate NaN (an undefined operand makes the result undefined), which also
/// makes them commutative, as the DAG's operand canonicalisation assumes. Ties give a.
inline double minValue(double a, double b) { return a <= b ? a : (b < a ? b : kNaN); }
inline double maxValue(double a, double b) { return a >= b ? a : (b > a ? b : kNaN); }

/// One op's rule: value(a, b, c, raw_b) is op(a, b, c) (`raw_b`: the undecoded b operand, powi's
/// exponent), and partials(a, b, v, raw_b, p) sets p.a, p.b, p.c to d v / d a, b, c where the
/// gradient keeps them (v: the value). Subgradients at kinks are fixed: |x|' = 0 at 0, min/max
/// pass the derivative to the operand the value came from (ties: a), select/gate to the branch
/// taken, none to the condition. Add, sub and neg have no partials: 1 * g and -1 * g are g and
/// -g exactly, so the reverse sweep adds g itself.
template <Op>
struct OpRule;

template <>
struct OpRule<Op::kConst> {
  static double value(double a, double, double, uint32_t) { return a; }
};
template <>
struct OpRule<Op::kVar> {
  static double value(double a, double, double, uint32_t) { return a; }
};
template <>
struct OpRule<Op::kAdd> {
  static double value(double a, double b, double, uint32_t) { return a + b; }
};
template <>
struct OpRule<Op::kSub> {
  static double value(double a, double b, double, uint32_t) { return a - b; }
};
template <>
struct OpRule<Op::kMul> {
  static double value(double a, double b, double, uint32_t) { return a * b; }
  template <typename P>
  static void partials(double a, double b, double, uint32_t, P& p) {
    p = {b, a, 0};
  }
};
template <>
struct OpRule<Op::kDiv> {
  static double value(double a, double b, double, uint32_t) { return a / b; }
  template <typename P>
  static void partials(double, double b, double v, uint32_t, P& p) {
    p = {1.0 / b, -v / b, 0};
  }
};
template <>
struct OpRule<Op::kNeg> {
  static double value(double a, double, double, uint32_t) { return -a; }
};
template <>
struct OpRule<Op::kSqr> {
  static double value(double a, double, double, uint32_t) { return a * a; }
  template <typename P>
  static void partials(double a, double, double, uint32_t, P& p) {
    p.a = 2 * a;
  }
};
template <>
struct OpRule<Op::kPowInt> {
  static double value(double a, double, double, uint32_t raw_b) {
    return powIntValue(a, static_cast<int32_t>(raw_b));
  }
  template <typename P>
  static void partials(double a, double, double, uint32_t raw_b, P& p) {
    const auto n = static_cast<int32_t>(raw_b);
    p.a = n == 0 ? 0.0 : n * powIntValue(a, n - 1);
  }
};
template <>
struct OpRule<Op::kPow> {
  static double value(double a, double b, double, uint32_t) { return std::pow(a, b); }
  template <typename P>
  static void partials(double a, double b, double v, uint32_t, P& p) {
    p = {b * std::pow(a, b - 1), v == 0 ? 0.0 : v * std::log(a), 0};
  }
};
template <>
struct OpRule<Op::kSqrt> {
  static double value(double a, double, double, uint32_t) { return std::sqrt(a); }
  template <typename P>
  static void partials(double, double, double v, uint32_t, P& p) {
    p.a = 0.5 / v;
  }
};
template <>
struct OpRule<Op::kExp> {
  static double value(double a, double, double, uint32_t) { return std::exp(a); }
  template <typename P>
  static void partials(double, double, double v, uint32_t, P& p) {
    p.a = v;
  }
};
template <>
struct OpRule<Op::kLog> {
  static double value(double a, double, double, uint32_t) { return std::log(a); }
  template <typename P>
  static void partials(double a, double, double, uint32_t, P& p) {
    p.a = 1.0 / a;
  }
};
template <>
struct OpRule<Op::kSin> {
  static double value(double a, double, double, uint32_t) { return std::sin(a); }
  template <typename P>
  static void partials(double a, double, double, uint32_t, P& p) {
    p.a = std::cos(a);
  }
};
template <>
struct OpRule<Op::kCos> {
  static double value(double a, double, double, uint32_t) { return std::cos(a); }
  template <typename P>
  static void partials(double a, double, double, uint32_t, P& p) {
    p.a = -std::sin(a);
  }
};
template <>
struct OpRule<Op::kTan> {
  static double value(double a, double, double, uint32_t) { return std::tan(a); }
  template <typename P>
  static void partials(double, double, double v, uint32_t, P& p) {
    p.a = 1 + v * v;
  }
};
template <>
struct OpRule<Op::kAsin> {
  static double value(double a, double, double, uint32_t) { return std::asin(a); }
  template <typename P>
  static void partials(double a, double, double, uint32_t, P& p) {
    p.a = 1 / std::sqrt(1 - a * a);
  }
};
template <>
struct OpRule<Op::kAcos> {
  static double value(double a, double, double, uint32_t) { return std::acos(a); }
  template <typename P>
  static void partials(double a, double, double, uint32_t, P& p) {
    p.a = -1 / std::sqrt(1 - a * a);
  }
};
template <>
struct OpRule<Op::kAtan> {
  static double value(double a, double, double, uint32_t) { return std::atan(a); }
  template <typename P>
  static void partials(double a, double, double, uint32_t, P& p) {
    p.a = 1 / (1 + a * a);
  }
};
template <>
struct OpRule<Op::kAtan2> {  // atan2(a, b) = atan2(y, x)
  static double value(double a, double b, double, uint32_t) { return std::atan2(a, b); }
  template <typename P>
  static void partials(double a, double b, double, uint32_t, P& p) {
    const double r2 = b * b + a * a;
    p = {b / r2, -a / r2, 0};
  }
};
template <>
struct OpRule<Op::kAbs> {
  static double value(double a, double, double, uint32_t) { return std::fabs(a); }
  template <typename P>
  static void partials(double a, double, double, uint32_t, P& p) {
    p.a = a > 0 ? 1.0 : a < 0 ? -1.0 : 0.0;
  }
};
template <>
struct OpRule<Op::kMin> {
  static double value(double a, double b, double, uint32_t) { return minValue(a, b); }
  template <typename P>
  static void partials(double a, double b, double, uint32_t, P& p) {
    const bool first = a <= b;
    p = {first ? 1.0 : 0.0, first ? 0.0 : 1.0, 0};
  }
};
template <>
struct OpRule<Op::kMax> {
  static double value(double a, double b, double, uint32_t) { return maxValue(a, b); }
  template <typename P>
  static void partials(double a, double b, double, uint32_t, P& p) {
    const bool first = a >= b;
    p = {first ? 1.0 : 0.0, first ? 0.0 : 1.0, 0};
  }
};
template <>
struct OpRule<Op::kSelect> {
  static double value(double a, double b, double c, uint32_t) { return a <= 0 ? b : c; }
  template <typename P>
  static void partials(double a, double, double, uint32_t, P& p) {
    const bool then = a <= 0;
    p = {0, then ? 1.0 : 0.0, then ? 0.0 : 1.0};
  }
};
template <>
struct OpRule<Op::kGate> {
  static double value(double a, double b, double, uint32_t) { return a <= 0 ? b : -kInf; }
  template <typename P>
  static void partials(double a, double, double, uint32_t, P& p) {
    p = {0, a <= 0 ? 1.0 : 0.0, 0};
  }
};

/// out = op(a, b, c); `raw_b` is the undecoded b operand (kPowInt's exponent).
inline double applyOp(Op op, double a, double b, double c, uint32_t raw_b) {
  switch (op) {
#define LC_APPLY_CASE(op, ...) \
  case Op::op:                 \
    return OpRule<Op::op>::value(a, b, c, raw_b);
    LC_IR_OPS(LC_APPLY_CASE)
#undef LC_APPLY_CASE
  }
  return kNaN;
}

}  // namespace lc::runtime
