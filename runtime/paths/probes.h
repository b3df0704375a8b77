#pragma once
// The paths stage's evaluations of the spec at one configuration: the end effector's position
// (for the steps' and the JI target's positions) and whether the task holds there.

#include <array>
#include <optional>
#include <vector>

#include "ir/compiled_spec.h"
#include "ir/units.h"
#include "runtime/eval/tape_eval.h"

namespace lc::runtime {

/// Evaluates the spec's position outputs (mm) at q, if the spec has them.
class PositionProbe {
 public:
  explicit PositionProbe(const CompiledSpec& spec)
      : spec_(spec), eval_(spec.tape), out_(spec.tape.outputs.size()) {}
  std::optional<std::array<double, 3>> at(const std::vector<double>& q) {
    if (!spec_.position_output) return std::nullopt;
    if (!eval_.eval(q, out_).ok) return std::nullopt;
    const uint32_t p = *spec_.position_output;
    return std::array<double, 3>{out_[p], out_[p + 1], out_[p + 2]};
  }

 private:
  const CompiledSpec& spec_;
  ValueEvaluator eval_;
  std::vector<double> out_;
};

/// Evaluates the task at one configuration (docs/semantics.md 7 revised): util(q), and whether G
/// fails there (phi > 0, not evaluable, or outside the joint limits).
class TaskProbe {
 public:
  explicit TaskProbe(const CompiledSpec& spec)
      : spec_(spec), eval_(spec.tape), out_(spec.tape.outputs.size()) {}
  /// True if the task fails at q; *util receives util(q) (NaN if not evaluable).
  bool violates(const std::vector<double>& q, double* util) {
    *util = kNaN;
    if (!eval_.eval(q, out_).ok) return true;
    *util = out_[spec_.util_output];
    for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
      if (!(q[j] >= spec_.joints[j].lo && q[j] <= spec_.joints[j].hi)) return true;
    }
    return !(out_[spec_.phi_output] <= 0);
  }

 private:
  const CompiledSpec& spec_;
  ValueEvaluator eval_;
  std::vector<double> out_;
};

}  // namespace lc::runtime
