#pragma once
// Bound-constrained local optimisation over a box with NLopt, shared by cell containment
// (maximise phi, docs/semantics.md 3) and utility bounds (min and max of util over a cell).
// The NLopt C API is used so that every outcome is a return code handled here (no exception
// crosses this boundary); NLopt's gradient-based local algorithms are deterministic, so the
// result depends only on the function, the box and the start. One object per thread.

#include <cstdint>
#include <span>
#include <vector>

#include "runtime/eval/interval.h"

namespace lc::runtime {

/// A smooth (or piecewise smooth) function of n variables, evaluated at points of the box.
class BoxFunction {
 public:
  virtual ~BoxFunction() = default;
  /// Value at x; when grad is non-empty also the gradient (n entries). May return NaN or
  /// +-inf where the function is undefined: the optimiser then stops and reports the point.
  virtual double eval(std::span<const double> x, std::span<double> grad) = 0;
};

enum class Sense : int8_t { kMinimise = -1, kMaximise = 1 };

/// How a local run ended, in terms the callers act on.
enum class RunOutcome : uint8_t {
  kConverged,     ///< NLopt success, ftol/xtol/stopval reached, or roundoff-limited (NLopt:
                  ///< "may still indicate a useful result"): a local optimum, as evidence
  kBudget,        ///< maxeval/maxtime reached: the best point is real, but not an optimum
  kStoppedEarly,  ///< we stopped it: a point beyond `stop_at` or a non-finite value was found
  kFailed,        ///< NLOPT_FAILURE / INVALID_ARGS / OUT_OF_MEMORY: nothing claimed is trusted
};

struct BoxRunResult {
  RunOutcome outcome = RunOutcome::kFailed;
  int nlopt_code = 0;  ///< the raw nlopt_result, for diagnostics
  int evals = 0;
  /// The best point evaluated during the run (by the sense), clipped to the box, and its
  /// value as the function returned it. Callers re-evaluate it independently before using it.
  std::vector<double> best_x;
  double best_value = 0;
  bool saw_nonfinite = false;  ///< some evaluated point gave NaN/inf (best_x is that point)
};

struct BoxOptimizerOptions {
  int max_evals = 60;
  double xtol_rel = 1e-7;
  double ftol_abs = 1e-12;
};

class BoxOptimizer {
 public:
  BoxOptimizer(int n_vars, BoxOptimizerOptions options);
  ~BoxOptimizer();
  BoxOptimizer(const BoxOptimizer&) = delete;
  BoxOptimizer& operator=(const BoxOptimizer&) = delete;

  /// Local optimisation of f over `box` from `start` (clipped into the box). For kMaximise the
  /// run stops as soon as a value > stop_at is found (kStoppedEarly); for kMinimise as soon as
  /// one < stop_at is found. Pass +-infinity for no early stop.
  BoxRunResult run(BoxFunction& f, Sense sense, std::span<const Interval> box,
                   std::span<const double> start, double stop_at);

 private:
  struct Impl;
  Impl* impl_;
};

/// Clips x into the box component-wise.
void clipToBox(std::span<const Interval> box, std::span<double> x);

}  // namespace lc::runtime
