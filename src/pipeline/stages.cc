#include "src/pipeline/stages.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <span>
#include <string_view>

#include "ir/text.h"
#include "ir/units.h"
#include "runtime/paths/snap.h"
#include "runtime/recovery/recovery.h"
#include "runtime/time/time_trajectory.h"
#include "src/pipeline/job.h"
#include "src/report/report_recovery.h"
#include "src/report/trajectory_report.h"

namespace lc::cli {

namespace {

using Clock = std::chrono::steady_clock;

/// One stage after the compile: the command stage that includes it, whether the other ranks of
/// a job take part (docs/scaling.md), its memory guard (null: the stage checks its own) and
/// its computation.
struct StageRow {
  const char* name;  ///< its timing, its stop hook, its messages
  Stage stage;
  bool shared;
  runtime::StageResult (*guard)(PipelineRun* run);
  runtime::StageResult (*compute)(const PipelineArgs& args, PipelineRun* run);
};

std::string cellsTimes(uint64_t cells, uint64_t bytes, const char* what) {
  return std::to_string(cells) + " cells x " + std::to_string(bytes) + " bytes " + what;
}

/// What the stages before the paths keep in memory: the cell table and the recovery results.
uint64_t heldBytes(const PipelineRun& run) {
  return run.stats.estimate.table_bytes + run.recovery_estimate.result_bytes;
}

runtime::StageResult decomposeStage(const PipelineArgs&, PipelineRun* run) {
  return runtime::decompose(run->spec(), run->options, run->control, &run->table, &run->stats);
}

/// What the recovery stage keeps and needs (runtime::estimateRecovery).
runtime::StageResult recoveryGuard(PipelineRun* run) {
  const runtime::Lattice& lattice = run->table.lattice;
  const std::vector<runtime::FaultSpec>& faults = run->spec().faults;
  runtime::RecoveryEstimate& e = run->recovery_estimate;
  e = runtime::estimateRecovery(lattice, faults, run->control.threads,
                                run->stats.estimate.scratch_bytes);
  const uint64_t cells = lattice.cellCount64();
  return checkMemory(*run, "the recovery stage", run->stats.estimate.table_bytes, e.total_bytes(),
                     std::to_string(faults.size()) + " faults: " +
                         cellsTimes(cells, e.result_bytes / std::max<uint64_t>(cells, 1),
                                    "for the motions and longevities") +
                         " + " + formatBytes(e.scratch_bytes) + " of scratch");
}

runtime::StageResult recoveryStage(const PipelineArgs&, PipelineRun* run) {
  runtime::RecoveryOptions rec_options;
  rec_options.containment = run->options.containment;  // docs/semantics.md 4: the task's engine
  const runtime::StageResult r =
      runtime::computeRecovery(run->spec(), run->table, rec_options, run->control, &run->recovery);
  if (r.ok()) {
    for (const std::string& w : recoveryWarnings(run->spec(), run->recovery)) {
      run->warnings.push_back(w);
    }
  }
  return r;
}

/// The paths stage's arrays against the budget; what is left goes to the search's label store
/// (checked as it grows).
runtime::StageResult pathsGuard(PipelineRun* run) {
  const uint64_t held = heldBytes(*run);
  const uint64_t paths_bytes = runtime::estimatePathsBytes(run->table.lattice);
  runtime::StageResult r =
      checkMemory(*run, "the paths stage", held, paths_bytes,
                  "at most " + formatBytes(paths_bytes) +
                      " for perf and the path search; its labels are checked as they grow");
  if (r.ok()) run->control.memory_left = run->options.max_memory_bytes - held - paths_bytes;
  return r;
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
  const runtime::StageResult r =
      runtime::buildTrajectory(run->table.lattice, cells, p.motion_start, p.ft_end.q, {},
                               run->trajectory_settings.options(), &run->trajectory);
  run->has_trajectory = r.ok();
  if (!r.ok()) {
    run->trajectory_reason = r.message;
    run->warnings.push_back("no ft_trajectory files: " + r.message);
  }
}

runtime::StageResult pathsStage(const PipelineArgs& args, PipelineRun* run) {
  run->paths =
      runtime::computePathsReleasing(run->spec(), run->table, &run->recovery, run->control);
  run->control.memory_left = UINT64_MAX;
  if (!run->paths.status.ok()) return run->paths.status;
  for (const std::string& w : run->paths.warnings) run->warnings.push_back(w);
  buildFtTrajectory(args, run);
  // The reports read the steps and the counts: perf and the tree's arrays are freed before
  // the outputs are written.
  runtime::releasePathArrays(&run->paths);
  return {};
}

/// Time-extended (docs/semantics.md 9; runtime/time/): decompose over q x t (its memory guard
/// counts every stage's space-time arrays before allocating).
runtime::StageResult timeDecomposeStage(const PipelineArgs&, PipelineRun* run) {
  return runtime::decomposeTime(run->spec(), run->options, run->control, &run->time.table,
                                &run->time.stats);
}

/// U and every fault's L by the backward recursion over slices.
runtime::StageResult timeRecoveryStage(const PipelineArgs&, PipelineRun* run) {
  return runtime::computeTimeRecovery(run->spec(), run->time.table, run->options, run->control,
                                      &run->time.rec);
}

/// The time-extended FT path as a slice-timed trajectory (docs/trajectories.md): the horizon
/// lasts settings { horizon_s } seconds, else as long as makes the model's speed bound the
/// path's max_speed (or the default).
void buildTimeFtTrajectory(const PipelineArgs& args, PipelineRun* run) {
  const runtime::CompiledSpec& spec = run->spec();
  const runtime::TimePathsResult& p = run->time.paths;
  if (spec.paths.empty() || !p.has_ft) {
    run->trajectory_reason = spec.paths.empty() ? "the spec has no path block" : p.ft_message;
    return;
  }
  TrajectorySettings& s = run->trajectory_settings;
  s = ftTrajectorySettings(spec.paths.front(), args.trajectory_rate);
  const runtime::TimeTable& table = run->time.table;
  double per_t =
      runtime::secondsPerTForSpeed(table.lattice, table.tau(), s.max_speed_deg * kDegToRad);
  s.horizon_s_from = s.max_speed_from == "spec" ? "max_speed" : "default max_speed";
  if (spec.time.horizon_s > 0) {
    per_t = spec.time.horizon_s / spec.horizon;
    s.horizon_s_from = "spec";
  }
  s.horizon_s = per_t * spec.horizon;
  s.speed_bound_deg.clear();
  for (double v : runtime::sliceSpeedBound(table.lattice, table.tau(), per_t)) {
    s.speed_bound_deg.push_back(degrees(v));
  }
  s.max_speed_deg = *std::max_element(s.speed_bound_deg.begin(), s.speed_bound_deg.end());
  s.max_speed_from = "slices";
  const runtime::StageResult r =
      runtime::buildSliceTrajectory(table.lattice, table.tau(), p.ft, p.motion_start, 0.0, {},
                                    {per_t, s.sample_rate_hz}, &run->trajectory);
  run->has_trajectory = r.ok();
  if (!r.ok()) {
    run->trajectory_reason = r.message;
    run->warnings.push_back("no ft_trajectory files: " + r.message);
  }
}

/// perf and the paths by dynamic programming over the slices.
runtime::StageResult timePathsStage(const PipelineArgs& args, PipelineRun* run) {
  TimeRun& time = run->time;
  time.paths = runtime::computeTimePaths(run->spec(), time.table, time.rec, run->control);
  if (!time.paths.status.ok()) return time.paths.status;
  for (const std::string& w : time.paths.warnings) run->warnings.push_back(w);
  buildTimeFtTrajectory(args, run);
  return {};
}

/// A time-free run whose start has no inside cell near it (docs/decomposition.md): why, in
/// run->nothing_inside; the stages stop there.
void noteNothingInside(PipelineRun* run) {
  const runtime::CompiledSpec& spec = run->spec();
  if (spec.time.extended || run->last != Stage::kPaths) return;
  if (run->stats.inside == 0) {
    run->nothing_inside = "no cell is inside the task";
    return;
  }
  if (spec.paths.empty() || spec.paths.front().start.size() != spec.joints.size()) return;
  const runtime::PathSpec& ps = spec.paths.front();
  const runtime::SnapResult s = runtime::snapToInside(run->table, ps.start, ps.snap_max_cells,
                                                      "path '" + ps.name + "' start");
  if (!s.ok) run->nothing_inside = (ps.where.empty() ? "" : ps.where + ": ") + s.message;
}

// The other ranks take part in the decomposition and, time-free, in the recovery's faults.
constexpr StageRow kStages[] = {
    {"decompose", Stage::kDecompose, true, nullptr, decomposeStage},
    {"recovery", Stage::kRecovery, true, recoveryGuard, recoveryStage},
    {"paths", Stage::kPaths, false, pathsGuard, pathsStage},
};
constexpr StageRow kTimeStages[] = {
    {"decompose", Stage::kDecompose, true, nullptr, timeDecomposeStage},
    {"recovery", Stage::kRecovery, false, nullptr, timeRecoveryStage},
    {"paths", Stage::kPaths, false, nullptr, timePathsStage},
};

}  // namespace

void applyStopHook(const char* stage, runtime::RunControl* control) {
  const char* at = std::getenv("LCRUN_TEST_STOP_AT");
  if (at != nullptr && std::string_view(at) == stage) {
    control->deadline = Clock::now() - std::chrono::seconds(1);
  }
}

runtime::StageResult checkMemory(const PipelineRun& run, const std::string& stage, uint64_t held,
                                 uint64_t need, const std::string& breakdown) {
  const uint64_t budget = run.options.max_memory_bytes;
  if (held <= budget && need <= budget - held) return {};
  return {runtime::StageStatus::kOutOfMemoryBudget,
          stage + " at " + run.spec().grid.ndText() + " needs about " + formatBytes(need) + " (" +
              breakdown + ") on top of the " + formatBytes(held) +
              " the earlier stages keep, over the memory budget of " + formatBytes(budget) +
              "; lower n_d or raise --max-memory"};
}

bool leaveSharedPasses(PipelineRun* run) {
  if (!currentJob().isRoot()) return false;
  run->exchange = singleProcessExchange(run->checkpoint.get());
  run->control.exchange = run->exchange.get();
  return true;
}

runtime::StageResult computeStages(const PipelineArgs& args, PipelineRun* run) {
  const std::span<const StageRow> rows(run->spec().time.extended ? std::span(kTimeStages)
                                                                 : std::span(kStages));
  // The other ranks stop after the last shared stage this command reaches.
  const StageRow* last_shared = nullptr;
  for (const StageRow& row : rows) {
    if (row.shared && run->reached(row.stage)) last_shared = &row;
  }
  for (const StageRow& row : rows) {
    if (!run->reached(row.stage)) break;
    if (row.guard != nullptr) {
      if (runtime::StageResult r = row.guard(run); !r.ok()) return r;
    }
    applyStopHook(row.name, &run->control);
    const auto t = Clock::now();
    if (runtime::StageResult r = row.compute(args, run); !r.ok()) return r;
    run->timings.set(row.name, std::chrono::duration<double>(Clock::now() - t).count());
    if (row.stage == Stage::kDecompose) noteNothingInside(run);
    if (!run->nothing_inside.empty()) {
      leaveSharedPasses(run);  // the other ranks stop here too (they hold the same table)
      break;
    }
    if (&row == last_shared && !leaveSharedPasses(run)) return {};
  }
  run->held_bytes = heldBytes(*run);
  return {};
}

}  // namespace lc::cli
