#include "src/svg/slice_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "src/svg/svg_text.h"

namespace lc::cli {

namespace {

constexpr double kPlot = 480;  // the longer side of the cell grid, px
constexpr double kLeft = 80, kTop = 60, kRight = 230, kBottom = 60;

}  // namespace

std::pair<int, int> sliceAxes(const runtime::CellTable& table, std::span<const double> Lw,
                              const std::vector<runtime::PathStep>& ft) {
  const runtime::Lattice& lat = table.lattice;
  const int n = lat.dims();
  // Score per joint: how much L_w changes along the lattice line through the start cell
  // (sum of |steps|, outside cells counted as 0), then how far the path moves along it.
  std::vector<int32_t> x(static_cast<std::size_t>(n));
  lat.coords(ft.front().cell, x);
  std::vector<std::pair<double, int>> score(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    std::vector<int32_t> y = x;
    double variation = 0, prev = NAN;
    for (int k = 0; k < lat.axis(j).count; ++k) {
      y[static_cast<std::size_t>(j)] = k;
      const runtime::CellId c = lat.id(y);
      const double v = table.inside(c) && !std::isnan(Lw[c]) ? Lw[c] : 0.0;
      if (!std::isnan(prev)) variation += std::abs(v - prev);
      prev = v;
    }
    int lo = 1 << 30, hi = -1;
    for (const runtime::PathStep& st : ft) {
      lo = std::min(lo, lat.coord(st.cell, j));
      hi = std::max(hi, lat.coord(st.cell, j));
    }
    score[static_cast<std::size_t>(j)] = {variation, hi - lo};
  }
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) order[static_cast<std::size_t>(j)] = j;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return score[static_cast<std::size_t>(a)] > score[static_cast<std::size_t>(b)];
  });
  return {std::min(order[0], order[1]), std::max(order[0], order[1])};
}

namespace {

/// The picture's frame: joint a left to right, joint b bottom to top, the grid at (kLeft, top).
struct SliceFrame {
  const runtime::Lattice& lat;
  int a, b, na, nb;
  double cell, top;
  double w() const { return na * cell; }
  double h() const { return nb * cell; }
  double px(double xa) const { return kLeft + xa * cell; }
  double py(double xb) const { return top + h() - xb * cell; }
  double cx(runtime::CellId c) const { return px(lat.coord(c, a) + 0.5); }
  double cy(runtime::CellId c) const { return py(lat.coord(c, b) + 0.5); }
};

/// "name = value deg" of every joint the slice fixes (at the start cell's centre, from the
/// index: round values stay round).
std::string fixedJoints(const runtime::CompiledSpec& spec, const SliceFrame& f,
                        runtime::CellId start) {
  std::string fixed;
  std::vector<double> deg(static_cast<std::size_t>(f.lat.dims()));
  f.lat.centreDeg(start, deg);
  for (int j = 0; j < f.lat.dims(); ++j) {
    if (j == f.a || j == f.b) continue;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%s = %.4g deg", fixed.empty() ? "" : ", ",
                  spec.joints[static_cast<std::size_t>(j)].name.c_str(),
                  deg[static_cast<std::size_t>(j)]);
    fixed += buf;
  }
  return fixed;
}

/// The subtitle's lines (wrapped to the picture's width) and, without a path, the reason.
std::vector<std::pair<std::string, bool>> sliceSubtitle(const std::string& chosen,
                                                        const std::string& fixed,
                                                        const std::string* why, double width) {
  const std::string where =
      fixed.empty() ? std::string("all cells") : "other joints at the start cell's: " + fixed;
  const std::string text =
      chosen + "; " +
      (why != nullptr
           ? where + "; the start cell: blue circle"
           : where + (fixed.empty() ? "; FT path in blue" : "; FT path projected, in blue"));
  std::vector<std::pair<std::string, bool>> lines;
  const auto chars = static_cast<std::size_t>(std::max(40.0, (width - 24) / 6.6));
  for (const std::string& line : wrapWords(text, chars)) lines.push_back({line, false});
  if (why == nullptr) return lines;
  const std::vector<std::string> why_lines = wrapWords(*why, 120);
  for (std::size_t i = 0; i < why_lines.size() && i < 3; ++i) {
    lines.push_back({why_lines[i] + (i == 2 && why_lines.size() > 3 ? " ..." : ""), true});
  }
  return lines;
}

/// The cells of the slice; false when a stop was requested on the way.
bool sliceCells(std::ostringstream& o, const SliceFrame& f, const runtime::CellTable& table,
                std::span<const double> Lw, double horizon, runtime::CellId start,
                const runtime::RunControl* control) {
  std::vector<int32_t> x(static_cast<std::size_t>(f.lat.dims()));
  f.lat.coords(start, x);
  o << "<g class=\"cells\">\n";
  for (int ib = 0; ib < f.nb; ++ib) {
    if (control != nullptr && control->stopRequested()) return false;
    for (int ia = 0; ia < f.na; ++ia) {
      x[static_cast<std::size_t>(f.a)] = ia;
      x[static_cast<std::size_t>(f.b)] = ib;
      const runtime::CellId c = f.lat.id(x);
      std::string fill = verdictFill(table.status[c]);
      if (table.status[c] == runtime::CellStatus::kInside) {
        fill = std::isnan(Lw[c]) ? "#8fb8de" : lwColour(Lw[c], horizon);
      }
      o << svgf("<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" ", f.px(ia),
                f.py(ib + 1), f.cell, f.cell)
        << "fill=\"" << fill << "\"/>\n";
    }
  }
  o << "</g>\n";
  return true;
}

/// The axes: degrees at round values, placed where that angle falls in the cell grid; a
/// continuous joint's axis wraps (its two ends are the same angle).
void sliceAxesText(std::ostringstream& o, const runtime::CompiledSpec& spec, const SliceFrame& f) {
  for (const bool horizontal : {true, false}) {
    const int j = horizontal ? f.a : f.b, n = horizontal ? f.na : f.nb;
    const double lo = f.lat.planeDeg(j, f.lat.axis(j).k0),
                 hi = f.lat.planeDeg(j, f.lat.axis(j).k0 + n);
    for (double deg : axisTicks(lo, hi, 7, true)) {
      const double at = (deg - lo) / (hi - lo) * n;
      o << (horizontal ? svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n",
                              f.px(at), f.top + f.h() + 16, deg)
                       : svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n",
                              kLeft - 6, f.py(at) + 4, deg));
    }
  }
  const auto label = [&](int j) {
    return escapeXml(spec.joints[static_cast<std::size_t>(j)].name +
                     (f.lat.axis(j).wraps ? " (deg, continuous: the ends meet)" : " (deg)"));
  };
  const double mid = f.top + f.h() / 2;
  o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", kLeft + f.w() / 2,
            f.top + f.h() + 40)
    << label(f.a) << "</text>\n"
    << svgf(
           "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" transform=\"rotate(-90 %.1f "
           "%.1f)\">",
           kLeft - 50, mid, kLeft - 50, mid)
    << label(f.b) << "</text>\n";
}

/// The FT path, projected. A step across the seam of a continuous joint (docs/semantics.md 3)
/// leaves the picture on one side and comes back on the other: the line is cut there into two
/// half steps to the borders, not drawn across the whole grid.
void slicePath(std::ostringstream& o, const SliceFrame& f,
               const std::vector<runtime::PathStep>& ft) {
  const auto seamStep = [&](int j, int32_t from, int32_t to) {
    return f.lat.axis(j).wraps && std::abs(from - to) > 1 ? (from == 0 ? -1 : +1) : 0;
  };
  o << "<polyline class=\"path\" points=\"";
  for (std::size_t i = 0; i < ft.size(); ++i) {
    const runtime::CellId c = ft[i].cell;
    o << svgf("%.2f,%.2f ", f.cx(c), f.cy(c));
    if (i + 1 == ft.size()) break;
    const runtime::CellId next = ft[i + 1].cell;
    const int sa = seamStep(f.a, f.lat.coord(c, f.a), f.lat.coord(next, f.a));
    const int sb = seamStep(f.b, f.lat.coord(c, f.b), f.lat.coord(next, f.b));
    if (sa == 0 && sb == 0) continue;
    o << svgf("%.2f,%.2f", f.cx(c) + 0.5 * sa * f.cell, f.cy(c) - 0.5 * sb * f.cell) << "\"/>\n"
      << "<polyline class=\"path\" points=\""
      << svgf("%.2f,%.2f ", f.cx(next) - 0.5 * sa * f.cell, f.cy(next) + 0.5 * sb * f.cell);
  }
  o << "\"/>\n";
}

/// Whether cell c lies on the slice through `start` (the same index on every fixed joint).
bool onSlice(const SliceFrame& f, runtime::CellId c, runtime::CellId start) {
  for (int j = 0; j < f.lat.dims(); ++j) {
    if (j != f.a && j != f.b && f.lat.coord(c, j) != f.lat.coord(start, j)) return false;
  }
  return true;
}

const char* const kStartMark = "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"5\" fill=\"#1f5fbf\"/>\n";
const char* const kEndMark =
    "<rect x=\"%.2f\" y=\"%.2f\" width=\"10\" height=\"10\" fill=\"#1f5fbf\"/>\n";
const char* const kOffMark = "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"4\" class=\"off\"/>\n";

/// The path's marks (start, end, a ring on every step off the slice) and their legend under
/// the L_w legend at (x, y); the legend names only the marks drawn.
void pathMarks(std::ostringstream& o, const SliceFrame& f, const std::vector<runtime::PathStep>& ft,
               double x, double y) {
  bool any_off = false;
  for (const runtime::PathStep& st : ft) {
    if (onSlice(f, st.cell, ft.front().cell)) continue;
    o << svgf(kOffMark, f.cx(st.cell), f.cy(st.cell));
    any_off = true;
  }
  o << svgf(kStartMark, f.cx(ft.front().cell), f.cy(ft.front().cell))
    << svgf(kEndMark, f.cx(ft.back().cell) - 5, f.cy(ft.back().cell) - 5);
  o << svgf(kStartMark, x + 9, y)
    << svgf("<text x=\"%.1f\" y=\"%.1f\">FT start</text>\n", x + 24, y + 4);
  o << svgf(kEndMark, x + 4, y + 17)
    << svgf("<text x=\"%.1f\" y=\"%.1f\">FT end</text>\n", x + 24, y + 26);
  if (!any_off) return;
  o << svgf(kOffMark, x + 9, y + 44)
    << svgf("<text x=\"%.1f\" y=\"%.1f\">FT step off this slice</text>\n", x + 24, y + 48)
    << svgf("<text x=\"%.1f\" y=\"%.1f\" class=\"missing\">(another joint differs)</text>\n",
            x + 24, y + 62);
}

/// The figure; with `why` (no FT path) `ft` is the start cell alone, drawn as the start only.
std::string drawSlice(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                      std::span<const double> Lw, const std::vector<runtime::PathStep>& ft,
                      const std::string* why, std::pair<int, int> axes, const std::string& chosen,
                      const runtime::RunControl* control) {
  const runtime::Lattice& lat = table.lattice;
  const auto [a, b] = axes;
  const int na = lat.axis(a).count, nb = lat.axis(b).count;
  SliceFrame f{lat, a, b, na, nb, kPlot / std::max(na, nb), kTop};
  const double width = kLeft + f.w() + kRight;
  const auto lines = sliceSubtitle(chosen, fixedJoints(spec, f, ft.front().cell), why, width);
  // Lines past the first push the grid down; the legend (ramp, swatches, marks) needs 340 px.
  f.top = kTop + 14.0 * static_cast<double>(lines.size() - 1);
  const double height = f.top + std::max(f.h() + kBottom, kLegendHeight + 90);
  std::ostringstream o;
  o << svgStart(width, height,
                ".cells rect { stroke: white; stroke-width: 0.5; }\n"
                ".path { fill: none; stroke: #1f5fbf; stroke-width: 2.5; }\n"
                ".off { fill: white; stroke: #1f5fbf; stroke-width: 2; }\n"
                ".missing { font-size: 11px; fill: #666; }\n")
    << "<text x=\"12\" y=\"20\" class=\"title\">"
    << escapeXml(spec.name + ": worst-case longevity L_w on a slice") << "</text>\n";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    o << svgf("<text x=\"12\" y=\"%.1f\"", 38 + 14.0 * static_cast<double>(i))
      << (lines[i].second ? " class=\"missing\">" : ">") << escapeXml(lines[i].first)
      << "</text>\n";
  }
  if (!sliceCells(o, f, table, Lw, spec.horizon, ft.front().cell, control)) return "";
  sliceAxesText(o, spec, f);
  const double legend_x = kLeft + f.w() + 30;
  if (why != nullptr) {
    o << svgf(kStartMark, f.cx(ft.front().cell), f.cy(ft.front().cell));
  } else {
    slicePath(o, f, ft);
    pathMarks(o, f, ft, legend_x, f.top + kLegendHeight + 12);
  }
  o << lwLegend(legend_x, f.top, spec.horizon, "inside, no fault applies") << "</svg>\n";
  return o.str();
}

}  // namespace

std::string sliceSvg(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                     std::span<const double> Lw, const std::vector<runtime::PathStep>& ft,
                     std::pair<int, int> axes, const std::string& chosen,
                     const runtime::RunControl* control) {
  return drawSlice(spec, table, Lw, ft, nullptr, axes, chosen, control);
}

std::string sliceSvgWithoutPath(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                                std::span<const double> Lw, runtime::CellId start,
                                const std::string& why, std::pair<int, int> axes,
                                const std::string& chosen, const runtime::RunControl* control) {
  runtime::PathStep s;
  s.cell = start;
  return drawSlice(spec, table, Lw, {s}, &why, axes, chosen, control);
}

}  // namespace lc::cli
