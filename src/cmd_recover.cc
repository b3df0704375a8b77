// lcrun recover SPEC [--set ...] [--threads T] [--containment fast|certified] [--quiet] --out DIR
// Decomposition (SEMANTICS.md 3), then recovery motions and longevity for every declared fault
// (SEMANTICS.md 4-5, paper 4.3); writes DIR/cells.csv (with Lw, worst_fault, L_<fault>),
// DIR/results.json and DIR/recovery.lcrec (docs/recovery_format.md), each atomically.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "runtime/cells/decompose.h"
#include "runtime/recovery/recovery.h"
#include "src/atomic_file.h"
#include "src/cells_csv.h"
#include "src/cli_common.h"
#include "src/commands.h"
#include "src/decomposed_spec.h"
#include "src/recovery_stage.h"
#include "src/report_decomposition.h"
#include "src/report_recovery.h"

namespace lc::cli {

namespace {

int failStage(const runtime::StageResult& r) {
  removeTemporaries();
  printError(r.message);
  return stageExitCode(r);
}

void printSummary(const runtime::CompiledSpec& spec, const runtime::RecoveryResult& rec,
                  double seconds, const std::string& out) {
  std::printf("%s: recovery for %zu faults in %.2f s\n", spec.name.c_str(), spec.faults.size(),
              seconds);
  for (std::size_t w = 0; w < spec.faults.size(); ++w) {
    std::printf("  %-16s %10llu cells applicable, %8u components\n", spec.faults[w].name.c_str(),
                static_cast<unsigned long long>(rec.faults[w].applicable),
                rec.faults[w].components);
  }
  std::printf("wrote %s/cells.csv, %s/results.json, %s/recovery.lcrec\n", out.c_str(),
              out.c_str(), out.c_str());
}

int runRecover(const StageArgs& args) {
  DecomposedSpec d;
  if (const int rc = compileAndDecompose(args, &d); rc != kExitOk) return rc;
  const runtime::CompiledSpec& spec = d.spec();
  const runtime::RunControl& control = d.control;
  const runtime::CellTable& table = d.table;
  std::string error;
  runtime::RecoveryResult rec;
  double seconds = 0;
  if (runtime::StageResult r = runRecoveryStage(spec, table, d.options, control, &rec, &seconds);
      !r.ok()) {
    return failStage(r);
  }
  nlohmann::json results = resultsHeaderJson(spec);
  addDecompositionReport(spec, table, d.options, d.stats, &results);
  results.update(recoveryReportJson(spec, table, rec));
  uint64_t store_bytes = 0;
  const std::string csv = args.out + "/cells.csv";
  const std::string json = args.out + "/results.json";
  const std::string store = args.out + "/recovery.lcrec";
  bool ok = writeRecoveryFile(store, spec, table.lattice, rec, &store_bytes, &error);
  if (ok) {
    results.update(recoveryStageJson(
        seconds, control.threads, rec, store_bytes,
        runtime::recoveryScratchBytes(table.lattice, spec.faults, control.threads)));
    ok = writeCellsCsv(csv, spec, table, &rec, &control, &error) &&
         writeFileAtomic(json, results.dump(2) + "\n", &error);
  }
  if (!ok) {
    removeTemporaries();
    printError(error);
    return control.stopRequested() ? 130 : kExitSpecError;
  }
  if (!args.quiet) printSummary(spec, rec, seconds, args.out);
  return kExitOk;
}

}  // namespace

void addRecoverCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<StageArgs>();
  auto* sub = app.add_subcommand(
      "recover", "decompose, then recovery motions and longevity for every fault of the spec");
  addStageArgs(sub, args.get(), "output folder for cells.csv, results.json and recovery.lcrec");
  sub->callback([args, exit_code] { *exit_code = runRecover(*args); });
}

}  // namespace lc::cli
