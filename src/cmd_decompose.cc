// lcrun decompose SPEC [--set n_d=N]... [--threads T] [--containment fast|certified]
//                      [--max-memory SIZE] [--time-limit S] [--quiet] --out DIR
// The lattice of cells, a containment verdict per cell and utility bounds of the inside cells
// (SEMANTICS.md 3, paper 4.1); writes DIR/cells.csv and DIR/results.json atomically.
#include <sys/resource.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "runtime/cells/decompose.h"
#include "src/atomic_file.h"
#include "src/cells_csv.h"
#include "src/cli_common.h"
#include "src/commands.h"
#include "src/decomposed_spec.h"
#include "src/report_decomposition.h"

namespace lc::cli {

namespace {

uint64_t peakRssBytes() {
  struct rusage usage {};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<uint64_t>(usage.ru_maxrss) * 1024;  // Linux: kilobytes
}

int runDecompose(const StageArgs& args) {
  DecomposedSpec d;
  if (const int rc = compileAndDecompose(args, &d); rc != kExitOk) return rc;
  const runtime::CompiledSpec& spec = d.spec();
  const runtime::DecomposeOptions& options = d.options;
  const runtime::RunControl& control = d.control;
  const runtime::CellTable& table = d.table;
  const runtime::DecomposeStats& stats = d.stats;
  std::string error;
  nlohmann::json results = resultsHeaderJson(spec);
  addDecompositionReport(spec, table, options, stats, &results);
  results["memory"]["process_peak_rss_bytes"] = peakRssBytes();
  results["threads"] = control.threads;
  const std::string csv = args.out + "/cells.csv";
  const std::string json = args.out + "/results.json";
  if (!writeCellsCsv(csv, spec, table, nullptr, &control, &error) ||
      !writeFileAtomic(json, results.dump(2) + "\n", &error)) {
    removeTemporaries();
    printError(error);
    return control.stopRequested() ? 130 : kExitSpecError;
  }
  if (!args.quiet) {
    std::printf("%s: %llu cells in the limits: %llu inside, %llu outside, %llu unknown "
                "(%s containment) in %.2f s\nwrote %s, %s\n",
                spec.name.c_str(), static_cast<unsigned long long>(stats.in_limits),
                static_cast<unsigned long long>(stats.inside),
                static_cast<unsigned long long>(stats.outside),
                static_cast<unsigned long long>(stats.unknown), containmentModeName(options.mode),
                stats.seconds_total, csv.c_str(), json.c_str());
  }
  return kExitOk;
}

}  // namespace

void addDecomposeCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<StageArgs>();
  auto* sub = app.add_subcommand(
      "decompose", "decompose joint space into cells: containment verdicts and utility bounds");
  addStageArgs(sub, args.get(), "output folder for cells.csv and results.json");
  sub->callback([args, exit_code] { *exit_code = runDecompose(*args); });
}

}  // namespace lc::cli
