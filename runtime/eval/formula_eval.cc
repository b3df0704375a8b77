#include "runtime/eval/formula_eval.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lc::runtime {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// NaN (undefined) literal values violate the constraint: they count as +inf.
double literalPhi(double h) { return std::isnan(h) ? kInf : h; }
}  // namespace

FormulaEvaluator::FormulaEvaluator(const Tape& spec_tape, const Formula& formula)
    : formula_(formula), n_vars_(spec_tape.n_vars) {
  node_lit_.assign(formula.nodes.size(), -1);
  std::vector<uint32_t> outputs;
  if (!formula.nodes.empty()) collect(formula.root, &outputs);
  lit_outputs_ = outputs;
  // Conjuncts: flatten the root's nested ands; anything else is one conjunct.
  if (!formula.nodes.empty()) {
    std::vector<uint32_t> stack{formula.root};
    while (!stack.empty()) {
      const uint32_t n = stack.back();
      stack.pop_back();
      const Formula::Node& node = formula.nodes[n];
      if (node.kind == Formula::Kind::kAnd) {
        for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
          stack.push_back(*it);
        }
      } else {
        conjuncts_.push_back(n);
      }
    }
  }
  if (!lit_outputs_.empty()) {
    tape_ = std::make_unique<Tape>(spec_tape.extract(lit_outputs_));
    value_ = std::make_unique<ValueEvaluator>(*tape_);
    gradient_ = std::make_unique<GradientEvaluator>(*tape_);
    interval_ = std::make_unique<IntervalEvaluator>(*tape_);
    affine_ = std::make_unique<AffineEvaluator>(*tape_);
  }
  affine_bounds_.assign(lit_outputs_.size(), Interval());
  lit_values_.assign(lit_outputs_.size(), 0.0);
  lit_bounds_.assign(lit_outputs_.size(), Interval());
  point_box_.assign(n_vars_, Interval());
  point_bounds_.assign(lit_outputs_.size(), Interval());
  grad_bounds_.assign(n_vars_, Interval());
  smear_.assign(n_vars_, 0.0);
  lit_overflow_.assign(lit_outputs_.size(), 0);
}

void FormulaEvaluator::collect(uint32_t node, std::vector<uint32_t>* outputs) {
  const Formula::Node& n = formula_.nodes[node];
  if (n.kind == Formula::Kind::kLiteral) {
    // The same output used twice is one literal (one tape output).
    auto it = std::find(outputs->begin(), outputs->end(), n.output);
    node_lit_[node] = static_cast<int>(it - outputs->begin());
    if (it == outputs->end()) outputs->push_back(n.output);
    return;
  }
  for (uint32_t c : n.children) collect(c, outputs);
}

double FormulaEvaluator::combine(uint32_t node) const {
  const Formula::Node& n = formula_.nodes[node];
  switch (n.kind) {
    case Formula::Kind::kLiteral:
      return literalPhi(lit_values_[node_lit_[node]]);
    case Formula::Kind::kTrue:
      return -kInf;
    case Formula::Kind::kFalse:
      return kInf;
    case Formula::Kind::kAnd: {
      double v = -kInf;
      for (uint32_t c : n.children) v = std::max(v, combine(c));
      return v;
    }
    case Formula::Kind::kOr: {
      double v = kInf;
      for (uint32_t c : n.children) v = std::min(v, combine(c));
      return v;
    }
  }
  return kInf;
}

double FormulaEvaluator::phi(std::span<const double> x) {
  overflowed_ = false;
  if (formula_.nodes.empty()) return -kInf;  // no task: every point satisfies it
  if (value_) {
    const EvalStatus st = value_->eval(x, lit_values_);  // non-finite: handled by combine()
    overflowed_ = !st.ok && st.overflow;
  }
  return combine(formula_.root);
}

double FormulaEvaluator::nodeValue(uint32_t node) const { return combine(node); }

int FormulaEvaluator::activeLiteral(uint32_t node) const {
  const Formula::Node& n = formula_.nodes[node];
  if (n.kind == Formula::Kind::kLiteral) return node_lit_[node];
  if (n.kind != Formula::Kind::kAnd && n.kind != Formula::Kind::kOr) return -1;
  int best_child = -1;
  double best = 0;
  for (uint32_t c : n.children) {
    const double v = combine(c);
    const bool take = best_child < 0 || (n.kind == Formula::Kind::kAnd ? v > best : v < best);
    if (take) {
      best = v;
      best_child = static_cast<int>(c);
    }
  }
  return best_child < 0 ? -1 : activeLiteral(static_cast<uint32_t>(best_child));
}

double FormulaEvaluator::nodePhiGrad(uint32_t node, std::span<const double> x,
                                     std::span<double> grad) {
  std::fill(grad.begin(), grad.end(), 0.0);
  overflowed_ = false;
  int lit = node_lit_[node];
  double v = 0;
  if (lit < 0) {
    if (!value_) return combine(node);
    const EvalStatus vs = value_->eval(x, lit_values_);
    overflowed_ = !vs.ok && vs.overflow;
    v = combine(node);
    lit = activeLiteral(node);
    if (lit < 0 || !std::isfinite(v)) return v;  // no gradient to give
  }
  double h = 0;
  const EvalStatus st = gradient_->eval(x, static_cast<uint32_t>(lit), &h, grad);
  if (!st.ok && st.overflow) overflowed_ = true;
  if (!st.ok || std::isnan(h)) return std::numeric_limits<double>::quiet_NaN();
  return node_lit_[node] >= 0 ? h : v;
}

Interval FormulaEvaluator::combineBound(uint32_t node) const {
  const Formula::Node& n = formula_.nodes[node];
  switch (n.kind) {
    case Formula::Kind::kLiteral:
      return lit_bounds_[node_lit_[node]];
    case Formula::Kind::kTrue:
      return Interval(-kInf, -kInf);
    case Formula::Kind::kFalse:
      return Interval(kInf, kInf);
    case Formula::Kind::kAnd: {
      Interval v(-kInf, -kInf);
      for (uint32_t c : n.children) {
        const Interval b = combineBound(c);
        v = Interval(std::max(v.lo, b.lo), std::max(v.hi, b.hi));
      }
      return v;
    }
    case Formula::Kind::kOr: {
      Interval v(kInf, kInf);
      for (uint32_t c : n.children) {
        const Interval b = combineBound(c);
        v = Interval(std::min(v.lo, b.lo), std::min(v.hi, b.hi));
      }
      return v;
    }
  }
  return Interval::entire();
}

Interval FormulaEvaluator::nodeBound(uint32_t node) const { return combineBound(node); }

PhiBound FormulaEvaluator::bound(std::span<const Interval> box, bool refine) {
  std::fill(smear_.begin(), smear_.end(), 0.0);
  PhiBound out;
  if (formula_.nodes.empty()) {
    out.lo = out.hi = -kInf;
    return out;
  }
  auto undecided = [](Interval b) { return b.lo <= 0 && b.hi > 0; };
  if (interval_) out.domain_ok = interval_->eval(box, lit_bounds_);
  for (std::size_t i = 0; i < lit_bounds_.size(); ++i) {
    lit_overflow_[i] = interval_->overflowed(static_cast<uint32_t>(i)) ? 1 : 0;
    out.overflow = out.overflow || lit_overflow_[i];
    Interval& b = lit_bounds_[i];
    if (std::isnan(b.lo) || std::isnan(b.hi) || lit_overflow_[i]) b = Interval::entire();
  }
  if (!refine || !interval_) return finishBound(out);
  if (out.domain_ok && std::none_of(lit_bounds_.begin(), lit_bounds_.end(), undecided)) {
    return finishBound(out);
  }
  // Affine enclosures: its domain verdict is judged on tighter sound enclosures, so it may
  // clear a domain error the natural extension reported falsely.
  out.domain_ok = affine_->eval(box, affine_bounds_);
  for (std::size_t i = 0; i < lit_bounds_.size(); ++i) {
    Interval& b = lit_bounds_[i];
    const Interval a = affine_bounds_[i];
    const double lo = std::max(b.lo, a.lo), hi = std::min(b.hi, a.hi);
    if (lo <= hi) b = Interval(lo, hi);
    if (!undecided(b)) continue;
    const std::span<const double> g = affine_->coefficients(static_cast<uint32_t>(i));
    for (std::size_t j = 0; j < g.size(); ++j) smear_[j] = std::max(smear_[j], std::fabs(g[j]));
  }
  if (out.domain_ok) meanValueRefine(box);
  return finishBound(out);
}

// The mean-value form for literals still undecided: f(m) enclosed by interval evaluation at
// the degenerate box [m, m] (sound, unlike a double evaluation), plus G(box) (box - m).
void FormulaEvaluator::meanValueRefine(std::span<const Interval> box) {
  bool have_point = false;
  for (std::size_t i = 0; i < lit_bounds_.size(); ++i) {
    Interval& b = lit_bounds_[i];
    if (!(b.lo <= 0 && b.hi > 0)) continue;
    if (!have_point) {
      for (uint32_t j = 0; j < n_vars_; ++j) point_box_[j] = Interval(box[j].mid());
      if (!interval_->eval(point_box_, point_bounds_)) return;
      have_point = true;
    }
    Interval value;
    if (!interval_->evalGradient(box, static_cast<uint32_t>(i), &value, grad_bounds_)) continue;
    Interval mv = point_bounds_[i];
    for (uint32_t j = 0; j < n_vars_; ++j) mv = mv + grad_bounds_[j] * (box[j] - point_box_[j]);
    if (std::isnan(mv.lo) || std::isnan(mv.hi)) continue;
    const double lo = std::max(b.lo, mv.lo), hi = std::min(b.hi, mv.hi);
    if (lo <= hi) b = Interval(lo, hi);
  }
}

PhiBound FormulaEvaluator::finishBound(PhiBound out) {
  // A literal whose natural enclosure overflowed stays undecided whatever the refinements
  // gave (their intersections would narrow it again): never a certificate.
  for (std::size_t i = 0; i < lit_bounds_.size(); ++i) {
    if (lit_overflow_[i]) lit_bounds_[i] = Interval::entire();
  }
  const Interval root = combineBound(formula_.root);
  out.lo = root.lo;
  out.hi = root.hi;
  return out;
}

}  // namespace lc::runtime
