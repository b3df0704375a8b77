// lcrun query OUTDIR --at A,B,... --fault NAME [--spec SPEC]: the stored recovery motion from a
// configuration under a fault (docs/semantics.md 5), read from OUTDIR/recovery.lcrec without
// recomputing anything. Prints JSON on stdout.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lang/diagnostics.h"
#include "runtime/recovery/recovery_store.h"
#include "src/cli_values.h"
#include "src/compile_spec.h"
#include "src/exit_codes.h"
#include "src/terminal.h"
#include "src/commands.h"
#include "src/output_folder.h"

namespace lc::cli {

namespace {

/// "frozen( 3, 2 )" -> "frozen(2,3)", the spelling the spec's fault list uses (joint numbers
/// ascending, no spaces); any other text is returned as it is.
std::string canonicalFaultName(const std::string& text) {
  std::string t;
  for (char c : text) {
    if (c != ' ' && c != '\t') t += c;
  }
  if (t.rfind("frozen(", 0) != 0 || t.back() != ')') return text;
  std::vector<long> joints;
  std::size_t pos = 7;
  while (pos < t.size() - 1) {
    std::size_t end = t.find(',', pos);
    if (end == std::string::npos || end > t.size() - 1) end = t.size() - 1;
    const std::string item = t.substr(pos, end - pos);
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos ||
        item.size() > 6) {
      return text;
    }
    joints.push_back(std::stol(item));
    pos = end + 1;
  }
  if (joints.empty()) return text;
  std::sort(joints.begin(), joints.end());
  std::string out = "frozen(";
  for (std::size_t k = 0; k < joints.size(); ++k) out += (k ? "," : "") + std::to_string(joints[k]);
  return out + ")";
}

constexpr double kRadToDeg = 180.0 / M_PI;

struct QueryArgs {
  std::string out_dir;
  std::string at;
  std::string fault;
  std::string spec;
  std::vector<std::string> sets;
};

/// OUTDIR/recovery.lcrec, or the path itself when it names anything but a folder (the loader
/// then refuses what is not a regular file).
std::string storePath(const std::string& out_dir) {
  std::error_code ec;
  const auto st = std::filesystem::status(out_dir, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_directory(st)) return out_dir;
  return (std::filesystem::path(out_dir) / "recovery.lcrec").string();
}

std::string unknownFaultMessage(const runtime::RecoveryStore& store, const std::string& name) {
  std::vector<std::string> names;
  for (const runtime::StoredFault& f : store.faults) names.push_back(f.name);
  std::string msg = "unknown fault '" + name + "'";
  const std::string close = lang::closestName(name, names);
  if (!close.empty()) msg += "; did you mean '" + close + "'?";
  msg += " (faults in this file:";
  for (const std::string& n : names) msg += " " + n;
  return msg + (names.empty() ? " none)" : ")");
}

/// "the point (...) deg lies in no cell: joint 2 at 50 deg is outside the cells' range [...]".
std::string noCellMessage(const runtime::Lattice& lat, const std::vector<double>& q_deg) {
  std::ostringstream msg;
  msg << "the point (" ;
  for (std::size_t j = 0; j < q_deg.size(); ++j) msg << (j ? ", " : "") << q_deg[j];
  msg << ") deg lies in no cell of the lattice";
  for (int j = 0; j < lat.dims(); ++j) {
    const runtime::LatticeAxis& ax = lat.axis(j);
    const double lo = ax.lo * kRadToDeg, hi = (ax.lo + ax.count * ax.width) * kRadToDeg;
    if (!(q_deg[j] >= lo - 1e-9 && q_deg[j] <= hi + 1e-9)) {
      msg << ": joint " << j + 1 << " at " << q_deg[j] << " deg is outside the cells' range ["
          << lo << ", " << hi << "] deg";
      break;
    }
  }
  return msg.str();
}

/// Why fault w has no recovery at cell c: the cell is not inside the task (a static fault that
/// the task survives but the fault does not is "violated", answered by pathJson).
std::string notApplicableMessage(const runtime::RecoveryStore& store, int w, runtime::CellId c) {
  return "fault '" + store.faults[w].name + "' is not applicable at cell " + std::to_string(c) +
         ": the cell is not inside the task's feasible set";
}

/// What the two longevities mean (docs/semantics.md 5), printed beside them.
constexpr const char* kLMeaning =
    "the paper's longevity: util_hi of the recovery target, the best utility reachable in it "
    "(optimistic by up to the target cell's utility spread)";
constexpr const char* kLloMeaning =
    "guaranteed longevity: util_lo of the recovery target, a utility the robot reaches for sure "
    "with this fault";

/// The waypoints of a recovery motion (degrees): cell centres, except that the joints the fault
/// freezes stay at the value they froze at, the query's --at value (docs/semantics.md 5 revised).
nlohmann::json waypoints(const runtime::RecoveryStore& store, const runtime::StoredFault& f,
                         const std::vector<double>& at_deg, const runtime::StoredPath& path) {
  nlohmann::json q_deg = nlohmann::json::array();
  std::vector<double> centre(static_cast<std::size_t>(store.lattice.dims()));
  for (runtime::CellId c : path.cells) {
    store.lattice.centreDeg(c, centre);
    for (int j : f.frozen) centre[static_cast<std::size_t>(j)] = at_deg[static_cast<std::size_t>(j)];
    q_deg.push_back(centre);
  }
  return q_deg;
}

nlohmann::json pathJson(const runtime::RecoveryStore& store, int w, runtime::CellId start,
                        const std::vector<double>& at_deg, const runtime::StoredPath& path) {
  const runtime::StoredFault& f = store.faults[w];
  nlohmann::json frozen = nlohmann::json::array();
  for (int j : f.frozen) frozen.push_back(j + 1);
  nlohmann::json j = {{"fault", f.name},
                      {"at_deg", at_deg},
                      {"cell", start},
                      {"frozen_joints", frozen},
                      {"violated", path.violated},
                      {"L", path.L},
                      {"L_lo", path.L_lo},
                      {"L_meaning", kLMeaning},
                      {"L_lo_meaning", kLloMeaning}};
  if (path.violated) {
    j["message"] = "fault '" + f.name + "' violates the task at once in cell " +
                   std::to_string(start) +
                   " (the cell is inside the task but not inside it with the fault): no "
                   "recovery motion, L = L_lo = 0";
    j["cells"] = nlohmann::json::array();
    j["q_deg"] = nlohmann::json::array();
    j["steps"] = nullptr;
    j["target"] = nullptr;
    return j;
  }
  j["cells"] = path.cells;
  j["q_deg"] = waypoints(store, f, at_deg, path);
  j["steps"] = path.cells.size() - 1;
  j["target"] = path.cells.back();
  return j;
}

int runQuery(const QueryArgs& args) {
  std::vector<double> at_deg;
  std::string error;
  if (!parseNumberList(args.at, &at_deg, &error)) {
    printError("--at: " + error);
    return kExitUsageError;
  }
  const std::string path = storePath(args.out_dir);
  runtime::RecoveryStore store;
  if (runtime::StageResult r = runtime::loadRecoveryStore(path, &store); !r.ok()) {
    printError(r.message);
    return kExitSpecError;
  }
  // A folder: its recovery.lcrec and results.json must be the set its manifest lists, never
  // files of two runs (docs/outputs.md). The file's digest comes from the one read above.
  if (path != args.out_dir &&
      !checkOutputSet(args.out_dir, {"recovery.lcrec", "results.json"},
                      {{"recovery.lcrec", {store.file_bytes, store.file_fnv1a64}}}, &error)) {
    printError(error);
    return kExitSpecError;
  }
  if (!args.spec.empty()) {
    const lang::CompileResult compiled = compileAndReport(args.spec, args.sets);
    if (!compiled.ok()) return kExitSpecError;
    if (runtime::StageResult r = runtime::checkStoreSpec(store, compiled.spec.hash, path);
        !r.ok()) {
      printError(r.message);
      return kExitSpecError;
    }
  }
  if (static_cast<int>(at_deg.size()) != store.lattice.dims()) {
    const std::size_t n = at_deg.size();
    printError("--at gives " + std::to_string(n) + (n == 1 ? " value" : " values") +
               "; the spec has " + std::to_string(store.lattice.dims()) +
               " task joints (one angle per joint, in degrees: --at A,B,...)");
    return kExitUsageError;
  }
  const int w = store.faultIndex(canonicalFaultName(args.fault));
  if (w < 0) {
    printError(unknownFaultMessage(store, args.fault));
    return kExitSpecError;
  }
  std::vector<double> q(at_deg.size());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = at_deg[j] / kRadToDeg;
  const runtime::CellId cell = store.lattice.containing(q);
  if (cell == runtime::kNoCell) {
    printError(noCellMessage(store.lattice, at_deg));
    return kExitSpecError;
  }
  const runtime::StoredPath p = store.path(w, cell);
  if (p.cells.empty()) {
    printError(notApplicableMessage(store, w, cell));
    return kExitSpecError;
  }
  std::cout << pathJson(store, w, cell, at_deg, p).dump(2) << "\n";
  return kExitOk;
}

}  // namespace

void addQueryCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<QueryArgs>();
  auto* sub = app.add_subcommand(
      "query", "Print the stored recovery motion from a configuration under a fault (JSON)");
  sub->add_option("outdir", args->out_dir, "Output folder of lcrun recover (or the .lcrec file)")
      ->required();
  sub->add_option("--at", args->at, "Configuration A,B,... in degrees, one per task joint")
      ->required();
  sub->add_option("--fault", args->fault, "Fault name, e.g. 'frozen(2)'")->required();
  sub->add_option("--spec", args->spec, "Check that the file was written for this spec");
  sub->add_option("--set", args->sets, "With --spec: parameter override name=value");
  sub->callback([args, exit_code] { *exit_code = runQuery(*args); });
}

}  // namespace lc::cli
