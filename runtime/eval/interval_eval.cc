// The interval evaluator: natural extension, interval gradient, mean-value form and the
// monotonicity test over a box.

#include "runtime/eval/interval_eval.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "runtime/eval/interval_step.h"

namespace lc::runtime {

namespace {

const Interval kUnit{0, 1};

/// Natural interval extension of one instruction; clears *ok on a domain violation.
inline Interval intervalStep(const Instr& in, const Interval* s, const Interval* x, bool* ok) {
  if (in.op == Op::kConst) return s[in.out];
  if (in.op == Op::kVar) return x[in.a];
  return intervalOpStep(in, s, ok);
}

/// Enclosures over the box of the local partial derivatives of one instruction whose value
/// enclosure is v. Where the operation may be discontinuous on the box (undecided select or
/// gate, atan2 across its branch cut) the partial towards the switching quantity is entire(),
/// so the mean-value form degrades to the natural extension instead of becoming unsound.
// One line per op, as in a table.
// clang-format off
template <typename P>
inline void intervalPartials(const Instr& in, const Interval* s, Interval v, P& p) {
  const Interval one(1.0), zero(0.0);
  const Interval a = operandCount(in.op) > 0 ? s[in.a] : Interval();
  switch (in.op) {
    case Op::kConst:
    case Op::kVar: break;
    case Op::kAdd: p = {one, one, zero}; break;
    case Op::kSub: p = {one, Interval(-1.0), zero}; break;
    case Op::kMul: p = {s[in.b], a, zero}; break;
    case Op::kDiv: p = {one / s[in.b], -(v / s[in.b]), zero}; break;
    case Op::kNeg: p.a = Interval(-1.0); break;
    case Op::kSqr: p.a = Interval(2.0) * a; break;
    case Op::kPowInt: {
      const auto n = static_cast<int32_t>(in.b);
      p.a = n == 0 ? zero : Interval(static_cast<double>(n)) * powInt(a, n - 1);
      break;
    }
    case Op::kPow: {
      const Interval b = s[in.b];
      p = {b * pow(a, b - one), v * log(a), zero};
      break;
    }
    case Op::kSqrt: p.a = Interval(0.5) / v; break;
    case Op::kExp: p.a = v; break;
    case Op::kLog: p.a = one / a; break;
    case Op::kSin: p.a = cos(a); break;
    case Op::kCos: p.a = -sin(a); break;
    case Op::kTan: p.a = one + sqr(v); break;
    case Op::kAsin: p.a = one / sqrt(one - sqr(a)); break;
    case Op::kAcos: p.a = -(one / sqrt(one - sqr(a))); break;
    case Op::kAtan: p.a = one / (one + sqr(a)); break;
    case Op::kAtan2: {
      const Interval xb = s[in.b];
      if (a.lo <= 0 && a.hi >= 0 && xb.lo <= 0) {
        p = {Interval::entire(), Interval::entire(), zero};
      } else {
        const Interval r2 = sqr(xb) + sqr(a);
        p = {xb / r2, -(a / r2), zero};
      }
      break;
    }
    case Op::kAbs: p.a = a.lo > 0 ? one : a.hi < 0 ? Interval(-1.0) : Interval(-1.0, 1.0); break;
    case Op::kMin: {
      const Interval b = s[in.b];
      p = a.hi <= b.lo ? P{one, zero, zero} : b.hi <= a.lo ? P{zero, one, zero}
                                                           : P{kUnit, kUnit, zero};
      break;
    }
    case Op::kMax: {
      const Interval b = s[in.b];
      p = a.lo >= b.hi ? P{one, zero, zero} : b.lo >= a.hi ? P{zero, one, zero}
                                                           : P{kUnit, kUnit, zero};
      break;
    }
    case Op::kSelect:
      p = a.hi <= 0 ? P{zero, one, zero} : a.lo > 0 ? P{zero, zero, one}
                                                    : P{Interval::entire(), kUnit, kUnit};
      break;
    case Op::kGate:
      p = a.hi <= 0 ? P{zero, one, zero} : a.lo > 0 ? P{zero, zero, zero}
                                                    : P{Interval::entire(), kUnit, zero};
      break;
  }
}
// clang-format on

Interval intersect(Interval a, Interval b) {
  const Interval r{std::max(a.lo, b.lo), std::min(a.hi, b.hi)};
  return r.lo <= r.hi ? r : b;
}

}  // namespace

IntervalEvaluator::IntervalEvaluator(const Tape& tape)
    : tape_(tape),
      slots_(tape.n_slots, Interval()),
      adjoint_(tape.n_slots, Interval()),
      partials_(tape.code.size(), Partial{}),
      point_(tape.n_vars, Interval()),
      grad_(tape.n_vars, Interval()),
      low_face_(tape.n_vars, Interval()),
      high_face_(tape.n_vars, Interval()),
      violated_(tape.code.size(), 0),
      overflowed_(tape.code.size(), 0),
      live_(tape.n_slots, 0) {
  for (const Instr& ins : tape.code) {
    if (ins.op == Op::kConst) slots_[ins.out] = Interval(tape.constants.at(ins.a));
  }
}

template <bool kPartials>
bool IntervalEvaluator::forward(std::span<const Interval> x) {
  if (any_violation_) std::fill(violated_.begin(), violated_.end(), 0);
  if (any_overflow_) std::fill(overflowed_.begin(), overflowed_.end(), 0);
  any_violation_ = false;
  any_overflow_ = false;
  constexpr double kMax = std::numeric_limits<double>::max();
  auto bounded = [](Interval v) { return std::fabs(v.lo) < kMax && std::fabs(v.hi) < kMax; };
  Interval* s = slots_.data();
  for (std::size_t k = 0; k < tape_.code.size(); ++k) {
    const Instr& in = tape_.code[k];
    if (in.op == Op::kConst) continue;
    bool ok = true;
    s[in.out] = intervalStep(in, s, x.data(), &ok);
    if (!ok) {
      violated_[k] = 1;
      any_violation_ = true;
    } else if (in.op != Op::kVar && in.op != Op::kGate && !bounded(s[in.out])) {
      // Overflow: finite operands, an endpoint past the double range (kGate's -inf is a value).
      const int n = operandCount(in.op);
      if ((n < 1 || bounded(s[in.a])) && (n < 2 || bounded(s[in.b])) &&
          (n < 3 || bounded(s[in.c]))) {
        overflowed_[k] = 1;
        any_overflow_ = true;
      }
    }
    if constexpr (kPartials) intervalPartials(in, s, s[in.out], partials_[k]);
  }
  return !any_violation_;
}

bool IntervalEvaluator::domainOk(std::span<const uint32_t> roots) {
  if (!any_violation_) return true;
  return !anyLive(roots, violated_);
}

bool IntervalEvaluator::overflowed(uint32_t output) {
  if (!any_overflow_) return false;
  const uint32_t slot = tape_.outputs.at(output);
  return anyLive({&slot, 1}, overflowed_);
}

bool IntervalEvaluator::anyLive(std::span<const uint32_t> roots, const std::vector<char>& flags) {
  // A violation counts only where the roots depend on it over the box: not in the branch of a
  // select or gate that its condition rules out on the whole box.
  std::fill(live_.begin(), live_.end(), 0);
  for (uint32_t r : roots) live_[r] = 1;
  const Interval* s = slots_.data();
  for (std::size_t k = tape_.code.size(); k-- > 0;) {
    const Instr& in = tape_.code[k];
    if (!live_[in.out]) continue;
    if (flags[k]) return true;
    const int n = operandCount(in.op);
    if (opInfo(in.op).conditional) {  // the condition, and the branches it may take
      const Interval h = s[in.a];
      live_[in.a] = 1;
      if (!(h.lo > 0)) live_[in.b] = 1;
      if (n > 2 && !(h.hi <= 0)) live_[in.c] = 1;
      continue;
    }
    if (n > 0) live_[in.a] = 1;
    if (n > 1) live_[in.b] = 1;
    if (n > 2) live_[in.c] = 1;
  }
  return false;
}

bool IntervalEvaluator::eval(std::span<const Interval> x, std::span<Interval> out) {
  forward<false>(x);
  const bool ok = domainOk(tape_.outputs);
  for (std::size_t k = 0; k < tape_.outputs.size() && k < out.size(); ++k) {
    out[k] = slots_[tape_.outputs[k]];
  }
  return ok;
}

bool IntervalEvaluator::evalGradient(std::span<const Interval> x, uint32_t output, Interval* value,
                                     std::span<Interval> grad) {
  forward<true>(x);
  const uint32_t out_slot = tape_.outputs.at(output);
  const bool ok = domainOk({&out_slot, 1});
  if (value) *value = slots_[out_slot];
  for (Interval& g : grad) g = Interval(0.0);
  std::fill(adjoint_.begin(), adjoint_.end(), Interval(0.0));
  Interval* adj = adjoint_.data();
  adj[out_slot] = Interval(1.0);
  for (std::size_t k = tape_.code.size(); k-- > 0;) {
    const Instr& in = tape_.code[k];
    const Interval g = adj[in.out];
    if (g.lo == 0 && g.hi == 0) continue;
    const Partial& p = partials_[k];
    const int n = operandCount(in.op);
    if (in.op == Op::kVar) {
      if (in.a < grad.size()) grad[in.a] = grad[in.a] + g;
      continue;
    }
    if (n > 0) adj[in.a] = adj[in.a] + p.a * g;
    if (n > 1) adj[in.b] = adj[in.b] + p.b * g;
    if (n > 2) adj[in.c] = adj[in.c] + p.c * g;
  }
  return ok;
}

Interval IntervalEvaluator::centred(std::span<const Interval> box, uint32_t output,
                                    std::span<const Interval> grad) {
  // Centre as a degenerate box: f(m) is enclosed, not merely approximated in double.
  for (uint32_t i = 0; i < tape_.n_vars; ++i) {
    const double m = box[i].mid();
    if (!std::isfinite(m)) return Interval::entire();
    point_[i] = Interval(m);
  }
  forward<false>(point_);
  Interval mv = slots_[tape_.outputs.at(output)];
  for (uint32_t i = 0; i < tape_.n_vars; ++i) mv = mv + grad[i] * (box[i] - point_[i]);
  return mv;
}

Interval IntervalEvaluator::meanValue(std::span<const Interval> x, uint32_t output) {
  Interval natural;
  // With a domain violation in the box the function may be undefined on part of a segment
  // from the centre, where the mean-value theorem does not apply: natural extension only.
  if (!evalGradient(x, output, &natural, grad_)) return natural;
  return intersect(centred(x, output, grad_), natural);
}

Interval IntervalEvaluator::enclose(std::span<const Interval> x, uint32_t output) {
  Interval natural;
  if (!evalGradient(x, output, &natural, grad_)) return natural;
  Interval best = intersect(centred(x, output, grad_), natural);
  // Along axes where the gradient enclosure has one sign f is monotone on the box, so its
  // minimum lies on the face at the low end of the increasing axes (and the high end of the
  // decreasing ones), its maximum on the opposite face. The gradient enclosure over the box
  // stays valid over those faces.
  bool monotone = false;
  for (uint32_t i = 0; i < tape_.n_vars; ++i) {
    low_face_[i] = high_face_[i] = x[i];
    if (grad_[i].lo >= 0 || grad_[i].hi <= 0) {
      const bool up = grad_[i].lo >= 0;
      low_face_[i] = Interval(up ? x[i].lo : x[i].hi);
      high_face_[i] = Interval(up ? x[i].hi : x[i].lo);
      monotone = true;
    }
  }
  if (!monotone) return best;
  const uint32_t out_slot = tape_.outputs.at(output);
  forward<false>(low_face_);
  const double lo_natural = slots_[out_slot].lo;
  const double lo = std::max(lo_natural, centred(low_face_, output, grad_).lo);
  forward<false>(high_face_);
  const double hi_natural = slots_[out_slot].hi;
  const double hi = std::min(hi_natural, centred(high_face_, output, grad_).hi);
  return intersect(Interval(std::max(best.lo, lo), std::min(best.hi, hi)), best);
}

template bool IntervalEvaluator::forward<true>(std::span<const Interval>);
template bool IntervalEvaluator::forward<false>(std::span<const Interval>);

}  // namespace lc::runtime
