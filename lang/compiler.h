#pragma once
// The front end's entry point: spec text -> runtime::CompiledSpec, or located diagnostics.
// parse (lang/parser.h) -> resolve, check shapes and lower to the DAG (lang/lower*.h) ->
// time-free reduction (util, phi) -> emit the tape.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"
#include "ir/extremum_request.h"
#include "lang/compile_guard.h"
#include "lang/diagnostics.h"
#include "lang/source_file.h"

namespace lc::lang {

/// One `--set name=value` from the command line, unparsed ("n_d=14", "goal=[1,2,3]").
struct ParamOverride {
  std::string text;
};

/// A `max_over_q` / `min_over_q` param still to compute (ir/extremum_request.h), with the
/// call's place in the spec for diagnostics.
struct ExtremumRequest : runtime::ExtremumRequest {
  SourceRange range;  ///< the call, in the spec file
};
using ExtremumAnswer = runtime::ExtremumAnswer;

using ExtremumSolver = std::function<ExtremumAnswer(const ExtremumRequest&)>;

struct CompileOptions {
  std::vector<ParamOverride> overrides;
  /// Computes max_over_q / min_over_q params; without one such a param is an error.
  ExtremumSolver extremum;
  /// Asked as the compile goes (lang/compile_guard.h): --time-limit, Ctrl-C, --max-memory.
  CompileGuard guard;
  /// A folder the robot path must resolve into (symlinks followed; --robot-root, Python's
  /// robot_root=): a path outside it is refused at the robot item. Empty: any path.
  std::string robot_root;
};

/// Everything a compile produced: the spec (valid only if !diags.hasErrors()) and the source
/// files the diagnostics point into (kept alive here).
struct CompileResult {
  runtime::CompiledSpec spec;
  std::vector<std::unique_ptr<SourceFile>> files;
  DiagnosticEngine diags;
  /// Extremum params the spec still needs (filled by one compile round; the compile loop in
  /// lang/compiler.cc answers them and compiles again, so callers always see it empty).
  std::vector<ExtremumRequest> pending;
  /// The answers used, by param name (for reports: spec.params carries them too).
  std::map<std::string, ExtremumAnswer> computed;
  /// With a robot: the origins of frame(q, k), k = 0 (base) .. robot joints (the last is
  /// position(q)), outputs "frame[k].x/y/z" (mm), variables q as in spec.tape (no t). Kept apart
  /// from spec.tape (the stages never evaluate it): the program's arm picture (src/svg/arm_svg.h)
  /// draws the stick figure from it. No outputs without a robot.
  runtime::Tape frames_tape;
  bool ok() const { return !diags.hasErrors(); }
};

/// Compiles the spec file at `path` (robot YAML paths resolve relative to the spec's folder).
CompileResult compileSpecFile(const std::string& path, const CompileOptions& options);
/// Same, from text in memory (tests).
CompileResult compileSpecText(const std::string& path, const std::string& text,
                              const CompileOptions& options);

}  // namespace lc::lang
