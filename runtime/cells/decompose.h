#pragma once
// The decomposition stage (docs/semantics.md 3, paper 4.1): the lattice of cells in the joint
// limits, a containment verdict for every cell and utility bounds for the inside cells.
// Work is split into a fixed partition of cell ids handed to threads by an atomic counter;
// each cell's result depends only on the cell, so the table is identical for any thread count.

#include <algorithm>
#include <cstdint>
#include <string>

#include "ir/compiled_spec.h"
#include "ir/text.h"
#include "ir/units.h"
#include "runtime/cells/cell_table.h"
#include "runtime/cells/containment.h"
#include "runtime/exec/run_control.h"

namespace lc::runtime {

struct DecomposeOptions {
  /// The containment engine's settings (mode, split depth): the one object recovery's static
  /// faults are classified with too (RecoveryOptions::containment), never copied field by field.
  ContainmentOptions containment;
  uint64_t max_memory_bytes = 8ull << 30;  ///< refuse before allocating more than this, >= 1
  /// Compute the interval certificate of util_lo/util_hi (default: in certified mode only).
  /// With it, the exported util_lo is a proven lower bound of the cell's minimum
  /// (docs/semantics.md 3 revised): the optimiser's value where the certificate shows it within
  /// spec.goal_tol of the minimum, else the certified bound; an inside cell without a finite
  /// bound becomes unknown. Without it (fast), util_lo is the optimiser's value: a real
  /// point's util, >= the true minimum, not proved. util_hi is always a value attained in the
  /// cell.
  bool certify_util = true;
  /// In a job of several processes (RunControl::exchange): every process receives the whole
  /// table after the utility pass, because the next stage (recovery) runs on all of them;
  /// false: only the root does (the others stop after the decomposition). No effect on the
  /// table the root gets.
  bool table_to_every_rank = false;
  /// Keep each cell's deciding literal in CellTable::deciding (cells.csv's column; 2 bytes per
  /// cell). The per-literal counts (DecomposeStats::deciding_cells) are kept always.
  bool keep_deciding = false;

  /// False with *error naming the field ("DecomposeOptions.containment.split_depth ...").
  bool IsValid(std::string* error) const;
};

/// One thread's containment verdicts: counts and the certified gap, merged in thread order
/// after a pass (sums and a maximum, so the merged values do not depend on which thread did
/// which chunk). The time-free and the time-extended decompositions (runtime/time/) both keep
/// one per thread.
struct VerdictTally {
  uint64_t inside = 0, outside = 0, mixed = 0, unknown = 0;
  double containment_gap = 0;  ///< largest (phi upper bound - largest phi found) noted

  void count(CellStatus s) {
    switch (s) {
      case CellStatus::kInside:
        ++inside;
        break;
      case CellStatus::kOutside:
        ++outside;
        break;
      case CellStatus::kUnknown:
        ++unknown;
        break;
      case CellStatus::kMixed:
        ++mixed;
        break;
    }
  }
  /// The gap of an unknown verdict without a violation found (ContainmentVerdict::phi_upper -
  /// phi_found): how far the engines are from proving the cell inside.
  void noteGap(double phi_upper, double phi_found) {
    containment_gap = std::max(containment_gap, phi_upper - phi_found);
  }
  /// Adds `t`; in fast mode the gap is NaN (nothing is proved), else the maximum (0 if none).
  void merge(const VerdictTally& t, ContainmentMode mode) {
    inside += t.inside;
    outside += t.outside;
    mixed += t.mixed;
    unknown += t.unknown;
    containment_gap =
        mode == ContainmentMode::kFast ? kNaN : std::max(containment_gap, t.containment_gap);
  }
};

/// What a decomposition would allocate, from the spec alone (the memory guard).
struct DecomposeEstimate {
  uint64_t cells = 0;           ///< cells in the limits (saturates at UINT64_MAX)
  bool cells_overflow = false;  ///< the count does not fit in 64 bits
  uint64_t table_bytes = 0;     ///< cell table
  uint64_t scratch_bytes = 0;   ///< per-thread evaluators and optimisers, all threads
  uint64_t total_bytes() const { return table_bytes + scratch_bytes; }
};

/// Resident bytes per cell of the CellTable (status + util_lo + util_hi).
inline constexpr uint64_t kCellTableBytesPerCell = 1 + 8 + 8;

/// kError unless spec.grid describes a lattice: n_d >= 1, or (a per-joint n_d) one value >= 1
/// per task joint. The front end refuses the rest with located errors; this guards specs built
/// in code. The estimate and the stages below assume it passed.
StageResult checkGrid(const CompiledSpec& spec);

/// The cells and bytes the decomposition of spec's lattice needs (spec.grid passed checkGrid).
DecomposeEstimate estimateDecomposition(const CompiledSpec& spec, int threads);

struct DecomposeStats {
  uint64_t in_limits = 0, inside = 0, outside = 0, mixed = 0, unknown = 0;
  /// Cells containment called inside whose utility bounder found no finite util (fast mode's
  /// evidence missed an infeasible point, or the evaluation overflowed everywhere): they are
  /// counted unknown (included in `unknown`), never inside without utilities.
  uint64_t util_undecided = 0;
  /// certify_util: inside cells whose util_lo is the certified lower bound (the optimiser's
  /// minimum not proved within goal_tol of the true minimum); the others export the
  /// optimiser's value, proved within goal_tol.
  uint64_t util_lo_from_bound = 0;
  /// Certified mode: largest (phi upper bound - largest phi found) over the unknown cells
  /// without a violation found, 0 when there is none; NaN in fast mode (nothing is proved).
  double containment_gap = 0;
  /// Largest (optimiser's minimum - certified lower bound) and (certified upper bound -
  /// util_hi) over the inside cells; NaN when not computed, +inf when some cell had no upper
  /// certificate. A negative
  /// gap within the rounding tolerance of the point evaluation (1024 ulps of max(1, |util|))
  /// counts as 0; beyond it the stage fails with kError (an unsound enclosure).
  double util_lo_gap = 0, util_hi_gap = 0;
  /// Per node of spec.task: the cells not inside whose deciding literal it is (the largest
  /// margin at the point of the largest phi found; ContainmentVerdict::deciding), 0 for nodes
  /// that are no literal.
  std::vector<uint64_t> deciding_cells;
  uint64_t boxes = 0;              ///< boxes examined by containment (cells + bisection pieces)
  uint64_t failed_nlopt_runs = 0;  ///< NLopt runs that failed (never used as evidence)
  double seconds_classification = 0, seconds_util = 0, seconds_total = 0;
  double table_bytes_per_cell = 0;
  DecomposeEstimate estimate;
};

/// Runs the decomposition of spec.task on the lattice of spec.grid into *out. On any status
/// but kOk *out is left empty (nothing half-done) and the message says why.
StageResult decompose(const CompiledSpec& spec, const DecomposeOptions& options,
                      const RunControl& control, CellTable* out, DecomposeStats* stats);

}  // namespace lc::runtime
