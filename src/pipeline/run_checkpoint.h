#pragma once
// `--checkpoint DIR` and `--resume` (docs/scaling.md): what a checkpoint of this run belongs to,
// so that a resume with another lcrun, another spec or other settings is refused by name.

#include <string>

#include "runtime/exec/checkpoint.h"
#include "src/pipeline/pipeline_args.h"

namespace lc::lang {
struct CompileResult;
}
namespace lc::runtime {
struct DecomposeOptions;
}

namespace lc::cli {

/// lcrun's version and the commit it was built from ("0.1.0 (commit 1a2b3c4)").
std::string lcrunVersion();

/// The identity of a run: lcrun's version; every file the compile read, each with its FNV-1a
/// 64 digest; the settings that change results (the --set overrides in order, the resolved
/// containment mode, split depth and utility certificate).
runtime::CheckpointIdentity checkpointIdentity(const PipelineArgs& args,
                                               const lang::CompileResult& compiled,
                                               const runtime::DecomposeOptions& options);

}  // namespace lc::cli
