#pragma once
// The decomposition's command-line options, shared by `lcrun decompose`, `recover` and `run`
// (registered in src/cli/command_line.cc) and the Python module's keywords, as text:
//   --containment fast|certified   (default: the spec's grid block, else certified)
//   --split-depth D                (default: the spec's grid block, else 4)
//   --max-memory SIZE              (default: min(physical RAM / 2, 8 GiB); the compile too)
// decomposeRequest turns them into the pipeline's typed request.

#include <string>

#include "src/pipeline/pipeline_args.h"

namespace lc::cli {

struct DecomposeCliOptions {
  std::string containment;  ///< "" = the spec's
  int split_depth = -1;     ///< -1 = the spec's
  std::string max_memory;   ///< "" = defaultMaxMemory()
};

/// The typed request; false with *error ("--max-memory: ...") on a bad value.
bool decomposeRequest(const DecomposeCliOptions& cli, DecomposeRequest* out, std::string* error);

/// "J1,J2" -> its words, spaces dropped ("1, elbow" -> {"1", "elbow"}); the pipeline resolves
/// them against the spec's joints.
std::vector<std::string> sliceJointWords(const std::string& text);

}  // namespace lc::cli
