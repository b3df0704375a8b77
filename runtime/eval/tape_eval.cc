// Evaluators over one tape: value (double), value + reverse-mode gradient (double), and sound
// interval enclosures (natural extension, interval gradient, mean-value form).
//
// All evaluators rely on the emitter's invariant that every slot is written exactly once
// (out == instruction index for lang/dag.cc and Tape::extract): the status check and the
// sin/cos fusion read slot values after the sweep.

#include "runtime/eval/tape_eval.h"

#include <cmath>
#include <unordered_map>

#include "ir/scalar_ops.h"
#include "runtime/eval/interval_step.h"
#include "runtime/eval/step_rules.h"

namespace lc::runtime {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// True if any listed slot is +-inf or NaN.
bool anyNonFinite(const double* s, const std::vector<uint32_t>& slots) {
  bool bad = false;
  for (uint32_t i : slots) bad |= !std::isfinite(s[i]);
  return bad;
}

/// Reference sweep in tape order, unfused, then the first instruction whose result is NaN or
/// +-inf while its operands are finite, among those the roots depend on at this point: the
/// branch a select or gate does not take may be undefined there (`if x <= 0 then sqrt(-x)
/// else sqrt(x)`), which is no error. kGate's -inf ("constraint fails") is a value. Only run
/// after the fast sweep saw a non-finite value. `live` is per-slot scratch (n_slots).
EvalStatus locateBadInstruction(const Tape& tape, double* s, const double* x,
                                std::span<const uint32_t> roots, std::vector<char>& live) {
  for (const Instr& in : tape.code) {
    const int n = operandCount(in.op);
    const double a = n > 0 ? s[in.a] : in.op == Op::kVar ? x[in.a] : tape.constants[in.a];
    s[in.out] = applyOp(in.op, a, n > 1 ? s[in.b] : 0.0, n > 2 ? s[in.c] : 0.0, in.b);
  }
  std::fill(live.begin(), live.end(), 0);
  for (uint32_t r : roots) live[r] = 1;
  for (std::size_t i = tape.code.size(); i-- > 0;) {
    const Instr& in = tape.code[i];
    if (!live[in.out]) continue;
    const int n = operandCount(in.op);
    if (opInfo(in.op).conditional) {  // the condition, and only the branch taken
      live[in.a] = 1;
      if (s[in.a] <= 0) live[in.b] = 1;
      if (n > 2 && !(s[in.a] <= 0)) live[in.c] = 1;
      continue;
    }
    if (n > 0) live[in.a] = 1;
    if (n > 1) live[in.b] = 1;
    if (n > 2) live[in.c] = 1;
  }
  for (uint32_t i = 0; i < tape.code.size(); ++i) {
    const Instr& in = tape.code[i];
    const double v = s[in.out];
    if (!live[in.out] || std::isfinite(v) || in.op == Op::kConst || in.op == Op::kVar) continue;
    if (in.op == Op::kGate && v == -kInf) continue;
    const int n = operandCount(in.op);
    const bool finite_in = (n < 1 || std::isfinite(s[in.a])) &&
                           (n < 2 || std::isfinite(s[in.b])) && (n < 3 || std::isfinite(s[in.c]));
    if (finite_in) {
      // Operands in the op's domain (ir/op_table.h): the non-finite result is an overflow.
      return {i, false,
              inDomain(in.op, n > 0 ? s[in.a] : 0.0, n > 1 ? s[in.b] : 0.0, static_cast<int32_t>(in.b))};
    }
  }
  return {};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// ValueEvaluator

ValueEvaluator::ValueEvaluator(const Tape& tape)
    : tape_(tape),
      program_(tape, EvalProgram::Fusion::kValue),
      threaded_(threadProgram(program_, tape.n_slots)),
      slots_(program_.init_slots),
      live_(tape.n_slots, 0) {}

void ValueEvaluator::run(const double* x) { memo_ ? sweep<true>(x) : sweep<false>(x); }

#ifndef __GNUC__
#error "ValueEvaluator::sweep needs labels as values and computed goto (GCC, Clang)"
#endif

// Threaded code (runtime/eval/threaded_program.h): every handler ends in a jump to the next
// step's. kMemo: sincos from memo_ (a template parameter, not a test per step: without a memo
// the sweep is the plain one).
template <bool kMemo>
void ValueEvaluator::sweep(const double* __restrict x) {
  double* __restrict s = slots_.data();
  for (const EvalProgram::VarLoad& v : program_.var_loads) s[v.slot] = x[v.var];
  const ThreadedStep* in = threaded_.data();
  double acc = 0;  // the register: the previous step's value, if its handler keeps it
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"  // labels as values and computed goto (GCC, Clang)
#define LC_JUMP_LABELS(code) &&L##code, &&L##code##A, &&L##code##B, &&L##code##C, &&L##code##D,
  static void* const kJump[] = {LC_REGISTER_CODES(LC_JUMP_LABELS) &&LOther, &&LSinCosS,
                                &&LSinCosC, &&LVar, &&LEnd};
#undef LC_JUMP_LABELS
#define LC_NEXT \
  ++in;         \
  goto* kJump[in->handler]
#define LC_KEEP(v)  \
  acc = (v);        \
  s[in->out] = acc; \
  LC_NEXT
#define LC_VALUE(code, A, B, C, D) StepRule<Code::code>::value(A, B, C, D, in->b)
#define LC_HANDLERS(code)                                                   \
  L##code : LC_KEEP(LC_VALUE(code, s[in->a], s[in->b], s[in->c], s[in->d])); \
  L##code##A : LC_KEEP(LC_VALUE(code, acc, s[in->b], s[in->c], s[in->d]));   \
  L##code##B : LC_KEEP(LC_VALUE(code, s[in->a], acc, s[in->c], s[in->d]));   \
  L##code##C : LC_KEEP(LC_VALUE(code, s[in->a], s[in->b], acc, s[in->d]));   \
  L##code##D : LC_KEEP(LC_VALUE(code, s[in->a], s[in->b], s[in->c], acc));
  goto* kJump[in->handler];
  LC_REGISTER_CODES(LC_HANDLERS)
LOther : {
  // The rarer operations share applyOp with the reference sweep and the folder.
  const Op op = static_cast<Op>(in->op);
  const int n = operandCount(op);
  LC_KEEP(applyOp(op, s[in->a], n > 1 ? s[in->b] : 0.0, n > 2 ? s[in->c] : 0.0, in->b));
}
#define LC_SINCOS(result)                                   \
  {                                                         \
    double sn, cs;                                          \
    sinCosValue<kMemo>(memo_, in->d, s[in->a], &sn, &cs);   \
    s[in->out] = sn;                                        \
    s[in->c] = cs;                                          \
    acc = result;                                           \
    LC_NEXT;                                                \
  }
LSinCosS:
  LC_SINCOS(sn)
LSinCosC:
  LC_SINCOS(cs)
LVar:
  s[in->out] = x[in->a];
  LC_NEXT;
LEnd:
  return;
#undef LC_SINCOS
#undef LC_HANDLERS
#undef LC_VALUE
#undef LC_KEEP
#undef LC_NEXT
#pragma GCC diagnostic pop
}

// run() for kLanes points at once: a switch over the program's steps (in the tape's order),
// each case applied lane by lane, so a step's dispatch is paid once per kLanes points.
void ValueEvaluator::runLanes(const double* const* x) {
  memo_ ? sweepLanes<true>(x) : sweepLanes<false>(x);
}

namespace {

/// One step for kLanes points: the code's value body lane by lane (slot k of lane l at
/// s[k * kLanes + l]).
template <Code C, bool kMemo, std::size_t L>
inline void laneStep(const Step& in, double* __restrict s, const double* const* x,
                     SinCosMemo* memo) {
  auto at = [s](uint32_t slot) { return s + static_cast<std::size_t>(slot) * L; };
  double* o = at(in.out);
  if constexpr (C == Code::kConst) {
    // pre-loaded into every lane, never a step
  } else if constexpr (C == Code::kVar) {
    for (std::size_t l = 0; l < L; ++l) o[l] = x[l][in.a];
  } else if constexpr (C == Code::kSinCos) {
    const double* a = at(in.a);
    double* c = at(in.c);
    for (std::size_t l = 0; l < L; ++l) sinCosValue<kMemo>(memo, in.d, a[l], &o[l], &c[l]);
  } else {
    constexpr int n = stepOperandCount(C);
    const double* a = at(in.a);
    const double* b = n > 1 ? at(in.b) : a;
    const double* c = n > 2 ? at(in.c) : a;
    const double* d = n > 3 ? at(in.d) : a;
    for (std::size_t l = 0; l < L; ++l) {
      o[l] = StepRule<C>::value(a[l], n > 1 ? b[l] : 0.0, n > 2 ? c[l] : 0.0,
                                n > 3 ? d[l] : 0.0, in.b);
    }
  }
}

}  // namespace

template <bool kMemo>
void ValueEvaluator::sweepLanes(const double* const* x) {
  constexpr std::size_t L = kLanes;
  double* __restrict s = lanes_.data();
  for (const EvalProgram::VarLoad& v : program_.var_loads) {
    double* o = s + static_cast<std::size_t>(v.slot) * L;
    for (std::size_t l = 0; l < L; ++l) o[l] = x[l][v.var];
  }
  for (const Step& in : program_.code) {
    switch (in.op) {
#define LC_LANE_CASE(code, ...) \
  case Code::code: laneStep<Code::code, kMemo, L>(in, s, x, memo_); break;
      LC_STEP_CODES(LC_LANE_CASE)
#undef LC_LANE_CASE
    }
  }
}

void ValueEvaluator::evalEach(std::span<const double> xs, std::size_t n_points,
                              std::span<double> out, std::span<EvalStatus> status) {
  const std::size_t n_vars = tape_.n_vars, n_out = tape_.outputs.size();
  if (lanes_.empty()) {
    lanes_.resize(program_.init_slots.size() * kLanes);
    for (std::size_t k = 0; k < program_.init_slots.size(); ++k) {
      for (std::size_t l = 0; l < kLanes; ++l) lanes_[k * kLanes + l] = program_.init_slots[k];
    }
  }
  for (std::size_t p0 = 0; p0 < n_points; p0 += kLanes) {
    const std::size_t m = std::min(kLanes, n_points - p0);
    const double* x[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) x[l] = xs.data() + (p0 + std::min(l, m - 1)) * n_vars;
    runLanes(x);
    for (std::size_t l = 0; l < m; ++l) {
      const std::size_t p = p0 + l;
      bool clean = true;
      for (uint32_t slot : program_.check_slots) {
        if (!std::isfinite(lanes_[static_cast<std::size_t>(slot) * kLanes + l])) clean = false;
      }
      if (!clean) {  // alone again, for the exact status (and the same values)
        status[p] = eval(xs.subspan(p * n_vars, n_vars), out.subspan(p * n_out, n_out));
        continue;
      }
      for (std::size_t k = 0; k < n_out; ++k) {
        out[p * n_out + k] = lanes_[static_cast<std::size_t>(tape_.outputs[k]) * kLanes + l];
      }
      status[p] = {};
    }
  }
}

EvalStatus ValueEvaluator::status(const double* x) {
  if (!anyNonFinite(slots_.data(), program_.check_slots)) [[likely]] return {};
  return badStatus(x);
}

EvalStatus ValueEvaluator::badStatus(const double* x) {
  return locateBadInstruction(tape_, slots_.data(), x, tape_.outputs, live_);
}

EvalStatus ValueEvaluator::eval(std::span<const double> x, std::span<double> out) {
  run(x.data());
  for (std::size_t k = 0; k < tape_.outputs.size() && k < out.size(); ++k) {
    out[k] = slots_[tape_.outputs[k]];
  }
  return status(x.data());
}

void ValueEvaluator::evalBatch(std::span<const double> xs, std::size_t n_points,
                               std::span<double> out) {
  const std::size_t n_out = tape_.outputs.size();
  for (std::size_t p = 0; p < n_points; ++p) {
    run(xs.data() + p * tape_.n_vars);
    for (std::size_t k = 0; k < n_out; ++k) out[p * n_out + k] = slots_[tape_.outputs[k]];
  }
}

// ---------------------------------------------------------------------------------------------
// GradientEvaluator

GradientEvaluator::GradientEvaluator(const Tape& tape)
    : tape_(tape),
      program_(tape, EvalProgram::Fusion::kGradient),
      slots_(program_.init_slots),
      adjoint_(tape.n_slots, 0.0),
      partials_(program_.code.size(), StepPartials{0, 0, 0}),
      live_(tape.n_slots, 0) {}

namespace {

/// Value of one step and, where its rule keeps them, its local partial derivatives.
template <Code C, bool kMemo>
inline void gradientStep(const Step& in, double* s, const double* x, StepPartials& p,
                         SinCosMemo* memo) {
  if constexpr (C == Code::kConst || C == Code::kNegMul) {
    // pre-loaded, never a step; value programs only
  } else if constexpr (C == Code::kVar) {
    s[in.out] = x[in.a];
  } else if constexpr (C == Code::kSinCos) {
    double sn, cs;
    sinCosValue<kMemo>(memo, in.d, s[in.a], &sn, &cs);
    s[in.out] = sn;
    s[in.c] = cs;
    p = {cs, -sn, 0};  // d sin, d cos
  } else {
    const double a = operand<C, 0>(in, s), b = operand<C, 1>(in, s);
    const double v =
        StepRule<C>::value(a, b, operand<C, 2>(in, s), operand<C, 3>(in, s), in.b);
    s[in.out] = v;
    if constexpr (keepsPartials<C>()) StepRule<C>::partials(a, b, v, in.b, p);
  }
}

template <bool kMemo>
void forwardSweep(const std::vector<Step>& code, double* s, const double* x,
                  StepPartials* partials, SinCosMemo* memo) {
  for (std::size_t k = 0; k < code.size(); ++k) {
    const Step& in = code[k];
    switch (in.op) {
#define LC_FORWARD_CASE(code, ...) \
  case Code::code: gradientStep<Code::code, kMemo>(in, s, x, partials[k], memo); break;
      LC_STEP_CODES(LC_FORWARD_CASE)
#undef LC_FORWARD_CASE
    }
  }
}

/// One step's contributions to its operands' adjoints; a variable's goes to grad.
template <Code C>
inline void reverseStep(const Step& in, const StepPartials& p, const double* s, double* adj,
                        std::span<double> grad) {
  const double g = adj[in.out];
  if constexpr (C == Code::kVar) {
    if (in.a < grad.size()) grad[in.a] += g;
  } else {
    StepRule<C>::adjoint(in, p, g, s, adj);
  }
}

void reverseSweep(const std::vector<Step>& code, const StepPartials* partials, const double* s,
                  double* adj, std::span<double> grad) {
  for (std::size_t k = code.size(); k-- > 0;) {
    const Step& in = code[k];
    switch (in.op) {
#define LC_REVERSE_CASE(code, ...) \
  case Code::code: reverseStep<Code::code>(in, partials[k], s, adj, grad); break;
      LC_STEP_CODES(LC_REVERSE_CASE)
#undef LC_REVERSE_CASE
    }
  }
}

}  // namespace

EvalStatus GradientEvaluator::eval(std::span<const double> x, uint32_t output, double* value,
                                   std::span<double> grad) {
  double* s = slots_.data();
  for (const EvalProgram::VarLoad& v : program_.var_loads) s[v.slot] = x[v.var];
  if (memo_) {
    forwardSweep<true>(program_.code, s, x.data(), partials_.data(), memo_);
  } else {
    forwardSweep<false>(program_.code, s, x.data(), partials_.data(), memo_);
  }
  const uint32_t out_slot = tape_.outputs.at(output);
  if (value) *value = s[out_slot];
  for (double& g : grad) g = 0;
  double* adj = adjoint_.data();
  std::fill(adjoint_.begin(), adjoint_.end(), 0.0);
  adj[out_slot] = 1;
  reverseSweep(program_.code, partials_.data(), s, adj, grad);
  // The variables' adjoints are final once every later step is swept; added in reverse tape
  // order, as a kVar step would add them.
  for (std::size_t k = program_.var_loads.size(); k-- > 0;) {
    const EvalProgram::VarLoad& v = program_.var_loads[k];
    if (v.var < grad.size()) grad[v.var] += adj[v.slot];
  }
  if (!anyNonFinite(s, program_.check_slots)) return {};
  return locateBadInstruction(tape_, s, x.data(), {&out_slot, 1}, live_);
}

// ---------------------------------------------------------------------------------------------
// IntervalEvaluator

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

bool IntervalEvaluator::evalGradient(std::span<const Interval> x, uint32_t output,
                                     Interval* value, std::span<Interval> grad) {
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
