// lcrun run SPEC (= lcrun SPEC) [--set k=v]... [--threads T] [--containment fast|certified]
//   [--out DIR] [--export-cells] [--quiet] [--time-limit S] [--max-memory SIZE]
// The whole pipeline: compile -> decompose (paper 4.1) -> recovery and longevity (4.2-4.3) ->
// perf, the fault tolerant path and the joint-interpolated baseline (4.4-5) -> out/<spec>/:
// results.json, ft_path.csv, ji_path.csv, recovery.lcrec, fig4.svg and, with --export-cells,
// cells.csv. Each file is written atomically; nothing is written unless every stage finished.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "runtime/paths/ft_paths.h"
#include "runtime/recovery/recovery.h"
#include "src/atomic_file.h"
#include "src/cells_csv.h"
#include "src/cli_common.h"
#include "src/commands.h"
#include "src/decomposed_spec.h"
#include "src/fig4_svg.h"
#include "src/paths_report.h"
#include "src/slice_svg.h"
#include "src/recovery_stage.h"
#include "src/report_decomposition.h"
#include "src/report_recovery.h"

namespace lc::cli {

namespace {

struct RunArgs {
  StageArgs stage;
  bool export_cells = false;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int failStage(const runtime::StageResult& r) {
  removeTemporaries();
  printError(r.message);
  return stageExitCode(r);
}

/// Everything the pipeline computed, for the writers.
struct Pipeline {
  DecomposedSpec d;
  runtime::RecoveryResult recovery;
  runtime::PathsResult paths;
  nlohmann::json timings = nlohmann::json::object();  ///< seconds per stage
};

nlohmann::json buildResults(const Pipeline& p, uint64_t store_bytes) {
  const runtime::CompiledSpec& spec = p.d.spec();
  nlohmann::json results = resultsHeaderJson(spec);
  addDecompositionReport(spec, p.d.table, p.d.options, p.d.stats, &results);
  results.update(recoveryReportJson(spec, p.d.table, p.recovery));
  results.update(recoveryStageJson(
      p.timings.value("recovery", 0.0), p.d.control.threads, p.recovery, store_bytes,
      runtime::recoveryScratchBytes(p.d.table.lattice, spec.faults, p.d.control.threads)));
  addPathsJson(spec, p.d.table.lattice, p.paths, &results);
  results["summary"]["timings_s"] = p.timings;  // per pipeline stage (issue 5)
  // Top level: the decomposition's own breakdown plus the pipeline's stages.
  if (!results.contains("timings_s")) results["timings_s"] = nlohmann::json::object();
  results["timings_s"].update(p.timings);
  return results;
}

/// slice.svg needs an FT path and at least two task joints.
bool hasSlicePlot(const Pipeline& p) {
  return !p.paths.ft.empty() && p.d.table.lattice.dims() >= 2;
}

int writeOutputs(const RunArgs& args, Pipeline* p) {
  const runtime::CompiledSpec& spec = p->d.spec();
  const std::string& dir = p->d.out_dir;
  const auto t = Clock::now();
  std::string error;
  uint64_t store_bytes = 0;
  const std::string title = spec.name;
  const std::string subtitle =
      "utility and worst-case longevity along the FT and JI paths (cf. paper Fig. 4)";
  bool ok = writeRecoveryFile(dir + "/recovery.lcrec", spec, p->d.table.lattice, p->recovery,
                              &store_bytes, &error);
  if (spec.paths.empty()) {
    // No path block: no path files. Remove those of an earlier run into this folder, which
    // would otherwise sit next to results that do not describe them.
    for (const char* f : {"ft_path.csv", "ji_path.csv", "fig4.svg"}) {
      std::error_code ec;
      std::filesystem::remove(dir + "/" + f, ec);
    }
  } else {
    ok = ok && writeFileAtomic(dir + "/ft_path.csv", pathCsv(spec, p->paths.ft), &error) &&
         writeFileAtomic(dir + "/ji_path.csv", pathCsv(spec, p->paths.ji), &error) &&
         writeFileAtomic(dir + "/fig4.svg", fig4Svg(p->paths.ft, p->paths.ji, title, subtitle),
                         &error);
  }
  if (hasSlicePlot(*p)) {
    ok = ok && writeFileAtomic(dir + "/slice.svg",
                               sliceSvg(spec, p->d.table, p->recovery.Lw, p->paths.ft), &error);
  } else {
    std::error_code ec;
    std::filesystem::remove(dir + "/slice.svg", ec);
  }
  if (ok && args.export_cells) {
    ok = writeCellsCsv(dir + "/cells.csv", spec, p->d.table, &p->recovery, &p->d.control, &error);
  }
  p->timings["write"] = since(t);
  if (ok) {
    ok = writeFileAtomic(dir + "/results.json", buildResults(*p, store_bytes).dump(2) + "\n",
                         &error);
  }
  if (!ok) {
    removeTemporaries();
    printError(error);
    return p->d.control.stopRequested() ? 130 : kExitSpecError;
  }
  return kExitOk;
}

void printSummary(const Pipeline& p, bool export_cells) {
  const runtime::CompiledSpec& spec = p.d.spec();
  const runtime::DecomposeStats& s = p.d.stats;
  std::printf("%s: %llu cells in the limits: %llu inside, %llu outside, %llu unknown (%s)\n",
              spec.name.c_str(), static_cast<unsigned long long>(s.in_limits),
              static_cast<unsigned long long>(s.inside), static_cast<unsigned long long>(s.outside),
              static_cast<unsigned long long>(s.unknown), containmentModeName(p.d.options.mode));
  std::printf("faults: %zu; V0: %zu cells of perf %.6g; cells connected to V0: %zu\n",
              spec.faults.size(), p.paths.tree.v0.size(), p.paths.tree.max_perf,
              p.paths.tree.order.size());
  std::printf("timings (s):");
  for (const char* k : {"compile", "decompose", "recovery", "paths", "write", "total"}) {
    if (p.timings.contains(k)) std::printf(" %s %.2f", k, p.timings[k].get<double>());
  }
  std::printf("\n");
  if (!p.paths.has_ft) std::printf("%s\n", p.paths.ft_message.c_str());
  if (spec.paths.empty()) {
    std::printf("wrote %s/{results.json, recovery.lcrec%s}\n", p.d.out_dir.c_str(),
                export_cells ? ", cells.csv" : "");
    return;
  }
  std::printf("%s", comparisonTable(spec, p.paths).c_str());
  std::printf("wrote %s/{results.json, ft_path.csv, ji_path.csv, fig4.svg%s, recovery.lcrec%s}\n",
              p.d.out_dir.c_str(), hasSlicePlot(p) ? ", slice.svg" : "",
              export_cells ? ", cells.csv" : "");
}

int runPipeline(const RunArgs& args) {
  const auto t0 = Clock::now();
  Pipeline p;
  if (const int rc = compileAndDecompose(args.stage, &p.d); rc != kExitOk) return rc;
  p.timings["compile"] = since(t0) - p.d.decompose_seconds;
  p.timings["decompose"] = p.d.decompose_seconds;
  const runtime::CompiledSpec& spec = p.d.spec();
  double seconds = 0;
  if (const runtime::StageResult r = runRecoveryStage(spec, p.d.table, p.d.options, p.d.control,
                                                      &p.recovery, &seconds);
      !r.ok()) {
    return failStage(r);
  }
  p.timings["recovery"] = seconds;
  const auto t = Clock::now();
  p.paths = runtime::computePaths(spec, p.d.table, p.recovery, p.d.control);
  if (!p.paths.status.ok()) return failStage(p.paths.status);
  p.timings["paths"] = since(t);
  for (const std::string& w : p.paths.warnings) printWarning(w);
  p.timings["total"] = since(t0);  // the files get the figure up to writing
  if (const int rc = writeOutputs(args, &p); rc != kExitOk) return rc;
  p.timings["total"] = since(t0);
  if (!args.stage.quiet) printSummary(p, args.export_cells);
  return kExitOk;
}

}  // namespace

void addRunCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<RunArgs>();
  auto* sub = app.add_subcommand(
      "run", "the whole pipeline: decompose, recover, fault tolerant path vs joint-interpolated "
             "baseline; writes out/<spec name>/ (or --out)");
  addStageArgs(sub, &args->stage, "output folder (default: out/<spec name>)", false);
  sub->add_flag("--export-cells", args->export_cells, "also write cells.csv (one row per cell)");
  sub->callback([args, exit_code] { *exit_code = runPipeline(*args); });
}

}  // namespace lc::cli
