#pragma once
// Recovery motions and longevity for every inside cell and every declared fault
// (docs/semantics.md 4-5; paper 3.3, 4.2, 4.3, eq. 7, 8, 10, 11).
//
// For a fault w the graph is the inside cells joined across shared faces, restricted to the
// fault: an anchored fault frozen(J) keeps only the moves along the joints not in J, so the
// graph falls apart into the slices rod(v, J) (eq. 10); a static fault keeps only the cells
// inside FCT|w. In every connected component (union-find) the targets are the cells whose
// util_hi is within kTargetTolerance of the component's maximum, and one breadth-first search
// from all targets at once gives every cell its distance to the nearest target.
//
// Next hop (**Decision**, so an independent checker can recompute it from distances alone):
// rec[c][w] is the FIRST face neighbour, in the order (joint ascending, -1 before +1), that is
// one step closer to the nearest target; kRecTarget at a target. Following next hops is a
// shortest recovery motion in face steps; L_lo is util_lo of the target it ends at (eq. 11).
//
// Thread safety: all functions are re-entrant; they use RunControl::threads workers internally
// and their results never depend on the thread count.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/cell_table.h"
#include "runtime/cells/containment.h"
#include "runtime/exec/run_control.h"
#include "runtime/exec/work_pool.h"
#include "runtime/recovery/recovery_result.h"

namespace lc::runtime {

/// Cells within this (absolute) distance of a component's maximum util_hi are its targets.
inline constexpr double kTargetTolerance = 1e-12;

struct RecoveryOptions {
  /// Engine settings for static faults' FCT|w: the task's own (DecomposeOptions::containment
  /// of the decomposition the table came from, passed as one object; docs/semantics.md 4).
  ContainmentOptions containment;

  /// False with *error naming the field ("RecoveryOptions.containment.split_depth ...").
  bool IsValid(std::string* error) const;
};

/// Scratch reused across the faults of one table: the union-find forest, BFS distances, border
/// bits and the inside mask (about 13 bytes per cell), so that computing many faults does not
/// allocate N_c-sized arrays per fault. Also validates the table once. One call at a time.
class RecoveryWorkspace {
 public:
  explicit RecoveryWorkspace(const CellTable& table);  ///< keeps a reference to table
  ~RecoveryWorkspace();
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// All faults of the spec, in spec.faults order, plus Lw and the worst-case fault (eq. 8).
/// Static faults run one containment pass over the inside cells (ContainmentEngine).
/// Fails (kError) if the table's lattice does not match the spec's joints, or if an inside cell
/// has no finite util_hi; kCancelled / kTimeLimit when RunControl asks to stop (out is then
/// incomplete). Progress is reported as stage "recovery" in slices done / slices total.
/// With RunControl::exchange the faults are a shared pass (one fault per chunk: other
/// processes, a checkpoint; progress in faults); on a process that is not the root, out then
/// holds only the faults it computed, without Lw (the root goes on alone).
StageResult computeRecovery(const CompiledSpec& spec, const CellTable& table,
                            const RecoveryOptions& options, const RunControl& control,
                            RecoveryResult* out);

/// Recovery for an anchored fault that freezes the given joints (0-based, ascending, distinct,
/// each < dims). Every inside cell is applicable. Slices run in parallel. Written as kept
/// (codes and targets; sum_L and sum_L_lo are left 0: combineWorstCase sets them), or, for
/// tests, in the per-cell form (expandFault of the same).
StageResult recoverFrozen(const CellTable& table, std::span<const int> frozen,
                          const RunControl& control, FaultMotions* out,
                          ProgressCounter* progress = nullptr,
                          RecoveryWorkspace* workspace = nullptr);
StageResult recoverFrozen(const CellTable& table, std::span<const int> frozen,
                          const RunControl& control, FaultRecovery* out,
                          ProgressCounter* progress = nullptr,
                          RecoveryWorkspace* workspace = nullptr);

/// Recovery inside a region (a static fault's FCT|w): region[c] != 0 marks the cells of FCT|w
/// (only inside cells may be marked). Unmarked inside cells are where the fault violates the
/// task at once (docs/semantics.md 4 revised): kRecViolated, L = L_lo = 0, counted in `violated`.
/// Cells that are not inside get kRecNotApplicable and NaN.
StageResult recoverInRegion(const CellTable& table, const std::vector<uint8_t>& region,
                            const RunControl& control, FaultMotions* out,
                            ProgressCounter* progress = nullptr,
                            RecoveryWorkspace* workspace = nullptr);
StageResult recoverInRegion(const CellTable& table, const std::vector<uint8_t>& region,
                            const RunControl& control, FaultRecovery* out,
                            ProgressCounter* progress = nullptr,
                            RecoveryWorkspace* workspace = nullptr);

/// Number of slices rod(v, J) of an anchored fault on the given joints (the product of their
/// cell counts); `progress` above advances by one per slice (a region counts as one slice).
uint64_t sliceCount(const Lattice& lattice, std::span<const int> frozen);

/// Peak scratch memory of computeRecovery beyond its result: the RecoveryWorkspace (13 bytes
/// per cell; the slices write each fault's codes directly), a static fault's FCT|w mask (1 byte
/// per cell), and per thread two slice-sized id buffers. For the benchmark and results.json; static
/// faults' engines are not counted.
uint64_t recoveryScratchBytes(const Lattice& lattice, const std::vector<FaultSpec>& faults,
                              int threads);

/// What computeRecovery allocates, from the lattice and the fault list alone (the memory guard,
/// checked before the stage starts).
struct RecoveryEstimate {
  uint64_t result_bytes = 0;   ///< RecoveryResult: per fault and cell a code (1; the targets'
                               ///< longevities not counted); per cell Lw (8), worst_fault (2)
  uint64_t scratch_bytes = 0;  ///< recoveryScratchBytes, plus engine_bytes with a static fault
  uint64_t total_bytes() const { return result_bytes + scratch_bytes; }
};

/// engine_bytes: the per-thread containment engines a static fault's FCT|w needs (the same
/// engine over the same tapes as the decomposition: its DecomposeEstimate::scratch_bytes).
/// Exact for the result but its targets, an upper bound for the scratch.
RecoveryEstimate estimateRecovery(const Lattice& lattice, const std::vector<FaultSpec>& faults,
                                  int threads, uint64_t engine_bytes);

/// FCT|w of a static fault: region[c] = 1 iff c is inside and the engine proves (certified) or
/// finds (fast) the cell box inside fault.constraint. Parallel over cells, one engine per
/// thread; deterministic.
StageResult staticFaultRegion(const CompiledSpec& spec, const CellTable& table,
                              const FaultSpec& fault, const ContainmentOptions& options,
                              const RunControl& control, std::vector<uint8_t>* region);

/// combineWorstCase (eq. 8) is declared in recovery_result.h (the paths stage rebuilds Lw).

}  // namespace lc::runtime
