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
  return fig4Svg(
      series(r.paths.ft), series(r.paths.ji),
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

namespace {

/// The picture's frame: joint j's cells against the slices.
struct TimeFrame {
  const runtime::Lattice& lat;
  int j, nj, nt;
  double cw, ch;
  double px(double slices) const { return kLeft + slices * cw; }
  double py(double cells) const { return kTop + kPlotH - cells * ch; }
  /// A joint angle (radians) as a position in cells along joint j, clamped to the picture.
  double cellsOf(double q) const {
    const runtime::LatticeAxis& ax = lat.axis(j);
    return std::clamp((q - ax.lo) / ax.width, 0.0, static_cast<double>(nj));
  }
};

void timeTitle(std::ostringstream& o, const runtime::CompiledSpec& spec, const TimeRun& r,
               const std::string& jname) {
  o << "<text x=\"12\" y=\"20\" class=\"title\">"
    << escapeXml(spec.name + ": " + jname + " against time, worst-case longevity L_w")
    << "</text>\n"
    << "<text x=\"12\" y=\"38\">"
    << escapeXml(
           std::string("each column: the slice's cells that share the FT path's cell in "
                       "every other joint; ") +
           (r.paths.ft.empty() ? "no FT path (" + r.paths.ft_message + ")" : "FT path in blue") +
           (r.paths.has_ji ? ", JI baseline dashed red (x: violates the task)" : ""))
    << "</text>\n";
}

/// The cells, one column per slice; false when a stop was requested on the way.
bool timeCells(std::ostringstream& o, const TimeFrame& f, const TimeRun& r,
               const runtime::RunControl* control) {
  const runtime::TimeTable& t = r.table;
  o << "<g class=\"cells\">\n";
  std::vector<int32_t> x(static_cast<std::size_t>(f.lat.dims()));
  for (int k = 0; k < f.nt; ++k) {
    if (control != nullptr && control->stopRequested()) return false;
    f.lat.coords(referenceCell(r, k), x);
    for (int i = 0; i < f.nj; ++i) {
      x[static_cast<std::size_t>(f.j)] = i;
      const runtime::StId s = t.id(f.lat.id(x), k);
      std::string fill = verdictFill(t.status[s]);
      if (t.status[s] == runtime::CellStatus::kInside) {
        fill = r.rec.faults.empty() ? "#8fb8de"
                                    : lwColour(runtime::sliceEnd(t, r.rec.lw_last[s]), t.horizon);
      }
      o << svgf("<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" ", f.px(k), f.py(i + 1),
                f.cw, f.ch)
        << "fill=\"" << fill << "\"/>\n";
    }
  }
  o << "</g>\n";
  return true;
}

/// The axes: time and joint j's degrees at round values, each placed where it falls.
void timeAxes(std::ostringstream& o, const TimeFrame& f, const runtime::TimeTable& t,
              const std::string& jname) {
  for (double v : axisTicks(0, t.horizon, 9)) {
    o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", f.px(v / t.tau()),
              kTop + kPlotH + 16, v);
  }
  const double lo = f.lat.planeDeg(f.j, f.lat.axis(f.j).k0);
  const double hi = f.lat.planeDeg(f.j, f.lat.axis(f.j).k0 + f.nj);
  for (double deg : axisTicks(lo, hi, 7, true)) {
    o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n", kLeft - 6,
              f.py((deg - lo) / (hi - lo) * f.nj) + 4, deg);
  }
  o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">t</text>\n", kLeft + kPlotW / 2,
            kTop + kPlotH + 40)
    << svgf(
           "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" transform=\"rotate(-90 %.1f "
           "%.1f)\">",
           kLeft - 50, kTop + kPlotH / 2, kLeft - 50, kTop + kPlotH / 2)
    << escapeXml(jname + " (deg)") << "</text>\n";
}

/// The FT path (its cell centres, one per slice) and the JI baseline (its samples: q at the
/// middle of each slice, a cross where a sample violates the task).
void timePaths(std::ostringstream& o, const TimeFrame& f, const TimeRun& r) {
  const std::size_t j = static_cast<std::size_t>(f.j);
  if (!r.paths.ft.empty()) {
    o << "<polyline class=\"ft\" points=\"";
    for (const runtime::TimeStep& s : r.paths.ft) {
      o << svgf("%.2f,%.2f ", f.px(s.k + 0.5), f.py(f.lat.coord(s.cell, f.j) + 0.5));
    }
    o << "\"/>\n";
    const runtime::TimeStep& first = r.paths.ft.front();
    o << svgf("<circle cx=\"%.2f\" cy=\"%.2f\" r=\"5\" fill=\"#1f5fbf\"/>\n", f.px(first.k + 0.5),
              f.py(f.lat.coord(first.cell, f.j) + 0.5));
  }
  if (!r.paths.has_ji || r.paths.ji.empty()) return;
  const double tau = r.table.tau();
  o << "<polyline class=\"ji\" points=\"";
  for (const runtime::TimeStep& s : r.paths.ji) {
    o << svgf("%.2f,%.2f ", f.px(s.t / tau), f.py(f.cellsOf(s.q[j])));
  }
  o << "\"/>\n";
  for (const runtime::TimeStep& s : r.paths.ji) {
    if (!s.violates) continue;
    const double cx = f.px(s.t / tau), cy = f.py(f.cellsOf(s.q[j]));
    o << svgf("<path d=\"M %.2f %.2f l 8 8 m -8 0 l 8 -8\" ", cx - 4, cy - 4)
      << "stroke=\"#c0392b\" stroke-width=\"2\"/>\n";
  }
}

}  // namespace

std::string timeSvg(const runtime::CompiledSpec& spec, const TimeRun& r,
                    const runtime::RunControl* control) {
  const runtime::TimeTable& t = r.table;
  const int j = timeSvgJoint(t, r.paths);
  const int nj = t.lattice.axis(j).count;
  const TimeFrame f{t.lattice, j, nj, t.n_t, kPlotW / t.n_t, kPlotH / std::max(nj, 1)};
  const std::string& jname = spec.joints[static_cast<std::size_t>(j)].name;
  std::ostringstream o;
  o << svgStart(kLeft + kPlotW + kRight, kTop + kPlotH + kBottom,
                ".cells rect { stroke: white; stroke-width: 0.3; }\n"
                ".ft { fill: none; stroke: #1f5fbf; stroke-width: 2.5; }\n"
                ".ji { fill: none; stroke: #c0392b; stroke-width: 2; stroke-dasharray: 6 4; }\n");
  timeTitle(o, spec, r, jname);
  if (!timeCells(o, f, r, control)) return "";
  timeAxes(o, f, t, jname);
  timePaths(o, f, r);
  o << lwLegend(kLeft + kPlotW + 30, kTop, t.horizon, "inside, no fault");
  o << "</svg>\n";
  return o.str();
}

}  // namespace lc::cli
