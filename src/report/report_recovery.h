#pragma once
// The recovery stage's part of results.json (docs/semantics.md 4-5): the fault list with per-fault
// figures, and a histogram of the worst-case longevity L_w (eq. 8). Every number is recomputable
// from cells.csv: see the field comments.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/cell_table.h"
#include "runtime/recovery/recovery_result.h"

namespace lc::cli {

inline constexpr int kLwHistogramBins = 20;

/// {"longevity", "faults": [...], "Lw_histogram": {...}}, to be merged into results.json's top
/// level. "longevity": "paper" (L_w from L, the util_hi of the recovery targets) or
/// "guaranteed" (from L_lo, the util_lo of the target reached; docs/semantics.md 5).
/// faults[i]: "name", "kind" ("frozen" | "static"), "joints" (1-based task joints, as in
/// frozen(j); empty for static), "applicable" (cells with a recovery motion), "violated"
/// (inside cells where a static fault violates the task at once: L = L_lo = 0, docs/semantics.md
/// 4), "components", "mean_L" and "mean_L_lo" (over the applicable and violated cells, null if
/// none), "warning" (null, or why the fault leaves no inside cell: recoveryWarnings).
/// Lw_histogram: "lo" = 0, "hi" = horizon T, "bins", "counts" (bin i holds
/// lo + i*w <= Lw < lo + (i+1)*w, w = (hi - lo)/bins; Lw = hi goes to the last bin), "cells"
/// (cells with an Lw), "at_goal" (Lw >= T - goal_tol), "no_fault_applicable" (inside cells
/// with no Lw).
nlohmann::json recoveryReportJson(const runtime::CompiledSpec& spec,
                                  const runtime::CellTable& table,
                                  const runtime::RecoveryResult& result);

/// One warning per static fault that no inside cell survives (every inside cell violates the
/// task at once, so L_w = 0 everywhere: a `{ false }` fault, or `==` with an empty interior),
/// naming the fault and where it is declared.
std::vector<std::string> recoveryWarnings(const runtime::CompiledSpec& spec,
                                          const runtime::RecoveryResult& result);

/// Terminal lines "  wall: violates the task at once in 34 of 1728 inside cells (L = 0 there)",
/// one per static fault, each ending in a newline ("" when the spec has none).
std::string violatedFaultLines(const runtime::CompiledSpec& spec,
                               const runtime::RecoveryResult& result);

/// {"recovery_stage": {"result_bytes", "store_bytes", "store_bytes_per_cell_fault"}}: what the
/// recovery result holds and what its stored file takes (independent of threads and runs; the
/// stage's seconds, scratch and peak memory are process facts, under results.json's "run").
nlohmann::json recoveryStageJson(const runtime::RecoveryResult& result, uint64_t store_bytes);

/// Resident bytes of a RecoveryResult's arrays.
uint64_t recoveryResultBytes(const runtime::RecoveryResult& result);

}  // namespace lc::cli
