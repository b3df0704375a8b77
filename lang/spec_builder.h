#pragma once
// Assembles a runtime::CompiledSpec from a parsed spec: robot and joints, params (with --set),
// lets, the task (time-free reduction: util, phi), faults (frozen families and static faults),
// grid, settings, perf, paths, baseline and output, then one tape for all of it.
// lang/compiler.cc drives it; each block is lowered in its own file, lang/lower_<block>.cc, with
// what they share in lang/setting_values.cc.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lang/ast.h"
#include "lang/compiler.h"
#include "lang/lowerer.h"
#include "lang/resolver.h"
#include "lang/robot_model.h"
#include "lang/urdf_model.h"

namespace lc::lang {

/// An angle in radians as degrees for messages, rounded to 1e-9 deg (so -170deg read from a
/// YAML in degrees prints as -170, not -170.00000000000003).
std::string degreesText(double rad);

/// The largest n_d (cells per 360 deg of a joint) a spec or --set may give.
inline constexpr int kMaxNd = 100000;

class SpecBuilder {
 public:
  /// `spec_dir`: the folder robot paths are relative to.
  SpecBuilder(CompileResult& result, const SourceFile& file, const SpecAst& ast,
              const CompileOptions& options, std::string spec_dir);
  ~SpecBuilder();
  void run();

 private:
  // lang/spec_builder.cc
  void parseOverrides();
  void checkOverrideNames();
  void lowerGlobals();
  void emitTape();
  uint32_t addOutput(NodeId n, std::string name);
  runtime::Formula buildFormula(const CondTree& tree, uint32_t root, const std::string& prefix);
  void computeHash();
  void lowerRobot();   // lang/lower_robot.cc
  void lowerJoints();  // lang/lower_joints.cc
  /// A joint as written in `joints` (a number, or a robot joint's name), 1-based; nullopt after
  /// an error.
  std::optional<long long> jointNumber(const Expr& e);
  /// Adds robot joint j (1-based) to `listed`, or reports why it cannot be a task joint.
  void listJoint(long long j, SourceRange range, std::vector<int>* listed);
  /// The task joints (1-based robot joints) into env_.joints and spec_.joints.
  void layoutJoints(std::vector<int> listed);
  void lowerSettings();  // lang/lower_settings.cc
  void lowerGrid();      // lang/lower_grid.cc
  /// `n_d = [..]` (v, the setting's lowered value): false when v is a scalar or an error (the
  /// common path reports it); true once handled, its errors included.
  bool lowerNdList(const Setting& s, const Value& v);
  void lowerRange(const Setting& s);  // lang/lower_grid.cc: `range q1 = [lo, hi]`
  /// The message for an n_d value that is not an integer in 1..kMaxNd ("" when it is one);
  /// `joint` >= 0 names an element of a per-joint list.
  std::string ndValueError(double v, int joint) const;
  /// The message when a per-joint n_d has `values` values for another number of task joints.
  std::string ndCountError(std::size_t values) const;
  /// `--set n_d=..` on a spec without a param n_d: checks the value (errors at it) and keeps it
  /// for lowerGrid, which lets it replace the grid's n_d.
  void setNdOverride(const ParsedOverride& po, const SourceFile* f);
  void lowerTask();  // lang/lower_task.cc
  void decideTimeMode();
  void finishTask();
  void lowerPerf();   // lang/lower_perf.cc
  void lowerPaths();  // lang/lower_paths.cc
  /// `path .. to [..]`: the end into path; false after an error.
  bool lowerPathEnd(const PathItem& p, runtime::PathSpec* path);
  /// One of a path's settings (its key already checked) into path.
  void lowerPathSetting(const Setting& s, runtime::PathSpec* path);
  void lowerBaseline();  // lang/lower_paths.cc
  void lowerOutput();    // lang/lower_settings.cc
  void lowerReport();    // lang/lower_settings.cc
  // lang/lower_faults.cc
  void lowerFaults();
  void expandFault(const FaultItem& f, std::size_t clause, Bindings* bound,
                   const std::string& where);
  void addFrozenFault(const FaultItem& f, const Bindings* bound, const std::string& where);
  /// The 1-based robot joint named by a bare name in frozen(...) (not a loop variable or a
  /// global), or nullopt after an error (with a "did you mean" among joints, loop variables and
  /// globals).
  std::optional<long long> jointByName(const Expr& name, const Bindings* bound);
  void addStaticFault(const FaultItem& f, const Bindings* bound, const std::string& where);
  void addFault(runtime::FaultSpec fault, SourceRange range);

  /// A setting's value lowered as a constant expression (no q, no t; `construct` names the
  /// place in the lowerer's messages).
  Value lowerSettingValue(const Setting& s, const char* construct);
  /// A setting's value as a constant scalar (nullopt after an error); `what` names it.
  std::optional<double> constantSetting(const Setting& s, const char* construct);
  /// The same for a value already lowered.
  std::optional<double> constantValue(const Setting& s, const Value& v);
  std::optional<bool> boolSetting(const Setting& s);
  /// A setting's value as a constant angle (radians; a plain number is degrees), nullopt after
  /// a located error naming `kind` ("an angle (e.g. -180deg)").
  std::optional<double> constantAngleSetting(const Setting& s, const char* construct,
                                             const char* kind);
  /// A constant vector of task-joint angles (radians; nullopt after a located error).
  /// `construct` names the place for the lowerer's messages ("a path start").
  std::optional<std::vector<double>> constantAngles(const Expr& e, const std::string& what,
                                                    const char* construct);
  /// The same for a vector of `count` angles; `of` says what they are ("the range's two ends").
  std::optional<std::vector<double>> constantAngleList(const Expr& e, std::size_t count,
                                                       const std::string& what,
                                                       const std::string& of,
                                                       const char* construct);
  /// A continuous joint has no limits (docs/semantics.md 3): its angle in `angles` (one per
  /// task joint, radians) is taken as the same angle in -180..180 deg, e.g. 190 deg -> -170.
  void wrapContinuous(std::vector<double>* angles) const;
  /// Warns (or, with `is_error`, reports an error; located at the element when `e` is a vector
  /// literal) for each angle outside its joint's limits, or outside the lattice when
  /// joint_limits = false. True if every angle is inside.
  bool warnOutsideLattice(const Expr& e, const std::vector<double>& angles, const std::string& what,
                          bool is_error = false);
  /// Reports duplicate and unknown keys of a settings block; true if `s` is to be used.
  bool checkKey(const Setting& s, const std::vector<std::string>& keys, const char* block,
                std::vector<const Setting*>* seen);
  /// The items of type T in source order; with `at_most_one`, a second one is an error and
  /// left out.
  template <typename T>
  std::vector<const T*> itemsOf(const char* keyword, bool at_most_one);
  /// Whether `item` joins the items of its kind (false after reporting a second one);
  /// `first` is the first item of the kind so far (set by the first call).
  bool admitItem(const Item& item, const char* keyword, bool at_most_one, const Item** first);
  void error(SourceRange r, std::string message);
  void note(SourceRange r, std::string message);
  /// An error at a setting's value, with a note at the --set that gave it when the value is
  /// an overridden param.
  void settingError(const Setting& s, std::string message);

  CompileResult& result_;
  runtime::CompiledSpec& spec_;
  DiagnosticEngine& diags_;
  const SourceFile& file_;
  const SpecAst& ast_;
  const CompileOptions& options_;
  std::string spec_dir_;

  SymbolTable symbols_;
  SpecEnv env_;
  Dag dag_;
  std::unique_ptr<Lowerer> lowerer_;
  /// The `{ base = ..  tip = .. }` of a URDF robot item; false after reporting a bad one.
  bool urdfOptions(const RobotItem& r, UrdfChainOptions* out);
  RobotModel robot_;
  bool has_robot_ = false;
  std::string robot_text_;
  bool joint_limits_ = true;
  const Setting* horizon_setting_ = nullptr;    // where the spec sets the horizon, if it does
  const Setting* horizon_s_setting_ = nullptr;  // settings { horizon_s }, if the spec sets it
  // The task joints' limits before any `range` (lowerGrid): max_over_q / min_over_q search
  // the robot's workspace, so a range focuses the lattice without changing what a param means.
  std::vector<std::pair<double, double>> model_limits_;
  std::vector<const Setting*> ranged_;  // per task joint, its `range` setting (lowerRange)
  bool task_ok_ = false;
  // The task's simplified tree, kept from lowerTask to finishTask (the mode decides how it is
  // reduced: docs/semantics.md 2 or 9).
  CondTree task_tree_;
  uint32_t task_root_ = 0;
  bool task_lowered_ = false;
  // The first fault literal that uses t (it makes the spec time-extended), and --set n_t.
  std::string fault_time_reason_, fault_time_where_;
  std::optional<int> set_n_t_;
  // `--set n_d=..` on a spec without a param n_d: the number(s), and whether given as a list.
  std::optional<std::vector<int>> set_n_d_;
  bool set_n_d_list_ = false;

  std::vector<NodeId> outputs_;
  std::vector<std::string> output_names_;
  /// The frame origins of CompileResult::frames_tape (3 per frame), kept apart from outputs_ so
  /// that the stages' tape does not compute them.
  std::vector<NodeId> frame_outputs_;
  std::vector<std::string> frame_names_;
  std::vector<std::pair<std::string, SourceRange>> fault_names_;
  /// The first empty `for` range met while expanding the current fault item, and its values.
  std::optional<std::pair<SourceRange, std::string>> empty_range_;
};

template <typename T>
std::vector<const T*> SpecBuilder::itemsOf(const char* keyword, bool at_most_one) {
  std::vector<const T*> out;
  const Item* first = nullptr;
  for (const Item& item : ast_.items) {
    const T* node = std::get_if<T>(&item.node);
    if (node && admitItem(item, keyword, at_most_one, &first)) out.push_back(node);
  }
  return out;
}

}  // namespace lc::lang
