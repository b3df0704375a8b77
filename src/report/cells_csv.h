#pragma once
// DIR/cells.csv (docs/decomposition.md): one row per cell in the joint limits,
//   id,x1,...,xn,status,util_lo,util_hi[,Lw,worst_fault,L_<fault>...,L_lo_<fault>...]
// x = 0-based lattice index per task joint counted from the lowest cell in the limits,
// status inside/outside/unknown, util empty unless inside; with recovery results, Lw and the
// worst-case fault's name (empty where no fault applies), one L column per fault (empty
// where that fault is not applicable, 0 where a static fault violates the task at once), then
// one L_lo column per fault (the guaranteed longevity, docs/semantics.md 5). Numbers in shortest
// round-trip form (std::to_chars). Fields that contain a comma or a quote (fault names such as
// frozen(2,3)) are quoted as in RFC 4180. Written atomically and streamed, never built as one
// string.

#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/cell_table.h"
#include "runtime/exec/run_control.h"
#include "runtime/recovery/recovery_result.h"
#include "src/io/atomic_file.h"

namespace lc::cli {

/// Writes the table; rec may be null (no recovery columns). Stops without replacing `path`
/// when control->stopRequested() (control may be null). False with *error on failure or stop.
bool writeCellsCsv(const std::string& path, const runtime::CompiledSpec& spec,
                   const runtime::CellTable& table, const runtime::RecoveryResult* rec,
                   const runtime::RunControl* control, std::string* error,
                   FileDigest* digest = nullptr);

/// cells.csv's header line ('\n' included; rec null: no recovery columns).
std::string cellsCsvHeader(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                           const runtime::RecoveryResult* rec);
/// Appends cell c's row ('\n' included) to *line; x is scratch of lattice.dims() entries.
/// writeCellsCsv writes these rows, and the Python module reads them back (Run.cells).
void appendCellsCsvRow(runtime::CellId c, const runtime::CompiledSpec& spec,
                       const runtime::CellTable& table, const runtime::RecoveryResult* rec,
                       std::vector<int32_t>* x, std::string* line);

/// Appends the shortest round-trip decimal form of v (nothing for NaN) to *out.
void appendNumber(double v, std::string* out);
/// Appends a CSV field, quoted when it holds a comma, a quote or a line break.
void appendCsvField(const std::string& field, std::string* out);

}  // namespace lc::cli
