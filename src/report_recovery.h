#pragma once
// The recovery stage's part of results.json (docs/semantics.md 4-5): the fault list with per-fault
// figures, and a histogram of the worst-case longevity L_w (eq. 8). Every number is recomputable
// from cells.csv: see the field comments.

#include <cstdint>

#include <nlohmann/json.hpp>

#include "runtime/cells/cell_table.h"
#include "ir/compiled_spec.h"
#include "runtime/recovery/recovery_result.h"

namespace lc::cli {

inline constexpr int kLwHistogramBins = 20;

/// {"faults": [...], "Lw_histogram": {...}}, to be merged into results.json's top level.
/// faults[i]: "name", "kind" ("frozen" | "static"), "joints" (1-based task joints, as in
/// frozen(j); empty for static), "applicable" (cells), "components", "mean_L" (mean of L over
/// the applicable cells, null if none).
/// Lw_histogram: "lo" = 0, "hi" = horizon T, "bins", "counts" (bin i holds
/// lo + i*w <= Lw < lo + (i+1)*w, w = (hi - lo)/bins; Lw = hi goes to the last bin), "cells"
/// (cells with an Lw), "at_goal" (Lw >= T - goal_tol), "no_fault_applicable" (inside cells
/// with no Lw).
nlohmann::json recoveryReportJson(const runtime::CompiledSpec& spec,
                                  const runtime::CellTable& table,
                                  const runtime::RecoveryResult& result);

/// {"recovery_stage": {"result_bytes", "store_bytes", "store_bytes_per_cell_fault"}}: what the
/// recovery result holds and what its stored file takes (independent of threads and runs; the
/// stage's seconds, scratch and peak memory are process facts, under results.json's "run").
nlohmann::json recoveryStageJson(const runtime::RecoveryResult& result, uint64_t store_bytes);

/// Resident bytes of a RecoveryResult's arrays.
uint64_t recoveryResultBytes(const runtime::RecoveryResult& result);

}  // namespace lc::cli
