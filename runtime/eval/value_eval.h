#pragma once
// The value evaluator: every output of a tape at one point, or at four points in one sweep
// (double). One object per thread; the Tape itself is shared read-only. No allocation after
// construction but the four-lane slots, made at the first evalEach.

#include <cstdint>
#include <span>
#include <vector>

#include "ir/tape.h"
#include "runtime/eval/eval_program.h"
#include "runtime/eval/eval_status.h"
#include "runtime/eval/sincos_memo.h"
#include "runtime/eval/threaded_program.h"

namespace lc::runtime {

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
  void memoiseSinCos(SinCosMemo* memo) {
    memo_ = memo && memo->tables() >= sinCosSteps() ? memo : nullptr;
  }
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
  /// (and its prologue) small.
  [[gnu::noinline]] EvalStatus badStatus(const double* x);

  const Tape& tape_;
  EvalProgram program_;
  std::vector<ThreadedStep> threaded_;  ///< program_ as threaded code, for sweep()
  std::vector<double> slots_;
  std::vector<double> lanes_;   ///< n_slots * kLanes: slot k of lane l at k * kLanes + l
  std::vector<char> live_;      ///< status check scratch
  SinCosMemo* memo_ = nullptr;  ///< not owned
};

}  // namespace lc::runtime
