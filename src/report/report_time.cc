#include "src/report/report_time.h"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "src/report/cells_csv.h"
#include "src/report/paths_report.h"
#include "src/report/report_decomposition.h"

namespace lc::cli {

namespace {

using nlohmann::json;
using runtime::StId;
using runtime::TimeStep;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string faultName(const runtime::CompiledSpec& spec, int w) {
  return w >= 0 && static_cast<std::size_t>(w) < spec.faults.size() ? spec.faults[w].name : "";
}

/// The worst-case fault's recovery motion end from a step's space-time cell.
std::pair<runtime::CellId, int> endpoint(const TimeRun& r, const TimeStep& s) {
  if (s.violates || s.cell == runtime::kNoCell || s.worst_fault < 0) return {runtime::kNoCell, -1};
  const auto hops = runtime::followHops(r.table, r.rec.faults[s.worst_fault].rec, s.cell, s.k);
  return {r.table.cellOf(hops.back()), r.table.sliceOf(hops.back())};
}

json timeJson(const runtime::CompiledSpec& spec, const TimeRun& r) {
  // One cell width per slice (docs/semantics.md 9): one bound, or one per joint for a
  // per-joint n_d.
  json speed = json::array();
  for (int j = 0; j < r.table.lattice.dims(); ++j) {
    speed.push_back((360.0 / r.table.lattice.axis(j).n_d) / r.table.tau());
  }
  return {{"mode", "time-extended"},
          {"n_t", r.table.n_t},
          {"tau", r.table.tau()},
          {"horizon", r.table.horizon},
          {"speed_bound_deg_per_t", spec.grid.byJoint() || speed.empty() ? speed : speed[0]},
          {"reason", spec.time.reason},
          {"reason_where", spec.time.reason_where},
          {"inside_per_slice", r.stats.inside_per_slice},
          {"perf", spec.perf.is_default ? "Lw" : "custom"}};
}

/// A step's joint values in degrees: where a value is the cell centre's, the lattice's round
/// centre (Lattice::centreDeg), else printDegrees.
std::vector<double> stepDegrees(const TimeRun& r, const TimeStep& s, const std::vector<double>& v) {
  std::vector<double> centre_deg(v.size()), out(v.size());
  if (s.cell != runtime::kNoCell) r.table.lattice.centreDeg(s.cell, centre_deg);
  for (std::size_t j = 0; j < v.size(); ++j) {
    const bool centre = s.cell != runtime::kNoCell && j < s.centre.size() && v[j] == s.centre[j];
    out[j] = centre ? centre_deg[j] : printDegrees(v[j]);
  }
  return out;
}

json stepJson(const runtime::CompiledSpec& spec, const TimeRun& r, const TimeStep& s, bool ji) {
  const json q = stepDegrees(r, s, s.q), centre = stepDegrees(r, s, s.centre);
  json j = {
      {"k", s.k},
      {"t_lo", s.t_lo},
      {"t_hi", s.t_hi},
      {"cell", s.cell == runtime::kNoCell ? json(nullptr) : json(s.cell)},
      {"q_deg", q},
      {"centre_deg", centre},
      {"U", num(s.U)},
      {"Lw", num(s.Lw)},
      {"perf", num(s.perf)},
      {"worst_fault", s.worst_fault >= 0 ? json(faultName(spec, s.worst_fault)) : json(nullptr)}};
  const auto [end_cell, end_k] = endpoint(r, s);
  j["endpoint"] =
      end_cell == runtime::kNoCell ? json(nullptr) : json({{"cell", end_cell}, {"k", end_k}});
  if (ji) {
    j["t"] = num(s.t);
    j["violates"] = s.violates;
    j["in_cell"] = s.in_cell;
  }
  if (s.position) j["position_mm"] = {(*s.position)[0], (*s.position)[1], (*s.position)[2]};
  return j;
}

}  // namespace

json timeResultsJson(const runtime::CompiledSpec& spec, const runtime::DecomposeOptions& options,
                     const TimeRun& r) {
  json results = resultsHeaderJson(spec);
  results["time"] = timeJson(spec, r);
  results["lattice"] = latticeJson(spec, r.table.lattice);
  results["cells"] = {{"q_cells", r.stats.q_cells}, {"space_time_cells", r.stats.cells},
                      {"inside", r.stats.inside},   {"outside", r.stats.outside},
                      {"mixed", r.stats.mixed},     {"unknown", r.stats.unknown}};
  results["containment"] = {{"mode", containmentModeName(options.containment.mode)},
                            {"split_depth", options.containment.split_depth},
                            {"certified_gap", num(r.stats.containment_gap)},
                            {"literal_decisions", r.stats.literal_decisions},
                            {"varying_literal_decisions", r.stats.varying_decisions},
                            {"varying_range_bounds", r.stats.varying_range_bounds},
                            {"whole_formula_calls", r.stats.whole_formula_calls}};
  json faults = json::array();
  for (std::size_t f = 0; f < spec.faults.size(); ++f) {
    const runtime::TimeFault& tf = r.rec.faults[f];
    faults.push_back(
        {{"name", spec.faults[f].name},
         {"kind", spec.faults[f].kind == runtime::FaultSpec::Kind::kFrozen ? "frozen" : "static"},
         {"violated_at_once", tf.violated},
         {"violated_at_once_slice0", tf.violated_slice0}});
  }
  results["faults"] = faults;
  json paths = json::object();
  const runtime::TimePathsResult& p = r.paths;
  if (!spec.paths.empty()) {
    json ft = json::array(), ji = json::array();
    for (const TimeStep& s : p.ft) ft.push_back(stepJson(spec, r, s, false));
    for (const TimeStep& s : p.ji) ji.push_back(stepJson(spec, r, s, true));
    json start = json::array(), target = json::array();
    for (double v : p.motion_start) start.push_back(printDegrees(v));
    for (double v : p.ji_target) target.push_back(printDegrees(v));
    paths = {{"ft",
              {{"has_path", p.has_ft},
               {"message", p.ft_message},
               {"last_slice", p.ft_last_slice},
               {"start_cell", p.start_snap.cell},
               {"start_snapped", !p.start_snap.contained},
               {"motion_start_deg", start},
               {"mean_Lw", num(p.ft_mean_Lw)},
               {"steps", ft}}},
             {"ji",
              {{"has_path", p.has_ji},
               {"message", p.ji_message},
               {"target_deg", target},
               {"target_source", p.ji_target_source},
               {"violations", p.ji_violations},
               {"snapped_steps", p.ji_snapped},
               {"mean_Lw", num(p.ji_mean_Lw)},
               {"steps", ji}}}};
  }
  results["paths"] = paths;
  return results;
}

std::string timePathCsv(const runtime::CompiledSpec& spec, const TimeRun& r, bool ji) {
  const std::vector<TimeStep>& steps = ji ? r.paths.ji : r.paths.ft;
  const std::size_t n = spec.joints.size();
  const bool pos = spec.position_output.has_value();
  std::string o = "step,k,t_lo,t_hi,cell";
  for (std::size_t j = 1; j <= n; ++j) o += ",q" + std::to_string(j) + "_deg";
  o += ",U,Lw,perf,worst_fault,endpoint_cell,endpoint_k";
  if (ji) o += ",t,in_cell,violates";
  if (pos) o += ",x_mm,y_mm,z_mm";
  o += '\n';
  auto number = [&o](double v) {
    o += ',';
    appendNumber(v, &o);
  };
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const TimeStep& s = steps[i];
    o += std::to_string(i + 1) + ',' + std::to_string(s.k);
    number(s.t_lo);
    number(s.t_hi);
    o += ',' + (s.cell == runtime::kNoCell ? std::string() : std::to_string(s.cell));
    for (double q : stepDegrees(r, s, s.q)) number(q);
    for (double v : {s.U, s.Lw, s.perf}) number(v);
    o += ',';
    appendCsvField(faultName(spec, s.worst_fault), &o);
    const auto [end_cell, end_k] = endpoint(r, s);
    o += ',' + (end_cell == runtime::kNoCell
                    ? ","
                    : std::to_string(end_cell) + ',' + std::to_string(end_k));
    if (ji) {
      number(s.t);
      o +=
          std::string(",") + (s.in_cell ? "true" : "false") + ',' + (s.violates ? "true" : "false");
    }
    if (pos) {
      for (int k = 0; k < 3; ++k) number(s.position ? (*s.position)[k] : NAN);
    }
    o += '\n';
  }
  return o;
}

std::string timeCellsCsvHeader(const runtime::CompiledSpec& spec, const TimeRun& r) {
  std::string line = "id,k,t_lo,t_hi";
  for (int j = 0; j < r.table.lattice.dims(); ++j) line += ",x" + std::to_string(j + 1);
  line += ",status,U,Lw,worst_fault";
  for (const runtime::FaultSpec& f : spec.faults) {
    line.push_back(',');
    appendCsvField("L_" + f.name, &line);
  }
  return line + ",perf\n";
}

void appendTimeCellsCsvRow(StId s, const runtime::CompiledSpec& spec, const TimeRun& r,
                           std::vector<int32_t>* x, std::string* line) {
  const runtime::TimeTable& t = r.table;
  const int k = t.sliceOf(s);
  *line += std::to_string(s) + ',' + std::to_string(k);
  line->push_back(',');
  appendNumber(t.tLo(k), line);
  line->push_back(',');
  appendNumber(t.tHi(k), line);
  t.lattice.coords(t.cellOf(s), *x);
  for (int32_t xi : *x) *line += ',' + std::to_string(xi);
  *line += std::string(",") + runtime::statusName(t.status[s]);
  const bool inside = t.status[s] == runtime::CellStatus::kInside;
  auto value = [&](int16_t last) {
    line->push_back(',');
    if (inside) appendNumber(runtime::sliceEnd(t, last), line);
  };
  value(r.rec.U.last[s]);
  value(r.rec.lw_last[s]);
  line->push_back(',');
  if (inside) appendCsvField(faultName(spec, r.rec.worst[s]), line);
  for (const runtime::TimeFault& f : r.rec.faults) value(f.rec.last[s]);
  line->push_back(',');
  if (inside) appendNumber(r.paths.perf.at(t, r.rec, s), line);
  line->push_back('\n');
}

bool writeTimeCellsCsv(const std::string& path, const runtime::CompiledSpec& spec, const TimeRun& r,
                       const runtime::RunControl& control, std::string* error, FileDigest* digest) {
  AtomicFileWriter out(path);
  out.write(timeCellsCsvHeader(spec, r));
  std::vector<int32_t> x(static_cast<std::size_t>(r.table.lattice.dims()));
  std::string line;
  for (StId s = 0; s < r.table.size() && out.ok(); ++s) {
    if ((s & 0xffff) == 0 && control.stopRequested()) {
      *error = "writing '" + path + "' interrupted; nothing was written";
      return false;
    }
    line.clear();
    appendTimeCellsCsvRow(s, spec, r, &x, &line);
    out.write(line);
  }
  return out.commit(error, digest);
}

void printTimeSummary(const runtime::CompiledSpec& spec, const runtime::DecomposeOptions& options,
                      const TimeRun& r) {
  fmt::print(
      "{}: time-extended, {} q-cells x {} slices (tau = {:g}) = {} space-time cells: "
      "{} inside, {} outside, {} mixed, {} unknown ({})\n",
      spec.name, r.stats.q_cells, r.table.n_t, r.table.tau(), r.stats.cells, r.stats.inside,
      r.stats.outside, r.stats.mixed, r.stats.unknown,
      containmentModeName(options.containment.mode));
  const runtime::TimePathsResult& p = r.paths;
  if (spec.paths.empty()) return;
  if (p.has_ft) {
    fmt::print("FT path: {} steps (slices 0..{}), mean L_w {:.4g}", p.ft.size(), p.ft_last_slice,
               p.ft_mean_Lw);
  } else {
    fmt::print("FT path: none ({})", p.ft_message);
  }
  if (p.has_ji) {
    fmt::print("; JI: {} steps, mean L_w {:.4g}, {} violating the task", p.ji.size(), p.ji_mean_Lw,
               p.ji_violations);
  }
  fmt::print("\n");
  if (!p.ji_message.empty()) fmt::print("{}\n", p.ji_message);
}

}  // namespace lc::cli
