#pragma once
// What the time-extended stages computed (docs/semantics.md 9): the space-time table, its
// decomposition's counts, the slice recursion's U / L / next hops and the paths. The program's
// reports and pictures read it.

#include "runtime/time/time_decompose.h"
#include "runtime/time/time_paths.h"
#include "runtime/time/time_recovery.h"
#include "runtime/time/time_table.h"

namespace lc::runtime {

struct TimeRun {
  TimeTable table;
  TimeDecomposeStats stats;
  TimeRecoveryResult rec;
  TimePathsResult paths;
};

}  // namespace lc::runtime
