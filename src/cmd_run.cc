// lcrun run SPEC (= lcrun SPEC) [--set k=v]... [--threads T] [--containment fast|certified]
//   [--out DIR] [--export-cells] [--quiet] [--time-limit S] [--max-memory SIZE]
// The whole pipeline: compile -> decompose (paper 4.1) -> recovery and longevity (4.2-4.3) ->
// perf, the fault tolerant path and the joint-interpolated baseline (4.4-5) -> out/<spec>/:
// results.json, ft_path.csv, ji_path.csv, recovery.lcrec, fig4.svg, slice.svg and, with
// --export-cells, cells.csv. Each file is written atomically; nothing is written unless every
// stage finished.
#include <cstdio>

#include "src/commands.h"
#include "src/exit_codes.h"
#include "src/paths_report.h"
#include "src/pipeline.h"
#include "src/report_decomposition.h"

namespace lc::cli {

namespace {

void printSummary(const PipelineRun& run, bool export_cells) {
  const runtime::CompiledSpec& spec = run.spec();
  const runtime::DecomposeStats& s = run.stats;
  std::printf("%s: %llu cells in the limits: %llu inside, %llu outside, %llu unknown (%s)\n",
              spec.name.c_str(), static_cast<unsigned long long>(s.in_limits),
              static_cast<unsigned long long>(s.inside), static_cast<unsigned long long>(s.outside),
              static_cast<unsigned long long>(s.unknown), containmentModeName(run.options.mode));
  std::printf("faults: %zu; V0: %zu cells of perf %.6g; cells connected to V0: %zu\n",
              spec.faults.size(), run.paths.tree.v0.size(), run.paths.tree.max_perf,
              run.paths.tree.order.size());
  std::printf("timings (s):");
  for (const auto& [stage, seconds] : run.timings.entries()) {
    std::printf(" %s %.2f", stage.c_str(), seconds);
  }
  std::printf("\n");
  if (!run.paths.has_ft) std::printf("%s\n", run.paths.ft_message.c_str());
  if (!spec.paths.empty()) std::printf("%s", comparisonTable(spec, run.paths).c_str());
  std::string files;
  for (const std::string& f : outputFiles(run, export_cells)) files += (files.empty() ? "" : ", ") + f;
  std::printf("wrote %s/{%s}\n", run.out_dir.c_str(), files.c_str());
}

int runAll(const PipelineArgs& args) {
  PipelineRun run;
  if (const int rc = runPipeline(args, Stage::kPaths, &run); rc != kExitOk) return rc;
  if (!args.quiet) printSummary(run, run.export_cells);
  return kExitOk;
}

}  // namespace

void addRunCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<PipelineArgs>();
  auto* sub = app.add_subcommand(
      "run", "the whole pipeline: decompose, recover, fault tolerant path vs joint-interpolated "
             "baseline; writes out/<spec name>/ (or --out)");
  addPipelineArgs(sub, args.get(), "output folder (default: out/<spec name>)", false);
  sub->add_flag("--export-cells", args->export_cells, "also write cells.csv (one row per cell)");
  sub->callback([args, exit_code] { *exit_code = runAll(*args); });
}

}  // namespace lc::cli
