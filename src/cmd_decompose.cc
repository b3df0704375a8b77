// lcrun decompose SPEC [--set n_d=N]... [--threads T] [--containment fast|certified]
//                      [--max-memory SIZE] [--time-limit S] [--quiet] --out DIR
// The lattice of cells, a containment verdict per cell and utility bounds of the inside cells
// (SEMANTICS.md 3, paper 4.1): the pipeline up to the decomposition; writes DIR/cells.csv and
// DIR/results.json atomically.
#include <cstdio>

#include "src/commands.h"
#include "src/exit_codes.h"
#include "src/pipeline.h"
#include "src/report_decomposition.h"

namespace lc::cli {

namespace {

int runDecompose(const PipelineArgs& args) {
  PipelineRun run;
  if (const int rc = runPipeline(args, Stage::kDecompose, &run); rc != kExitOk) return rc;
  if (!args.quiet) {
    const runtime::DecomposeStats& stats = run.stats;
    std::printf("%s: %llu cells in the limits: %llu inside, %llu outside, %llu unknown "
                "(%s containment) in %.2f s\nwrote %s/cells.csv, %s/results.json\n",
                run.spec().name.c_str(), static_cast<unsigned long long>(stats.in_limits),
                static_cast<unsigned long long>(stats.inside),
                static_cast<unsigned long long>(stats.outside),
                static_cast<unsigned long long>(stats.unknown),
                containmentModeName(run.options.containment.mode), run.timings.get("decompose"),
                run.out_dir.c_str(), run.out_dir.c_str());
  }
  return kExitOk;
}

}  // namespace

void addDecomposeCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<PipelineArgs>();
  auto* sub = app.add_subcommand(
      "decompose", "decompose joint space into cells: containment verdicts and utility bounds");
  addPipelineArgs(sub, args.get(), "output folder for cells.csv and results.json");
  sub->callback([args, exit_code] { *exit_code = runDecompose(*args); });
}

}  // namespace lc::cli
