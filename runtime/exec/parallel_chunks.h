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

#include "runtime/exec/chunk_exchange.h"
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

/// runChunks shared through control.exchange (runtime/exec/chunk_exchange.h): other processes
/// and a checkpoint. Without an exchange it is runChunks above. With one, the chunks come from
/// the exchange; `encode(c, begin, end)` turns a finished chunk's results (its cells and its
/// tallies, which the pass keeps per chunk, never per thread) into ChunkBytes, and
/// `decode(c, begin, end, bytes)` writes them back (false: malformed bytes). After the pass this
/// process decodes every chunk it did not compute, so its state is as if it had computed them
/// all. Returns kOk, the stop of `what` (RunControl::stopResult), or why the exchange failed.
template <typename MakeWorker, typename Encode, typename Decode>
StageResult runSharedChunks(PassShape shape, const RunControl& control, const char* what,
                            MakeWorker make_worker, Encode encode, Decode decode) {
  ChunkExchange* exchange = control.exchange;
  if (!exchange) {
    if (runChunks(shape.items, shape.chunk, control, shape.name.c_str(), make_worker)) return {};
    return control.stopResult(what);
  }
  ProgressCounter progress(control, shape.name.c_str(), shape.items);
  if (control.progress) control.progress(shape.name.c_str(), 0, shape.items);
  const ChunkDecoder decode_chunk = [&](uint64_t c, const ChunkBytes& bytes) -> bool {
    return decode(c, shape.begin(c), shape.end(c), bytes);
  };
  if (StageResult r = exchange->beginPass(shape, control, &progress, decode_chunk); !r.ok()) {
    return r;
  }
  const bool encodes = exchange->encodes(shape);
  std::atomic<int> next_thread{0};
  const int threads = std::max(control.threads, 1);
  bool local_ok = true;
  try {
    // One item per thread: each claims chunks from the exchange until none is left.
    RunControl unstoppable = control;  // the exchange's claim() is where a stop is seen
    unstoppable.cancel = nullptr;
    unstoppable.deadline.reset();
    local_ok = forEachIndexParallel(
        static_cast<uint64_t>(threads), unstoppable,
        [&] { return make_worker(next_thread.fetch_add(1)); },
        [&](auto& worker, uint64_t) -> bool {
          uint64_t c = 0;
          while (exchange->claim(&c)) {
            const uint64_t begin = shape.begin(c), end = shape.end(c);
            if (!worker(begin, end)) return false;
            exchange->deliver(c, encodes ? encode(c, begin, end) : ChunkBytes());
            progress.add(end - begin);
          }
          return true;
        });
  } catch (...) {
    EncodedChunks ignored;
    exchange->endPass(false, &ignored);  // the other processes are told this one stopped
    throw;
  }
  EncodedChunks to_decode;
  StageResult r = exchange->endPass(local_ok, &to_decode);
  if (r.status == StageStatus::kCancelled || r.status == StageStatus::kTimeLimit) {
    return RunControl::stopResult(r.status, what);  // the root's stop, in this pass's words
  }
  if (!r.ok()) return r;
  for (const auto& [c, bytes] : to_decode) {
    if (!decode_chunk(c, bytes)) {
      return {StageStatus::kError,
              shape.name + ": chunk " + std::to_string(c) +
                  " read from the checkpoint (or received from another process) is damaged: its "
                  "bytes do not decode, or its tally does not match its cells' verdicts"};
    }
  }
  progress.finish();
  return {};
}

}  // namespace lc::runtime
