#pragma once
// The decomposition's sections of DIR/results.json (docs/decomposition.md):
//   "cells":       {"in_limits", "inside", "outside", "unknown"}
//   "lattice":     latticeJson below
//   "containment": {"mode", "split_depth", "certified_gap", "unknown", "boxes",
//                   "failed_nlopt_runs"}   certified_gap: largest (interval upper bound of phi
//                   - largest phi found) over unknown cells, 0 if none, null in fast mode
//   "util_bounds": {"certified_gap_lo", "certified_gap_hi"}: largest (util_lo - certified lower
//                   bound) and (certified upper bound - util_hi) over inside cells; null when
//                   not computed or when some cell had no certificate (domain error)
//   "memory":      {"cell_table_bytes_per_cell"}
// (the stage's seconds and the memory estimate, which depends on the thread count, are process
// facts: results.json's "run", src/pipeline/pipeline.h)

#include <nlohmann/json.hpp>

#include "ir/compiled_spec.h"
#include "runtime/cells/cell_table.h"
#include "runtime/cells/decompose.h"
#include "runtime/cells/lattice.h"

namespace lc::cli {

/// The top of every results.json: {"spec": {"name", "path", "hash" (16 hex digits)}, "n_d"}.
nlohmann::json resultsHeaderJson(const runtime::CompiledSpec& spec);

/// results.json's "n_d": the number the spec gives, or the list (one per task joint) of
/// `grid { n_d = [..] }` (docs/semantics.md 3).
nlohmann::json ndJson(const runtime::GridSpec& grid);

/// results.json's "lattice" (time-free and time-extended runs alike): per task joint
/// {"joint", "lo_deg", "width_deg", "count", "k0", "origin_deg", "wraps"} (wraps: a continuous
/// joint, docs/semantics.md 3).
nlohmann::json latticeJson(const runtime::CompiledSpec& spec, const runtime::Lattice& lattice);

/// Adds the sections above to *results (an object).
void addDecompositionReport(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                            const runtime::DecomposeOptions& options,
                            const runtime::DecomposeStats& stats, nlohmann::json* results);

/// "fast" / "certified".
const char* containmentModeName(runtime::ContainmentMode mode);

}  // namespace lc::cli
