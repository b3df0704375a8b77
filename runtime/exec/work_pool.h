#pragma once
// A minimal parallel loop for independent work items (slices, chunks of cells) and a throttled
// progress counter. Items are handed out dynamically, so which thread runs an item varies; the
// callers make every item's result independent of that (disjoint outputs), which keeps results
// identical for any RunControl::threads.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "runtime/exec/run_control.h"

namespace lc::runtime {

/// Runs body(state, i) for i in [0, count) on min(control.threads, count) threads; each thread
/// first builds its own state with make_state() (buffers, an engine). Stops handing out items
/// when control.stopRequested(); returns false then. A body that itself checks for a stop
/// within a long item returns bool: false means it stopped part-way (the loop then ends and
/// returns false); a void body always finishes its item. An exception thrown by a body is
/// rethrown here after all threads have stopped.
template <class MakeState, class Body>
bool forEachIndexParallel(uint64_t count, const RunControl& control, MakeState make_state,
                          Body body) {
  std::atomic<uint64_t> next{0};
  std::atomic<bool> stopped{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    try {
      auto state = make_state();
      for (;;) {
        if (stopped.load(std::memory_order_relaxed)) return;
        const uint64_t i = next.fetch_add(1, std::memory_order_relaxed);
        if (i >= count) return;
        if (control.stopRequested()) {
          stopped = true;
          return;
        }
        if constexpr (std::is_same_v<decltype(body(state, i)), bool>) {
          if (!body(state, i)) {
            stopped = true;
            return;
          }
        } else {
          body(state, i);
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stopped = true;
    }
  };
  const uint64_t n_threads = std::clamp<uint64_t>(
      static_cast<uint64_t>(std::max(control.threads, 1)), 1, std::max<uint64_t>(count, 1));
  std::vector<std::thread> pool;
  for (uint64_t t = 1; t < n_threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return !stopped.load();
}

/// Counts finished work and calls RunControl::progress at most every 200 ms (from whichever
/// thread crosses the interval), plus once at finish(). Thread-safe.
class ProgressCounter {
 public:
  ProgressCounter(const RunControl& control, const char* stage, uint64_t total)
      : control_(control), stage_(stage), total_(total) {}

  void add(uint64_t n) {
    const uint64_t done = done_.fetch_add(n) + n;
    if (!control_.progress) return;
    const int64_t now = nowMs();
    int64_t last = last_ms_.load();
    if (now - last < 200 || !last_ms_.compare_exchange_strong(last, now)) return;
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (lock.owns_lock()) control_.progress(stage_, done, total_);
  }
  void finish() {
    if (control_.progress) control_.progress(stage_, total_, total_);
  }

 private:
  static int64_t nowMs() {
    return std::chrono::duration_cast<std::chrono::milliseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  const RunControl& control_;
  const char* stage_;
  uint64_t total_;
  std::atomic<uint64_t> done_{0};
  std::atomic<int64_t> last_ms_{0};
  std::mutex mutex_;
};

}  // namespace lc::runtime
