#pragma once
// Perf, the fault tolerant path and the joint-interpolated baseline over space-time cells
// (docs/semantics.md 9).
//
// perf(c, k) = L_w(c, k) by default, or the spec's perf at [Lw, U, U, t_lo, t_hi].
// FT path: from the start's cell at slice 0 (snapped as docs/semantics.md 6) to the last slice K it
// can reach (U of the start); among those paths (all K + 1 steps long) the one whose perf
// values sorted ascending are lexicographically largest, ties: fewest cell changes, then the
// move-code order of slice_recursion.h at the first difference from the start. Dynamic
// programming backward over the slices (the order is kept under adding a common cell), over
// the cells reachable from the start that can still reach K.
// JI: the straight segment from the motion start to the target at constant speed over
// [0, T]; step k is the segment's point at (k + 1/2)*tau, evaluated at that (q, t).

#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "ir/units.h"
#include "runtime/exec/run_control.h"
#include "runtime/paths/snap.h"
#include "runtime/time/time_recovery.h"
#include "runtime/time/time_table.h"

namespace lc::runtime {

struct TimeStep {
  CellId cell = kNoCell;
  int k = 0;
  double t_lo = 0, t_hi = 0;
  double t = kNaN;             ///< JI: the sample's time
  std::vector<double> q;       ///< FT: the cell centre (step 0: the motion start); JI: sample
  std::vector<double> centre;  ///< radians (empty when cell is kNoCell)
  bool in_cell = true;         ///< JI: the sample lies in `cell` (false: the nearest inside)
  bool violates = false;       ///< JI: the task fails at (q, t): Lw = perf = U = 0
  double U = kNaN, Lw = kNaN, perf = kNaN;
  int worst_fault = -1;
  std::optional<std::array<double, 3>> position;  ///< mm, at q
};

/// perf of the space-time cells (docs/semantics.md 9). By default perf = L_w, read from the
/// recovery's L_w slice when asked (nothing stored: 8 bytes per space-time cell saved); a
/// spec's own perf is computed once per inside cell and stored.
struct TimePerf {
  std::vector<double>
      custom;  ///< the spec's perf per space-time cell (NaN unless inside); empty: L_w
  /// perf at s (NaN unless s is inside).
  double at(const TimeTable& table, const TimeRecoveryResult& rec, StId s) const {
    if (!custom.empty()) return custom[s];
    return table.status[s] == CellStatus::kInside ? sliceEnd(table, rec.lw_last[s]) : kNaN;
  }
};

struct TimePathsResult {
  StageResult status;
  TimePerf perf;
  SnapResult start_snap;
  std::vector<double> motion_start;  ///< radians: the start clamped to its cell's box
  bool has_ft = false;
  std::string ft_message;
  int ft_last_slice = -1;  ///< K
  std::vector<TimeStep> ft, ji;
  bool has_ji = false;
  std::string ji_message;
  std::vector<double> ji_target;  ///< radians
  std::string ji_target_source;   ///< "spec" (baseline ... to [..]) or "ft_end"
  int ji_violations = 0, ji_snapped = 0;
  double ft_mean_Lw = kNaN, ji_mean_Lw = kNaN;  ///< violations count 0
  std::vector<std::string> warnings;
};

/// perf of every space-time cell: *perf empty (perf = L_w) for the default, else the spec's
/// perf per inside cell. Errors name the cell on a non-finite custom perf.
StageResult computeTimePerf(const CompiledSpec& spec, const TimeTable& table,
                            const TimeRecoveryResult& rec, TimePerf* perf);

/// The FT path's space-time cells from (start, 0) (which must be inside), by the order above;
/// perf(s) is read for inside cells only.
std::vector<StId> bestTimePath(const TimeTable& table, const SliceRecursion& U,
                               const std::function<double(StId)>& perf, CellId start);

TimePathsResult computeTimePaths(const CompiledSpec& spec, const TimeTable& table,
                                 const TimeRecoveryResult& rec, const RunControl& control);

}  // namespace lc::runtime
