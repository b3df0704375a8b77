#pragma once
// A serial robot model read from YAML (docs/language.md "The robot model": a DH table) or from a
// URDF (lang/urdf_model.h: a chain of links, each joint an origin transform and a rotation about
// an axis). Lengths in mm, angles in radians once loaded (the YAML's units say what it is
// written in; a URDF is in metres and radians).
//
// Loading reports every problem in the file, not only the first, each located (file, line,
// column, key). A file that cannot be read gives one error without a location ("cannot open
// robot model 'PATH'"): the caller knows where the spec names it and can add a note there
// (diags.note(...) right after the call attaches to that error). The loaders return false if
// anything was wrong, also when the engine's error limit dropped the error.

#include <array>
#include <string>
#include <vector>

#include "lang/diagnostics.h"
#include "lang/source_file.h"

namespace lc::lang {

/// How a joint's transform is built from its numbers.
enum class DhConvention {
  kStandard,  ///< Rz(theta) Tz(d) Tx(a) Rx(alpha)       (Denavit-Hartenberg, "standard_dh")
  kModified,  ///< Rx(alpha) Tx(a) Rz(theta) Tz(d)       (Craig, "modified_dh")
  kUrdf,      ///< origin * Rot(axis, theta)              (a URDF chain; d, a, alpha unused)
};

/// A constant rigid transform: x -> r x + t, r row-major 3x3, t in mm.
struct RigidTransform {
  std::array<double, 9> r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> t = {0, 0, 0};
};

/// a * b (first b, then a).
RigidTransform composeRigid(const RigidTransform& a, const RigidTransform& b);

struct RobotJoint {
  std::string name;
  double d = 0, a = 0, alpha = 0;  ///< mm, mm, rad (DH conventions)
  double theta_offset = 0;         ///< rad, added to q (optional key `offset`)
  double min = 0, max = 0;         ///< rad; -pi, pi for a continuous joint
  /// A continuous joint (YAML `continuous: true`, URDF type="continuous"): no limits, one turn
  /// with a wrapping lattice (docs/semantics.md 3).
  bool continuous = false;
  /// kUrdf: from the previous moving joint's frame (or the base link) to this joint's frame,
  /// the fixed joints between them folded in.
  RigidTransform origin;
  std::array<double, 3> axis = {0, 0, 1};  ///< kUrdf: unit rotation axis in the joint's frame
};

struct RobotModel {
  std::string name;
  std::string path;
  DhConvention convention = DhConvention::kStandard;
  std::vector<RobotJoint> joints;
  /// kUrdf: from the last moving joint's frame to the tip link (the fixed joints after it);
  /// frame(q, n) and position(q) include it. Identity for DH models.
  RigidTransform tip;
  std::string base_link, tip_link;  ///< kUrdf: the chain's ends (names in the URDF)
};

/// Joint limits (YAML and URDF alike) lie within +-kMaxJointTurns turns: the lattice counts
/// cells per joint in 32 bits (up to 100,000 cells per turn), and wider limits are no joint's.
inline constexpr double kMaxJointTurns = 100;

/// Why limits lo..hi (radians) are too wide for joint `name`, or "" if they are not.
std::string jointRangeProblem(const std::string& name, double lo, double hi);

/// Why a robot of `joints` joints is too large for lcrun (more than runtime::kMaxJoints, the
/// one limit of robot YAMLs, URDFs and the compiled spec), or "" if it is not.
std::string jointCountProblem(std::size_t joints);

/// Loads a robot YAML. Errors are reported located (file, line, column, key) into diags, with
/// `file` being the loaded YAML (kept alive by the caller via `source`).
bool loadRobotModel(const std::string& path, SourceFile* source, DiagnosticEngine& diags,
                    RobotModel* out);
/// Same, from a YAML text already in memory (`source.path()` names it in messages): the fuzz
/// target and tests use this.
bool loadRobotModelText(const SourceFile& source, DiagnosticEngine& diags, RobotModel* out);

}  // namespace lc::lang
