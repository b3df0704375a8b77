#pragma once
// The value evaluator's program as threaded code (ValueEvaluator::sweep, value_eval.cc): each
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

// The steps whose handlers leave their value in the register, each computing its value with
// its StepRule (step_rules.h) from operands taken from their slots or the register.
#define LC_REGISTER_CODES(X) \
  X(kAdd)                    \
  X(kSub)                    \
  X(kMul)                    \
  X(kDiv)                    \
  X(kNeg)                    \
  X(kSqr)                    \
  X(kSqrt)                   \
  X(kMin)                    \
  X(kMax)                    \
  X(kMulAdd)                 \
  X(kMulSub)                 \
  X(kSubMul)                 \
  X(kDot2)                   \
  X(kDot2Sub)                \
  X(kNegMul)

/// Handlers of the threaded sweep. Per register code: every operand from its slot, then
/// operand a, b, c or d from the register. Then the other steps.
// clang-format off
enum ThreadedHandler : uint8_t {
#define LC_HANDLER_ENUMERATORS(code) kH##code, kH##code##A, kH##code##B, kH##code##C, kH##code##D,
  LC_REGISTER_CODES(LC_HANDLER_ENUMERATORS)
#undef LC_HANDLER_ENUMERATORS
  kHOther,    ///< the rarer operations (applyOp); leaves its value in the register too
  kHSinCosS,  ///< sincos, leaves the sine in the register
  kHSinCosC,  ///< sincos, leaves the cosine in the register
  kHVar,      ///< a variable's load (only when the tape is not in single-assignment form)
  kHEnd,      ///< the end of the sweep
};
// clang-format on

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
