#include "src/pipeline/results.h"

#include <array>
#include <vector>

#include "runtime/recovery/recovery.h"
#include "runtime/time/time_store.h"
#include "src/pipeline/job.h"
#include "src/pipeline/process_memory.h"
#include "src/report/nothing_inside.h"
#include "src/report/paths_report.h"
#include "src/report/report_decomposition.h"
#include "src/report/report_recovery.h"
#include "src/report/report_time.h"
#include "src/report/trajectory_report.h"
#include "src/svg/arm_svg.h"
#include "src/svg/slice_svg.h"

namespace lc::cli {

namespace {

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

/// results.json "arm": what arm.svg drew, or why it is not written.
nlohmann::json armJson(const PipelineRun& run) {
  if (run.compiled->frames_tape.outputs.empty()) {
    return {{"written", false}, {"reason", "the spec has no robot: there is no arm to draw"}};
  }
  if (run.spec().paths.empty()) {
    return {{"written", false}, {"reason", "the spec has no path block: no start to draw"}};
  }
  const ArmPicture pic = runArmPicture(run);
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
          {"recovery",
           pic.recovery_end.empty() ? nlohmann::json(nullptr) : nlohmann::json(pic.recovery_label)},
          {"recovery_end_deg",
           pic.recovery_end.empty() ? nlohmann::json(nullptr) : degrees(pic.recovery_end)},
          {"notes", pic.notes}};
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

}  // namespace

bool hasSlicePlot(const PipelineRun& run) {
  return run.reached(Stage::kPaths) && !run.spec().time.extended &&
         (!run.paths.ft.empty() || run.paths.start_snap.cell != runtime::kNoCell) &&
         run.table.lattice.dims() >= 2;
}

bool plansArmPlot(const PipelineRun& run) {
  return run.reached(Stage::kPaths) && !run.spec().paths.empty() &&
         !run.compiled->frames_tape.outputs.empty();
}

ArmPicture runArmPicture(const PipelineRun& run) {
  const runtime::Trajectory* traj = run.has_trajectory ? &run.trajectory : nullptr;
  return run.spec().time.extended
             ? armPictureTime(run.time.paths, traj)
             : armPicture(run.spec(), run.table.lattice, run.recovery, run.paths, traj);
}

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

nlohmann::json buildResults(const PipelineRun& run, uint64_t store_bytes) {
  const runtime::CompiledSpec& spec = run.spec();
  if (spec.time.extended) {
    nlohmann::json results = timeResultsJson(spec, run.options, run.time);
    if (!spec.paths.empty()) {
      results["trajectory"] = run.has_trajectory
                                  ? trajectoryResultsJson(run.trajectory, run.trajectory_settings)
                                  : noTrajectoryJson(run.trajectory_reason);
    }
    if (run.reached(Stage::kPaths)) {
      results["arm"] = armJson(run);
      if (results["arm"]["written"].get<bool>())
        results["arm"]["ft_times"] = runArmPicture(run).along_times;
    }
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
  if (!run.nothing_inside.empty()) {
    results["nothing_inside"] = nothingInsideJson(spec, run.options, run.stats, run.nothing_inside);
  }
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
    if (run.has_trajectory) results["trajectory"]["end"] = ftEndJson(spec, run.paths.ft_end);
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

}  // namespace lc::cli
