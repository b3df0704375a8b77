// Locating the instruction behind a non-finite point result.

#include "runtime/eval/eval_status.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ir/scalar_ops.h"

namespace lc::runtime {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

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
    const bool finite_in = (n < 1 || std::isfinite(s[in.a])) && (n < 2 || std::isfinite(s[in.b])) &&
                           (n < 3 || std::isfinite(s[in.c]));
    if (finite_in) {
      // Operands in the op's domain (ir/op_table.h): the non-finite result is an overflow.
      return {i, false,
              inDomain(in.op, n > 0 ? s[in.a] : 0.0, n > 1 ? s[in.b] : 0.0,
                       static_cast<int32_t>(in.b))};
    }
  }
  return {};
}

}  // namespace lc::runtime
