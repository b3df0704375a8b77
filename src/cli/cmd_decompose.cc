// lcrun decompose SPEC [--set n_d=N]... [--threads T] [--containment fast|certified]
//                      [--max-memory SIZE] [--time-limit S] [--quiet] --out DIR
// The lattice of cells, a containment verdict per cell and utility bounds of the inside cells
// (docs/semantics.md 3, paper 4.1): the pipeline up to the decomposition; writes DIR/cells.csv and
// DIR/results.json atomically.
#include <fmt/core.h>

#include "src/cli/commands.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/pipeline.h"
#include "src/report/nothing_inside.h"
#include "src/report/report_decomposition.h"

namespace lc::cli {

int runDecompose(const PipelineArgs& args) {
  PipelineRun run;
  if (const int rc = runPipeline(args, Stage::kDecompose, &run); rc != kExitOk) return rc;
  if (!args.quiet) {
    const runtime::DecomposeStats& stats = run.stats;
    fmt::print(
        "{}: {} cells in the limits: {} inside, {} outside, {} mixed, {} unknown "
        "({} containment) in {:.2f} s\nwrote {}/cells.csv, {}/results.json\n",
        run.spec().name, stats.in_limits, stats.inside, stats.outside, stats.mixed, stats.unknown,
        containmentModeName(run.options.containment.mode), run.timings.get("decompose"),
        run.out_dir, run.out_dir);
    // docs/decomposition.md: when nothing is inside, which literals decided the cells.
    if (stats.inside == 0) fmt::print("{}", nothingInsideText(run.spec(), run.options, stats));
  }
  return kExitOk;
}

}  // namespace lc::cli
