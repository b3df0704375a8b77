// lcrun report OUTDIR [--spec SPEC [--set k=v]...] [--output FILE]: report.html for a finished
// run from its folder's files (results.json, ft_trajectory.json, recovery.lcrec, cells.csv when
// written), the spec compiled again for the robot's kinematics (docs/outputs.md).

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "runtime/recovery/recovery_store.h"
#include "runtime/time/time_store.h"
#include "src/cli/commands.h"
#include "src/io/output_folder.h"
#include "src/io/output_manifest.h"
#include "src/pipeline/compile_spec.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/terminal.h"
#include "src/report/html_report.h"
#include "src/report/report_data.h"
#include "src/svg/arm_svg.h"

namespace lc::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The JSON file `name` of the folder: false (and *error) when it exists but cannot be read or
/// parsed; *out null when it does not exist.
bool readJson(const std::string& dir, const char* name, json* out, std::string* error) {
  const std::string path = (fs::path(dir) / name).string();
  *out = nullptr;
  std::error_code ec;
  if (!fs::exists(path, ec)) return true;
  std::string text;
  if (!readRegularFile(path, 256u << 20, &text, error)) return false;
  *out = json::parse(text, nullptr, false);
  if (out->is_discarded() || !out->is_object()) {
    *error = "'" + path + "' is not a JSON object: is it a file lcrun wrote?";
    return false;
  }
  return true;
}

/// The run's --set overrides as results.json "params" records them (numbers and vectors).
std::vector<std::string> runSets(const json& results) {
  std::vector<std::string> sets;
  if (!results.contains("params") || !results["params"].is_array()) return sets;
  for (const json& p : results["params"]) {
    if (!p.is_object() || p.value("overridden", false) != true || !p.contains("name")) continue;
    const json& v = p["value"];
    std::string text;
    if (v.is_number()) text = fmt::format("{}", v.get<double>());
    if (v.is_array()) {
      for (const json& x : v)
        text += (text.empty() ? "[" : ", ") + fmt::format("{}", x.get<double>());
      text += "]";
    }
    if (!text.empty()) sets.push_back(p["name"].get<std::string>() + "=" + text);
  }
  return sets;
}

/// cells.csv's verdict and util columns by cell id (id, x1..xn, status, util_lo, util_hi lead
/// each row), or false when the folder has none.
bool readCellFacts(const std::string& dir, int dims, std::vector<CellFacts>* facts) {
  std::ifstream in(fs::path(dir) / kCellsFile);
  std::string line;
  if (!in || !std::getline(in, line)) return false;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::size_t at = 0;
    while (f.size() < static_cast<std::size_t>(dims) + 4) {
      const std::size_t comma = line.find(',', at);
      f.push_back(line.substr(at, comma - at));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    if (f.size() < static_cast<std::size_t>(dims) + 4) return false;
    char* end = nullptr;
    const uint64_t id = std::strtoull(f[0].c_str(), &end, 10);
    if (end == f[0].c_str() || id > (1ull << 40)) return false;
    if (facts->size() <= id) facts->resize(id + 1, {"unknown", std::nan(""), std::nan("")});
    const auto number = [](const std::string& s) {
      return s.empty() ? std::nan("") : std::strtod(s.c_str(), nullptr);
    };
    (*facts)[id] = {f[dims + 1], number(f[dims + 2]), number(f[dims + 3])};
  }
  return true;
}

/// The run's spec compiled again (--spec, else results.json's path with the run's overrides),
/// checked to be the spec the folder was written for. kExitOk, or the exit code after saying why.
int compileRunSpec(const ReportArgs& args, const json& results, lang::CompileResult* compiled) {
  std::string spec = args.spec;
  if (spec.empty() && results.contains("spec") && results["spec"].is_object())
    spec = results["spec"].value("path", "");
  const std::vector<std::string> sets = args.spec.empty() ? runSets(results) : args.sets;
  *compiled = compileAndReport(spec, sets, nullptr, 0, args.robot_root);
  if (!compiled->ok()) {
    printError(
        "lcrun report compiles the run's spec for the robot's kinematics: give it with "
        "--spec SPEC (and the run's --set values)");
    return kExitSpecError;
  }
  const std::string hash = fmt::format("{:016x}", compiled->spec.hash);
  const std::string want = results.contains("spec") && results["spec"].is_object()
                               ? results["spec"].value("hash", "?")
                               : "?";
  if (want != hash) {
    printError("'" + spec + "' (hash " + hash + ") is not the spec '" + args.out_dir +
               "' was written for (hash " + want +
               "): give it with --spec SPEC and the run's --set values");
    return kExitSpecError;
  }
  return kExitOk;
}

/// The frames, the goal and the cells of the page from the compiled spec and cells.csv.
void addSpecSources(const lang::CompileResult& compiled, const std::vector<CellFacts>& cells,
                    ReportSources* s) {
  const runtime::Tape& frames = compiled.frames_tape;
  if (!frames.outputs.empty()) {
    s->frames = [&frames](std::span<const double> q, std::vector<std::array<double, 3>>* o) {
      return frameOrigins(frames, q, o);
    };
  }
  s->no_robot = "the spec has no robot model (its task is over abstract joints)";
  if (const auto& goal = compiled.spec.report.goal_mm) {
    s->goal_mm = *goal;
    s->has_goal = true;
  }
  if (!cells.empty()) {
    s->cells = [&cells](runtime::CellId c) {
      return c < cells.size() ? cells[c] : CellFacts{"unknown", std::nan(""), std::nan("")};
    };
  }
  s->cells_missing = "the folder has no cells.csv (run with --export-cells for util here)";
}

}  // namespace

int runReport(const ReportArgs& args) {
  std::string error;
  json results, trajectory;
  if (!readJson(args.out_dir, kResultsFile, &results, &error) ||
      !readJson(args.out_dir, "ft_trajectory.json", &trajectory, &error)) {
    printError(error);
    return kExitSpecError;
  }
  if (results.is_null()) {
    printError("'" + args.out_dir + "' holds no results.json: is it the folder of a finished run?");
    return kExitSpecError;
  }
  std::vector<std::string> files = {kResultsFile};
  if (!trajectory.is_null()) files.push_back("ft_trajectory.json");
  const bool time_extended = results.contains("time") && results["time"].is_object() &&
                             results["time"].value("mode", "") == "time-extended";
  const std::string store_path = (fs::path(args.out_dir) / kRecoveryFile).string();
  runtime::RecoveryStore store;
  runtime::TimeRecoveryStore time_store;
  std::error_code ec;
  const bool has_store = fs::exists(store_path, ec);
  if (has_store) {
    const runtime::StageResult r = time_extended
                                       ? runtime::loadTimeRecoveryStore(store_path, &time_store)
                                       : runtime::loadRecoveryStore(store_path, &store);
    if (!r.ok()) {
      printError(r.message);
      return kExitSpecError;
    }
    files.push_back(kRecoveryFile);
  }
  if (!checkOutputSet(args.out_dir, files, {}, &error)) {
    printError(error);
    return kExitSpecError;
  }
  lang::CompileResult compiled;
  if (const int rc = compileRunSpec(args, results, &compiled); rc != kExitOk) return rc;
  std::vector<CellFacts> cells;
  if (has_store && !time_extended && !readCellFacts(args.out_dir, store.lattice.dims(), &cells))
    cells.clear();
  ReportSources s;
  s.results = &results;
  s.ft_trajectory = trajectory.is_null() ? nullptr : &trajectory;
  s.store = has_store && !time_extended ? &store : nullptr;
  s.time_store = has_store && time_extended ? &time_store : nullptr;
  addSpecSources(compiled, cells, &s);
  const std::string out =
      args.output.empty() ? (fs::path(args.out_dir) / kReportFile).string() : args.output;
  FileDigest digest;
  if (!writeFileAtomic(out, reportHtml(reportData(s)), &error, &digest)) {
    printError(error);
    return kExitSpecError;
  }
  // Written into the run's folder, the page joins its set: the manifest lists it, so the next
  // run into the folder replaces it as lcrun's own (docs/outputs.md).
  if (args.output.empty() && !addToManifest(args.out_dir, kReportFile, digest, &error)) {
    printError(error);
    return kExitSpecError;
  }
  return kExitOk;
}

}  // namespace lc::cli
