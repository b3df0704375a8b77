#pragma once
// A tape prepared for the double evaluators (value_eval.h, gradient_eval.h): constants
// pre-loaded into a slot image, variables loaded before the steps, sin/cos of one argument
// fused into one sincos step, and single-use products (for the value evaluator also squares)
// fused into the sum that consumes them (a*b + c, a*b + c*d, a*a + b*b), which halves the
// dispatches of the matrix products forward kinematics is made of. Fused steps round exactly as the
// separate instructions do, so results are bit-identical.

#include <cstdint>
#include <vector>

#include "ir/tape.h"
#include "runtime/eval/step_table.h"

namespace lc::runtime {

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
