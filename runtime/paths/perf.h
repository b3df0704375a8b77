#pragma once
// The performance measure perf(c) of every inside cell (paper eq. 15, docs/semantics.md 6), the
// quantity the fault tolerant path maximises in the sorted-minimum order.

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "ir/units.h"
#include "runtime/cells/cell_table.h"
#include "runtime/exec/run_control.h"
#include "runtime/recovery/recovery_result.h"

namespace lc::runtime {

/// eq. 15 with horizon T (the paper's T = 1): perf = Lw if Lw < T - goal_tol, else
/// T + util_lo. Lw NaN means no fault is applicable at the cell (eq. 8's min over an empty set
/// is +inf): **Decision**: the cell counts as fault tolerant, perf = T + util_lo, so a spec
/// without faults plans the path of best utility.
inline double defaultPerf(double Lw, double util_lo, double horizon, double goal_tol) {
  if (!std::isnan(Lw) && Lw < horizon - goal_tol) return Lw;
  return horizon + util_lo;
}

/// Value passed as `Lw` to a custom perf expression where no fault applies (see defaultPerf).
inline constexpr double kLwNoFault = kInf;

/// perf for every cell of the table: NaN unless the cell is inside; otherwise defaultPerf, or
/// the spec's perf tape evaluated at [Lw, util_lo, util_hi] (Lw = +inf where no fault
/// applies). A custom perf that evaluates to NaN or infinity at an inside cell is an error
/// naming the cell and the expression's location. Single-threaded (O(cells)). Lw may view
/// *perf itself (perf computed in Lw's place).
StageResult computePerf(const PerfSpec& perf_spec, double horizon, double goal_tol,
                        const CellTable& cells, std::span<const double> Lw,
                        std::vector<double>* perf);

}  // namespace lc::runtime
