#pragma once
// A tape prepared for the double evaluators (runtime/tape_eval.h): constants pre-loaded into a
// slot image, variables loaded before the steps, sin/cos of one argument fused into one sincos
// step, and (for the value evaluator) single-use products and squares fused into the sum that
// consumes them (a*b + c, a*b + c*d, a*a + b*b),
// which halves the dispatches of the matrix products forward kinematics is made of. Fused
// steps round exactly as the separate instructions do, so results are bit-identical.

#include <cstdint>
#include <vector>

#include "ir/tape.h"

namespace lc::runtime {

/// Step opcodes: the tape's Op values (generated from the same op table, ir/op_table.h), then
/// the fused forms.
enum class Code : uint8_t {
#define LC_CODE_ENUMERATOR(op, ...) op,
  LC_IR_OPS(LC_CODE_ENUMERATOR)
#undef LC_CODE_ENUMERATOR
  kSinCos,   ///< s[out] = sin(s[a]), s[c] = cos(s[a]); d: its table in a SinCosMemo
  kMulAdd,   ///< s[out] = s[a] * s[b] + s[c]
  kMulSub,   ///< s[out] = s[a] * s[b] - s[c]
  kSubMul,   ///< s[out] = s[c] - s[a] * s[b]
  kDot2,     ///< s[out] = s[a] * s[b] + s[c] * s[d]
  kDot2Sub,  ///< s[out] = s[a] * s[b] - s[c] * s[d]
  kNegMul,   ///< s[out] = -(s[a] * s[b]) (value programs only)
};
static_assert(static_cast<int>(Code::kSinCos) == kOpCount);

constexpr Code codeOf(Op op) { return static_cast<Code>(op); }

/// Slots a step reads: a, then b, c, d (a kVar step reads x[a], a kConst none).
constexpr int stepOperandCount(Code code) {
  switch (code) {
    case Code::kSinCos: return 1;
    case Code::kMulAdd:
    case Code::kMulSub:
    case Code::kSubMul: return 3;
    case Code::kDot2:
    case Code::kDot2Sub: return 4;
    case Code::kNegMul: return 2;
    default: return operandCount(static_cast<Op>(code));
  }
}

struct Step {
  Code op;
  uint32_t out;
  uint32_t a, b, c, d;
};

struct EvalProgram {
  static constexpr uint32_t kNoSlot = 0xffffffffu;
  std::vector<Step> code;
  /// The variables' slots, in tape order: loaded before the steps run (one dispatch less per
  /// variable), and for the gradient read after the reverse sweep. Empty if the tape is not in
  /// single-assignment form; its kVar steps are then in `code`.
  struct VarLoad {
    uint32_t slot, var;
  };
  std::vector<VarLoad> var_loads;
  std::vector<double> init_slots;  ///< n_slots values, constants filled in
  /// If these slots are finite after a sweep, so is every slot of the tape: non-finite values
  /// propagate through every operation except at the operands listed here (x / inf = 0,
  /// min(NaN, x), exp(-inf), ...) and the outputs.
  std::vector<uint32_t> check_slots;
  uint32_t sincos_steps = 0;  ///< kSinCos steps, numbered 0.. in their d field
  /// Every slot of the tape is written once: steps may then be reordered (threaded_program.h).
  bool single_assignment = false;

  /// Which products are fused into the sums that read them: kValue every single-use product
  /// and square (and a single-use product into the negation that reads it); kGradient
  /// single-use products whose reverse-sweep contributions then come in the same order (the
  /// same bits: see eval_program.cc); kNone none.
  enum class Fusion : uint8_t { kNone, kValue, kGradient };
  EvalProgram(const Tape& tape, Fusion fusion);
};

}  // namespace lc::runtime
