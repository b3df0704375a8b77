#pragma once
// What every command that decomposes shares (lcrun decompose, recover, run): the common
// options (SPEC, --set, --threads, --time-limit, --quiet, --out and the decomposition's), and
// the prologue compile -> stage options -> output folder -> decomposition.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "lang/compiler.h"
#include "runtime/cells/cell_table.h"
#include "runtime/cells/decompose.h"
#include "runtime/exec/run_control.h"
#include "src/decompose_options.h"

namespace lc::cli {

struct StageArgs {
  std::string spec;
  std::vector<std::string> sets;
  int threads = 0;
  double time_limit = 0;
  bool quiet = false;
  std::string out;
  DecomposeCliOptions decomp;
};

/// Registers SPEC, --set, --threads, --time-limit, --quiet, --out (help: out_help) and the
/// decomposition's options on `sub`. With out_required = false an empty --out means
/// "out/<spec name>" (lcrun run).
void addStageArgs(CLI::App* sub, StageArgs* args, const char* out_help, bool out_required = true);

/// The compiled spec and its decomposition.
struct DecomposedSpec {
  lang::CompileResult compiled;
  runtime::DecomposeOptions options;
  runtime::RunControl control;
  runtime::CellTable table;
  runtime::DecomposeStats stats;
  std::string out_dir;  ///< args.out, or "out/<spec name>" when that is empty
  double decompose_seconds = 0;  ///< wall time of the decomposition stage
  const runtime::CompiledSpec& spec() const { return compiled.spec; }
};

/// Compiles args.spec, makes the stage options, decomposes, then makes the output folder
/// (out_dir). Returns kExitOk, or the exit code after printing what went wrong (diagnostics,
/// bad option, failed stage).
int compileAndDecompose(const StageArgs& args, DecomposedSpec* out);

}  // namespace lc::cli
