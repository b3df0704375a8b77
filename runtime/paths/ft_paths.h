#pragma once
// The paths stage (paper 4.4-5, docs/semantics.md 6-7): perf per cell, the sorted-minimum Dijkstra
// from V0, the fault tolerant (FT) path from the spec's start and the joint-interpolated (JI)
// baseline, each step described by its cell, utilities, longevity, perf, worst-case fault and
// the endpoint of that fault's recovery motion.

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "ir/units.h"
#include "runtime/cells/cell_table.h"
#include "runtime/exec/run_control.h"
#include "runtime/optim/ji_target.h"
#include "runtime/paths/ft_dijkstra.h"
#include "runtime/paths/ft_end.h"
#include "runtime/paths/snap.h"
#include "runtime/paths/start_component.h"
#include "runtime/recovery/recovery_result.h"

namespace lc::runtime {

/// The paper's path length (both paths 20 steps), used for the JI motion when there is no FT
/// path to match.
inline constexpr int kDefaultJiSteps = 20;

struct PathStep {
  CellId cell = kNoCell;
  std::vector<double> q;           ///< the configuration this step stands for (radians): the
                                   ///< motion's start for step 1 (the given start, or the point
                                   ///< of the snapped cell nearest to it), the segment sample
                                   ///< for JI, else the cell centre
  bool in_cell = true;             ///< q lies in `cell` (false: snapped to the nearest)
  double snap_distance = 0;        ///< radians, q to the cell centre, when snapped
  std::vector<double> centre;      ///< radians
  std::vector<double> centre_deg;  ///< degrees, Lattice::centreDeg (round values stay round)
  std::vector<double> q_deg;       ///< q in degrees (centre_deg where q is the cell centre)
  /// JI: the task fails at q itself (docs/semantics.md 7 revised). util_lo, util_hi, Lw and perf
  /// are then 0 (a motion through an obstacle is not fault tolerant), worst_fault -1, no endpoint;
  /// `cell` is still the inside cell the sample was snapped to.
  bool violates = false;
  double sample_util = kNaN;  ///< util(q) at the configuration itself (NaN: not evaluated)
  double util_lo = 0, util_hi = 0, Lw = 0, perf = 0;  ///< Lw NaN: no applicable fault
  int worst_fault = -1;                               ///< index into spec.faults, -1 if none
  CellId endpoint = kNoCell;                ///< recovery target reached under the worst-case fault
  int endpoint_hops = 0;                    ///< face steps of that recovery motion
  std::vector<double> endpoint_centre;      ///< radians
  std::vector<double> endpoint_centre_deg;  ///< degrees (Lattice::centreDeg)
  std::optional<std::array<double, 3>> position;           ///< mm, at the cell centre
  std::optional<std::array<double, 3>> endpoint_position;  ///< mm, at the endpoint's centre
};

struct PathSummary {
  double ft_mean_Lw = kNaN, ji_mean_Lw = kNaN;         ///< over steps with a defined Lw
  double max_Lw_gap = kNaN;                            ///< max over common steps of FT Lw - JI Lw
  int max_Lw_gap_step = 0;                             ///< 1-based, 0 if none
  int ft_first_Lw1_step = 0, ji_first_Lw1_step = 0;    ///< 1-based first step with Lw = T; 0 never
  int ft_Lw1_to_end_step = 0, ji_Lw1_to_end_step = 0;  ///< 1-based step from which Lw = T to
                                                       ///< the end; 0 if the last step is not
  int ji_violations = 0;  ///< JI steps where the task fails (Lw counted 0)
  /// docs/semantics.md 6: the FT path must reach V0, so it may pass through worse cells after it
  /// first reached its best Lw. ft_best_Lw_step: 1-based first step whose Lw is within goal_tol
  /// of the path's maximum Lw (ft_best_Lw);
  /// ft_dip_step: the step of the lowest Lw after it, 0 if none is lower by more than goal_tol.
  double ft_best_Lw = kNaN, ft_dip_Lw = kNaN;
  int ft_best_Lw_step = 0, ft_dip_step = 0;
};

struct PathsResult {
  StageResult status;
  std::vector<double> perf;  ///< per cell, NaN unless inside
  SortedMinTree tree;
  /// `path .. to [..]`: the inside cell holding the end, V0 alone (docs/semantics.md 6);
  /// kNoCell when the path names no end.
  CellId end_cell = kNoCell;
  double end_perf = kNaN;  ///< perf of end_cell (the reports read it after perf is freed)
  SnapResult start_snap;
  std::vector<double> motion_start;  ///< radians: where both motions start (docs/semantics.md 7):
                                     ///< the start, or the snapped cell's point nearest to it
  bool has_ft = false;
  std::string ft_message;             ///< why there is no FT path
  double best_perf_reachable = kNaN;  ///< max perf in the start's component (when no FT path)
  /// A path without a named end: the start's component (its inside cells and max perf, the
  /// perf of V0), and the best perf of the other components when it beats V0's by more than
  /// goal_tol (NaN otherwise) with the size of the component holding it (docs/semantics.md 6).
  ComponentFacts start_component;
  double elsewhere_perf = kNaN;
  uint64_t elsewhere_cells = 0;
  std::vector<PathStep> ft, ji;
  JiTarget ji_target;
  /// The target is the spec's `baseline joint_interpolated to [..]` (else the optimiser's).
  bool ji_target_from_spec = false;
  std::vector<std::string> warnings;
  std::optional<std::array<double, 3>> ji_target_position;  ///< mm
  std::optional<double> ji_target_goal_distance_mm;         ///< to CompiledSpec::goal, if any
  FtEnd ft_end;  ///< where the FT motion ends, its own utility there (when there is an FT path)
  PathSummary summary;
};

/// Runs the stage. `cells` and `recovery` come from decompose() and computeRecovery() for the
/// same spec. Uses spec.paths[0] (the FT start) and spec.baseline. Single-threaded. The
/// pipeline frees perf and the tree's per-cell arrays once the paths are read
/// (releasePathArrays): the reports use the steps, end_perf and the tree's counts only.
PathsResult computePaths(const CompiledSpec& spec, const CellTable& cells,
                         const RecoveryResult& recovery, const RunControl& control);
/// The same, and recovery's worst case (Lw, worst_fault: 10 bytes per cell) is freed during
/// the path search and rebuilt after it from the faults' codes (combineWorstCase, the same
/// values): the pipeline's peak memory is the search's.
PathsResult computePathsReleasing(const CompiledSpec& spec, const CellTable& cells,
                                  RecoveryResult* recovery, const RunControl& control);

/// Frees r's per-cell arrays (perf, the tree's parent, and its rank and order if kept),
/// keeping the steps and every figure the reports print.
void releasePathArrays(PathsResult* r);

/// An upper bound of what computePaths allocates for a lattice before its label store (the
/// memory guard), per cell: perf (8; in the pipeline it takes Lw's array), the Dijkstra tree's
/// parent (4), its value index (at most 4), the sorted perf values (8, before the tree's
/// arrays), one frontier entry (16, paged: no growth slack but one page), the component
/// search's mark (1); plus 64 KiB for the step lists and the frontier's last page. The label
/// store is not in it: its worst case (ceil(log2(cells)) + 1 nodes per cell of up to 24 bytes
/// each) is rarely approached (labels share nodes), so the search checks it as it grows
/// against what the budget leaves (RunControl::memory_left) and stops with
/// kOutOfMemoryBudget past it.
uint64_t estimatePathsBytes(const Lattice& lattice);

/// Summary figures of two step lists (exposed for tests). "Lw = T" within goal_tol.
PathSummary summarisePaths(const std::vector<PathStep>& ft, const std::vector<PathStep>& ji,
                           double horizon, double goal_tol);

/// The recovery motion's target from cell c under fault w: follows next hops (eq. 11).
/// kNoCell if the fault is not applicable at c. *hops receives the number of face steps.
CellId recoveryEndpoint(const Lattice& lattice, const RecoveryResult& recovery, int fault, CellId c,
                        int* hops);

}  // namespace lc::runtime
