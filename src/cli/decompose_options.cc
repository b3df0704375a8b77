#include "src/cli/decompose_options.h"

#include "src/cli/cli_values.h"

namespace lc::cli {

bool decomposeRequest(const DecomposeCliOptions& cli, DecomposeRequest* out, std::string* error) {
  DecomposeRequest r;
  if (cli.containment == "fast") r.containment = runtime::ContainmentMode::kFast;
  if (cli.containment == "certified") r.containment = runtime::ContainmentMode::kCertified;
  if (cli.split_depth >= 0) r.split_depth = cli.split_depth;
  if (!cli.max_memory.empty() && !parseByteSize(cli.max_memory, &r.max_memory_bytes, error)) {
    *error = "--max-memory: " + *error;
    return false;
  }
  if (!cli.max_memory.empty() && r.max_memory_bytes == 0) {
    *error = "--max-memory: '" + cli.max_memory +
             "' is no memory budget: give a size of at least 1 byte (e.g. 512M, 8G)";
    return false;
  }
  *out = r;
  return true;
}

std::vector<std::string> sliceJointWords(const std::string& text) {
  std::vector<std::string> words;
  if (text.empty()) return words;
  std::string word;
  for (char c : text + ",") {
    if (c == ',') {
      words.push_back(word);
      word.clear();
    } else if (c != ' ') {
      word += c;
    }
  }
  return words;
}

}  // namespace lc::cli
