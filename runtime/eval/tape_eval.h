#pragma once
// Evaluators over one tape (runtime/tape.h). Each evaluator owns its scratch slots: construct
// one per thread; the Tape itself is shared read-only. None of them allocate after construction.

#include <cstdint>
#include <span>
#include <vector>

#include "runtime/eval/eval_program.h"
#include "runtime/eval/interval.h"
#include "runtime/eval/sincos_memo.h"
#include "runtime/eval/step_rules.h"
#include "runtime/eval/threaded_program.h"
#include "ir/tape.h"

namespace lc::runtime {

/// Outcome of a point evaluation: the first instruction (in tape order) whose result was NaN or
/// +-infinity where its inputs were finite, so the caller can name tape.origins[...] in a
/// diagnostic. kGate's -inf is a value, not an error, and so is anything computed only for the
/// branch a select or gate does not take at this point.
struct EvalStatus {
  uint32_t bad_instr = 0;  ///< valid when !ok
  bool ok = true;
  /// Valid when !ok: the bad instruction's operands lie in its domain, so its non-finite
  /// result is a double overflow (a real number too large for a double, e.g. 1e308 * 10),
  /// not an undefined value. Such a point is no evidence about the task either way.
  bool overflow = false;
};

/// Value of every output at one point (double).
class ValueEvaluator {
 public:
  explicit ValueEvaluator(const Tape& tape);
  /// x: n_vars values (radians); out: one value per tape output.
  EvalStatus eval(std::span<const double> x, std::span<double> out);
  /// Batch: xs is n_points * n_vars (point-major), out is n_points * n_outputs. No status:
  /// non-finite results are returned as they are.
  void evalBatch(std::span<const double> xs, std::size_t n_points, std::span<double> out);
  /// Exactly eval() at each of n_points points (xs point-major, out n_points * n_outputs,
  /// status one per point), faster: kLanes points go through the tape together, each with the
  /// same operations in the same order (bit-identical results), so the steps' dispatch is paid
  /// once per kLanes points. A point whose check slots are not all finite is evaluated again
  /// alone, for its exact status.
  void evalEach(std::span<const double> xs, std::size_t n_points, std::span<double> out,
                std::span<EvalStatus> status);
  static constexpr std::size_t kLanes = 4;
  /// From now on sincos results come from `memo` (SinCosMemo, with at least sinCosSteps()
  /// tables; nullptr: libm again): the same bits, faster where arguments repeat (the
  /// decomposition's lattice points), a little slower where they never do. A value and a
  /// gradient evaluator of one tape number their sincos steps alike and may share one memo.
  void memoiseSinCos(SinCosMemo* memo) { memo_ = memo && memo->tables() >= sinCosSteps() ? memo : nullptr; }
  uint32_t sinCosSteps() const { return program_.sincos_steps; }

 private:
  void run(const double* x);
  void runLanes(const double* const* x);
  template <bool kMemo>
  void sweep(const double* x);
  template <bool kMemo>
  void sweepLanes(const double* const* x);
  EvalStatus status(const double* x);
  /// status() once a check slot is not finite: out of line, which keeps eval()'s own code
  /// (and its prologue) small: 1.24-1.27x -> 1.20-1.22x the hand-written C++ (tape bench).
  [[gnu::noinline]] EvalStatus badStatus(const double* x);

  const Tape& tape_;
  EvalProgram program_;
  std::vector<ThreadedStep> threaded_;  ///< program_ as threaded code, for sweep()
  std::vector<double> slots_;
  std::vector<double> lanes_;  ///< n_slots * kLanes: slot k of lane l at k * kLanes + l
  std::vector<char> live_;  ///< status check scratch
  SinCosMemo* memo_ = nullptr;  ///< not owned
};

/// Value and exact gradient (reverse mode) of one output.
class GradientEvaluator {
 public:
  explicit GradientEvaluator(const Tape& tape);
  /// grad: n_vars entries, d output / d x (per radian).
  EvalStatus eval(std::span<const double> x, uint32_t output, double* value,
                  std::span<double> grad);
  /// As ValueEvaluator::memoiseSinCos.
  void memoiseSinCos(SinCosMemo* memo) { memo_ = memo && memo->tables() >= sinCosSteps() ? memo : nullptr; }
  uint32_t sinCosSteps() const { return program_.sincos_steps; }
  /// Steps of one sweep (after fusion).
  std::size_t steps() const { return program_.code.size(); }

 private:
  const Tape& tape_;
  EvalProgram program_;
  std::vector<double> slots_;
  std::vector<double> adjoint_;
  std::vector<StepPartials> partials_;  ///< per code entry
  std::vector<char> live_;         ///< status check scratch
  SinCosMemo* memo_ = nullptr;  ///< not owned
};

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
  /// Cost: about 4-5 natural evaluations (docs/benchmarks.md).
  Interval meanValue(std::span<const Interval> x, uint32_t output);
  /// The tightest sound enclosure offered here: natural extension, mean-value form, and the
  /// monotonicity test (along axes where the gradient enclosure has one sign, the bounds are
  /// taken on the corresponding faces, each again natural and centred). About twice the cost
  /// of meanValue.
  Interval enclose(std::span<const Interval> x, uint32_t output);

 private:
  /// f(m) + sum_i grad_i * (box_i - m_i) at the centre m of box; grad must enclose the
  /// gradient over box.
  Interval centred(std::span<const Interval> box, uint32_t output,
                   std::span<const Interval> grad);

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
  std::vector<Partial> partials_;  ///< per instruction
  std::vector<Interval> point_;    ///< meanValue: the centre as a degenerate box
  std::vector<Interval> grad_;     ///< meanValue: gradient enclosure
  std::vector<Interval> low_face_, high_face_;  ///< enclose: faces of the monotone axes
  std::vector<char> violated_;  ///< per instruction: domain violated in the last sweep
  std::vector<char> overflowed_;  ///< per instruction: overflowed in the last sweep
  std::vector<char> live_;      ///< per slot: domainOk scratch
  bool any_violation_ = false;
  bool any_overflow_ = false;
};

}  // namespace lc::runtime
