#include "runtime/cells/containment.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ir/units.h"
#include "runtime/eval/formula_eval.h"
#include "runtime/optim/box_optimizer.h"
#include "runtime/optim/sample_pattern.h"

namespace lc::runtime {

namespace {

// Sample sets (docs/semantics.md 3: centre, corners, best sampled point as starts). Certified mode
// searches harder because its searches decide which cells are worth bisecting.
constexpr int kFastCorners = 8, kFastInterior = 4;
constexpr int kCertifiedCorners = 16, kCertifiedInterior = 8;

/// The max of one conjunct's phi as a function for the optimiser.
class ConjunctFunction : public BoxFunction {
 public:
  ConjunctFunction(FormulaEvaluator* fe, uint32_t node) : fe_(fe), node_(node) {}
  double eval(std::span<const double> x, std::span<double> grad) override {
    if (grad.empty()) {
      fe_->phi(x);
      return fe_->nodeValue(node_);
    }
    return fe_->nodePhiGrad(node_, x, grad);
  }

 private:
  FormulaEvaluator* fe_;
  uint32_t node_;
};

bool sameFormula(const Formula& a, const Formula& b) {
  if (a.root != b.root || a.nodes.size() != b.nodes.size()) return false;
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    const Formula::Node& x = a.nodes[i];
    const Formula::Node& y = b.nodes[i];
    if (x.kind != y.kind || x.children != y.children) return false;
    if (x.kind == Formula::Kind::kLiteral && x.output != y.output) return false;
  }
  return true;
}

/// A formula prepared for one engine: its own copy (stable address) and evaluator.
struct Prepared {
  Prepared(const Tape& tape, const Formula& f) : formula(f), fe(tape, formula) {}
  Formula formula;
  FormulaEvaluator fe;
};

/// What one classification has learned so far.
struct Evidence {
  double found = -kInf;         ///< largest phi found at a real point of the box
  double upper = -kInf;         ///< largest proved upper bound over the decided/left-over boxes
  bool outside_proved = false;  ///< the whole box's interval lower bound of phi is > 0
  int boxes = 0;
  int failed_runs = 0;
};

}  // namespace

struct ContainmentEngine::Impl {
  Impl(const CompiledSpec& s, ContainmentOptions o)
      : spec(s),
        options(o),
        n(static_cast<int>(s.tape.n_vars)),
        optimizer(n, BoxOptimizerOptions{o.max_evals, 1e-7, 1e-12}) {
    const bool fast = o.mode == ContainmentMode::kFast;
    starts = o.nlopt_starts > 0 ? o.nlopt_starts : (fast ? 2 : 3);
    pattern = SamplePattern(n, fast ? kFastCorners : kCertifiedCorners,
                            fast ? kFastInterior : kCertifiedInterior);
    x.resize(n);
    centre.resize(n);
    grad.resize(n);
    children.assign(static_cast<std::size_t>(std::max(o.split_depth, 0) + 1) * 2,
                    std::vector<Interval>(n));
  }

  Prepared& prepare(const Formula& f);
  void note(double phi, std::span<const double> at, Evidence* ev);
  bool seekSatisfying(Prepared& p, std::span<const Interval> box, Evidence* ev);
  CellStatus settle(Prepared& p, std::span<const Interval> box, bool violated, Evidence* ev);
  uint32_t decidingNode(Prepared& p);
  ContainmentVerdict classifyCertified(Prepared& p, std::span<const Interval> box);
  bool sample(Prepared& p, std::span<const Interval> box, bool full, Evidence* ev);
  bool localSearch(Prepared& p, std::span<const Interval> box,
                   const std::vector<uint32_t>& conjuncts, Evidence* ev, bool* evidence_inside);
  ContainmentVerdict classifyFast(Prepared& p, std::span<const Interval> box);
  CellStatus prove(Prepared& p, std::span<const Interval> box, int depth, Evidence* ev);
  int splitDimension(std::span<const Interval> box, std::span<const double> smear) const;

  const CompiledSpec& spec;
  ContainmentOptions options;
  const RunControl* control = nullptr;  ///< of the classify() call under way, may be null
  bool stopped = false;                 ///< control asked to stop during this classify()
  int n;
  int starts = 2;
  BoxOptimizer optimizer;
  SamplePattern pattern;
  std::vector<std::unique_ptr<Prepared>> cache;
  std::vector<double> x, centre, grad;
  // Per-conjunct best sample from the last sample() call (start for the local runs).
  std::vector<std::vector<double>> best_sample;
  std::vector<double> best_sample_value;
  std::vector<std::vector<Interval>> children;  ///< [2*depth], [2*depth+1]: the two halves
  bool settle_verdicts = true;  ///< tell outside, mixed and unknown apart (classifyInside: no)
  // The witnesses of the classification under way: the first point with phi <= 0 and the
  // point of the largest phi found (empty until one is found).
  std::vector<double> sat_x, max_x;
};

Prepared& ContainmentEngine::Impl::prepare(const Formula& f) {
  for (auto& p : cache) {
    if (sameFormula(p->formula, f)) return *p;
  }
  cache.push_back(std::make_unique<Prepared>(spec.tape, f));
  return *cache.back();
}

// Keeps the witnesses of a phi value evaluated at a real point of the box.
void ContainmentEngine::Impl::note(double phi, std::span<const double> at, Evidence* ev) {
  if (phi > ev->found || max_x.empty()) max_x.assign(at.begin(), at.end());
  ev->found = std::max(ev->found, phi);
  if (phi <= 0 && sat_x.empty()) sat_x.assign(at.begin(), at.end());
}

// Looks for a point where the task holds among the box's samples (a box found not to be
// inside is mixed only when one is found; docs/semantics.md 3).
bool ContainmentEngine::Impl::seekSatisfying(Prepared& p, std::span<const Interval> box,
                                             Evidence* ev) {
  for (int s = 0; s < pattern.size() && sat_x.empty(); ++s) {
    pattern.point(s, box, x);
    const double v = p.fe.phi(x);
    if (!p.fe.overflowed()) note(v, x, ev);
  }
  return !sat_x.empty();
}

// The verdict of a box that is not inside: outside when its interval lower bound proved it,
// mixed when a violating and a satisfying point were both found, else unknown.
CellStatus ContainmentEngine::Impl::settle(Prepared& p, std::span<const Interval> box,
                                           bool violated, Evidence* ev) {
  if (ev->outside_proved) return CellStatus::kOutside;
  if (!violated || !settle_verdicts) return CellStatus::kUnknown;
  if (ev->found > 0 && seekSatisfying(p, box, ev)) return CellStatus::kMixed;
  return CellStatus::kUnknown;
}

// The literal that decides phi at the point of the largest phi found: and takes its largest
// child, or its smallest, down to a literal.
uint32_t ContainmentEngine::Impl::decidingNode(Prepared& p) {
  if (max_x.empty()) return kNoNode;
  p.fe.phi(max_x);
  uint32_t node = p.formula.root;
  while (p.formula.nodes[node].kind == Formula::Kind::kAnd ||
         p.formula.nodes[node].kind == Formula::Kind::kOr) {
    const Formula::Node& n = p.formula.nodes[node];
    const bool is_and = n.kind == Formula::Kind::kAnd;
    uint32_t best = n.children.front();
    for (uint32_t c : n.children) {
      const double v = p.fe.nodeValue(c), b = p.fe.nodeValue(best);
      if (is_and ? v > b : v < b) best = c;
    }
    node = best;
  }
  return p.formula.nodes[node].kind == Formula::Kind::kLiteral ? node : kNoNode;
}

// Evaluates phi at the centre and (full) the fixed corners and interior points. True as soon
// as a point with phi > 0 is found: a proof that the box is not inside.
bool ContainmentEngine::Impl::sample(Prepared& p, std::span<const Interval> box, bool full,
                                     Evidence* ev) {
  FormulaEvaluator& fe = p.fe;
  const std::vector<uint32_t>& conj = fe.conjuncts();
  best_sample.resize(conj.size(), std::vector<double>(n));
  best_sample_value.assign(conj.size(), -kInf);
  const int count = full ? pattern.size() : 1;
  for (int s = 0; s < count; ++s) {
    pattern.point(s, box, x);  // point 0 is the centre
    const double v = fe.phi(x);
    if (fe.overflowed()) continue;  // a double overflow is no evidence either way
    note(v, x, ev);
    if (v > 0) return true;
    for (std::size_t k = 0; k < conj.size(); ++k) {
      const double vk = fe.nodeValue(conj[k]);
      if (vk > best_sample_value[k]) {
        best_sample_value[k] = vk;
        best_sample[k] = x;
      }
    }
  }
  return false;
}

// Local maximisation of each listed conjunct from distinct starts (best sample, gradient
// corner, centre). Every run's best point is re-evaluated with the value evaluator; a run
// that failed is never evidence, only its points are. True if a point with phi > 0 was found.
bool ContainmentEngine::Impl::localSearch(Prepared& p, std::span<const Interval> box,
                                          const std::vector<uint32_t>& conjuncts, Evidence* ev,
                                          bool* evidence_inside) {
  FormulaEvaluator& fe = p.fe;
  *evidence_inside = true;
  const std::vector<uint32_t>& all = fe.conjuncts();
  for (uint32_t node : conjuncts) {
    const auto k = static_cast<std::size_t>(std::find(all.begin(), all.end(), node) - all.begin());
    for (int j = 0; j < n; ++j) centre[j] = box[j].mid();
    const double vc = fe.nodePhiGrad(node, centre, grad);
    if (fe.overflowed()) {  // no value, no gradient to search with: no evidence
      *evidence_inside = false;
      continue;
    }
    if (!(vc <= 0)) {  // NaN (undefined) or a violation at the centre
      note(std::isnan(vc) ? kInf : vc, centre, ev);
      return true;
    }
    std::vector<double> corner(n);
    for (int j = 0; j < n; ++j) corner[j] = grad[j] > 0 ? box[j].hi : box[j].lo;
    std::vector<std::vector<double>> start_list;
    auto add = [&](const std::vector<double>& s) {
      if (static_cast<int>(start_list.size()) < starts &&
          std::find(start_list.begin(), start_list.end(), s) == start_list.end()) {
        start_list.push_back(s);
      }
    };
    if (k < best_sample.size() && best_sample_value[k] > -kInf) add(best_sample[k]);
    add(corner);
    add(centre);
    ConjunctFunction f(&fe, node);
    bool converged = false;
    for (const auto& s : start_list) {
      const BoxRunResult r = optimizer.run(f, Sense::kMaximise, box, s, 0.0);
      if (r.outcome == RunOutcome::kFailed) ++ev->failed_runs;
      const double v = fe.phi(r.best_x);  // re-evaluated: the only value we use
      if (fe.overflowed()) continue;      // neither a counterexample nor a maximum found
      if (r.outcome == RunOutcome::kConverged) converged = true;
      note(v, r.best_x, ev);
      if (v > 0) return true;
    }
    if (!converged) *evidence_inside = false;
  }
  return false;
}

ContainmentVerdict ContainmentEngine::Impl::classifyFast(Prepared& p,
                                                         std::span<const Interval> box) {
  Evidence ev;
  ev.boxes = 1;
  ContainmentVerdict v;
  v.phi_upper = kInf;  // fast mode proves nothing
  bool evidence_inside = false;
  std::vector<uint32_t> conj;
  for (uint32_t c : p.fe.conjuncts()) {
    if (p.fe.kind(c) != Formula::Kind::kTrue) conj.push_back(c);
  }
  if (sample(p, box, true, &ev) || localSearch(p, box, conj, &ev, &evidence_inside)) {
    v.violation_found = true;
    // Outside needs a proof: fast mode's one interval bound, sought only without a
    // satisfying point (which refutes it).
    if (!settle_verdicts) {
      v.status = CellStatus::kUnknown;
    } else if (seekSatisfying(p, box, &ev)) {
      v.status = CellStatus::kMixed;
    } else {
      v.status = p.fe.bound(box, true).lo > 0 ? CellStatus::kOutside : CellStatus::kUnknown;
    }
  } else {
    // Local maxima <= 0 from converged runs: evidence, not proof (docs/semantics.md 3).
    v.status = evidence_inside ? CellStatus::kInside : CellStatus::kUnknown;
  }
  v.phi_found = ev.found;
  v.boxes = ev.boxes;
  v.failed_runs = ev.failed_runs;
  return v;
}

int ContainmentEngine::Impl::splitDimension(std::span<const Interval> box,
                                            std::span<const double> smear) const {
  // Widest side first; among sides of (relatively) equal width the one along which phi
  // varies most (largest smear), then the lowest index.
  int best = 0;
  for (int j = 1; j < n; ++j) {
    const double wb = box[best].width(), wj = box[j].width();
    if (wj > wb * (1 + 1e-9)) {
      best = j;
    } else if (wj >= wb * (1 - 1e-9) && smear[j] > smear[best]) {
      best = j;
    }
  }
  return best;
}

// Certified containment of a box: inside only when proved by intervals on the box or on
// every piece of its bisection; kOutside here means "not inside": a point with phi > 0 was
// found or a piece was proved to fail (settle() names the cell's verdict); otherwise unknown.
CellStatus ContainmentEngine::Impl::prove(Prepared& p, std::span<const Interval> box, int depth,
                                          Evidence* ev) {
  FormulaEvaluator& fe = p.fe;
  if (stopped || (control && control->stopRequested())) {
    stopped = true;
    return CellStatus::kUnknown;
  }
  ++ev->boxes;
  const PhiBound b = fe.bound(box, true);
  if (b.lo > 0) {
    for (int j = 0; j < n; ++j) centre[j] = box[j].mid();
    const double v = fe.phi(centre);
    if (!fe.overflowed()) note(v, centre, ev);
    ev->outside_proved = depth == 0;
    return CellStatus::kOutside;
  }
  if (b.domain_ok && b.hi <= 0) {
    ev->upper = std::max(ev->upper, b.hi);
    return CellStatus::kInside;
  }
  // Conjuncts not yet proved <= 0, and the split side, before sampling changes fe's state.
  std::vector<uint32_t> undecided;
  for (uint32_t c : fe.conjuncts()) {
    if (!b.domain_ok || fe.nodeBound(c).hi > 0) undecided.push_back(c);
  }
  const int dim = splitDimension(box, fe.smear());
  if (sample(p, box, depth == 0, ev)) return CellStatus::kOutside;
  if (depth == 0) {
    bool evidence_inside = false;
    if (localSearch(p, box, undecided, ev, &evidence_inside)) return CellStatus::kOutside;
  }
  if (depth >= options.split_depth) {
    ev->upper = std::max(ev->upper, b.domain_ok ? b.hi : kInf);
    return CellStatus::kUnknown;
  }
  std::vector<Interval>& left = children[2 * depth];
  std::vector<Interval>& right = children[2 * depth + 1];
  std::copy(box.begin(), box.end(), left.begin());
  std::copy(box.begin(), box.end(), right.begin());
  const double mid = box[dim].mid();
  left[dim].hi = mid;
  right[dim].lo = mid;
  const CellStatus a = prove(p, left, depth + 1, ev);
  if (a == CellStatus::kOutside || stopped) return a;
  const CellStatus c = prove(p, right, depth + 1, ev);
  if (c == CellStatus::kOutside) return c;
  return a == CellStatus::kInside && c == CellStatus::kInside ? CellStatus::kInside
                                                              : CellStatus::kUnknown;
}

bool ContainmentEngine::insideByOneBound(const Formula& formula, std::span<const Interval> box) {
  const PhiBound b = impl_->prepare(formula).fe.bound(box, true);
  return b.domain_ok && b.hi <= 0;
}

bool ContainmentOptions::IsValid(std::string* error) const {
  if (mode != ContainmentMode::kFast && mode != ContainmentMode::kCertified) {
    *error = "ContainmentOptions.mode is neither fast nor certified (" +
             std::to_string(static_cast<int>(mode)) + ")";
    return false;
  }
  if (split_depth < 0 || split_depth > kMaxSplitDepth) {
    *error = "ContainmentOptions.split_depth must be from 0 to " + std::to_string(kMaxSplitDepth) +
             " (got " + std::to_string(split_depth) + ")";
    return false;
  }
  if (nlopt_starts < 0 || nlopt_starts > 3) {
    *error = "ContainmentOptions.nlopt_starts must be from 0 (the mode's default) to 3 (got " +
             std::to_string(nlopt_starts) + ")";
    return false;
  }
  if (max_evals < 1) {
    *error =
        "ContainmentOptions.max_evals must be at least 1 (got " + std::to_string(max_evals) + ")";
    return false;
  }
  return true;
}

ContainmentEngine::ContainmentEngine(const CompiledSpec& spec, ContainmentOptions options)
    : impl_(std::make_unique<Impl>(spec, options)) {}

ContainmentEngine::~ContainmentEngine() = default;

ContainmentVerdict ContainmentEngine::Impl::classifyCertified(Prepared& p,
                                                              std::span<const Interval> box) {
  stopped = false;
  Evidence ev;
  ContainmentVerdict v;
  const CellStatus s = prove(p, box, 0, &ev);
  if (stopped) {
    v.stopped = true;
    return v;
  }
  v.violation_found = s == CellStatus::kOutside;
  v.status = s == CellStatus::kInside ? s : settle(p, box, v.violation_found, &ev);
  v.phi_upper = v.violation_found ? kInf : ev.upper;
  v.phi_found = ev.found;
  v.boxes = ev.boxes;
  v.failed_runs = ev.failed_runs;
  return v;
}

ContainmentVerdict ContainmentEngine::classify(const Formula& formula,
                                               std::span<const Interval> box,
                                               const RunControl* control) {
  Prepared& p = impl_->prepare(formula);
  impl_->sat_x.clear();
  impl_->max_x.clear();
  if (impl_->options.mode == ContainmentMode::kFast) {
    ContainmentVerdict v = impl_->classifyFast(p, box);
    if (v.status != CellStatus::kInside && impl_->settle_verdicts) {
      v.deciding = impl_->decidingNode(p);
    }
    return v;
  }
  impl_->control = control;
  ContainmentVerdict v = impl_->classifyCertified(p, box);
  impl_->control = nullptr;
  if (v.status != CellStatus::kInside && !v.stopped && impl_->settle_verdicts) {
    v.deciding = impl_->decidingNode(p);
  }
  return v;
}

ContainmentVerdict ContainmentEngine::classifyInside(const Formula& formula,
                                                     std::span<const Interval> box,
                                                     const RunControl* control) {
  impl_->settle_verdicts = false;
  ContainmentVerdict v = classify(formula, box, control);
  impl_->settle_verdicts = true;
  if (v.status == CellStatus::kMixed) v.status = CellStatus::kUnknown;
  return v;
}

CellStatus ContainmentEngine::settleNotInside(const Formula& formula,
                                              std::span<const Interval> box) {
  Impl& m = *impl_;
  Prepared& p = m.prepare(formula);
  m.sat_x.clear();
  m.max_x.clear();
  Evidence ev;
  if (p.fe.bound(box, true).lo > 0) {
    for (int j = 0; j < m.n; ++j) m.centre[j] = box[j].mid();
    const double v = p.fe.phi(m.centre);
    if (!p.fe.overflowed()) m.note(v, m.centre, &ev);
    return CellStatus::kOutside;
  }
  bool violated = m.sample(p, box, true, &ev);
  if (!m.seekSatisfying(p, box, &ev)) return CellStatus::kUnknown;
  if (!violated) {  // the samples all hold: search for the violation the caller knows of
    std::vector<uint32_t> conj;
    for (uint32_t c : p.fe.conjuncts()) {
      if (p.fe.kind(c) != Formula::Kind::kTrue) conj.push_back(c);
    }
    bool evidence_inside = false;
    violated = m.localSearch(p, box, conj, &ev, &evidence_inside);
  }
  return violated && ev.found > 0 ? CellStatus::kMixed : CellStatus::kUnknown;
}

std::span<const double> ContainmentEngine::satisfyingPoint() const { return impl_->sat_x; }
std::span<const double> ContainmentEngine::largestPhiPoint() const { return impl_->max_x; }

}  // namespace lc::runtime
