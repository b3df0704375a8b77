#include "runtime/cells/util_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ir/text.h"
#include "ir/units.h"

namespace lc::runtime {

namespace {

/// The certificate's resolution: a piece whose lower (upper) bound lies within this of the
/// smallest (largest) util found is not bisected (refine()).
constexpr double kRefineTol = 1e-3;
/// Certified: the minimum's local runs follow the certificate only where its lower bound is
/// within this of the sampled minimum (UtilBounder::Impl::bound): the certificate's own
/// resolution. The runs matter only where they bring the value within goal_tol of the bound,
/// and wherever they do not run the reported value differs from theirs by at most goal_tol; a
/// wider window runs them in many cells for nothing (docs/benchmarks.md).
constexpr double kSearchLoWindow = kRefineTol;

/// The util a sample reports: the evaluated value, or NaN where the evaluation overflowed
/// (no value to report).
double reportedValue(const EvalStatus& st, double v) { return !st.ok && st.overflow ? kNaN : v; }

class UtilFunction : public BoxFunction {
 public:
  UtilFunction(ValueEvaluator* value, GradientEvaluator* gradient, std::size_t n_vars)
      : value_(value),
        gradient_(gradient),
        n_(n_vars),
        cached_(PointCache::cacheable(n_vars)),
        evaluated_(cached_ ? n_vars : 1, 256, n_vars + 1),
        entry_(n_vars + 1) {}
  double eval(std::span<const double> x, std::span<double> grad) override {
    double v = 0;
    if (grad.empty()) {
      value_->eval(x, std::span<double>(&v, 1));
      return v;
    }
    // About a quarter of the local runs' evaluations are at a point evaluated before (runs end
    // at the same corner or face point as another run of the cell or of a neighbour): the
    // memo gives them the same bits the evaluator would (PointCache).
    if (cached_ && x.size() == n_ && grad.size() == n_) {
      if (const double* hit = evaluated_.find(x)) {
        std::copy(hit + 1, hit + 1 + n_, grad.begin());
        return hit[0];
      }
    }
    gradient_->eval(x, 0, &v, grad);
    if (cached_ && x.size() == n_ && grad.size() == n_) {
      entry_[0] = v;
      std::copy(grad.begin(), grad.end(), entry_.begin() + 1);
      evaluated_.insert(x, entry_);
    }
    return v;
  }

 private:
  ValueEvaluator* value_;
  GradientEvaluator* gradient_;
  std::size_t n_;
  bool cached_;
  PointCache evaluated_;  ///< value and gradient at points the local runs evaluated lately
  std::vector<double> entry_;
};

}  // namespace

struct UtilBounder::Impl {
  Impl(const Tape& spec_tape, uint32_t util_output, UtilBoundsOptions o)
      : options(o),
        tape(spec_tape.extract({util_output})),
        value(tape),
        gradient(tape),
        interval(tape),
        affine(tape),
        optimizer(static_cast<int>(tape.n_vars), BoxOptimizerOptions{o.max_evals, 1e-8, 1e-13}),
        fn(&value, &gradient, tape.n_vars),
        corner_values(std::min<std::size_t>(spec_tape.n_vars, PointCache::kMaxDims)) {
    const std::size_t n = tape.n_vars;
    // The samples' and the local runs' joint values repeat along the lattice (SinCosMemo).
    sincos_memo = SinCosMemo(std::max(value.sinCosSteps(), gradient.sinCosSteps()));
    value.memoiseSinCos(&sincos_memo);
    gradient.memoiseSinCos(&sincos_memo);
    pattern = SamplePattern(static_cast<int>(n), o.corners, o.interior);
    sample_values.resize(static_cast<std::size_t>(pattern.size()));
    x.resize(n);
    centre.resize(n);
    grad.resize(n);
    corner.resize(n);
    point_box.resize(n);
    children.assign(2 * static_cast<std::size_t>(std::max(o.certify_depth, 0) + 1),
                    std::vector<Interval>(n));
    grad_box.resize(n);
  }

  /// The util value at x as the value evaluator gives it (the number we report); NaN where
  /// the evaluation overflowed (no value to report).
  double valueAt(std::span<const double> point) {
    double v = 0;
    const EvalStatus st = value.eval(point, std::span<double>(&v, 1));  // before v is read
    return reportedValue(st, v);
  }
  double optimise(Sense sense, std::span<const Interval> box, UtilBounds* out);
  /// Smallest value among the samples of the last bound() (NaN if none had one).
  double sampledMinimum() const {
    double v = kNaN;
    for (double s : sample_values) {
      if (!std::isnan(s) && !(s >= v)) v = s;
    }
    return v;
  }
  void certify(std::span<const Interval> box, bool need_lo, UtilBounds* out);
  bool meanValueMayDecide(std::span<const Interval> box, bool need_lo, bool need_hi,
                          const UtilBounds& out) const;
  UtilBounds bound(std::span<const Interval> box, bool need_lo, std::span<const double> offsets);
  /// parent >= 0: box is a half of the piece whose affine state was saved at that level, cut
  /// along variable `cut` (AffineEvaluator::evalChanged: the same enclosure, less work).
  /// whole_cell: box is the cell (its natural sweep's checks then stand for its pieces').
  bool enclose(std::span<const Interval> box, bool whole_cell, bool mean_value, Interval* out,
               int* split, int parent = -1, int cut = 0);
  /// One piece of the certificate's bisection, its enclosure e (split side dim) computed by
  /// the caller; its affine state saved at `slot` (-1: not saved, its halves are swept whole).
  void refine(std::span<const Interval> box, int depth, bool need_lo, bool need_hi, UtilBounds* out,
              Interval e, int dim, int slot);

  UtilBoundsOptions options;
  double hi_enough = -kInf;     ///< a piece whose enclosure's hi is at most this is not bisected
  bool root_clean = false;      ///< the cell's natural sweep had no domain error and no overflow
  bool hi_follows_lo = false;   ///< hi_bound from the minimum's final pieces (certify)
  bool last_affine_ok = false;  ///< the last enclose()'s affine sweep passed its domain checks
  Tape tape;
  SinCosMemo sincos_memo;  ///< shared by value and gradient (declared before them: outlives them)
  ValueEvaluator value;
  GradientEvaluator gradient;
  IntervalEvaluator interval;
  AffineEvaluator affine;
  BoxOptimizer optimizer;
  UtilFunction fn;
  SamplePattern pattern;
  PointCache corner_values;  ///< util at the corners of the cells this thread bounded lately
  std::vector<double> centre, grad, corner, x, sample_values;
  double centre_value = 0;       ///< util at the centre (with grad: the gradient there)
  std::vector<int> batch_index;  ///< bound(): the samples evaluated in this cell
  std::vector<double> batch_points, batch_values;
  std::vector<EvalStatus> batch_status;
  std::vector<int> order;
  std::vector<std::vector<double>> starts;
  std::vector<Interval> point_box, grad_box;
  std::vector<std::vector<Interval>> children;  ///< [2*depth], [2*depth+1]: the two halves
};

// Best value over local runs started at the best distinct sample points and at the corner the
// centre gradient points to (the optimum of the linearisation). Only re-evaluated values count;
// NaN points are skipped (util is defined wherever the task holds).
double UtilBounder::Impl::optimise(Sense sense, std::span<const Interval> box, UtilBounds* out) {
  const bool max = sense == Sense::kMaximise;
  auto better = [max](double a, double b) { return max ? a > b : a < b; };
  // Sample indices best first (ties by index: deterministic), NaN last. Only the first few
  // are read (the starts), so they are selected one at a time rather than sorted: the same
  // order as a stable sort, without sorting the ~100 samples.
  auto precedes = [&](int a, int b) {
    const double va = sample_values[a], vb = sample_values[b];
    if (std::isnan(vb)) return !std::isnan(va) || a < b;
    if (std::isnan(va)) return false;
    return better(va, vb) || (!better(vb, va) && a < b);
  };
  order.resize(sample_values.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::size_t sorted = 0;  // order[0, sorted) holds the best, in order
  auto next_best = [&]() -> int {
    std::size_t k = sorted;
    for (std::size_t i = sorted + 1; i < order.size(); ++i) {
      if (precedes(order[i], order[k])) k = i;
    }
    std::swap(order[sorted], order[k]);
    return order[sorted++];
  };
  double best = kNaN;
  for (double v : sample_values) {
    if (!std::isnan(v) && (std::isnan(best) || better(v, best))) best = v;
  }
  const std::size_t n = corner.size();
  for (std::size_t j = 0; j < n; ++j) corner[j] = (grad[j] > 0) == max ? box[j].hi : box[j].lo;
  starts.clear();
  starts.push_back(corner);
  while (sorted < order.size()) {
    if (static_cast<int>(starts.size()) >= options.starts + 1) break;
    const int idx = next_best();
    if (std::isnan(sample_values[idx])) break;
    pattern.point(idx, box, x);
    if (std::find(starts.begin(), starts.end(), x) == starts.end()) starts.push_back(x);
  }
  const double stop = max ? kInf : -kInf;
  for (const std::vector<double>& start : starts) {
    const BoxRunResult r = optimizer.run(fn, sense, box, start, stop);
    if (r.outcome == RunOutcome::kFailed) ++out->failed_runs;
    const double v = valueAt(r.best_x);
    if (!std::isnan(v) && (std::isnan(best) || better(v, best))) best = v;
  }
  return best;
}

// Sound enclosure of util over one box: the natural extension intersected with the affine
// enclosure and (mean_value) the mean-value form around the centre, f(m) enclosed by an
// interval evaluation at [m, m]. False if neither the natural nor the affine evaluation is
// free of domain errors, or if the natural one overflowed. *split: the side to bisect (widest,
// ties by affine sensitivity).
bool UtilBounder::Impl::enclose(std::span<const Interval> box, bool whole_cell, bool mean_value,
                                Interval* out, int* split, int parent, int cut) {
  Interval natural = Interval::entire(), aff;
  // The affine evaluator intersects every slot with the natural step over its operands, so
  // its enclosure lies inside the natural one: the natural sweep adds only its domain and
  // overflow checks. On a piece of a cell whose own natural sweep passed both, they pass too
  // (the natural extension is inclusion-monotone), so the pieces skip it.
  const bool skip_natural = !whole_cell && root_clean;
  const bool natural_ok = skip_natural || interval.eval(box, std::span<Interval>(&natural, 1));
  // An enclosure that overflowed certifies nothing (IntervalEvaluator::overflowed).
  const bool overflow = !skip_natural && interval.overflowed(0);
  if (whole_cell) root_clean = natural_ok && !overflow;
  const bool affine_ok = parent >= 0 ? affine.evalChanged(box, parent, static_cast<uint32_t>(cut),
                                                          std::span<Interval>(&aff, 1))
                                     : affine.eval(box, std::span<Interval>(&aff, 1));
  last_affine_ok = affine_ok;
  Interval e = natural;
  const double lo = std::max(e.lo, aff.lo), hi = std::min(e.hi, aff.hi);
  if (lo <= hi) e = Interval(lo, hi);
  const std::span<const double> g = affine.coefficients(0);
  *split = 0;
  for (std::size_t j = 1; j < box.size(); ++j) {
    const double wb = box[*split].width(), wj = box[j].width();
    const bool wider = wj > wb * (1 + 1e-9);
    const bool tie = !wider && wj >= wb * (1 - 1e-9);
    if (wider || (tie && !g.empty() && std::fabs(g[j]) > std::fabs(g[*split])))
      *split = static_cast<int>(j);
  }
  if (mean_value && natural_ok) {
    for (std::size_t j = 0; j < box.size(); ++j) point_box[j] = Interval(box[j].mid());
    Interval fm, value_box;
    if (interval.eval(point_box, std::span<Interval>(&fm, 1)) &&
        interval.evalGradient(box, 0, &value_box, grad_box)) {
      Interval mv = fm;
      for (std::size_t j = 0; j < box.size(); ++j) mv = mv + grad_box[j] * (box[j] - point_box[j]);
      const double l2 = std::max(e.lo, mv.lo), h2 = std::min(e.hi, mv.hi);
      if (!std::isnan(mv.lo) && !std::isnan(mv.hi) && l2 <= h2) e = Interval(l2, h2);
    }
  }
  *out = e;
  return !overflow && (natural_ok || affine_ok) && !std::isnan(e.lo) && !std::isnan(e.hi);
}

// Branch and bound on the certificate: a piece whose lower (upper) bound is more than kRefineTol
// below util_lo (above util_hi) is bisected, up to certify_depth (its gaps against its cost:
// docs/benchmarks.md); the bounds are the min (max) over the final pieces. Gates of literals the
// cell satisfies only piecewise (their enclosures undecided on the whole cell) resolve on the
// pieces.
void UtilBounder::Impl::refine(std::span<const Interval> box, int depth, bool need_lo, bool need_hi,
                               UtilBounds* out, Interval e, int dim, int slot) {
  // The minimum alone (bound()): a piece whose lower bound is no lower than the least lower
  // bound of the final pieces so far cannot lower the result, so it is final as it is. (Its
  // halves' bounds, were it bisected, would be the same or higher but for the affine form's
  // rounding, which can put a half's bound below its parent's; then the full bisection
  // reported that lower value, here the parent's: still a bound of every point of the piece.)
  // The lower half is bisected first, so that the least bound is found early.
  const bool cannot_lower = hi_follows_lo && !need_hi && depth > 0 && e.lo >= out->lo_bound;
  const bool refine_lo = need_lo && e.lo < out->lo - kRefineTol && !cannot_lower;
  const bool refine_hi = need_hi && e.hi > out->hi + kRefineTol && !(e.hi <= hi_enough);
  const bool last = depth >= options.certify_depth;
  if (need_lo && (!refine_lo || last)) {
    out->lo_bound = std::min(out->lo_bound, e.lo);
    // The final pieces of the minimum's bisection cover the cell: their upper bounds bound
    // the maximum too.
    if (hi_follows_lo) out->hi_bound = std::max(out->hi_bound, e.hi);
  }
  if (need_hi && (!refine_hi || last)) out->hi_bound = std::max(out->hi_bound, e.hi);
  if (last || (!refine_lo && !refine_hi)) return;
  std::vector<Interval>* half[2] = {&children[2 * static_cast<std::size_t>(depth)],
                                    &children[2 * static_cast<std::size_t>(depth) + 1]};
  const double mid = box[dim].mid();
  Interval he[2];
  int hdim[2] = {0, 0}, hslot[2] = {-1, -1};
  for (int side = 0; side < 2; ++side) {
    std::vector<Interval>& h = *half[side];
    std::copy(box.begin(), box.end(), h.begin());
    (side == 0 ? h[dim].hi : h[dim].lo) = mid;
    // A half of a piece whose affine sweep was saved is evaluated incrementally.
    if (!enclose(h, false, false, &he[side], &hdim[side], slot, dim)) he[side] = Interval::entire();
    if (last_affine_ok && affine.canEvalChanged()) {
      hslot[side] = 2 * (depth + 1) + side;
      affine.save(hslot[side]);
    }
  }
  const int first = refine_lo && he[1].lo < he[0].lo ? 1 : 0;
  for (int side : {first, 1 - first}) {
    refine(*half[side], depth + 1, refine_lo, refine_hi, out, he[side], hdim[side], hslot[side]);
  }
}

// The mean-value form can only tighten the cell's own enclosure, and that enclosure is read
// only if it ends the bisection (the cell is then its own final piece); otherwise the bounds
// come from the pieces. Its lower end is at most f(m) - sum_j |G_j| h_j for the interval
// gradient G over the cell, and |G_j| >= |df/dx_j (m)|, so with the centre's value and gradient
// (computed anyway, for the corner start) it is at most f(m) - sum_j |g_j| h_j (upper end: at
// least f(m) + sum ...), up to rounding (1e-9 relative covers the point evaluation's error,
// kCertificateUlps). Where even that cannot end the bisection the form is not computed: the
// same pieces and bounds, without the costliest part of the cell's enclosure (an interval
// gradient sweep, where it could not decide).
bool UtilBounder::Impl::meanValueMayDecide(std::span<const Interval> box, bool need_lo,
                                           bool need_hi, const UtilBounds& out) const {
  if (options.certify_depth == 0 || !std::isfinite(centre_value)) return true;
  double spread = 0;
  for (std::size_t j = 0; j < box.size(); ++j)
    spread += std::fabs(grad[j]) * (0.5 * box[j].width());
  if (!std::isfinite(spread)) return true;
  const double slack = 1e-9 * (1 + std::fabs(centre_value) + spread);
  const double lo_at_most = centre_value - spread + slack;
  const double hi_at_least = centre_value + spread - slack;
  const bool lo_refined_anyway = lo_at_most < out.lo - kRefineTol;
  const bool hi_refined_anyway = hi_at_least > out.hi + kRefineTol && hi_at_least > hi_enough;
  return (need_lo && !lo_refined_anyway) || (need_hi && !hi_refined_anyway);
}

// What each caller reads decides what is refined. bound() (the decomposition): util_lo is the
// certified lower bound, while the upper certificate only checks util_hi and reports its gap
// (util_hi is an attained value either way), so only the minimum is bisected and hi_bound is
// the maximum over the same pieces. boundMax() (the time-extended
// decomposition) answers with hi_bound, so there the maximum is bisected.
void UtilBounder::Impl::certify(std::span<const Interval> box, bool need_lo, UtilBounds* out) {
  out->lo_bound = kInf;
  out->hi_bound = -kInf;
  hi_follows_lo = need_lo;
  const bool need_hi = !need_lo;
  Interval e;
  int dim = 0;
  const bool mean_value = meanValueMayDecide(box, need_lo, need_hi, *out);
  if (!enclose(box, true, mean_value, &e, &dim)) e = Interval::entire();
  int slot = -1;
  if (last_affine_ok && affine.canEvalChanged()) {
    slot = 0;
    affine.save(slot);
  }
  refine(box, 0, need_lo, need_hi, out, e, dim, slot);
  if (!need_lo) out->lo_bound = -kInf;
  if (std::isnan(out->lo_bound)) out->lo_bound = -kInf;
  if (std::isnan(out->hi_bound)) out->hi_bound = kInf;
}

namespace {

double certificateTolerance(double value) {
  return kCertificateUlps * std::numeric_limits<double>::epsilon() *
         std::max(1.0, std::fabs(value));
}

}  // namespace

bool UtilBoundsOptions::IsValid(std::string* error) const {
  auto bad = [error](const char* field, const std::string& range, int got) {
    *error = std::string("UtilBoundsOptions.") + field + " must be " + range + " (got " +
             std::to_string(got) + ")";
    return false;
  };
  if (starts < 1) return bad("starts", "at least 1", starts);
  if (corners < 0) return bad("corners", "at least 0", corners);
  if (interior < 0) return bad("interior", "at least 0", interior);
  if (certify_depth < 0 || certify_depth > 30)
    return bad("certify_depth", "from 0 to 30", certify_depth);
  if (max_evals < 1) return bad("max_evals", "at least 1", max_evals);
  return true;
}

bool checkUtilCertificate(const UtilBounds& u, double* gap_lo, double* gap_hi, std::string* why) {
  const double lo_gap = u.lo - u.lo_bound, hi_gap = u.hi_bound - u.hi;
  if (lo_gap < -certificateTolerance(u.lo)) {
    *why = "certified lower bound " + roundTripText(u.lo_bound) + " lies above util " +
           roundTripText(u.lo) + " attained in the cell";
    return false;
  }
  if (hi_gap < -certificateTolerance(u.hi)) {
    *why = "certified upper bound " + roundTripText(u.hi_bound) + " lies below util " +
           roundTripText(u.hi) + " attained in the cell";
    return false;
  }
  *gap_lo = std::isnan(lo_gap) ? kInf : std::max(0.0, lo_gap);
  *gap_hi = std::isnan(hi_gap) ? kInf : std::max(0.0, hi_gap);
  return true;
}

UtilBounder::UtilBounder(const Tape& spec_tape, uint32_t util_output, UtilBoundsOptions options)
    : impl_(std::make_unique<Impl>(spec_tape, util_output, options)) {}

UtilBounder::~UtilBounder() = default;

UtilBounds UtilBounder::bound(std::span<const Interval> box) { return impl_->bound(box, true, {}); }

UtilBounds UtilBounder::boundMax(std::span<const Interval> box, std::span<const double> offsets) {
  return impl_->bound(box, false, offsets);
}

UtilBounds UtilBounder::Impl::bound(std::span<const Interval> box, bool need_lo,
                                    std::span<const double> offsets) {
  Impl& m = *this;
  UtilBounds out;
  for (std::size_t j = 0; j < box.size(); ++j) m.centre[j] = box[j].mid();
  m.gradient.eval(m.centre, 0, &m.centre_value, m.grad);
  for (double& g : m.grad) {
    if (!std::isfinite(g)) g = 0;
  }
  // The samples: corners from the cache of lattice vertices where they are there
  // (runtime/optim/point_cache.h), the rest evaluated together (ValueEvaluator::evalEach: the
  // values valueAt gives, a few points per sweep).
  const bool cache_corners =
      PointCache::cacheable(box.size()) && box.size() == m.corner_values.dims();
  const std::size_t n = box.size();
  m.batch_index.clear();
  m.batch_points.clear();
  for (int i = 0; i < m.pattern.size(); ++i) {
    m.pattern.point(i, box, m.x);
    if (cache_corners && m.pattern.isCorner(i)) {
      if (const double* hit = m.corner_values.find(m.x)) {
        m.sample_values[static_cast<std::size_t>(i)] = *hit;
        continue;
      }
    }
    m.batch_index.push_back(i);
    m.batch_points.insert(m.batch_points.end(), m.x.begin(), m.x.end());
  }
  const std::size_t count = m.batch_index.size();
  m.batch_values.resize(count);
  m.batch_status.resize(count);
  m.value.evalEach(m.batch_points, count, m.batch_values, m.batch_status);
  for (std::size_t k = 0; k < count; ++k) {
    const double v = reportedValue(m.batch_status[k], m.batch_values[k]);
    const int i = m.batch_index[k];
    m.sample_values[static_cast<std::size_t>(i)] = v;
    if (cache_corners && m.pattern.isCorner(i)) {
      m.corner_values.insert(std::span<const double>(m.batch_points.data() + k * n, n), v);
    }
  }
  // Certified, the minimum's local runs can change the answer only where the certificate
  // comes close to the sampled minimum (docs/semantics.md 3: util_lo is the optimiser's value
  // only where the certificate puts it within goal_tol of the minimum, else the certified bound,
  // which no run changes). So the certificate is computed first, against the sampled minimum,
  // and the runs follow only where its lower bound is within kSearchLoWindow of that minimum
  // (or no sample had a value). Without a certificate (fast) the runs' value is the answer.
  const double sampled_min = m.sampledMinimum();
  const bool search_lo_first = need_lo && (!m.options.certify || std::isnan(sampled_min));
  out.lo = !need_lo          ? kNaN
           : search_lo_first ? m.optimise(Sense::kMinimise, box, &out)
                             : sampled_min;
  out.hi = m.optimise(Sense::kMaximise, box, &out);
  // boundMax's offsets: the largest a whose question hi_bound + a <= 0 is still open.
  bool open = offsets.empty();
  double a_max = -kInf;
  for (double a : offsets) {
    if (!(out.hi + a > 0)) {
      open = true;
      a_max = std::max(a_max, a);
    }
  }
  m.hi_enough = offsets.empty() ? -kInf : -a_max;
  if (m.options.certify && open) {
    m.certify(box, need_lo, &out);
    if (need_lo && !search_lo_first && out.lo - out.lo_bound <= kSearchLoWindow) {
      out.lo = std::min(out.lo, m.optimise(Sense::kMinimise, box, &out));
    }
  } else {
    out.lo_bound = -kInf;
    out.hi_bound = kInf;
  }
  return out;
}

}  // namespace lc::runtime
