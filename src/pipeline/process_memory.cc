#include "src/pipeline/process_memory.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>

namespace lc::cli {

uint64_t peakRssBytes() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<uint64_t>(usage.ru_maxrss) * 1024;  // Linux: kilobytes
}

uint64_t anonymousResidentBytes() {
  // statm: size resident shared ... (pages); resident - shared is the anonymous part (heap,
  // stacks): the program's code being paged in is file-backed and not counted.
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long long size_pages = 0, resident_pages = 0, shared_pages = 0;
  const int n = std::fscanf(f, "%llu %llu %llu", &size_pages, &resident_pages, &shared_pages);
  std::fclose(f);
  if (n != 3 || shared_pages > resident_pages) return 0;
  return static_cast<uint64_t>(resident_pages - shared_pages) *
         static_cast<uint64_t>(::sysconf(_SC_PAGESIZE));
}

uint64_t defaultMaxMemory() {
  constexpr uint64_t kCap = 8ull << 30;
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return kCap;
  const uint64_t half = static_cast<uint64_t>(pages) * static_cast<uint64_t>(page_size) / 2;
  return half < kCap ? half : kCap;
}

}  // namespace lc::cli
