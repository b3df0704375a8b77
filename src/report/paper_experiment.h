#pragma once
// The paper's section 5 experiment (Ralph & Pai: the Puma 560 reaching (55, -430, 1472) mm,
// frozen-joint faults, n_d = 20) and the check that a spec is that experiment, so that the
// report puts the paper's published figures beside a run only when they are comparable.

#include <string>
#include <vector>

#include "ir/compiled_spec.h"

namespace lc::cli {

/// What the report says about the paper's comparison column.
struct PaperComparison {
  bool declared = false;  ///< the spec says `settings { reproduces = paper_section5 }`
  /// Where the spec differs from the paper's experiment, one phrase each ("the goal is (55,
  /// -430, 1372) mm, the paper's (55, -430, 1472) mm"); empty when it is the experiment.
  std::vector<std::string> differences;
  /// The paper's figures belong beside this run: declared, and no difference.
  bool shown() const { return declared && differences.empty(); }
};

/// Checks a spec that declares `reproduces = paper_section5` against the paper's experiment,
/// by its content, not its names: robot kinematics (the position at the paper's start is the
/// paper's stated (101.6, 155.7, 216.0) mm), joints 1..5 and their limits (the paper's table),
/// the task (one constraint whose utility is prox = (1826 - |p(q) - g|) / 1826 at sample
/// configurations, eq. 13-14), the report's goal and distance scale, T = 1, n_d = 20 and origin
/// -180 deg (470,400 cells), faults frozen(1) .. frozen(5) (eq. 9), the default perf (eq. 15),
/// the paper's longevity L, the start (-171, -171, 27, 153, -27) deg (docs/semantics.md 8) and
/// the JI baseline. A spec without the declaration gets declared = false and no check.
PaperComparison comparePaperExperiment(const runtime::CompiledSpec& spec);

}  // namespace lc::cli
