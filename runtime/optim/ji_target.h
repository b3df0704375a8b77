#pragma once
// The joint-interpolated baseline's target (docs/semantics.md 7, paper 5): the configuration
// nearest to the start (Euclidean, radians) that reaches the goal, util >= T - goal_tol, within
// the joint limits. When no configuration reaches the goal, the nearest among those of maximal
// utility (util >= max - goal_tol). NLopt SLSQP from several starts; every candidate is
// re-evaluated and only verified ones are kept. Deterministic (fixed seeds, no randomness).

#include <functional>
#include <span>
#include <string>
#include <vector>

namespace lc::runtime {

/// util(q) at q (radians); when grad is non-null also d util / d q (n entries). Must be
/// deterministic. NaN means "undefined here" (treated as -inf).
using UtilFn = std::function<double(const double* q, double* grad)>;

struct JiTargetOptions {
  double horizon = 1.0;  ///< T: util = T is "goal reached"
  double goal_tol = 1e-6;
  int max_evals = 400;  ///< per local run

  /// False with *error naming the field: horizon finite > 0, goal_tol in (0, 1),
  /// max_evals >= 1.
  bool IsValid(std::string* error) const;
};

struct JiTarget {
  bool ok = false;            ///< a verified target exists (false only if util is undefined
                              ///< at every start tried)
  std::vector<double> q;      ///< radians, within the limits
  double util = 0;            ///< re-evaluated at q
  double distance = 0;        ///< |q - start|, radians
  bool goal_reached = false;  ///< util >= T - goal_tol is achievable
  double max_util = 0;        ///< best verified util found (T when reachable)
  double threshold = 0;       ///< the util constraint the target satisfies
  int local_runs = 0;
  std::string message;
};

/// lo/hi: joint limits (radians). `seeds`: starting points for the local runs (each clamped to
/// the limits); the clamped start is always tried first.
JiTarget findJiTarget(const UtilFn& util, std::span<const double> lo, std::span<const double> hi,
                      std::span<const double> start, const std::vector<std::vector<double>>& seeds,
                      const JiTargetOptions& options);

}  // namespace lc::runtime
