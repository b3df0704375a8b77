#pragma once
// lcrun run on a time-extended spec (docs/semantics.md 9, docs/time.md): decompose over q x t,
// U / faults / L_w by the backward recursion over slices, perf, the FT path by dynamic
// programming and the JI baseline; writes results.json (with its "time" object), ft_path.csv,
// ji_path.csv and, with --export-cells, cells.csv (one row per
// space-time cell). The recovery file is not written for such a run (docs/time.md says why);
// an earlier run's file in the folder is removed so that `lcrun query` cannot answer from it.

#include <string>

#include "ir/compiled_spec.h"
#include "runtime/cells/decompose.h"
#include "runtime/exec/run_control.h"

namespace lc::cli {

/// Runs every stage on a compiled time-extended spec (src/pipeline.cc calls it after the
/// compile and the options) and writes out_dir. Returns the exit status (src/exit_codes.h).
int runTimeExtended(const runtime::CompiledSpec& spec, const runtime::DecomposeOptions& options,
                    const runtime::RunControl& control, const std::string& out_dir,
                    bool export_cells, bool quiet);

}  // namespace lc::cli
