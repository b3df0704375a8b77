#include "src/svg/svg_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace lc::cli {

std::string escapeXml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string svgf(const char* format, double a, double b, double c, double d) {
  char buf[200];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

namespace {

/// The smallest round step with span / step <= intervals (0 when there is none in doubles).
double roundStep(double span, double intervals, bool degrees) {
  if (degrees && span >= 1) {
    for (double step : {1.0, 2.0, 5.0, 10.0, 15.0, 30.0, 45.0, 90.0, 180.0, 360.0}) {
      if (span / step <= intervals + 1e-9) return step;
    }
  }
  const double raw = span / intervals;
  if (!(raw > 0) || !std::isfinite(raw)) return 0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw * (1 - 1e-12)) return m * p;
  }
  return 10 * p;
}

}  // namespace

std::vector<double> axisTicks(double lo, double hi, int max_ticks, bool degrees) {
  std::vector<double> ticks;
  for (double end : {lo, hi}) {
    if (std::isfinite(end) && (ticks.empty() || end != ticks.back())) ticks.push_back(end);
  }
  const double step =
      ticks.size() == 2 ? roundStep(hi - lo, std::max(max_ticks - 1, 1), degrees) : 0;
  if (!(step > 0) || !std::isfinite(step)) return ticks;
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  if (!(last - first < max_ticks)) return ticks;  // a step too fine for doubles this large
  ticks.clear();
  // Counted in ints: past 2^53 a double k + 1 is k again.
  for (int i = 0; i <= static_cast<int>(last - first); ++i) {
    const double v = (first + i) * step + 0.0;  // + 0.0: 0, not -0
    if (ticks.empty() || v > ticks.back()) ticks.push_back(v);
  }
  return ticks;
}

std::string lwColour(double lw, double horizon) {
  const double v = std::clamp(lw / horizon, 0.0, 1.0);
  const double r0[3] = {192, 57, 43}, r1[3] = {241, 196, 15}, r2[3] = {39, 174, 96};
  const double* a = v < 0.5 ? r0 : r1;
  const double* b = v < 0.5 ? r1 : r2;
  const double t = v < 0.5 ? v / 0.5 : (v - 0.5) / 0.5;
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x",
                static_cast<int>(std::lround(a[0] + t * (b[0] - a[0]))),
                static_cast<int>(std::lround(a[1] + t * (b[1] - a[1]))),
                static_cast<int>(std::lround(a[2] + t * (b[2] - a[2]))));
  return buf;
}

std::string svgStart(double width, double height, const std::string& style) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" +
         svgf(
             "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%.0f\" "
             "height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\">\n",
             width, height, width, height) +
         "<style>\n"
         "text { font-family: sans-serif; font-size: 12px; fill: #222; }\n"
         ".title { font-size: 15px; font-weight: bold; }\n" +
         style +
         "</style>\n<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
}

const char* verdictFill(runtime::CellStatus s) {
  switch (s) {
    case runtime::CellStatus::kOutside:
      return "#dddddd";
    case runtime::CellStatus::kMixed:
      return "#e8c9a0";  // between outside's grey and the ramp's warm end: partly feasible
    case runtime::CellStatus::kUnknown:
      return "#9e9e9e";
    case runtime::CellStatus::kInside:
      return "#8fb8de";
  }
  return "#9e9e9e";
}

std::string lwLegend(double x, double top, double horizon, const std::string& no_fault) {
  std::ostringstream o;
  for (int k = 0; k <= 10; ++k) {
    o << svgf("<rect x=\"%.1f\" y=\"%.1f\" width=\"18\" height=\"16\" ", x, top + (10 - k) * 16)
      << "fill=\"" << lwColour(horizon * k / 10.0, horizon) << "\"/>\n";
  }
  o << svgf("<text x=\"%.1f\" y=\"%.1f\">L_w = %.4g</text>\n", x + 24, top + 12, horizon)
    << svgf("<text x=\"%.1f\" y=\"%.1f\">%.4g</text>\n", x + 24, top + 5 * 16 + 12, horizon / 2)
    << svgf("<text x=\"%.1f\" y=\"%.1f\">0</text>\n", x + 24, top + 10 * 16 + 12);
  const std::string swatches[4][2] = {{"#8fb8de", no_fault},
                                      {verdictFill(runtime::CellStatus::kMixed), "mixed"},
                                      {verdictFill(runtime::CellStatus::kUnknown), "unknown"},
                                      {verdictFill(runtime::CellStatus::kOutside), "outside"}};
  for (int k = 0; k < 4; ++k) {
    const double y = top + 11 * 16 + 20 + k * 22;
    o << svgf("<rect x=\"%.1f\" y=\"%.1f\" width=\"18\" height=\"16\" ", x, y) << "fill=\""
      << swatches[k][0] << "\"/>\n"
      << svgf("<text x=\"%.1f\" y=\"%.1f\">", x + 24, y + 12) << escapeXml(swatches[k][1])
      << "</text>\n";
  }
  return o.str();
}

std::vector<std::string> wrapWords(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace lc::cli
