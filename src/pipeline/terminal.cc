#include "src/pipeline/terminal.h"

#include <fmt/core.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "src/pipeline/job.h"

namespace lc::cli {

namespace {
/// A progress bar line is on stderr without its newline yet (a stop mid-stage): the next
/// message starts on a line of its own.
std::atomic<bool> g_bar_line_open{false};
void endBarLine() {
  if (g_bar_line_open.exchange(false)) std::fputs("\n", stderr);
}
}  // namespace

void printError(const std::string& message) {
  endBarLine();
  std::cerr << "lcrun: error: " << message << "\n";
}
void printWarning(const std::string& message) {
  endBarLine();
  std::cerr << "lcrun: warning: " << message << "\n";
}

namespace {
std::atomic<bool> g_interrupted{false};

extern "C" void onInterrupt(int sig) {
  if (g_interrupted.exchange(true)) {
    // Second signal: leave now. Temporaries are best-effort here (not async-signal-safe
    // bookkeeping), the first signal's clean path is the normal one.
    std::_Exit(128 + sig);
  }
}

class ProgressBar {
 public:
  void update(const char* stage, uint64_t done, uint64_t total) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (stage_ != stage) {
      if (!stage_.empty() && g_bar_line_open.exchange(false)) std::fputs("\n", stderr);
      stage_ = stage;
      start_ = now;
      last_ = {};
    }
    if (done < total && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double frac = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    fmt::print(stderr, "\r{:<12} [{}] {:5.1f}%  {:.0f}/s  eta {:.0f}s   ", stage, bar, 100.0 * frac,
               rate, eta);
    g_bar_line_open = true;
    if (done >= total) {
      std::fputs("\n", stderr);
      g_bar_line_open = false;
      stage_.clear();
    }
    std::fflush(stderr);
  }

 private:
  std::mutex mutex_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_{}, last_{};
};
}  // namespace

const std::atomic<bool>* installInterruptHandler() {
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
  return &g_interrupted;
}

int hardwareThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

void applyTimeLimit(runtime::RunControl* rc, double time_limit_s) {
  // Beyond ten years is "no limit": converting 1e10 s to the clock's nanoseconds overflowed
  // into the past and stopped the run at once.
  constexpr double kNoLimitBeyond = 10 * 365.25 * 24 * 3600;
  if (time_limit_s > 0 && time_limit_s < kNoLimitBeyond) {
    rc->deadline = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(time_limit_s));
  }
}

runtime::RunControl makeRunControl(int threads, double time_limit_s, bool quiet,
                                   bool force_progress) {
  runtime::RunControl rc;
  rc.threads = threads > 0 ? threads : currentJob().defaultThreads();
  rc.cancel = installInterruptHandler();
  applyTimeLimit(&rc, time_limit_s);
  if (!quiet && (force_progress || ::isatty(2))) {
    auto bar = std::make_shared<ProgressBar>();
    rc.progress = [bar](const char* stage, uint64_t done, uint64_t total) {
      bar->update(stage, done, total);
    };
  }
  return rc;
}

}  // namespace lc::cli
