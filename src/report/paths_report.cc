#include "src/report/paths_report.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string_view>

#include "src/report/cells_csv.h"
#include "src/report/paper_experiment.h"

namespace lc::cli {

using nlohmann::json;
using runtime::PathStep;

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json degrees(const std::vector<double>& q) {
  json a = json::array();
  for (double v : q) a.push_back(printDegrees(v));
  return a;
}

/// Numbers already in degrees (cell centres from Lattice::centreDeg).
json plain(const std::vector<double>& q) {
  json a = json::array();
  for (double v : q) a.push_back(num(v));
  return a;
}

json position(const std::optional<std::array<double, 3>>& p) {
  if (!p) return nullptr;
  return json::array({num((*p)[0]), num((*p)[1]), num((*p)[2])});
}

json stepOrNull(int step) { return step > 0 ? json(step) : json(nullptr); }

std::string faultName(const runtime::CompiledSpec& spec, int w) {
  return w >= 0 && static_cast<std::size_t>(w) < spec.faults.size()
             ? spec.faults[static_cast<std::size_t>(w)].name
             : "";
}

/// The paper's section 5 figures (Ralph & Pai, Fig. 4 and its text), one per row of the
/// comparison table, printed only beside the paper's experiment (src/report/paper_experiment.h).
struct PaperFigure {
  const char* row;
  const char* value;
};
constexpr PaperFigure kPaperSection5[] = {
    {"", "paper"},
    {"path length (steps) FT / JI", "20 / 20"},
    {"mean Lw FT", "0.907"},
    {"mean Lw JI", "0.849"},
    {"mean Lw difference FT - JI", "0.058 (106 mm)"},
    {"largest Lw difference (step)", "0.114 (11)"},
    {"FT Lw = 1 from step", "14 (to the end)"},
    {"JI Lw = 1 from step", "19"},
    {"util at step 14 FT / JI", "0.365 / 0.653"},
    {"FT mean util over steps 1-11", "~0.725"},
};

/// The paper's figure for a row of the table ("" for a row the paper has no figure for).
std::string paperFigure(const char* row) {
  for (const PaperFigure& f : kPaperSection5) {
    if (std::string_view(row) == f.row) return f.value;
  }
  return "";
}

/// Mean util (util_lo) over steps [from, to] (1-based, inclusive) of a path, NaN if empty.
double meanUtil(const std::vector<PathStep>& p, int from, int to) {
  double s = 0;
  int k = 0;
  for (int i = from; i <= to && i <= static_cast<int>(p.size()); ++i) {
    s += p[static_cast<std::size_t>(i - 1)].util_lo;
    ++k;
  }
  return k ? s / k : NAN;
}

double utilAt(const std::vector<PathStep>& p, int step) {
  return step >= 1 && step <= static_cast<int>(p.size())
             ? p[static_cast<std::size_t>(step - 1)].util_lo
             : NAN;
}

/// The terminal's line on the FT motion's end: its own utility beside the last step's Lw, and
/// what that Lw means where the two differ.
std::string ftEndNote(const runtime::CompiledSpec& spec, const runtime::FtEnd& e) {
  if (!e.known) return "";
  std::string out = fmt::format("  FT end ({}): util {:.3f} of T = {:g}, goal {}",
                                e.from_spec ? "the path's end" : "the last cell's centre", e.util,
                                spec.horizon, e.goal_reached ? "reached" : "not reached");
  if (e.goal_distance_mm) out += fmt::format(" ({:.1f} mm from it)", *e.goal_distance_mm);
  out += fmt::format("; last step Lw {:.3f}\n", e.Lw);
  if (e.Lw > e.util + spec.goal_tol) {
    out +=
        "  (Lw at the end is what a recovery from the last cell still reaches after the worst "
        "single fault, not the arm's utility where it stops)\n";
  }
  return out;
}

}  // namespace

double printDegrees(double rad) { return printDegreesNear(rad, 0); }

double printDegreesNear(double rad, int ulps) {
  const double deg = rad * kRadToDeg;
  if (!std::isfinite(deg)) return deg;
  const double slack = ulps * (std::nextafter(std::abs(rad), kInf) - std::abs(rad));
  double scale = 1;
  for (int places = 0; places <= 9; ++places, scale *= 10) {
    const double r = std::round(deg * scale) / scale;
    if (std::abs(r * (M_PI / 180.0) - rad) <= slack) return r + 0.0;  // + 0.0: 0, not -0
  }
  return deg;
}

/// A step's sample in degrees: the cell centre's round value where the sample is the centre.
json sampleDegrees(const PathStep& s) {
  json a = json::array();
  for (std::size_t j = 0; j < s.q.size(); ++j) {
    a.push_back(num(s.q[j] == s.centre[j] ? s.centre_deg[j] : printDegrees(s.q[j])));
  }
  return a;
}

json stepJson(const runtime::CompiledSpec& spec, const runtime::Lattice& lattice, const PathStep& s,
              int index) {
  json j;
  j["step"] = index + 1;
  j["cell"] = s.cell;
  std::vector<int32_t> x(static_cast<std::size_t>(lattice.dims()));
  lattice.coords(s.cell, x);
  j["x"] = x;
  j["q_deg"] = plain(s.centre_deg);
  j["sample_q_deg"] = s.q.size() == s.centre.size() ? sampleDegrees(s) : plain(s.q_deg);
  j["in_cell"] = s.in_cell;
  j["violates"] = s.violates;
  j["sample_util"] = num(s.sample_util);
  if (!s.in_cell) j["snap_distance_deg"] = s.snap_distance * kRadToDeg;
  j["util"] = num(s.util_lo);
  j["util_hi"] = num(s.util_hi);
  j["Lw"] = num(s.Lw);
  j["perf"] = num(s.perf);
  j["worst_fault"] = s.worst_fault >= 0 ? json(faultName(spec, s.worst_fault)) : json(nullptr);
  if (s.endpoint != runtime::kNoCell) {
    j["recovery_endpoint"] = {{"cell", s.endpoint},
                              {"q_deg", plain(s.endpoint_centre_deg)},
                              {"hops", s.endpoint_hops},
                              {"position", position(s.endpoint_position)}};
  } else {
    j["recovery_endpoint"] = nullptr;
  }
  j["position"] = position(s.position);
  return j;
}

json ftEndJson(const runtime::CompiledSpec& spec, const runtime::FtEnd& e) {
  if (!e.known) return nullptr;
  json q = json::array();
  for (std::size_t j = 0; j < e.q.size(); ++j) {
    q.push_back(num(e.from_spec ? printDegrees(e.q[j]) : e.centre_deg[j]));
  }
  return {{"from", e.from_spec ? "path end" : "last cell centre"},
          {"q_deg", q},
          {"util", num(e.util)},
          {"goal_reached", e.goal_reached},
          {"util_gap", num(spec.horizon - e.util)},
          {"Lw", num(e.Lw)},
          {"position", position(e.position)},
          {"goal_distance_mm", e.goal_distance_mm ? num(*e.goal_distance_mm) : json(nullptr)}};
}

json summaryJson(const runtime::CompiledSpec& spec, const runtime::PathsResult& r) {
  const runtime::PathSummary& s = r.summary;
  json j;
  j["ft_steps"] = r.ft.size();
  j["ji_steps"] = r.ji.size();
  j["ft_mean_Lw"] = num(s.ft_mean_Lw);
  j["ji_mean_Lw"] = num(s.ji_mean_Lw);
  j["mean_Lw_difference"] = num(s.ft_mean_Lw - s.ji_mean_Lw);
  // settings { distance_scale }: mm per unit of utility (d_max for the paper's proximity, whose
  // Lw difference times d_max is millimetres, paper 5); null without it.
  j["mean_Lw_difference_mm"] = num((s.ft_mean_Lw - s.ji_mean_Lw) * spec.report.distance_scale_mm);
  j["max_Lw_gap"] = num(s.max_Lw_gap);
  j["max_Lw_gap_step"] = stepOrNull(s.max_Lw_gap_step);
  j["ft_first_Lw1_step"] = stepOrNull(s.ft_first_Lw1_step);
  j["ji_first_Lw1_step"] = stepOrNull(s.ji_first_Lw1_step);
  j["ft_Lw1_to_end_step"] = stepOrNull(s.ft_Lw1_to_end_step);
  j["ji_Lw1_to_end_step"] = stepOrNull(s.ji_Lw1_to_end_step);
  // A target the spec gives says whether it reaches the goal, not whether the goal is reachable.
  j["goal_reachable"] =
      r.ji_target.ok && !r.ji_target_from_spec ? json(r.ji_target.goal_reached) : json(nullptr);
  j["ji_violations"] = s.ji_violations;
  j["ft_best_Lw"] = num(s.ft_best_Lw);
  j["ft_best_Lw_step"] = stepOrNull(s.ft_best_Lw_step);
  j["ft_dip_after_best"] =
      s.ft_dip_step > 0 ? json{{"step", s.ft_dip_step}, {"Lw", num(s.ft_dip_Lw)}} : json(nullptr);
  j["ft_end"] = ftEndJson(spec, r.ft_end);
  return j;
}

json paperComparisonJson(const runtime::CompiledSpec& spec) {
  const PaperComparison c = comparePaperExperiment(spec);
  if (!c.declared) return nullptr;
  return {{"declared", "paper_section5"},
          {"where", spec.report.reproduces_where},
          {"shown", c.shown()},
          {"differences", c.differences}};
}
namespace {

/// docs/semantics.md 6 (revised): V0 is the cells of maximal perf in the start's component (or
/// of the whole graph without a path block), or the cell of the path's named end; a better
/// perf in a component the start cannot reach is named beside it.
json v0Json(const runtime::CompiledSpec& spec, const runtime::PathsResult& r) {
  const bool in_component = r.end_cell == runtime::kNoCell && !spec.paths.empty();
  json v0 = {{"cells", r.tree.v0.size()},
             {"max_perf", num(r.tree.max_perf)},
             {"rule", r.end_cell != runtime::kNoCell ? "the path's end"
                      : in_component ? "max perf within goal_tol in the start's component"
                                     : "max perf within goal_tol"}};
  v0["perf"] = in_component ? num(r.start_component.max_perf) : num(r.tree.max_perf);
  v0["start_component_cells"] = in_component ? json(r.start_component.cells) : json(nullptr);
  v0["elsewhere"] = std::isnan(r.elsewhere_perf) ? json(nullptr)
                                                 : json{{"perf", num(r.elsewhere_perf)},
                                                        {"component_cells", r.elsewhere_cells}};
  return v0;
}

}  // namespace

void addPathsJson(const runtime::CompiledSpec& spec, const runtime::Lattice& lattice,
                  const runtime::PathsResult& r, json* out) {
  json ft = json::array(), ji = json::array();
  for (std::size_t i = 0; i < r.ft.size(); ++i)
    ft.push_back(stepJson(spec, lattice, r.ft[i], int(i)));
  for (std::size_t i = 0; i < r.ji.size(); ++i)
    ji.push_back(stepJson(spec, lattice, r.ji[i], int(i)));
  (*out)["ft_path"] = ft;
  (*out)["ji_path"] = ji;
  (*out)["summary"] = summaryJson(spec, r);
  json p;
  p["perf"] = spec.perf.is_default ? "eq. 15" : "custom (" + spec.perf.where + ")";
  p["horizon"] = spec.horizon;
  p["goal_tol"] = spec.goal_tol;  // also V0's tie tolerance (docs/semantics.md 6)
  p["v0"] = v0Json(spec, r);
  if (!spec.paths.empty() && !spec.paths.front().end.empty()) {
    p["end"] = {{"q_deg", degrees(spec.paths.front().end)},
                {"cell", r.end_cell == runtime::kNoCell ? json(nullptr) : json(r.end_cell)},
                {"perf", r.end_cell == runtime::kNoCell ? json(nullptr) : num(r.end_perf)}};
  } else {
    p["end"] = nullptr;
  }
  p["reached_cells"] = r.tree.reached;
  p["has_ft_path"] = r.has_ft;
  p["ft_message"] = r.ft_message.empty() ? json(nullptr) : json(r.ft_message);
  p["best_perf_reachable"] = num(r.best_perf_reachable);
  if (!spec.paths.empty()) {
    p["start"] = {
        {"q_deg", degrees(spec.paths.front().start)},
        {"cell", r.start_snap.cell == runtime::kNoCell ? json(nullptr) : json(r.start_snap.cell)},
        {"snapped", !r.start_snap.contained},
        {"motion_start_deg", r.motion_start.empty() ? json(nullptr) : degrees(r.motion_start)},
        {"centre_distance_deg", r.start_snap.centre_distance * kRadToDeg},
        {"box_distance_cells", r.start_snap.box_distance_cells}};
  }
  if (r.ji_target.ok) {
    const auto& t = r.ji_target;
    p["ji_target"] = {
        {"q_deg", degrees(t.q)},
        {"util", num(t.util)},
        {"goal_reached", t.goal_reached},
        {"max_util", num(t.max_util)},
        {"util_gap", num(spec.horizon - t.max_util)},
        {"util_threshold", num(t.threshold)},
        {"distance_deg", t.distance * kRadToDeg},
        {"position", position(r.ji_target_position)},
        {"goal_distance_mm",
         r.ji_target_goal_distance_mm ? num(*r.ji_target_goal_distance_mm) : json(nullptr)},
        {"local_runs", t.local_runs},
        {"source", r.ji_target_from_spec ? "spec" : "optimiser"}};
  } else {
    p["ji_target"] = nullptr;
  }
  p["warnings"] = r.warnings;
  p["paper_comparison"] = paperComparisonJson(spec);
  (*out)["paths"] = p;
}

std::string pathCsv(const runtime::CompiledSpec& spec, const std::vector<PathStep>& p) {
  const std::size_t n = spec.joints.size();
  const bool pos = spec.position_output.has_value();
  std::string o = "step,cell";
  for (std::size_t j = 1; j <= n; ++j) o += ",q" + std::to_string(j) + "_deg";
  for (std::size_t j = 1; j <= n; ++j) o += ",sample_q" + std::to_string(j) + "_deg";
  o += ",in_cell,violates,sample_util,snap_distance_deg,util,util_hi,Lw,perf,worst_fault";
  o += ",endpoint_cell,endpoint_hops";
  for (std::size_t j = 1; j <= n; ++j) o += ",endpoint_q" + std::to_string(j) + "_deg";
  if (pos) o += ",x_mm,y_mm,z_mm,endpoint_x_mm,endpoint_y_mm,endpoint_z_mm";
  o += '\n';
  auto number = [&o](double v) {
    o += ',';
    appendNumber(v, &o);
  };
  auto triple = [&](const std::optional<std::array<double, 3>>& v) {
    for (std::size_t k = 0; k < 3; ++k) number(v ? (*v)[k] : NAN);
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const PathStep& s = p[i];
    o += std::to_string(i + 1) + ',' + std::to_string(s.cell);
    for (double q : s.centre_deg) number(q);
    for (std::size_t j = 0; j < s.q_deg.size(); ++j) {
      const bool centre = j < s.q.size() && j < s.centre.size() && s.q[j] == s.centre[j];
      number(centre ? s.centre_deg[j] : j < s.q.size() ? printDegrees(s.q[j]) : s.q_deg[j]);
    }
    o += s.in_cell ? ",true" : ",false";
    o += s.violates ? ",true" : ",false";
    number(s.sample_util);
    number(s.in_cell ? NAN : s.snap_distance * kRadToDeg);
    for (double v : {s.util_lo, s.util_hi, s.Lw, s.perf}) number(v);
    o += ',';
    appendCsvField(faultName(spec, s.worst_fault), &o);  // "frozen(2,3)" gets quoted
    const bool has_end = s.endpoint != runtime::kNoCell;
    o += ',' + (has_end ? std::to_string(s.endpoint) : "") + ',' +
         (has_end ? std::to_string(s.endpoint_hops) : "");
    for (std::size_t j = 0; j < n; ++j) number(has_end ? s.endpoint_centre_deg[j] : NAN);
    if (pos) {
      triple(s.position);
      triple(s.endpoint_position);
    }
    o += '\n';
  }
  return o;
}

std::string comparisonTable(const runtime::CompiledSpec& spec, const runtime::PathsResult& r) {
  const runtime::PathSummary& s = r.summary;
  const double d_max = spec.report.distance_scale_mm;
  char line[200];
  std::ostringstream o;
  auto f3 = [](double v) {
    char b[32];
    if (std::isnan(v)) return std::string("-");
    std::snprintf(b, sizeof b, "%.3f", v);
    return std::string(b);
  };
  auto st = [](int step) { return step > 0 ? std::to_string(step) : std::string("never"); };
  // The paper's column only for its experiment, declared and checked
  // (src/report/paper_experiment.h).
  const PaperComparison paper = comparePaperExperiment(spec);
  auto row = [&](const char* what, const std::string& ours) {
    if (paper.shown()) {
      std::snprintf(line, sizeof line, "  %-34s %-16s %s\n", what, paperFigure(what).c_str(),
                    ours.c_str());
    } else {
      std::snprintf(line, sizeof line, "  %-34s %s\n", what, ours.c_str());
    }
    o << line;
  };
  o << (paper.shown() ? "FT path vs joint-interpolated (JI) motion, beside the paper's section 5:\n"
                      : "FT path vs joint-interpolated (JI) motion:\n");
  if (paper.declared && !paper.shown()) {
    o << "  no paper column: the spec declares 'reproduces = paper_section5' ("
      << spec.report.reproduces_where << ") but is not the paper's experiment:\n";
    for (const std::string& d : paper.differences) o << "    - " << d << "\n";
  }
  row("", "this run");
  row("path length (steps) FT / JI",
      std::to_string(r.ft.size()) + " / " + std::to_string(r.ji.size()));
  row("mean Lw FT", f3(s.ft_mean_Lw));
  row("mean Lw JI", f3(s.ji_mean_Lw));
  std::string diff = f3(s.ft_mean_Lw - s.ji_mean_Lw);
  if (!std::isnan(d_max) && !std::isnan(s.ft_mean_Lw - s.ji_mean_Lw)) {
    std::snprintf(line, sizeof line, " (%.0f mm)", (s.ft_mean_Lw - s.ji_mean_Lw) * d_max);
    diff += line;
  }
  row("mean Lw difference FT - JI", diff);
  row("largest Lw difference (step)", f3(s.max_Lw_gap) + " (" + st(s.max_Lw_gap_step) + ")");
  auto from = [&st](int first, int to_end) {
    if (first == 0 || first == to_end) return st(first);
    return st(first) + " (stays 1 from " + st(to_end) + ")";
  };
  row("FT Lw = 1 from step", from(s.ft_first_Lw1_step, s.ft_Lw1_to_end_step));
  row("JI Lw = 1 from step", from(s.ji_first_Lw1_step, s.ji_Lw1_to_end_step));
  if (paper.shown()) {
    row("util at step 14 FT / JI", f3(utilAt(r.ft, 14)) + " / " + f3(utilAt(r.ji, 14)));
    row("FT mean util over steps 1-11", f3(meanUtil(r.ft, 1, 11)));
  }
  if (s.ji_violations > 0) {
    std::snprintf(line, sizeof line,
                  "  note: %d JI steps violate the task; they count as Lw = 0, util = 0\n",
                  s.ji_violations);
    o << line;
  }
  if (s.ft_dip_step > 0) {
    std::snprintf(line, sizeof line,
                  "  note: the FT path reaches its best Lw %.3f at step %d, then passes through "
                  "Lw %.3f (step %d) on its way to V0 (ends at Lw %.3f)\n",
                  s.ft_best_Lw, s.ft_best_Lw_step, s.ft_dip_Lw, s.ft_dip_step, r.ft.back().Lw);
    o << line;
  }
  o << ftEndNote(spec, r.ft_end);
  o << (spec.longevity == runtime::Longevity::kGuaranteed
            ? "  Lw here is the guaranteed longevity L_lo (util_lo of the recovery target)\n"
            : "  Lw here is the paper's longevity L (util_hi of the recovery target, optimistic); "
              "the guaranteed L_lo is in cells.csv's L_lo_ columns\n");
  if (r.ji_target.ok && !r.ji_target.goal_reached && !r.ji_target_from_spec) {
    std::snprintf(line, sizeof line,
                  "  note: the goal is out of reach (best utility %.4f), so Lw = 1 cannot occur\n",
                  r.ji_target.max_util);
    o << line;
  }
  return o.str();
}

}  // namespace lc::cli
