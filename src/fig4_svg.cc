#include "src/fig4_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "src/svg_text.h"

namespace lc::cli {

namespace {

constexpr double kWidth = 760, kHeight = 460;
constexpr double kLeft = 70, kRight = 190, kTop = 50, kBottom = 60;  // margins

struct Frame {
  int steps = 1;
  double y_max = 1;
  double x(double step) const {
    const double w = kWidth - kLeft - kRight;
    return kLeft + (steps > 1 ? (step - 1) / (steps - 1) : 0.5) * w;
  }
  double y(double v) const { return kTop + (1 - v / y_max) * (kHeight - kTop - kBottom); }
};

void axes(std::ostringstream& o, const Frame& fr) {
  const double x0 = kLeft, x1 = kWidth - kRight, y0 = kHeight - kBottom, y1 = kTop;
  const double y_step = fr.y_max > 1.5 ? 0.25 : 0.1;
  for (double v = 0; v <= fr.y_max + 1e-9; v += y_step) {
    o << svgf("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"grid\"/>\n", x0,
             fr.y(v), x1, fr.y(v));
    o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.2f</text>\n", x0 - 6,
             fr.y(v) + 4, v);
  }
  const int every = fr.steps > 30 ? 5 : (fr.steps > 15 ? 2 : 1);
  for (int s = 1; s <= fr.steps; ++s) {
    if (s != 1 && s % every != 0 && s != fr.steps) continue;
    o << svgf("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"axis\"/>\n",
             fr.x(s), y0, fr.x(s), y0 + 5);
    o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%.0f</text>\n", fr.x(s),
             y0 + 20, s);
  }
  o << svgf("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"axis\"/>\n", x0, y0,
           x1, y0);
  o << svgf("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"axis\"/>\n", x0, y0,
           x0, y1);
  o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">path step</text>\n",
           (x0 + x1) / 2, kHeight - 18);
  o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" transform=\"rotate(-90 %.1f "
           "%.1f)\">utility, worst-case longevity L_w</text>\n",
           18, (y0 + y1) / 2, 18, (y0 + y1) / 2);
}

template <class Get>
void series(std::ostringstream& o, const Frame& fr, const std::vector<runtime::PathStep>& p,
            Get get, const char* cls, const char* marker) {
  std::string points;
  std::ostringstream marks;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v = get(p[i]);
    if (std::isnan(v)) continue;
    const double x = fr.x(static_cast<double>(i + 1)), y = fr.y(v);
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

void legend(std::ostringstream& o) {
  const char* rows[4][2] = {{"ft lw", "FT  worst-case L_w"},
                            {"ji lw", "JI  worst-case L_w"},
                            {"ft util", "FT  utility"},
                            {"ji util", "JI  utility"}};
  const double x = kWidth - kRight + 20;
  for (int i = 0; i < 4; ++i) {
    const double y = kTop + 20 + 24.0 * i;
    o << "<g class=\"" << rows[i][0] << "\">"
      << svgf("<polyline points=\"%.1f,%.1f %.1f,%.1f\"/>", x, y, x + 30, y) << "</g>\n";
    o << svgf("<text x=\"%.1f\" y=\"%.1f\">", x + 38, y + 4) << rows[i][1] << "</text>\n";
  }
}

}  // namespace

std::string fig4Svg(const std::vector<runtime::PathStep>& ft,
                    const std::vector<runtime::PathStep>& ji, const std::string& title,
                    const std::string& subtitle) {
  Frame fr;
  fr.steps = static_cast<int>(std::max<std::size_t>({ft.size(), ji.size(), 2}));
  double top = 1;
  for (const auto* p : {&ft, &ji}) {
    for (const auto& s : *p) {
      if (std::isfinite(s.Lw)) top = std::max(top, s.Lw);
      if (std::isfinite(s.util_lo)) top = std::max(top, s.util_lo);
    }
  }
  fr.y_max = std::ceil(top * 10 - 1e-9) / 10;
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << svgf("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%.0f\" "
           "height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\">\n",
           kWidth, kHeight, kWidth, kHeight)
    << "<style>\n"
       "text { font-family: sans-serif; font-size: 12px; fill: #222; }\n"
       ".title { font-size: 15px; font-weight: bold; }\n"
       ".axis { stroke: #222; stroke-width: 1; }\n"
       ".grid { stroke: #ddd; stroke-width: 1; }\n"
       "polyline { fill: none; stroke-width: 2; }\n"
       ".ft polyline { stroke: #1f5fbf; } .ft circle, .ft rect { fill: #1f5fbf; }\n"
       ".ji polyline { stroke: #c0392b; } .ji circle, .ji rect { fill: #c0392b; }\n"
       ".util polyline { stroke-dasharray: 6 4; }\n"
       "</style>\n"
    << "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << svgf("<text x=\"%.1f\" y=\"20\" class=\"title\">", kLeft - 50) << escapeXml(title)
    << "</text>\n"
    << svgf("<text x=\"%.1f\" y=\"38\">", kLeft - 50) << escapeXml(subtitle) << "</text>\n";
  axes(o, fr);
  auto lw = [](const runtime::PathStep& s) { return s.Lw; };
  auto util = [](const runtime::PathStep& s) { return s.util_lo; };
  series(o, fr, ft, lw, "ft lw", "circle");
  series(o, fr, ji, lw, "ji lw", "rect");
  series(o, fr, ft, util, "ft util", "circle");
  series(o, fr, ji, util, "ji util", "rect");
  legend(o);
  o << "</svg>\n";
  return o.str();
}

}  // namespace lc::cli
