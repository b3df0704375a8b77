#include "src/pipeline/output_files.h"

#include <algorithm>
#include <chrono>

#include "runtime/recovery/recovery_store.h"
#include "runtime/time/time_store.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/results.h"
#include "src/pipeline/stages.h"
#include "src/pipeline/terminal.h"
#include "src/report/cells_csv.h"
#include "src/report/html_report.h"
#include "src/report/paths_report.h"
#include "src/report/report_data.h"
#include "src/report/report_time.h"
#include "src/report/trajectory_report.h"
#include "src/svg/arm_svg.h"
#include "src/svg/fig4_svg.h"
#include "src/svg/slice_svg.h"
#include "src/svg/time_svg.h"

namespace lc::cli {

namespace {

using Clock = std::chrono::steady_clock;

/// What the writers share while the set is written.
struct WriteContext {
  PipelineRun& run;
  Clock::time_point started;
  std::string error;
  uint64_t store_bytes = 0;
  std::string store_data;  ///< recovery.lcrec's bytes, kept for report.html

  /// Writes one file of the set (nothing once a stop is requested).
  bool put(const char* name, const std::string& content) {
    return !run.control.stopRequested() && run.folder.write(name, content, &error);
  }
};

/// One output file: whether the run may write it (known before the stages run), whether it
/// does (after), and its writer.
struct OutputFile {
  const char* name;
  bool (*planned)(const PipelineRun& run);
  bool (*written)(const PipelineRun& run);
  bool (*write)(WriteContext* w);
};

bool timeExtended(const PipelineRun& run) { return run.spec().time.extended; }

bool hasRecovery(const PipelineRun& run) { return run.reached(Stage::kRecovery); }

bool hasPathFiles(const PipelineRun& run) {
  return run.reached(Stage::kPaths) && !run.spec().paths.empty();
}

bool hasTimeSvg(const PipelineRun& run) { return timeExtended(run) && hasPathFiles(run); }

bool mayHaveTrajectory(const PipelineRun& run) { return hasPathFiles(run); }

bool hasTrajectory(const PipelineRun& run) { return run.has_trajectory; }

bool mayHaveSlicePlot(const PipelineRun& run) {
  return !timeExtended(run) && hasPathFiles(run) && run.spec().joints.size() >= 2;
}

/// decompose and recover always write cells.csv; run only with --export-cells.
bool hasCellsCsv(const PipelineRun& run) { return run.last != Stage::kPaths || run.export_cells; }

bool always(const PipelineRun&) { return true; }

/// report.html: every `lcrun run` (not decompose or recover, whose folders hold no paths).
bool hasReport(const PipelineRun& run) { return run.reached(Stage::kPaths) && run.write_report; }

/// The recovery motions, with the time axis for a time-extended run (format version 6,
/// docs/recovery_format.md).
bool writeRecovery(WriteContext* w) {
  const PipelineRun& run = w->run;
  const std::string data =
      timeExtended(run) ? runtime::encodeTimeRecoveryStore(run.spec(), run.time.table, run.time.rec)
                        : runtime::encodeRecoveryStore(run.spec(), run.table.lattice, run.recovery);
  w->store_bytes = data.size();
  if (!w->put(kRecoveryFile, data)) return false;
  if (hasReport(run)) w->store_data = data;
  return true;
}

bool writeFtPath(WriteContext* w) {
  const PipelineRun& run = w->run;
  return w->put(kFtPathFile, timeExtended(run) ? timePathCsv(run.spec(), run.time, false)
                                               : pathCsv(run.spec(), run.paths.ft));
}

bool writeJiPath(WriteContext* w) {
  const PipelineRun& run = w->run;
  return w->put(kJiPathFile, timeExtended(run) ? timePathCsv(run.spec(), run.time, true)
                                               : pathCsv(run.spec(), run.paths.ji));
}

/// Why fig4.svg has no JI curves (docs/semantics.md 7: the baseline is the spec's choice).
std::string jiMissing(const runtime::CompiledSpec& spec) {
  return spec.baseline.joint_interpolated ? "" : "the spec has no `baseline joint_interpolated`";
}

bool writeFig4(WriteContext* w) {
  const PipelineRun& run = w->run;
  if (timeExtended(run)) return w->put("fig4.svg", timeFig4Svg(run.spec(), run.time));
  const std::string subtitle =
      "utility and worst-case longevity along the FT and JI paths (cf. paper Fig. 4)";
  return w->put("fig4.svg",
                fig4Svg(run.paths.ft, run.paths.ji, run.spec().name, subtitle,
                        {run.paths.has_ft ? "" : run.paths.ft_message, jiMissing(run.spec())}));
}

bool writeTimeSvg(WriteContext* w) {
  return w->put("time.svg", timeSvg(w->run.spec(), w->run.time, &w->run.control));
}

bool writeTrajectoryCsv(WriteContext* w) {
  return w->put("ft_trajectory.csv", trajectoryCsv(w->run.trajectory));
}

/// ft_trajectory.json's content.
nlohmann::json ftTrajectoryJson(const PipelineRun& run) {
  std::vector<std::string> names;
  for (const runtime::JointSpec& j : run.spec().joints) names.push_back(j.name);
  return trajectoryJson(names, run.trajectory, run.trajectory_settings,
                        {{"motion", "ft_path"},
                         {"spec", run.spec().name},
                         {"end", ftEndJson(run.spec(), run.paths.ft_end)}});
}

bool writeTrajectoryJson(WriteContext* w) {
  return w->put("ft_trajectory.json", ftTrajectoryJson(w->run).dump(1) + "\n");
}

bool writeSlice(WriteContext* w) {
  const PipelineRun& run = w->run;
  const auto [axes, chosen] = sliceJoints(run);
  return w->put(
      "slice.svg",
      run.paths.ft.empty()
          ? sliceSvgWithoutPath(run.spec(), run.table, run.recovery.Lw, run.paths.start_snap.cell,
                                run.paths.ft_message, axes, chosen, &run.control)
          : sliceSvg(run.spec(), run.table, run.recovery.Lw, run.paths.ft, axes, chosen,
                     &run.control));
}

bool writeArm(WriteContext* w) {
  const PipelineRun& run = w->run;
  return w->put("arm.svg", armSvg(run.spec(), run.compiled->frames_tape, runArmPicture(run)));
}

/// cells.csv is streamed to its staged path (one row per cell), then recorded in the set.
bool writeCells(WriteContext* w) {
  PipelineRun& run = w->run;
  const std::string path = run.folder.stagedPath(kCellsFile);
  FileDigest digest;
  const bool ok =
      timeExtended(run)
          ? writeTimeCellsCsv(path, run.spec(), run.time, run.control, &w->error, &digest)
          : writeCellsCsv(path, run.spec(), run.table, hasRecovery(run) ? &run.recovery : nullptr,
                          &run.control, &w->error, &digest);
  if (ok) run.folder.record(kCellsFile, digest);
  return ok;
}

/// report.html from what the other files hold: results.json's content (without its "run"
/// object, which report.html leaves out), ft_trajectory.json's, recovery.lcrec's bytes decoded
/// as `lcrun query` decodes them; the frame origins and the cell table's verdicts and util.
bool writeReport(WriteContext* w) {
  const PipelineRun& run = w->run;
  const nlohmann::json results = buildResults(run, w->store_bytes);
  const nlohmann::json trajectory =
      run.has_trajectory ? ftTrajectoryJson(run) : nlohmann::json(nullptr);
  runtime::RecoveryStore store;
  runtime::TimeRecoveryStore time_store;
  ReportSources s;
  s.results = &results;
  s.ft_trajectory = run.has_trajectory ? &trajectory : nullptr;
  if (!w->store_data.empty()) {
    const runtime::StageResult r =
        timeExtended(run)
            ? runtime::decodeTimeRecoveryStore(w->store_data, kRecoveryFile, &time_store)
            : runtime::decodeRecoveryStore(w->store_data, kRecoveryFile, &store);
    if (!r.ok()) {
      w->error = r.message;
      return false;
    }
    if (timeExtended(run)) {
      s.time_store = &time_store;
    } else {
      s.store = &store;
    }
  }
  s.cells_missing = "the run computed no cell table";
  if (!timeExtended(run)) {
    s.cells = [&run](runtime::CellId c) {
      return CellFacts{runtime::statusName(run.table.status[c]), run.table.util_lo[c],
                       run.table.util_hi[c]};
    };
  }
  const runtime::Tape& frames = run.compiled->frames_tape;
  if (!frames.outputs.empty()) {
    s.frames = [&frames](std::span<const double> q, std::vector<std::array<double, 3>>* o) {
      return frameOrigins(frames, q, o);
    };
  }
  s.no_robot = "the spec has no robot model (its task is over abstract joints)";
  if (const auto& goal = run.spec().report.goal_mm) {
    s.goal_mm = *goal;
    s.has_goal = true;
  }
  const std::string page = reportHtml(reportData(s));
  w->store_data.clear();
  w->store_data.shrink_to_fit();
  return w->put(kReportFile, page);
}

/// results.json last: it holds the write phase's timing and the recovery file's size.
bool writeResults(WriteContext* w) {
  w->run.timings.set("write", std::chrono::duration<double>(Clock::now() - w->started).count());
  return w->put(kResultsFile, buildResults(w->run, w->store_bytes).dump(2) + "\n");
}

// In the order written (and listed): results.json last.
constexpr OutputFile kOutputFiles[] = {
    {kRecoveryFile, hasRecovery, hasRecovery, writeRecovery},
    {kFtPathFile, hasPathFiles, hasPathFiles, writeFtPath},
    {kJiPathFile, hasPathFiles, hasPathFiles, writeJiPath},
    {"fig4.svg", hasPathFiles, hasPathFiles, writeFig4},
    {"time.svg", hasTimeSvg, hasTimeSvg, writeTimeSvg},
    {"ft_trajectory.csv", mayHaveTrajectory, hasTrajectory, writeTrajectoryCsv},
    {"ft_trajectory.json", mayHaveTrajectory, hasTrajectory, writeTrajectoryJson},
    {"slice.svg", mayHaveSlicePlot, hasSlicePlot, writeSlice},
    {"arm.svg", plansArmPlot, plansArmPlot, writeArm},
    {kCellsFile, hasCellsCsv, hasCellsCsv, writeCells},
    {kReportFile, hasReport, hasReport, writeReport},
    {kResultsFile, always, always, writeResults},
};

const char* commandName(Stage last) {
  switch (last) {
    case Stage::kCompile:
      return "check";
    case Stage::kDecompose:
      return "decompose";
    case Stage::kRecovery:
      return "recover";
    case Stage::kPaths:
      return "run";
  }
  return "run";
}

/// A writer failed: a stop (Ctrl-C, the time limit) while writing, or the file system's error.
int failWrite(const runtime::RunControl& control, const std::string& error) {
  if (control.stopRequested()) return failStage(control.stopResult("writing"));
  return failStage({runtime::StageStatus::kError, error});
}

}  // namespace

std::vector<std::string> plannedFiles(const PipelineRun& run) {
  std::vector<std::string> files;
  for (const OutputFile& f : kOutputFiles) {
    if (f.planned(run)) files.push_back(f.name);
  }
  return files;
}

std::vector<std::string> outputFiles(const PipelineRun& run) {
  std::vector<std::string> files;
  for (const OutputFile& f : kOutputFiles) {
    if (f.written(run)) files.push_back(f.name);
  }
  files.push_back(kManifestName);
  return files;
}

uint64_t writeBytes(const PipelineRun& run, uint64_t* store_bytes) {
  const runtime::Lattice& lattice = run.table.lattice;
  *store_bytes =
      hasRecovery(run) ? runtime::recoveryStoreBytes(run.spec(), lattice, run.recovery) : 0;
  uint64_t slice = 0;  // at most 256 bytes per cell of its slice
  if (lattice.dims() >= 2) {
    std::vector<uint64_t> counts;
    for (int j = 0; j < lattice.dims(); ++j) counts.push_back(lattice.axis(j).count);
    std::sort(counts.rbegin(), counts.rend());
    slice = counts[0] * counts[1] * 256;
  }
  // The trajectory files: at most ~40 bytes per number in the JSON tree and the CSV text.
  const uint64_t trajectory =
      run.trajectory.points.size() * (2 * static_cast<uint64_t>(lattice.dims()) + 4) * 40;
  // report.html: the recovery file's bytes kept, decoded once more, and the page (the FT
  // path's recovery motions with their frame origins: a few MiB).
  const uint64_t report = hasReport(run) ? 2 * *store_bytes + (8u << 20) : 0;
  // The codes (one byte per cell), the cells.csv buffer and the small reports (1 MiB each).
  return *store_bytes + (*store_bytes > 0 ? lattice.cellCount64() : 0) + (2u << 20) + slice +
         trajectory + report;
}

int writeOutputs(const PipelineArgs& args, PipelineRun* run) {
  applyStopHook("write", &run->control);
  WriteContext w{*run, Clock::now(), {}, 0, {}};
  bool written = !run->control.stopRequested();
  for (const OutputFile& f : kOutputFiles) {
    if (!written) break;
    if (f.written(*run)) written = f.write(&w);
  }
  std::vector<std::string> warnings;
  if (written && !run->control.stopRequested()) {
    written = run->folder.commit({{"command", commandName(run->last)}, {"spec", args.spec}},
                                 &w.error, &warnings);
  } else {
    written = false;
  }
  for (const std::string& warning : warnings) printWarning(warning);
  if (!written) return failWrite(run->control, w.error);
  return kExitOk;
}

}  // namespace lc::cli
