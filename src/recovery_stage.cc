#include "src/recovery_stage.h"

#include <chrono>

#include "runtime/recovery/recovery.h"
#include "runtime/recovery/recovery_store.h"
#include "src/atomic_file.h"

namespace lc::cli {

runtime::StageResult runRecoveryStage(const runtime::CompiledSpec& spec,
                                      const runtime::CellTable& table,
                                      const runtime::DecomposeOptions& options,
                                      const runtime::RunControl& control,
                                      runtime::RecoveryResult* out, double* seconds) {
  runtime::RecoveryOptions rec_options;
  rec_options.containment.mode = options.mode;  // SEMANTICS.md 4: the same engine as the task
  rec_options.containment.split_depth = options.split_depth;
  const auto t0 = std::chrono::steady_clock::now();
  const runtime::StageResult r = runtime::computeRecovery(spec, table, rec_options, control, out);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

bool writeRecoveryFile(const std::string& path, const runtime::CompiledSpec& spec,
                       const runtime::Lattice& lattice, const runtime::RecoveryResult& rec,
                       uint64_t* bytes, std::string* error) {
  const std::string data = runtime::encodeRecoveryStore(spec, lattice, rec);
  *bytes = data.size();
  return writeFileAtomic(path, data, error);
}

}  // namespace lc::cli
