// Replays fuzz inputs through the fuzz entry points without libFuzzer (so it builds with gcc and
// runs as a ctest, also under the sanitizer build): every crash the fuzzers found stays fixed.
//   fuzz_replay TARGET PATH...     TARGET: parser | frontend | robot_yaml | robot_urdf
// PATH is a file or a folder (all regular files below it, in sorted order). Exit 0 when every
// input ran; a crash aborts the process (the test fails), a missing path exits 2.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_entries.h"

namespace {

using Entry = int (*)(const uint8_t*, std::size_t);

Entry entryFor(const std::string& target) {
  if (target == "parser") return lc::fuzz::parserOneInput;
  if (target == "frontend") return lc::fuzz::frontendOneInput;
  if (target == "robot_yaml") return lc::fuzz::robotYamlOneInput;
  if (target == "robot_urdf") return lc::fuzz::robotUrdfOneInput;
  return nullptr;
}

bool collect(const std::filesystem::path& p, std::vector<std::filesystem::path>* files) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(p, ec)) {
    files->push_back(p);
    return true;
  }
  if (!std::filesystem::is_directory(p, ec)) return false;
  for (const auto& e : std::filesystem::recursive_directory_iterator(p, ec)) {
    if (e.is_regular_file()) files->push_back(e.path());
  }
  return !ec;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || entryFor(argv[1]) == nullptr) {
    std::fprintf(stderr, "usage: fuzz_replay parser|frontend|robot_yaml|robot_urdf PATH...\n");
    return 2;
  }
  const Entry entry = entryFor(argv[1]);
  std::vector<std::filesystem::path> files;
  for (int i = 2; i < argc; ++i) {
    if (!collect(argv[i], &files)) {
      std::fprintf(stderr, "fuzz_replay: no such file or folder '%s'\n", argv[i]);
      return 2;
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "%s\n", f.string().c_str());
    entry(reinterpret_cast<const uint8_t*>(data.data()), data.size());
  }
  std::printf("fuzz_replay %s: %zu inputs ran clean\n", argv[1], files.size());
  return 0;
}
