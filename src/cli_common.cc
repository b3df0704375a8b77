#include "src/cli_common.h"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "runtime/optim/extremum.h"
#include "src/atomic_file.h"

namespace lc::cli {

int stageExitCode(const runtime::StageResult& r) {
  return r.status == runtime::StageStatus::kCancelled ? 130 : kExitSpecError;
}

lang::ExtremumAnswer solveExtremum(const lang::ExtremumRequest& request) {
  // A few seconds of work before anything else shows: say what it is, on a terminal only.
  if (::isatty(2) != 0) {
    std::cerr << "lcrun: computing " << request.param << " = " << request.text
              << " over the joint limits (" << request.where << ") ...\n";
  }
  std::vector<runtime::Interval> box;
  for (std::size_t i = 0; i < request.lo.size(); ++i) box.emplace_back(request.lo[i], request.hi[i]);
  const runtime::ExtremumResult r = runtime::findExtremum(
      request.tape, 0, request.maximise ? runtime::Sense::kMaximise : runtime::Sense::kMinimise,
      box);
  lang::ExtremumAnswer a;
  a.ok = r.ok;
  a.error = r.error;
  a.value = r.value;
  a.at = r.at;
  a.bound = r.bound;
  a.certified = r.certified;
  return a;
}

lang::CompileResult compileAndReport(const std::string& spec_path,
                                     const std::vector<std::string>& sets) {
  lang::CompileOptions options;
  for (const std::string& s : sets) options.overrides.push_back({s});
  options.extremum = solveExtremum;
  lang::CompileResult result = lang::compileSpecFile(spec_path, options);
  if (!result.diags.all().empty()) {
    std::cerr << lang::renderAll(result.diags, ::isatty(2) != 0);
  }
  return result;
}

bool parseNumberList(const std::string& text, std::vector<double>* out, std::string* error) {
  out->clear();
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = text.find(',', pos);
    std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? "" : item.substr(first, last - first + 1);
    if (item.empty()) {
      *error = "empty value in list '" + text + "'";
      return false;
    }
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0') {
      *error = "'" + item + "' is not a number (in '" + text + "')";
      return false;
    }
    if (!std::isfinite(v)) {
      *error = "'" + item + "' is not a finite number";
      return false;
    }
    out->push_back(v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return true;
}

void printError(const std::string& message) { std::cerr << "lcrun: error: " << message << "\n"; }
void printWarning(const std::string& message) {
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
      if (!stage_.empty()) std::fputs("\n", stderr);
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
    std::fprintf(stderr, "\r%-12s [%s] %5.1f%%  %.0f/s  eta %.0fs   ", stage, bar.c_str(),
                 100.0 * frac, rate, eta);
    if (done >= total) {
      std::fputs("\n", stderr);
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

bool parseByteSize(const std::string& text, uint64_t* bytes, std::string* error) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v) || v < 0) {
    *error = "'" + text + "' is not a memory size (expected e.g. 512M, 8G, 1.5GiB)";
    return false;
  }
  std::string suffix(end);
  for (char& ch : suffix) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (suffix.size() > 1 && suffix.back() == 'b') suffix.pop_back();       // "mb", "gib"
  if (suffix.size() > 1 && suffix.back() == 'i') suffix.pop_back();       // "gi"
  double scale = 1;
  if (suffix == "" || suffix == "b") {
    scale = 1;
  } else if (suffix == "k") {
    scale = 1024.0;
  } else if (suffix == "m") {
    scale = 1024.0 * 1024;
  } else if (suffix == "g") {
    scale = 1024.0 * 1024 * 1024;
  } else if (suffix == "t") {
    scale = 1024.0 * 1024 * 1024 * 1024;
  } else {
    *error = "unknown unit in memory size '" + text + "' (use K, M, G or T)";
    return false;
  }
  const double b = v * scale;
  if (b >= 1.8e19) {
    *error = "memory size '" + text + "' is too large";
    return false;
  }
  *bytes = static_cast<uint64_t>(b);
  return true;
}

uint64_t defaultMaxMemory() {
  constexpr uint64_t kCap = 8ull << 30;
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return kCap;
  const uint64_t half = static_cast<uint64_t>(pages) * static_cast<uint64_t>(page_size) / 2;
  return half < kCap ? half : kCap;
}

int hardwareThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

runtime::RunControl makeRunControl(int threads, double time_limit_s, bool quiet) {
  runtime::RunControl rc;
  rc.threads = threads > 0 ? threads : hardwareThreads();
  rc.cancel = installInterruptHandler();
  if (time_limit_s > 0) {
    rc.deadline = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(time_limit_s));
  }
  if (!quiet && ::isatty(2)) {
    auto bar = std::make_shared<ProgressBar>();
    rc.progress = [bar](const char* stage, uint64_t done, uint64_t total) {
      bar->update(stage, done, total);
    };
  }
  return rc;
}

}  // namespace lc::cli
