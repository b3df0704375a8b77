#pragma once
// The interval evaluator: sound enclosures of a tape's outputs over a box (natural extension,
// interval gradient, mean-value form, monotonicity). One object per thread; the Tape itself
// is shared read-only. No allocation after construction.

#include <cstdint>
#include <span>
#include <vector>

#include "ir/tape.h"
#include "runtime/eval/interval.h"

namespace lc::runtime {

/// Sound interval enclosures over a box.
class IntervalEvaluator {
 public:
  explicit IntervalEvaluator(const Tape& tape);
  /// Natural interval extension of every output over the box x (n_vars intervals).
  /// Returns false if some operation's domain was violated somewhere in the box (e.g. sqrt
  /// of an interval reaching below 0); the enclosures are then still sound for the points
  /// of the box where the expression is defined. Violations in a select/gate branch that the
  /// condition rules out on the whole box do not count.
  bool eval(std::span<const Interval> x, std::span<Interval> out);
  /// After eval(): whether output k's enclosure depends on an operation that overflowed (an
  /// endpoint at +-inf or +-DBL_MAX from finite operands, where no domain was violated: a real
  /// bound past the double range). Such an enclosure is sound for the reals but proves
  /// nothing about what the point evaluators compute (they overflow there): a caller must
  /// treat it as undecided, never as a certificate.
  bool overflowed(uint32_t output);
  /// Interval value and interval gradient (reverse mode over intervals) of one output: a sound
  /// enclosure of the gradient over the whole box, as the mean-value form needs.
  bool evalGradient(std::span<const Interval> x, uint32_t output, Interval* value,
                    std::span<Interval> grad);
  /// Mean-value (centred) form of one output: f(m) + sum_i g_i * (x_i - m_i), intersected with
  /// the natural extension. Sound; tighter than natural on small boxes. Where an operation may
  /// be discontinuous in the box (undecided select/gate, atan2 across its cut) the gradient is
  /// entire() and the result is the natural extension; likewise after a domain violation.
  /// Cost: an interval gradient and a centred sweep (docs/benchmarks.md, "Tape evaluation").
  Interval meanValue(std::span<const Interval> x, uint32_t output);
  /// The tightest sound enclosure offered here: natural extension, mean-value form, and the
  /// monotonicity test (along axes where the gradient enclosure has one sign, the bounds are
  /// taken on the corresponding faces, each again natural and centred): meanValue's sweeps
  /// and, where an axis is monotone, four more (two per face).
  Interval enclose(std::span<const Interval> x, uint32_t output);

 private:
  /// f(m) + sum_i grad_i * (box_i - m_i) at the centre m of box; grad must enclose the
  /// gradient over box.
  Interval centred(std::span<const Interval> box, uint32_t output, std::span<const Interval> grad);

  struct Partial {
    Interval a, b, c;  ///< enclosures of d out / d operand a, b, c over the box
  };
  /// One sweep over the box; records which instructions violated their domain.
  template <bool kPartials>
  bool forward(std::span<const Interval> x);
  /// After forward(): false if a recorded violation lies in what the roots depend on.
  bool domainOk(std::span<const uint32_t> roots);
  /// After forward(): true if an instruction flagged in `flags` lies in what the roots
  /// depend on over the box (not in a select/gate branch the box rules out).
  bool anyLive(std::span<const uint32_t> roots, const std::vector<char>& flags);

  const Tape& tape_;
  std::vector<Interval> slots_;
  std::vector<Interval> adjoint_;
  std::vector<Partial> partials_;               ///< per instruction
  std::vector<Interval> point_;                 ///< meanValue: the centre as a degenerate box
  std::vector<Interval> grad_;                  ///< meanValue: gradient enclosure
  std::vector<Interval> low_face_, high_face_;  ///< enclose: faces of the monotone axes
  std::vector<char> violated_;    ///< per instruction: domain violated in the last sweep
  std::vector<char> overflowed_;  ///< per instruction: overflowed in the last sweep
  std::vector<char> live_;        ///< per slot: domainOk scratch
  bool any_violation_ = false;
  bool any_overflow_ = false;
};

}  // namespace lc::runtime
