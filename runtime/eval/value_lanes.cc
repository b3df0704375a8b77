// The value evaluator four points at a time (ValueEvaluator::evalEach): one sweep in the
// program's order, each step's rule applied lane by lane.

#include <algorithm>

#include "runtime/eval/step_rules.h"
#include "runtime/eval/value_eval.h"

namespace lc::runtime {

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
      o[l] = StepRule<C>::value(a[l], n > 1 ? b[l] : 0.0, n > 2 ? c[l] : 0.0, n > 3 ? d[l] : 0.0,
                                in.b);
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
#define LC_LANE_CASE(code, ...)                      \
  case Code::code:                                   \
    laneStep<Code::code, kMemo, L>(in, s, x, memo_); \
    break;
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

}  // namespace lc::runtime
