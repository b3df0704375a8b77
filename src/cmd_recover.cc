// lcrun recover SPEC [--set ...] [--threads T] [--containment fast|certified] [--quiet] --out DIR
// Decomposition (SEMANTICS.md 3), then recovery motions and longevity for every declared fault
// (SEMANTICS.md 4-5, paper 4.3): the pipeline up to recovery; writes DIR/cells.csv (with Lw,
// worst_fault, L_<fault>), DIR/results.json and DIR/recovery.lcrec (docs/recovery_format.md),
// each atomically.
#include <cstdio>

#include "src/commands.h"
#include "src/exit_codes.h"
#include "src/pipeline.h"
#include "src/report_recovery.h"

namespace lc::cli {

namespace {

void printSummary(const PipelineRun& run) {
  const runtime::CompiledSpec& spec = run.spec();
  std::printf("%s: recovery for %zu faults in %.2f s\n", spec.name.c_str(), spec.faults.size(),
              run.timings.get("recovery"));
  for (std::size_t w = 0; w < spec.faults.size(); ++w) {
    std::printf("  %-16s %10llu cells applicable, %8u components\n", spec.faults[w].name.c_str(),
                static_cast<unsigned long long>(run.recovery.faults[w].applicable),
                run.recovery.faults[w].components);
  }
  std::printf("%s", violatedFaultLines(spec, run.recovery).c_str());
  const std::string& out = run.out_dir;
  std::printf("wrote %s/cells.csv, %s/results.json, %s/recovery.lcrec\n", out.c_str(),
              out.c_str(), out.c_str());
}

int runRecover(const PipelineArgs& args) {
  PipelineRun run;
  if (const int rc = runPipeline(args, Stage::kRecovery, &run); rc != kExitOk) return rc;
  if (!args.quiet) printSummary(run);
  return kExitOk;
}

}  // namespace

void addRecoverCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<PipelineArgs>();
  auto* sub = app.add_subcommand(
      "recover", "decompose, then recovery motions and longevity for every fault of the spec");
  addPipelineArgs(sub, args.get(), "output folder for cells.csv, results.json and recovery.lcrec");
  sub->callback([args, exit_code] { *exit_code = runRecover(*args); });
}

}  // namespace lc::cli
