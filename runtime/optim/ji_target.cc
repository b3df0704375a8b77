#include "runtime/optim/ji_target.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>

#include "ir/text.h"
#include "ir/units.h"

namespace lc::runtime {

namespace {

struct Problem {
  const UtilFn* util;
  std::span<const double> start;
  double threshold;
};

double safeUtil(const UtilFn& util, const double* q, double* grad, std::size_t n) {
  const double u = util(q, grad);
  if (std::isnan(u)) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return -kInf;
  }
  return u;
}

double negUtil(unsigned n, const double* x, double* grad, void* data) {
  const auto* p = static_cast<const Problem*>(data);
  const double u = safeUtil(*p->util, x, grad, n);
  if (grad) {
    for (unsigned i = 0; i < n; ++i) grad[i] = -grad[i];
  }
  return std::isfinite(u) ? -u : 1e30;
}

double distance2(unsigned n, const double* x, double* grad, void* data) {
  const auto* p = static_cast<const Problem*>(data);
  double s = 0;
  for (unsigned i = 0; i < n; ++i) {
    const double d = x[i] - p->start[i];
    s += d * d;
    if (grad) grad[i] = 2 * d;
  }
  return s;
}

double utilConstraint(unsigned n, const double* x, double* grad, void* data) {  // thr - u <= 0
  const auto* p = static_cast<const Problem*>(data);
  const double u = safeUtil(*p->util, x, grad, n);
  if (grad) {
    for (unsigned i = 0; i < n; ++i) grad[i] = -grad[i];
  }
  return std::isfinite(u) ? p->threshold - u : 1e30;
}

/// One SLSQP run from x (in place). phase 1 maximises util; phase 2 minimises the distance to
/// the start subject to util >= threshold. The NLopt return code is not trusted: the caller
/// re-evaluates the point.
void localRun(Problem& problem, int phase, std::span<const double> lo, std::span<const double> hi,
              std::vector<double>& x, int max_evals) {
  const auto n = static_cast<unsigned>(x.size());
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  if (!opt) return;
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  if (phase == 1) {
    nlopt_set_min_objective(opt, negUtil, &problem);
  } else {
    nlopt_set_min_objective(opt, distance2, &problem);
    nlopt_add_inequality_constraint(opt, utilConstraint, &problem, 1e-10);
  }
  nlopt_set_xtol_rel(opt, 1e-10);
  nlopt_set_ftol_rel(opt, 1e-14);
  nlopt_set_maxeval(opt, max_evals);
  double f = 0;
  nlopt_optimize(opt, x.data(), &f);  // any outcome: x holds the last iterate
  nlopt_destroy(opt);
}

void clampTo(std::vector<double>& x, std::span<const double> lo, std::span<const double> hi) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) x[i] = 0.5 * (lo[i] + hi[i]);
    x[i] = std::clamp(x[i], lo[i], hi[i]);
  }
}

double dist(std::span<const double> a, std::span<const double> b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

/// Moves a feasible x toward the (clamped) start as far as util stays >= threshold, by
/// bisection on the segment: on a utility plateau (util clipped at T) the constraint's gradient
/// is zero and SLSQP cannot see the boundary, so this puts x on it before the next local run.
void pullToBoundary(const UtilFn& util, std::span<const double> lo, std::span<const double> hi,
                    std::span<const double> start, double threshold, std::vector<double>& x) {
  std::vector<double> s(start.begin(), start.end());
  clampTo(s, lo, hi);
  std::vector<double> y(x.size());
  auto at = [&](double t) {
    for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] + t * (s[i] - x[i]);
    return safeUtil(util, y.data(), nullptr, x.size()) >= threshold;
  };
  if (at(1.0)) {
    x = s;
    return;
  }
  double good = 0, bad = 1;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (good + bad);
    (at(mid) ? good : bad) = mid;
  }
  at(good);
  x = y;
}

}  // namespace

bool JiTargetOptions::IsValid(std::string* error) const {
  auto bad = [error](const char* field, const char* range, double got) {
    *error = std::string("JiTargetOptions.") + field + " must " + range + " (got " +
             roundTripText(got) + ")";
    return false;
  };
  if (!(std::isfinite(horizon) && horizon > 0))
    return bad("horizon", "be a finite number > 0", horizon);
  if (!(goal_tol > 0 && goal_tol < 1)) return bad("goal_tol", "lie in (0, 1)", goal_tol);
  if (max_evals < 1) return bad("max_evals", "be at least 1", max_evals);
  return true;
}

JiTarget findJiTarget(const UtilFn& util, std::span<const double> lo, std::span<const double> hi,
                      std::span<const double> start, const std::vector<std::vector<double>>& seeds,
                      const JiTargetOptions& options) {
  JiTarget r;
  if (!options.IsValid(&r.message)) return r;
  const std::size_t n = start.size();
  std::vector<std::vector<double>> starts;
  starts.emplace_back(start.begin(), start.end());
  for (const auto& s : seeds) {
    if (s.size() == n) starts.push_back(s);
  }
  for (auto& s : starts) clampTo(s, lo, hi);
  Problem problem{&util, start, 0.0};

  // Phase 1: the best utility within the limits (verified values only).
  double best_u = -kInf;
  std::vector<std::vector<double>> phase1;
  for (const auto& s : starts) {
    best_u = std::max(best_u, safeUtil(util, s.data(), nullptr, n));
    std::vector<double> x = s;
    localRun(problem, 1, lo, hi, x, options.max_evals);
    clampTo(x, lo, hi);
    ++r.local_runs;
    best_u = std::max(best_u, safeUtil(util, x.data(), nullptr, n));
    phase1.push_back(std::move(x));
  }
  if (!std::isfinite(best_u)) {
    r.message = "utility is undefined at every configuration tried";
    return r;
  }
  const double goal = options.horizon - options.goal_tol;
  r.goal_reached = best_u >= goal;
  r.max_util = best_u;
  r.threshold = r.goal_reached ? goal : best_u - options.goal_tol;
  problem.threshold = r.threshold;

  // Phase 2: nearest to the start with util >= threshold, from the starts and phase-1 optima.
  double best_d = kInf;
  auto consider = [&](const std::vector<double>& x) {
    const double u = safeUtil(util, x.data(), nullptr, n);
    const double d = dist(x, start);
    if (u >= r.threshold && d < best_d) {
      best_d = d;
      r.q = x;
      r.util = u;
    }
  };
  for (const auto* pool : {&starts, &phase1}) {
    for (const auto& s : *pool) {
      consider(s);
      std::vector<double> x = s;
      localRun(problem, 2, lo, hi, x, options.max_evals);
      clampTo(x, lo, hi);
      ++r.local_runs;
      consider(x);
    }
  }
  // Polish the best: onto the boundary toward the start, then SLSQP from there (twice).
  for (int round = 0; round < 2 && !r.q.empty(); ++round) {
    std::vector<double> x = r.q;
    pullToBoundary(util, lo, hi, start, r.threshold, x);
    consider(x);
    localRun(problem, 2, lo, hi, x, options.max_evals);
    clampTo(x, lo, hi);
    ++r.local_runs;
    consider(x);
  }
  r.ok = !r.q.empty();
  r.distance = best_d;
  if (!r.ok) r.message = "no verified configuration reaches the utility threshold";
  return r;
}

}  // namespace lc::runtime
