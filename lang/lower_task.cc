// The `task` items: the constraints, the spec's time mode (docs/semantics.md 9) and the task's
// tape outputs (util, phi, the literals, the robot's position and frame origins).

#include <algorithm>
#include <cmath>
#include <limits>

#include "lang/kinematics.h"
#include "lang/spec_builder.h"
#include "lang/time_reduction.h"
#include "lang/value_ops.h"

namespace lc::lang {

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
      diags_.warning(&file_, item.keyword,
                     "this task has no constraints: every configuration "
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
  time.n_t =
      time.extended ? (spec_.grid.n_t > 0 ? spec_.grid.n_t : spec_.grid.maxCellsPerTurn()) : 0;
  // Slice k is [k*T/n_t, (k+1)*T/n_t] (runtime/time/time_table.h): every slice must have a
  // width in doubles, or times, pictures and paths have nothing to step over.
  const int slices = std::max(time.n_t, 1);
  for (int k = 0; horizon_setting_ != nullptr && k < slices; ++k) {
    const double lo = k * spec_.horizon / slices, hi = (k + 1) * spec_.horizon / slices;
    if (!(hi > lo) || !std::isfinite(hi)) {
      settingError(*horizon_setting_, "'horizon' = " + formatNumber(spec_.horizon) + " cut into " +
                                          std::to_string(slices) + " time slices leaves slice " +
                                          std::to_string(k) + " without a width in doubles (from " +
                                          formatNumber(lo) + " to " + formatNumber(hi) + ")");
      break;
    }
  }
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

}  // namespace lc::lang
