#include "src/svg/fig4_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "src/svg/svg_text.h"

namespace lc::cli {

namespace {

constexpr double kWidth = 760, kHeight = 460;
constexpr double kLeft = 70, kRight = 190, kTop = 50, kBottom = 60;  // margins

struct Frame {
  Fig4Axis axis;
  double y_max = 1;
  double x(double v) const {
    const double w = kWidth - kLeft - kRight;
    return kLeft + (axis.hi > axis.lo ? (v - axis.lo) / (axis.hi - axis.lo) : 0.5) * w;
  }
  double y(double v) const { return kTop + (1 - v / y_max) * (kHeight - kTop - kBottom); }
};

void axes(std::ostringstream& o, const Frame& fr) {
  const double x0 = kLeft, x1 = kWidth - kRight, y0 = kHeight - kBottom, y1 = kTop;
  // Two decimals up to 10 (util and L_w in [0, T], T = 1 by default), else as %g.
  const char* y_format = fr.y_max <= 10
                             ? "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.2f</text>\n"
                             : "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n";
  for (double v : axisTicks(0, fr.y_max, 11)) {
    o << svgf("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"grid\"/>\n", x0,
              fr.y(v), x1, fr.y(v));
    o << svgf(y_format, x0 - 6, fr.y(v) + 4, v);
  }
  auto tick = [&](double v, const char* format) {
    o << svgf("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"axis\"/>\n", fr.x(v),
              y0, fr.x(v), y0 + 5);
    o << svgf(format, fr.x(v), y0 + 20, v);
  };
  if (fr.axis.integer_steps) {
    const int steps = static_cast<int>(std::lround(fr.axis.hi));
    // Every step, every second, or round steps: the first and the last always.
    const std::vector<double> round = axisTicks(0, steps, 11);
    const int every =
        steps > 30 ? static_cast<int>(std::max(5.0, round.size() > 1 ? round[1] - round[0] : 5.0))
                   : (steps > 15 ? 2 : 1);
    for (int s = 1; s <= steps; ++s) {
      if (s != 1 && s % every != 0 && s != steps) continue;
      tick(s, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%.0f</text>\n");
    }
  } else {
    for (double v : axisTicks(fr.axis.lo, fr.axis.hi, 9)) {
      tick(v, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n");
    }
  }
  o << svgf("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"axis\"/>\n", x0, y0, x1,
            y0);
  o << svgf("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"axis\"/>\n", x0, y0, x0,
            y1);
  o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", (x0 + x1) / 2, kHeight - 18)
    << escapeXml(fr.axis.label) << "</text>\n";
  o << svgf(
           "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" transform=\"rotate(-90 %.1f "
           "%.1f)\">",
           18, (y0 + y1) / 2, 18, (y0 + y1) / 2)
    << escapeXml(fr.axis.util_name) << ", worst-case longevity L_w</text>\n";
}

void series(std::ostringstream& o, const Frame& fr, const std::vector<double>& xs,
            const std::vector<double>& ys, const char* cls, const char* marker) {
  std::string points;
  std::ostringstream marks;
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
    if (std::isnan(ys[i])) continue;
    const double x = fr.x(xs[i]), y = fr.y(ys[i]);
    points += svgf("%.1f,%.1f ", x, y);
    if (std::string(marker) == "circle") {
      marks << svgf("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\"/>\n", x, y);
    } else {
      marks << svgf("<rect x=\"%.1f\" y=\"%.1f\" width=\"6\" height=\"6\"/>\n", x - 3, y - 3);
    }
  }
  if (points.empty()) return;
  o << "<g class=\"" << cls << "\">\n<polyline points=\"" << points << "\"/>\n"
    << marks.str() << "</g>\n";
}

/// The rings of a series' own utilities (Fig4Series::own_util), each joined to its step's
/// utility by a thin line.
void ownUtil(std::ostringstream& o, const Frame& fr, const Fig4Series& s, const char* cls) {
  std::ostringstream marks;
  for (std::size_t i = 0; i < s.x.size() && i < s.own_util.size(); ++i) {
    if (std::isnan(s.own_util[i])) continue;
    const double x = fr.x(s.x[i]), y = fr.y(s.own_util[i]);
    if (i < s.util.size() && !std::isnan(s.util[i])) {
      marks << svgf("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", x, fr.y(s.util[i]),
                    x, y);
    }
    marks << svgf("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\"/>\n", x, y);
  }
  if (marks.tellp() == 0) return;
  o << "<g class=\"" << cls << "\">\n" << marks.str() << "</g>\n";
}

bool hasOwnUtil(const Fig4Series& s) {
  return std::any_of(s.own_util.begin(), s.own_util.end(), [](double v) { return !std::isnan(v); });
}

bool hasPoints(const Fig4Series& s) {
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if ((i < s.Lw.size() && !std::isnan(s.Lw[i])) ||
        (i < s.util.size() && !std::isnan(s.util[i]))) {
      return true;
    }
  }
  return false;
}

/// The legend: two rows (L_w, utility) per path drawn; for a path not drawn, why (wrapped).
void legend(std::ostringstream& o, const std::string& util_name, const Fig4Series& ft,
            const Fig4Series& ji, const Fig4Missing& missing) {
  struct Path {
    const char* cls;
    const char* name;
    const Fig4Series* series;
    std::string why;
    const char* none;
  };
  const Path paths[2] = {{"ft", "FT ", &ft, missing.ft, "no FT path"},
                         {"ji", "JI ", &ji, missing.ji, "no JI baseline"}};
  const double x = kWidth - kRight + 20;
  double y = kTop + 20;
  for (const Path& p : paths) {
    if (!hasPoints(*p.series)) {
      const std::string why = std::string(p.none) + ": " + (p.why.empty() ? "none" : p.why);
      for (const std::string& line : wrapWords(why, 28)) {
        o << svgf("<text x=\"%.1f\" y=\"%.1f\" class=\"missing\">", x, y + 4) << escapeXml(line)
          << "</text>\n";
        y += 15;
      }
      y += 9;
      continue;
    }
    const std::string rows[2][2] = {
        {std::string(p.cls) + " lw", std::string(p.name) + " worst-case L_w"},
        {std::string(p.cls) + " util", std::string(p.name) + " " + util_name}};
    for (const auto& row : rows) {
      o << "<g class=\"" << row[0] << "\">"
        << svgf("<polyline points=\"%.1f,%.1f %.1f,%.1f\"/>", x, y, x + 30, y) << "</g>\n";
      o << svgf("<text x=\"%.1f\" y=\"%.1f\">", x + 38, y + 4) << escapeXml(row[1]) << "</text>\n";
      y += 24;
    }
    if (!hasOwnUtil(*p.series)) continue;
    o << "<g class=\"" << p.cls << " own\">"
      << svgf("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\"/>", x + 15, y) << "</g>\n";
    const std::string text = std::string(p.name) + "sample's own " + util_name +
                             " where the step was evaluated in the nearest inside cell";
    for (const std::string& line : wrapWords(text, 22)) {
      o << svgf("<text x=\"%.1f\" y=\"%.1f\">", x + 38, y + 4) << escapeXml(line) << "</text>\n";
      y += 15;
    }
    y += 9;
  }
}

}  // namespace

std::string fig4Svg(const Fig4Series& ft, const Fig4Series& ji, const Fig4Axis& axis,
                    const std::string& title, const std::string& subtitle,
                    const Fig4Missing& missing) {
  Frame fr;
  fr.axis = axis;
  double top = 1;
  for (const Fig4Series* p : {&ft, &ji}) {
    for (const std::vector<double>* v : {&p->Lw, &p->util, &p->own_util}) {
      for (double y : *v) {
        if (std::isfinite(y)) top = std::max(top, y);
      }
    }
  }
  fr.y_max = top < 1e300 ? std::ceil(top * 10 - 1e-9) / 10 : top;  // tenths where they exist
  std::ostringstream o;
  o << svgStart(kWidth, kHeight,
                ".axis { stroke: #222; stroke-width: 1; }\n"
                ".grid { stroke: #ddd; stroke-width: 1; }\n"
                "polyline { fill: none; stroke-width: 2; }\n"
                ".ft polyline { stroke: #1f5fbf; } .ft circle, .ft rect { fill: #1f5fbf; }\n"
                ".ji polyline { stroke: #c0392b; stroke-width: 5; stroke-opacity: 0.45; }\n"
                ".ji circle, .ji rect { fill: #c0392b; }\n"
                ".util polyline { stroke-dasharray: 6 4; }\n"
                ".own circle { fill: none; stroke-width: 2; } .own line { stroke-width: 1; }\n"
                ".ji.own circle, .ji.own line { stroke: #c0392b; }\n"
                ".ft.own circle, .ft.own line { stroke: #1f5fbf; }\n"
                ".missing { font-size: 11px; fill: #666; }\n")
    << svgf("<text x=\"%.1f\" y=\"20\" class=\"title\">", kLeft - 50) << escapeXml(title)
    << "</text>\n"
    << svgf("<text x=\"%.1f\" y=\"38\">", kLeft - 50) << escapeXml(subtitle) << "</text>\n";
  axes(o, fr);
  // JI first, wide and translucent, FT on top: where the curves coincide both stay visible.
  series(o, fr, ji.x, ji.Lw, "ji lw", "rect");
  series(o, fr, ji.x, ji.util, "ji util", "rect");
  series(o, fr, ft.x, ft.Lw, "ft lw", "circle");
  series(o, fr, ft.x, ft.util, "ft util", "circle");
  ownUtil(o, fr, ji, "ji own");
  ownUtil(o, fr, ft, "ft own");
  legend(o, axis.util_name, ft, ji, missing);
  o << "</svg>\n";
  return o.str();
}

std::string fig4Svg(const std::vector<runtime::PathStep>& ft,
                    const std::vector<runtime::PathStep>& ji, const std::string& title,
                    const std::string& subtitle, const Fig4Missing& missing) {
  auto bySteps = [](const std::vector<runtime::PathStep>& p) {
    Fig4Series s;
    for (std::size_t i = 0; i < p.size(); ++i) {
      s.x.push_back(static_cast<double>(i + 1));
      s.util.push_back(p[i].util_lo);
      s.Lw.push_back(p[i].Lw);
      s.own_util.push_back(p[i].in_cell || p[i].violates ? kNaN : p[i].sample_util);
    }
    return s;
  };
  const double steps = static_cast<double>(std::max<std::size_t>({ft.size(), ji.size(), 2}));
  return fig4Svg(bySteps(ft), bySteps(ji), Fig4Axis{"path step", "utility", 1, steps, true}, title,
                 subtitle, missing);
}

}  // namespace lc::cli
