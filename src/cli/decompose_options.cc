#include "src/cli/decompose_options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "src/cli/cli_values.h"

namespace lc::cli {

bool maxMemoryBytes(const DecomposeCliOptions& cli, uint64_t* bytes, std::string* error) {
  *bytes = defaultMaxMemory();
  if (!cli.max_memory.empty() && !parseByteSize(cli.max_memory, bytes, error)) {
    *error = "--max-memory: " + *error;
    return false;
  }
  return true;
}

bool makeDecomposeOptions(const runtime::CompiledSpec& spec, const DecomposeCliOptions& cli,
                          runtime::DecomposeOptions* out, std::string* error) {
  runtime::DecomposeOptions o;
  o.containment.mode = spec.grid.containment;
  if (cli.containment == "fast") o.containment.mode = runtime::ContainmentMode::kFast;
  if (cli.containment == "certified") o.containment.mode = runtime::ContainmentMode::kCertified;
  o.containment.split_depth = cli.split_depth >= 0 ? cli.split_depth : spec.grid.split_depth;
  if (!maxMemoryBytes(cli, &o.max_memory_bytes, error)) return false;
  // The util certificate costs interval evaluations; only certified runs pay for it.
  o.certify_util = o.containment.mode == runtime::ContainmentMode::kCertified;
  *out = o;
  return true;
}

}  // namespace lc::cli
