#pragma once
// The recovery stage as the commands run it (lcrun recover, lcrun run): the same containment
// engine settings as the decomposition for static faults, wall-clock timing, and the stored
// recovery file written atomically.

#include <cstdint>
#include <string>

#include "runtime/cells/cell_table.h"
#include "ir/compiled_spec.h"
#include "runtime/cells/decompose.h"
#include "runtime/recovery/recovery_result.h"
#include "runtime/exec/run_control.h"

namespace lc::cli {

/// computeRecovery with static faults classified like the task (options.mode, split_depth);
/// *seconds = the stage's wall time.
runtime::StageResult runRecoveryStage(const runtime::CompiledSpec& spec,
                                      const runtime::CellTable& table,
                                      const runtime::DecomposeOptions& options,
                                      const runtime::RunControl& control,
                                      runtime::RecoveryResult* out, double* seconds);

/// Encodes the recovery file (docs/recovery_format.md) and writes it atomically to `path`;
/// *bytes = its size. False with *error on failure.
bool writeRecoveryFile(const std::string& path, const runtime::CompiledSpec& spec,
                       const runtime::Lattice& lattice, const runtime::RecoveryResult& rec,
                       uint64_t* bytes, std::string* error);

}  // namespace lc::cli
