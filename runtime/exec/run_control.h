#pragma once
// What a long-running stage needs from its caller: thread count, cancellation (Ctrl-C,
// SIGTERM, --time-limit) and progress reporting. The runtime never prints; the program renders
// progress. Every stage that stops on request says so through RunControl::stopResult, so the
// status (and the program's exit code, src/pipeline/exit_codes.h) depends on the cause, not the
// stage.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace lc::runtime {

class ChunkExchange;

/// How a stage ended. Stages return this (never throw) with a message on failure.
enum class StageStatus { kOk, kCancelled, kTimeLimit, kOutOfMemoryBudget, kError };

struct StageResult {
  StageStatus status = StageStatus::kOk;
  std::string message;
  bool ok() const { return status == StageStatus::kOk; }
};

struct RunControl {
  int threads = 1;  ///< worker threads (>= 1); results never depend on it
  /// Set asynchronously (signal handler, timer) to ask every stage to stop soon. May be null.
  const std::atomic<bool>* cancel = nullptr;
  /// Optional wall-clock deadline (--time-limit).
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// Called from any thread, at most a few times a second per stage: (stage, done, total).
  std::function<void(const char* stage, uint64_t done, uint64_t total)> progress;
  /// Where chunked passes share their chunks (other processes, a checkpoint:
  /// runtime/exec/chunk_exchange.h); null: this process's threads do every chunk. Not owned.
  ChunkExchange* exchange = nullptr;
  /// Bytes that a stage's structures which grow as it runs, beyond what its estimate could
  /// bound beforehand (the path search's label store: runtime/paths/sorted_min.h), may still
  /// take; past it the stage stops with kOutOfMemoryBudget. The pipeline sets it from
  /// --max-memory less what is held and what the stage's fixed arrays take.
  uint64_t memory_left = UINT64_MAX;

  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
  bool pastDeadline() const { return deadline && std::chrono::steady_clock::now() > *deadline; }
  bool stopRequested() const { return cancelled() || pastDeadline(); }

  /// The result of a stage that stopped because this control asked it to: kCancelled
  /// ("<stage> interrupted") or kTimeLimit ("time limit reached during <stage>"). The one way
  /// every stage reports a stop.
  StageResult stopResult(std::string_view stage) const {
    return stopResult(cancelled() ? StageStatus::kCancelled : StageStatus::kTimeLimit, stage);
  }
  /// The same for a stop of the given kind (kCancelled or kTimeLimit) seen elsewhere (the MPI
  /// root's stop, as a worker rank learns it).
  static StageResult stopResult(StageStatus kind, std::string_view stage) {
    if (kind == StageStatus::kCancelled) {
      return {StageStatus::kCancelled, std::string(stage) + " interrupted"};
    }
    return {StageStatus::kTimeLimit, "time limit reached during " + std::string(stage)};
  }
};

}  // namespace lc::runtime
