#pragma once
// The gradient evaluator: value and exact reverse-mode gradient of one output at one point
// (double). One object per thread; the Tape itself is shared read-only. No allocation after
// construction.

#include <cstdint>
#include <span>
#include <vector>

#include "ir/tape.h"
#include "runtime/eval/eval_program.h"
#include "runtime/eval/eval_status.h"
#include "runtime/eval/sincos_memo.h"
#include "runtime/eval/step_rules.h"

namespace lc::runtime {

/// Value and exact gradient (reverse mode) of one output.
class GradientEvaluator {
 public:
  explicit GradientEvaluator(const Tape& tape);
  /// grad: n_vars entries, d output / d x (per radian).
  EvalStatus eval(std::span<const double> x, uint32_t output, double* value,
                  std::span<double> grad);
  /// As ValueEvaluator::memoiseSinCos.
  void memoiseSinCos(SinCosMemo* memo) {
    memo_ = memo && memo->tables() >= sinCosSteps() ? memo : nullptr;
  }
  uint32_t sinCosSteps() const { return program_.sincos_steps; }
  /// Steps of one sweep (after fusion).
  std::size_t steps() const { return program_.code.size(); }

 private:
  const Tape& tape_;
  EvalProgram program_;
  std::vector<double> slots_;
  std::vector<double> adjoint_;
  std::vector<StepPartials> partials_;  ///< per code entry
  std::vector<char> live_;              ///< status check scratch
  SinCosMemo* memo_ = nullptr;          ///< not owned
};

}  // namespace lc::runtime
