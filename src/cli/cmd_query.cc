// lcrun query OUTDIR --at A,B,... [--t T] --fault NAME [--spec SPEC] [--trajectory FILE
//   [--max-speed DEG] [--trajectory-rate HZ]]: the stored recovery
// motion from a configuration (at a time, for a time-extended run) under a fault
// (docs/semantics.md 5, 9), read from OUTDIR/recovery.lcrec without recomputing anything.
// Prints JSON on stdout. A time-free file (version 4, or 2) answers without --t, a time-extended
// one (version 6, or 5, 3) only with it; each refuses the other use (docs/recovery_format.md).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "runtime/paths/trajectory.h"
#include "runtime/recovery/recovery_store.h"
#include "runtime/time/time_store.h"
#include "runtime/time/time_trajectory.h"
#include "src/cli/cli_values.h"
#include "src/cli/commands.h"
#include "src/io/atomic_file.h"
#include "src/io/output_folder.h"
#include "src/pipeline/compile_spec.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/terminal.h"
#include "src/report/query_answer.h"
#include "src/report/trajectory_report.h"

namespace lc::cli {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

/// The answer on stdout: one line, or indented with --pretty.
int printAnswer(const QueryArgs& args, const nlohmann::json& answer) {
  std::cout << (args.pretty ? answer.dump(2) : answer.dump()) << "\n";
  return kExitOk;
}

/// OUTDIR/recovery.lcrec, or the path itself when it names anything but a folder (the loader
/// then refuses what is not a regular file).
std::string storePath(const std::string& out_dir) {
  std::error_code ec;
  const auto st = std::filesystem::status(out_dir, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_directory(st)) return out_dir;
  return (std::filesystem::path(out_dir) / "recovery.lcrec").string();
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
    lang::CompileResult compiled =
        compileAndReport(args.spec, args.sets, nullptr, 0, args.robot_root);
    if (!compiled.ok()) return kExitSpecError;
    if (runtime::StageResult r =
            runtime::store::checkSpecHash(facts.spec_hash, compiled.spec.hash, path, facts.rerun);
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
  *w = args.fault.empty() ? -1 : findStoredFault(facts.fault_names, args.fault, &error);
  if (*w < 0 && !args.fault.empty()) {
    printError(error);
    return kExitSpecError;
  }
  *cell = cellAtDeg(lattice, at_deg, &error);
  if (*cell == runtime::kNoCell) {
    printError(error);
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
  for (int j = 0; j < lattice.dims(); ++j)
    c.joint_names.push_back("q[" + std::to_string(j + 1) + "]");
  if (compiled != nullptr) {
    c.joint_names.clear();
    for (const runtime::JointSpec& j : compiled->spec.joints) c.joint_names.push_back(j.name);
    if (!compiled->spec.paths.empty())
      c.settings = ftTrajectorySettings(compiled->spec.paths[0], 0);
    if (c.settings.max_speed_from == "spec") c.settings.max_speed_from = "--spec";
    if (c.settings.sample_rate_from == "spec") c.settings.sample_rate_from = "--spec";
    if (compiled->spec.time.horizon_s > 0) {
      c.settings.horizon_s = compiled->spec.time.horizon_s;
      c.settings.horizon_s_from = "--spec";
    }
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
      const nlohmann::json* t =
          r.is_object() && r.contains("trajectory") ? &r["trajectory"] : nullptr;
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
        if (positive("horizon_s", &c.settings.horizon_s))
          c.settings.horizon_s_from = "results.json";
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

/// Writes a query's recovery trajectory to --trajectory atomically (JSON, or CSV when the name
/// ends in .csv; `extra` says which motion) and adds "trajectory" to the answer: the settings,
/// the file and its format. kExitOk, or the exit code after printing why.
int writeRecoveryFile(const QueryArgs& args, const QueryTrajectoryContext& c,
                      const runtime::Trajectory& traj, const std::vector<int>& frozen,
                      nlohmann::json extra, nlohmann::json* answer) {
  nlohmann::json frozen_joints = nlohmann::json::array();
  for (int j : frozen) frozen_joints.push_back(j + 1);
  extra["motion"] = "recovery";
  extra["frozen_joints"] = frozen_joints;
  const bool csv = std::filesystem::path(args.trajectory).extension() == ".csv";
  const std::string content =
      csv ? trajectoryCsv(traj)
          : trajectoryJson(c.joint_names, traj, c.settings, extra).dump(1) + "\n";
  std::string error;
  if (!writeFileAtomic(args.trajectory, content, &error)) {
    printError(error);
    return kExitSpecError;
  }
  nlohmann::json& t = (*answer)["trajectory"] = trajectoryResultsJson(traj, c.settings);
  t.erase("files");
  t["file"] = args.trajectory;
  t["format"] = csv ? "csv" : "json";
  return kExitOk;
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
    (*answer)["trajectory"] = noTrajectoryJson(
        "the fault violates the task at once here: there "
        "is no recovery motion");
    printWarning("no trajectory written to " + args.trajectory + ": fault '" +
                 store.faults[w].name + "' violates the task at once here");
    return kExitOk;
  }
  const QueryTrajectoryContext c = trajectoryContext(args, path, store.lattice, compiled);
  runtime::Trajectory traj;
  if (const runtime::StageResult r =
          recoveryTrajectory(store, w, p, at_deg, c.settings.options(), &traj);
      !r.ok()) {
    printError("--trajectory: " + r.message);
    return kExitSpecError;
  }
  return writeRecoveryFile(args, c, traj, store.faults[w].frozen,
                           {{"fault", store.faults[w].name}, {"at_deg", at_deg}}, answer);
}

/// --trajectory FILE of a time-extended query: the recovery motion from (--at, --t) slice-timed
/// (docs/trajectories.md), its frozen joints held; the horizon's seconds from --spec or the
/// folder's results.json, else from the speed bound (--max-speed, the run's, the default).
int writeTimeQueryTrajectory(const QueryArgs& args, const std::string& path,
                             const runtime::TimeRecoveryStore& store, int w, runtime::CellId cell,
                             double t, const std::vector<double>& at_deg,
                             const lang::CompileResult* compiled, nlohmann::json* answer) {
  const runtime::TimeStoredRecursion& f = store.faults[w];
  const runtime::TimeStoredPath p = store.path(f, cell, store.sliceAt(t));
  if (p.violated || p.cells.empty()) {
    (*answer)["trajectory"] = noTrajectoryJson("there is no recovery motion from here");
    printWarning("no trajectory written to " + args.trajectory + ": fault '" + f.name +
                 "' has no recovery motion here");
    return kExitOk;
  }
  QueryTrajectoryContext c = trajectoryContext(args, path, store.lattice, compiled);
  const double tau = store.horizon / store.n_t;
  double per_t =
      runtime::secondsPerTForSpeed(store.lattice, tau, c.settings.max_speed_deg / kRadToDeg);
  if (c.settings.horizon_s > 0 && args.max_speed <= 0) {
    per_t = c.settings.horizon_s / store.horizon;
  } else {
    c.settings.horizon_s_from = c.settings.max_speed_from;
  }
  c.settings.horizon_s = per_t * store.horizon;
  c.settings.speed_bound_deg.clear();
  for (double v : runtime::sliceSpeedBound(store.lattice, tau, per_t)) {
    c.settings.speed_bound_deg.push_back(v * kRadToDeg);
  }
  std::vector<runtime::TimeStep> steps;
  for (std::size_t i = 0; i < p.cells.size(); ++i) {
    runtime::TimeStep s;
    s.cell = p.cells[i];
    s.k = p.slices[i];
    s.t_lo = store.tLo(s.k);
    s.t_hi = store.tHi(s.k);
    s.centre.resize(static_cast<std::size_t>(store.lattice.dims()));
    store.lattice.centre(s.cell, s.centre);
    steps.push_back(std::move(s));
  }
  std::vector<double> start(at_deg.size());
  for (std::size_t j = 0; j < start.size(); ++j) start[j] = at_deg[j] / kRadToDeg;
  runtime::Trajectory traj;
  if (const runtime::StageResult r = runtime::buildSliceTrajectory(
          store.lattice, tau, steps, start, t, f.frozen, {per_t, c.settings.sample_rate_hz}, &traj);
      !r.ok()) {
    printError("--trajectory: " + r.message);
    return kExitSpecError;
  }
  return writeRecoveryFile(args, c, traj, f.frozen,
                           {{"fault", f.name}, {"at_deg", at_deg}, {"at_t", t}}, answer);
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
  if (w < 0) return printAnswer(args, timeFreeStatusAnswer(store, cell, at_deg));
  nlohmann::json answer;
  runtime::StoredPath p;
  std::string error;
  if (!timeFreeQueryAnswer(store, w, cell, at_deg, &answer, &p, &error)) {
    printError(error);
    return kExitSpecError;
  }
  if (!args.trajectory.empty()) {
    if (const int rc = writeQueryTrajectory(args, path, store, w, at_deg, p,
                                            compiled ? &*compiled : nullptr, &answer);
        rc != kExitOk) {
      return rc;
    }
  }
  return printAnswer(args, answer);
}

int queryTimeExtended(const QueryArgs& args, const std::string& path,
                      const std::vector<double>& at_deg) {
  double t = 0;
  if (std::string error; !parseTimeOption(*args.t, &t, &error)) {
    printError(error);
    return kExitUsageError;
  }
  if (!args.trajectory.empty() && args.fault.empty()) {
    printError("--trajectory needs --fault: it writes that fault's recovery motion");
    return kExitUsageError;
  }
  runtime::TimeRecoveryStore store;
  if (runtime::StageResult r = runtime::loadTimeRecoveryStore(path, &store); !r.ok()) {
    printError(r.message);
    return kExitSpecError;
  }
  StoreFacts facts{&store.lattice,     {},         store.spec_hash, store.file_bytes,
                   store.file_fnv1a64, "lcrun run"};
  for (const runtime::TimeStoredRecursion& f : store.faults) facts.fault_names.push_back(f.name);
  int w = -1;
  runtime::CellId cell = runtime::kNoCell;
  std::optional<lang::CompileResult> compiled;
  if (const int rc = locate(args, path, facts, at_deg, &w, &cell, &compiled); rc != kExitOk) {
    return rc;
  }
  nlohmann::json answer;
  std::string error;
  const bool ok =
      w < 0 ? timeStatusAnswer(store, cell, t, "--t: " + *args.t, at_deg, &answer, &error)
            : timeQueryAnswer(store, w, cell, t, "--t: " + *args.t, at_deg, &answer, &error);
  if (!ok) {
    printError(error);
    return kExitSpecError;
  }
  if (!args.trajectory.empty()) {
    if (const int rc = writeTimeQueryTrajectory(args, path, store, w, cell, t, at_deg,
                                                compiled ? &*compiled : nullptr, &answer);
        rc != kExitOk) {
      return rc;
    }
  }
  return printAnswer(args, answer);
}

}  // namespace

int runQuery(const QueryArgs& args) {
  std::vector<double> at_deg;
  std::string error;
  if (!parseNumberList(args.at, &at_deg, &error)) {
    printError("--at: " + error);
    return kExitUsageError;
  }
  if (args.fault.empty() && !args.trajectory.empty()) {
    printError("--trajectory needs --fault: a recovery motion is under one fault");
    return kExitUsageError;
  }
  const std::string path = storePath(args.out_dir);
  return args.t ? queryTimeExtended(args, path, at_deg) : queryTimeFree(args, path, at_deg);
}

}  // namespace lc::cli
