#pragma once
// The decomposition's command-line options, shared by `lcrun decompose`, `recover` and `run`
// (registered in src/cli/command_line.cc):
//   --containment fast|certified   (default: the spec's grid block, else certified)
//   --split-depth D                (default: the spec's grid block, else 4)
//   --max-memory SIZE              (default: min(physical RAM / 2, 8 GiB); the compile too)

#include <string>

#include "ir/compiled_spec.h"
#include "runtime/cells/decompose.h"

namespace lc::cli {

struct DecomposeCliOptions {
  std::string containment;  ///< "" = the spec's
  int split_depth = -1;     ///< -1 = the spec's
  std::string max_memory;   ///< "" = defaultMaxMemory()
};

/// --max-memory in bytes (defaultMaxMemory() when not given); false with *error on a bad value.
bool maxMemoryBytes(const DecomposeCliOptions& cli, uint64_t* bytes, std::string* error);

/// The stage options for this spec and command line; false with *error on a bad value.
bool makeDecomposeOptions(const runtime::CompiledSpec& spec, const DecomposeCliOptions& cli,
                          runtime::DecomposeOptions* out, std::string* error);

}  // namespace lc::cli
