#pragma once
// What a long-running stage needs from its caller: thread count, cancellation (Ctrl-C,
// --time-limit) and progress reporting. The runtime never prints; the program renders progress.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace lc::runtime {

struct RunControl {
  int threads = 1;  ///< worker threads (>= 1); results never depend on it
  /// Set asynchronously (signal handler, timer) to ask every stage to stop soon. May be null.
  const std::atomic<bool>* cancel = nullptr;
  /// Optional wall-clock deadline (--time-limit).
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// Called from any thread, at most a few times a second per stage: (stage, done, total).
  std::function<void(const char* stage, uint64_t done, uint64_t total)> progress;

  bool stopRequested() const {
    if (cancel && cancel->load(std::memory_order_relaxed)) return true;
    return deadline && std::chrono::steady_clock::now() > *deadline;
  }
};

/// How a stage ended. Stages return this (never throw) with a message on failure.
enum class StageStatus { kOk, kCancelled, kTimeLimit, kOutOfMemoryBudget, kError };

struct StageResult {
  StageStatus status = StageStatus::kOk;
  std::string message;
  bool ok() const { return status == StageStatus::kOk; }
};

}  // namespace lc::runtime
