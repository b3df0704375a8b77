#include "src/pipeline.h"

#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "runtime/recovery/recovery.h"
#include "runtime/recovery/recovery_store.h"
#include "src/atomic_file.h"
#include "src/cells_csv.h"
#include "src/cli_values.h"
#include "src/compile_spec.h"
#include "src/exit_codes.h"
#include "src/fig4_svg.h"
#include "src/paths_report.h"
#include "src/report_decomposition.h"
#include "src/report_recovery.h"
#include "src/slice_svg.h"
#include "src/terminal.h"

namespace lc::cli {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

uint64_t peakRssBytes() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<uint64_t>(usage.ru_maxrss) * 1024;  // Linux: kilobytes
}

/// The one failure path: temporaries removed, the message, the exit code of the cause.
int fail(const runtime::StageResult& r) {
  removeTemporaries();
  const bool stopped = r.status == runtime::StageStatus::kCancelled ||
                       r.status == runtime::StageStatus::kTimeLimit;
  printError(stopped ? r.message + "; nothing was written" : r.message);
  return exitCodeFor(r.status);
}

/// Test hook (tests/src/stop_e2e_test.cc): LCRUN_TEST_STOP_AT=<stage> makes the time limit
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

/// slice.svg needs an FT path and at least two task joints.
bool hasSlicePlot(const PipelineRun& run) {
  return run.reached(Stage::kPaths) && !run.paths.ft.empty() && run.table.lattice.dims() >= 2;
}

bool hasPathFiles(const PipelineRun& run) {
  return run.reached(Stage::kPaths) && !run.spec().paths.empty();
}

int writeOutputs(const PipelineArgs& args, PipelineRun* run) {
  runtime::RunControl& control = run->control;
  applyStopHook("write", &control);
  const runtime::CompiledSpec& spec = run->spec();
  const std::string& dir = run->out_dir;
  const auto t = Clock::now();
  std::string error;
  uint64_t store_bytes = 0;
  auto ok = [&] { return !control.stopRequested(); };
  bool written = ok();
  if (written && run->reached(Stage::kRecovery)) {
    const std::string data = runtime::encodeRecoveryStore(spec, run->table.lattice, run->recovery);
    store_bytes = data.size();
    written = writeFileAtomic(dir + "/recovery.lcrec", data, &error) && ok();
  }
  if (run->reached(Stage::kPaths)) {
    if (hasPathFiles(*run)) {
      const std::string title = spec.name;
      const std::string subtitle =
          "utility and worst-case longevity along the FT and JI paths (cf. paper Fig. 4)";
      written = written && writeFileAtomic(dir + "/ft_path.csv", pathCsv(spec, run->paths.ft), &error) &&
                writeFileAtomic(dir + "/ji_path.csv", pathCsv(spec, run->paths.ji), &error) &&
                writeFileAtomic(dir + "/fig4.svg",
                                fig4Svg(run->paths.ft, run->paths.ji, title, subtitle), &error) &&
                ok();
    } else {
      // No path block: no path files. Remove those of an earlier run into this folder, which
      // would otherwise sit next to results that do not describe them.
      for (const char* f : {"ft_path.csv", "ji_path.csv", "fig4.svg"}) {
        std::error_code ec;
        std::filesystem::remove(dir + "/" + f, ec);
      }
    }
    if (hasSlicePlot(*run)) {
      written = written &&
                writeFileAtomic(dir + "/slice.svg",
                                sliceSvg(spec, run->table, run->recovery.Lw, run->paths.ft),
                                &error) &&
                ok();
    } else {
      std::error_code ec;
      std::filesystem::remove(dir + "/slice.svg", ec);
    }
  }
  // decompose and recover always write cells.csv; run only with --export-cells.
  const bool cells = run->last != Stage::kPaths || args.export_cells;
  if (written && cells) {
    written = writeCellsCsv(dir + "/cells.csv", spec, run->table,
                            run->reached(Stage::kRecovery) ? &run->recovery : nullptr, &control,
                            &error);
  }
  run->timings.set("write", since(t));
  if (written) {
    written = writeFileAtomic(dir + "/results.json",
                              buildResults(*run, store_bytes).dump(2) + "\n", &error) &&
              ok();
  }
  if (!written) return failWrite(control, error);
  return kExitOk;
}

}  // namespace

void addPipelineArgs(CLI::App* sub, PipelineArgs* args, const char* out_help, bool out_required) {
  sub->add_option("spec", args->spec, "the .lc spec file")->required();
  sub->add_option("--set", args->sets, "override a param: --set n_d=14 (repeatable)");
  sub->add_option("--threads", args->threads, "worker threads (default: all cores)")
      ->check(wholeNumberValidator(0, 1024, "a thread count (0 = all cores)"));
  sub->add_option("--time-limit", args->time_limit,
                  "stop (writing nothing, exit 124) after S seconds, the compile included")
      ->check(secondsValidator());
  sub->add_flag("--quiet", args->quiet, "no progress bar or summary");
  sub->add_option("--out", args->out, out_help)->required(out_required);
  addDecomposeOptions(sub, &args->decomp);
}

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
  if (run.reached(Stage::kRecovery)) files.push_back("recovery.lcrec");
  if (hasPathFiles(run)) {
    for (const char* f : {"ft_path.csv", "ji_path.csv", "fig4.svg"}) files.push_back(f);
  }
  if (hasSlicePlot(run)) files.push_back("slice.svg");
  if (run.last != Stage::kPaths || export_cells) files.push_back("cells.csv");
  files.push_back("results.json");
  return files;
}

nlohmann::json buildResults(const PipelineRun& run, uint64_t store_bytes) {
  const runtime::CompiledSpec& spec = run.spec();
  nlohmann::json results = resultsHeaderJson(spec);
  addDecompositionReport(spec, run.table, run.options, run.stats, &results);
  nlohmann::json process = {{"threads", run.control.threads},
                            {"process_peak_rss_bytes", peakRssBytes()},
                            {"estimated_bytes", run.stats.estimate.total_bytes()}};
  if (run.reached(Stage::kRecovery)) {
    results.update(recoveryReportJson(spec, run.table, run.recovery));
    results.update(recoveryStageJson(run.recovery, store_bytes));
    process["recovery_scratch_bytes"] =
        runtime::recoveryScratchBytes(run.table.lattice, spec.faults, run.control.threads);
  }
  if (run.reached(Stage::kPaths)) addPathsJson(spec, run.table.lattice, run.paths, &results);
  // Per stage (compile, decompose with its classification / util_bounds parts, recovery,
  // paths, write) and the total up to writing results.json.
  nlohmann::json timings = run.timings.json();
  timings["classification"] = run.stats.seconds_classification;
  timings["util_bounds"] = run.stats.seconds_util;
  process["timings_s"] = std::move(timings);
  results["run"] = std::move(process);
  return results;
}

int runPipeline(const PipelineArgs& args, Stage last, PipelineRun* run) {
  const auto t0 = Clock::now();
  run->last = last;
  run->control = makeRunControl(args.threads, args.time_limit, args.quiet);
  runtime::RunControl& control = run->control;

  applyStopHook("compile", &control);
  run->compiled = compileAndReport(args.spec, args.sets, &control);
  if (!run->compiled.ok()) {
    if (control.stopRequested()) return fail(control.stopResult("the compile"));
    return kExitSpecError;
  }
  if (control.stopRequested()) return fail(control.stopResult("the compile"));
  run->timings.set("compile", since(t0));
  const runtime::CompiledSpec& spec = run->spec();
  std::string error;
  if (!makeDecomposeOptions(spec, args.decomp, &run->options, &error)) {
    printError(error);
    return kExitUsageError;
  }

  applyStopHook("decompose", &control);
  auto t = Clock::now();
  if (const runtime::StageResult r =
          runtime::decompose(spec, run->options, control, &run->table, &run->stats);
      !r.ok()) {
    return fail(r);
  }
  run->timings.set("decompose", since(t));
  // The folder is made only after the decomposition, so a refused (memory guard) or
  // interrupted run leaves nothing behind.
  run->out_dir = args.out.empty() ? "out/" + spec.name : args.out;
  if (!makeDirectories(run->out_dir, &error)) return fail({runtime::StageStatus::kError, error});

  if (run->reached(Stage::kRecovery)) {
    applyStopHook("recovery", &control);
    t = Clock::now();
    runtime::RecoveryOptions rec_options;
    rec_options.containment = run->options.containment;  // docs/semantics.md 4: the task's engine
    if (const runtime::StageResult r =
            runtime::computeRecovery(spec, run->table, rec_options, control, &run->recovery);
        !r.ok()) {
      return fail(r);
    }
    run->timings.set("recovery", since(t));
    for (const std::string& w : recoveryWarnings(spec, run->recovery)) printWarning(w);
  }
  if (run->reached(Stage::kPaths)) {
    applyStopHook("paths", &control);
    t = Clock::now();
    run->paths = runtime::computePaths(spec, run->table, run->recovery, control);
    if (!run->paths.status.ok()) return fail(run->paths.status);
    run->timings.set("paths", since(t));
    for (const std::string& w : run->paths.warnings) printWarning(w);
  }
  run->timings.set("total", since(t0));  // results.json gets the figure up to writing
  const int rc = writeOutputs(args, run);
  run->timings.set("total", since(t0));  // the summary, after writing
  return rc;
}

}  // namespace lc::cli
