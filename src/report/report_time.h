#pragma once
// The reports of a time-extended run (docs/semantics.md 9, docs/time.md): results.json's body
// (its "time" object, the space-time cell counts, faults and paths with k, t_lo, t_hi),
// ft_path.csv / ji_path.csv, cells.csv (one row per space-time cell) and the terminal
// summary. src/pipeline/pipeline.cc runs the stages and writes these into the output folder.

#include <nlohmann/json.hpp>
#include <string>

#include "ir/compiled_spec.h"
#include "runtime/cells/decompose.h"
#include "runtime/exec/run_control.h"
#include "runtime/time/time_run.h"
#include "src/io/atomic_file.h"

namespace lc::cli {

using runtime::TimeRun;

/// results.json without its "run" object (process facts, added by src/pipeline/pipeline.cc).
nlohmann::json timeResultsJson(const runtime::CompiledSpec& spec,
                               const runtime::DecomposeOptions& options, const TimeRun& r);

/// ft_path.csv (ji = false) or ji_path.csv: step,k,t_lo,t_hi,cell,q.._deg,U,Lw,perf,
/// worst_fault,endpoint_cell,endpoint_k[,t,in_cell,violates][,x_mm,y_mm,z_mm].
std::string timePathCsv(const runtime::CompiledSpec& spec, const TimeRun& r, bool ji);

/// cells.csv: id,k,t_lo,t_hi,x..,status,U,Lw,worst_fault,L_<fault>..,perf, one row per
/// space-time cell in the limits (id = k * q_cells + c, unique), streamed to `path`. Stops
/// without replacing `path` when control.stopRequested(). False with *error.
bool writeTimeCellsCsv(const std::string& path, const runtime::CompiledSpec& spec, const TimeRun& r,
                       const runtime::RunControl& control, std::string* error, FileDigest* digest);

/// That cells.csv's header line ('\n' included).
std::string timeCellsCsvHeader(const runtime::CompiledSpec& spec, const TimeRun& r);
/// Appends space-time cell s's row ('\n' included) to *line; x is scratch of lattice.dims()
/// entries. writeTimeCellsCsv writes these rows, and the Python module reads them (Run.cells).
void appendTimeCellsCsvRow(runtime::StId s, const runtime::CompiledSpec& spec, const TimeRun& r,
                           std::vector<int32_t>* x, std::string* line);

/// The terminal summary of lcrun run on a time-extended spec.
void printTimeSummary(const runtime::CompiledSpec& spec, const runtime::DecomposeOptions& options,
                      const TimeRun& r);

}  // namespace lc::cli
