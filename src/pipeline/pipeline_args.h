#pragma once
// What the command line gives a decomposing command (lcrun decompose, recover, run): filled in by
// src/cli/command_line.cc, read by the pipeline (src/pipeline/pipeline.h).

#include <string>
#include <vector>

#include "src/cli/decompose_options.h"

namespace lc::cli {

/// The options every decomposing command shares.
struct PipelineArgs {
  std::string spec;
  std::vector<std::string> sets;
  int threads = 0;
  double time_limit = 0;
  bool quiet = false;
  bool progress = false;  ///< --progress: the bar even when stderr is not a terminal
  std::string out;
  DecomposeCliOptions decomp;
  bool export_cells = false;  ///< lcrun run: also cells.csv (decompose / recover always write it)
  double trajectory_rate = 0;  ///< lcrun run --trajectory-rate HZ; 0 = the spec's or the default
  std::string slice_joints;    ///< lcrun run --slice-joints J1,J2; "" = chosen by L_w (slice.svg)
  std::string checkpoint;      ///< --checkpoint DIR: keep finished work there (docs/scaling.md)
  bool resume = false;         ///< --resume: continue the checkpoint in DIR
};

}  // namespace lc::cli
