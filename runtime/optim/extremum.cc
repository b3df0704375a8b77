#include "runtime/optim/extremum.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "ir/text.h"
#include "ir/units.h"
#include "runtime/eval/affine_eval.h"
#include "runtime/eval/tape_eval.h"
#include "runtime/optim/sample_pattern.h"

namespace lc::runtime {
namespace {

/// s * output (s = +1 to maximise, -1 to minimise): the search below always maximises.
class SignedOutput : public BoxFunction {
 public:
  SignedOutput(const Tape& tape, double sign) : value_(tape), gradient_(tape), sign_(sign) {}
  double eval(std::span<const double> x, std::span<double> grad) override {
    ++evals;
    double v = 0;
    if (grad.empty()) {
      value_.eval(x, std::span<double>(&v, 1));
    } else {
      gradient_.eval(x, 0, &v, grad);
      for (double& g : grad) g *= sign_;
    }
    return sign_ * v;
  }
  /// The value as reported: the value evaluator's, at x (NaN where undefined).
  double at(std::span<const double> x) {
    ++evals;
    double v = 0;
    if (!value_.eval(x, std::span<double>(&v, 1)).ok) return std::nan("");
    return sign_ * v;
  }
  int evals = 0;

 private:
  ValueEvaluator value_;
  GradientEvaluator gradient_;
  double sign_;
};

struct Leaf {
  double ub;
  std::vector<Interval> box;
  std::size_t axis;                                          ///< where to split it
  bool operator<(const Leaf& o) const { return ub < o.ub; }  // max-heap on ub
};

class Search {
 public:
  Search(const Tape& tape, double sign, std::span<const Interval> box, const ExtremumOptions& o)
      : sign_(sign),
        box_(box.begin(), box.end()),
        options_(o),
        fn_(tape, sign),
        interval_(tape),
        affine_(tape),
        optimizer_(static_cast<int>(box.size()), BoxOptimizerOptions{o.local_evals, 1e-10, 0}) {}

  ExtremumResult run() {
    ExtremumResult r;
    sampleAndPolish();
    if (!stop_asked_ && !std::isfinite(best_)) {
      r.error = "the expression is not finite at any of the " + std::to_string(fn_.evals) +
                " points sampled in the joint limits";
      r.evals = fn_.evals;
      return r;
    }
    const double bound = stopAsked() ? 0 : branchAndBound(&r.boxes);
    if (stop_asked_) {
      r.stopped = true;
      r.error = "stopped before the extremum was found";
      r.evals = fn_.evals;
      return r;
    }
    r.ok = true;
    r.value = sign_ * best_;
    r.at = best_x_;
    r.bound = sign_ * bound;
    r.certified = bound - best_ <= tolerance();
    r.evals = fn_.evals;
    return r;
  }

 private:
  bool stopAsked() {
    if (!stop_asked_ && options_.should_stop) stop_asked_ = options_.should_stop();
    return stop_asked_;
  }

  double tolerance() const { return options_.rel_tol * std::max(1.0, std::abs(best_)); }

  void consider(std::span<const double> x) { consider(x, fn_.at(x)); }
  void consider(std::span<const double> x, double v) {
    if (std::isfinite(v) && v > best_) {
      best_ = v;
      best_x_.assign(x.begin(), x.end());
    }
  }

  /// Local run from x; keeps its best point when the re-evaluated value improves.
  void polish(std::span<const double> start) {
    const BoxRunResult run = optimizer_.run(fn_, Sense::kMaximise, box_, start, kInf);
    if (run.outcome != RunOutcome::kFailed && !run.best_x.empty()) consider(run.best_x);
  }

  void sampleAndPolish() {
    const int n = static_cast<int>(box_.size());
    const SamplePattern pattern(n, options_.corners, options_.interior);
    std::vector<std::pair<double, int>> ranked;
    std::vector<double> x(box_.size());
    // Asked every 64 samples and before each local run: on a long expression the sampling
    // alone can take seconds.
    for (int s = 0; s < pattern.size(); ++s) {
      if ((s & 63) == 0 && stopAsked()) return;
      pattern.point(s, box_, x);
      const double v = fn_.at(x);
      consider(x, v);
      if (std::isfinite(v)) ranked.emplace_back(v, s);
    }
    // Best first; ties by sample index, so the order is fixed.
    std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    const int runs = std::min<int>(options_.local_runs, static_cast<int>(ranked.size()));
    for (int k = 0; k < runs; ++k) {
      if (stopAsked()) return;
      pattern.point(ranked[static_cast<std::size_t>(k)].second, box_, x);
      polish(x);
    }
  }

  /// Upper bound of s * output over b (+inf when the enclosure is not finite): the tighter of
  /// the interval evaluator's best enclosure and the affine one (both sound).
  double upperBound(std::span<const Interval> b) {
    Interval e = interval_.enclose(b, 0);
    Interval a;
    // Used only when no domain may be violated in b (then it encloses every point's value).
    if (affine_.eval(b, std::span<Interval>(&a, 1)) && std::isfinite(a.lo) && std::isfinite(a.hi)) {
      e.lo = std::isnan(e.lo) ? a.lo : std::max(e.lo, a.lo);
      e.hi = std::isnan(e.hi) ? a.hi : std::min(e.hi, a.hi);
    }
    const double ub = sign_ > 0 ? e.hi : -e.lo;
    return std::isnan(ub) ? kInf : ub;
  }

  /// The axis to split b along: the largest "smear" |gradient enclosure| * width (the
  /// variable the output is most sensitive to over b), the widest side when the gradient
  /// cannot be bounded.
  std::size_t splitAxis(std::span<const Interval> b) {
    Interval value;
    grad_.resize(b.size());
    const bool ok = interval_.evalGradient(b, 0, &value, grad_);
    std::size_t axis = 0;
    double best = -1;
    for (std::size_t i = 0; i < b.size(); ++i) {
      const double g = std::max(std::abs(grad_[i].lo), std::abs(grad_[i].hi));
      const double smear = ok && std::isfinite(g) ? g * b[i].width() : kInf;
      const double key = std::isfinite(smear) ? smear : b[i].width() * 1e300;
      if (key > best) {
        best = key;
        axis = i;
      }
    }
    return axis;
  }

  /// Best-first branch and bound on the upper bound; returns the certified bound. Leaves whose
  /// bound is within the tolerance of the best value are closed; the others are split at the
  /// middle of their widest side. The centre of every new leaf is evaluated, and a local run
  /// starts from it when it improves the best value (a limited number of times).
  double branchAndBound(std::size_t* boxes) {
    std::priority_queue<Leaf> open;
    double closed_max = -kInf;
    int polishes_left = options_.local_runs;
    auto add = [&](std::vector<Interval> b) {
      ++*boxes;
      std::vector<double> centre(b.size());
      for (std::size_t i = 0; i < b.size(); ++i) centre[i] = b[i].mid();
      const double before = best_;
      consider(centre);
      if (best_ > before && polishes_left > 0) {
        --polishes_left;
        polish(centre);
      }
      const double ub = upperBound(b);
      if (ub <= best_ + tolerance()) {
        closed_max = std::max(closed_max, ub);
      } else {
        const std::size_t axis = splitAxis(b);
        open.push(Leaf{ub, std::move(b), axis});
      }
    };
    add(box_);
    uint64_t splits = 0;
    while (!open.empty() && *boxes < options_.max_boxes) {
      if (open.top().ub <= best_ + tolerance()) break;
      if ((++splits & 127) == 0 && stopAsked()) break;  // 256 boxes
      Leaf leaf = open.top();
      open.pop();
      const std::size_t axis = leaf.axis;
      if (!(leaf.box[axis].width() > 0)) {  // a point: its bound is what it is
        closed_max = std::max(closed_max, leaf.ub);
        continue;
      }
      const double mid = leaf.box[axis].mid();
      std::vector<Interval> lower = leaf.box, upper = std::move(leaf.box);
      lower[axis].hi = mid;
      upper[axis].lo = mid;
      add(std::move(lower));
      add(std::move(upper));
    }
    double bound = std::max(closed_max, best_);
    if (!open.empty()) bound = std::max(bound, open.top().ub);
    return bound;
  }

  double sign_;
  std::vector<Interval> box_;
  ExtremumOptions options_;
  SignedOutput fn_;
  IntervalEvaluator interval_;
  AffineEvaluator affine_;
  BoxOptimizer optimizer_;
  double best_ = -kInf;
  bool stop_asked_ = false;
  std::vector<double> best_x_;
  std::vector<Interval> grad_;
};

}  // namespace

bool ExtremumOptions::IsValid(std::string* error) const {
  auto bad = [error](const char* field, const char* range, double got) {
    *error = std::string("ExtremumOptions.") + field + " must be " + range + " (got " +
             roundTripText(got) + ")";
    return false;
  };
  if (corners < 0) return bad("corners", "at least 0", corners);
  if (interior < 0) return bad("interior", "at least 0", interior);
  if (local_runs < 0) return bad("local_runs", "at least 0", local_runs);
  if (local_evals < 1) return bad("local_evals", "at least 1", local_evals);
  if (!(std::isfinite(rel_tol) && rel_tol >= 0))
    return bad("rel_tol", "a finite number >= 0", rel_tol);
  if (max_boxes < 1) return bad("max_boxes", "at least 1", static_cast<double>(max_boxes));
  if (!(std::isfinite(max_work) && max_work > 0))
    return bad("max_work", "a finite number > 0", max_work);
  return true;
}

ExtremumResult findExtremum(const Tape& tape, uint32_t output, Sense sense,
                            std::span<const Interval> box, const ExtremumOptions& options) {
  ExtremumResult r;
  if (!options.IsValid(&r.error)) return r;
  if (box.size() != tape.n_vars || output >= tape.outputs.size()) {
    r.error = "internal: the box or the output does not match the tape";
    return r;
  }
  for (const Interval& b : box) {
    if (!(std::isfinite(b.lo) && std::isfinite(b.hi) && b.lo <= b.hi)) {
      r.error = "the joint limits are not a bounded box";
      return r;
    }
  }
  const Tape single = tape.extract({output});
  ExtremumOptions o = options;
  const double by_work =
      o.max_work / std::max<double>(1.0, static_cast<double>(single.code.size()));
  o.max_boxes = std::min(o.max_boxes, static_cast<std::size_t>(std::max(1000.0, by_work)));
  Search search(single, sense == Sense::kMaximise ? 1.0 : -1.0, box, o);
  return search.run();
}

ExtremumResult solveExtremum(const ExtremumRequest& request, const ExtremumOptions& options) {
  if (request.lo.size() != request.hi.size()) {
    ExtremumResult r;
    r.error = "internal: the request's box has " + std::to_string(request.lo.size()) +
              " lower and " + std::to_string(request.hi.size()) + " upper bounds";
    return r;
  }
  std::vector<Interval> box;
  for (std::size_t i = 0; i < request.lo.size(); ++i)
    box.emplace_back(request.lo[i], request.hi[i]);
  return findExtremum(request.tape, 0, request.maximise ? Sense::kMaximise : Sense::kMinimise, box,
                      options);
}

}  // namespace lc::runtime
