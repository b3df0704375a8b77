#pragma once
// The files a run writes, one row each (name, when it is written, how): the set the output
// folder is opened for, the set the summary lists, and the writer of the whole set.

#include <cstdint>
#include <string>
#include <vector>

#include "src/pipeline/pipeline.h"

namespace lc::cli {

/// The files the run may write, known once the spec is compiled (before anything is computed):
/// what OutputFolder::open checks the folder's own files against.
std::vector<std::string> plannedFiles(const PipelineRun& run);

/// The files this run writes, in the order written (results.json and the manifest last).
std::vector<std::string> outputFiles(const PipelineRun& run);

/// What writing the outputs holds on top of what the stages keep: the recovery file built in
/// memory (exactly its size, *store_bytes), its next-hop codes (one byte per cell), the
/// cells.csv buffer, slice.svg, the trajectory files, report.html and the small reports.
uint64_t writeBytes(const PipelineRun& run, uint64_t* store_bytes);

/// Every file into the run's staging folder, then commit() swaps the whole set into place.
/// kExitOk, or the exit code after saying why (a stop while writing, the file system's error).
int writeOutputs(const PipelineArgs& args, PipelineRun* run);

}  // namespace lc::cli
