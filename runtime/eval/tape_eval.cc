// Evaluators over one tape: value (double), value + reverse-mode gradient (double), and sound
// interval enclosures (natural extension, interval gradient, mean-value form).
//
// All evaluators rely on the emitter's invariant that every slot is written exactly once
// (out == instruction index for lang/dag.cc and Tape::extract): the status check and the
// sin/cos fusion read slot values after the sweep.

#include "runtime/eval/tape_eval.h"

#include <cmath>
#include <unordered_map>

#include "runtime/eval/interval_step.h"
#include "ir/scalar_ops.h"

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
#define LC_JUMP_LABELS(code, value) &&L##code, &&L##code##A, &&L##code##B, &&L##code##C, &&L##code##D,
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
#define LC_HANDLERS(code, value)                                    \
  L##code : LC_KEEP(value(s[in->a], s[in->b], s[in->c], s[in->d])); \
  L##code##A : LC_KEEP(value(acc, s[in->b], s[in->c], s[in->d]));   \
  L##code##B : LC_KEEP(value(s[in->a], acc, s[in->c], s[in->d]));   \
  L##code##C : LC_KEEP(value(s[in->a], s[in->b], acc, s[in->d]));   \
  L##code##D : LC_KEEP(value(s[in->a], s[in->b], s[in->c], acc));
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
    if constexpr (kMemo) {                                  \
      memo_->sincos(in->d, s[in->a], &sn, &cs);             \
    } else {                                                \
      ::sincos(s[in->a], &sn, &cs);                         \
    }                                                       \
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
#undef LC_KEEP
#undef LC_NEXT
#pragma GCC diagnostic pop
}

// run() for kLanes points at once: a switch over the program's steps (in the tape's order),
// each case applied lane by lane, so a step's dispatch is paid once per kLanes points.
void ValueEvaluator::runLanes(const double* const* x) {
  memo_ ? sweepLanes<true>(x) : sweepLanes<false>(x);
}

template <bool kMemo>
void ValueEvaluator::sweepLanes(const double* const* x) {
  constexpr std::size_t L = kLanes;
  double* __restrict s = lanes_.data();
  auto at = [s](uint32_t slot) { return s + static_cast<std::size_t>(slot) * L; };
  for (const EvalProgram::VarLoad& v : program_.var_loads) {
    double* o = at(v.slot);
    for (std::size_t l = 0; l < L; ++l) o[l] = x[l][v.var];
  }
  for (const Step& in : program_.code) {
    double* o = at(in.out);
    const double* a = at(in.a);
    switch (in.op) {
      case Code::kVar:
        for (std::size_t l = 0; l < L; ++l) o[l] = x[l][in.a];
        break;
      case Code::kMulAdd: {
        const double *b = at(in.b), *c = at(in.c);
        for (std::size_t l = 0; l < L; ++l) o[l] = a[l] * b[l] + c[l];
        break;
      }
      case Code::kMulSub: {
        const double *b = at(in.b), *c = at(in.c);
        for (std::size_t l = 0; l < L; ++l) o[l] = a[l] * b[l] - c[l];
        break;
      }
      case Code::kSubMul: {
        const double *b = at(in.b), *c = at(in.c);
        for (std::size_t l = 0; l < L; ++l) o[l] = c[l] - a[l] * b[l];
        break;
      }
      case Code::kDot2: {
        const double *b = at(in.b), *c = at(in.c), *d = at(in.d);
        for (std::size_t l = 0; l < L; ++l) o[l] = a[l] * b[l] + c[l] * d[l];
        break;
      }
      case Code::kDot2Sub: {
        const double *b = at(in.b), *c = at(in.c), *d = at(in.d);
        for (std::size_t l = 0; l < L; ++l) o[l] = a[l] * b[l] - c[l] * d[l];
        break;
      }
      case Code::kNegMul: {
        const double* b = at(in.b);
        for (std::size_t l = 0; l < L; ++l) o[l] = -(a[l] * b[l]);
        break;
      }
      case Code::kSinCos: {
        double* c = at(in.c);
        if constexpr (kMemo) {
          for (std::size_t l = 0; l < L; ++l) memo_->sincos(in.d, a[l], &o[l], &c[l]);
        } else {
          for (std::size_t l = 0; l < L; ++l) ::sincos(a[l], &o[l], &c[l]);
        }
        break;
      }
      case Code::kAdd: {
        const double* b = at(in.b);
        for (std::size_t l = 0; l < L; ++l) o[l] = a[l] + b[l];
        break;
      }
      case Code::kSub: {
        const double* b = at(in.b);
        for (std::size_t l = 0; l < L; ++l) o[l] = a[l] - b[l];
        break;
      }
      case Code::kMul: {
        const double* b = at(in.b);
        for (std::size_t l = 0; l < L; ++l) o[l] = a[l] * b[l];
        break;
      }
      case Code::kDiv: {
        const double* b = at(in.b);
        for (std::size_t l = 0; l < L; ++l) o[l] = a[l] / b[l];
        break;
      }
      case Code::kNeg:
        for (std::size_t l = 0; l < L; ++l) o[l] = -a[l];
        break;
      case Code::kSqr:
        for (std::size_t l = 0; l < L; ++l) o[l] = a[l] * a[l];
        break;
      case Code::kSqrt:
        for (std::size_t l = 0; l < L; ++l) o[l] = std::sqrt(a[l]);
        break;
      case Code::kSin:
        for (std::size_t l = 0; l < L; ++l) o[l] = std::sin(a[l]);
        break;
      case Code::kCos:
        for (std::size_t l = 0; l < L; ++l) o[l] = std::cos(a[l]);
        break;
      case Code::kConst: break;  // pre-loaded into every lane, never a step
      default: {
        const Op op = static_cast<Op>(in.op);
        const int n = operandCount(op);
        for (std::size_t l = 0; l < L; ++l) {
          o[l] = applyOp(op, a[l], n > 1 ? at(in.b)[l] : 0.0, n > 2 ? at(in.c)[l] : 0.0, in.b);
        }
        break;
      }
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
      partials_(program_.code.size(), Partial{0, 0, 0}),
      live_(tape.n_slots, 0) {}

namespace {

/// Value of one step and its local partial derivatives. Subgradients at kinks are fixed:
/// |x|' = 0 at 0, min/max pass the derivative to the operand the value came from (ties: a),
/// select/gate to the branch taken, none to the condition.
template <bool kMemo, typename P>
inline void stepWithPartials(const Step& in, double* s, const double* x, P& p, SinCosMemo* memo) {
  if (in.op == Code::kVar) {
    s[in.out] = x[in.a];
    return;
  }
  const double a = s[in.a];
  switch (in.op) {
    case Code::kConst:   // pre-loaded, never a step
    case Code::kNegMul:  // value programs only
    case Code::kVar: break;  // above
    // Fused products (EvalProgram::Fusion::kGradient): the reverse sweep reads the factors'
    // slots, so no partials are kept.
    case Code::kMulAdd: s[in.out] = a * s[in.b] + s[in.c]; break;
    case Code::kMulSub: s[in.out] = a * s[in.b] - s[in.c]; break;
    case Code::kSubMul: s[in.out] = s[in.c] - a * s[in.b]; break;
    case Code::kDot2: s[in.out] = a * s[in.b] + s[in.c] * s[in.d]; break;
    case Code::kDot2Sub: s[in.out] = a * s[in.b] - s[in.c] * s[in.d]; break;
    case Code::kSinCos: {
      double sn, cs;
      if constexpr (kMemo) {
        memo->sincos(in.d, a, &sn, &cs);
      } else {
        ::sincos(a, &sn, &cs);
      }
      s[in.out] = sn;
      s[in.c] = cs;
      p = {cs, -sn, 0};  // d sin, d cos
      break;
    }
    case Code::kAdd: s[in.out] = a + s[in.b]; break;  // partials 1, 1: the reverse sweep's own
    case Code::kSub: s[in.out] = a - s[in.b]; break;  // partials 1, -1
    case Code::kMul: s[in.out] = a * s[in.b]; p = {s[in.b], a, 0}; break;
    case Code::kDiv: {
      const double v = a / s[in.b];
      s[in.out] = v;
      p = {1.0 / s[in.b], -v / s[in.b], 0};
      break;
    }
    case Code::kNeg: s[in.out] = -a; break;  // partial -1
    case Code::kSqr: s[in.out] = a * a; p.a = 2 * a; break;
    case Code::kPowInt: {
      const auto n = static_cast<int32_t>(in.b);
      s[in.out] = powIntValue(a, n);
      p.a = n == 0 ? 0.0 : n * powIntValue(a, n - 1);
      break;
    }
    case Code::kPow: {
      const double b = s[in.b], v = std::pow(a, b);
      s[in.out] = v;
      p = {b * std::pow(a, b - 1), v == 0 ? 0.0 : v * std::log(a), 0};
      break;
    }
    case Code::kSqrt: s[in.out] = std::sqrt(a); p.a = 0.5 / s[in.out]; break;
    case Code::kExp: s[in.out] = std::exp(a); p.a = s[in.out]; break;
    case Code::kLog: s[in.out] = std::log(a); p.a = 1.0 / a; break;
    case Code::kSin: s[in.out] = std::sin(a); p.a = std::cos(a); break;
    case Code::kCos: s[in.out] = std::cos(a); p.a = -std::sin(a); break;
    case Code::kTan: s[in.out] = std::tan(a); p.a = 1 + s[in.out] * s[in.out]; break;
    case Code::kAsin: s[in.out] = std::asin(a); p.a = 1 / std::sqrt(1 - a * a); break;
    case Code::kAcos: s[in.out] = std::acos(a); p.a = -1 / std::sqrt(1 - a * a); break;
    case Code::kAtan: s[in.out] = std::atan(a); p.a = 1 / (1 + a * a); break;
    case Code::kAtan2: {
      const double xv = s[in.b], r2 = xv * xv + a * a;
      s[in.out] = std::atan2(a, xv);
      p = {xv / r2, -a / r2, 0};
      break;
    }
    case Code::kAbs: s[in.out] = std::fabs(a); p.a = a > 0 ? 1.0 : a < 0 ? -1.0 : 0.0; break;
    case Code::kMin: {
      const bool first = a <= s[in.b];
      s[in.out] = minValue(a, s[in.b]);
      p = {first ? 1.0 : 0.0, first ? 0.0 : 1.0, 0};
      break;
    }
    case Code::kMax: {
      const bool first = a >= s[in.b];
      s[in.out] = maxValue(a, s[in.b]);
      p = {first ? 1.0 : 0.0, first ? 0.0 : 1.0, 0};
      break;
    }
    case Code::kSelect: {
      const bool then = a <= 0;
      s[in.out] = then ? s[in.b] : s[in.c];
      p = {0, then ? 1.0 : 0.0, then ? 0.0 : 1.0};
      break;
    }
    case Code::kGate: {
      const bool holds = a <= 0;
      s[in.out] = holds ? s[in.b] : -kInf;
      p = {0, holds ? 1.0 : 0.0, 0};
      break;
    }
  }
}

}  // namespace

EvalStatus GradientEvaluator::eval(std::span<const double> x, uint32_t output, double* value,
                                   std::span<double> grad) {
  double* s = slots_.data();
  const std::vector<Step>& code = program_.code;
  for (const EvalProgram::VarLoad& v : program_.var_loads) s[v.slot] = x[v.var];
  if (memo_) {
    for (std::size_t k = 0; k < code.size(); ++k) stepWithPartials<true>(code[k], s, x.data(), partials_[k], memo_);
  } else {
    for (std::size_t k = 0; k < code.size(); ++k) stepWithPartials<false>(code[k], s, x.data(), partials_[k], memo_);
  }
  const uint32_t out_slot = tape_.outputs.at(output);
  if (value) *value = s[out_slot];
  for (double& g : grad) g = 0;
  double* adj = adjoint_.data();
  std::fill(adjoint_.begin(), adjoint_.end(), 0.0);
  adj[out_slot] = 1;
  for (std::size_t k = code.size(); k-- > 0;) {
    const Step& in = code[k];
    const Partial& p = partials_[k];
    const double g = adj[in.out];
    switch (in.op) {
      case Code::kVar:
        if (in.a < grad.size()) grad[in.a] += g;
        break;
      case Code::kSinCos:
        adj[in.a] += p.a * g + p.b * adj[in.c];
        break;
      case Code::kSelect:
        adj[in.b] += p.b * g;
        adj[in.c] += p.c * g;
        break;
      // 1 * g and -1 * g are g and -g exactly, so these add what the partials would.
      case Code::kAdd:
        if (g == 0) break;
        adj[in.a] += g;
        adj[in.b] += g;
        break;
      case Code::kSub:
        if (g == 0) break;
        adj[in.a] += g;
        adj[in.b] -= g;
        break;
      case Code::kNeg:
        if (g != 0) adj[in.a] -= g;
        break;
      case Code::kMul:
      case Code::kDiv:
      case Code::kPow:
      case Code::kAtan2:
      case Code::kMin:
      case Code::kMax:
      case Code::kGate:
        if (g == 0) break;  // also keeps 0 * inf partials (sqrt at 0, ...) out
        adj[in.a] += p.a * g;
        adj[in.b] += p.b * g;
        break;
      case Code::kSqr:
      case Code::kPowInt:
      case Code::kSqrt:
      case Code::kExp:
      case Code::kLog:
      case Code::kSin:
      case Code::kCos:
      case Code::kTan:
      case Code::kAsin:
      case Code::kAcos:
      case Code::kAtan:
      case Code::kAbs:
        if (g != 0) adj[in.a] += p.a * g;
        break;
      // A fused product's contributions as the sum's and then the product's own reverse steps
      // would add them: the product's adjoint would be g (or 0 - g behind a minus), then
      // adj[a] += s[b] * it, adj[b] += s[a] * it.
      case Code::kMulAdd:
        if (g == 0) break;
        adj[in.c] += g;
        adj[in.a] += s[in.b] * g;
        adj[in.b] += s[in.a] * g;
        break;
      case Code::kMulSub:
        if (g == 0) break;
        adj[in.c] -= g;
        adj[in.a] += s[in.b] * g;
        adj[in.b] += s[in.a] * g;
        break;
      case Code::kSubMul: {
        if (g == 0) break;
        adj[in.c] += g;
        const double h = 0.0 - g;
        adj[in.a] += s[in.b] * h;
        adj[in.b] += s[in.a] * h;
        break;
      }
      case Code::kDot2:
        if (g == 0) break;
        adj[in.a] += s[in.b] * g;
        adj[in.b] += s[in.a] * g;
        adj[in.c] += s[in.d] * g;
        adj[in.d] += s[in.c] * g;
        break;
      case Code::kDot2Sub: {
        if (g == 0) break;
        adj[in.a] += s[in.b] * g;
        adj[in.b] += s[in.a] * g;
        const double h = 0.0 - g;
        adj[in.c] += s[in.d] * h;
        adj[in.d] += s[in.c] * h;
        break;
      }
      case Code::kConst:   // pre-loaded, never a step
      case Code::kNegMul:  // value programs only
        break;
    }
  }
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
