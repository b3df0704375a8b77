#pragma once
// Scalar semantics of every tape operation in double precision, shared by the value and
// gradient evaluators (runtime/eval/tape_eval.cc) and the front end's constant folder
// (lang/dag.cc), so a folded constant is bit-for-bit what the evaluator would have computed.
// The ops' other facts (arity, domain, ...) are ir/op_table.h.

#include <cmath>
#include <cstdint>
#include <limits>

#include "ir/tape.h"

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
inline double minValue(double a, double b) {
  return a <= b ? a : (b < a ? b : std::numeric_limits<double>::quiet_NaN());
}
inline double maxValue(double a, double b) {
  return a >= b ? a : (b > a ? b : std::numeric_limits<double>::quiet_NaN());
}

/// out = op(a, b, c); `raw_b` is the undecoded b operand (kPowInt's exponent).
inline double applyOp(Op op, double a, double b, double c, uint32_t raw_b) {
  switch (op) {
    case Op::kConst:
    case Op::kVar: return a;
    case Op::kAdd: return a + b;
    case Op::kSub: return a - b;
    case Op::kMul: return a * b;
    case Op::kDiv: return a / b;
    case Op::kNeg: return -a;
    case Op::kSqr: return a * a;
    case Op::kPowInt: return powIntValue(a, static_cast<int32_t>(raw_b));
    case Op::kPow: return std::pow(a, b);
    case Op::kSqrt: return std::sqrt(a);
    case Op::kExp: return std::exp(a);
    case Op::kLog: return std::log(a);
    case Op::kSin: return std::sin(a);
    case Op::kCos: return std::cos(a);
    case Op::kTan: return std::tan(a);
    case Op::kAsin: return std::asin(a);
    case Op::kAcos: return std::acos(a);
    case Op::kAtan: return std::atan(a);
    case Op::kAtan2: return std::atan2(a, b);
    case Op::kAbs: return std::fabs(a);
    case Op::kMin: return minValue(a, b);
    case Op::kMax: return maxValue(a, b);
    case Op::kSelect: return a <= 0 ? b : c;
    case Op::kGate: return a <= 0 ? b : -std::numeric_limits<double>::infinity();
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace lc::runtime
