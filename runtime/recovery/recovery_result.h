#pragma once
// Recovery motions and longevity (docs/semantics.md 4-5, paper eq. 7, 8, 11), in memory.

#include <cstdint>
#include <vector>

#include "runtime/cells/cell_table.h"

namespace lc::runtime {

/// next[c] values beyond a cell id.
inline constexpr int32_t kRecTarget = -1;         ///< c is a target: recovery is null
inline constexpr int32_t kRecNotApplicable = -2;  ///< c not inside FCT (no fault applies)
/// c is inside FCT but not inside FCT|w of a static fault w: if w appears while the robot is
/// in c, the task is violated at once, so L(c, w) = L_lo(c, w) = 0 (docs/semantics.md 4 revised).
inline constexpr int32_t kRecViolated = -3;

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

struct RecoveryResult {
  std::vector<FaultRecovery> faults;  ///< in CompiledSpec::faults order
  std::vector<double> Lw;             ///< per cell: min over applicable faults (eq. 8); NaN if
                                      ///< not inside or no fault applicable
  std::vector<int16_t> worst_fault;   ///< per cell: argmin fault index (lowest index on ties), -1
};

}  // namespace lc::runtime
