#include "src/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "runtime/recovery/recovery.h"
#include "runtime/recovery/recovery_store.h"
#include "runtime/time/time_store.h"
#include "src/svg/arm_svg.h"
#include "src/io/atomic_file.h"
#include "src/report/cells_csv.h"
#include "src/cli/cli_values.h"
#include "src/pipeline/compile_spec.h"
#include "src/pipeline/exit_codes.h"
#include "src/svg/fig4_svg.h"
#include "src/report/paths_report.h"
#include "src/pipeline/process_memory.h"
#include "src/report/report_decomposition.h"
#include "src/report/report_recovery.h"
#include "src/svg/slice_svg.h"
#include "src/pipeline/terminal.h"
#include "src/report/report_time.h"
#include "src/pipeline/job.h"
#include "src/pipeline/run_checkpoint.h"
#include "src/svg/time_svg.h"
#include "src/report/trajectory_report.h"

namespace lc::cli {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// The one failure path: temporaries removed, the message, the exit code of the cause.
int fail(const runtime::StageResult& r) {
  removeTemporaries();
  const bool stopped = r.status == runtime::StageStatus::kCancelled ||
                       r.status == runtime::StageStatus::kTimeLimit;
  printError(stopped ? r.message + "; nothing was written" : r.message);
  return exitCodeFor(r.status);
}

/// Test hook (tests/src/e2e/stop_e2e_test.cc): LCRUN_TEST_STOP_AT=<stage> makes the time limit
/// expire as that stage starts, so each stage's stop path can be run deterministically. The
/// stages: compile, decompose, recovery, paths, write.
void applyStopHook(const char* stage, runtime::RunControl* control) {
  const char* at = std::getenv("LCRUN_TEST_STOP_AT");
  if (at != nullptr && std::string_view(at) == stage) {
    control->deadline = Clock::now() - std::chrono::seconds(1);
  }
}

/// A writer failed: a stop (Ctrl-C, the time limit) while writing, or the file system's error.
int failWrite(const runtime::RunControl& control, const std::string& error) {
  if (control.stopRequested()) return fail(control.stopResult("writing"));
  return fail({runtime::StageStatus::kError, error});
}

/// slice.svg needs a start cell (an FT path, or a start that snapped to an inside cell: the
/// picture then says why there is no path) and at least two task joints (a time-extended run
/// draws time.svg instead).
bool hasSlicePlot(const PipelineRun& run) {
  return run.reached(Stage::kPaths) && !run.spec().time.extended &&
         (!run.paths.ft.empty() || run.paths.start_snap.cell != runtime::kNoCell) &&
         run.table.lattice.dims() >= 2;
}

/// The two task joints slice.svg spans and how they were chosen (for its subtitle and
/// results.json "slice"): --slice-joints, else sliceAxes through the start cell.
std::pair<std::pair<int, int>, std::string> sliceJoints(const PipelineRun& run) {
  if (run.slice_joints) return {*run.slice_joints, "joints chosen by --slice-joints"};
  std::vector<runtime::PathStep> from = run.paths.ft;
  if (from.empty()) {
    from.emplace_back();
    from.back().cell = run.paths.start_snap.cell;
  }
  return {sliceAxes(run.table, run.recovery.Lw, from),
          "joints where L_w varies most through the start cell"};
}

/// results.json "slice": the joints slice.svg spans (names, robot joint numbers) and why.
nlohmann::json sliceJson(const PipelineRun& run) {
  const auto [axes, chosen] = sliceJoints(run);
  nlohmann::json names = nlohmann::json::array(), numbers = nlohmann::json::array();
  for (const int j : {axes.first, axes.second}) {
    names.push_back(run.spec().joints[static_cast<std::size_t>(j)].name);
    numbers.push_back(run.spec().joints[static_cast<std::size_t>(j)].robot_index + 1);
  }
  return {{"joints", names}, {"robot_joints", numbers}, {"chosen", chosen}};
}

bool hasPathFiles(const PipelineRun& run) {
  return run.reached(Stage::kPaths) && !run.spec().paths.empty();
}

/// arm.svg needs the robot's frames (a spec with a robot) and a start (a path block); a
/// time-extended run draws none (docs/paths.md).
bool plansArmPlot(const PipelineRun& run) {
  return !run.spec().time.extended && run.reached(Stage::kPaths) && !run.spec().paths.empty() &&
         !run.compiled->frames_tape.outputs.empty();
}

/// results.json "arm": what arm.svg drew, or why it is not written.
nlohmann::json armJson(const PipelineRun& run) {
  if (run.compiled->frames_tape.outputs.empty()) {
    return {{"written", false}, {"reason", "the spec has no robot: there is no arm to draw"}};
  }
  if (run.spec().paths.empty()) {
    return {{"written", false}, {"reason", "the spec has no path block: no start to draw"}};
  }
  const ArmPicture pic = armPicture(run.spec(), run.table.lattice, run.recovery, run.paths,
                                    run.has_trajectory ? &run.trajectory : nullptr);
  std::vector<std::array<double, 3>> origins;
  nlohmann::json tool = nullptr;
  if (frameOrigins(run.compiled->frames_tape, pic.start, &origins)) tool = origins.back();
  const auto degrees = [](const std::vector<double>& q) {
    nlohmann::json d = nlohmann::json::array();
    for (double x : q) d.push_back(x * 180.0 / M_PI);
    return d;
  };
  return {{"written", true},
          {"start_deg", degrees(pic.start)},
          {"start_tool_point_mm", tool},
          {"ft_configurations", pic.along.size()},
          {"recovery", pic.recovery_end.empty() ? nlohmann::json(nullptr) : nlohmann::json(pic.recovery_label)},
          {"recovery_end_deg", pic.recovery_end.empty() ? nlohmann::json(nullptr) : degrees(pic.recovery_end)},
          {"notes", pic.notes}};
}

/// The memory guard of the stages after the decomposition (which checks its own, eq. in
/// runtime/cells/decompose.h): `need` more bytes for `stage` while the earlier stages keep
/// `held`, against --max-memory. docs/benchmarks.md says what each estimate counts.
runtime::StageResult checkMemory(const PipelineRun& run, const std::string& stage, uint64_t held,
                                 uint64_t need, const std::string& breakdown) {
  const uint64_t budget = run.options.max_memory_bytes;
  if (held <= budget && need <= budget - held) return {};
  return {runtime::StageStatus::kOutOfMemoryBudget,
          stage + " at " + run.spec().grid.ndText() + " needs about " +
              runtime::formatBytes(need) + " (" + breakdown + ") on top of the " +
              runtime::formatBytes(held) + " the earlier stages keep, over the memory budget of " +
              runtime::formatBytes(budget) + "; lower n_d or raise --max-memory"};
}

std::string cellsTimes(uint64_t cells, uint64_t bytes, const char* what) {
  return std::to_string(cells) + " cells x " + std::to_string(bytes) + " bytes " + what;
}

/// What the recovery stage keeps and needs (runtime::estimateRecovery).
runtime::StageResult checkRecoveryMemory(const PipelineRun& run, runtime::RecoveryEstimate* e) {
  const runtime::Lattice& lattice = run.table.lattice;
  const std::vector<runtime::FaultSpec>& faults = run.spec().faults;
  *e = runtime::estimateRecovery(lattice, faults, run.control.threads,
                                 run.stats.estimate.scratch_bytes);
  const uint64_t cells = lattice.cellCount64();
  return checkMemory(run, "the recovery stage", run.stats.estimate.table_bytes, e->total_bytes(),
                     std::to_string(faults.size()) + " faults: " +
                         cellsTimes(cells, e->result_bytes / std::max<uint64_t>(cells, 1),
                                    "for the motions and longevities") +
                         " + " + runtime::formatBytes(e->scratch_bytes) + " of scratch");
}

/// The write phase: the recovery file is built in memory (exactly its size), then its next-hop
/// codes (one byte per cell), the cells.csv buffer (1 MiB), slice.svg (at most 256 bytes per
/// cell of its slice), the trajectory files and the small reports (1 MiB).
uint64_t writeBytes(const PipelineRun& run, uint64_t* store_bytes) {
  const runtime::Lattice& lattice = run.table.lattice;
  *store_bytes = run.reached(Stage::kRecovery)
                     ? runtime::recoveryStoreBytes(run.spec(), lattice, run.recovery)
                     : 0;
  uint64_t slice = 0;
  if (lattice.dims() >= 2) {
    std::vector<uint64_t> counts;
    for (int j = 0; j < lattice.dims(); ++j) counts.push_back(lattice.axis(j).count);
    std::sort(counts.rbegin(), counts.rend());
    slice = counts[0] * counts[1] * 256;
  }
  // The trajectory files: at most ~40 bytes per number in the JSON tree and the CSV text.
  const uint64_t trajectory = run.trajectory.points.size() *
                              (2 * static_cast<uint64_t>(lattice.dims()) + 4) * 40;
  return *store_bytes + (*store_bytes > 0 ? lattice.cellCount64() : 0) + (2u << 20) + slice +
         trajectory;
}

/// The files the run will write, known once the spec is compiled (before anything is
/// computed): what OutputFolder::open checks the folder's own files against.
std::vector<std::string> plannedFiles(const PipelineRun& run) {
  std::vector<std::string> files = {"results.json"};
  if (run.spec().time.extended) {  // lcrun run only (runPipeline refuses the other commands)
    files.push_back("recovery.lcrec");  // format version 5
    if (!run.spec().paths.empty()) {
      for (const char* f : {"ft_path.csv", "ji_path.csv", "fig4.svg", "time.svg"}) files.push_back(f);
    }
    if (run.export_cells) files.push_back("cells.csv");
    return files;
  }
  if (run.reached(Stage::kRecovery)) files.push_back("recovery.lcrec");
  if (run.reached(Stage::kPaths) && !run.spec().paths.empty()) {
    for (const char* f : {"ft_path.csv", "ji_path.csv", "fig4.svg", "ft_trajectory.csv",
                          "ft_trajectory.json"}) {
      files.push_back(f);
    }
    if (run.spec().joints.size() >= 2) files.push_back("slice.svg");
  }
  if (plansArmPlot(run)) files.push_back("arm.svg");
  if (run.last != Stage::kPaths || run.export_cells) files.push_back("cells.csv");
  return files;
}

const char* commandName(Stage last) {
  switch (last) {
    case Stage::kCompile: return "check";
    case Stage::kDecompose: return "decompose";
    case Stage::kRecovery: return "recover";
    case Stage::kPaths: return "run";
  }
  return "run";
}

/// A time-extended run's path files and pictures (cells.csv and results.json are written by
/// writeOutputs as for a time-free run).
template <typename Put>
bool writeTimeFiles(const PipelineRun& run, Put& put, std::string* error) {
  (void)error;  // put() records it
  if (run.spec().paths.empty()) return true;
  return put("ft_path.csv", timePathCsv(run.spec(), run.time, false)) &&
         put("ji_path.csv", timePathCsv(run.spec(), run.time, true)) &&
         put("fig4.svg", timeFig4Svg(run.spec(), run.time)) &&
         put("time.svg", timeSvg(run.spec(), run.time));
}

/// Why fig4.svg has no JI curves (docs/semantics.md 7: the baseline is the spec's choice).
std::string jiMissing(const runtime::CompiledSpec& spec) {
  return spec.baseline.joint_interpolated ? ""
                                          : "the spec has no `baseline joint_interpolated`";
}

/// Why a time-extended run writes no trajectory files (results.json "trajectory").
constexpr const char* kTimeTrajectoryReason =
    "trajectory files are written for time-free specs only: a time-extended FT path steps "
    "through time slices, each with its own time interval, which a joint-speed timing would not "
    "honour (docs/trajectories.md)";

std::vector<std::string> jointNames(const runtime::CompiledSpec& spec) {
  std::vector<std::string> names;
  for (const runtime::JointSpec& j : spec.joints) names.push_back(j.name);
  return names;
}

/// The FT path as a timed trajectory (docs/trajectories.md): from where the motion starts,
/// through the path's cells, to the path's end (`to [..]`) or the last cell's centre. Without an
/// FT path, or when the trajectory cannot be built at these settings, no files and the reason.
void buildFtTrajectory(const PipelineArgs& args, PipelineRun* run) {
  const runtime::CompiledSpec& spec = run->spec();
  if (spec.paths.empty()) {
    run->trajectory_reason = "the spec has no path block";
    return;
  }
  const runtime::PathSpec& ps = spec.paths.front();
  run->trajectory_settings = ftTrajectorySettings(ps, args.trajectory_rate);
  const runtime::PathsResult& p = run->paths;
  if (!p.has_ft) {
    run->trajectory_reason = p.ft_message;
    return;
  }
  std::vector<runtime::CellId> cells;
  for (const runtime::PathStep& s : p.ft) cells.push_back(s.cell);
  std::vector<double> end(ps.end);
  if (end.empty()) {
    end.resize(static_cast<std::size_t>(run->table.lattice.dims()));
    run->table.lattice.centre(cells.back(), end);
  }
  const runtime::StageResult r =
      runtime::buildTrajectory(run->table.lattice, cells, p.motion_start, end, {},
                               run->trajectory_settings.options(), &run->trajectory);
  run->has_trajectory = r.ok();
  if (!r.ok()) {
    run->trajectory_reason = r.message;
    run->warnings.push_back("no ft_trajectory files: " + r.message);
  }
}

/// Every file goes into the run's staging folder; commit() swaps the whole set into place.
int writeOutputs(const PipelineArgs& args, PipelineRun* run) {
  runtime::RunControl& control = run->control;
  applyStopHook("write", &control);
  const runtime::CompiledSpec& spec = run->spec();
  OutputFolder& folder = run->folder;
  const auto t = Clock::now();
  std::string error;
  uint64_t store_bytes = 0;
  auto ok = [&] { return !control.stopRequested(); };
  auto put = [&](const char* name, const std::string& content) {
    return ok() && folder.write(name, content, &error);
  };
  bool written = ok();
  if (spec.time.extended) {
    // The recovery motions with the time axis (format version 5, docs/recovery_format.md).
    if (written) {
      const std::string data = runtime::encodeTimeRecoveryStore(spec, run->time.table, run->time.rec);
      store_bytes = data.size();
      written = put("recovery.lcrec", data) && writeTimeFiles(*run, put, &error);
    }
  } else if (written && run->reached(Stage::kRecovery)) {
    const std::string data = runtime::encodeRecoveryStore(spec, run->table.lattice, run->recovery);
    store_bytes = data.size();
    written = put("recovery.lcrec", data);
  }
  if (written && !spec.time.extended && hasPathFiles(*run)) {
    const std::string title = spec.name;
    const std::string subtitle =
        "utility and worst-case longevity along the FT and JI paths (cf. paper Fig. 4)";
    written = put("ft_path.csv", pathCsv(spec, run->paths.ft)) &&
              put("ji_path.csv", pathCsv(spec, run->paths.ji)) &&
              put("fig4.svg", fig4Svg(run->paths.ft, run->paths.ji, title, subtitle,
                                      {run->paths.has_ft ? "" : run->paths.ft_message,
                                       jiMissing(spec)}));
  }
  if (written && run->has_trajectory) {
    const std::vector<std::string> names = jointNames(spec);
    written = put("ft_trajectory.csv", trajectoryCsv(run->trajectory)) &&
              put("ft_trajectory.json",
                  trajectoryJson(names, run->trajectory, run->trajectory_settings,
                                 {{"motion", "ft_path"}, {"spec", spec.name}})
                          .dump(1) +
                      "\n");
  }
  if (written && hasSlicePlot(*run)) {
    const auto [axes, chosen] = sliceJoints(*run);
    written = put("slice.svg",
                  run->paths.ft.empty()
                      ? sliceSvgWithoutPath(spec, run->table, run->recovery.Lw,
                                            run->paths.start_snap.cell, run->paths.ft_message,
                                            axes, chosen)
                      : sliceSvg(spec, run->table, run->recovery.Lw, run->paths.ft, axes, chosen));
  }
  if (written && plansArmPlot(*run)) {
    written = put("arm.svg", armSvg(spec, run->compiled->frames_tape,
                                    armPicture(spec, run->table.lattice, run->recovery, run->paths,
                                               run->has_trajectory ? &run->trajectory : nullptr)));
  }
  // decompose and recover always write cells.csv; run only with --export-cells.
  if (written && spec.time.extended && run->export_cells) {
    FileDigest digest;
    written = writeTimeCellsCsv(folder.stagedPath("cells.csv"), spec, run->time, control, &error,
                                &digest);
    if (written) folder.record("cells.csv", digest);
  } else if (written && (run->last != Stage::kPaths || run->export_cells)) {
    FileDigest digest;
    written = writeCellsCsv(folder.stagedPath("cells.csv"), spec, run->table,
                            run->reached(Stage::kRecovery) ? &run->recovery : nullptr, &control,
                            &error, &digest);
    if (written) folder.record("cells.csv", digest);
  }
  run->timings.set("write", since(t));
  if (written) written = put("results.json", buildResults(*run, store_bytes).dump(2) + "\n");
  std::vector<std::string> warnings;
  if (written && ok()) {
    written = folder.commit({{"command", commandName(run->last)}, {"spec", args.spec}}, &error,
                            &warnings);
  } else {
    written = false;
  }
  for (const std::string& w : warnings) printWarning(w);
  if (!written) return failWrite(control, error);
  return kExitOk;
}

/// After the last shared stage (the recovery's faults, or the decomposition when a command
/// stops before recovery or the spec is time-extended): the other ranks stop there (the root
/// goes on alone, src/pipeline/job.h) and the root's later passes use its checkpoint only. Returns
/// whether this process goes on.
bool leaveSharedPasses(PipelineRun* run) {
  if (!currentJob().isRoot()) return false;
  run->exchange = singleProcessExchange(run->checkpoint.get());
  run->control.exchange = run->exchange.get();
  return true;
}

/// results.json's "run" facts of the job (docs/outputs.md): the ranks, and with --checkpoint
/// its folder, its chunks and how many of them a --resume read back instead of computing.
void addJobFacts(const PipelineRun& run, nlohmann::json* process) {
  const Job& job = currentJob();
  (*process)["ranks"] = job.ranks();
  if (job.ranks() > 1) {
    (*process)["communication"] = {{"messages", job.messages()}, {"bytes", job.messageBytes()}};
  }
  if (!run.checkpoint) return;
  (*process)["checkpoint"] = {{"dir", run.checkpoint->dir()},
                              {"chunks", run.checkpoint->chunks()},
                              {"resumed_chunks", run.checkpoint->resumedChunks()}};
}

/// --checkpoint DIR [--resume]: opens the checkpoint (the root only); kExitOk or the exit code
/// after saying why it was refused.
int openCheckpoint(const PipelineArgs& args, PipelineRun* run) {
  if (args.checkpoint.empty()) {
    if (!args.resume) return kExitOk;
    printError("--resume needs --checkpoint DIR (the folder of the run to continue)");
    return kExitUsageError;
  }
  const runtime::CheckpointIdentity id = checkpointIdentity(args, *run->compiled, run->options);
  if (const runtime::StageResult r =
          runtime::Checkpoint::open(args.checkpoint, id, args.resume, &run->checkpoint);
      !r.ok()) {
    printError(r.message);
    return args.resume ? kExitUsageError : kExitSpecError;
  }
  return kExitOk;
}

/// The time-extended stages (docs/semantics.md 9; runtime/time/): decompose over q x t (its
/// memory guard counts every stage's space-time arrays before allocating), U and every fault's
/// L by the backward recursion over slices, perf and the paths.
runtime::StageResult computeTimeStages(PipelineRun* run) {
  runtime::RunControl& control = run->control;
  const runtime::CompiledSpec& spec = run->spec();
  TimeRun& time = run->time;
  applyStopHook("decompose", &control);
  auto t = Clock::now();
  if (runtime::StageResult r =
          runtime::decomposeTime(spec, run->options, control, &time.table, &time.stats);
      !r.ok()) {
    return r;
  }
  run->timings.set("decompose", since(t));
  if (!leaveSharedPasses(run)) return {};
  applyStopHook("recovery", &control);
  t = Clock::now();
  if (runtime::StageResult r =
          runtime::computeTimeRecovery(spec, time.table, run->options, control, &time.rec);
      !r.ok()) {
    return r;
  }
  run->timings.set("recovery", since(t));
  applyStopHook("paths", &control);
  t = Clock::now();
  time.paths = runtime::computeTimePaths(spec, time.table, time.rec, control);
  if (!time.paths.status.ok()) return time.paths.status;
  run->timings.set("paths", since(t));
  for (const std::string& w : time.paths.warnings) run->warnings.push_back(w);
  return {};
}

}  // namespace

void StageTimings::set(const std::string& stage, double seconds) {
  for (auto& [name, value] : entries_) {
    if (name == stage) {
      value = seconds;
      return;
    }
  }
  entries_.emplace_back(stage, seconds);
}

double StageTimings::get(const std::string& stage) const {
  for (const auto& [name, seconds] : entries_) {
    if (name == stage) return seconds;
  }
  return 0;
}

nlohmann::json StageTimings::json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, seconds] : entries_) j[name] = seconds;
  return j;
}

std::vector<std::string> outputFiles(const PipelineRun& run, bool export_cells) {
  std::vector<std::string> files;
  if (run.spec().time.extended) {
    files.push_back("recovery.lcrec");
    if (hasPathFiles(run)) {
      for (const char* f : {"ft_path.csv", "ji_path.csv", "fig4.svg", "time.svg"}) files.push_back(f);
    }
    if (export_cells) files.push_back("cells.csv");
    files.push_back("results.json");
    files.push_back(kManifestName);
    return files;
  }
  if (run.reached(Stage::kRecovery)) files.push_back("recovery.lcrec");
  if (hasPathFiles(run)) {
    for (const char* f : {"ft_path.csv", "ji_path.csv", "fig4.svg"}) files.push_back(f);
  }
  if (run.has_trajectory) {
    for (const char* f : {"ft_trajectory.csv", "ft_trajectory.json"}) files.push_back(f);
  }
  if (hasSlicePlot(run)) files.push_back("slice.svg");
  if (plansArmPlot(run)) files.push_back("arm.svg");
  if (run.last != Stage::kPaths || export_cells) files.push_back("cells.csv");
  files.push_back("results.json");
  files.push_back(kManifestName);
  return files;
}

nlohmann::json buildResults(const PipelineRun& run, uint64_t store_bytes) {
  const runtime::CompiledSpec& spec = run.spec();
  if (spec.time.extended) {
    nlohmann::json results = timeResultsJson(spec, run.options, run.time);
    if (!spec.paths.empty()) results["trajectory"] = noTrajectoryJson(kTimeTrajectoryReason);
    const uint64_t st_cells = run.time.table.size();
    results["recovery_stage"] = {
        {"store_bytes", store_bytes},
        {"store_bytes_per_space_time_cell",
         st_cells > 0 ? nlohmann::json(static_cast<double>(store_bytes) / st_cells) : nullptr}};
    bool overflow = false;
    const uint64_t cells = runtime::spaceTimeCells(spec, &overflow);
    results["run"] = {{"id", run.folder.runId()},
                      {"threads", run.control.threads},
                      {"process_peak_rss_bytes", peakRssBytes()},
                      {"estimated_bytes", runtime::estimateTimeBytes(spec, cells)},
                      {"timings_s", run.timings.json()}};
    addJobFacts(run, &results["run"]);
    return results;
  }
  nlohmann::json results = resultsHeaderJson(spec);
  addDecompositionReport(spec, run.table, run.options, run.stats, &results);
  nlohmann::json process = {{"id", run.folder.runId()},
                            {"threads", run.control.threads},
                            {"process_peak_rss_bytes", peakRssBytes()},
                            {"estimated_bytes", run.stats.estimate.total_bytes()}};
  if (run.reached(Stage::kRecovery)) {
    results.update(recoveryReportJson(spec, run.table, run.recovery));
    results.update(recoveryStageJson(run.recovery, store_bytes));
    process["recovery_scratch_bytes"] =
        runtime::recoveryScratchBytes(run.table.lattice, spec.faults, run.control.threads);
  }
  if (run.reached(Stage::kPaths)) {
    addPathsJson(spec, run.table.lattice, run.paths, &results);
    results["trajectory"] = run.has_trajectory
                                ? trajectoryResultsJson(run.trajectory, run.trajectory_settings)
                                : noTrajectoryJson(run.trajectory_reason);
    if (hasSlicePlot(run)) results["slice"] = sliceJson(run);
    results["arm"] = armJson(run);
  }
  // Per stage (compile, decompose with its classification / util_bounds parts, recovery,
  // paths, write) and the total up to writing results.json.
  nlohmann::json timings = run.timings.json();
  timings["classification"] = run.stats.seconds_classification;
  timings["util_bounds"] = run.stats.seconds_util;
  process["timings_s"] = std::move(timings);
  addJobFacts(run, &process);
  results["run"] = std::move(process);
  return results;
}

runtime::StageResult computeStages(const PipelineArgs& args, PipelineRun* run) {
  if (run->spec().time.extended) return computeTimeStages(run);
  runtime::RunControl& control = run->control;
  const runtime::CompiledSpec& spec = run->spec();
  applyStopHook("decompose", &control);
  auto t = Clock::now();
  if (runtime::StageResult r =
          runtime::decompose(spec, run->options, control, &run->table, &run->stats);
      !r.ok()) {
    return r;
  }
  run->timings.set("decompose", since(t));
  // The other ranks take part in the recovery's faults too (docs/scaling.md); they stop after
  // the last shared stage this command reaches.
  if (!run->reached(Stage::kRecovery) && !leaveSharedPasses(run)) return {};

  runtime::RecoveryEstimate recovery_memory;
  if (run->reached(Stage::kRecovery)) {
    if (runtime::StageResult r = checkRecoveryMemory(*run, &recovery_memory); !r.ok()) {
      return r;
    }
    applyStopHook("recovery", &control);
    t = Clock::now();
    runtime::RecoveryOptions rec_options;
    rec_options.containment = run->options.containment;  // docs/semantics.md 4: the task's engine
    if (runtime::StageResult r =
            runtime::computeRecovery(spec, run->table, rec_options, control, &run->recovery);
        !r.ok()) {
      return r;
    }
    run->timings.set("recovery", since(t));
    if (!leaveSharedPasses(run)) return {};
    for (const std::string& w : recoveryWarnings(spec, run->recovery)) run->warnings.push_back(w);
  }
  const uint64_t held = run->stats.estimate.table_bytes + recovery_memory.result_bytes;
  const uint64_t paths_bytes =
      run->reached(Stage::kPaths) ? runtime::estimatePathsBytes(run->table.lattice) : 0;
  if (run->reached(Stage::kPaths)) {
    if (runtime::StageResult r =
            checkMemory(*run, "the paths stage", held, paths_bytes,
                        "at most " + runtime::formatBytes(paths_bytes) +
                            " for perf and the path search; its labels are checked as they grow");
        !r.ok()) {
      return r;
    }
    // What the budget leaves the search's label store (checked as it grows).
    control.memory_left = run->options.max_memory_bytes - held - paths_bytes;
    applyStopHook("paths", &control);
    t = Clock::now();
    run->paths = runtime::computePathsReleasing(spec, run->table, &run->recovery, control);
    control.memory_left = UINT64_MAX;
    if (!run->paths.status.ok()) return run->paths.status;
    run->timings.set("paths", since(t));
    for (const std::string& w : run->paths.warnings) run->warnings.push_back(w);
    buildFtTrajectory(args, run);
    // The reports read the steps and the counts: perf and the tree's arrays (16 bytes per
    // cell) are freed before the outputs are written.
    runtime::releasePathArrays(&run->paths);
  }
  run->held_bytes = held;
  return {};
}

/// Everything before the first stage: the compile, the options, the checkpoint and (on the
/// root) the output folder. kExitOk when the run can start, else the exit code after saying why.
int prepareRun(const PipelineArgs& args, Stage last, Clock::time_point t0, PipelineRun* run) {
  Job& job = currentJob();
  run->last = last;
  run->control = makeRunControl(args.threads, args.time_limit, args.quiet || !job.isRoot(),
                                args.progress);
  if (job.isRoot()) {
    if (const std::string w = job.threadsWarning(run->control.threads); !w.empty()) printWarning(w);
  } else {
    // The root's --time-limit decides for the job (it stops handing out chunks); a rank's own
    // clock, started a little later, would stop it on its own and turn the job's time limit
    // into "rank N stopped".
    run->control.deadline.reset();
  }
  runtime::RunControl& control = run->control;

  // The memory budget covers the compile as well (src/pipeline/compile_spec.h), so it is read first.
  uint64_t max_memory = 0;
  std::string error;
  if (!maxMemoryBytes(args.decomp, &max_memory, &error)) {
    printError(error);
    return kExitUsageError;
  }
  applyStopHook("compile", &control);
  run->compiled = std::make_shared<const lang::CompileResult>(
      compileAndReport(args.spec, args.sets, &control, max_memory));
  if (!run->compiled->ok()) {
    if (control.stopRequested()) return fail(control.stopResult("the compile"));
    return kExitSpecError;
  }
  if (control.stopRequested()) return fail(control.stopResult("the compile"));
  run->timings.set("compile", since(t0));
  const runtime::CompiledSpec& spec = run->spec();
  if (!makeDecomposeOptions(spec, args.decomp, &run->options, &error)) {
    printError(error);
    return kExitUsageError;
  }
  // Recovery runs on every rank of an MPI job (time-free specs): they all need the table.
  run->options.table_to_every_rank = !spec.time.extended && last >= Stage::kRecovery;
  if (!args.slice_joints.empty()) {
    if (spec.time.extended || spec.paths.empty()) {
      printError("--slice-joints: " + spec.source_path + " writes no slice.svg (" +
                 (spec.time.extended ? "it is time-extended: time.svg is drawn instead"
                                     : "it has no path block") +
                 ")");
      return kExitUsageError;
    }
    std::pair<int, int> axes;
    if (!parseSliceJoints(spec, args.slice_joints, &axes, &error)) {
      printError(error);
      return kExitUsageError;
    }
    run->slice_joints = axes;
  }
  if (spec.time.extended && last != Stage::kPaths) {  // docs/semantics.md 9
    printError(spec.source_path + " is time-extended (" + spec.time.reason +
               "); this command runs time-free specs only: `lcrun run` runs the whole "
               "time-extended pipeline (docs/time.md)");
    return kExitUsageError;
  }

  // The output folder is taken (locked, checked, staged) before anything is computed, so a
  // second writer or a folder in the way is refused at once; nothing appears in it unless the
  // run gets to the end (docs/outputs.md).
  run->out_dir = !args.out.empty()              ? args.out
                 : !spec.output.directory.empty() ? spec.output.directory
                                                  : "out/" + folderNameFor(spec.name);
  run->export_cells = args.export_cells || spec.output.export_cells;
  if (!job.isRoot()) return kExitOk;  // the root checkpoints and writes (src/pipeline/job.h)
  if (const int rc = openCheckpoint(args, run); rc != kExitOk) return rc;
  if (!run->folder.open(run->out_dir, plannedFiles(*run), &error)) {
    return fail({runtime::StageStatus::kError, error});
  }
  return kExitOk;
}

int runPipeline(const PipelineArgs& args, Stage last, PipelineRun* run) {
  const auto t0 = Clock::now();
  Job& job = currentJob();
  if (const int rc = job.agreeToStart(prepareRun(args, last, t0, run)); rc != kExitOk) return rc;
  run->exchange = job.makeExchange(run->checkpoint.get());
  run->control.exchange = run->exchange.get();
  const runtime::StageResult stages = computeStages(args, run);
  if (!job.isRoot()) return stages.ok() ? kExitOk : exitCodeFor(stages.status);  // silent
  for (const std::string& w : run->warnings) printWarning(w);
  if (!stages.ok()) return fail(stages);
  run->timings.set("total", since(t0));  // results.json gets the figure up to writing
  if (!run->spec().time.extended) {
    uint64_t store_bytes = 0;
    const uint64_t write_bytes = writeBytes(*run, &store_bytes);
    if (const runtime::StageResult r =
            checkMemory(*run, "writing the outputs", run->held_bytes, write_bytes,
                        "the recovery file's " + runtime::formatBytes(store_bytes) +
                            " built in memory, its codes, the writers' buffers");
        !r.ok()) {
      return fail(r);
    }
  }
  const int rc = writeOutputs(args, run);
  run->timings.set("total", since(t0));  // the summary, after writing
  return rc;
}

}  // namespace lc::cli
