// The `joints` item: which robot joints move (the task joints, the tape's variables).

#include <algorithm>
#include <numbers>

#include "lang/spec_builder.h"

namespace lc::lang {

void SpecBuilder::lowerJoints() {
  const auto items = itemsOf<JointsItem>("joints", true);
  std::vector<int> listed;  // 1-based robot joint numbers
  if (items.empty()) {
    if (!has_robot_) {
      if (!diags_.hasErrors()) {
        error({0, 0},
              "the spec declares no joints: add `robot NAME = \"file.yaml\"` or `joints 1..n`");
      }
      env_.joints.robot = nullptr;
      return;
    }
    for (int j = 1; j <= static_cast<int>(robot_.joints.size()); ++j) listed.push_back(j);
  }
  for (const JointsItem* item : items) {
    for (const ExprPtr& entry : item->entries) {
      if (entry->kind != ExprKind::kRange) {
        if (const auto j = jointNumber(*entry)) listJoint(*j, entry->range, &listed);
        continue;
      }
      const auto lo = jointNumber(entry->arg(0)), hi = jointNumber(entry->arg(1));
      if (!lo || !hi) continue;
      if (*lo > *hi) {
        error(entry->range,
              "empty joint range (" + std::to_string(*lo) + " > " + std::to_string(*hi) + ")");
      }
      for (long long j = *lo; j <= *hi && j - *lo <= runtime::kMaxJoints; ++j) {
        listJoint(j, entry->range, &listed);
      }
    }
  }
  layoutJoints(std::move(listed));
}

std::optional<long long> SpecBuilder::jointNumber(const Expr& e) {
  if (e.kind == ExprKind::kNumber && e.is_integer) {
    // Clamped before the conversion (a 34-digit joint number is not a long long); listJoint
    // then says the joint does not exist.
    return static_cast<long long>(std::min(e.number, 1e9));
  }
  if (e.kind == ExprKind::kName && has_robot_) {
    std::vector<std::string> names;
    for (const RobotJoint& j : robot_.joints) names.push_back(j.name);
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
}

void SpecBuilder::listJoint(long long j, SourceRange range, std::vector<int>* listed) {
  const int n_robot = has_robot_ ? static_cast<int>(robot_.joints.size()) : 0;
  if (j < 1 || (has_robot_ && j > n_robot) || j > runtime::kMaxJoints) {
    const std::string shown = j >= 1000000000 ? std::string(file_.slice(range)) : std::to_string(j);
    error(range, "joint " + shown + " does not exist" +
                     (has_robot_ ? ": the robot has joints 1.." + std::to_string(n_robot)
                                 : " (joints are numbered from 1, at most " +
                                       std::to_string(runtime::kMaxJoints) + ")"));
    return;
  }
  if (std::find(listed->begin(), listed->end(), j) != listed->end()) {
    error(range, "joint " + std::to_string(j) + " is listed twice");
    return;
  }
  listed->push_back(static_cast<int>(j));
}

void SpecBuilder::layoutJoints(std::vector<int> listed) {
  JointLayout& layout = env_.joints;
  layout.robot = has_robot_ ? &robot_ : nullptr;
  std::sort(listed.begin(), listed.end());
  const int n_robot = has_robot_ ? static_cast<int>(robot_.joints.size()) : 0;
  layout.robot_joints = has_robot_ ? n_robot : (listed.empty() ? 0 : listed.back());
  layout.task_of_robot.assign(static_cast<std::size_t>(layout.robot_joints), -1);
  for (int j : listed) {
    layout.task_of_robot[j - 1] = static_cast<int>(layout.robot_of_task.size());
    layout.robot_of_task.push_back(j - 1);
    runtime::JointSpec js{"q[" + std::to_string(j) + "]", j - 1, -std::numbers::pi,
                          std::numbers::pi};
    if (has_robot_) {
      const RobotJoint& rj = robot_.joints[j - 1];
      js = {rj.name.empty() ? js.name : rj.name, j - 1, rj.min, rj.max, rj.continuous};
    }
    spec_.joints.push_back(js);
  }
}

}  // namespace lc::lang
