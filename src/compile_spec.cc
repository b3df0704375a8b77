#include "src/compile_spec.h"

#include <unistd.h>

#include <iostream>

#include "runtime/optim/extremum.h"

namespace lc::cli {

namespace {

/// Answers a max_over_q / min_over_q param over the joint limits (docs/semantics.md 8).
lang::ExtremumAnswer solveExtremum(const lang::ExtremumRequest& request,
                                   const runtime::RunControl* control) {
  // A few seconds of work before anything else shows: say what it is, on a terminal only.
  if (::isatty(2) != 0) {
    std::cerr << "lcrun: computing " << request.param << " = " << request.text
              << " over the joint limits (" << request.where << ") ...\n";
  }
  std::vector<runtime::Interval> box;
  for (std::size_t i = 0; i < request.lo.size(); ++i) box.emplace_back(request.lo[i], request.hi[i]);
  runtime::ExtremumOptions options;
  if (control) options.should_stop = [control] { return control->stopRequested(); };
  const runtime::ExtremumResult r = runtime::findExtremum(
      request.tape, 0, request.maximise ? runtime::Sense::kMaximise : runtime::Sense::kMinimise,
      box, options);
  lang::ExtremumAnswer a;
  a.ok = r.ok;
  a.error = r.error;
  a.value = r.value;
  a.at = r.at;
  a.bound = r.bound;
  a.certified = r.certified;
  return a;
}

}  // namespace

lang::CompileResult compileAndReport(const std::string& spec_path,
                                     const std::vector<std::string>& sets,
                                     const runtime::RunControl* control) {
  lang::CompileOptions options;
  for (const std::string& s : sets) options.overrides.push_back({s});
  options.extremum = [control](const lang::ExtremumRequest& request) {
    return solveExtremum(request, control);
  };
  lang::CompileResult result = lang::compileSpecFile(spec_path, options);
  const bool stopped = control && control->stopRequested() && !result.ok();
  if (!result.diags.all().empty() && !stopped) {
    std::cerr << lang::renderAll(result.diags, ::isatty(2) != 0);
  }
  return result;
}

}  // namespace lc::cli
