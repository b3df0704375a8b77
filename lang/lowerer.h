#pragma once
// Lowering of checked expressions to the DAG: names (q, t, params, lets, def parameters, loop
// variables), numbers with units, arithmetic with shape and unit checks (lang/value_ops.h),
// indexing, vectors and matrices, `if`, built-in and def calls (lang/lower_call.cc), and
// constraints (comparisons, and/or/not with `not` pushed to the literals; lang/lower_cond.cc).
// Names were already checked by the resolver (lang/resolver.h): an unresolvable name here
// yields Value::error() silently.

#include <array>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "lang/ast.h"
#include "lang/builtins.h"
#include "lang/compiler.h"
#include "lang/param_override.h"
#include "lang/resolver.h"
#include "lang/robot_model.h"
#include "lang/value_ops.h"

namespace lc::lang {

/// A constant value, independent of any Dag (params are computed once and materialised in
/// each Dag that uses them). Angles in radians.
struct ConstValue {
  Value::Kind kind = Value::Kind::kScalar;
  uint32_t rows = 1, cols = 1;
  std::vector<double> values;
  std::vector<Dim> dims;
};

/// What the spec declares about its joints (from `robot` and `joints`).
struct JointLayout {
  const RobotModel* robot = nullptr;  ///< nullptr: the spec has no robot (or it failed)
  bool robot_failed = false;          ///< a `robot` line whose model did not load (reported)
  int robot_joints = 0;               ///< length of q (robot joints, or the largest listed)
  std::vector<int> task_of_robot;     ///< per robot joint: task index, or -1 (fixed at 0)
  std::vector<int> robot_of_task;     ///< per task joint: 0-based robot joint
  int taskCount() const { return static_cast<int>(robot_of_task.size()); }
  /// The Dag variable of time (after the task joints).
  uint32_t timeVar() const { return static_cast<uint32_t>(robot_of_task.size()); }
  /// Tape variable names of the task joints: "q[k]" with the robot joint number k.
  std::vector<std::string> varNames() const {
    std::vector<std::string> names;
    for (int r : robot_of_task) names.push_back("q[" + std::to_string(r + 1) + "]");
    return names;
  }
};

/// State shared by every Lowerer of one compile: the spec, its names, its joints and the
/// params (computed once, with the --set overrides applied).
/// angle_between(u, v) in parts: u . v and |u|^2, |v|^2 (dimensionless DAG nodes).
struct AngleParts {
  NodeId dot = 0, norm2_u = 0, norm2_v = 0;
  /// A frame's rotation column took part: its length is 1 up to the rounding of the model's
  /// constants (kUnitSlack), not exactly.
  bool unit_column = false;
};

/// The relative error bound used for a rotation column's length: its constants (cos and sin
/// of a DH twist, a URDF rpy) are rounded to doubles, so |column| = 1 within a few ulps per
/// joint; this bound is far above that.
inline constexpr double kUnitSlack = 1e-12;

struct SpecEnv {
  const SourceFile* file = nullptr;
  DiagnosticEngine* diags = nullptr;
  const SymbolTable* symbols = nullptr;
  JointLayout joints;
  std::map<std::string, ParsedOverride> overrides;  ///< by param name
  std::map<std::string, const SourceFile*> override_files;
  std::map<std::string, std::optional<ConstValue>> params;  ///< nullopt: failed or pending
  std::map<std::string, bool> params_in_progress;
  /// Extremum params: the answers known from earlier compile rounds (by name), and the
  /// requests this round adds (lang/compiler.cc answers them and compiles again).
  const std::map<std::string, ExtremumAnswer>* computed = nullptr;
  std::vector<ExtremumRequest> requests;
  /// The compile's work budget (`def f_k(x) = f_(k-1)(f_(k-1)(x))` expands 2^k calls): lower()
  /// steps taken by every Lowerer of this round, and whether the budget ran out (reported once;
  /// every later lower() then yields an error value at once). The guard (may be null;
  /// lang/compile_guard.h) is asked every kGuardEvery steps and stops the compile the same way.
  uint64_t lower_steps = 0;
  bool over_budget = false;
  const CompileGuard* guard = nullptr;
  /// Where a radian look-alike was warned about (a def body or fault family lowered many
  /// times warns once).
  std::set<uint32_t> radian_warnings;
  /// The parts of every angle_between(u, v) lowered (by its Dag and result node), for the
  /// comparison with a constant angle that lowerCompare rewrites (lower_cond.cc).
  std::map<std::pair<const Dag*, NodeId>, AngleParts> angles;
  /// The rotation columns of every frame(q, k) lowered: unit vectors (up to kUnitSlack).
  std::set<std::pair<const Dag*, std::array<NodeId, 3>>> unit_columns;
};

/// Most lower() steps one compile round may take, and most nodes one Dag may hold: far above
/// what a written spec needs, low enough to stop an exponential def expansion quickly.
inline constexpr uint64_t kMaxLowerSteps = 1000000;
inline constexpr std::size_t kMaxDagNodes = 1000000;

/// Values bound to local names (def parameters, loop variables, perf variables).
struct Bindings {
  const Bindings* parent = nullptr;
  std::vector<std::pair<std::string, Value>> values;
  const Value* find(const std::string& name) const;
};

/// Where an expression is being lowered, for the rules that depend on it.
struct LowerContext {
  bool allow_q = true;
  bool allow_t = true;
  bool allow_eq = false;       ///< `==` (faults only)
  const char* construct = "";  ///< "a param", "a fault", ... for messages
};

/// A boolean formula over literals h <= 0 (`not` already pushed to the literals).
struct CondTree {
  enum class Kind : uint8_t { kLiteral, kAnd, kOr, kTrue, kFalse };
  struct Node {
    Kind kind = Kind::kTrue;
    NodeId h = 0;                    ///< kLiteral
    SourceRange range;               ///< the constraint as written
    std::vector<uint32_t> children;  ///< kAnd / kOr
    /// kLiteral from `<` or `>` (or the negation of `<=`, `>=`): it holds where h < 0. Only an
    /// `if` condition reads it; constraints are closed sets (h <= 0).
    bool strict = false;
    Dim dim = Dim::kScalar;  ///< kLiteral: the unit of the margin (both sides', unified)
    /// kLiteral: an equivalent form of its sibling under an or (angle_between over the dot
    /// product), which reports leave out: the constraint as written is the sibling.
    bool alternative = false;
  };
  std::vector<Node> nodes;
  uint32_t add(Node n) {
    nodes.push_back(std::move(n));
    return static_cast<uint32_t>(nodes.size() - 1);
  }
};

class Lowerer {
 public:
  /// `base` restricts every expression this lowerer lowers (perf: no q, no t).
  Lowerer(SpecEnv& env, Dag& dag, LowerContext base = {});

  Value lower(const Expr& e, const Bindings* b, const LowerContext& ctx);
  /// Lowers a constraint into tree; returns its node, or nullopt after an error.
  std::optional<uint32_t> lowerCond(const Expr& e, const Bindings* b, const LowerContext& ctx,
                                    bool negate, CondTree* tree);
  /// Robustness of a tree node (h <= 0 iff it holds): literal h, and = max, or = min.
  NodeId robustness(const CondTree& tree, uint32_t node);
  /// An `if` condition's test: <= 0 exactly where the condition holds, strict literals
  /// strictly (h < 0), non-strict ones with h <= 0, and = max, or = min.
  NodeId conditionTest(const CondTree& tree, uint32_t node);

  /// The value of a param (computed on first use, --set applied), as a Value in this Dag.
  Value paramValue(const Symbol& sym);
  /// The value of a let (lowered once per Lowerer).
  Value letValue(const Symbol& sym);
  /// The joint vector q: one angle per robot joint (variables for the task joints, constant 0
  /// for the others).
  Value jointVector();
  /// A constant integer from a lowered scalar, or nullopt after reporting `what` at range.
  std::optional<long long> constantInteger(const Value& v, SourceRange range, const char* what);

  ValueOps& ops() { return ops_; }
  SpecEnv& env() { return env_; }
  Dag& dag() { return dag_; }
  Site site(const Expr& e);
  /// Registers (once per expression) the runtime::Origin of e: "file:line:col" and its text.
  uint32_t origin(const Expr& e);
  Value materialize(const ConstValue& c);

 private:
  Value lowerName(const Expr& e, const Bindings* b, const LowerContext& ctx);
  Value lowerNumber(const Expr& e);
  Value lowerBinary(const Expr& e, const Bindings* b, const LowerContext& ctx);
  Value lowerIndex(const Expr& e, const Bindings* b, const LowerContext& ctx);
  Value lowerVector(const Expr& e, const Bindings* b, const LowerContext& ctx);
  Value lowerIf(const Expr& e, const Bindings* b, const LowerContext& ctx);
  Value lowerCall(const Expr& e, const Bindings* b, const LowerContext& ctx);  // lower_call.cc
  // Built-ins (lang/lower_call.cc; geometry in lang/lower_geometry.cc): one lowering per
  // built-in, chosen by builtinLowering, given the call, its row and its lowered arguments
  // (their number already checked by the resolver).
  using BuiltinLowering = Value (Lowerer::*)(const Expr& e, const Builtin& fn,
                                             const std::vector<Value>& args);
  static BuiltinLowering builtinLowering(BuiltinId id);
  Value lowerBuiltin(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  /// max_over_q / min_over_q anywhere but as a param's whole value: an error.
  Value extremumOutsideParam(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  /// sin, cos, tan, asin, acos, atan, sqrt, exp, log, abs.
  Value lowerElementary(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  Value lowerAtan2(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  Value lowerMinMax(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  Value lowerNorm(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  Value lowerDot(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  Value lowerCross(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  /// x_of, y_of, z_of.
  Value lowerCoordinate(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  Value lowerRotation(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  Value lowerAxis(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  Value lowerAngleBetween(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  /// segment_distance(a, b, p), segments_distance(a, b, c, d).
  Value lowerGeometry(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  /// position(q), frame(q, k).
  Value lowerKinematics(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  /// Whether argument i has the kind; else an error naming `what` ("a vector").
  bool expectKind(const Expr& e, const Builtin& fn, const std::vector<Value>& args, std::size_t i,
                  Value::Kind kind, const char* what);
  /// Whether x (argument i) is not an angle; else an error.
  bool expectNotAngle(const Expr& e, const Builtin& fn, std::size_t i, Elem x);
  /// dot, cross: two vectors of one length (3 for cross); else an error.
  bool expectVectorPair(const Expr& e, const Builtin& fn, const std::vector<Value>& args);
  Value lowerDef(const Expr& e, const DefItem& def, std::vector<Value> args);  // lower_call.cc
  /// True if sym is a let this Lowerer has not lowered, or a param not computed yet (and
  /// neither is part of a reported cycle).
  bool isPending(const Symbol& sym) const;
  /// Lowers the pending params and lets that root's value needs (transitively, by name),
  /// dependencies first, without recursion.
  void lowerDependencies(const Symbol& root);
  std::optional<ConstValue> computeParam(const Symbol& sym);
  /// `param p = max_over_q(e)`: the answer of an earlier round, or a new request (nullopt).
  std::optional<ConstValue> computeExtremumParam(const Symbol& sym, bool overridden);
  std::optional<ConstValue> overrideValue(const Symbol& sym, const ConstValue* declared);
  std::optional<uint32_t> lowerCompare(const Expr& e, const Bindings* b, const LowerContext& ctx,
                                       bool negate, CondTree* tree);
  /// For `angle_between(u, v) <= c` (or `>=`) with a constant c in [0, pi], the h of the
  /// equivalent literal over u . v (lower_cond.cc); nullopt when x - y is not of that form.
  std::optional<NodeId> angleLiteral(const Elem& x, const Elem& y, uint32_t origin);
  /// Warns at `at` when a plain number compared with an angle looks like radians (1.57).
  void warnRadianLookAlike(const Elem& angle, const Elem& plain, const Expr& at);
  void error(SourceRange r, std::string message);

  SpecEnv& env_;
  Dag& dag_;
  LowerContext base_;
  ValueOps ops_;
  std::map<std::string, std::optional<Value>> lets_;  ///< nullopt: in progress
  /// Reports the exhausted budget at the outermost def call being expanded (or at e).
  void overBudget(const Expr& e, bool nodes);

  std::map<const Expr*, uint32_t> origins_;
  int def_depth_ = 0;
  const Expr* outer_call_ = nullptr;  ///< the def call at depth 0 while one is expanded
};

/// True if e is a call of max_over_q or min_over_q (the built-ins of param values only).
bool isExtremumCall(const Expr& e);
/// True if every element of v is a constant node.
bool isConstantValue(const Dag& dag, const Value& v);
/// A constant Value as a ConstValue (v must be constant).
ConstValue toConst(const Dag& dag, const Value& v);

}  // namespace lc::lang
