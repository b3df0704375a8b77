#pragma once
// The one pipeline every decomposing command runs, up to its stage:
//
//   compile (lang/) -> decompose (paper 4.1) -> recovery (4.2-4.3) -> paths (4.4-5) -> write
//
// `lcrun decompose` stops after kDecompose, `lcrun recover` after kRecovery, `lcrun run` runs
// everything. The stages are one table (src/pipeline/stages.h), the output files another
// (src/pipeline/output_files.h); results.json is built in src/pipeline/results.h. One owner of
// the timings and one failure path (message, temporaries removed, the exit code of
// src/pipeline/exit_codes.h).

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lang/compiler.h"
#include "runtime/cells/cell_table.h"
#include "runtime/cells/decompose.h"
#include "runtime/exec/checkpoint.h"
#include "runtime/exec/chunk_exchange.h"
#include "runtime/exec/run_control.h"
#include "runtime/paths/ft_paths.h"
#include "runtime/recovery/recovery.h"
#include "runtime/recovery/recovery_result.h"
#include "src/io/output_folder.h"
#include "src/pipeline/pipeline_args.h"
#include "src/report/report_time.h"
#include "src/report/trajectory_report.h"

namespace lc::cli {

/// The stages in pipeline order; a command runs every stage up to and including its last.
enum class Stage { kCompile, kDecompose, kRecovery, kPaths };

/// Wall-clock seconds per stage, in the order they ran.
class StageTimings {
 public:
  /// Records (or replaces) a stage's figure.
  void set(const std::string& stage, double seconds);
  double get(const std::string& stage) const;
  nlohmann::json json() const;
  const std::vector<std::pair<std::string, double>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, double>> entries_;
};

/// Everything the stages computed (what `last` reached), for the writers and the summaries.
struct PipelineRun {
  Stage last = Stage::kCompile;
  /// Shared: the Python module's Spec and every Run made from it hold the same compile.
  std::shared_ptr<const lang::CompileResult> compiled;
  runtime::DecomposeOptions options;
  runtime::RunControl control;
  runtime::CellTable table;
  runtime::DecomposeStats stats;
  runtime::RecoveryResult recovery;
  /// What the recovery stage was estimated to keep (its memory guard; the later guards count it).
  runtime::RecoveryEstimate recovery_estimate;
  runtime::PathsResult paths;
  /// The FT path as a timed joint trajectory (docs/trajectories.md): written when has_trajectory,
  /// else trajectory_reason says why not (a time-free run that reached the paths stage).
  runtime::Trajectory trajectory;
  TrajectorySettings trajectory_settings;
  bool has_trajectory = false;
  std::string trajectory_reason;
  /// --slice-joints, resolved (0-based task joints); unset: slice.svg picks them (sliceAxes).
  std::optional<std::pair<int, int>> slice_joints;
  TimeRun time;  ///< a time-extended spec's stages (docs/semantics.md 9); the four above unused
  std::string out_dir;  ///< args.out, else the spec's output { directory }, else out/<spec name>
  bool export_cells = false;  ///< lcrun run: --export-cells or the spec's output { export_cells }
  bool write_report = true;   ///< report.html: not with --no-report or output { report = false }
  OutputFolder folder;        ///< the output set being written (docs/outputs.md)
  StageTimings timings;
  /// What the stages warned about, in order (lcrun prints them; the Python module keeps them).
  std::vector<std::string> warnings;
  /// What the computed stages keep in memory (the write phase's memory guard counts it).
  uint64_t held_bytes = 0;
  /// --checkpoint (the root only) and the exchange the shared passes go through
  /// (src/pipeline/job.h): the job's while the other ranks take part, then the root's own (null
  /// without a checkpoint). control.exchange points at it.
  std::unique_ptr<runtime::Checkpoint> checkpoint;
  std::unique_ptr<runtime::ChunkExchange> exchange;
  /// A time-free `lcrun run` whose start has no inside cell (none at all, or none within the
  /// path's snap_max): why. The stages stop after the decomposition, whose results are written
  /// with the deciding literals, and lcrun exits with kExitNothingInside. Empty otherwise.
  std::string nothing_inside;
  const runtime::CompiledSpec& spec() const { return compiled->spec; }
  /// Whether stage s was (or, before the stages, will be) computed.
  bool reached(Stage s) const {
    const Stage done = nothing_inside.empty() ? last : Stage::kDecompose;
    return static_cast<int>(done) >= static_cast<int>(s);
  }
};

/// Runs the stages up to `last` and writes their outputs into the output folder. Returns
/// kExitOk, or the exit code after printing what went wrong (diagnostics, a bad option, a failed
/// or stopped stage, a file that could not be written).
int runPipeline(const PipelineArgs& args, Stage last, PipelineRun* run);

/// The stages after the compile, up to run->last (a time-extended spec: all of runtime/time/),
/// on run->compiled with run->options and run->control, each behind its memory guard; the FT
/// trajectory too. Writes nothing and prints nothing: warnings go to run->warnings. The first
/// failed (or stopped) stage's result, else ok. runPipeline and the Python module
/// (python/run_api.cc) both run it.
runtime::StageResult computeStages(const PipelineArgs& args, PipelineRun* run);

/// The one failure path: temporaries removed, the message ("; nothing was written" after a
/// stop; with a checkpoint, what it keeps and that --resume goes on), the exit code of the
/// cause.
int failStage(const runtime::StageResult& r, runtime::Checkpoint* checkpoint = nullptr);

}  // namespace lc::cli
