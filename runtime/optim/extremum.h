#pragma once
// The global maximum (or minimum) of one tape output over a box: what `param d_max =
// max_over_q(e)` asks for, the box being the task joints' limits (docs/semantics.md 8: the paper's
// d_max = 1826 mm is "the maximum distance from the goal over the workspace"). A fixed sample
// set (centre, corners, Halton points) and bound-constrained local runs from its best points
// give the attained extremum, a real point's value; an interval branch and bound (the tighter
// of IntervalEvaluator::enclose and the affine enclosure per box, split along the largest
// |gradient enclosure| x width) certifies how far beyond it the true extremum can lie.
// Deterministic and single-threaded: the result depends only on the tape and the box.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "ir/extremum_request.h"
#include "ir/tape.h"
#include "runtime/eval/interval.h"
#include "runtime/optim/box_optimizer.h"

namespace lc::runtime {

struct ExtremumOptions {
  int corners = 64;       ///< corners sampled (all 2^n when fewer)
  int interior = 512;     ///< Halton points sampled
  int local_runs = 12;    ///< local runs, from the best distinct samples
  int local_evals = 400;  ///< evaluations per local run
  /// The branch and bound stops once the certified bound is within rel_tol * max(1, |value|)
  /// of the attained value, or after max_boxes boxes (the bound is then looser, still sound;
  /// the paper's Puma distance needs most of them, docs/benchmarks.md).
  double rel_tol = 1e-4;
  std::size_t max_boxes = 400000;
  /// Budget in boxes x tape instructions, so a large expression cannot keep `lcrun check`
  /// busy for minutes: the box budget is min(max_boxes, max_work / instructions), at least
  /// 1000 (deterministic, unlike a time limit). The paper's Puma distance keeps all max_boxes.
  double max_work = 3e7;
  /// Asked every 64 samples, before each local run and every 256 boxes of the branch and
  /// bound: when it returns
  /// true the search stops and the result is !ok with `stopped` set (Ctrl-C, --time-limit
  /// during a compile). Empty: never stops early.
  std::function<bool()> should_stop;

  /// False with *error naming the field: corners, interior, local_runs >= 0, local_evals >= 1,
  /// rel_tol finite >= 0, max_boxes >= 1, max_work finite > 0.
  bool IsValid(std::string* error) const;
};

/// The answer (ir/extremum_request.h: ok, error, value, at, bound, certified) and how the
/// search went.
struct ExtremumResult : ExtremumAnswer {
  std::size_t boxes = 0;  ///< boxes the branch and bound examined
  int evals = 0;          ///< point evaluations (samples and local runs)
  bool stopped = false;   ///< options.should_stop ended the search (then !ok)
};

/// Extremum of tape output `output` over `box` (tape.n_vars intervals, bounded and nonempty).
ExtremumResult findExtremum(const Tape& tape, uint32_t output, Sense sense,
                            std::span<const Interval> box, const ExtremumOptions& options = {});

/// A compiled max_over_q / min_over_q request, over its box (the joint limits).
ExtremumResult solveExtremum(const ExtremumRequest& request, const ExtremumOptions& options = {});

}  // namespace lc::runtime
