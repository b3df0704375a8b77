#pragma once
// Cell containment (docs/semantics.md 3, paper 4.1): is every point of a box inside a Formula?
// Two engines: NLopt local maximisation of phi (finds counterexamples: proves "not inside"),
// interval arithmetic, natural and mean-value forms (proves inside or outside). One engine
// object per thread; the CompiledSpec is shared read-only. Verdicts depend only on the box and
// the formula, never on the thread or on earlier calls (determinism for any --threads).

#include <memory>
#include <span>
#include <string>

#include "ir/compiled_spec.h"
#include "runtime/cells/cell_table.h"
#include "runtime/eval/interval.h"
#include "runtime/exec/run_control.h"

namespace lc::runtime {

/// Deepest bisection a certified containment accepts (the language's split_depth range).
inline constexpr int kMaxSplitDepth = 30;

/// The containment engine's settings: one object for the task's cells and every static
/// fault's FCT|w (docs/semantics.md 4: a static fault is classified by the task's engine).
struct ContainmentOptions {
  ContainmentMode mode = ContainmentMode::kCertified;
  int split_depth = 8;  ///< certified: bisection depth for undecided boxes, 0..kMaxSplitDepth
  /// Local NLopt runs per conjunct (distinct starts: best sample, gradient corner, centre);
  /// 0 = the mode's default (fast 2, certified 3); at most 3.
  int nlopt_starts = 0;
  int max_evals = 60;  ///< evaluations per local run, >= 1

  /// False with *error naming the field and its range when a value is out of range (never
  /// clamped: a stage returns the message as a kError StageResult).
  bool IsValid(std::string* error) const;
};

inline constexpr uint32_t kNoNode = 0xffffffffu;

/// A verdict with the evidence behind it (the four verdicts of docs/semantics.md 3).
struct ContainmentVerdict {
  CellStatus status = CellStatus::kUnknown;
  /// A point of the box with phi > 0 was found (always for kMixed; for kUnknown it tells a
  /// cell known not to be inside from one still undecided).
  bool violation_found = false;
  /// Not inside (classify() only): the formula node of the literal with the largest margin at
  /// the point of the largest phi found (descending and -> max, or -> min), kNoNode if no
  /// point was evaluated.
  uint32_t deciding = kNoNode;
  /// Upper bound on max phi over the box proved by intervals (+inf if none), and the largest
  /// phi found by sampling/optimisation. Gap = bound - found (certified mode reports the
  /// largest gap among unknown cells).
  double phi_upper = 0;
  double phi_found = 0;
  int boxes = 0;        ///< boxes examined (1 + the sub-boxes of bisection)
  int failed_runs = 0;  ///< NLopt runs that failed (never used as evidence)
  /// The classification was cut short by RunControl::stopRequested(): status is kUnknown and
  /// means nothing; the caller abandons its stage.
  bool stopped = false;
};

class ContainmentEngine {
 public:
  ContainmentEngine(const CompiledSpec& spec, ContainmentOptions options);
  ~ContainmentEngine();
  ContainmentEngine(const ContainmentEngine&) = delete;
  ContainmentEngine& operator=(const ContainmentEngine&) = delete;

  /// Verdict of `formula` (literals over spec.tape outputs) over the box (radians). With
  /// `control`, the bisection checks stopRequested() at every box (a cell at a deep
  /// split_depth can take seconds) and returns a verdict marked `stopped` when asked to.
  ContainmentVerdict classify(const Formula& formula, std::span<const Interval> box,
                              const RunControl* control = nullptr);
  /// classify() for a caller that reads only whether the box is inside, or a literal's part
  /// of a verdict (a static fault's FCT|w, runtime/time/): a box found not to be inside is
  /// kOutside where certified mode's first bound proved it, else kUnknown with
  /// violation_found; no search for a satisfying point, no further bound.
  ContainmentVerdict classifyInside(const Formula& formula, std::span<const Interval> box,
                                    const RunControl* control = nullptr);

  /// True when one interval enclosure of phi over the whole box (no sampling, no splitting)
  /// proves every point inside: a cheap sufficient test, used to prove a literal over a range
  /// of time slices at once before classifying slice by slice (runtime/time/).
  bool insideByOneBound(const Formula& formula, std::span<const Interval> box);

  /// The verdict of a box already known not to be inside (a literal of an and was found to
  /// fail on it, runtime/time/): kOutside when one interval bound of phi over the box is > 0,
  /// kMixed when the box's sample points hold one that satisfies `formula` and one that fails
  /// it, else kUnknown. The witnesses are those of the samples.
  CellStatus settleNotInside(const Formula& formula, std::span<const Interval> box);

  /// Real points behind the last classify() or settleNotInside(), re-evaluated with the value
  /// evaluator (radians, empty when none was found): one where phi <= 0, and the one of the
  /// largest phi found (phi > 0 there when the verdict found a violation).
  std::span<const double> satisfyingPoint() const;
  std::span<const double> largestPhiPoint() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lc::runtime
