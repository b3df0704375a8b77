#pragma once
// Recovery motions and longevity (docs/semantics.md 4-5, paper eq. 7, 8, 11), in memory.
//
// Per fault the result is kept in the recovery file's own form (docs/recovery_format.md): one
// next-hop code byte per cell and, per target, its L and L_lo (FaultMotions), not one next hop
// and two longevities per cell (20 bytes per cell and fault). L(c, w) and L_lo(c, w) are those
// of the target c's motion ends at (eq. 11): `longevities` recomputes every cell's in one pass,
// `FaultMotions::target` one cell's by following its codes, `expandFault` the per-cell arrays.

#include <cstdint>
#include <functional>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/cell_table.h"

namespace lc::runtime {

/// next[c] values beyond a cell id.
inline constexpr int32_t kRecTarget = -1;         ///< c is a target: recovery is null
inline constexpr int32_t kRecNotApplicable = -2;  ///< c not inside FCT (no fault applies)
/// c is inside FCT but not inside FCT|w of a static fault w: if w appears while the robot is
/// in c, the task is violated at once, so L(c, w) = L_lo(c, w) = 0 (docs/semantics.md 4 revised).
inline constexpr int32_t kRecViolated = -3;

/// Next-hop codes (the recovery file's, docs/recovery_format.md): joint * 2 + (dir > 0) for a
/// face step, or one of these.
inline constexpr uint8_t kCodeViolated = 0xFD;
inline constexpr uint8_t kCodeTarget = 0xFE;
inline constexpr uint8_t kCodeNotApplicable = 0xFF;

/// One fault's recovery with a value per cell: the form the slice algorithms produce and tests
/// check (expandFault rebuilds it from FaultMotions).
struct FaultRecovery {
  std::vector<int32_t> next;  ///< per cell: next hop (a CellId) or kRecTarget /
                              ///< kRecNotApplicable / kRecViolated
  std::vector<double> L;      ///< per cell: L(c, w) = util_hi of c's targets; 0 where
                              ///< violated; NaN if n/a
  std::vector<double> L_lo;   ///< per cell: util_lo of the target reached; 0 where violated;
                              ///< NaN if n/a
  uint32_t components = 0;    ///< connected components over all slices (or of FCT|w)
  uint64_t applicable = 0;    ///< cells with a recovery motion (next >= 0 or kRecTarget)
  uint64_t violated = 0;      ///< inside cells where the fault violates the task at once
                              ///< (kRecViolated; static faults only)
};

/// One fault's recovery as kept (about 1 byte per cell): the codes and the targets' longevities.
struct FaultMotions {
  std::vector<uint8_t> code;        ///< per cell: next-hop code
  std::vector<CellId> targets;      ///< cells with kCodeTarget, ascending
  std::vector<double> target_L;     ///< per target: L (its component's max util_hi)
  std::vector<double> target_L_lo;  ///< per target: its util_lo
  uint32_t components = 0;          ///< connected components over all slices (or of FCT|w)
  uint64_t applicable = 0;          ///< cells with a recovery motion (a hop or a target)
  uint64_t violated = 0;            ///< cells with kCodeViolated (static faults only)
  /// Sums of L and L_lo over the cells with a value (applicable or violated), in cell id order
  /// (results.json's mean_L, mean_L_lo: the same sums as over the per-cell arrays).
  double sum_L = 0, sum_L_lo = 0;

  /// The cell a code of c points to, kNoCell for a target, n/a or violated cell.
  static CellId step(const Lattice& lattice, CellId c, uint8_t code);
  /// The target c's motion ends at (following codes), kNoCell where none (n/a, violated).
  /// *hops (optional) receives the face steps.
  CellId target(const Lattice& lattice, CellId c, int* hops = nullptr) const;
  /// Index of target cell t in `targets` (t must be one).
  std::size_t targetIndex(CellId t) const;
  /// L(c, w) and L_lo(c, w) of one cell (O(hops)): NaN where not applicable, 0 where violated.
  void longevity(const Lattice& lattice, CellId c, double* L, double* L_lo) const;
  /// Resident bytes of the arrays.
  uint64_t bytes() const;
};

/// Calls fn(c, L, L_lo) for every cell in id order, with the values of `longevity`, in one
/// pass (4 bytes per cell of scratch: each cell's target index, found once).
void longevities(const Lattice& lattice, const FaultMotions& f,
                 const std::function<void(CellId, double, double)>& fn);

/// The per-cell form of f (next hops, L, L_lo; the counts).
FaultRecovery expandFault(const Lattice& lattice, const FaultMotions& f);

/// f as kept: codes (nextHopCode of each next hop), targets with their L and L_lo, the counts
/// and sums. A next hop must be a face neighbour (LC_CHECK).
FaultMotions compactFault(const Lattice& lattice, const FaultRecovery& f);

/// The code of the step from c to `next` (a CellId or kRecTarget / kRecNotApplicable /
/// kRecViolated); false if next is not a face neighbour of c.
bool nextHopCode(const Lattice& lattice, CellId c, int32_t next, uint8_t* code);

struct RecoveryResult {
  std::vector<FaultMotions> faults;  ///< in CompiledSpec::faults order
  std::vector<double> Lw;            ///< per cell: min over applicable faults (eq. 8); NaN if
                                     ///< not inside or no fault applicable
  std::vector<int16_t> worst_fault;  ///< per cell: argmin fault index (lowest index on ties), -1
};

/// eq. 8: out->Lw[c] = min over faults with a value at c of L(c, w) (of L_lo(c, w) with
/// Longevity::kGuaranteed); worst_fault = the argmin (lowest index on exact ties), NaN / -1
/// where no fault is applicable. A violated static fault (L = 0) counts. One pass per fault
/// over its FaultMotions (`longevities`), which also sets the fault's sum_L and sum_L_lo.
void combineWorstCase(const Lattice& lattice, RecoveryResult* out,
                      Longevity longevity = Longevity::kPaper);

}  // namespace lc::runtime
