#include "runtime/optim/box_optimizer.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>

#include "ir/units.h"

namespace lc::runtime {

namespace {

// L-BFGS with bound constraints: few evaluations on the small, nearly linear problems a cell
// poses; deterministic. Its failures (NLOPT_FAILURE is a known outcome of NLopt's L-BFGS)
// are handled as untrusted runs below.
constexpr nlopt_algorithm kAlgorithm = NLOPT_LD_LBFGS;

struct RunState {
  BoxFunction* f = nullptr;
  Sense sense = Sense::kMaximise;
  std::span<const Interval> box;
  double stop_at = 0;
  nlopt_opt opt = nullptr;
  std::vector<double>* clipped = nullptr;
  std::vector<double>* grad = nullptr;
  BoxRunResult* result = nullptr;
  bool have_best = false;
};

bool better(Sense sense, double a, double b) { return sense == Sense::kMaximise ? a > b : a < b; }

double objective(unsigned n, const double* x, double* grad, void* data) {
  RunState& s = *static_cast<RunState*>(data);
  std::vector<double>& xc = *s.clipped;
  std::copy(x, x + n, xc.begin());
  clipToBox(s.box, xc);
  std::span<double> g = grad ? std::span<double>(*s.grad) : std::span<double>();
  const double v = s.f->eval(xc, g);
  BoxRunResult& r = *s.result;
  ++r.evals;
  if (!std::isfinite(v)) {
    // An undefined or infinite value: report this point and stop; the optimiser cannot use it.
    r.saw_nonfinite = true;
    r.best_x = xc;
    r.best_value = v;
    s.have_best = true;
    nlopt_force_stop(s.opt);
    if (grad) std::fill(grad, grad + n, 0.0);
    return 0.0;
  }
  if (grad) {
    for (unsigned i = 0; i < n; ++i) grad[i] = std::isfinite(g[i]) ? g[i] : 0.0;
  }
  if (!r.saw_nonfinite && (!s.have_best || better(s.sense, v, r.best_value))) {
    r.best_x = xc;
    r.best_value = v;
    s.have_best = true;
  }
  if (better(s.sense, v, s.stop_at)) nlopt_force_stop(s.opt);
  return v;
}

RunOutcome classifyCode(nlopt_result code, const BoxRunResult& r) {
  switch (code) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    case NLOPT_ROUNDOFF_LIMITED:
      return RunOutcome::kConverged;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      return RunOutcome::kBudget;
    case NLOPT_FORCED_STOP:
      // Only our objective forces a stop; without a recorded point it is a failure.
      return r.evals > 0 ? RunOutcome::kStoppedEarly : RunOutcome::kFailed;
    case NLOPT_FAILURE:
    case NLOPT_INVALID_ARGS:
    case NLOPT_OUT_OF_MEMORY:
      return RunOutcome::kFailed;
    default:  // NLOPT_NUM_FAILURES / NLOPT_NUM_RESULTS are counters, not outcomes
      return RunOutcome::kFailed;
  }
  return RunOutcome::kFailed;  // a code this NLopt version does not document
}

}  // namespace

struct BoxOptimizer::Impl {
  int n = 0;
  BoxOptimizerOptions options;
  nlopt_opt opt = nullptr;
  std::vector<double> lb, ub, x, clipped, grad;
};

void clipToBox(std::span<const Interval> box, std::span<double> x) {
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], box[i].lo, box[i].hi);
}

BoxOptimizer::BoxOptimizer(int n_vars, BoxOptimizerOptions options) : impl_(new Impl) {
  impl_->n = n_vars;
  impl_->options = options;
  impl_->opt = nlopt_create(kAlgorithm, static_cast<unsigned>(n_vars));
  impl_->lb.resize(n_vars);
  impl_->ub.resize(n_vars);
  impl_->x.resize(n_vars);
  impl_->clipped.resize(n_vars);
  impl_->grad.resize(n_vars);
  if (impl_->opt) {
    nlopt_set_maxeval(impl_->opt, options.max_evals);
    nlopt_set_xtol_rel(impl_->opt, options.xtol_rel);
    nlopt_set_ftol_abs(impl_->opt, options.ftol_abs);
  }
}

BoxOptimizer::~BoxOptimizer() {
  if (impl_->opt) nlopt_destroy(impl_->opt);
  delete impl_;
}

BoxRunResult BoxOptimizer::run(BoxFunction& f, Sense sense, std::span<const Interval> box,
                               std::span<const double> start, double stop_at) {
  Impl& m = *impl_;
  BoxRunResult result;
  result.best_x.assign(start.begin(), start.end());
  clipToBox(box, result.best_x);
  // Until a point is evaluated the best value is the worst possible one.
  result.best_value = sense == Sense::kMaximise ? -kInf : kInf;
  if (!m.opt) return result;  // nlopt_create failed (out of memory): a failed run
  for (int i = 0; i < m.n; ++i) {
    m.lb[i] = box[i].lo;
    m.ub[i] = box[i].hi;
  }
  std::copy(result.best_x.begin(), result.best_x.end(), m.x.begin());
  RunState state;
  state.f = &f;
  state.sense = sense;
  state.box = box;
  state.stop_at = stop_at;
  state.opt = m.opt;
  state.clipped = &m.clipped;
  state.grad = &m.grad;
  state.result = &result;
  nlopt_result code = nlopt_set_lower_bounds(m.opt, m.lb.data());
  if (code > 0) code = nlopt_set_upper_bounds(m.opt, m.ub.data());
  if (code > 0) {
    code = sense == Sense::kMaximise ? nlopt_set_max_objective(m.opt, objective, &state)
                                     : nlopt_set_min_objective(m.opt, objective, &state);
  }
  if (code > 0) {
    nlopt_set_force_stop(m.opt, 0);
    double f_opt = 0;
    code = nlopt_optimize(m.opt, m.x.data(), &f_opt);
  }
  result.nlopt_code = static_cast<int>(code);
  if (code != NLOPT_FORCED_STOP && code != NLOPT_INVALID_ARGS) {
    // Re-evaluate at the point NLopt returned (whatever its code): it is a point of the box,
    // so its value is real evidence, while NLopt's own f_opt is not used.
    clipToBox(box, m.x);
    const double v = f.eval(m.x, {});
    ++result.evals;
    if (!std::isfinite(v)) {
      result.saw_nonfinite = true;
      result.best_x = m.x;
      result.best_value = v;
      state.have_best = true;
    } else if (!result.saw_nonfinite && (!state.have_best || better(sense, v, result.best_value))) {
      result.best_x = m.x;
      result.best_value = v;
      state.have_best = true;
    }
  }
  result.outcome = classifyCode(code, result);
  if (result.outcome == RunOutcome::kStoppedEarly && !state.have_best) {
    result.outcome = RunOutcome::kFailed;
  }
  // The point NLopt returns is never trusted on its own: best_x is a point we evaluated
  // ourselves (clipped into the box), and callers re-evaluate it.
  return result;
}

}  // namespace lc::runtime
