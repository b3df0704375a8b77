#include "src/pipeline/slice_joints.h"

#include <algorithm>

namespace lc::cli {

namespace {

/// The task joints as the spec's `joints` clause names them: "1 (shoulder), 2 (elbow)".
std::string taskJointList(const runtime::CompiledSpec& spec) {
  std::string list;
  for (const runtime::JointSpec& j : spec.joints) {
    list += (list.empty() ? "" : ", ") + std::to_string(j.robot_index + 1) + " (" + j.name + ")";
  }
  return list;
}

/// One joint of --slice-joints: a robot joint number or a joint name -> its task joint index.
bool findTaskJoint(const runtime::CompiledSpec& spec, const std::string& word, int* index,
                   std::string* error) {
  const bool number = !word.empty() && word.find_first_not_of("0123456789") == std::string::npos;
  for (std::size_t i = 0; i < spec.joints.size(); ++i) {
    const runtime::JointSpec& j = spec.joints[i];
    if (number ? word == std::to_string(j.robot_index + 1) : word == j.name) {
      *index = static_cast<int>(i);
      return true;
    }
  }
  *error = "--slice-joints: '" + word + "' is not a task joint of " + spec.source_path +
           (number ? " (robot joint numbers are 1-based)" : "") +
           "; its task joints: " + taskJointList(spec);
  return false;
}

}  // namespace

bool resolveSliceJoints(const runtime::CompiledSpec& spec, const std::vector<std::string>& words,
                        std::pair<int, int>* axes, std::string* error) {
  std::string text;
  for (const std::string& w : words) text += (text.empty() ? "" : ",") + w;
  if (spec.joints.size() < 2) {
    *error = "--slice-joints: " + spec.source_path + " has one task joint (" + taskJointList(spec) +
             "); a slice needs two";
    return false;
  }
  if (words.size() != 2 || words[0].empty() || words[1].empty()) {
    *error = "--slice-joints: '" + text +
             "' is not two joints J1,J2 (robot joint numbers or joint names; task joints: " +
             taskJointList(spec) + ")";
    return false;
  }
  int a = 0, b = 0;
  if (!findTaskJoint(spec, words[0], &a, error) || !findTaskJoint(spec, words[1], &b, error)) {
    return false;
  }
  if (a == b) {
    *error = "--slice-joints: '" + text + "' names joint " +
             std::to_string(spec.joints[static_cast<std::size_t>(a)].robot_index + 1) + " (" +
             spec.joints[static_cast<std::size_t>(a)].name +
             ") twice; a slice needs two different joints";
    return false;
  }
  *axes = {std::min(a, b), std::max(a, b)};
  return true;
}

}  // namespace lc::cli
