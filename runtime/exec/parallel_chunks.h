#pragma once
// A fixed partition of [0, n) into chunks handed to worker threads (forEachIndexParallel of
// runtime/work_pool.h, with its progress counter). Which thread runs a chunk is unspecified,
// so per-item work must not depend on it (determinism for any --threads). Checks
// RunControl::stopRequested() between chunks; a worker checks it within its chunk (per cell,
// and inside a slow cell's own loops) so that a stop acts within about a second whatever the
// chunk size.

#include <algorithm>
#include <atomic>
#include <cstdint>

#include "runtime/exec/run_control.h"
#include "runtime/exec/work_pool.h"

namespace lc::runtime {

/// Calls make_worker(thread_index) once per thread (indices 0 .. threads-1, each once) to get
/// a callable `bool worker(begin, end)` and runs it on the chunks; the worker returns false if
/// it stopped part-way through its chunk because control.stopRequested(). Returns false if
/// stopped early by `control` (some items not done). Progress is reported as (stage, items
/// done, n).
template <typename MakeWorker>
bool runChunks(uint64_t n, uint64_t chunk, const RunControl& control, const char* stage,
               MakeWorker make_worker) {
  const uint64_t chunks = (n + chunk - 1) / chunk;
  ProgressCounter progress(control, stage, n);
  if (control.progress) control.progress(stage, 0, n);
  std::atomic<int> next_thread{0};
  const bool ok = forEachIndexParallel(
      chunks, control, [&] { return make_worker(next_thread.fetch_add(1)); },
      [&](auto& worker, uint64_t c) -> bool {
        const uint64_t begin = c * chunk, end = std::min(n, begin + chunk);
        if (!worker(begin, end)) return false;
        progress.add(end - begin);
        return true;
      });
  if (ok) progress.finish();
  return ok;
}

}  // namespace lc::runtime
