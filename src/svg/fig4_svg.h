#pragma once
// fig4.svg: utility and worst-case longevity against path step for the FT and JI paths, like
// the paper's Fig. 4. Plain SVG 1.1 written by hand (axes, ticks, grid, legend), readable in
// any browser.

#include <string>
#include <vector>

#include "runtime/paths/ft_paths.h"

namespace lc::cli {

/// One path's curves: per point its position on the x axis, its utility (util_lo; U in a
/// time-extended run) and its L_w (NaN: not drawn).
struct Fig4Series {
  std::vector<double> x, util, Lw;
  /// Per point, the utility of the configuration itself where the step was evaluated in another
  /// cell than the one holding it (a JI sample snapped to the nearest inside cell), else NaN:
  /// drawn as rings apart from the curves, so a far cell's util is not read as the arm's.
  std::vector<double> own_util;
};

/// The x axis: its label, range, and whether ticks are the integer steps 1..hi (else round
/// numbers). `util_name` names the utility curves ("utility"; "U" for a time-extended run).
struct Fig4Axis {
  std::string label;
  std::string util_name;
  double lo = 0, hi = 1;
  bool integer_steps = false;
};

/// Why a path has no curve ("" when it has one): the legend names only the paths drawn and
/// says, in place of the others' entries, why they are missing ("no FT path: the start cell's
/// component holds no V0 cell ...", "no JI baseline: the spec has no `baseline`").
struct Fig4Missing {
  std::string ft, ji;
};

/// The figure for two series on a common axis. A series without points gets no legend entry
/// but the reason `missing` gives (or "none" when it gives none).
std::string fig4Svg(const Fig4Series& ft, const Fig4Series& ji, const Fig4Axis& axis,
                    const std::string& title, const std::string& subtitle,
                    const Fig4Missing& missing = {});

/// The figure for two paths (either may be empty). `title` (bold) and `subtitle` (the line
/// below it) are escaped for XML.
std::string fig4Svg(const std::vector<runtime::PathStep>& ft,
                    const std::vector<runtime::PathStep>& ji, const std::string& title,
                    const std::string& subtitle, const Fig4Missing& missing = {});

}  // namespace lc::cli
