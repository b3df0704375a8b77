#pragma once
// Cell containment (docs/semantics.md 3, paper 4.1): is every point of a box inside a Formula?
// Two engines: NLopt local maximisation of phi (finds counterexamples: proves "not inside"),
// interval arithmetic, natural and mean-value forms (proves inside or outside). One engine
// object per thread; the CompiledSpec is shared read-only. Verdicts depend only on the box and
// the formula, never on the thread or on earlier calls (determinism for any --threads).

#include <memory>
#include <span>

#include "runtime/cells/cell_table.h"
#include "ir/compiled_spec.h"
#include "runtime/eval/interval.h"

namespace lc::runtime {

struct ContainmentOptions {
  ContainmentMode mode = ContainmentMode::kCertified;
  int split_depth = 4;  ///< certified: bisection depth for undecided boxes
  /// Local NLopt runs per conjunct (distinct starts: best sample, gradient corner, centre);
  /// 0 = the mode's default (fast 2, certified 3).
  int nlopt_starts = 0;
  int max_evals = 60;   ///< evaluations per local run
};

/// A verdict with the evidence behind it.
struct ContainmentVerdict {
  CellStatus status = CellStatus::kUnknown;
  /// Upper bound on max phi over the box proved by intervals (+inf if none), and the largest
  /// phi found by sampling/optimisation. Gap = bound - found (certified mode reports the
  /// largest gap among unknown cells).
  double phi_upper = 0;
  double phi_found = 0;
  int boxes = 0;        ///< boxes examined (1 + the sub-boxes of bisection)
  int failed_runs = 0;  ///< NLopt runs that failed (never used as evidence)
};

class ContainmentEngine {
 public:
  ContainmentEngine(const CompiledSpec& spec, ContainmentOptions options);
  ~ContainmentEngine();
  ContainmentEngine(const ContainmentEngine&) = delete;
  ContainmentEngine& operator=(const ContainmentEngine&) = delete;

  /// Verdict of `formula` (literals over spec.tape outputs) over the box (radians).
  ContainmentVerdict classify(const Formula& formula, std::span<const Interval> box);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lc::runtime
