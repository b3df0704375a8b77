// lcrun recover SPEC [--set ...] [--threads T] [--containment fast|certified] [--quiet] --out DIR
// Decomposition (docs/semantics.md 3), then recovery motions and longevity for every declared fault
// (docs/semantics.md 4-5, paper 4.3): the pipeline up to recovery; writes DIR/cells.csv (with Lw,
// worst_fault, L_<fault>), DIR/results.json and DIR/recovery.lcrec (docs/recovery_format.md),
// each atomically.
#include <fmt/core.h>

#include "src/cli/commands.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/pipeline.h"
#include "src/report/report_recovery.h"

namespace lc::cli {

namespace {

void printSummary(const PipelineRun& run) {
  const runtime::CompiledSpec& spec = run.spec();
  fmt::print("{}: recovery for {} faults in {:.2f} s\n", spec.name, spec.faults.size(),
             run.timings.get("recovery"));
  for (std::size_t w = 0; w < spec.faults.size(); ++w) {
    fmt::print("  {:<16} {:>10} cells applicable, {:>8} components\n", spec.faults[w].name,
               run.recovery.faults[w].applicable, run.recovery.faults[w].components);
  }
  fmt::print("{}", violatedFaultLines(spec, run.recovery));
  fmt::print("wrote {0}/cells.csv, {0}/results.json, {0}/recovery.lcrec\n", run.out_dir);
}

}  // namespace

int runRecover(const PipelineArgs& args) {
  PipelineRun run;
  if (const int rc = runPipeline(args, Stage::kRecovery, &run); rc != kExitOk) return rc;
  if (!args.quiet) printSummary(run);
  return kExitOk;
}

}  // namespace lc::cli
