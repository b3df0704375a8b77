#pragma once
// A serial chain read from a URDF (liburdfdom) into a RobotModel (lang/robot_model.h,
// DhConvention::kUrdf): `robot arm = "panda.urdf" { base = "panda_link0"  tip = "panda_hand" }`
// (docs/language.md "URDF robots").
//
// The chain runs from the base link (default: the URDF's root link) to the tip link (default:
// the single leaf below the base). Revolute joints become the model's joints (URDF names,
// limits in radians, unit axes); fixed joints are folded into the next revolute joint's origin
// or into the tip transform; lengths are converted from metres to mm. Refused, each with a
// located message: continuous joints (their lattice would have to wrap, docs/semantics.md
// section 3), prismatic, floating and planar joints, mimic joints, closed chains (a link with
// two parent joints, or links in a loop off the tree), limits missing, non-finite or reversed, a
// zero axis, a tip that is not below the base, a chain without a revolute joint, more than
// runtime::kMaxJoints moving joints, limits beyond kMaxJointTurns. XML errors are located at the
// line and column TinyXML gives; liburdfdom's own errors at the joint or link they name (number
// errors at the attribute). Before any parse (lang/robot_model_file.h, lang/urdf_xml_scan.h):
// binary or xacro files, a DOCTYPE, nesting deeper than kMaxUrdfNesting.

#include <string>

#include "lang/compile_guard.h"
#include "lang/diagnostics.h"
#include "lang/robot_model.h"
#include "lang/source_file.h"

namespace lc::lang {

/// Which part of the URDF's tree is the robot. Empty names select the defaults. `spec`, when
/// set, is where the names were written (errors about them are located there; `at` is the
/// robot item's path, for errors about the defaults).
struct UrdfChainOptions {
  std::string base, tip;
  const SourceFile* spec = nullptr;
  SourceRange base_range, tip_range, at;
  /// The compile's stop check (lang/compile_guard.h; may be null): asked every kGuardEvery
  /// steps of the loader's walks, so that --time-limit and SIGTERM stop a huge URDF's load.
  const CompileGuard* guard = nullptr;
};

/// Loads a URDF file. A file that cannot be read gives one error without a location ("cannot
/// open robot model 'PATH'"), as loadRobotModel.
bool loadUrdfModel(const std::string& path, const UrdfChainOptions& options, SourceFile* source,
                   DiagnosticEngine& diags, RobotModel* out);
/// Same, from a URDF text in memory (`source.path()` names it in messages): the fuzz target and
/// tests use this.
bool loadUrdfModelText(const SourceFile& source, const UrdfChainOptions& options,
                       DiagnosticEngine& diags, RobotModel* out);

/// True if `path` names a URDF (ends in ".urdf", any case); anything else is a robot YAML.
bool isUrdfPath(const std::string& path);

}  // namespace lc::lang
