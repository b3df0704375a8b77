// The spec's blocks other than faults: robot, joints, settings, grid, task, perf, paths,
// baseline, output.

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include "lang/kinematics.h"
#include "lang/robot_model_file.h"
#include "lang/spec_builder.h"
#include "lang/time_reduction.h"

namespace lc::lang {
namespace {

constexpr double kPi = std::numbers::pi;

/// An angle in radians as degrees for messages, rounded to 1e-9 deg (so -170deg read from a
/// YAML in degrees prints as -170, not -170.00000000000003).
std::string degreesText(double rad) {
  return formatNumber(std::round(rad * 180 / kPi * 1e9) / 1e9 + 0.0) + "deg";
}

std::string joinedNumbers(const std::vector<int>& robot_of_task) {
  std::string out;
  for (std::size_t i = 0; i < robot_of_task.size(); ++i) {
    out += (i ? ", " : "") + std::to_string(robot_of_task[i] + 1);
  }
  return out;
}

}  // namespace

template <typename T>
std::vector<const T*> SpecBuilder::itemsOf(const char* keyword, bool at_most_one) {
  std::vector<const T*> out;
  const Item* first = nullptr;
  for (const Item& item : ast_.items) {
    const T* node = std::get_if<T>(&item.node);
    if (!node) continue;
    if (at_most_one && first) {
      error(item.keyword, std::string("a spec has at most one '") + keyword + "'");
      note(first->keyword, std::string("first '") + keyword + "' here");
      continue;
    }
    first = first ? first : &item;
    out.push_back(node);
  }
  return out;
}

bool SpecBuilder::checkKey(const Setting& s, const std::vector<std::string>& keys,
                           const char* block, std::vector<const Setting*>* seen) {
  if (std::find(keys.begin(), keys.end(), s.key.text) == keys.end()) {
    const std::string guess = closestName(s.key.text, keys);
    std::string list;
    for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
    error(s.key.range, std::string("unknown ") + block + " setting '" + s.key.text + "'" +
                           (guess.empty() ? " (the settings are " + list + ")"
                                          : "; did you mean '" + guess + "'?"));
    return false;
  }
  for (const Setting* other : *seen) {
    if (other->key.text == s.key.text) {
      error(s.key.range, "'" + s.key.text + "' is set twice");
      note(other->key.range, "first set here");
      return false;
    }
  }
  seen->push_back(&s);
  return true;
}

Value SpecBuilder::lowerSettingValue(const Setting& s, const char* construct) {
  LowerContext ctx;
  ctx.allow_q = ctx.allow_t = false;
  ctx.construct = construct;
  return lowerer_->lower(*s.value, nullptr, ctx);
}

std::optional<double> SpecBuilder::constantSetting(const Setting& s, const char* construct) {
  return constantValue(s, lowerSettingValue(s, construct));
}

std::optional<double> SpecBuilder::constantValue(const Setting& s, const Value& v) {
  if (!v.ok()) return std::nullopt;
  double x = 0;
  if (!v.isScalar() || !dag_.isConstant(v.elem().node, &x)) {
    settingError(s, "'" + s.key.text + "' must be a constant number, got " +
                              (v.isScalar() ? "an expression that depends on the joints"
                                            : v.shapePhrase()));
    return std::nullopt;
  }
  if (v.elem().dim == Dim::kAngle || v.elem().dim == Dim::kLength) {
    settingError(s, "'" + s.key.text + "' is a plain number, not " +
                              dimPhrase(v.elem().dim));
    return std::nullopt;
  }
  return x;
}

std::optional<double> SpecBuilder::constantAngleSetting(const Setting& s, const char* construct,
                                                        const char* kind) {
  const Value v = lowerSettingValue(s, construct);
  if (!v.ok()) return std::nullopt;
  double x = 0;
  if (!v.isScalar() || !dag_.isConstant(v.elem().node) ||
      (v.elem().dim != Dim::kAngle && v.elem().dim != Dim::kFree)) {
    settingError(s, "'" + s.key.text + "' must be a constant " + kind + ", got " +
                        (v.isScalar() ? std::string(dimPhrase(v.elem().dim)) : v.shapePhrase()));
    return std::nullopt;
  }
  dag_.isConstant(lowerer_->ops().withDim(v.elem(), Dim::kAngle).node, &x);
  if (!std::isfinite(x)) {
    settingError(s, "'" + s.key.text + "' must be a finite angle, got " + formatNumber(x));
    return std::nullopt;
  }
  return x;
}

std::optional<bool> SpecBuilder::boolSetting(const Setting& s) {
  if (s.value->kind == ExprKind::kBool) return s.value->boolean;
  settingError(s, "'" + s.key.text + "' must be true or false");
  return std::nullopt;
}

void SpecBuilder::lowerRobot() {
  const auto robots = itemsOf<RobotItem>("robot", true);
  if (robots.empty()) return;
  const RobotItem& r = *robots[0];
  std::filesystem::path path(r.path);
  if (path.is_relative() && !spec_dir_.empty()) path = std::filesystem::path(spec_dir_) / path;
  const std::string resolved = path.lexically_normal().string();
  env_.joints.robot_failed = true;  // until the model has loaded
  if (!options_.robot_root.empty()) {
    if (const std::string why = robotPathOutsideRoot(resolved, options_.robot_root); !why.empty()) {
      error(r.path_range, "robot model '" + r.path + "' may not be read: " + why);
      return;
    }
  }
  // Looked at, not opened: opening a FIFO would wait for a writer forever.
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(resolved, ec);
  if (ec || !std::filesystem::exists(st)) {
    error(r.path_range, "cannot open robot model '" + r.path + "' (looked for " + resolved +
                            "; a robot path is relative to the spec's folder)");
    return;
  }
  if (!std::filesystem::is_regular_file(st)) {
    error(r.path_range, "robot model '" + r.path + "' is not a regular file (" + resolved +
                            (std::filesystem::is_directory(st) ? " is a folder)"
                             : std::filesystem::is_fifo(st)    ? " is a FIFO)"
                                                               : " is a device or socket)"));
    return;
  }
  result_.files.push_back(std::make_unique<SourceFile>(resolved, ""));
  SourceFile* model_file = result_.files.back().get();
  if (isUrdfPath(r.path)) {
    UrdfChainOptions chain;
    if (!urdfOptions(r, &chain)) return;
    if (options_.guard) chain.guard = &options_.guard;
    has_robot_ = loadUrdfModel(resolved, chain, model_file, diags_, &robot_);
  } else {
    if (!r.options.empty()) {
      error(r.options[0].key.range, "'" + r.options[0].key.text + "' selects the chain of a "
                                    "URDF robot (a file ending in .urdf); a robot YAML is one "
                                    "chain already");
      return;
    }
    has_robot_ = loadRobotModel(resolved, model_file, diags_, &robot_);
  }
  robot_text_ = model_file->text();
  if (!has_robot_) {
    // An error about the chain options is already at the spec's robot item.
    const auto& all = diags_.all();
    if (all.empty() || all.back().file != &file_) note(r.path_range, "robot model named here");
    return;
  }
  env_.joints.robot_failed = false;
  spec_.robot_name = robot_.name.empty() ? r.name.text : robot_.name;
}

bool SpecBuilder::urdfOptions(const RobotItem& r, UrdfChainOptions* out) {
  std::vector<const Setting*> seen;
  bool ok = true;
  out->spec = &file_;
  out->at = r.path_range;
  for (const Setting& s : r.options) {
    if (!checkKey(s, {"base", "tip"}, "robot", &seen)) {
      ok = false;
      continue;
    }
    if (s.value->kind != ExprKind::kString || s.value->text.empty()) {
      settingError(s, "'" + s.key.text + "' must be a link name in quotes, as in " + s.key.text +
                          " = \"" + (s.key.text == "base" ? "base_link" : "tool0") + "\"");
      ok = false;
      continue;
    }
    (s.key.text == "base" ? out->base : out->tip) = s.value->text;
    (s.key.text == "base" ? out->base_range : out->tip_range) = s.value->range;
  }
  return ok;
}

void SpecBuilder::lowerJoints() {
  JointLayout& layout = env_.joints;
  layout.robot = has_robot_ ? &robot_ : nullptr;
  const auto items = itemsOf<JointsItem>("joints", true);
  const int n_robot = has_robot_ ? static_cast<int>(robot_.joints.size()) : 0;
  std::vector<int> listed;  // 1-based robot joint numbers
  if (items.empty()) {
    if (!has_robot_) {
      if (!diags_.hasErrors()) {
        error({0, 0}, "the spec declares no joints: add `robot NAME = \"file.yaml\"` or "
                      "`joints 1..n`");
      }
      return;
    }
    for (int j = 1; j <= n_robot; ++j) listed.push_back(j);
  }
  std::vector<std::string> names;
  for (const RobotJoint& j : robot_.joints) names.push_back(j.name);
  auto add = [&](long long j, SourceRange range) {
    if (j < 1 || (has_robot_ && j > n_robot) || j > runtime::kMaxJoints) {
      const std::string shown = j >= 1000000000 ? std::string(file_.slice(range)) : std::to_string(j);
      error(range, "joint " + shown + " does not exist" +
                       (has_robot_ ? ": the robot has joints 1.." + std::to_string(n_robot)
                                   : " (joints are numbered from 1, at most " +
                                         std::to_string(runtime::kMaxJoints) + ")"));
      return;
    }
    if (std::find(listed.begin(), listed.end(), j) != listed.end()) {
      error(range, "joint " + std::to_string(j) + " is listed twice");
      return;
    }
    listed.push_back(static_cast<int>(j));
  };
  auto number = [&](const Expr& e) -> std::optional<long long> {
    if (e.kind == ExprKind::kNumber && e.is_integer) {
      // Clamped before the conversion (a 34-digit joint number is not a long long); add()
      // then says the joint does not exist. Found by the frontend fuzzer.
      return static_cast<long long>(std::min(e.number, 1e9));
    }
    if (e.kind == ExprKind::kName && has_robot_) {
      const auto it = std::find(names.begin(), names.end(), e.text);
      if (it != names.end()) return (it - names.begin()) + 1;
      const std::string guess = closestName(e.text, names);
      error(e.range, "the robot has no joint '" + e.text + "'" +
                         (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
      return std::nullopt;
    }
    if (e.kind != ExprKind::kError) {
      error(e.range, "a joint is written as its number (1..n) or, with a robot, its name");
    }
    return std::nullopt;
  };
  for (const JointsItem* item : items) {
    for (const ExprPtr& entry : item->entries) {
      if (entry->kind != ExprKind::kRange) {
        if (const auto j = number(*entry)) add(*j, entry->range);
        continue;
      }
      const auto lo = number(entry->arg(0)), hi = number(entry->arg(1));
      if (!lo || !hi) continue;
      if (*lo > *hi) error(entry->range, "empty joint range (" + std::to_string(*lo) + " > " +
                                             std::to_string(*hi) + ")");
      for (long long j = *lo; j <= *hi && j - *lo <= runtime::kMaxJoints; ++j) {
        add(j, entry->range);
      }
    }
  }
  std::sort(listed.begin(), listed.end());
  layout.robot_joints = has_robot_ ? n_robot : (listed.empty() ? 0 : listed.back());
  layout.task_of_robot.assign(static_cast<std::size_t>(layout.robot_joints), -1);
  for (int j : listed) {
    layout.task_of_robot[j - 1] = static_cast<int>(layout.robot_of_task.size());
    layout.robot_of_task.push_back(j - 1);
    runtime::JointSpec js{"q[" + std::to_string(j) + "]", j - 1, -kPi, kPi};
    if (has_robot_) {
      const RobotJoint& rj = robot_.joints[j - 1];
      js = {rj.name.empty() ? js.name : rj.name, j - 1, rj.min, rj.max, rj.continuous};
    }
    spec_.joints.push_back(js);
  }
}

void SpecBuilder::lowerSettings() {
  std::vector<const Setting*> seen;
  for (const SettingsItem* item : itemsOf<SettingsItem>("settings", true)) {
    for (const Setting& s : item->settings) {
      if (!checkKey(s, {"horizon", "goal_tol", "joint_limits", "longevity", "goal",
                        "distance_scale", "reproduces"},
                    "settings", &seen)) {
        continue;
      }
      if (s.key.text == "goal" || s.key.text == "distance_scale" || s.key.text == "reproduces") {
        continue;  // lowerReport, after the params they may name
      }
      if (s.key.text == "joint_limits") {
        if (const auto b = boolSetting(s)) joint_limits_ = *b;
        continue;
      }
      if (s.key.text == "longevity") {  // docs/semantics.md 5: which L the paths use
        const std::string word = s.value->kind == ExprKind::kName ? s.value->text : "";
        if (word == "paper" || word == "guaranteed") {
          spec_.longevity =
              word == "paper" ? runtime::Longevity::kPaper : runtime::Longevity::kGuaranteed;
        } else {
          const std::string guess = word.empty() ? "" : closestName(word, {"paper", "guaranteed"});
          settingError(s, "longevity must be 'paper' or 'guaranteed'" +
                              (guess.empty() ? std::string() : "; did you mean '" + guess + "'?"));
        }
        continue;
      }
      const auto v = constantSetting(s, "a setting");
      if (!v) continue;
      if (!(*v > 0) || !std::isfinite(*v) || (s.key.text == "goal_tol" && *v >= 1)) {
        settingError(s, "'" + s.key.text + "' must be " +
                                  (s.key.text == "goal_tol" ? "in (0, 1)" : "> 0") + ", got " +
                                  formatNumber(*v));
        continue;
      }
      (s.key.text == "horizon" ? spec_.horizon : spec_.goal_tol) = *v;
    }
  }
  spec_.joint_limits = joint_limits_;
  if (!joint_limits_) {
    // Without joint limits the lattice covers one turn of every joint.
    for (runtime::JointSpec& j : spec_.joints) {
      j.lo = -kPi;
      j.hi = kPi;
    }
  }
}

void SpecBuilder::lowerGrid() {
  std::vector<const Setting*> seen;
  for (const GridItem* item : itemsOf<GridItem>("grid", true)) {
    for (const Setting& s : item->settings) {
      if (!checkKey(s, {"n_d", "n_t", "origin", "containment", "split_depth"}, "grid", &seen)) {
        continue;
      }
      const std::string& key = s.key.text;
      if (key == "containment") {
        const std::vector<std::string> modes = {"fast", "certified"};
        const std::string word = s.value->kind == ExprKind::kName ? s.value->text : "";
        if (word == "fast" || word == "certified") {
          spec_.grid.containment =
              word == "fast" ? runtime::ContainmentMode::kFast : runtime::ContainmentMode::kCertified;
        } else {
          const std::string guess = word.empty() ? "" : closestName(word, modes);
          settingError(s, "containment must be 'fast' or 'certified'" +
                                    (guess.empty() ? std::string() : "; did you mean '" + guess + "'?"));
        }
        continue;
      }
      if (key == "origin") {
        const auto angle = constantAngleSetting(s, "a grid setting", "angle (e.g. -180deg)");
        if (!angle) continue;
        const double x = *angle;
        // Every origin has an equivalent within one turn (the lattice repeats every cell);
        // far ones only lose precision (1e17deg gave 0 cells; issue 16).
        if (!(std::abs(x) <= 2 * kPi * (1 + 1e-12))) {
          settingError(s, "'origin' must be within one turn (-360deg to 360deg), got " +
                              formatNumber(x * 180 / kPi) + "deg");
          continue;
        }
        spec_.grid.origin = x;
        continue;
      }
      const Value value = lowerSettingValue(s, "a grid setting");
      if (key == "n_d" && lowerNdList(s, value)) continue;
      const auto v = constantValue(s, value);
      if (!v) continue;
      const bool is_nd = key == "n_d", is_nt = key == "n_t";
      const double lo = is_nd || is_nt ? 1 : 0, hi = is_nd ? kMaxNd : is_nt ? 10000 : 30;
      if (*v != std::floor(*v) || *v < lo || *v > hi) {
        settingError(s, "'" + key + "' must be an integer " +
                                  (is_nd   ? "from 1 to 100000 (cells per 360 deg)"
                                   : is_nt ? "from 1 to 10000 (time slices of [0, T])"
                                           : "from 0 to 30 (bisection depth)") +
                                  ", got " + formatNumber(*v));
        continue;
      }
      if (is_nt) {
        spec_.grid.n_t = static_cast<int>(*v);
        spec_.time.reason_where = file_.where(s.key.range.begin);
        continue;
      }
      (is_nd ? spec_.grid.n_d : spec_.grid.split_depth) = static_cast<int>(*v);
    }
  }
  if (set_n_d_) {  // `--set n_d=..` on a spec without a param n_d (checkOverrideNames)
    spec_.grid.n_d = set_n_d_->size() == 1 && !set_n_d_list_ ? (*set_n_d_)[0] : 0;
    spec_.grid.n_d_joints = set_n_d_list_ ? *set_n_d_ : std::vector<int>{};
  }
}

std::string SpecBuilder::ndValueError(double v, int joint) const {
  if (v == std::floor(v) && v >= 1 && v <= kMaxNd) return "";
  return (joint < 0 ? std::string("'n_d' must be an integer from 1 to 100000 (cells per 360 deg)")
                    : "n_d[" + std::to_string(joint + 1) +
                          "] must be an integer from 1 to 100000 (cells per 360 deg of joint '" +
                          spec_.joints[joint].name + "')") +
         ", got " + formatNumber(v);
}

std::string SpecBuilder::ndCountError(std::size_t values) const {
  if (values == spec_.joints.size()) return "";
  std::string names;
  for (const runtime::JointSpec& j : spec_.joints) names += (names.empty() ? "" : ", ") + j.name;
  return "'n_d' gives " + std::to_string(values) + " value" + (values == 1 ? "" : "s") +
         " but the spec has " + std::to_string(spec_.joints.size()) + " task joint" +
         (spec_.joints.size() == 1 ? "" : "s") + " (" + names +
         "): give one n_d per task joint, or one number for all";
}

// `n_d = [20, 20, 12]`: cells per 360 deg of each task joint (docs/semantics.md 3). False when
// the value is not a list (the scalar path handles it); true once handled, errors included.
bool SpecBuilder::lowerNdList(const Setting& s, const Value& v) {
  if (!v.ok() || v.isScalar()) return false;  // a scalar (or its error) goes the common way
  if (!v.isVector()) {
    settingError(s, "'n_d' must be an integer or a vector of integers (one per task joint, e.g. "
                    "[20, 20, 12]), got " + v.shapePhrase());
    return true;
  }
  if (const std::string e = ndCountError(v.size()); !e.empty()) {
    settingError(s, e);
    return true;
  }
  // Errors at the element when the value is written as a literal vector.
  const bool literal = s.value->kind == ExprKind::kVector && s.value->args.size() == v.size();
  std::vector<int> n_d;
  bool ok = true;
  for (std::size_t j = 0; j < v.size(); ++j) {
    const Elem& e = v.elems[j];
    auto report = [&](const std::string& message) {
      ok = false;
      if (literal) {
        error(s.value->arg(j).range, message);
      } else {
        settingError(s, message);
      }
    };
    double x = 0;
    if (!dag_.isConstant(e.node, &x)) {
      report("n_d[" + std::to_string(j + 1) + "] must be a constant number");
    } else if (e.dim == Dim::kAngle || e.dim == Dim::kLength) {
      report("n_d[" + std::to_string(j + 1) + "] is a plain number (cells per 360 deg), not " +
             dimPhrase(e.dim));
    } else if (const std::string bad = ndValueError(x, static_cast<int>(j)); !bad.empty()) {
      report(bad);
    } else {
      n_d.push_back(static_cast<int>(x));
    }
  }
  if (ok) {
    spec_.grid.n_d = 0;
    spec_.grid.n_d_joints = std::move(n_d);
  }
  return true;
}

void SpecBuilder::lowerTask() {
  const auto tasks = itemsOf<TaskItem>("task", false);
  if (tasks.empty()) {
    if (!diags_.hasErrors()) error({0, 0}, "the spec has no task: add `task { constraints }`");
    return;
  }
  if (env_.joints.taskCount() == 0) return;  // reported by lowerJoints
  for (const Item& item : ast_.items) {
    const auto* task = std::get_if<TaskItem>(&item.node);
    if (task && task->constraints.empty()) {
      diags_.warning(&file_, item.keyword, "this task has no constraints: every configuration "
                                           "within the joint limits satisfies it");
    }
  }
  CondTree tree;
  CondTree::Node all{CondTree::Kind::kAnd, 0, {}, {}};
  LowerContext ctx;
  ctx.construct = "the task";
  const int errors_before = diags_.errorCount();
  bool ok = true;
  for (const TaskItem* task : tasks) {
    for (const ExprPtr& c : task->constraints) {
      const auto n = lowerer_->lowerCond(*c, nullptr, ctx, false, &tree);
      ok = ok && n.has_value();
      if (n) all.children.push_back(*n);
    }
  }
  // After an error inside a constraint (1/0, a unit mismatch) its value is a stand-in: do not
  // reduce it (that would warn about constant stand-ins).
  if (!ok || diags_.errorCount() > errors_before) return;
  if (all.children.empty()) all.kind = CondTree::Kind::kTrue;
  const uint32_t root = tree.add(std::move(all));
  task_root_ = simplifyCond(dag_, tree, root, lowerer_->ops(), &task_tree_);
  task_lowered_ = true;
  task_ok_ = true;  // faults may add their literals to the tape
}

// docs/semantics.md 9 "When": time-extended when a task literal uses t other than as a progress
// constraint, when a fault uses t at all (faults have no time-free reduction), or when n_t is
// set (grid or --set). The first reason found is kept for `lcrun check`.
void SpecBuilder::decideTimeMode() {
  runtime::TimeSpec& time = spec_.time;
  const uint32_t t_var = env_.joints.timeVar();
  if (task_lowered_) {
    for (const CondTree::Node& n : task_tree_.nodes) {
      if (n.kind != CondTree::Kind::kLiteral || !dag_.dependsOn(n.h, t_var)) continue;
      const auto lin = linearInTime(dag_, n.h, t_var);
      if (lin && lin->slope > 0) continue;  // progress: the time-free reduction handles it
      time.extended = true;
      time.reason = "the task's '" + std::string(file_.slice(n.range)) + "' " +
                    (lin ? "bounds t from below" : "uses t other than as a progress constraint");
      time.reason_where = file_.where(n.range.begin);
      break;
    }
  }
  if (!time.extended && !fault_time_reason_.empty()) {
    time.extended = true;
    time.reason = fault_time_reason_;
    time.reason_where = fault_time_where_;
  }
  if (!time.extended && set_n_t_) {
    time.extended = true;
    time.reason = "--set n_t=" + std::to_string(*set_n_t_);
    time.reason_where = "--set";
  } else if (!time.extended && spec_.grid.n_t > 0) {
    time.extended = true;
    time.reason = "the grid sets n_t = " + std::to_string(spec_.grid.n_t);
  }
  if (set_n_t_) spec_.grid.n_t = *set_n_t_;
  if (!time.extended) time.reason_where.clear();
  // Decision (docs/semantics.md 9): n_t defaults to n_d; for a per-joint n_d, to the largest
  // (the time axis as finely cut as the finest joint).
  time.n_t = time.extended ? (spec_.grid.n_t > 0 ? spec_.grid.n_t : spec_.grid.maxCellsPerTurn())
                           : 0;
}

// The task's outputs: the time-free reduction (util, phi at t = 0) or, time-extended, phi of
// G(q, t) with t kept as a tape variable (util has no closed form there: a NaN output).
void SpecBuilder::finishTask() {
  if (!task_lowered_) return;
  if (spec_.time.extended) {
    spec_.util_output = addOutput(dag_.constant(std::numeric_limits<double>::quiet_NaN()), "util");
    spec_.phi_output = addOutput(lowerer_->robustness(task_tree_, task_root_), "phi");
  } else {
    TimeReduction tr;
    if (!reduceTime(dag_, &task_tree_, task_root_, env_.joints.timeVar(), spec_.horizon,
                    lowerer_->ops(), &tr)) {
      task_ok_ = false;
      return;
    }
    spec_.util_output = addOutput(tr.util, "util");
    spec_.phi_output = addOutput(tr.phi, "phi");
  }
  spec_.task = buildFormula(task_tree_, task_root_, "task");
  if (has_robot_) {
    const Value q = lowerer_->jointVector();
    std::vector<NodeId> angles;
    for (const Elem& e : q.elems) angles.push_back(e.node);
    const auto p = lowerPosition(dag_, robot_, angles);
    spec_.position_output = addOutput(p[0], "position.x");
    addOutput(p[1], "position.y");
    addOutput(p[2], "position.z");
    // The origins of frames 0..n (frame(q, k)[1..3, 4]) for the arm picture's stick figure.
    const char* axis[3] = {"x", "y", "z"};
    for (int k = 0; k <= static_cast<int>(robot_.joints.size()); ++k) {
      const FrameNodes f = lowerFrame(dag_, robot_, angles, k);
      for (int r = 0; r < 3; ++r) {
        frame_outputs_.push_back(f[static_cast<std::size_t>(4 * r + 3)]);
        frame_names_.push_back("frame[" + std::to_string(k) + "]." + axis[r]);
      }
    }
  }
}

void SpecBuilder::lowerPerf() {
  // Default (eq. 15): perf = Lw if Lw < 1 (decided with goal_tol), else 1 + util_lo.
  // Time-extended (docs/semantics.md 9): perf = Lw; the tape has two more variables, t_lo, t_hi.
  const bool timed = spec_.time.extended;
  Dag dag;
  const NodeId lw = dag.variable(0), util_lo = dag.variable(1), util_hi = dag.variable(2);
  NodeId perf = timed ? lw
                      : dag.select(dag.binary(runtime::Op::kSub,
                                              dag.constant(1 - spec_.goal_tol), lw),
                                   dag.binary(runtime::Op::kAdd, dag.constant(1), util_lo), lw);
  spec_.perf.is_default = true;
  const auto items = itemsOf<PerfItem>("perf", true);
  if (!items.empty()) {
    Lowerer lowerer(env_, dag, LowerContext{false, false, false, "perf"});
    Bindings vars;
    vars.values = {{"Lw", Value::scalar({lw, Dim::kScalar})},
                   {"util", Value::scalar({util_lo, Dim::kScalar})},
                   {"util_lo", Value::scalar({util_lo, Dim::kScalar})},
                   {"util_hi", Value::scalar({util_hi, Dim::kScalar})}};
    vars.values.push_back({"t_lo", Value::scalar({dag.variable(3), Dim::kScalar})});
    vars.values.push_back({"t_hi", Value::scalar({dag.variable(4), Dim::kScalar})});
    const Expr& e = *items[0]->value;
    const Value v = lowerer.lower(e, &vars, LowerContext{false, false, false, "perf"});
    if (!v.ok()) return;
    if (!v.isScalar()) {
      error(e.range, "perf must be a scalar, got " + v.shapePhrase());
      return;
    }
    perf = v.elem().node;
    if (!timed && (dag.dependsOn(perf, 3) || dag.dependsOn(perf, 4))) {
      error(e.range, "perf uses t_lo or t_hi, the time interval of a space-time cell, but this "
                     "spec is time-free (set n_t to run it time-extended, docs/semantics.md section 9)");
      return;
    }
    spec_.perf.is_default = false;
    spec_.perf.where = file_.where(e.range.begin);
  }
  const std::vector<std::string> out_names = {"perf"};
  std::vector<std::string> var_names = {"Lw", "util_lo", "util_hi"};
  if (timed) var_names.insert(var_names.end(), {"t_lo", "t_hi"});
  spec_.perf.tape = dag.emit(std::span<const NodeId>(&perf, 1), out_names,
                             static_cast<uint32_t>(var_names.size()), var_names);
}

void SpecBuilder::lowerPaths() {
  std::vector<const PathItem*> seen;
  for (const PathItem* p : itemsOf<PathItem>("path", false)) {
    const auto dup = std::find_if(seen.begin(), seen.end(),
                                  [&](const PathItem* o) { return o->name.text == p->name.text; });
    if (dup != seen.end()) {
      error(p->name.range, "path '" + p->name.text + "' is declared twice");
      note((*dup)->name.range, "first declared here");
      continue;
    }
    seen.push_back(p);
    runtime::PathSpec path{p->name.text, {}, 2.0, file_.where(p->name.range.begin),
                           {}, {}};
    const auto start =
        constantAngles(*p->start, "the start of path '" + p->name.text + "'", "a path start");
    const bool ok = start.has_value();
    if (ok) {
      path.start = *start;
      wrapContinuous(&path.start);
      warnOutsideLattice(*p->start, path.start, "the start of path '" + p->name.text + "'");
    }
    // `to [..]` (docs/semantics.md 6): V0 is the inside cell holding the end, so the end must lie
    // in the lattice; whether its cell is inside is known after the decomposition.
    bool end_ok = true;
    if (p->end) {
      const std::string what = "the end of path '" + p->name.text + "'";
      auto end = constantAngles(*p->end, what, "a path end");
      if (end) wrapContinuous(&*end);
      end_ok = end && warnOutsideLattice(*p->end, *end, what, true);
      if (end_ok && spec_.time.extended) {
        error(p->end->range, what + " is named, but this spec is time-extended (" +
                                 spec_.time.reason + "), whose FT path goes to the latest slice "
                                 "it can reach (docs/semantics.md 9); a named end is for "
                                 "time-free specs");
        end_ok = false;
      }
      if (end_ok) {
        path.end = *end;
        path.end_where = file_.where(p->end->range.begin);
      }
    }
    std::vector<const Setting*> keys;
    for (const Setting& s : p->options) {
      if (!checkKey(s, {"snap_max", "max_speed", "sample_rate"}, "path", &keys)) continue;
      if (spec_.time.extended && s.key.text != "snap_max") {
        diags_.warning(&file_, s.key.range,
                       "'" + s.key.text + "' is not used: this spec is time-extended (" +
                           spec_.time.reason + "), and trajectory files are written for "
                           "time-free specs only (docs/trajectories.md)");
      }
      if (s.key.text == "max_speed") {
        // docs/trajectories.md: an angle per second of trajectory time.
        const auto v = constantAngleSetting(s, "a path setting",
                                            "angle per second of trajectory time (e.g. 45deg)");
        if (v && !(*v > 0)) {
          settingError(s, "'max_speed' must be > 0 (a joint speed, deg per second), got " +
                              degreesText(*v));
        } else if (v) {
          path.max_speed = *v;
        }
        continue;
      }
      const auto x = constantSetting(s, "a path setting");
      if (s.key.text == "sample_rate") {
        if (x && (!(*x > 0) || !std::isfinite(*x) || *x > 1000)) {
          settingError(s, "'sample_rate' must be in (0, 1000] (samples per second of trajectory "
                          "time), got " + formatNumber(*x));
        } else if (x) {
          path.sample_rate = *x;
        }
        continue;
      }
      if (x && (!(*x > 0) || !std::isfinite(*x))) {
        settingError(s, "'snap_max' must be > 0 (cell widths), got " + formatNumber(*x));
      } else if (x) {
        path.snap_max_cells = *x;
      }
    }
    if (ok && end_ok) spec_.paths.push_back(std::move(path));
  }
}

std::optional<std::vector<double>> SpecBuilder::constantAngles(const Expr& e,
                                                               const std::string& what,
                                                               const char* construct) {
  const int n = env_.joints.taskCount();
  LowerContext ctx{false, false, false, construct};
  const Value v = lowerer_->lower(e, nullptr, ctx);
  if (!v.ok()) return std::nullopt;
  if (!v.isVector() || static_cast<int>(v.rows) != n || !isConstantValue(dag_, v)) {
    error(e.range, what + " must be a constant vector of " + std::to_string(n) +
                       " angles, one per task joint (" +
                       joinedNumbers(env_.joints.robot_of_task) + "), got " +
                       (isConstantValue(dag_, v) ? v.shapePhrase() : "an expression of the joints"));
    return std::nullopt;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Elem& el = v.elems[i];
    if (el.dim != Dim::kAngle && el.dim != Dim::kFree) {
      error(e.range, what + " is made of angles, but element " + std::to_string(i + 1) +
                         " is " + dimPhrase(el.dim));
      return std::nullopt;
    }
    double x = 0;
    dag_.isConstant(lowerer_->ops().withDim(el, Dim::kAngle).node, &x);
    out.push_back(x);
  }
  return out;
}

void SpecBuilder::wrapContinuous(std::vector<double>* angles) const {
  for (std::size_t i = 0; i < angles->size() && i < spec_.joints.size(); ++i) {
    double& x = (*angles)[i];
    if (!spec_.joints[i].continuous || !std::isfinite(x) || (x >= -kPi && x < kPi)) continue;
    x -= 2 * kPi * std::floor((x + kPi) / (2 * kPi));
  }
}

bool SpecBuilder::warnOutsideLattice(const Expr& e, const std::vector<double>& angles,
                                     const std::string& what, bool is_error) {
  bool inside = true;
  for (std::size_t i = 0; i < angles.size() && i < spec_.joints.size(); ++i) {
    const runtime::JointSpec& j = spec_.joints[i];
    const double x = angles[i];
    if (x >= j.lo - 1e-12 && x <= j.hi + 1e-12) continue;
    inside = false;
    const bool literal = e.kind == ExprKind::kVector && e.args.size() == angles.size();
    const std::string named = "q[" + std::to_string(j.robot_index + 1) + "]";
    std::string message = what + " is outside the " +
                          (joint_limits_ ? "joint limits: " : "lattice: ") +
                          (j.name == named ? named : "joint '" + j.name + "' (" + named + ")") +
                          " is at " + degreesText(x) +
                          (joint_limits_ ? ", its limits are " : ", the lattice spans ") +
                          degreesText(j.lo) + " to " + degreesText(j.hi) +
                          (joint_limits_ ? "" : " (joint_limits = false)");
    const SourceRange at = literal ? e.arg(i).range : e.range;
    if (is_error) {
      diags_.error(&file_, at, std::move(message));
    } else {
      diags_.warning(&file_, at, std::move(message));
    }
  }
  return inside;
}

void SpecBuilder::lowerBaseline() {
  for (const BaselineItem* b : itemsOf<BaselineItem>("baseline", true)) {
    if (b->method.text == "joint_interpolated") {
      spec_.baseline = {true, {}, file_.where(b->method.range.begin)};
      if (b->target) {
        const auto target =
            constantAngles(*b->target, "the baseline's target", "a baseline target");
        if (target) {
          spec_.baseline.target = *target;
          wrapContinuous(&spec_.baseline.target);
          warnOutsideLattice(*b->target, *target, "the baseline's target");
        }
      }
      continue;
    }
    const std::string guess = closestName(b->method.text, {"joint_interpolated"});
    error(b->method.range, "unknown baseline '" + b->method.text + "'" +
                               (guess.empty() ? " (the baseline lcrun knows is joint_interpolated)"
                                              : "; did you mean '" + guess + "'?"));
  }
}

/// settings { goal = [x, y, z], distance_scale = d, reproduces = paper_section5 }: what the
/// reports use (docs/language.md); lowered after the params the first two usually name.
void SpecBuilder::lowerReport() {
  for (const SettingsItem* item : itemsOf<SettingsItem>("settings", true)) {
    for (const Setting& s : item->settings) {
      const std::string& key = s.key.text;
      if (key == "reproduces") {
        const std::string word = s.value->kind == ExprKind::kName ? s.value->text : "";
        if (word == "paper_section5") {
          spec_.report.reproduces = runtime::Reproduction::kPaperSection5;
          spec_.report.reproduces_where = file_.where(s.key.range.begin);
        } else {
          const std::string guess = word.empty() ? "" : closestName(word, {"paper_section5"});
          settingError(s, "reproduces must be 'paper_section5' (Ralph & Pai's Puma 560 "
                          "experiment)" +
                              (guess.empty() ? std::string() : "; did you mean '" + guess + "'?"));
        }
        continue;
      }
      if (key != "goal" && key != "distance_scale") continue;
      LowerContext ctx;
      ctx.allow_q = ctx.allow_t = false;
      ctx.construct = "a setting";
      const Value v = lowerer_->lower(*s.value, nullptr, ctx);
      if (!v.ok()) continue;  // reported, or waits for a computed param (next round)
      const bool point = key == "goal";
      const std::size_t want = point ? 3 : 1;
      std::array<double, 3> x{};
      bool ok = v.size() == want && (point ? v.kind == Value::Kind::kVector : v.isScalar());
      for (std::size_t i = 0; ok && i < want; ++i) {
        const Elem& e = v.elems[i];
        ok = dag_.isConstant(e.node, &x[i]) && std::isfinite(x[i]) &&
             (e.dim == Dim::kFree || e.dim == Dim::kLength);
      }
      if (!ok) {
        settingError(s, point ? "'goal' must be a constant point [x, y, z] in mm, got " +
                                    (v.isScalar() ? std::string("a number") : v.shapePhrase())
                              : "'distance_scale' must be a constant length in mm");
        continue;
      }
      if (point) {
        spec_.report.goal_mm = x;
      } else if (x[0] > 0) {
        spec_.report.distance_scale_mm = x[0];
      } else {
        settingError(s, "'distance_scale' must be > 0 (mm per unit of utility), got " +
                            formatNumber(x[0]));
      }
    }
  }
}

void SpecBuilder::lowerOutput() {
  std::vector<const Setting*> seen;
  for (const OutputItem* item : itemsOf<OutputItem>("output", true)) {
    for (const Setting& s : item->settings) {
      if (!checkKey(s, {"directory", "export_cells"}, "output", &seen)) continue;
      spec_.output.where = file_.where(s.key.range.begin);
      if (s.key.text == "export_cells") {
        if (const auto b = boolSetting(s)) spec_.output.export_cells = *b;
      } else if (s.value->kind == ExprKind::kString && !s.value->text.empty()) {
        spec_.output.directory = s.value->text;
      } else {
        settingError(s, "'directory' must be a non-empty string, e.g. \"out/puma560\"");
      }
    }
  }
}

}  // namespace lc::lang
