// The slow path of LC_CHECK: print what broke, then the program's handler or abort().

#include "ir/check.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace lc {
namespace {

std::atomic<CheckFailureHandler> g_handler{nullptr};

/// The path as the project names it: the source root (LC_SOURCE_ROOT, absolute) or a build
/// tree's "../../" goes, "/src/tree/lang/dag.cc" becomes "lang/dag.cc".
std::string_view projectPath(std::string_view file) {
#ifdef LC_SOURCE_ROOT
  if (file.starts_with(LC_SOURCE_ROOT)) file.remove_prefix(std::string_view(LC_SOURCE_ROOT).size());
#endif
  while (file.starts_with("../") || file.starts_with("./")) file.remove_prefix(file.find('/') + 1);
  return file;
}

}  // namespace

void setCheckFailureHandler(CheckFailureHandler handler) { g_handler.store(handler); }

void checkFailed(const char* file, int line, const char* condition, std::string_view what) {
  const std::string_view path = projectPath(file);
  std::fprintf(stderr, "internal error: %.*s:%d: check '%s' failed: %.*s\n",
               static_cast<int>(path.size()), path.data(), line, condition,
               static_cast<int>(what.size()), what.data());
  std::fflush(stderr);
  if (CheckFailureHandler handler = g_handler.load()) handler();
  std::abort();
}

}  // namespace lc
