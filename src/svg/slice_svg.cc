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

/// The figure; with `why` (no FT path) `ft` is the start cell alone, drawn as the start only.
std::string drawSlice(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                      std::span<const double> Lw, const std::vector<runtime::PathStep>& ft,
                      const std::string* why, std::pair<int, int> axes, const std::string& chosen) {
  const runtime::Lattice& lat = table.lattice;
  const auto [a, b] = axes;
  const int na = lat.axis(a).count, nb = lat.axis(b).count;
  const double cell = kPlot / std::max(na, nb);
  const double w = na * cell, h = nb * cell;
  // Without a path the reason takes up to three lines under the subtitle: the grid moves down.
  const std::vector<std::string> why_lines = why != nullptr ? wrapWords(*why, 120) : std::vector<std::string>{};
  const double top = kTop + 12.0 * static_cast<double>(std::min<std::size_t>(why_lines.size(), 3));
  const double width = kLeft + w + kRight, height = top + h + kBottom;
  // Joint a runs left to right, joint b bottom to top.
  auto px = [&](double xa) { return kLeft + xa * cell; };
  auto py = [&](double xb) { return top + h - xb * cell; };

  std::vector<int32_t> x(static_cast<std::size_t>(lat.dims()));
  lat.coords(ft.front().cell, x);
  std::ostringstream o;
  o << svgStart(width, height,
                ".cells rect { stroke: white; stroke-width: 0.5; }\n"
                ".path { fill: none; stroke: #1f5fbf; stroke-width: 2.5; }\n"
                ".missing { font-size: 11px; fill: #666; }\n");
  std::string fixed;
  std::vector<double> start_deg(static_cast<std::size_t>(lat.dims()));
  lat.centreDeg(ft.front().cell, start_deg);  // degrees from the index: round values stay round
  for (int j = 0; j < lat.dims(); ++j) {
    if (j == a || j == b) continue;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%s = %.4g deg", fixed.empty() ? "" : ", ",
                  spec.joints[static_cast<std::size_t>(j)].name.c_str(),
                  start_deg[static_cast<std::size_t>(j)]);
    fixed += buf;
  }
  o << "<text x=\"12\" y=\"20\" class=\"title\">" << escapeXml(spec.name + ": worst-case longevity L_w on a slice") << "</text>\n";
  if (why == nullptr) {
    o << "<text x=\"12\" y=\"38\">"
      << escapeXml(chosen + "; " +
                   (fixed.empty() ? "all cells; FT path in blue (start: circle, end: square)"
                                  : "other joints at the start cell's: " + fixed +
                                        "; FT path projected, in blue"))
      << "</text>\n";
  } else {  // no path to draw or name in a legend: say why instead
    o << "<text x=\"12\" y=\"38\">"
      << escapeXml(chosen + "; " +
                   (fixed.empty() ? std::string("all cells") : "other joints at the start cell's: " + fixed) +
                   "; the start cell: blue circle")
      << "</text>\n";
    for (std::size_t i = 0; i < why_lines.size() && i < 3; ++i) {
      o << svgf("<text x=\"12\" y=\"%.1f\" class=\"missing\">", 54 + 12.0 * static_cast<double>(i))
        << escapeXml(why_lines[i] + (i == 2 && why_lines.size() > 3 ? " ..." : "")) << "</text>\n";
    }
  }
  o << "<g class=\"cells\">\n";
  for (int ib = 0; ib < nb; ++ib) {
    for (int ia = 0; ia < na; ++ia) {
      x[static_cast<std::size_t>(a)] = ia;
      x[static_cast<std::size_t>(b)] = ib;
      const runtime::CellId c = lat.id(x);
      std::string fill = "#dddddd";  // outside
      if (table.status[c] == runtime::CellStatus::kUnknown) fill = "#9e9e9e";
      if (table.status[c] == runtime::CellStatus::kInside) {
        fill = std::isnan(Lw[c]) ? "#8fb8de" : lwColour(Lw[c], spec.horizon);
      }
      o << svgf("<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" ", px(ia), py(ib + 1), cell,
               cell)
        << "fill=\"" << fill << "\"/>\n";
    }
  }
  o << "</g>\n";
  // Axes: degrees at round numbers (roundDegreeStep over the axis' span), placed where that
  // angle falls in the cell grid.
  auto ticks = [&](int j, int n, bool horizontal) {
    const runtime::LatticeAxis& ax = lat.axis(j);
    const double lo = lat.planeDeg(j, ax.k0), hi = lat.planeDeg(j, ax.k0 + n);
    const double step = roundDegreeStep(hi - lo);
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; ++k) {
      const double deg = k * step + 0.0;  // + 0.0: 0, not -0
      const double at = (deg - lo) / (hi - lo) * n;
      if (horizontal) {
        o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", px(at),
                 top + h + 16, deg);
      } else {
        o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n", kLeft - 6,
                 py(at) + 4, deg);
      }
    }
  };
  // A continuous joint's axis wraps: its two ends are the same angle.
  const auto axisUnit = [&](int j) {
    return std::string(lat.axis(j).wraps ? " (deg, continuous: the ends meet)" : " (deg)");
  };
  ticks(a, na, true);
  ticks(b, nb, false);
  o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", kLeft + w / 2, top + h + 40)
    << escapeXml(spec.joints[static_cast<std::size_t>(a)].name + axisUnit(a)) << "</text>\n"
    << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" transform=\"rotate(-90 %.1f %.1f)\">",
           kLeft - 50, top + h / 2, kLeft - 50, top + h / 2)
    << escapeXml(spec.joints[static_cast<std::size_t>(b)].name + axisUnit(b)) << "</text>\n";
  // The FT path, projected. A step across the seam of a continuous joint (docs/semantics.md 3)
  // leaves the picture on one side and comes back on the other: the line is cut there into
  // two half steps to the borders, not drawn across the whole grid.
  const auto seamStep = [&](int j, int32_t from, int32_t to) {
    return lat.axis(j).wraps && std::abs(from - to) > 1 ? (from == 0 ? -1 : +1) : 0;
  };
  const runtime::PathStep& first = ft.front();
  const runtime::PathStep& last = ft.back();
  const std::string start_mark =
      svgf("<circle cx=\"%.2f\" cy=\"%.2f\" r=\"5\" fill=\"#1f5fbf\"/>\n",
           px(lat.coord(first.cell, a) + 0.5), py(lat.coord(first.cell, b) + 0.5));
  if (why != nullptr) {
    o << start_mark;
    o << lwLegend(kLeft + w + 30, top, spec.horizon, "inside, no fault applies");
    o << "</svg>\n";
    return o.str();
  }
  o << "<polyline class=\"path\" points=\"";
  for (std::size_t i = 0; i < ft.size(); ++i) {
    const double xa = lat.coord(ft[i].cell, a) + 0.5, xb = lat.coord(ft[i].cell, b) + 0.5;
    o << svgf("%.2f,%.2f ", px(xa), py(xb));
    if (i + 1 == ft.size()) break;
    const int sa = seamStep(a, lat.coord(ft[i].cell, a), lat.coord(ft[i + 1].cell, a));
    const int sb = seamStep(b, lat.coord(ft[i].cell, b), lat.coord(ft[i + 1].cell, b));
    if (sa == 0 && sb == 0) continue;
    const double next_a = lat.coord(ft[i + 1].cell, a) + 0.5;
    const double next_b = lat.coord(ft[i + 1].cell, b) + 0.5;
    o << svgf("%.2f,%.2f", px(xa + 0.5 * sa), py(xb + 0.5 * sb)) << "\"/>\n"
      << "<polyline class=\"path\" points=\""
      << svgf("%.2f,%.2f ", px(next_a - 0.5 * sa), py(next_b - 0.5 * sb));
  }
  o << "\"/>\n" << start_mark;
  o << svgf("<rect x=\"%.2f\" y=\"%.2f\" width=\"10\" height=\"10\" fill=\"#1f5fbf\"/>\n",
           px(lat.coord(last.cell, a) + 0.5) - 5, py(lat.coord(last.cell, b) + 0.5) - 5);
  o << lwLegend(kLeft + w + 30, top, spec.horizon, "inside, no fault applies");
  o << "</svg>\n";
  return o.str();
}

}  // namespace

std::string sliceSvg(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                     std::span<const double> Lw, const std::vector<runtime::PathStep>& ft,
                     std::pair<int, int> axes, const std::string& chosen) {
  return drawSlice(spec, table, Lw, ft, nullptr, axes, chosen);
}

std::string sliceSvgWithoutPath(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                                std::span<const double> Lw, runtime::CellId start,
                                const std::string& why, std::pair<int, int> axes,
                                const std::string& chosen) {
  runtime::PathStep s;
  s.cell = start;
  return drawSlice(spec, table, Lw, {s}, &why, axes, chosen);
}

}  // namespace lc::cli
