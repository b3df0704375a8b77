#pragma once
// First-order affine enclosures over a box (affine arithmetic): every slot is held as
//   v = c + sum_i g_i * e_i + r * [-1, 1],   e_i in [-1, 1] the normalised variables
// (x_i = mid_i + halfwidth_i * e_i), intersected with its natural interval. Forward kinematics
// keeps its first-order correlations this way (the natural extension loses them at every
// rotation), so a cell's enclosure of position or distance overestimates by O(w^2) instead of
// O(w). Smooth unary operations are linearised at the centre with a Lagrange remainder bounded
// by interval arithmetic; operations without an affine rule fall back to intervals. Rounding
// errors of every double operation are added to r, so the enclosures are sound. One object per
// thread; the tape is shared read-only.

#include <cstdint>
#include <span>
#include <vector>

#include "ir/tape.h"
#include "runtime/eval/interval.h"

namespace lc::runtime {

class AffineEvaluator {
 public:
  explicit AffineEvaluator(const Tape& tape);
  /// Sound enclosures of every output over the box (n_vars intervals, finite). Returns false,
  /// like IntervalEvaluator::eval, if an operation's domain may be violated in the box (judged
  /// on the slot enclosures, which are at least as tight as the natural ones).
  bool eval(std::span<const Interval> box, std::span<Interval> out);
  /// After eval(): the coefficients g_i of output k (d v / d e_i to first order: sensitivity
  /// times half-width, for choosing a split side), or empty if it has no affine form.
  std::span<const double> coefficients(uint32_t output) const;

  /// Incremental evaluation for a bisection. save(level) keeps the state of the last eval()
  /// (which must have returned true); evalChanged(box, level, var) then gives exactly what
  /// eval(box) would, for a box that differs from the saved one in variable `var` alone: it
  /// restores the saved state and recomputes only the instructions that depend on `var` (the
  /// others' operands are bit for bit the same, so are their results). False from
  /// canEvalChanged() (more than 64 variables): use eval().
  bool canEvalChanged() const { return n_ <= 64; }
  void save(int level);
  bool evalChanged(std::span<const Interval> box, int level, uint32_t var, std::span<Interval> out);

 private:
  bool step(const Instr& in, std::span<const Interval> box);
  bool affineRule(const Instr& in);
  void varForm(uint32_t out, Interval x, uint32_t var);
  void negSlot(uint32_t out, uint32_t a);
  bool divByConstant(uint32_t out, uint32_t a, uint32_t b);
  bool smoothUnary(const Instr& in);
  bool decidedBranch(const Instr& in);
  Interval range(uint32_t slot) const;
  void setInterval(uint32_t slot, Interval v);
  void finish(uint32_t slot, double extra_err);
  void linearise(uint32_t out, uint32_t a, double f0, double d1, double half_d2_max);
  void copySlot(uint32_t out, uint32_t from);
  void addSub(uint32_t out, uint32_t a, uint32_t b, double sign);
  void mul(uint32_t out, uint32_t a, uint32_t b);
  void sqrSlot(uint32_t out, uint32_t a);
  /// sum |g_i| + r of a slot, rounded up: computed by finish() (and setInterval, copySlot)
  /// when the slot is written, so that an operation reads its operands' radii without a loop.
  double radius(uint32_t slot) const { return rad_[slot]; }
  double computeRadius(uint32_t slot) const;
  double* g(uint32_t slot) { return g_.data() + static_cast<std::size_t>(slot) * n_; }
  const double* g(uint32_t slot) const { return g_.data() + static_cast<std::size_t>(slot) * n_; }

  const Tape& tape_;
  uint32_t n_ = 0;
  std::vector<double> c_, r_, g_, rad_;
  std::vector<uint8_t> affine_;  ///< 1 if c/g/r hold a valid form (finite)
  std::vector<Interval> iv_;     ///< enclosure of the slot: natural step intersected with the form
  std::vector<uint64_t> depends_;  ///< per instruction: bit i set if it depends on variable i

  struct Saved {
    std::vector<double> c, r, g, rad;
    std::vector<uint8_t> affine;
    std::vector<Interval> iv;
  };
  std::vector<Saved> saved_;  ///< save(level)'s states
};

}  // namespace lc::runtime
