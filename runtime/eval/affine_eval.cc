#include "runtime/eval/affine_eval.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "runtime/eval/interval_step.h"
#include "runtime/eval/sincos_memo.h"

namespace lc::runtime {

namespace {

// Two units in the last place relative: bounds one rounding (or one libm call) of a result.
constexpr double kU = 2.0 * std::numeric_limits<double>::epsilon();
// Absolute slack per operation, for underflow.
constexpr double kTiny = 1e-300;
constexpr uint32_t kNoSlot = 0xffffffffu;

double mag(Interval v) { return std::max(std::fabs(v.lo), std::fabs(v.hi)); }

Interval intersect(Interval a, Interval b) {
  const double lo = std::max(a.lo, b.lo), hi = std::min(a.hi, b.hi);
  return lo <= hi ? Interval(lo, hi) : a;  // both sound: disjoint only through NaN; keep a
}

bool finiteInterval(Interval v) { return std::isfinite(v.lo) && std::isfinite(v.hi); }

/// Natural interval step: the same rules and domain checks as IntervalEvaluator.
Interval naturalStep(const Instr& in, const Tape& tape, const Interval* s,
                     std::span<const Interval> box, bool* ok) {
  if (in.op == Op::kConst) return Interval(tape.constants[in.a]);
  if (in.op == Op::kVar) return box[in.a];
  return intervalOpStep(in, s, ok);
}

}  // namespace

AffineEvaluator::AffineEvaluator(const Tape& tape) : tape_(tape), n_(tape.n_vars) {
  c_.assign(tape.n_slots, 0.0);
  r_.assign(tape.n_slots, 0.0);
  rad_.assign(tape.n_slots, 0.0);
  g_.assign(static_cast<std::size_t>(tape.n_slots) * n_, 0.0);
  affine_.assign(tape.n_slots, 0);
  iv_.assign(tape.n_slots, Interval());
  // Which variables each instruction depends on (through its operands): evalChanged's guide.
  if (canEvalChanged()) {
    std::vector<uint64_t> slot_deps(tape.n_slots, 0);
    depends_.resize(tape.code.size());
    for (std::size_t k = 0; k < tape.code.size(); ++k) {
      const Instr& in = tape.code[k];
      uint64_t d = 0;
      if (in.op == Op::kVar) {
        d = uint64_t{1} << in.a;
      } else if (in.op != Op::kConst) {
        const int n = operandCount(in.op);
        if (n > 0) d |= slot_deps[in.a];
        if (n > 1) d |= slot_deps[in.b];
        if (n > 2) d |= slot_deps[in.c];
      }
      slot_deps[in.out] = d;
      depends_[k] = d;
    }
  }
}

void AffineEvaluator::save(int level) {
  if (saved_.size() <= static_cast<std::size_t>(level))
    saved_.resize(static_cast<std::size_t>(level) + 1);
  Saved& s = saved_[static_cast<std::size_t>(level)];
  s.c = c_;
  s.r = r_;
  s.g = g_;
  s.rad = rad_;
  s.affine = affine_;
  s.iv = iv_;
}

bool AffineEvaluator::evalChanged(std::span<const Interval> box, int level, uint32_t var,
                                  std::span<Interval> out) {
  const Saved& s = saved_.at(static_cast<std::size_t>(level));
  std::copy(s.c.begin(), s.c.end(), c_.begin());
  std::copy(s.r.begin(), s.r.end(), r_.begin());
  std::copy(s.g.begin(), s.g.end(), g_.begin());
  std::copy(s.rad.begin(), s.rad.end(), rad_.begin());
  std::copy(s.affine.begin(), s.affine.end(), affine_.begin());
  std::copy(s.iv.begin(), s.iv.end(), iv_.begin());
  // The saved sweep passed every domain check, so the instructions not recomputed did too.
  bool ok = true;
  const uint64_t bit = uint64_t{1} << var;
  for (std::size_t k = 0; k < tape_.code.size(); ++k) {
    if (depends_[k] & bit) ok = step(tape_.code[k], box) && ok;
  }
  for (std::size_t k = 0; k < tape_.outputs.size() && k < out.size(); ++k) {
    out[k] = iv_[tape_.outputs[k]];
  }
  return ok;
}

double AffineEvaluator::computeRadius(uint32_t slot) const {
  const double* gs = g(slot);
  double sum = r_[slot];
  for (uint32_t i = 0; i < n_; ++i) sum += std::fabs(gs[i]);
  return sum * (1 + n_ * kU) + kTiny;  // rounded up
}

Interval AffineEvaluator::range(uint32_t slot) const { return iv_[slot]; }

void AffineEvaluator::setInterval(uint32_t slot, Interval v) {
  iv_[slot] = v;
  double* gs = g(slot);
  std::fill(gs, gs + n_, 0.0);
  if (!finiteInterval(v)) {
    affine_[slot] = 0;
    return;
  }
  affine_[slot] = 1;
  if (v.lo == v.hi) {  // a sound point enclosure is the exact value (constants)
    c_[slot] = v.lo;
    r_[slot] = 0;
  } else {
    c_[slot] = 0.5 * v.lo + 0.5 * v.hi;
    r_[slot] =
        (0.5 * v.hi - 0.5 * v.lo) * (1 + kU) + kU * (std::fabs(v.lo) + std::fabs(v.hi)) + kTiny;
  }
  rad_[slot] = computeRadius(slot);
}

// Adds the rounding error of the centre and coefficients (extra: the op's own error terms),
// then intersects the form's range with the natural enclosure already in iv_[slot].
void AffineEvaluator::finish(uint32_t slot, double extra_err) {
  double err = kU * std::fabs(c_[slot]) + extra_err;
  const double* gs = g(slot);
  for (uint32_t i = 0; i < n_; ++i) err += kU * std::fabs(gs[i]);
  r_[slot] = (r_[slot] + err) * (1 + 4 * kU) + kTiny;
  const double rad = computeRadius(slot);
  rad_[slot] = rad;
  if (!std::isfinite(c_[slot]) || !std::isfinite(rad)) {
    affine_[slot] = 0;
    return;
  }
  affine_[slot] = 1;
  const Interval form(nextDown(c_[slot] - rad), nextUp(c_[slot] + rad));
  iv_[slot] = intersect(iv_[slot], form);
}

void AffineEvaluator::copySlot(uint32_t out, uint32_t from) {
  c_[out] = c_[from];
  r_[out] = r_[from];
  rad_[out] = rad_[from];
  std::copy(g(from), g(from) + n_, g(out));
  affine_[out] = affine_[from];
  iv_[out] = intersect(iv_[out], iv_[from]);
}

void AffineEvaluator::addSub(uint32_t out, uint32_t a, uint32_t b, double sign) {
  c_[out] = c_[a] + sign * c_[b];
  const double *ga = g(a), *gb = g(b);
  double* go = g(out);
  for (uint32_t i = 0; i < n_; ++i) go[i] = ga[i] + sign * gb[i];
  r_[out] = r_[a] + r_[b];
  finish(out, 0);
}

// (ca + Da)(cb + Db) = ca cb + ca Lb + cb La + [ca Rb + cb Ra + Da Db].
void AffineEvaluator::mul(uint32_t out, uint32_t a, uint32_t b) {
  const double ca = c_[a], cb = c_[b];
  const double ra = radius(a), rb = radius(b);
  const double *ga = g(a), *gb = g(b);
  double* go = g(out);
  double err = 0;
  for (uint32_t i = 0; i < n_; ++i) {
    const double t1 = ca * gb[i], t2 = cb * ga[i];
    go[i] = t1 + t2;
    err += 2 * kU * (std::fabs(t1) + std::fabs(t2));
  }
  c_[out] = ca * cb;
  r_[out] = std::fabs(ca) * r_[b] + std::fabs(cb) * r_[a] + ra * rb;
  finish(out, err);
}

// (ca + D)^2 = ca^2 + 2 ca L + 2 ca R + D^2, D^2 in [0, rad^2] = rad^2/2 +- rad^2/2.
void AffineEvaluator::sqrSlot(uint32_t out, uint32_t a) {
  const double ca = c_[a], rad = radius(a);
  const double half = 0.5 * rad * rad;
  const double* ga = g(a);
  double* go = g(out);
  for (uint32_t i = 0; i < n_; ++i) go[i] = 2 * ca * ga[i];
  c_[out] = ca * ca + half;
  r_[out] = 2 * std::fabs(ca) * r_[a] + half;
  finish(out, kU * (ca * ca + half));
}

// f(a) = f0 + d1 (La + Ra) + f''(xi)/2 (a - ca)^2 with |f''|/2 <= half_d2_max on the hull of
// the slot's range and its centre; f0 and d1 carry one libm rounding each.
void AffineEvaluator::linearise(uint32_t out, uint32_t a, double f0, double d1,
                                double half_d2_max) {
  const double rad = radius(a);
  const double* ga = g(a);
  double* go = g(out);
  for (uint32_t i = 0; i < n_; ++i) go[i] = d1 * ga[i];
  c_[out] = f0;
  r_[out] = std::fabs(d1) * r_[a] + half_d2_max * rad * rad;
  finish(out, kU * (std::fabs(f0) + std::fabs(d1) * rad));
}

void AffineEvaluator::varForm(uint32_t o, Interval x, uint32_t var) {
  double* go = g(o);
  std::fill(go, go + n_, 0.0);
  go[var] = 0.5 * x.hi - 0.5 * x.lo;
  c_[o] = 0.5 * x.lo + 0.5 * x.hi;
  r_[o] = kU * (std::fabs(x.lo) + std::fabs(x.hi));
  finish(o, 0);
}

void AffineEvaluator::negSlot(uint32_t out, uint32_t a) {
  c_[out] = -c_[a];
  r_[out] = r_[a];
  for (uint32_t i = 0; i < n_; ++i) g(out)[i] = -g(a)[i];
  finish(out, 0);
}

// By an exact constant: a * (1/cb), the reciprocal's rounding added to the error.
bool AffineEvaluator::divByConstant(uint32_t out, uint32_t a, uint32_t b) {
  if (r_[b] != 0 || c_[b] == 0 || !std::all_of(g(b), g(b) + n_, [](double v) { return v == 0; })) {
    return false;
  }
  const double inv = 1.0 / c_[b];
  const double rad = radius(a);
  c_[out] = c_[a] * inv;
  for (uint32_t i = 0; i < n_; ++i) g(out)[i] = g(a)[i] * inv;
  r_[out] = r_[a] * std::fabs(inv);
  finish(out, 2 * kU * (std::fabs(c_[a]) + rad) * std::fabs(inv));
  return true;
}

// sin, cos, exp and sqrt linearised at the centre; false where the rule does not apply (sqrt
// is not C^2 up to 0: intervals only).
bool AffineEvaluator::smoothUnary(const Instr& in) {
  const uint32_t o = in.out;
  const double ca = c_[in.a];
  const Interval h = hull(iv_[in.a], Interval(ca));
  // iv_[o] is the natural step over iv_[in.a]: sin(h) itself when the centre lies inside
  // the operand's enclosure (almost always), so it is not computed twice.
  const bool same = h.lo == iv_[in.a].lo && h.hi == iv_[in.a].hi;
  // (memoSin/memoCos: libm's bits; the centres repeat along the lattice.)
  if (in.op == Op::kSin) {
    linearise(o, in.a, memoSin(ca), memoCos(ca), 0.5 * mag(same ? iv_[o] : sin(h)));
  } else if (in.op == Op::kCos) {
    linearise(o, in.a, memoCos(ca), -memoSin(ca), 0.5 * mag(same ? iv_[o] : cos(h)));
  } else if (in.op == Op::kExp) {
    const double e = std::exp(ca);
    linearise(o, in.a, e, e, 0.5 * exp(h).hi);
  } else {
    if (!(h.lo > 0)) return false;
    const double s = std::sqrt(ca);
    // |f''| / 2 = 1 / (8 x^1.5), largest at h.lo; rounded up by a few ulps.
    const double half = 0.125 / (h.lo * std::sqrt(h.lo)) * (1 + 8 * kU);
    linearise(o, in.a, s, 0.5 / s, half);
  }
  return true;
}

// min, max, select and gate where the box decides which operand the result is: its form.
bool AffineEvaluator::decidedBranch(const Instr& in) {
  const uint32_t o = in.out;
  const Interval a = iv_[in.a];
  uint32_t from = kNoSlot;
  if (in.op == Op::kMin || in.op == Op::kMax) {
    const Interval b = iv_[in.b];
    const bool a_low = a.hi <= b.lo, b_low = b.hi <= a.lo;
    const bool take_a = in.op == Op::kMin ? a_low : b_low;
    const bool take_b = in.op == Op::kMin ? b_low : a_low;
    from = take_a ? in.a : take_b ? in.b : from;
  } else if (a.hi <= 0) {
    from = in.b;  // select and gate: the condition holds on the whole box
  } else if (in.op == Op::kSelect && a.lo > 0) {
    from = in.c;
  }
  if (from == kNoSlot) return false;
  copySlot(o, from);
  return true;
}

// The op's affine rule, if one applies to its operands' forms; false: the natural enclosure.
bool AffineEvaluator::affineRule(const Instr& in) {
  const bool fa = operandCount(in.op) > 0 && affine_[in.a];
  const bool fb = operandCount(in.op) > 1 && affine_[in.b];
  switch (in.op) {
    case Op::kConst:
    case Op::kVar:
      return false;  // step() sets their forms
    case Op::kAdd:
      if (fa && fb) addSub(in.out, in.a, in.b, 1);
      return fa && fb;
    case Op::kSub:
      if (fa && fb) addSub(in.out, in.a, in.b, -1);
      return fa && fb;
    case Op::kNeg:
      if (fa) negSlot(in.out, in.a);
      return fa;
    case Op::kMul:
      if (fa && fb) mul(in.out, in.a, in.b);
      return fa && fb;
    case Op::kSqr:
      if (fa) sqrSlot(in.out, in.a);
      return fa;
    case Op::kDiv:
      return fa && fb && divByConstant(in.out, in.a, in.b);
    case Op::kSin:
    case Op::kCos:
    case Op::kExp:
    case Op::kSqrt:
      return fa && smoothUnary(in);
    case Op::kMin:
    case Op::kMax:
    case Op::kSelect:
    case Op::kGate:
      return decidedBranch(in);
    case Op::kPowInt:  // no affine rule: the natural enclosure alone
    case Op::kPow:
    case Op::kLog:
    case Op::kTan:
    case Op::kAsin:
    case Op::kAcos:
    case Op::kAtan:
    case Op::kAtan2:
    case Op::kAbs:
      return false;
  }
  return false;
}

bool AffineEvaluator::step(const Instr& in, std::span<const Interval> box) {
  bool ok = true;
  const uint32_t o = in.out;
  iv_[o] = naturalStep(in, tape_, iv_.data(), box, &ok);
  if (in.op == Op::kVar) {
    varForm(o, box[in.a], in.a);
  } else if (in.op == Op::kConst || !affineRule(in)) {
    setInterval(o, iv_[o]);  // no affine rule applies: the natural enclosure alone
  }
  return ok;
}

std::span<const double> AffineEvaluator::coefficients(uint32_t output) const {
  const uint32_t slot = tape_.outputs[output];
  if (!affine_[slot]) return {};
  return {g(slot), n_};
}

bool AffineEvaluator::eval(std::span<const Interval> box, std::span<Interval> out) {
  bool ok = true;
  for (const Instr& in : tape_.code) ok = step(in, box) && ok;
  for (std::size_t k = 0; k < tape_.outputs.size() && k < out.size(); ++k) {
    out[k] = iv_[tape_.outputs[k]];
  }
  return ok;
}

}  // namespace lc::runtime
