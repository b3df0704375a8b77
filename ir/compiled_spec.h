#pragma once
// The compiled spec: where the front end (lang/) and the runtime meet. Everything the runtime
// needs is here as numbers and tapes; no source text, no AST. See docs/semantics.md for the meaning
// of every field. Angles are radians throughout.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ir/tape.h"
#include "ir/units.h"

namespace lc::runtime {

/// Most joints a robot model or a spec may have (the front end refuses more, located). The
/// recovery file stores a next hop in one byte, joint * 2 + direction below its two special
/// codes (docs/recovery_format.md), so it could hold 126; 64 is the limit `joints 1..n` had.
inline constexpr int kMaxJoints = 64;

/// One task joint (a joint that moves; `joints 1..5` in the spec).
struct JointSpec {
  std::string name;     ///< from the robot YAML, or "q[k]"
  int robot_index = 0;  ///< 0-based index of the joint in the robot model
  double lo = 0;        ///< joint limit, radians (JL(q) of docs/semantics.md 1)
  double hi = 0;        ///< joint limit, radians
  /// A continuous joint (URDF `continuous`, YAML `continuous: true`; docs/semantics.md 3): no
  /// limits, lo..hi is one turn (-pi..pi) and the lattice along it wraps around.
  bool continuous = false;
};

/// A boolean formula over literals h(q) <= 0 (time-free mode: time already eliminated, t = 0)
/// or h(q, t) <= 0 (time-extended mode, docs/semantics.md 9: t is the tape's last variable), kept
/// as a tree (and/or nesting as written; `not` pushed to literals by the compiler).
/// Robustness phi (docs/semantics.md 3): phi(lit) = h, phi(and) = max, phi(or) = min.
struct Formula {
  enum class Kind : uint8_t { kLiteral, kAnd, kOr, kTrue, kFalse };
  /// How a literal uses t (time-extended mode; always kNone in time-free mode):
  /// kNone: h does not depend on t; kProgress: h(q, t) = slope*t + h(q, 0) with a constant
  /// slope > 0 (holds on a slice iff it holds at the slice's end); kVarying: any other use.
  enum class TimeUse : uint8_t { kNone, kProgress, kVarying };
  /// What a literal's h (its margin) measures: kAngle, radians (reports print degrees);
  /// kLength, mm; kNumber, anything else (a plain number, or a length next to one).
  enum class Unit : uint8_t { kNumber, kAngle, kLength };
  struct Node {
    Kind kind = Kind::kTrue;
    TimeUse time = TimeUse::kNone;   ///< kLiteral only
    double slope = 0;                ///< kProgress: the constant a of a*t + h(q, 0)
    uint32_t output = 0;             ///< kLiteral: index into CompiledSpec::tape outputs of h
    std::vector<uint32_t> children;  ///< kAnd / kOr: node indices
    std::string where;               ///< "file:line:col" of the constraint, for messages
    std::string text;                ///< the constraint as written ("prox >= t"), for reports
    Unit unit = Unit::kNumber;       ///< kLiteral: the unit of h
    /// kLiteral: an equivalent form of the constraint written as its sibling under an or
    /// (angle_between(u, v) <= c over u . v, docs/semantics.md 3); reports list the sibling.
    bool alternative = false;
  };
  std::vector<Node> nodes;
  uint32_t root = 0;
};

/// A fault (docs/semantics.md 4): anchored (frozen joints) or static (extra constraints on q).
struct FaultSpec {
  enum class Kind : uint8_t { kFrozen, kStatic };
  std::string name;  ///< "frozen(1)", "frozen(2,3)", "box_in_the_way"
  Kind kind = Kind::kFrozen;
  std::vector<int> frozen;  ///< kFrozen: 0-based task joint indices, ascending
  Formula constraint;       ///< kStatic: alpha(q) <= 0 literals over CompiledSpec::tape
  std::string where;
};

enum class ContainmentMode : uint8_t { kFast, kCertified };

struct GridSpec {
  int n_d = 20;                 ///< cells per 360 deg on every task joint (docs/semantics.md 3);
                                ///< 0 when n_d_joints holds one per joint
  std::vector<int> n_d_joints;  ///< `n_d = [..]`: cells per 360 deg of each task joint, in joint
                                ///< order (empty: n_d on every joint)
  double origin = -3.14159265358979323846;  ///< lattice origin, radians (-180 deg)
  ContainmentMode containment = ContainmentMode::kCertified;
  int split_depth =
      8;        ///< certified: max bisection depth of undecided cells (docs/decomposition.md)
  int n_t = 0;  ///< time slices as the spec sets them (grid or --set); 0 = unset

  /// Whether the spec gave one n_d per joint (reports then write n_d as a list).
  bool byJoint() const { return !n_d_joints.empty(); }
  /// Cells per 360 deg of each of `dims` task joints.
  std::vector<int> cellsPerTurn(std::size_t dims) const {
    return byJoint() ? n_d_joints : std::vector<int>(dims, n_d);
  }
  /// "n_d = 20" or "n_d = [20, 20, 12]", as messages name the lattice.
  std::string ndText() const {
    if (!byJoint()) return "n_d = " + std::to_string(n_d);
    std::string s = "n_d = [";
    for (std::size_t j = 0; j < n_d_joints.size(); ++j) {
      s += (j ? ", " : "") + std::to_string(n_d_joints[j]);
    }
    return s + "]";
  }
  /// The largest n_d over the joints (n_d itself for a scalar).
  int maxCellsPerTurn() const {
    int m = n_d;
    for (int n : n_d_joints) m = n > m ? n : m;
    return m;
  }
};

/// The spec's mode (docs/semantics.md 9 "When"): time-free (the reduction of section 2) or
/// time-extended (cells over q x t). In time-extended mode the tape has one more variable, t,
/// after the task joints, and util_output is not a utility (see CompiledSpec::tape).
struct TimeSpec {
  bool extended = false;
  int n_t = 0;               ///< time-extended: slices of [0, T] (grid.n_t, default n_d)
  std::string reason;        ///< time-extended: what decided it ("the task's 't <= 0.5' ...")
  std::string reason_where;  ///< "file:line:col" of that literal or setting ("--set" for one)
  /// settings { horizon_s = S }: the horizon T lasts S seconds in the FT trajectory of a
  /// time-extended run (docs/trajectories.md); 0 = unset (derived from the joint speed bound).
  double horizon_s = 0;
};

/// perf(c) (docs/semantics.md 6). Default: eq. 15. Custom: a tape over vars [Lw, util_lo, util_hi]
/// with one output. Time-extended (docs/semantics.md 9): vars [Lw, util_lo, util_hi, t_lo, t_hi]
/// (util_lo = util_hi = U of the space-time cell), default perf = Lw.
struct PerfSpec {
  bool is_default = true;
  Tape tape;
  std::string where;
};

struct PathSpec {
  std::string name;             ///< "ft"
  std::vector<double> start;    ///< radians, one per task joint
  double snap_max_cells = 2.0;  ///< snap distance in cell widths (docs/semantics.md 6)
  std::string where;
  /// `path .. to [..]`: the end (radians, one per task joint, within the lattice); V0 is then
  /// the inside cell holding it (docs/semantics.md 6). Empty: V0 = the cells of maximal perf.
  std::vector<double> end;
  std::string end_where;  ///< "file:line:col" of the end, for the paths stage's errors
  /// The trajectory files (docs/trajectories.md): `max_speed = 45deg`, the joint speed bound in
  /// rad per second of trajectory time, and `sample_rate = 10`, Hz; 0 = not set (the defaults,
  /// runtime/paths/trajectory.h, or the command line's --trajectory-rate).
  double max_speed = 0;
  double sample_rate = 0;
};

struct BaselineSpec {
  bool joint_interpolated = false;
  /// `baseline joint_interpolated to [..]`: the target (radians, one per task joint); empty =
  /// the default target (docs/semantics.md 7, time-extended: 9).
  std::vector<double> target;
  std::string where;
};

/// The spec's `output { ... }` block (defaults when absent); command-line options win over it.
struct OutputSpec {
  std::string directory;      ///< "" = the default, out/<spec name>/
  bool export_cells = false;  ///< also write cells.csv
  bool report = true;         ///< lcrun run writes report.html
  std::string where;
};

/// Which published experiment a spec declares it reproduces (`settings { reproduces = .. }`).
enum class Reproduction : uint8_t { kNone, kPaperSection5 };

/// What the reports need beyond the tapes (filled by the front end from `settings { goal = ..,
/// distance_scale = .., reproduces = .. }`; nothing is guessed from param names).
struct ReportSpec {
  /// The point the end effector is to reach (mm, base frame): the JI target's distance to it.
  std::optional<std::array<double, 3>> goal_mm;
  /// Millimetres per unit of utility (d_max for the paper's proximity, eq. 13): "mm" figures.
  double distance_scale_mm = kNaN;
  /// The experiment the spec says it reproduces; the reports check the spec against it before
  /// they put its published figures beside the run's (src/report/paper_experiment.h).
  Reproduction reproduces = Reproduction::kNone;
  std::string reproduces_where;  ///< "file:line:col" of the declaration
};

/// A parameter's final value (after --set), for reports.
struct ParamValue {
  std::string name;
  std::vector<double> value;  ///< scalar: one entry; vector: its entries (as written, not radians)
  bool overridden = false;
  /// `max_over_q(e)` / `min_over_q(e)` params (not overridden): "max_over_q" or "min_over_q",
  /// the certified bound on the true extremum (same unit as value), whether it is within the
  /// solver's tolerance, and the point attaining value (degrees, one per task joint).
  std::string computed;
  double bound = 0;
  bool certified = false;
  std::vector<double> at_deg;
};

/// Which longevity L_w, perf and the paths use (docs/semantics.md 5, `settings { longevity = ..
/// }`): kPaper: L = util_hi of the recovery targets (the paper's figure, optimistic by up to the
/// target cell's utility spread); kGuaranteed: L_lo = util_lo of the target reached.
enum class Longevity : uint8_t { kPaper, kGuaranteed };

struct CompiledSpec {
  std::string name;  ///< spec file stem, "puma560"
  std::string source_path;
  uint64_t hash = 0;  ///< FNV-1a 64 of the spec text, robot YAML, --set values, computed params
  std::string robot_name;  ///< "" when the spec has no robot
  std::vector<JointSpec> joints;

  double horizon = 1.0;    ///< T (docs/semantics.md 2)
  double goal_tol = 1e-6;  ///< L = 1 / util = T decided within this tolerance
  /// settings { joint_limits }: false means the lattice spans one turn of every joint (the
  /// robot's limits in `joints` are then replaced by -pi..pi).
  bool joint_limits = true;
  Longevity longevity = Longevity::kPaper;  ///< settings { longevity = paper | guaranteed }

  /// One tape for everything, variables q (radians, n = joints.size()) and, in time-extended
  /// mode, t last (n + 1 variables). Named outputs: "util" (time-free reduction, docs/semantics.md
  /// 2; in time-extended mode a NaN constant: no closed form exists), "phi" (robustness at t = 0;
  /// time-extended: of G(q, t)), one output per
  /// task and fault literal (referenced by Formula nodes), "position.x/y/z" (mm) when the spec
  /// has a robot.
  Tape tape;
  uint32_t util_output = 0;
  uint32_t phi_output = 0;
  std::optional<uint32_t> position_output;  ///< index of position.x; y, z follow
  Formula task;  ///< G at t = 0, joint limits NOT included (the lattice keeps them)

  std::vector<FaultSpec> faults;
  GridSpec grid;
  TimeSpec time;
  PerfSpec perf;
  std::vector<PathSpec> paths;
  BaselineSpec baseline;
  std::vector<ParamValue> params;
  OutputSpec output;
  ReportSpec report;
};

}  // namespace lc::runtime
