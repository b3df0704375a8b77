#pragma once
// Utility, faults and longevity over space-time cells (docs/semantics.md 9, paper eq. 4-11).
// U is the backward recursion of slice_recursion.h over the inside cells. Under frozen(J) the
// successors keep c's indices on J; under a static fault (which may use t) the region is
// FCT|w, one more classification of the fault's formula over the inside space-time cells.
// L((c, k), w) = U_w(c, k), and L = 0 at an inside cell outside FCT|w (the fault violates the
// task at once, as docs/semantics.md 4 for the time-free case). L_w = min over the faults, the
// argmin (lowest index on ties) kept; without faults L_w = U.

#include <cstdint>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/decompose.h"
#include "runtime/exec/run_control.h"
#include "runtime/time/slice_recursion.h"
#include "runtime/time/time_table.h"

namespace lc::runtime {

struct TimeFault {
  SliceRecursion rec;            ///< last slice (L = (last+1)*tau; -1: L = 0) and next hops
  uint64_t violated = 0;         ///< inside cells outside FCT|w (static faults)
  uint64_t violated_slice0 = 0;  ///< of which at slice 0
};

struct TimeRecoveryResult {
  SliceRecursion U;               ///< without a fault: U and its next hops
  std::vector<TimeFault> faults;  ///< in spec.faults order
  std::vector<int16_t> lw_last;   ///< per space-time cell: L_w as a last slice (-1: 0 or n/a)
  std::vector<int16_t> worst;     ///< per space-time cell: argmin fault, -1 none
  double seconds = 0;
};

/// Value of a last-slice entry: (last + 1) * tau, capped at T (0 for -1).
inline double sliceEnd(const TimeTable& t, int16_t last) { return last < 0 ? 0.0 : t.tHi(last); }

/// Movable-joint mask of a fault (all joints for a static fault).
uint64_t movableJoints(const FaultSpec& fault, int dims);

StageResult computeTimeRecovery(const CompiledSpec& spec, const TimeTable& table,
                                const DecomposeOptions& options, const RunControl& control,
                                TimeRecoveryResult* out);

/// The recovery motion from (c, k) under a recursion: the space-time cells visited by next
/// hops, (c, k) first.
std::vector<StId> followHops(const TimeTable& table, const SliceRecursion& rec, CellId c, int k);

}  // namespace lc::runtime
