#pragma once
// A serial robot model read from YAML (docs/language.md 8, "The robot model"). Lengths in mm,
// angles in radians once loaded (the YAML's units say what it is written in).
//
// Loading reports every problem in the file, not only the first, each located (file, line,
// column, key). A file that cannot be read gives one error without a location ("cannot open
// robot model 'PATH'"): the caller knows where the spec names it and can add a note there
// (diags.note(...) right after the call attaches to that error). The loaders return false if
// anything was wrong, also when the engine's error limit dropped the error.

#include <string>
#include <vector>

#include "lang/diagnostics.h"
#include "lang/source_file.h"

namespace lc::lang {

enum class DhConvention {
  kStandard,  ///< Rz(theta) Tz(d) Tx(a) Rx(alpha)       (Denavit-Hartenberg, "standard_dh")
  kModified,  ///< Rx(alpha) Tx(a) Rz(theta) Tz(d)       (Craig, "modified_dh")
};

struct RobotJoint {
  std::string name;
  double d = 0, a = 0, alpha = 0;  ///< mm, mm, rad
  double theta_offset = 0;         ///< rad, added to q (optional key `offset`)
  double min = 0, max = 0;         ///< rad
};

struct RobotModel {
  std::string name;
  std::string path;
  DhConvention convention = DhConvention::kStandard;
  std::vector<RobotJoint> joints;
};

/// Loads a robot YAML. Errors are reported located (file, line, column, key) into diags, with
/// `file` being the loaded YAML (kept alive by the caller via `source`).
bool loadRobotModel(const std::string& path, SourceFile* source, DiagnosticEngine& diags,
                    RobotModel* out);
/// Same, from a YAML text already in memory (`source.path()` names it in messages): the fuzz
/// target and tests use this.
bool loadRobotModelText(const SourceFile& source, DiagnosticEngine& diags, RobotModel* out);

}  // namespace lc::lang
