// The gradient evaluator: a forward sweep keeping each step's partials, then the reverse sweep,
// both calling the steps' rules (step_rules.h).

#include "runtime/eval/gradient_eval.h"

#include <algorithm>

namespace lc::runtime {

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
    const double v = StepRule<C>::value(a, b, operand<C, 2>(in, s), operand<C, 3>(in, s), in.b);
    s[in.out] = v;
    if constexpr (keepsPartials<C>()) StepRule<C>::partials(a, b, v, in.b, p);
  }
}

template <bool kMemo>
void forwardSweep(const std::vector<Step>& code, double* s, const double* x, StepPartials* partials,
                  SinCosMemo* memo) {
  for (std::size_t k = 0; k < code.size(); ++k) {
    const Step& in = code[k];
    switch (in.op) {
#define LC_FORWARD_CASE(code, ...)                                \
  case Code::code:                                                \
    gradientStep<Code::code, kMemo>(in, s, x, partials[k], memo); \
    break;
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
#define LC_REVERSE_CASE(code, ...)                          \
  case Code::code:                                          \
    reverseStep<Code::code>(in, partials[k], s, adj, grad); \
    break;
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

}  // namespace lc::runtime
