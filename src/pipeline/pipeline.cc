#include "src/pipeline/pipeline.h"

#include <fmt/core.h>

#include <chrono>
#include <filesystem>

#include "ir/text.h"
#include "src/pipeline/compile_spec.h"
#include "src/pipeline/exit_codes.h"
#include "src/pipeline/job.h"
#include "src/pipeline/output_files.h"
#include "src/pipeline/run_checkpoint.h"
#include "src/pipeline/slice_joints.h"
#include "src/pipeline/stages.h"
#include "src/pipeline/terminal.h"

namespace lc::cli {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// --checkpoint DIR [--resume]: opens the checkpoint (the root only); kExitOk or the exit code
/// after saying why it was refused.
int openCheckpoint(const PipelineArgs& args, PipelineRun* run) {
  if (args.checkpoint.empty()) {
    if (!args.resume) return kExitOk;
    printError("--resume needs --checkpoint DIR (the folder of the run to continue)");
    return kExitUsageError;
  }
  const runtime::CheckpointIdentity id = checkpointIdentity(args, *run->compiled, run->options);
  if (const runtime::StageResult r =
          runtime::Checkpoint::open(args.checkpoint, id, args.resume, &run->checkpoint);
      !r.ok()) {
    printError(r.message);
    return args.resume ? kExitUsageError : kExitSpecError;
  }
  return kExitOk;
}

/// Everything before the first stage: the compile, the options, the checkpoint and (on the
/// root) the output folder. kExitOk when the run can start, else the exit code after saying why.
int prepareRun(const PipelineArgs& args, Stage last, Clock::time_point t0, PipelineRun* run) {
  Job& job = currentJob();
  run->last = last;
  run->control =
      makeRunControl(args.threads, args.time_limit, args.quiet || !job.isRoot(), args.progress);
  if (job.isRoot()) {
    if (const std::string w = job.threadsWarning(run->control.threads); !w.empty()) printWarning(w);
  } else {
    // The root's --time-limit decides for the job (it stops handing out chunks); a rank's own
    // clock, started a little later, would stop it on its own and turn the job's time limit
    // into "rank N stopped".
    run->control.deadline.reset();
  }
  runtime::RunControl& control = run->control;

  // The memory budget covers the compile as well (src/pipeline/compile_spec.h).
  std::string error;
  applyStopHook("compile", &control);
  run->compiled = std::make_shared<const lang::CompileResult>(compileAndReport(
      args.spec, args.sets, &control, args.decomp.max_memory_bytes, args.robot_root));
  if (!run->compiled->ok()) {
    if (control.stopRequested()) return failStage(control.stopResult("the compile"));
    return kExitSpecError;
  }
  if (control.stopRequested()) return failStage(control.stopResult("the compile"));
  run->timings.set("compile", since(t0));
  const runtime::CompiledSpec& spec = run->spec();
  run->options = decomposeOptions(spec, args.decomp);
  // Recovery runs on every rank of an MPI job (time-free specs): they all need the table.
  run->options.table_to_every_rank = !spec.time.extended && last >= Stage::kRecovery;
  if (!args.slice_joints.empty()) {
    if (spec.time.extended || spec.paths.empty()) {
      printError("--slice-joints: " + spec.source_path + " writes no slice.svg (" +
                 (spec.time.extended ? "it is time-extended: time.svg is drawn instead"
                                     : "it has no path block") +
                 ")");
      return kExitUsageError;
    }
    std::pair<int, int> axes;
    if (!resolveSliceJoints(spec, args.slice_joints, &axes, &error)) {
      printError(error);
      return kExitUsageError;
    }
    run->slice_joints = axes;
  }
  if (spec.time.extended && last != Stage::kPaths) {  // docs/semantics.md 9
    printError(spec.source_path + " is time-extended (" + spec.time.reason +
               "); this command runs time-free specs only: `lcrun run` runs the whole "
               "time-extended pipeline (docs/time.md)");
    return kExitUsageError;
  }

  // The output folder is taken (locked, checked, staged) before anything is computed, so a
  // second writer or a folder in the way is refused at once; nothing appears in it unless the
  // run gets to the end (docs/outputs.md).
  run->out_dir = !args.out.empty()                ? args.out
                 : !spec.output.directory.empty() ? spec.output.directory
                                                  : "out/" + folderNameFor(spec.name);
  run->export_cells = args.export_cells || spec.output.export_cells;
  run->write_report = !args.no_report && spec.output.report;
  // cells.csv's deciding_literal column (decompose and recover always write cells.csv).
  run->options.keep_deciding = !spec.time.extended && (last != Stage::kPaths || run->export_cells);
  if (!job.isRoot()) return kExitOk;  // the root checkpoints and writes (src/pipeline/job.h)
  if (const int rc = openCheckpoint(args, run); rc != kExitOk) return rc;
  const bool from_spec = args.out.empty() && !spec.output.directory.empty();
  if (!run->folder.open(run->out_dir, plannedFiles(*run), &error,
                        from_spec ? spec.output.where : "")) {
    return failStage({runtime::StageStatus::kError, error});
  }
  return kExitOk;
}

}  // namespace

int failStage(const runtime::StageResult& r, runtime::Checkpoint* checkpoint) {
  removeTemporaries();
  const bool stopped =
      r.status == runtime::StageStatus::kCancelled || r.status == runtime::StageStatus::kTimeLimit;
  if (!stopped) {
    printError(r.message);
  } else if (checkpoint == nullptr || checkpoint->chunks() == 0) {
    printError(r.message + "; nothing was written");
  } else {
    const uint64_t kept = checkpoint->keptChunks(), all = checkpoint->chunks();
    printError(r.message + "; no output was written, but the checkpoint '" + checkpoint->dir() +
               "' keeps " + std::to_string(kept) + " of " + std::to_string(all) + " chunks (" +
               fmt::format("{:.0f}", 100.0 * kept / all) +
               "% of the passes begun): the same command with --resume goes on from there");
  }
  return exitCodeFor(r.status);
}

void StageTimings::set(const std::string& stage, double seconds) {
  for (auto& [name, value] : entries_) {
    if (name == stage) {
      value = seconds;
      return;
    }
  }
  entries_.emplace_back(stage, seconds);
}

double StageTimings::get(const std::string& stage) const {
  for (const auto& [name, seconds] : entries_) {
    if (name == stage) return seconds;
  }
  return 0;
}

nlohmann::json StageTimings::json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, seconds] : entries_) j[name] = seconds;
  return j;
}

int runPipeline(const PipelineArgs& args, Stage last, PipelineRun* run) {
  const auto t0 = Clock::now();
  Job& job = currentJob();
  if (const int rc = job.agreeToStart(prepareRun(args, last, t0, run)); rc != kExitOk) return rc;
  run->exchange = job.makeExchange(run->checkpoint.get());
  run->control.exchange = run->exchange.get();
  const runtime::StageResult stages = computeStages(args, run);
  if (!job.isRoot()) return stages.ok() ? kExitOk : exitCodeFor(stages.status);  // silent
  for (const std::string& w : run->warnings) printWarning(w);
  if (!stages.ok()) return failStage(stages, run->checkpoint.get());
  run->timings.set("total", since(t0));  // results.json gets the figure up to writing
  if (!run->spec().time.extended) {
    uint64_t store_bytes = 0;
    const uint64_t write_bytes = writeBytes(*run, &store_bytes);
    if (const runtime::StageResult r =
            checkMemory(*run, "writing the outputs", run->held_bytes, write_bytes,
                        "the recovery file's " + formatBytes(store_bytes) +
                            " built in memory, its codes, the writers' buffers");
        !r.ok()) {
      return failStage(r);
    }
  }
  const int rc = writeOutputs(args, run);
  run->timings.set("total", since(t0));  // the summary, after writing
  return rc;
}

}  // namespace lc::cli
