#include "src/time_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "runtime/time/time_decompose.h"
#include "runtime/time/time_paths.h"
#include "runtime/time/time_recovery.h"
#include "src/atomic_file.h"
#include "src/cells_csv.h"
#include "src/exit_codes.h"
#include "src/report_decomposition.h"
#include "src/terminal.h"

namespace lc::cli {

namespace {

using nlohmann::json;
using runtime::StId;
using runtime::TimeStep;
using Clock = std::chrono::steady_clock;

constexpr double kRadToDeg = 180.0 / M_PI;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string faultName(const runtime::CompiledSpec& spec, int w) {
  return w >= 0 && static_cast<std::size_t>(w) < spec.faults.size() ? spec.faults[w].name : "";
}

struct TimeRun {
  runtime::TimeTable table;
  runtime::TimeDecomposeStats stats;
  runtime::TimeRecoveryResult rec;
  runtime::TimePathsResult paths;
  json timings = json::object();
};

/// The worst-case fault's recovery motion end from a step's space-time cell.
std::pair<runtime::CellId, int> endpoint(const TimeRun& r, const TimeStep& s) {
  if (s.violates || s.cell == runtime::kNoCell || s.worst_fault < 0) return {runtime::kNoCell, -1};
  const auto hops = runtime::followHops(r.table, r.rec.faults[s.worst_fault].rec, s.cell, s.k);
  return {r.table.cellOf(hops.back()), r.table.sliceOf(hops.back())};
}

json timeJson(const runtime::CompiledSpec& spec, const TimeRun& r) {
  const double width_deg = 360.0 / spec.grid.n_d;
  return {{"mode", "time-extended"},
          {"n_t", r.table.n_t},
          {"tau", r.table.tau()},
          {"horizon", r.table.horizon},
          {"speed_bound_deg_per_t", width_deg / r.table.tau()},
          {"reason", spec.time.reason},
          {"reason_where", spec.time.reason_where},
          {"inside_per_slice", r.stats.inside_per_slice}};
}

json stepJson(const runtime::CompiledSpec& spec, const TimeRun& r, const TimeStep& s, bool ji) {
  json q = json::array(), centre = json::array();
  for (double v : s.q) q.push_back(v * kRadToDeg);
  for (double v : s.centre) centre.push_back(v * kRadToDeg);
  json j = {{"k", s.k},       {"t_lo", s.t_lo},    {"t_hi", s.t_hi},
            {"cell", s.cell == runtime::kNoCell ? json(nullptr) : json(s.cell)},
            {"q_deg", q},     {"centre_deg", centre},
            {"U", num(s.U)},  {"Lw", num(s.Lw)},   {"perf", num(s.perf)},
            {"worst_fault", s.worst_fault >= 0 ? json(faultName(spec, s.worst_fault)) : json(nullptr)}};
  const auto [end_cell, end_k] = endpoint(r, s);
  j["endpoint"] = end_cell == runtime::kNoCell ? json(nullptr)
                                               : json({{"cell", end_cell}, {"k", end_k}});
  if (ji) {
    j["t"] = num(s.t);
    j["violates"] = s.violates;
    j["in_cell"] = s.in_cell;
  }
  if (s.position) j["position_mm"] = {(*s.position)[0], (*s.position)[1], (*s.position)[2]};
  return j;
}

json buildResults(const runtime::CompiledSpec& spec, const runtime::DecomposeOptions& options,
                  const TimeRun& r) {
  json results = resultsHeaderJson(spec);
  results["time"] = timeJson(spec, r);
  results["cells"] = {{"q_cells", r.stats.q_cells},      {"space_time_cells", r.stats.cells},
                      {"inside", r.stats.inside},        {"outside", r.stats.outside},
                      {"unknown", r.stats.unknown}};
  results["containment"] = {{"mode", containmentModeName(options.containment.mode)},
                            {"split_depth", options.containment.split_depth},
                            {"certified_gap", num(r.stats.containment_gap)},
                            {"literal_decisions", r.stats.literal_decisions},
                            {"varying_literal_decisions", r.stats.varying_decisions},
                            {"whole_formula_calls", r.stats.whole_formula_calls}};
  json faults = json::array();
  for (std::size_t f = 0; f < spec.faults.size(); ++f) {
    const runtime::TimeFault& tf = r.rec.faults[f];
    faults.push_back({{"name", spec.faults[f].name},
                      {"kind", spec.faults[f].kind == runtime::FaultSpec::Kind::kFrozen ? "frozen"
                                                                                        : "static"},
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
    for (double v : p.motion_start) start.push_back(v * kRadToDeg);
    for (double v : p.ji_target) target.push_back(v * kRadToDeg);
    paths = {{"ft", {{"has_path", p.has_ft},
                     {"message", p.ft_message},
                     {"last_slice", p.ft_last_slice},
                     {"start_cell", p.start_snap.cell},
                     {"start_snapped", !p.start_snap.contained},
                     {"motion_start_deg", start},
                     {"mean_Lw", num(p.ft_mean_Lw)},
                     {"steps", ft}}},
             {"ji", {{"has_path", p.has_ji},
                     {"message", p.ji_message},
                     {"target_deg", target},
                     {"target_source", p.ji_target_source},
                     {"violations", p.ji_violations},
                     {"snapped_steps", p.ji_snapped},
                     {"mean_Lw", num(p.ji_mean_Lw)},
                     {"steps", ji}}}};
  }
  results["paths"] = paths;
  results["timings_s"] = r.timings;
  return results;
}

std::string pathCsv(const runtime::CompiledSpec& spec, const TimeRun& r,
                    const std::vector<TimeStep>& steps, bool ji) {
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
    for (double q : s.q) number(q * kRadToDeg);
    for (double v : {s.U, s.Lw, s.perf}) number(v);
    o += ',';
    appendCsvField(faultName(spec, s.worst_fault), &o);
    const auto [end_cell, end_k] = endpoint(r, s);
    o += ',' + (end_cell == runtime::kNoCell ? "," : std::to_string(end_cell) + ',' +
                                                          std::to_string(end_k));
    if (ji) {
      number(s.t);
      o += std::string(",") + (s.in_cell ? "true" : "false") + ',' +
           (s.violates ? "true" : "false");
    }
    if (pos) {
      for (int k = 0; k < 3; ++k) number(s.position ? (*s.position)[k] : NAN);
    }
    o += '\n';
  }
  return o;
}

/// cells.csv: one row per space-time cell in the limits (id unique: k * q_cells + c).
bool writeCells(const std::string& path, const runtime::CompiledSpec& spec, const TimeRun& r,
                const runtime::RunControl& control, std::string* error) {
  AtomicFileWriter out(path);
  const runtime::TimeTable& t = r.table;
  const int dims = t.lattice.dims();
  std::string line = "id,k,t_lo,t_hi";
  for (int j = 0; j < dims; ++j) line += ",x" + std::to_string(j + 1);
  line += ",status,U,Lw,worst_fault";
  for (const runtime::FaultSpec& f : spec.faults) {
    line.push_back(',');
    appendCsvField("L_" + f.name, &line);
  }
  line += ",perf\n";
  out.write(line);
  std::vector<int32_t> x(dims);
  for (StId s = 0; s < t.size() && out.ok(); ++s) {
    if ((s & 0xffff) == 0 && control.stopRequested()) {
      *error = "writing '" + path + "' interrupted; nothing was written";
      return false;
    }
    line.clear();
    const int k = t.sliceOf(s);
    line += std::to_string(s) + ',' + std::to_string(k);
    line.push_back(',');
    appendNumber(t.tLo(k), &line);
    line.push_back(',');
    appendNumber(t.tHi(k), &line);
    t.lattice.coords(t.cellOf(s), x);
    for (int32_t xi : x) line += ',' + std::to_string(xi);
    line += std::string(",") + runtime::statusName(t.status[s]);
    const bool inside = t.status[s] == runtime::CellStatus::kInside;
    auto value = [&](int16_t last) {
      line.push_back(',');
      if (inside) appendNumber(runtime::sliceEnd(t, last), &line);
    };
    value(r.rec.U.last[s]);
    value(r.rec.lw_last[s]);
    line.push_back(',');
    if (inside) appendCsvField(faultName(spec, r.rec.worst[s]), &line);
    for (const runtime::TimeFault& f : r.rec.faults) value(f.rec.last[s]);
    line.push_back(',');
    if (inside && !r.paths.perf.empty()) appendNumber(r.paths.perf[s], &line);
    line.push_back('\n');
    out.write(line);
  }
  return out.commit(error);
}

int fail(const runtime::StageResult& r) {
  removeTemporaries();
  printError(r.message);
  return exitCodeFor(r.status);
}

void printSummary(const runtime::CompiledSpec& spec, const runtime::DecomposeOptions& options,
                  const TimeRun& r, const std::string& dir, bool export_cells) {
  std::printf("%s: time-extended, %llu q-cells x %d slices (tau = %g) = %llu space-time cells: "
              "%llu inside, %llu outside, %llu unknown (%s)\n",
              spec.name.c_str(), static_cast<unsigned long long>(r.stats.q_cells), r.table.n_t,
              r.table.tau(), static_cast<unsigned long long>(r.stats.cells),
              static_cast<unsigned long long>(r.stats.inside),
              static_cast<unsigned long long>(r.stats.outside),
              static_cast<unsigned long long>(r.stats.unknown),
              containmentModeName(options.containment.mode));
  const runtime::TimePathsResult& p = r.paths;
  if (!spec.paths.empty()) {
    std::printf("FT path: %zu steps (slices 0..%d), mean L_w %.4g", p.ft.size(),
                p.ft_last_slice, p.ft_mean_Lw);
    if (p.has_ji) {
      std::printf("; JI: %zu steps, mean L_w %.4g, %d violating the task", p.ji.size(),
                  p.ji_mean_Lw, p.ji_violations);
    }
    std::printf("\n");
    if (!p.ji_message.empty()) std::printf("%s\n", p.ji_message.c_str());
  }
  std::printf("timings (s):");
  for (const auto& [k, v] : r.timings.items()) std::printf(" %s %.2f", k.c_str(), v.get<double>());
  std::printf("\nwrote %s/{results.json%s%s}\n", dir.c_str(),
              spec.paths.empty() ? "" : ", ft_path.csv, ji_path.csv",
              export_cells ? ", cells.csv" : "");
}

}  // namespace

int runTimeExtended(const runtime::CompiledSpec& spec, const runtime::DecomposeOptions& options,
                    const runtime::RunControl& control, const std::string& out_dir,
                    bool export_cells, bool quiet) {
  const auto t0 = Clock::now();
  TimeRun r;
  if (runtime::StageResult s =
          runtime::decomposeTime(spec, options, control, &r.table, &r.stats);
      !s.ok()) {
    return fail(s);
  }
  r.timings["decompose"] = since(t0);
  auto t = Clock::now();
  if (runtime::StageResult s =
          runtime::computeTimeRecovery(spec, r.table, options, control, &r.rec);
      !s.ok()) {
    return fail(s);
  }
  r.timings["recovery"] = since(t);
  t = Clock::now();
  r.paths = runtime::computeTimePaths(spec, r.table, r.rec, control);
  if (!r.paths.status.ok()) return fail(r.paths.status);
  r.timings["paths"] = since(t);
  for (const std::string& w : r.paths.warnings) printWarning(w);

  std::string error;
  if (!makeDirectories(out_dir, &error)) {
    printError(error);
    return kExitSpecError;
  }
  t = Clock::now();
  bool ok = true;
  const bool has_paths = !spec.paths.empty();
  // Files a time-free run into this folder may have left, which would not describe this run.
  std::vector<std::string> stale = {"recovery.lcrec", "slice.svg", "fig4.svg"};
  if (!has_paths) stale.insert(stale.end(), {"ft_path.csv", "ji_path.csv", "fig4.svg", "time.svg"});
  for (const std::string& f : stale) {
    std::error_code ec;
    std::filesystem::remove(out_dir + "/" + f, ec);
  }
  if (has_paths) {
    ok = writeFileAtomic(out_dir + "/ft_path.csv", pathCsv(spec, r, r.paths.ft, false), &error) &&
         writeFileAtomic(out_dir + "/ji_path.csv", pathCsv(spec, r, r.paths.ji, true), &error);
  }
  if (ok && export_cells) ok = writeCells(out_dir + "/cells.csv", spec, r, control, &error);
  r.timings["write"] = since(t);
  r.timings["total"] = since(t0);
  if (ok) {
    ok = writeFileAtomic(out_dir + "/results.json", buildResults(spec, options, r).dump(2) + "\n", &error);
  }
  if (!ok) {
    removeTemporaries();
    printError(error);
    return control.stopRequested() ? exitCodeFor(control.stopResult("writing").status)
                                   : kExitSpecError;
  }
  if (!quiet) printSummary(spec, options, r, out_dir, export_cells);
  return kExitOk;
}

}  // namespace lc::cli
