#pragma once
// The natural interval extension of one tape operation, shared by IntervalEvaluator
// (runtime/tape_eval.cc) and the affine evaluator's interval fallback (runtime/affine_eval.cc),
// so both apply the same enclosure and domain rules.

#include <limits>

#include "runtime/eval/interval.h"
#include "ir/scalar_ops.h"
#include "ir/tape.h"

namespace lc::runtime {

/// Natural interval extension of one instruction over its operands' enclosures s[...]; clears
/// *ok on a domain violation (the enclosure is then still sound where the operation is
/// defined). The caller handles kConst and kVar (where constants and variables live differs
/// between evaluators).
inline Interval intervalOpStep(const Instr& in, const Interval* s, bool* ok) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Interval a = slotArity(in.op) > 0 ? s[in.a] : Interval();
  switch (in.op) {
    case Op::kConst:
    case Op::kVar: break;
    case Op::kAdd: return a + s[in.b];
    case Op::kSub: return a - s[in.b];
    case Op::kMul: return a * s[in.b];
    case Op::kDiv:
      if (s[in.b].lo <= 0 && s[in.b].hi >= 0) *ok = false;
      return a / s[in.b];
    case Op::kNeg: return -a;
    case Op::kSqr: return sqr(a);
    case Op::kPowInt: {
      const auto n = static_cast<int32_t>(in.b);
      if (n < 0 && a.lo <= 0 && a.hi >= 0) *ok = false;
      return powInt(a, n);
    }
    case Op::kPow: {
      const Interval b = s[in.b];
      if (a.lo < 0 || (a.lo == 0 && b.lo <= 0)) *ok = false;
      return pow(a, b);
    }
    case Op::kSqrt:
      if (a.lo < 0) *ok = false;
      return sqrt(a);
    case Op::kExp: return exp(a);
    case Op::kLog:
      if (a.lo <= 0) *ok = false;
      return log(a);
    case Op::kSin: return sin(a);
    case Op::kCos: return cos(a);
    case Op::kTan: {
      const Interval v = tan(a);
      if (v.lo == -kInf && v.hi == kInf) *ok = false;  // a pole may lie in the box
      return v;
    }
    case Op::kAsin:
      if (a.lo < -1 || a.hi > 1) *ok = false;
      return asin(a);
    case Op::kAcos:
      if (a.lo < -1 || a.hi > 1) *ok = false;
      return acos(a);
    case Op::kAtan: return atan(a);
    case Op::kAtan2: return atan2(a, s[in.b]);
    case Op::kAbs: return abs(a);
    case Op::kMin: return min(a, s[in.b]);
    case Op::kMax: return max(a, s[in.b]);
    case Op::kSelect:
      if (a.hi <= 0) return s[in.b];
      if (a.lo > 0) return s[in.c];
      return hull(s[in.b], s[in.c]);
    case Op::kGate:
      if (a.hi <= 0) return s[in.b];
      if (a.lo > 0) return {-kInf, -kInf};
      return {-kInf, s[in.b].hi};
  }
  return Interval::entire();
}

}  // namespace lc::runtime
