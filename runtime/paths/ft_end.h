#pragma once
// Where the FT motion ends, evaluated there (docs/paths.md "The FT path's end"): the path's
// last step reports the last cell's L_w, the utility a recovery can still reach after the worst
// single fault from anywhere in that cell, which says nothing of how close the arm itself is to
// the goal. The end's own utility and goal distance say that.

#include <array>
#include <optional>
#include <vector>

#include "ir/compiled_spec.h"
#include "ir/units.h"
#include "runtime/cells/lattice.h"
#include "runtime/paths/probes.h"

namespace lc::runtime {

struct FtEnd {
  bool known = false;      ///< there is an FT path (else nothing below is set)
  bool from_spec = false;  ///< `path .. to [..]`: the path's end; else the last cell's centre
  std::vector<double> q;   ///< radians: where the FT motion (and its trajectory) ends
  std::vector<double> centre_deg;  ///< the last cell's centre (Lattice::centreDeg: round values
                                   ///< stay round), when q is that centre
  double util = kNaN;              ///< util(q), the spec's utility at the end itself
  bool goal_reached = false;       ///< util >= T - goal_tol
  double Lw = kNaN;  ///< the last step's L_w (its cell's), for the reports beside util
  std::optional<std::array<double, 3>> position;  ///< mm, when the spec has a robot
  std::optional<double> goal_distance_mm;         ///< to settings { goal = .. }, if both known
};

/// The end of the FT motion through `last_cell`: `named_end` (radians) if the path names one,
/// else the cell's centre; `last_Lw` is that step's L_w.
FtEnd describeFtEnd(const CompiledSpec& spec, const Lattice& lattice, CellId last_cell,
                    const std::vector<double>& named_end, double last_Lw, PositionProbe& probe);

}  // namespace lc::runtime
