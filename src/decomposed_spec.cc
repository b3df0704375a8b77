#include "src/decomposed_spec.h"

#include <chrono>

#include "src/atomic_file.h"
#include "src/cli_common.h"

namespace lc::cli {

void addStageArgs(CLI::App* sub, StageArgs* args, const char* out_help, bool out_required) {
  sub->add_option("spec", args->spec, "the .lc spec file")->required();
  sub->add_option("--set", args->sets, "override a param: --set n_d=14 (repeatable)");
  sub->add_option("--threads", args->threads, "worker threads (default: all cores)")
      ->check(wholeNumberValidator(0, 1024, "a thread count (0 = all cores)"));
  sub->add_option("--time-limit", args->time_limit, "stop (writing nothing) after S seconds")
      ->check(secondsValidator());
  sub->add_flag("--quiet", args->quiet, "no progress bar or summary");
  sub->add_option("--out", args->out, out_help)->required(out_required);
  addDecomposeOptions(sub, &args->decomp);
}

int compileAndDecompose(const StageArgs& args, DecomposedSpec* out) {
  out->compiled = compileAndReport(args.spec, args.sets);
  if (!out->compiled.ok()) return kExitSpecError;
  std::string error;
  if (!makeDecomposeOptions(out->spec(), args.decomp, &out->options, &error)) {
    printError(error);
    return kExitUsageError;
  }
  out->control = makeRunControl(args.threads, args.time_limit, args.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const runtime::StageResult r =
      runtime::decompose(out->spec(), out->options, out->control, &out->table, &out->stats);
  out->decompose_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok()) {
    removeTemporaries();
    printError(r.message);
    return stageExitCode(r);
  }
  // The folder is made only after the decomposition, so a refused (memory guard) or
  // interrupted run leaves nothing behind.
  out->out_dir = args.out.empty() ? "out/" + out->spec().name : args.out;
  if (!makeDirectories(out->out_dir, &error)) {
    printError(error);
    return kExitSpecError;
  }
  return kExitOk;
}

}  // namespace lc::cli
