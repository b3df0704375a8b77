#include "src/pipeline/compile_spec.h"

#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <optional>

#include "ir/text.h"
#include "runtime/cells/decompose.h"
#include "runtime/optim/extremum.h"
#include "src/pipeline/process_memory.h"

namespace lc::cli {

namespace {

/// Answers a max_over_q / min_over_q param over the joint limits (docs/semantics.md 8).
lang::ExtremumAnswer answerExtremum(const lang::ExtremumRequest& request,
                                    const runtime::RunControl* control) {
  // A few seconds of work before anything else shows: say what it is, on a terminal only.
  if (::isatty(2) != 0) {
    std::cerr << "lcrun: computing " << request.param << " = " << request.text
              << " over the joint limits (" << request.where << ") ...\n";
  }
  runtime::ExtremumOptions options;
  if (control) options.should_stop = [control] { return control->stopRequested(); };
  return runtime::solveExtremum(request, options);  // the answer part of the result
}

}  // namespace

lang::CompileResult compileSpec(const std::string& spec_path, const std::vector<std::string>& sets,
                                const runtime::RunControl* control, uint64_t max_memory_bytes,
                                const std::string& robot_root) {
  lang::CompileOptions options;
  options.robot_root = robot_root;
  // The budget counts what the compile adds to the program's own memory (as each stage
  // counts what it allocates): anonymous resident memory now less at the start (the code
  // paged in as the compile runs is not the compile's data).
  // Resident memory moves in pages, and any compile takes some: below 1 MiB the budget is
  // one for the stages' data (tests use 1 KiB), and the compile may still take 1 MiB.
  const uint64_t baseline = max_memory_bytes > 0 ? anonymousResidentBytes() : 0;
  const uint64_t budget = max_memory_bytes > 0 ? std::max<uint64_t>(max_memory_bytes, 1u << 20) : 0;
  options.guard = [control, max_memory_bytes, budget,
                   baseline](uint64_t more) -> std::optional<std::string> {
    if (control && control->stopRequested()) return control->stopResult("the compile").message;
    if (max_memory_bytes == 0) return std::nullopt;
    const uint64_t now = anonymousResidentBytes();
    const uint64_t held = now > baseline ? now - baseline : 0;
    if (held <= budget && more <= budget - held) return std::nullopt;
    std::string why = "the memory budget of " + formatBytes(max_memory_bytes) + " (--max-memory) " +
                      (more > 0 ? "would be passed" : "is passed") + ": the compile holds " +
                      formatBytes(held);
    if (more > 0) why += " and needs " + formatBytes(more) + " more";
    return why;
  };
  for (const std::string& s : sets) options.overrides.push_back({s});
  options.extremum = [control](const lang::ExtremumRequest& request) {
    return answerExtremum(request, control);
  };
  return lang::compileSpecFile(spec_path, options);
}

lang::CompileResult compileAndReport(const std::string& spec_path,
                                     const std::vector<std::string>& sets,
                                     const runtime::RunControl* control, uint64_t max_memory_bytes,
                                     const std::string& robot_root) {
  lang::CompileResult result = compileSpec(spec_path, sets, control, max_memory_bytes, robot_root);
  const bool stopped = control && control->stopRequested() && !result.ok();
  if (!result.diags.all().empty() && !stopped) {
    std::cerr << lang::renderAll(result.diags, ::isatty(2) != 0);
  }
  return result;
}

}  // namespace lc::cli
