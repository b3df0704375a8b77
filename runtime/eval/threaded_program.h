#pragma once
// The value evaluator's program as threaded code (ValueEvaluator::sweep, tape_eval.cc): each
// step names its handler, and the sweep jumps from handler to handler (computed goto: one
// indirect jump per handler instead of one shared switch). The arithmetic handlers keep their
// result in a register (`acc`) as well as in its slot, and a step that reads the previous
// step's result takes it from that register: forward kinematics is a chain of dependent
// steps, and a slot written and read back at once puts a store-to-load forwarding delay on
// that chain. Which operand comes from the register is chosen here, when the program is
// built (the handler variants), so a sweep tests nothing. The steps are reordered so that
// more of them follow the step they read (threadProgram); each still computes exactly what
// the tape's instructions compute, in the same rounding, so the values are the same bits.

#include <cstdint>
#include <vector>

#include "runtime/eval/eval_program.h"

namespace lc::runtime {

// The steps whose handlers leave their value in the register, with their value from operands
// A, B, C, D (each s[a], s[b], s[c], s[d] or the register): the same expressions as the
// separate instructions (eval_program.h) and ir/scalar_ops.h.
#define LC_VALUE_ADD(A, B, C, D) ((A) + (B))
#define LC_VALUE_SUB(A, B, C, D) ((A) - (B))
#define LC_VALUE_MUL(A, B, C, D) ((A) * (B))
#define LC_VALUE_DIV(A, B, C, D) ((A) / (B))
#define LC_VALUE_NEG(A, B, C, D) (-(A))
#define LC_VALUE_SQR(A, B, C, D) ((A) * (A))
#define LC_VALUE_SQRT(A, B, C, D) (std::sqrt(A))
#define LC_VALUE_MIN(A, B, C, D) (minValue((A), (B)))
#define LC_VALUE_MAX(A, B, C, D) (maxValue((A), (B)))
#define LC_VALUE_MULADD(A, B, C, D) ((A) * (B) + (C))
#define LC_VALUE_MULSUB(A, B, C, D) ((A) * (B) - (C))
#define LC_VALUE_SUBMUL(A, B, C, D) ((C) - (A) * (B))
#define LC_VALUE_DOT2(A, B, C, D) ((A) * (B) + (C) * (D))
#define LC_VALUE_DOT2SUB(A, B, C, D) ((A) * (B) - (C) * (D))
#define LC_VALUE_NEGMUL(A, B, C, D) (-((A) * (B)))
#define LC_REGISTER_CODES(X)    \
  X(kAdd, LC_VALUE_ADD)         \
  X(kSub, LC_VALUE_SUB)         \
  X(kMul, LC_VALUE_MUL)         \
  X(kDiv, LC_VALUE_DIV)         \
  X(kNeg, LC_VALUE_NEG)         \
  X(kSqr, LC_VALUE_SQR)         \
  X(kSqrt, LC_VALUE_SQRT)       \
  X(kMin, LC_VALUE_MIN)         \
  X(kMax, LC_VALUE_MAX)         \
  X(kMulAdd, LC_VALUE_MULADD)   \
  X(kMulSub, LC_VALUE_MULSUB)   \
  X(kSubMul, LC_VALUE_SUBMUL)   \
  X(kDot2, LC_VALUE_DOT2)       \
  X(kDot2Sub, LC_VALUE_DOT2SUB)  \
  X(kNegMul, LC_VALUE_NEGMUL)

/// Handlers of the threaded sweep. Per register code: every operand from its slot, then
/// operand a, b, c or d from the register. Then the other steps.
enum ThreadedHandler : uint8_t {
#define LC_HANDLER_ENUMERATORS(code, value) \
  kH##code, kH##code##A, kH##code##B, kH##code##C, kH##code##D,
  LC_REGISTER_CODES(LC_HANDLER_ENUMERATORS)
#undef LC_HANDLER_ENUMERATORS
  kHOther,    ///< the rarer operations (applyOp); leaves its value in the register too
  kHSinCosS,  ///< sincos, leaves the sine in the register
  kHSinCosC,  ///< sincos, leaves the cosine in the register
  kHVar,      ///< a variable's load (only when the tape is not in single-assignment form)
  kHEnd,      ///< the end of the sweep
};

struct ThreadedStep {
  uint8_t handler;  ///< ThreadedHandler
  Code op;
  uint32_t out, a, b, c, d;  ///< as Step
};

/// The program's steps in threaded order with their handlers, then a kHEnd step. Every step
/// comes after the steps whose slots it reads; a program whose tape writes a slot twice keeps
/// its order.
std::vector<ThreadedStep> threadProgram(const EvalProgram& program, uint32_t n_slots);

}  // namespace lc::runtime
