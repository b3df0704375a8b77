#pragma once
// The stages after the compile, one table walked by one loop (computeStages): decompose (paper
// 4.1) -> recovery (4.2-4.3) -> paths (4.4-5), each behind its memory guard, its stop hook and
// its clock; a time-extended spec's rows run runtime/time/ instead (docs/semantics.md 9).

#include <cstdint>
#include <string>

#include "runtime/exec/run_control.h"
#include "src/pipeline/pipeline.h"

namespace lc::cli {

/// Test hook (tests/src/e2e/stop_e2e_test.cc): LCRUN_TEST_STOP_AT=<stage> makes the time limit
/// expire as that stage starts, so each stage's stop path can be run deterministically. The
/// stages: compile, decompose, recovery, paths, write.
void applyStopHook(const char* stage, runtime::RunControl* control);

/// The memory guard of the stages after the decomposition (which checks its own, eq. in
/// runtime/cells/decompose.h): `need` more bytes for `stage` while the earlier stages keep
/// `held`, against --max-memory. docs/benchmarks.md says what each estimate counts.
runtime::StageResult checkMemory(const PipelineRun& run, const std::string& stage, uint64_t held,
                                 uint64_t need, const std::string& breakdown);

/// After the last shared stage (the recovery's faults, or the decomposition when a command
/// stops before recovery or the spec is time-extended): the other ranks stop there (the root
/// goes on alone, src/pipeline/job.h) and the root's later passes use its checkpoint only.
/// Returns whether this process goes on.
bool leaveSharedPasses(PipelineRun* run);

}  // namespace lc::cli
