#pragma once
// Each step code's value, partials and reverse-sweep contribution, written once: the op codes
// take value and partials from ir/scalar_ops.h (OpRule, the folder's too), the fused codes are
// the compositions of those expressions in the same rounding. Every double evaluator's own
// loop calls these bodies (the threaded value sweep, the four-lane sweep, the gradient's
// forward and reverse sweeps), so a code's arithmetic cannot differ between them.

#include <cmath>
#include <cstdint>

#include "ir/scalar_ops.h"
#include "runtime/eval/eval_program.h"
#include "runtime/eval/sincos_memo.h"

namespace lc::runtime {

/// d out / d operand a, b, c of one gradient step (where its rule keeps them).
struct StepPartials {
  double a, b, c;
};

/// sin(a) and cos(a) as ::sincos gives them; kMemo: from table `table` of `memo`.
template <bool kMemo>
inline void sinCosValue(SinCosMemo* memo, uint32_t table, double a, double* sn, double* cs) {
  if constexpr (kMemo) {
    memo->sincos(table, a, sn, cs);
  } else {
    ::sincos(a, sn, cs);
  }
}

// The reverse sweep's forms: adj[operand] += d out / d operand * g, for the adjoint g of the
// step's result. Where the partials are +-1 exactly they add or subtract g itself.
struct NoAdjoint {
  static void adjoint(const Step&, const StepPartials&, double, const double*, double*) {}
};
struct AddAdjoint {
  static void adjoint(const Step& in, const StepPartials&, double g, const double*, double* adj) {
    if (g == 0) return;
    adj[in.a] += g;
    adj[in.b] += g;
  }
};
struct SubAdjoint {
  static void adjoint(const Step& in, const StepPartials&, double g, const double*, double* adj) {
    if (g == 0) return;
    adj[in.a] += g;
    adj[in.b] -= g;
  }
};
struct NegAdjoint {
  static void adjoint(const Step& in, const StepPartials&, double g, const double*, double* adj) {
    if (g != 0) adj[in.a] -= g;
  }
};
struct UnaryAdjoint {
  static void adjoint(const Step& in, const StepPartials& p, double g, const double*, double* adj) {
    if (g != 0) adj[in.a] += p.a * g;
  }
};
struct BinaryAdjoint {
  static void adjoint(const Step& in, const StepPartials& p, double g, const double*, double* adj) {
    if (g == 0) return;  // also keeps 0 * inf partials (sqrt at 0, ...) out
    adj[in.a] += p.a * g;
    adj[in.b] += p.b * g;
  }
};
struct SelectAdjoint {
  static void adjoint(const Step& in, const StepPartials& p, double g, const double*, double* adj) {
    adj[in.b] += p.b * g;
    adj[in.c] += p.c * g;
  }
};

/// A fused product's contributions as the sum's and then the product's own reverse steps would
/// add them: the product's adjoint is g (or 0 - g behind a minus), then adj[a] += s[b] * it,
/// adj[b] += s[a] * it. The gradient keeps no partials for them: it reads the factors' slots.
inline void productAdjoint(uint32_t a, uint32_t b, double h, const double* s, double* adj) {
  adj[a] += s[b] * h;
  adj[b] += s[a] * h;
}

/// The rule of an op code: OpRule's value and partials, called with the step's operands.
template <Op kOp, typename Adjoint>
struct OpStep : OpRule<kOp>, Adjoint {
  static double value(double a, double b, double c, double, uint32_t raw_b) {
    return OpRule<kOp>::value(a, b, c, raw_b);
  }
};

/// value(a, b, c, d, raw_b) of every code but kSinCos (two results, sinCosValue), partials
/// (where kept) and adjoint; kVar's value and adjoint are x's, the evaluators' own.
template <Code>
struct StepRule;

#define LC_OP_STEP_RULE(op, adjoint) \
  template <>                        \
  struct StepRule<Code::op> : OpStep<Op::op, adjoint> {};
LC_OP_STEP_RULE(kConst, NoAdjoint)  // pre-loaded, never a step
LC_OP_STEP_RULE(kVar, NoAdjoint)
LC_OP_STEP_RULE(kAdd, AddAdjoint)
LC_OP_STEP_RULE(kSub, SubAdjoint)
LC_OP_STEP_RULE(kMul, BinaryAdjoint)
LC_OP_STEP_RULE(kDiv, BinaryAdjoint)
LC_OP_STEP_RULE(kNeg, NegAdjoint)
LC_OP_STEP_RULE(kSqr, UnaryAdjoint)
LC_OP_STEP_RULE(kPowInt, UnaryAdjoint)
LC_OP_STEP_RULE(kPow, BinaryAdjoint)
LC_OP_STEP_RULE(kSqrt, UnaryAdjoint)
LC_OP_STEP_RULE(kExp, UnaryAdjoint)
LC_OP_STEP_RULE(kLog, UnaryAdjoint)
LC_OP_STEP_RULE(kSin, UnaryAdjoint)
LC_OP_STEP_RULE(kCos, UnaryAdjoint)
LC_OP_STEP_RULE(kTan, UnaryAdjoint)
LC_OP_STEP_RULE(kAsin, UnaryAdjoint)
LC_OP_STEP_RULE(kAcos, UnaryAdjoint)
LC_OP_STEP_RULE(kAtan, UnaryAdjoint)
LC_OP_STEP_RULE(kAtan2, BinaryAdjoint)
LC_OP_STEP_RULE(kAbs, UnaryAdjoint)
LC_OP_STEP_RULE(kMin, BinaryAdjoint)
LC_OP_STEP_RULE(kMax, BinaryAdjoint)
LC_OP_STEP_RULE(kSelect, SelectAdjoint)
LC_OP_STEP_RULE(kGate, BinaryAdjoint)
#undef LC_OP_STEP_RULE

template <>
struct StepRule<Code::kSinCos> {
  static void adjoint(const Step& in, const StepPartials& p, double g, const double*, double* adj) {
    adj[in.a] += p.a * g + p.b * adj[in.c];  // d sin, d cos: both results' adjoints
  }
};
template <>
struct StepRule<Code::kMulAdd> {
  static double value(double a, double b, double c, double, uint32_t) { return a * b + c; }
  static void adjoint(const Step& in, const StepPartials&, double g, const double* s, double* adj) {
    if (g == 0) return;
    adj[in.c] += g;
    productAdjoint(in.a, in.b, g, s, adj);
  }
};
template <>
struct StepRule<Code::kMulSub> {
  static double value(double a, double b, double c, double, uint32_t) { return a * b - c; }
  static void adjoint(const Step& in, const StepPartials&, double g, const double* s, double* adj) {
    if (g == 0) return;
    adj[in.c] -= g;
    productAdjoint(in.a, in.b, g, s, adj);
  }
};
template <>
struct StepRule<Code::kSubMul> {
  static double value(double a, double b, double c, double, uint32_t) { return c - a * b; }
  static void adjoint(const Step& in, const StepPartials&, double g, const double* s, double* adj) {
    if (g == 0) return;
    adj[in.c] += g;
    productAdjoint(in.a, in.b, 0.0 - g, s, adj);
  }
};
template <>
struct StepRule<Code::kDot2> {
  static double value(double a, double b, double c, double d, uint32_t) { return a * b + c * d; }
  static void adjoint(const Step& in, const StepPartials&, double g, const double* s, double* adj) {
    if (g == 0) return;
    productAdjoint(in.a, in.b, g, s, adj);
    productAdjoint(in.c, in.d, g, s, adj);
  }
};
template <>
struct StepRule<Code::kDot2Sub> {
  static double value(double a, double b, double c, double d, uint32_t) { return a * b - c * d; }
  static void adjoint(const Step& in, const StepPartials&, double g, const double* s, double* adj) {
    if (g == 0) return;
    productAdjoint(in.a, in.b, g, s, adj);
    productAdjoint(in.c, in.d, 0.0 - g, s, adj);
  }
};
template <>
struct StepRule<Code::kNegMul> : NoAdjoint {  // value programs only
  static double value(double a, double b, double, double, uint32_t) { return -(a * b); }
};

/// True if the gradient keeps partials for code C (its adjoint reads them).
template <Code C>
constexpr bool keepsPartials() {
  return requires(double v, uint32_t n, StepPartials& p) { StepRule<C>::partials(v, v, v, n, p); };
}

/// Operand k (0..3: a, b, c, d) of a step, from its slot, if code C reads one; else 0.
template <Code C, int k>
inline double operand(const Step& in, const double* s) {
  if constexpr (k >= stepOperandCount(C)) {
    return 0.0;
  } else if constexpr (k == 0) {
    return s[in.a];
  } else if constexpr (k == 1) {
    return s[in.b];
  } else if constexpr (k == 2) {
    return s[in.c];
  } else {
    return s[in.d];
  }
}

}  // namespace lc::runtime
