#pragma once
// lcrun's exit status, one code per cause whatever the stage (docs/architecture.md lists them;
// `lcrun --help` prints them).

#include "runtime/exec/run_control.h"

namespace lc::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitSpecError =
    1;  ///< bad spec, YAML, data file, or a stage that failed on it
inline constexpr int kExitUsageError = 2;  ///< bad command line
inline constexpr int kExitInternal = 3;  ///< a broken invariant or an unexpected exception (a bug)
/// lcrun run: no inside cell at or near the path's start (none at all, or none within
/// snap_max); the decomposition's results were written, with why (docs/decomposition.md).
inline constexpr int kExitNothingInside = 4;
inline constexpr int kExitTimeLimit = 124;    ///< --time-limit reached (as GNU timeout)
inline constexpr int kExitInterrupted = 130;  ///< Ctrl-C or SIGTERM (128 + SIGINT)

/// The exit status for a stage that ended with `status`.
constexpr int exitCodeFor(runtime::StageStatus status) {
  switch (status) {
    case runtime::StageStatus::kOk:
      return kExitOk;
    case runtime::StageStatus::kCancelled:
      return kExitInterrupted;
    case runtime::StageStatus::kTimeLimit:
      return kExitTimeLimit;
    case runtime::StageStatus::kOutOfMemoryBudget:
      return kExitSpecError;
    case runtime::StageStatus::kError:
      return kExitSpecError;
  }
  return kExitInternal;
}

/// "Exit status: ..." for --help and docs.
inline constexpr const char* kExitStatusHelp =
    "Exit status: 0 ok, 1 error in the spec or its inputs, 2 usage error, 3 internal error, "
    "4 no inside cell at or near the start (the decomposition's results are written), "
    "124 --time-limit reached, 130 interrupted (Ctrl-C, SIGTERM).";

}  // namespace lc::cli
