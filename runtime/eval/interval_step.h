#pragma once
// The natural interval extension of one tape operation, shared by IntervalEvaluator
// (runtime/eval/interval_eval.cc) and the affine evaluator's interval fallback (affine_eval.cc),
// so both apply the same enclosure and domain rules.

#include <limits>

#include "ir/tape.h"
#include "runtime/eval/interval.h"

namespace lc::runtime {

/// True if the op may leave its domain (ir/op_table.h Domain) somewhere over the operand
/// enclosures a, b (n: powi's exponent); `v` is the op's enclosure (tan: entire() when a pole
/// may lie in the box).
inline bool mayLeaveDomain(Domain d, Interval a, Interval b, int32_t n, Interval v) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  switch (d) {
    case Domain::kAll:
      return false;
    case Domain::kNonZeroB:
      return b.lo <= 0 && b.hi >= 0;
    case Domain::kNonNegativeA:
      return a.lo < 0;
    case Domain::kPositiveA:
      return a.lo <= 0;
    case Domain::kUnitA:
      return a.lo < -1 || a.hi > 1;
    case Domain::kPowBase:
      return a.lo < 0 || (a.lo == 0 && b.lo <= 0);
    case Domain::kPowIntBase:
      return n < 0 && a.lo <= 0 && a.hi >= 0;
    case Domain::kNoPole:
      return v.lo == -kInf && v.hi == kInf;
  }
  return true;
}

/// Natural interval extension of one tape operation (everything but kConst and kVar, whose
/// storage differs between evaluators) over its operands' enclosures.
inline Interval intervalOpValue(const Instr& in, const Interval* s) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int n = operandCount(in.op);
  const Interval a = n > 0 ? s[in.a] : Interval();
  const Interval b = n > 1 ? s[in.b] : Interval();
  switch (in.op) {
    case Op::kConst:
    case Op::kVar:
      break;
    case Op::kAdd:
      return a + b;
    case Op::kSub:
      return a - b;
    case Op::kMul:
      return a * b;
    case Op::kDiv:
      return a / b;
    case Op::kNeg:
      return -a;
    case Op::kSqr:
      return sqr(a);
    case Op::kPowInt:
      return powInt(a, static_cast<int32_t>(in.b));
    case Op::kPow:
      return pow(a, b);
    case Op::kSqrt:
      return sqrt(a);
    case Op::kExp:
      return exp(a);
    case Op::kLog:
      return log(a);
    case Op::kSin:
      return sin(a);
    case Op::kCos:
      return cos(a);
    case Op::kTan:
      return tan(a);
    case Op::kAsin:
      return asin(a);
    case Op::kAcos:
      return acos(a);
    case Op::kAtan:
      return atan(a);
    case Op::kAtan2:
      return atan2(a, b);
    case Op::kAbs:
      return abs(a);
    case Op::kMin:
      return min(a, b);
    case Op::kMax:
      return max(a, b);
    case Op::kSelect:
      if (a.hi <= 0) return b;
      if (a.lo > 0) return s[in.c];
      return hull(b, s[in.c]);
    case Op::kGate:
      if (a.hi <= 0) return b;
      if (a.lo > 0) return {-kInf, -kInf};
      return {-kInf, b.hi};
  }
  return Interval::entire();
}

/// The natural extension with its domain check: clears *ok if the op may leave its domain in
/// the box (the enclosure is then still sound where the operation is defined).
inline Interval intervalOpStep(const Instr& in, const Interval* s, bool* ok) {
  const Interval v = intervalOpValue(in, s);
  const Domain d = opInfo(in.op).domain;
  if (d != Domain::kAll) {
    const int n = operandCount(in.op);
    const Interval a = n > 0 ? s[in.a] : Interval();
    const Interval b = n > 1 ? s[in.b] : Interval();
    if (mayLeaveDomain(d, a, b, static_cast<int32_t>(in.b), v)) *ok = false;
  }
  return v;
}

}  // namespace lc::runtime
