#pragma once
// slice.svg: the decomposition and the worst-case longevity on one 2-D slice of the lattice,
// with the FT path drawn over it. The slice goes through the FT path's start cell and spans the
// two joints along which L_w changes the most there (then: along which the path moves the
// most), or the two `--slice-joints` names; the other joints are fixed at the start cell's
// coordinates. Inside cells are coloured by L_w (red 0 -> yellow -> green 1), outside and unknown
// cells grey; the path is projected onto the slice (steps that leave it along the fixed joints are
// drawn where they project, ringed, and the legend says so). A stop requested through `control`
// while the cells are drawn gives "". Plain SVG 1.1, like fig4.svg.

#include <span>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/cell_table.h"
#include "runtime/exec/run_control.h"
#include "runtime/paths/ft_paths.h"

namespace lc::cli {

/// The two joints the slice spans (0-based task joints, a < b); needs >= 2 joints and a path.
std::pair<int, int> sliceAxes(const runtime::CellTable& table, std::span<const double> Lw,
                              const std::vector<runtime::PathStep>& ft);

/// The figure over the task joints `axes` (0-based, a < b; from sliceAxes or --slice-joints);
/// `Lw` per cell (NaN where no fault applies or not inside). Needs >= 2 task joints and a
/// non-empty path. `chosen` says in the subtitle how the joints were picked.
std::string sliceSvg(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                     std::span<const double> Lw, const std::vector<runtime::PathStep>& ft,
                     std::pair<int, int> axes, const std::string& chosen,
                     const runtime::RunControl* control = nullptr);

/// The figure of a run without an FT path: the slice through the start cell `start` (the cell
/// the start snapped to), the start drawn, no path and no path legend, and `why` (the paths
/// stage's message) said under the title.
std::string sliceSvgWithoutPath(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                                std::span<const double> Lw, runtime::CellId start,
                                const std::string& why, std::pair<int, int> axes,
                                const std::string& chosen,
                                const runtime::RunControl* control = nullptr);

}  // namespace lc::cli
