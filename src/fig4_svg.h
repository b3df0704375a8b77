#pragma once
// fig4.svg: utility and worst-case longevity against path step for the FT and JI paths, like
// the paper's Fig. 4. Plain SVG 1.1 written by hand (axes, ticks, grid, legend), readable in
// any browser.

#include <string>
#include <vector>

#include "runtime/paths/ft_paths.h"

namespace lc::cli {

/// The figure for two paths (either may be empty). `title` (bold) and `subtitle` (the line
/// below it) are escaped for XML.
std::string fig4Svg(const std::vector<runtime::PathStep>& ft,
                    const std::vector<runtime::PathStep>& ji, const std::string& title,
                    const std::string& subtitle);

}  // namespace lc::cli
