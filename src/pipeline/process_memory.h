#pragma once
// What this process holds in memory, as the operating system counts it (Linux): for the
// results' "run" facts and for the compile's --max-memory guard and the default budget.

#include <cstdint>

namespace lc::cli {

/// The most resident memory the process has had so far (getrusage), in bytes.
uint64_t peakRssBytes();

/// The anonymous resident memory now (heap and stacks; /proc/self/statm resident - shared), in
/// bytes; 0 if it cannot be read.
uint64_t anonymousResidentBytes();

/// The default memory budget (--max-memory): min(physical RAM / 2, 8 GiB).
uint64_t defaultMaxMemory();

}  // namespace lc::cli
