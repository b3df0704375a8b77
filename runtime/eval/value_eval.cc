// The value evaluator one point at a time: the threaded sweep (threaded_program.h) and the
// status check.

#include "runtime/eval/value_eval.h"

#include "ir/scalar_ops.h"
#include "runtime/eval/step_rules.h"

namespace lc::runtime {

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
  // clang-format off
  static void* const kJump[] = {LC_REGISTER_CODES(LC_JUMP_LABELS)
                                &&LOther, &&LSinCosS, &&LSinCosC, &&LVar, &&LEnd};
  // clang-format on
#undef LC_JUMP_LABELS
#define LC_NEXT \
  ++in;         \
  goto* kJump[in->handler]
#define LC_KEEP(v)  \
  acc = (v);        \
  s[in->out] = acc; \
  LC_NEXT
#define LC_VALUE(code, A, B, C, D) StepRule<Code::code>::value(A, B, C, D, in->b)
#define LC_HANDLERS(code)                                                    \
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
#define LC_SINCOS(result)                                 \
  {                                                       \
    double sn, cs;                                        \
    sinCosValue<kMemo>(memo_, in->d, s[in->a], &sn, &cs); \
    s[in->out] = sn;                                      \
    s[in->c] = cs;                                        \
    acc = result;                                         \
    LC_NEXT;                                              \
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

EvalStatus ValueEvaluator::status(const double* x) {
  if (!anyNonFinite(slots_.data(), program_.check_slots)) [[likely]]
    return {};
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

}  // namespace lc::runtime
