#pragma once
// Text pieces shared by the hand-written SVG figures (src/fig4_svg.cc, src/slice_svg.cc).

#include <string>

namespace lc::cli {

/// s with & < > " escaped for XML text and attributes.
std::string escapeXml(const std::string& s);

/// printf-style formatting of up to four numbers into an SVG element (at most 199 characters).
std::string svgf(const char* format, double a, double b = 0, double c = 0, double d = 0);

}  // namespace lc::cli
