#pragma once
// What the command line gives a decomposing command (lcrun decompose, recover, run), typed:
// src/cli/ reads the text and fills this in; the pipeline (src/pipeline/pipeline.h) never parses
// command-line text.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "runtime/cells/decompose.h"
#include "src/pipeline/process_memory.h"

namespace lc::cli {

/// The decomposition's options as given; what is unset comes from the spec's grid block.
struct DecomposeRequest {
  std::optional<runtime::ContainmentMode> containment;  ///< unset: the spec's
  std::optional<int> split_depth;                       ///< unset: the spec's
  uint64_t max_memory_bytes = defaultMaxMemory();       ///< the run's budget (the compile too)
};

/// The options every decomposing command shares.
struct PipelineArgs {
  std::string spec;
  std::vector<std::string> sets;
  std::string robot_root;  ///< --robot-root DIR: the robot path must resolve inside DIR
  int threads = 0;
  double time_limit = 0;
  bool quiet = false;
  bool progress = false;  ///< --progress: the bar even when stderr is not a terminal
  std::string out;
  DecomposeRequest decomp;
  bool export_cells = false;   ///< lcrun run: also cells.csv (decompose / recover always write it)
  bool no_report = false;      ///< lcrun run --no-report: no report.html
  double trajectory_rate = 0;  ///< lcrun run --trajectory-rate HZ; 0 = the spec's or the default
  /// lcrun run --slice-joints J1,J2, one word per joint (a robot joint number or a joint name);
  /// empty: slice.svg picks them by L_w.
  std::vector<std::string> slice_joints;
  std::string checkpoint;  ///< --checkpoint DIR: keep finished work there (docs/scaling.md)
  bool resume = false;     ///< --resume: continue the checkpoint in DIR
};

/// The decomposition stage's options for this spec and request.
runtime::DecomposeOptions decomposeOptions(const runtime::CompiledSpec& spec,
                                           const DecomposeRequest& request);

}  // namespace lc::cli
