#pragma once
// Robustness phi of a Formula (docs/semantics.md 3) at points and over boxes:
// phi(literal) = h, phi(and) = max, phi(or) = min; a box is inside iff max phi <= 0.
// The formula's literal outputs are extracted from the spec tape into a tape of their own so
// that a point evaluation costs only what the formula needs. One object per thread.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "ir/compiled_spec.h"
#include "ir/tape.h"
#include "runtime/eval/affine_eval.h"
#include "runtime/eval/interval.h"
#include "runtime/eval/tape_eval.h"

namespace lc::runtime {

/// A sound enclosure of phi over a box.
struct PhiBound {
  double lo = 0;
  double hi = 0;
  /// False if an operation's domain was violated somewhere in the box: hi is then NOT an upper
  /// bound over the whole box (undefined points violate the task), so it cannot prove inside.
  /// lo stays sound (every defined point has phi >= lo, undefined points violate anyway).
  bool domain_ok = true;
  /// Some literal's natural enclosure overflowed (IntervalEvaluator::overflowed): that
  /// literal's bound is taken as [-inf, inf], undecided, so it proves neither inside nor
  /// outside.
  bool overflow = false;
};

class FormulaEvaluator {
 public:
  /// `formula` literals refer to outputs of `spec_tape`; both must outlive this object.
  FormulaEvaluator(const Tape& spec_tape, const Formula& formula);

  int vars() const { return static_cast<int>(n_vars_); }
  int literalCount() const { return static_cast<int>(lit_outputs_.size()); }
  /// Node ids whose maxima must each be <= 0 (the root's conjuncts, nested ands flattened).
  const std::vector<uint32_t>& conjuncts() const { return conjuncts_; }
  Formula::Kind kind(uint32_t node) const { return formula_.nodes[node].kind; }

  /// phi of the whole formula at x (radians). A literal that evaluates to NaN counts as
  /// +inf: an undefined constraint does not hold. Node values are kept for nodeValue().
  double phi(std::span<const double> x);
  /// Value of `node` at the point of the last phi() call.
  double nodeValue(uint32_t node) const;
  /// phi of `node` at x and its gradient: the literal's gradient, or for an and/or node the
  /// gradient of its active literal (a subgradient). NaN where undefined.
  double nodePhiGrad(uint32_t node, std::span<const double> x, std::span<double> grad);
  /// Whether the last phi() or nodePhiGrad() call met a double overflow (EvalStatus::overflow):
  /// its value is then no evidence about the task, neither a violation nor a pass.
  bool overflowed() const { return overflowed_; }

  /// Enclosure of phi over the box: the natural interval extension; with `refine`, where it
  /// leaves a literal undecided (lo <= 0 < hi) or reports a domain error, also the affine
  /// enclosure (runtime/affine_eval.h) and then the mean-value form f(m) + G(box) (box - m),
  /// all intersected (each is sound, so their intersection is).
  PhiBound bound(std::span<const Interval> box, bool refine);
  /// Enclosure of `node` from the last bound() call.
  Interval nodeBound(uint32_t node) const;
  /// Per variable: max over the literals the last bound() call left undecided of their affine
  /// coefficient |g_j| (about half-width_j * |d h / d q_j|; 0 where unknown), for choosing
  /// which side to split.
  std::span<const double> smear() const { return smear_; }

 private:
  double combine(uint32_t node) const;
  Interval combineBound(uint32_t node) const;
  int activeLiteral(uint32_t node) const;
  void meanValueRefine(std::span<const Interval> box);
  PhiBound finishBound(PhiBound out);
  void collect(uint32_t node, std::vector<uint32_t>* outputs);

  const Formula& formula_;
  uint32_t n_vars_ = 0;
  std::vector<int> node_lit_;          ///< per node: literal index, or -1
  std::vector<uint32_t> lit_outputs_;  ///< per literal: output index in the spec tape
  std::vector<uint32_t> conjuncts_;
  std::unique_ptr<Tape> tape_;  ///< the literals only, output i = literal i
  std::unique_ptr<ValueEvaluator> value_;
  std::unique_ptr<GradientEvaluator> gradient_;
  std::unique_ptr<IntervalEvaluator> interval_;
  std::unique_ptr<AffineEvaluator> affine_;
  std::vector<Interval> affine_bounds_;
  std::vector<double> lit_values_;
  std::vector<Interval> lit_bounds_;
  std::vector<Interval> point_box_, point_bounds_, grad_bounds_;
  std::vector<double> smear_;
  std::vector<char> lit_overflow_;  ///< per literal: its natural enclosure overflowed
  bool overflowed_ = false;
};

}  // namespace lc::runtime
