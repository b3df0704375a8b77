#pragma once
// The time-free reduction of docs/semantics.md 2 (the paper's section 5): when every literal that
// mentions t is a progress constraint a*t - f(q) <= 0 with a constant a > 0, the utility
//   util(q) = sup { t in [0, T] : G(q, t) }
// has a closed form over the formula tree:
//   literal without t       -> T where it holds, -inf where it fails   (runtime::Op::kGate)
//   progress literal        -> min(f(q) / a, T)                        (negative: fails at t=0)
//   and -> min, or -> max.
// The robustness at t = 0 (docs/semantics.md 3) is phi: literal h(q, 0), and -> max, or -> min.
// Any other use of t makes the spec time-extended (docs/semantics.md 9; decided in
// SpecBuilder::decideTimeMode before this reduction runs, so it never sees one).

#include <optional>

#include "lang/lowerer.h"

namespace lc::lang {

/// Folds constant literals and true/false through and/or: the result has literals, and/or
/// nodes, and true/false only at the root. Warns about constraints that do not depend on q or
/// t. Returns the new root in *out.
uint32_t simplifyCond(const Dag& dag, const CondTree& in, uint32_t root, ValueOps& ops,
                      CondTree* out);

/// `a*t + rest` decomposition of n when n is linear in variable t_var with a constant slope.
struct LinearInTime {
  double slope = 0;
  NodeId rest = 0;
};
std::optional<LinearInTime> linearInTime(Dag& dag, NodeId n, uint32_t t_var);

struct TimeReduction {
  NodeId util = 0;
  NodeId phi = 0;
};

/// Reduces a simplified tree (see simplifyCond): on success every literal's h is replaced by
/// h(q, 0) in *tree and util / phi are set. False after located errors.
bool reduceTime(Dag& dag, CondTree* tree, uint32_t root, uint32_t t_var, double horizon,
                ValueOps& ops, TimeReduction* out);

}  // namespace lc::lang
