#include "src/svg/time_svg.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "src/svg/fig4_svg.h"
#include "src/svg/svg_text.h"

namespace lc::cli {

namespace {

constexpr double kPlotW = 600, kPlotH = 360;  // the cell grid, px
constexpr double kLeft = 80, kTop = 60, kRight = 230, kBottom = 60;

/// The q-cell time.svg's column k is taken through: the FT path's cell of slice k (its last
/// cell after its last slice), else the start's snapped cell, else cell 0.
runtime::CellId referenceCell(const TimeRun& r, int k) {
  const auto& ft = r.paths.ft;
  for (auto it = ft.rbegin(); it != ft.rend(); ++it) {
    if (it->k <= k && it->cell != runtime::kNoCell) return it->cell;
  }
  if (!ft.empty() && ft.front().cell != runtime::kNoCell) return ft.front().cell;
  if (r.paths.start_snap.cell != runtime::kNoCell) return r.paths.start_snap.cell;
  return 0;
}

}  // namespace

std::string timeFig4Svg(const runtime::CompiledSpec& spec, const TimeRun& r) {
  auto series = [](const std::vector<runtime::TimeStep>& steps) {
    Fig4Series s;
    for (const runtime::TimeStep& st : steps) {
      s.x.push_back(0.5 * (st.t_lo + st.t_hi));
      s.util.push_back(st.U);
      s.Lw.push_back(st.Lw);
    }
    return s;
  };
  return fig4Svg(series(r.paths.ft), series(r.paths.ji),
                 Fig4Axis{"t (each point: the middle of its slice)", "U", 0, r.table.horizon, false},
                 spec.name,
                 "U and worst-case longevity L_w along the FT and JI paths, against time "
                 "(cf. paper Fig. 4)",
                 {r.paths.has_ft ? "" : r.paths.ft_message,
                  r.paths.has_ji ? "" : "the spec has no `baseline joint_interpolated`"});
}

int timeSvgJoint(const runtime::TimeTable& table, const runtime::TimePathsResult& paths) {
  const runtime::Lattice& lat = table.lattice;
  int best = 0, best_score = -1;
  for (int j = 0; j < lat.dims(); ++j) {
    int score = 0;
    if (!paths.ft.empty()) {
      for (std::size_t i = 1; i < paths.ft.size(); ++i) {
        score += std::abs(lat.coord(paths.ft[i].cell, j) - lat.coord(paths.ft[i - 1].cell, j));
      }
    } else {
      score = lat.axis(j).count;
    }
    if (score > best_score) {
      best = j;
      best_score = score;
    }
  }
  return best;
}

std::string timeSvg(const runtime::CompiledSpec& spec, const TimeRun& r) {
  const runtime::TimeTable& t = r.table;
  const runtime::Lattice& lat = t.lattice;
  const int j = timeSvgJoint(t, r.paths);
  const int nj = lat.axis(j).count, nt = t.n_t;
  const double cw = kPlotW / nt, ch = kPlotH / std::max(nj, 1);
  const double width = kLeft + kPlotW + kRight, height = kTop + kPlotH + kBottom;
  auto px = [&](double slices) { return kLeft + slices * cw; };
  auto py = [&](double cells) { return kTop + kPlotH - cells * ch; };
  // A joint angle (radians) as a position in cells along joint j, clamped to the picture.
  auto cellsOf = [&](double q) {
    const runtime::LatticeAxis& ax = lat.axis(j);
    return std::clamp((q - ax.lo) / ax.width, 0.0, static_cast<double>(nj));
  };
  const std::string& jname = spec.joints[static_cast<std::size_t>(j)].name;

  std::ostringstream o;
  o << svgStart(width, height,
                ".cells rect { stroke: white; stroke-width: 0.3; }\n"
                ".ft { fill: none; stroke: #1f5fbf; stroke-width: 2.5; }\n"
                ".ji { fill: none; stroke: #c0392b; stroke-width: 2; stroke-dasharray: 6 4; }\n")
    << "<text x=\"12\" y=\"20\" class=\"title\">"
    << escapeXml(spec.name + ": " + jname + " against time, worst-case longevity L_w") << "</text>\n"
    << "<text x=\"12\" y=\"38\">"
    << escapeXml(std::string("each column: the slice's cells that share the FT path's cell in "
                             "every other joint; ") +
                 (r.paths.ft.empty() ? "no FT path (" + r.paths.ft_message + ")" : "FT path in blue") +
                 (r.paths.has_ji ? ", JI baseline dashed red (x: violates the task)" : ""))
    << "</text>\n";
  o << "<g class=\"cells\">\n";
  std::vector<int32_t> x(static_cast<std::size_t>(lat.dims()));
  for (int k = 0; k < nt; ++k) {
    lat.coords(referenceCell(r, k), x);
    for (int i = 0; i < nj; ++i) {
      x[static_cast<std::size_t>(j)] = i;
      const runtime::StId s = t.id(lat.id(x), k);
      std::string fill = "#dddddd";  // outside
      if (t.status[s] == runtime::CellStatus::kUnknown) fill = "#9e9e9e";
      if (t.status[s] == runtime::CellStatus::kInside) {
        fill = r.rec.faults.empty() ? "#8fb8de"
                                    : lwColour(runtime::sliceEnd(t, r.rec.lw_last[s]), t.horizon);
      }
      o << svgf("<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" ", px(k), py(i + 1),
                cw, ch)
        << "fill=\"" << fill << "\"/>\n";
    }
  }
  o << "</g>\n";
  // Axes: time at round numbers, joint edges in degrees (about 6 ticks each).
  const double t_step = roundTickStep(t.horizon);
  for (int i = 0; i * t_step <= t.horizon * (1 + 1e-9); ++i) {
    o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n",
              px(i * t_step / t.tau()), kTop + kPlotH + 16, i * t_step);
  }
  const int every_q = std::max(1, nj / 6);
  for (int i = 0; i <= nj; i += every_q) {
    o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.4g</text>\n", kLeft - 6,
              py(i) + 4, lat.planeDeg(j, lat.axis(j).k0 + i));
  }
  o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">t</text>\n", kLeft + kPlotW / 2,
            kTop + kPlotH + 40)
    << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" transform=\"rotate(-90 %.1f %.1f)\">",
            kLeft - 50, kTop + kPlotH / 2, kLeft - 50, kTop + kPlotH / 2)
    << escapeXml(jname + " (deg)") << "</text>\n";
  // The FT path: its cell centres, one per slice.
  if (!r.paths.ft.empty()) {
    o << "<polyline class=\"ft\" points=\"";
    for (const runtime::TimeStep& s : r.paths.ft) {
      o << svgf("%.2f,%.2f ", px(s.k + 0.5), py(lat.coord(s.cell, j) + 0.5));
    }
    o << "\"/>\n";
    const runtime::TimeStep& first = r.paths.ft.front();
    o << svgf("<circle cx=\"%.2f\" cy=\"%.2f\" r=\"5\" fill=\"#1f5fbf\"/>\n", px(first.k + 0.5),
              py(lat.coord(first.cell, j) + 0.5));
  }
  // The JI baseline: its samples (q at the middle of each slice).
  if (r.paths.has_ji && !r.paths.ji.empty()) {
    o << "<polyline class=\"ji\" points=\"";
    for (const runtime::TimeStep& s : r.paths.ji) {
      o << svgf("%.2f,%.2f ", px(s.t / t.tau()), py(cellsOf(s.q[static_cast<std::size_t>(j)])));
    }
    o << "\"/>\n";
    for (const runtime::TimeStep& s : r.paths.ji) {
      if (!s.violates) continue;
      const double cx = px(s.t / t.tau()), cy = py(cellsOf(s.q[static_cast<std::size_t>(j)]));
      o << svgf("<path d=\"M %.2f %.2f l 8 8 m -8 0 l 8 -8\" ", cx - 4, cy - 4)
        << "stroke=\"#c0392b\" stroke-width=\"2\"/>\n";
    }
  }
  o << lwLegend(kLeft + kPlotW + 30, kTop, t.horizon, "inside, no fault");
  o << "</svg>\n";
  return o.str();
}

}  // namespace lc::cli
