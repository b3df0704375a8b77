#pragma once
// Text pieces shared by the hand-written SVG figures (src/svg/fig4_svg.cc, src/svg/slice_svg.cc,
// src/svg/time_svg.cc).

#include <string>
#include <vector>

#include "runtime/cells/cell_table.h"

namespace lc::cli {

/// s with & < > " escaped for XML text and attributes.
std::string escapeXml(const std::string& s);

/// printf-style formatting of up to four numbers into an SVG element (at most 199 characters).
std::string svgf(const char* format, double a, double b = 0, double c = 0, double d = 0);

/// The XML declaration, the <svg> element of that size, the common text styles plus `style`
/// (CSS rules, each ending in a newline) and a white background.
std::string svgStart(double width, double height, const std::string& style);

/// The words of `text` in lines of at most `width` characters (a longer word stands alone).
std::vector<std::string> wrapWords(const std::string& text, std::size_t width);

/// The ticks of an axis from lo to hi: the multiples of one round step that lie in [lo, hi],
/// the smallest step giving at most `max_ticks` of them. Decimal steps are 1, 2 or 5 times a
/// power of ten; an angle axis (`degrees`, spanning at least a degree) steps by 1, 2, 5, 10,
/// 15, 30, 45, 90, 180 or 360 deg before it falls back to decimal steps. Every axis of every
/// picture takes its ticks here, so no axis range (a horizon of 1e9, a span of 5e-324) gives
/// more than `max_ticks` ticks; an empty or non-finite range gives its finite ends.
std::vector<double> axisTicks(double lo, double hi, int max_ticks, bool degrees = false);

/// Red (0) -> yellow (T/2) -> green (T), as "#rrggbb": the colour scale spans [0, horizon T]
/// (L_w ranges over [0, T], docs/semantics.md 2).
std::string lwColour(double lw, double horizon);

/// The fill of a cell that is not inside, by its verdict (docs/semantics.md 3).
const char* verdictFill(runtime::CellStatus s);

/// The L_w legend of the cell pictures at (x, top): the colour ramp over [0, horizon] and the
/// swatches for an inside cell without a fault (`no_fault`) and for the mixed, unknown and
/// outside cells; kLegendHeight px tall.
std::string lwLegend(double x, double top, double horizon, const std::string& no_fault);
inline constexpr double kLegendHeight = 11 * 16 + 20 + 4 * 22;

}  // namespace lc::cli
