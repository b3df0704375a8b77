// lcrun query OUTDIR --at A,B,... [--t T] --fault NAME [--spec SPEC] [--trajectory FILE
//   [--max-speed DEG] [--trajectory-rate HZ]]: the stored recovery
// motion from a configuration (at a time, for a time-extended run) under a fault
// (docs/semantics.md 5, 9), read from OUTDIR/recovery.lcrec without recomputing anything.
// Prints JSON on stdout. A time-free file (version 2) answers without --t, a time-extended one
// (version 3) only with it; each refuses the other use (docs/recovery_format.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lang/diagnostics.h"
#include "runtime/recovery/recovery_store.h"
#include "runtime/time/time_store.h"
#include "src/cli_values.h"
#include "src/compile_spec.h"
#include "src/exit_codes.h"
#include "src/terminal.h"
#include "src/commands.h"
#include "src/output_folder.h"
#include "src/atomic_file.h"
#include "runtime/paths/trajectory.h"
#include "src/trajectory_report.h"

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


/// OUTDIR/recovery.lcrec, or the path itself when it names anything but a folder (the loader
/// then refuses what is not a regular file).
std::string storePath(const std::string& out_dir) {
  std::error_code ec;
  const auto st = std::filesystem::status(out_dir, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_directory(st)) return out_dir;
  return (std::filesystem::path(out_dir) / "recovery.lcrec").string();
}

std::string unknownFaultMessage(const std::vector<std::string>& names, const std::string& name) {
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
nlohmann::json waypoints(const runtime::Lattice& lattice, const std::vector<int>& frozen,
                         const std::vector<double>& at_deg,
                         const std::vector<runtime::CellId>& cells) {
  nlohmann::json q_deg = nlohmann::json::array();
  std::vector<double> centre(static_cast<std::size_t>(lattice.dims()));
  for (runtime::CellId c : cells) {
    lattice.centreDeg(c, centre);
    for (int j : frozen) centre[static_cast<std::size_t>(j)] = at_deg[static_cast<std::size_t>(j)];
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
  j["q_deg"] = waypoints(store.lattice, f.frozen, at_deg, path.cells);
  j["steps"] = path.cells.size() - 1;
  j["target"] = path.cells.back();
  return j;
}

/// What both file versions have, for the checks every query makes.
struct StoreFacts {
  const runtime::Lattice* lattice = nullptr;
  std::vector<std::string> fault_names;
  uint64_t spec_hash = 0, file_bytes = 0, file_fnv1a64 = 0;
  const char* rerun = "";  ///< the command that writes this version ("lcrun recover")
};

/// The checks of every query after the file is read: the folder's set (manifest), --spec, the
/// length of --at, the fault, the cell holding --at. kExitOk with *w and *cell set, or the
/// exit code after printing why.
int locate(const QueryArgs& args, const std::string& path, const StoreFacts& facts,
           const std::vector<double>& at_deg, int* w, runtime::CellId* cell,
           std::optional<lang::CompileResult>* compiled_spec = nullptr) {
  std::string error;
  // A folder: its recovery.lcrec and results.json must be the set its manifest lists, never
  // files of two runs (docs/outputs.md). The file's digest comes from the one read already.
  if (path != args.out_dir &&
      !checkOutputSet(args.out_dir, {"recovery.lcrec", "results.json"},
                      {{"recovery.lcrec", {facts.file_bytes, facts.file_fnv1a64}}}, &error)) {
    printError(error);
    return kExitSpecError;
  }
  if (!args.spec.empty()) {
    lang::CompileResult compiled = compileAndReport(args.spec, args.sets);
    if (!compiled.ok()) return kExitSpecError;
    if (runtime::StageResult r = runtime::store::checkSpecHash(
            facts.spec_hash, compiled.spec.hash, path, facts.rerun);
        !r.ok()) {
      printError(r.message);
      return kExitSpecError;
    }
    if (compiled_spec != nullptr) *compiled_spec = std::move(compiled);
  }
  const runtime::Lattice& lattice = *facts.lattice;
  if (static_cast<int>(at_deg.size()) != lattice.dims()) {
    const std::size_t n = at_deg.size();
    printError("--at gives " + std::to_string(n) + (n == 1 ? " value" : " values") +
               "; the spec has " + std::to_string(lattice.dims()) +
               " task joints (one angle per joint, in degrees: --at A,B,...)");
    return kExitUsageError;
  }
  const std::string name = canonicalFaultName(args.fault);
  *w = -1;
  for (std::size_t f = 0; f < facts.fault_names.size() && *w < 0; ++f) {
    if (runtime::store::sameFaultName(facts.fault_names[f], name)) *w = static_cast<int>(f);
  }
  if (*w < 0) {
    printError(unknownFaultMessage(facts.fault_names, args.fault));
    return kExitSpecError;
  }
  std::vector<double> q(at_deg.size());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = at_deg[j] / kRadToDeg;
  *cell = lattice.containing(q);
  if (*cell == runtime::kNoCell) {
    printError(noCellMessage(lattice, at_deg));
    return kExitSpecError;
  }
  return kExitOk;
}

/// What the trajectory of a query is labelled and timed with (docs/trajectories.md): joint
/// names and settings from --spec, else from the folder's results.json (the run's
/// ft_trajectory settings, its lattice's joint names), else q[k] and the defaults; --max-speed
/// and --trajectory-rate win over all of them.
struct QueryTrajectoryContext {
  std::vector<std::string> joint_names;
  TrajectorySettings settings;
};

QueryTrajectoryContext trajectoryContext(const QueryArgs& args, const std::string& path,
                                         const runtime::Lattice& lattice,
                                         const lang::CompileResult* compiled) {
  QueryTrajectoryContext c;
  for (int j = 0; j < lattice.dims(); ++j) c.joint_names.push_back("q[" + std::to_string(j + 1) + "]");
  if (compiled != nullptr) {
    c.joint_names.clear();
    for (const runtime::JointSpec& j : compiled->spec.joints) c.joint_names.push_back(j.name);
    if (!compiled->spec.paths.empty()) c.settings = ftTrajectorySettings(compiled->spec.paths[0], 0);
    if (c.settings.max_speed_from == "spec") c.settings.max_speed_from = "--spec";
    if (c.settings.sample_rate_from == "spec") c.settings.sample_rate_from = "--spec";
  } else if (path != args.out_dir) {  // a folder: its results.json (checked with the set)
    std::string text, error;
    const std::string results = (std::filesystem::path(args.out_dir) / "results.json").string();
    if (readRegularFile(results, 64u << 20, &text, &error)) {
      const nlohmann::json r = nlohmann::json::parse(text, nullptr, false);
      if (r.is_object() && r.contains("lattice") && r["lattice"].is_array() &&
          static_cast<int>(r["lattice"].size()) == lattice.dims()) {
        for (int j = 0; j < lattice.dims(); ++j) {
          const nlohmann::json& a = r["lattice"][j];
          if (a.is_object() && a.contains("joint") && a["joint"].is_string()) {
            c.joint_names[j] = a["joint"].get<std::string>();
          }
        }
      }
      const nlohmann::json* t = r.is_object() && r.contains("trajectory") ? &r["trajectory"] : nullptr;
      if (t != nullptr && t->is_object()) {
        const auto positive = [&](const char* key, double* v) {
          if (!t->contains(key) || !(*t)[key].is_number()) return false;
          *v = (*t)[key].get<double>();
          return std::isfinite(*v) && *v > 0;
        };
        if (positive("max_speed_deg_per_s", &c.settings.max_speed_deg)) {
          c.settings.max_speed_from = "results.json";
        }
        if (positive("sample_rate_hz", &c.settings.sample_rate_hz)) {
          c.settings.sample_rate_from = "results.json";
        }
      }
    }
  }
  if (args.max_speed > 0) {
    c.settings.max_speed_deg = args.max_speed;
    c.settings.max_speed_from = "--max-speed";
  }
  if (args.rate > 0) {
    c.settings.sample_rate_hz = args.rate;
    c.settings.sample_rate_from = "--trajectory-rate";
  }
  return c;
}

/// --trajectory FILE: the recovery motion from --at through the stored cells to the target's
/// centre, the frozen joints held at their --at values (docs/semantics.md 5), written
/// atomically as JSON, or CSV when FILE ends in .csv. Adds "trajectory" to the answer; kExitOk,
/// or the exit code after printing why.
int writeQueryTrajectory(const QueryArgs& args, const std::string& path,
                         const runtime::RecoveryStore& store, int w,
                         const std::vector<double>& at_deg, const runtime::StoredPath& p,
                         const lang::CompileResult* compiled, nlohmann::json* answer) {
  if (p.violated) {
    (*answer)["trajectory"] = noTrajectoryJson("the fault violates the task at once here: there "
                                               "is no recovery motion");
    printWarning("no trajectory written to " + args.trajectory + ": fault '" +
                 store.faults[w].name + "' violates the task at once here");
    return kExitOk;
  }
  const QueryTrajectoryContext c = trajectoryContext(args, path, store.lattice, compiled);
  std::vector<double> start(at_deg.size()), end(at_deg.size());
  for (std::size_t j = 0; j < start.size(); ++j) start[j] = at_deg[j] / kRadToDeg;
  store.lattice.centre(p.cells.back(), end);
  runtime::Trajectory traj;
  if (const runtime::StageResult r = runtime::buildTrajectory(
          store.lattice, p.cells, start, end, store.faults[w].frozen, c.settings.options(), &traj);
      !r.ok()) {
    printError("--trajectory: " + r.message);
    return kExitSpecError;
  }
  nlohmann::json frozen = nlohmann::json::array();
  for (int j : store.faults[w].frozen) frozen.push_back(j + 1);
  const bool csv = std::filesystem::path(args.trajectory).extension() == ".csv";
  const std::string content =
      csv ? trajectoryCsv(traj)
          : trajectoryJson(c.joint_names, traj, c.settings,
                           {{"motion", "recovery"}, {"fault", store.faults[w].name},
                            {"frozen_joints", frozen}, {"at_deg", at_deg}})
                    .dump(1) +
                "\n";
  std::string error;
  if (!writeFileAtomic(args.trajectory, content, &error)) {
    printError(error);
    return kExitSpecError;
  }
  (*answer)["trajectory"] = {{"written", true},
                             {"file", args.trajectory},
                             {"format", csv ? "csv" : "json"},
                             {"max_speed_deg_per_s", c.settings.max_speed_deg},
                             {"max_speed_from", c.settings.max_speed_from},
                             {"sample_rate_hz", c.settings.sample_rate_hz},
                             {"sample_rate_from", c.settings.sample_rate_from},
                             {"duration_s", traj.duration},
                             {"waypoints", traj.waypoints.size()},
                             {"points", traj.points.size()}};
  return kExitOk;
}

int queryTimeFree(const QueryArgs& args, const std::string& path,
                  const std::vector<double>& at_deg) {
  runtime::RecoveryStore store;
  if (runtime::StageResult r = runtime::loadRecoveryStore(path, &store); !r.ok()) {
    printError(r.message);
    return kExitSpecError;
  }
  StoreFacts facts{&store.lattice, {}, store.spec_hash, store.file_bytes, store.file_fnv1a64,
                   "lcrun recover"};
  for (const runtime::StoredFault& f : store.faults) facts.fault_names.push_back(f.name);
  int w = -1;
  runtime::CellId cell = runtime::kNoCell;
  std::optional<lang::CompileResult> compiled;
  if (const int rc = locate(args, path, facts, at_deg, &w, &cell, &compiled); rc != kExitOk) {
    return rc;
  }
  const runtime::StoredPath p = store.path(w, cell);
  if (p.cells.empty()) {
    printError(notApplicableMessage(store, w, cell));
    return kExitSpecError;
  }
  nlohmann::json answer = pathJson(store, w, cell, at_deg, p);
  if (!args.trajectory.empty()) {
    if (const int rc = writeQueryTrajectory(args, path, store, w, at_deg, p,
                                            compiled ? &*compiled : nullptr, &answer);
        rc != kExitOk) {
      return rc;
    }
  }
  std::cout << answer.dump(2) << "\n";
  return kExitOk;
}

/// --t's value: one finite number >= 0 (the horizon is checked against the file). False with
/// the message printed.
bool parseQueryTime(const std::string& text, double* t) {
  std::vector<double> v;
  std::string error;
  if (!parseNumberList(text, &v, &error)) {
    printError("--t: " + error + " (a time in [0, T], T the run's horizon)");
    return false;
  }
  if (v.size() != 1) {
    printError("--t: '" + text + "' gives " + std::to_string(v.size()) +
               " values; give one time in [0, T]");
    return false;
  }
  if (v[0] < 0) {
    printError("--t: " + text + " is before the run's start (times are in [0, T])");
    return false;
  }
  *t = v[0];
  return true;
}

/// What a time-extended L means (docs/semantics.md 9): one figure, guaranteed.
constexpr const char* kTimeLMeaning =
    "guaranteed longevity: the end of the last time slice the recovery motion reaches with this "
    "fault through inside space-time cells (every cell on it satisfies the task for all its "
    "(q, t))";
constexpr const char* kTimeLloMeaning =
    "the same as L: in a time-extended run L is itself guaranteed (no utility spread)";

/// The time-extended answer: the space-time cell (cell, k), its status, U and L_w, and the
/// fault's recovery motion as (cell, slice) hops with the frozen joints held at --at.
nlohmann::json timePathJson(const runtime::TimeRecoveryStore& store, int w, runtime::CellId cell,
                            int k, double t, const std::vector<double>& at_deg,
                            const runtime::TimeStoredPath& p) {
  const runtime::TimeStoredRecursion& f = store.faults[w];
  nlohmann::json frozen = nlohmann::json::array();
  for (int j : f.frozen) frozen.push_back(j + 1);
  const auto [lw_last, worst] = store.worst(cell, k);
  nlohmann::json j = {{"fault", f.name},
                      {"at_deg", at_deg},
                      {"t", t},
                      {"cell", cell},
                      {"k", k},
                      {"t_lo", store.tLo(k)},
                      {"t_hi", store.tHi(k)},
                      {"status", "inside"},
                      {"U", store.endTime(store.U.last[store.id(cell, k)])},
                      {"Lw", store.endTime(lw_last)},
                      {"worst_fault", store.faults[worst].name},
                      {"frozen_joints", frozen},
                      {"violated", p.violated},
                      {"L", p.L},
                      {"L_lo", p.L},
                      {"L_meaning", kTimeLMeaning},
                      {"L_lo_meaning", kTimeLloMeaning}};
  if (p.violated) {
    j["message"] = "fault '" + f.name + "' violates the task at once in cell " +
                   std::to_string(cell) + " at slice " + std::to_string(k) +
                   " (the space-time cell is inside the task but not inside it with the fault): "
                   "no recovery motion, L = 0";
    j["cells"] = j["slices"] = j["q_deg"] = nlohmann::json::array();
    j["steps"] = j["target"] = j["target_k"] = nullptr;
    return j;
  }
  j["cells"] = p.cells;
  j["slices"] = p.slices;
  j["q_deg"] = waypoints(store.lattice, f.frozen, at_deg, p.cells);
  j["steps"] = p.cells.size() - 1;
  j["target"] = p.cells.back();
  j["target_k"] = p.slices.back();
  return j;
}

int queryTimeExtended(const QueryArgs& args, const std::string& path,
                      const std::vector<double>& at_deg) {
  double t = 0;
  if (!parseQueryTime(*args.t, &t)) return kExitUsageError;
  if (!args.trajectory.empty()) {
    printError("--trajectory: trajectories are written for time-free runs only: a "
               "time-extended recovery motion steps through time slices, each with its own "
               "time interval, which a joint-speed timing would not honour "
               "(docs/trajectories.md)");
    return kExitUsageError;
  }
  runtime::TimeRecoveryStore store;
  if (runtime::StageResult r = runtime::loadTimeRecoveryStore(path, &store); !r.ok()) {
    printError(r.message);
    return kExitSpecError;
  }
  StoreFacts facts{&store.lattice, {}, store.spec_hash, store.file_bytes, store.file_fnv1a64,
                   "lcrun run"};
  for (const runtime::TimeStoredRecursion& f : store.faults) facts.fault_names.push_back(f.name);
  int w = -1;
  runtime::CellId cell = runtime::kNoCell;
  if (const int rc = locate(args, path, facts, at_deg, &w, &cell); rc != kExitOk) return rc;
  const int k = store.sliceAt(t);
  if (k < 0) {
    std::ostringstream msg;
    msg << "--t: " << *args.t << " is after the horizon of this run: its " << store.n_t
        << " slices cover [0, " << store.horizon << "]";
    printError(msg.str());
    return kExitSpecError;
  }
  const runtime::TimeStoredPath p = store.path(store.faults[w], cell, k);
  if (p.cells.empty()) {
    const runtime::CellStatus st = store.status[store.id(cell, k)];
    std::ostringstream msg;
    msg << "fault '" << store.faults[w].name << "' is not applicable at cell " << cell
        << ", slice " << k << " (t in [" << store.tLo(k) << ", " << store.tHi(k)
        << "]): the space-time cell is not inside the task's feasible set (it is "
        << runtime::statusName(st) << ")";
    printError(msg.str());
    return kExitSpecError;
  }
  std::cout << timePathJson(store, w, cell, k, t, at_deg, p).dump(2) << "\n";
  return kExitOk;
}

}  // namespace

int runQuery(const QueryArgs& args) {
  std::vector<double> at_deg;
  std::string error;
  if (!parseNumberList(args.at, &at_deg, &error)) {
    printError("--at: " + error);
    return kExitUsageError;
  }
  const std::string path = storePath(args.out_dir);
  return args.t ? queryTimeExtended(args, path, at_deg) : queryTimeFree(args, path, at_deg);
}

}  // namespace lc::cli
