#pragma once
// The op table: every fact about a tape operation that more than one pass needs, in one place
// (as CasADi's calculus.hpp keeps name, arity and traits together). The Op enum, the double
// evaluators' step codes (runtime/eval/step_table.h) and the OpInfo rows are all generated
// from LC_IR_OPS, so they cannot drift apart. What an op computes is written once per number
// type: ir/scalar_ops.h (double value and partials, OpRule; also the front end's constant
// folder), runtime/eval/interval_step.h (intervals); their switches list every op without
// `default:` (or are generated from this table), so the compiler names each place a new op
// still needs.
// tests/ir/op_table_test.cc checks the rows against scalar evaluation on sampled inputs.

#include <cstdint>

#include "ir/units.h"

namespace lc::runtime {

/// Where an op is defined, for finite operands. Outside it the double result is NaN or +-inf
/// (except kPowBase: std::pow also takes a negative base to an integer power; the tape's pow
/// is the real power of a positive base, the front end folds integer exponents to powi).
enum class Domain : uint8_t {
  kAll,           ///< every finite operand
  kNonZeroB,      ///< b != 0 (division)
  kNonNegativeA,  ///< a >= 0 (sqrt)
  kPositiveA,     ///< a > 0 (log)
  kUnitA,         ///< -1 <= a <= 1 (asin, acos)
  kPowBase,       ///< a > 0, or a == 0 and b > 0
  kPowIntBase,    ///< a != 0 when the exponent is negative
  kNoPole,        ///< a not at a pole (tan: cos a != 0; no double is one)
};

/// How smooth an op is on the interior of its domain.
enum class Smoothness : uint8_t {
  kSmooth,  ///< infinitely differentiable
  kKinks,   ///< continuous, not differentiable where the operands tie or cross 0 (abs, min, max)
  kJumps,   ///< may jump: at the condition's sign change (select, gate), atan2 across x < 0, y = 0
};

/// Operand bits (OpInfo::absorbs).
inline constexpr uint8_t kOperandA = 1, kOperandB = 2, kOperandC = 4;

struct OpInfo {
  const char* name = "";     ///< lowercase mnemonic for dumps ("add", "sin", ...)
  int arity = 0;             ///< slot operands read: a, then b, then c (0..3)
  bool immediate_b = false;  ///< b holds an int32 immediate (powi's exponent), not a slot
  /// op(a, b) == op(b, a) for all operands, NaN-ness included; the sign of a zero result may
  /// differ (min(0, -0) is the first operand), as the DAG's documented simplifications allow.
  bool commutative = false;
  /// a is a condition h <= 0: it picks operand b when a <= 0, else operand c (gate: -inf);
  /// the result never depends smoothly on a, and the branch not taken may be undefined.
  bool conditional = false;
  Domain domain = Domain::kAll;
  Smoothness smoothness = Smoothness::kSmooth;
  /// Operands (kOperand* bits) at which a non-finite value may give a finite result (x / inf
  /// = 0, exp(-inf) = 0, min(inf, x) = x, select's branch not taken); at every other operand a
  /// non-finite value makes the result non-finite.
  uint8_t absorbs = 0;
  /// |result| <= range_bound whenever the operands are finite; +inf if unbounded or possibly
  /// NaN there.
  double range_bound = kInf;
};

// clang-format off
/// X(enumerator, OpInfo field initialisers...): one row per op, in Op order. Operands are slot
/// indices s[...] unless the row says otherwise.
#define LC_IR_OPS(X)                                                                               \
  X(kConst,  .name = "const", .arity = 0)                          /* constants[a]            */   \
  X(kVar,    .name = "var", .arity = 0)                            /* x[a] (radians)          */   \
  X(kAdd,    .name = "add", .arity = 2, .commutative = true)       /* a + b                   */   \
  X(kSub,    .name = "sub", .arity = 2)                            /* a - b                   */   \
  X(kMul,    .name = "mul", .arity = 2, .commutative = true)       /* a * b                   */   \
  X(kDiv,    .name = "div", .arity = 2, .domain = Domain::kNonZeroB,                               \
             .absorbs = kOperandB)                                 /* a / b                   */   \
  X(kNeg,    .name = "neg", .arity = 1)                            /* -a                      */   \
  X(kSqr,    .name = "sqr", .arity = 1)                            /* a^2                     */   \
  X(kPowInt, .name = "powi", .arity = 1, .immediate_b = true, .domain = Domain::kPowIntBase,       \
             .absorbs = kOperandA)                /* a^n, n = int32(b); inf^-1 = 0, NaN^0 = 1 */   \
  X(kPow,    .name = "pow", .arity = 2, .domain = Domain::kPowBase,                                \
             .absorbs = kOperandA | kOperandB)                     /* a^b; pow(NaN, 0) = 1    */   \
  X(kSqrt,   .name = "sqrt", .arity = 1, .domain = Domain::kNonNegativeA)                          \
  X(kExp,    .name = "exp", .arity = 1, .absorbs = kOperandA)      /* exp(-inf) = 0           */   \
  X(kLog,    .name = "log", .arity = 1, .domain = Domain::kPositiveA)                              \
  X(kSin,    .name = "sin", .arity = 1, .range_bound = 1.0)                                        \
  X(kCos,    .name = "cos", .arity = 1, .range_bound = 1.0)                                        \
  X(kTan,    .name = "tan", .arity = 1, .domain = Domain::kNoPole)                                 \
  X(kAsin,   .name = "asin", .arity = 1, .domain = Domain::kUnitA)                                 \
  X(kAcos,   .name = "acos", .arity = 1, .domain = Domain::kUnitA)                                 \
  X(kAtan,   .name = "atan", .arity = 1, .absorbs = kOperandA,                                     \
             .range_bound = 2.0)                                   /* |atan| < pi/2           */   \
  X(kAtan2,  .name = "atan2", .arity = 2, .smoothness = Smoothness::kJumps,                        \
             .absorbs = kOperandA | kOperandB, .range_bound = 4.0) /* atan2(a, b) = (y, x)    */   \
  X(kAbs,    .name = "abs", .arity = 1, .smoothness = Smoothness::kKinks)                          \
  X(kMin,    .name = "min", .arity = 2, .commutative = true, .smoothness = Smoothness::kKinks,     \
             .absorbs = kOperandA | kOperandB)                     /* NaN propagates; ties: a */   \
  X(kMax,    .name = "max", .arity = 2, .commutative = true, .smoothness = Smoothness::kKinks,     \
             .absorbs = kOperandA | kOperandB)                     /* NaN propagates; ties: a */   \
  X(kSelect, .name = "select", .arity = 3, .conditional = true, .smoothness = Smoothness::kJumps,  \
             .absorbs = kOperandA | kOperandB | kOperandC)         /* a <= 0 ? b : c          */   \
  X(kGate,   .name = "gate", .arity = 2, .conditional = true, .smoothness = Smoothness::kJumps,    \
             .absorbs = kOperandA)                      /* a <= 0 ? b : -inf; gate(-inf, b) = b */
// clang-format on

/// One scalar operation of the tape (ir/tape.h); its facts are opInfo(op).
enum class Op : uint8_t {
#define LC_OP_ENUMERATOR(op, ...) op,
  LC_IR_OPS(LC_OP_ENUMERATOR)
#undef LC_OP_ENUMERATOR
};

inline constexpr OpInfo kOpTable[] = {
#define LC_OP_ROW(op, ...) OpInfo{__VA_ARGS__},
    LC_IR_OPS(LC_OP_ROW)
#undef LC_OP_ROW
};
inline constexpr int kOpCount = static_cast<int>(sizeof kOpTable / sizeof kOpTable[0]);

/// Every op, in enum order (for tests and tables).
inline constexpr Op kAllOps[] = {
#define LC_OP_LIST(op, ...) Op::op,
    LC_IR_OPS(LC_OP_LIST)
#undef LC_OP_LIST
};

constexpr const OpInfo& opInfo(Op op) { return kOpTable[static_cast<uint8_t>(op)]; }
/// Number of slot operands an op reads (0, 1, 2 or 3).
constexpr int operandCount(Op op) { return opInfo(op).arity; }
/// Lowercase mnemonic for dumps ("add", "sin", ...).
constexpr const char* opName(Op op) { return opInfo(op).name; }

/// True if finite operands a, b (n: powi's exponent) lie in the op's domain (Domain).
constexpr bool inDomain(Op op, double a, double b, int32_t n) {
  switch (opInfo(op).domain) {
    case Domain::kAll:
      return true;
    case Domain::kNonZeroB:
      return b != 0;
    case Domain::kNonNegativeA:
      return a >= 0;
    case Domain::kPositiveA:
      return a > 0;
    case Domain::kUnitA:
      return -1 <= a && a <= 1;
    case Domain::kPowBase:
      return a > 0 || (a == 0 && b > 0);
    case Domain::kPowIntBase:
      return n >= 0 || a != 0;
    case Domain::kNoPole:
      return true;  // pi/2 + k pi is no double: tan(a) is finite
  }
  return false;
}

}  // namespace lc::runtime
