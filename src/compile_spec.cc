#include "src/compile_spec.h"

#include <unistd.h>

#include <iostream>

#include "runtime/optim/extremum.h"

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

lang::CompileResult compileAndReport(const std::string& spec_path,
                                     const std::vector<std::string>& sets,
                                     const runtime::RunControl* control) {
  lang::CompileOptions options;
  for (const std::string& s : sets) options.overrides.push_back({s});
  options.extremum = [control](const lang::ExtremumRequest& request) {
    return answerExtremum(request, control);
  };
  lang::CompileResult result = lang::compileSpecFile(spec_path, options);
  const bool stopped = control && control->stopRequested() && !result.ok();
  if (!result.diags.all().empty() && !stopped) {
    std::cerr << lang::renderAll(result.diags, ::isatty(2) != 0);
  }
  return result;
}

}  // namespace lc::cli
