// lcrun run SPEC (= lcrun SPEC) [--set k=v]... [--threads T] [--containment fast|certified]
//   [--out DIR] [--export-cells] [--trajectory-rate HZ] [--slice-joints J1,J2] [--quiet]
//   [--time-limit S]
//   [--max-memory SIZE]
// The whole pipeline: compile -> decompose (paper 4.1) -> recovery and longevity (4.2-4.3) ->
// perf, the fault tolerant path and the joint-interpolated baseline (4.4-5) -> out/<spec>/:
// results.json, ft_path.csv, ji_path.csv, ft_trajectory.csv/.json, recovery.lcrec, fig4.svg,
// slice.svg, arm.svg (a spec with a robot) and, with --export-cells, cells.csv. Each file is
// written atomically; nothing is written unless every stage finished.
#include <fmt/core.h>

#include <cmath>

#include "src/cli/cli_values.h"
#include "src/cli/commands.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/output_files.h"
#include "src/pipeline/pipeline.h"
#include "src/pipeline/terminal.h"
#include "src/report/nothing_inside.h"
#include "src/report/paths_report.h"
#include "src/report/report_decomposition.h"
#include "src/report/report_recovery.h"
#include "src/report/report_time.h"

namespace lc::cli {

namespace {

void printTimings(const PipelineRun& run) {
  fmt::print("timings (s):");
  for (const auto& [stage, seconds] : run.timings.entries())
    fmt::print(" {} {:.2f}", stage, seconds);
  fmt::print("\n");
}

void printWritten(const PipelineRun& run) {
  std::string files;
  for (const std::string& f : outputFiles(run)) files += (files.empty() ? "" : ", ") + f;
  fmt::print("wrote {}/{{{}}}\n", run.out_dir, files);
}

void printSummary(const PipelineRun& run) {
  const runtime::CompiledSpec& spec = run.spec();
  const runtime::DecomposeStats& s = run.stats;
  fmt::print("{}: {} cells in the limits: {} inside, {} outside, {} mixed, {} unknown ({})\n",
             spec.name, s.in_limits, s.inside, s.outside, s.mixed, s.unknown,
             containmentModeName(run.options.containment.mode));
  const runtime::PathsResult& p = run.paths;
  if (p.end_cell != runtime::kNoCell) {  // `path .. to [..]`: V0 is the end's cell
    fmt::print(
        "faults: {}; V0: the path's end, cell {} of perf {:.6g} (max perf {:.6g}); cells "
        "connected to it: {}\n",
        spec.faults.size(), p.end_cell, p.end_perf, p.tree.max_perf, p.tree.reached);
  } else {
    const bool in_component = !spec.paths.empty();
    fmt::print("faults: {}; V0: {} cells of perf {:.6g}; cells connected to V0: {}\n",
               spec.faults.size(), p.tree.v0.size(),
               in_component ? p.start_component.max_perf : p.tree.max_perf, p.tree.reached);
    if (in_component && !std::isnan(p.elsewhere_perf)) {
      fmt::print(
          "V0 is the best the start can reach: its component has {} inside cells; a better perf, "
          "{:.6g}, lies in another component ({} cells) that no motion from the start reaches\n",
          p.start_component.cells, p.elsewhere_perf, p.elsewhere_cells);
    }
  }
  fmt::print("{}", violatedFaultLines(spec, run.recovery));
  printTimings(run);
  if (!run.paths.has_ft) fmt::print("{}\n", run.paths.ft_message);
  if (!spec.paths.empty()) fmt::print("{}", comparisonTable(spec, run.paths));
  if (run.has_trajectory) {
    const TrajectorySettings& t = run.trajectory_settings;
    fmt::print("FT trajectory: {:.3f} s at {:g} deg/s ({}), {} points at {:g} Hz ({})\n",
               run.trajectory.duration, t.max_speed_deg, t.max_speed_from,
               run.trajectory.points.size(), t.sample_rate_hz, t.sample_rate_from);
  } else if (!spec.paths.empty()) {
    fmt::print("no FT trajectory files: {}\n", run.trajectory_reason);
  }
  printWritten(run);
}

}  // namespace

/// docs/decomposition.md: no inside cell near the start: the counts, the deciding literals and
/// what to change (stderr, with the exit status it explains).
int reportNothingInside(const PipelineRun& run, bool quiet) {
  printError(run.nothing_inside +
             "; no fault tolerant path: the decomposition's results are written (exit status 4)");
  if (quiet) return kExitNothingInside;
  const runtime::DecomposeStats& s = run.stats;
  fmt::print("{}: {} cells in the limits: {} inside, {} outside, {} mixed, {} unknown ({})\n",
             run.spec().name, s.in_limits, s.inside, s.outside, s.mixed, s.unknown,
             containmentModeName(run.options.containment.mode));
  fmt::print("{}", nothingInsideText(run.spec(), run.options, s));
  printTimings(run);
  printWritten(run);
  return kExitNothingInside;
}

int runAll(const PipelineArgs& args) {
  PipelineRun run;
  if (const int rc = runPipeline(args, Stage::kPaths, &run); rc != kExitOk) return rc;
  if (!run.nothing_inside.empty()) return reportNothingInside(run, args.quiet);
  if (args.quiet) return kExitOk;
  if (run.spec().time.extended) {
    printTimeSummary(run.spec(), run.options, run.time);
    printTimings(run);
    printWritten(run);
  } else {
    printSummary(run);
  }
  return kExitOk;
}

}  // namespace lc::cli
