#pragma once
// Text pieces shared by the hand-written SVG figures (src/svg/fig4_svg.cc, src/svg/slice_svg.cc,
// src/svg/time_svg.cc).

#include <string>
#include <vector>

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

/// A round tick spacing (1, 2 or 5 times a power of ten) giving about 5-10 ticks over span.
double roundTickStep(double span);

/// A round tick spacing for an angle axis spanning `span_deg` degrees: the smallest of 1, 2,
/// 5, 10, 15, 30, 45, 90, 180 giving at most 7 ticks (a full turn: every 90 deg).
double roundDegreeStep(double span_deg);

/// Red (0) -> yellow (T/2) -> green (T), as "#rrggbb": the colour scale spans [0, horizon T]
/// (L_w ranges over [0, T], docs/semantics.md 2).
std::string lwColour(double lw, double horizon);

/// The L_w legend of the cell pictures at (x, top): the colour ramp over [0, horizon] and the
/// swatches for an inside cell without a fault (`no_fault`), unknown and outside cells.
std::string lwLegend(double x, double top, double horizon, const std::string& no_fault);

}  // namespace lc::cli
